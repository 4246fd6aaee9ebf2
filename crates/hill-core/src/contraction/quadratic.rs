//! The quadratic of the contraction dynamics: coefficients `C_2`, `C_1`, `C_0` of Eq. 17
//! with the damping term `D_0` of Eq. 18 ([`Quadratic::new`], from the velocity-independent
//! [`ForceBalance`]) and its root, Eq. 19, in a cancellation-free form
//! ([`Quadratic::root`]). Internal to the crate: [`Muscle::evaluate`] is the public API.

use crate::elements::force_velocity::HillParameters;
use crate::error::HillError;
use crate::numeric::math;
use crate::params::Muscle;

use super::{Flags, MtcInput};

/// The coefficients of the quadratic `C_2 l̇² + C_1 l̇ + C_0 = 0`, Eq. 16–18.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Quadratic {
    /// `C_2` (N·s²/m²).
    pub(crate) c2: f64,
    /// `C_1` (N·s/m).
    pub(crate) c1: f64,
    /// `C_0` (N).
    pub(crate) c0: f64,
    /// The magnitude `C_2` is made of: `d_SE,max (R_SE + (|A_rel| + F_PEE/F_max)(1 − R_SE))`.
    pub(crate) c2_scale: f64,
}

/// The velocity-independent terms of Eq. 17–18, shared by the concentric and eccentric passes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ForceBalance {
    /// `F_isom` (1), Eq. 2.
    pub(crate) f_isom: f64,
    /// `F_PEE` (N), Eq. 12.
    pub(crate) f_pee: f64,
    /// `F_SEE` (N), Eq. 14.
    pub(crate) f_see: f64,
    /// Activity `q` (1).
    pub(crate) q: f64,
    /// `l̇_MTC` (m/s).
    pub(crate) dot_l_mtc: f64,
    /// `F_PEE / F_max` (1).
    pub(crate) pee_rel: f64,
    /// `d_SE,max (R_SE + (1 − R_SE)(q F_isom + F_PEE/F_max))` (N·s/m): `D_0 = l_CE,opt B ·` this.
    pub(crate) damping: f64,
    /// `F_SEE − F_PEE` (N).
    pub(crate) see_minus_pee: f64,
    /// `F_SEE − F_PEE − F_max q F_isom` (N).
    pub(crate) isometric_excess: f64,
}

impl ForceBalance {
    /// Collect the element forces at one state and precompute the shared terms.
    pub(crate) fn new(
        m: &Muscle,
        f_isom: f64,
        f_pee: f64,
        f_see: f64,
        q: f64,
        dot_l_mtc: f64,
    ) -> Self {
        let p = m.params();
        let pee_rel = f_pee * m.inv_f_max();
        let see_minus_pee = f_see - f_pee;
        ForceBalance {
            f_isom,
            f_pee,
            f_see,
            q,
            dot_l_mtc,
            pee_rel,
            damping: m.d_se_max() * (p.r_se + (1.0 - p.r_se) * (q * f_isom + pee_rel)),
            see_minus_pee,
            isometric_excess: see_minus_pee - p.f_max * q * f_isom,
        }
    }
}

impl Quadratic {
    /// Build the coefficients of Eq. 17 with `D_0` of Eq. 18 for the hyperbola `hill`.
    ///
    /// ```text
    /// D_0 = l_CE,opt B d_SE,max (R_SE + (1 − R_SE)(q F_isom + F_PEE/F_max))
    /// C_2 = d_SE,max (R_SE − (A − F_PEE/F_max)(1 − R_SE))
    /// C_1 = −(C_2 l̇_MTC + D_0 + F_SEE − F_PEE + F_max A)
    /// C_0 = D_0 l̇_MTC + l_CE,opt B (F_SEE − F_PEE − F_max q F_isom)
    /// ```
    #[inline]
    pub(crate) fn new(m: &Muscle, hill: HillParameters, fb: &ForceBalance) -> Self {
        let p = m.params();
        let (a, d, r) = (hill.a_rel, m.d_se_max(), p.r_se);
        let lb = p.l_ce_opt * hill.b_rel;
        let d0 = lb * fb.damping;
        let c2 = d * (r - (a - fb.pee_rel) * (1.0 - r));
        Quadratic {
            c2,
            c1: -(c2 * fb.dot_l_mtc + d0 + fb.see_minus_pee + p.f_max * a),
            c0: d0 * fb.dot_l_mtc + lb * fb.isometric_excess,
            c2_scale: d * (r + (math::abs(a) + fb.pee_rel) * (1.0 - r)),
        }
    }

    /// Return the root `(−C_1 + sign √(C_1² − 4 C_2 C_0)) / (2 C_2)` (Eq. 19), `sign = ±1`.
    ///
    /// A negative discriminant yields 0 and `clamp_flag` (the authors' convention).
    /// The root is evaluated in the cancellation-free form (`2 C_0 / (−C_1 − sign √D)`
    /// where `−C_1` and `sign √D` have opposite signs), which equals the textbook form
    /// to round-off and stays finite when `C_2 → 0`.
    ///
    /// # Errors
    /// [`HillError::SingularContraction`] when the root is unbounded (division by a zero `C_2`
    /// or a zero denominator); [`HillError::NonFiniteOutput`] when the discriminant overflows.
    pub(crate) fn root(
        &self,
        sign: f64,
        clamp_flag: Flags,
        flags: &mut Flags,
        input: &MtcInput,
    ) -> Result<f64, HillError> {
        let disc = self.c1 * self.c1 - 4.0 * self.c2 * self.c0;
        if math::abs(self.c2) <= C2_RELATIVE_FLOOR * self.c2_scale {
            *flags |= Flags::C2_NEAR_ZERO;
        }
        if !disc.is_finite() {
            return Err(non_finite(input, [("C_1^2 - 4 C_2 C_0", disc); 3]));
        }
        if disc < 0.0 {
            *flags |= clamp_flag;
            return Ok(0.0);
        }
        let s = sign * math::sqrt(disc);
        let root = if (-self.c1) * s < 0.0 {
            2.0 * self.c0 / (-self.c1 - s)
        } else {
            (-self.c1 + s) / (2.0 * self.c2)
        };
        if root.is_finite() {
            Ok(root)
        } else {
            Err(HillError::SingularContraction {
                l_ce: input.l_ce,
                l_mtc: input.l_mtc,
                c2: self.c2,
                c1: self.c1,
            })
        }
    }
}

/// Name the first non-finite output (the cold path of [`Muscle::evaluate`]).
#[cold]
pub(crate) fn non_finite(input: &MtcInput, outputs: [(&'static str, f64); 3]) -> HillError {
    let name = outputs.iter().find(|(_, v)| !v.is_finite()).map_or("F_MTC", |(n, _)| n);
    let MtcInput { l_ce, l_mtc, dot_l_mtc, q } = *input;
    HillError::NonFiniteOutput { name, l_ce, l_mtc, dot_l_mtc, q }
}

/// `|C_2|` below this fraction of its scale is round-off (≈ 1000 ulps).
pub(crate) const C2_RELATIVE_FLOOR: f64 = 1e3 * f64::EPSILON;

#[cfg(test)]
mod tests {
    extern crate std;
    use std::string::ToString;

    use super::*;

    const INPUT: MtcInput = MtcInput { l_ce: 0.09, l_mtc: 0.27, dot_l_mtc: 0.0, q: 0.5 };

    fn quad(c2: f64, c1: f64, c0: f64) -> Quadratic {
        Quadratic { c2, c1, c0, c2_scale: 1.0 }
    }

    #[test]
    fn negative_discriminant_gives_zero_and_the_branch_flag() {
        // x² + x + 1 has no real root.
        let mut flags = Flags::NONE;
        let r = quad(1.0, 1.0, 1.0).root(
            1.0,
            Flags::ECCENTRIC_DISCRIMINANT_CLAMPED,
            &mut flags,
            &INPUT,
        );
        assert_eq!(r, Ok(0.0));
        assert_eq!(flags, Flags::ECCENTRIC_DISCRIMINANT_CLAMPED);
    }

    #[test]
    fn roots_match_the_textbook_formula() {
        // (x − 2)(x + 3) = x² + x − 6: "−" root −3, "+" root 2.
        let mut flags = Flags::NONE;
        let q = quad(1.0, 1.0, -6.0);
        assert_eq!(q.root(-1.0, Flags::NONE, &mut flags, &INPUT), Ok(-3.0));
        assert_eq!(q.root(1.0, Flags::NONE, &mut flags, &INPUT), Ok(2.0));
        // −(x − 2)(x + 3): the signs of Eq. 19 pick the roots the other way round.
        let q = quad(-1.0, -1.0, 6.0);
        assert_eq!(q.root(-1.0, Flags::NONE, &mut flags, &INPUT), Ok(2.0));
        assert_eq!(q.root(1.0, Flags::NONE, &mut flags, &INPUT), Ok(-3.0));
        assert!(flags.is_empty());
    }

    #[test]
    fn vanishing_c2_gives_the_linear_root_and_a_flag() {
        // 0·x² − 2x + 4 = 0 → x = 2 (the finite root of Eq. 19's "−" branch, C_1 < 0).
        let mut flags = Flags::NONE;
        let r = quad(0.0, -2.0, 4.0).root(-1.0, Flags::NONE, &mut flags, &INPUT);
        assert_eq!(r, Ok(2.0));
        assert_eq!(flags, Flags::C2_NEAR_ZERO);
    }

    #[test]
    fn unbounded_root_is_an_error() {
        // C_2 = 0 with the root that escapes to infinity.
        let mut flags = Flags::NONE;
        let r = quad(0.0, -2.0, 4.0).root(1.0, Flags::NONE, &mut flags, &INPUT);
        let err = HillError::SingularContraction { l_ce: 0.09, l_mtc: 0.27, c2: 0.0, c1: -2.0 };
        assert_eq!(r, Err(err));
        // Only C_2 vanished: the message must not claim that C_1 did too.
        assert_eq!(err.vanished(), Some("C_2"));
        let text = err.to_string();
        assert!(text.contains("C_2 = 0 of Eq. 16 vanishes (C_1 = -2)"), "{text}");
        assert!(!text.contains("both vanish"), "{text}");
    }

    #[test]
    fn vanishing_c2_and_c1_leave_the_velocity_undetermined() {
        // 0·x² + 0·x + 0: every x is a root; Eq. 19 gives 0/0.
        let mut flags = Flags::NONE;
        let r = quad(0.0, 0.0, 0.0).root(-1.0, Flags::NONE, &mut flags, &INPUT);
        let err = r.unwrap_err();
        assert_eq!(err.vanished(), Some("C_2 and C_1"));
        assert!(err.to_string().contains("both vanish, so dot_l_CE is not determined"), "{err}");
    }
}
