//! The quadratic of the contraction dynamics: coefficients `C_2`, `C_1`, `C_0` of Eq. 17
//! with the damping term `D_0` of Eq. 18 ([`Quadratic::new`], from the velocity-independent
//! [`ForceBalance`]) and its root, Eq. 19, in a cancellation-free form ([`Quadratic::root`]),
//! for any number type. Internal to the crate: [`crate::Muscle::evaluate`] is the public API.

use crate::constants::Consts;
use crate::elements::force_velocity::HillParameters;
use crate::numeric::real::Real;

/// The velocity-independent terms of Eq. 17–18, shared by the concentric and eccentric passes.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ForceBalance<R> {
    /// `F_PEE / F_max` (1).
    pub(crate) pee_rel: R,
    /// `d_SE,max (R_SE + (1 − R_SE)(q F_isom + F_PEE/F_max))` (N·s/m): `D_0 = l_CE,opt B ·` this.
    pub(crate) damping: R,
    /// `F_SEE − F_PEE` (N).
    pub(crate) see_minus_pee: R,
    /// `F_SEE − F_PEE − F_max q F_isom` (N).
    pub(crate) isometric_excess: R,
}

impl<R: Real> ForceBalance<R> {
    /// The shared terms for the element forces of one state.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn new(c: &Consts<R::Coef>, f_isom: R, f_pee: R, f_see: R, q: R) -> Self {
        let pee_rel = f_pee * c.inv_f_max;
        let see_minus_pee = f_see - f_pee;
        ForceBalance {
            pee_rel,
            damping: q.mul_add(f_isom, pee_rel).mul_c_add(c.one_minus_r_se, R::lift(c.r_se))
                * c.d_se_max,
            see_minus_pee,
            // F_SEE − F_PEE − (q F_max) F_isom.
            isometric_excess: (-(q * c.f_max)).mul_add(f_isom, see_minus_pee),
        }
    }
}

/// The coefficients of the quadratic `C_2 l̇² + C_1 l̇ + C_0 = 0`, Eq. 16–18.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Quadratic<R> {
    /// `C_2` (N·s²/m²).
    pub(crate) c2: R,
    /// `C_1` (N·s/m).
    pub(crate) c1: R,
    /// `C_0` (N).
    pub(crate) c0: R,
    /// The magnitude `C_2` is made of: `d_SE,max (R_SE + (|A_rel| + F_PEE/F_max)(1 − R_SE))`.
    pub(crate) c2_scale: R,
}

/// One root of Eq. 16 with its corner cases, per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Root<R: Real> {
    /// `l̇_CE` (m/s): 0 where the discriminant is negative.
    pub(crate) value: R,
    /// The discriminant `C_1² − 4 C_2 C_0` (N²).
    pub(crate) disc: R,
    /// The coefficients it came from (for the error message).
    pub(crate) c2: R,
    /// `C_1` (N·s/m).
    pub(crate) c1: R,
    /// Negative discriminant: `l̇_CE = 0`, the authors' convention.
    pub(crate) clamped: R::Mask,
    /// `|C_2|` is round-off relative to its terms (`Flags::C2_NEAR_ZERO`).
    pub(crate) c2_small: R::Mask,
}

impl<R: Real> Root<R> {
    /// A non-finite discriminant (`NonFiniteOutput`, per lane).
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn disc_overflow(&self) -> R::Mask {
        !self.disc.value().is_finite()
    }

    /// An unbounded root (`SingularContraction`, per lane).
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn unbounded(&self) -> R::Mask {
        !(self.clamped | self.value.value().is_finite())
    }
}

impl<R: Real> Quadratic<R> {
    /// Build the coefficients of Eq. 17 with `D_0` of Eq. 18 for the hyperbola `hill`.
    ///
    /// ```text
    /// D_0 = l_CE,opt B d_SE,max (R_SE + (1 − R_SE)(q F_isom + F_PEE/F_max))
    /// C_2 = d_SE,max (R_SE − (A − F_PEE/F_max)(1 − R_SE))
    /// C_1 = −(C_2 l̇_MTC + D_0 + F_SEE − F_PEE + F_max A)
    /// C_0 = D_0 l̇_MTC + l_CE,opt B (F_SEE − F_PEE − F_max q F_isom)
    /// ```
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn new(
        c: &Consts<R::Coef>,
        hill: HillParameters<R>,
        fb: &ForceBalance<R>,
        dot_l_mtc: R,
    ) -> Self {
        let a = hill.a_rel;
        let lb = hill.b_rel * c.l_ce_opt;
        let d0 = lb * fb.damping;
        // R_SE − X = −(X − R_SE), the same double.
        let c2 = -((a - fb.pee_rel) * c.one_minus_r_se - c.r_se) * c.d_se_max;
        Quadratic {
            c2,
            c1: -a.mul_c_add(c.f_max, c2.mul_add(dot_l_mtc, d0) + fb.see_minus_pee),
            c0: d0.mul_add(dot_l_mtc, lb * fb.isometric_excess),
            c2_scale: ((a.abs() + fb.pee_rel) * c.one_minus_r_se + c.r_se) * c.d_se_max,
        }
    }

    /// Return the root `(−C_1 + sign √(C_1² − 4 C_2 C_0)) / (2 C_2)` (Eq. 19), `sign = ±1`.
    ///
    /// A negative discriminant yields 0 and `clamped` (the authors' convention). The root
    /// is evaluated in the cancellation-free form (`2 C_0 / (−C_1 − sign √D)` where `−C_1`
    /// and `sign √D` have opposite signs), which equals the textbook form to round-off and
    /// stays finite when `C_2 → 0`; one division either way.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn root(&self, sign: f64) -> Root<R> {
        let (c2, c1, c0) = (self.c2, self.c1, self.c0);
        let zero = c2.constant(0.0);
        let disc = c1.mul_add(c1, -(c2 * 4.0 * c0));
        let clamped = disc.lt(zero);
        let s = disc.max(zero).sqrt() * sign;
        let stable = (-c1 * s).lt(zero);
        let value = R::select(stable, c0 * 2.0, -c1 + s) / R::select(stable, -c1 - s, c2 * 2.0);
        Root {
            value: R::select(clamped, zero, value),
            disc,
            c2,
            c1,
            clamped,
            c2_small: c2.abs().le(self.c2_scale * C2_RELATIVE_FLOOR),
        }
    }
}

/// `|C_2|` below this fraction of its scale is round-off (≈ 1000 ulps).
pub(crate) const C2_RELATIVE_FLOOR: f64 = 1e3 * f64::EPSILON;
