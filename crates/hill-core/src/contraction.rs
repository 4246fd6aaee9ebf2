//! Contraction dynamics: the force balance of Eq. 1 solved for `l̇_CE` (Eq. 16–19)
//! and one full evaluation of the MTC (model.md, "Evaluation order").

use core::fmt;

use crate::error::{Allowed, HillError};
use crate::force_velocity::{self, HillParameters};
use crate::params::Muscle;
use crate::{force_length, math, parallel_elastic, serial_damping, serial_elastic};

/// Which model to evaluate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ModelVariant {
    /// Haeufle et al. (2014): concentric and eccentric force–velocity hyperbolas.
    #[default]
    Haeufle2014,
    /// Günther et al. (2007) / Mörl et al. (2012): the concentric hyperbola for every velocity.
    Previous,
}

impl ModelVariant {
    /// Both variants, 2014 model first.
    pub const ALL: [ModelVariant; 2] = [ModelVariant::Haeufle2014, ModelVariant::Previous];

    /// Return the lower-case name used by files and front ends (`haeufle2014`, `previous`).
    pub const fn name(self) -> &'static str {
        match self {
            ModelVariant::Haeufle2014 => "haeufle2014",
            ModelVariant::Previous => "previous",
        }
    }

    /// Parse a name as returned by [`Self::name`].
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|v| v.name() == name)
    }
}

/// The force–velocity hyperbola a result lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Branch {
    /// Eq. 3 (`l̇_CE ≤ 0`, and every velocity in [`ModelVariant::Previous`]).
    Concentric,
    /// Eq. 8 (`l̇_CE > 0` in [`ModelVariant::Haeufle2014`]).
    Eccentric,
}

impl Branch {
    /// Return the lower-case name (`concentric`, `eccentric`).
    pub const fn name(self) -> &'static str {
        match self {
            Branch::Concentric => "concentric",
            Branch::Eccentric => "eccentric",
        }
    }
}

/// Numerical corner cases met during one evaluation (a bit set).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Flags(u8);

impl Flags {
    /// No corner case.
    pub const NONE: Flags = Flags(0);
    /// Concentric discriminant `C_1² − 4 C_2 C_0 < 0`; `l̇_CE` set to 0 as the authors' code does.
    pub const CONCENTRIC_DISCRIMINANT_CLAMPED: Flags = Flags(1);
    /// Eccentric discriminant negative; `l̇_CE` set to 0 as the authors' code does.
    pub const ECCENTRIC_DISCRIMINANT_CLAMPED: Flags = Flags(2);
    /// `C_2` is round-off relative to its terms: the authors' `/(2 C_2)` would divide by ~0.
    /// The finite root is taken from the cancellation-free form `2 C_0 / (−C_1 ∓ √D)`.
    pub const C2_NEAR_ZERO: Flags = Flags(4);
    /// The eccentric (`+`) root came out negative; kept, as in the authors' code.
    pub const ECCENTRIC_ROOT_NEGATIVE: Flags = Flags(8);

    const NAMED: [(Flags, &'static str); 4] = [
        (Flags::CONCENTRIC_DISCRIMINANT_CLAMPED, "concentric_discriminant_clamped"),
        (Flags::ECCENTRIC_DISCRIMINANT_CLAMPED, "eccentric_discriminant_clamped"),
        (Flags::C2_NEAR_ZERO, "c2_near_zero"),
        (Flags::ECCENTRIC_ROOT_NEGATIVE, "eccentric_root_negative"),
    ];

    /// Return the raw bits.
    pub const fn bits(self) -> u8 {
        self.0
    }

    /// Build from raw bits (unknown bits are dropped).
    pub const fn from_bits_truncate(bits: u8) -> Self {
        Flags(bits & 0x0f)
    }

    /// Return whether every flag of `other` is set.
    pub const fn contains(self, other: Flags) -> bool {
        self.0 & other.0 == other.0
    }

    /// Return whether no flag is set.
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// Iterate over the names of the set flags.
    pub fn names(self) -> impl Iterator<Item = &'static str> {
        Self::NAMED.into_iter().filter(move |(f, _)| self.contains(*f)).map(|(_, n)| n)
    }
}

impl core::ops::BitOr for Flags {
    type Output = Flags;
    fn bitor(self, rhs: Flags) -> Flags {
        Flags(self.0 | rhs.0)
    }
}

impl core::ops::BitOrAssign for Flags {
    fn bitor_assign(&mut self, rhs: Flags) {
        self.0 |= rhs.0;
    }
}

impl fmt::Display for Flags {
    /// Write the set flags' names joined by `|` (nothing when empty).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, name) in self.names().enumerate() {
            if i > 0 {
                f.write_str("|")?;
            }
            f.write_str(name)?;
        }
        Ok(())
    }
}

/// The inputs of one MTC evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MtcInput {
    /// CE length `l_CE` (m), the state variable.
    pub l_ce: f64,
    /// MTC length `l_MTC` (m).
    pub l_mtc: f64,
    /// MTC velocity `l̇_MTC` (m/s, positive = lengthening).
    pub dot_l_mtc: f64,
    /// Activity `q` (1), in `[q_0, 1]`.
    pub q: f64,
}

/// Everything one MTC evaluation computes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MtcOutput {
    /// CE velocity `l̇_CE` (m/s), Eq. 19.
    pub dot_l_ce: f64,
    /// MTC force `F_MTC = F_SEE + F_SDE` (N).
    pub f_mtc: f64,
    /// SEE force (N), Eq. 14.
    pub f_see: f64,
    /// PEE force (N), Eq. 12.
    pub f_pee: f64,
    /// Normalised isometric force (1), Eq. 2.
    pub f_isom: f64,
    /// CE force (N), Eq. 3 / 8.
    pub f_ce: f64,
    /// SDE force (N), Eq. 13.
    pub f_sde: f64,
    /// The force–velocity branch taken.
    pub branch: Branch,
    /// Numerical corner cases met.
    pub flags: Flags,
}

/// The coefficients of the quadratic `C_2 l̇² + C_1 l̇ + C_0 = 0`, Eq. 16–18.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quadratic {
    /// `C_2` (N·s²/m²).
    pub c2: f64,
    /// `C_1` (N·s/m).
    pub c1: f64,
    /// `C_0` (N).
    pub c0: f64,
    /// The magnitude `C_2` is made of: `d_SE,max (R_SE + (|A_rel| + F_PEE/F_max)(1 − R_SE))`.
    pub c2_scale: f64,
}

/// The velocity-independent terms of Eq. 17–18, shared by the concentric and eccentric passes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceBalance {
    /// `F_isom` (1), Eq. 2.
    pub f_isom: f64,
    /// `F_PEE` (N), Eq. 12.
    pub f_pee: f64,
    /// `F_SEE` (N), Eq. 14.
    pub f_see: f64,
    /// Activity `q` (1).
    pub q: f64,
    /// `l̇_MTC` (m/s).
    pub dot_l_mtc: f64,
    /// `F_PEE / F_max` (1).
    pee_rel: f64,
    /// `d_SE,max (R_SE + (1 − R_SE)(q F_isom + F_PEE/F_max))` (N·s/m): `D_0 = l_CE,opt B ·` this.
    damping: f64,
    /// `F_SEE − F_PEE` (N).
    see_minus_pee: f64,
    /// `F_SEE − F_PEE − F_max q F_isom` (N).
    isometric_excess: f64,
}

impl ForceBalance {
    /// Collect the element forces at one state and precompute the shared terms.
    pub fn new(m: &Muscle, f_isom: f64, f_pee: f64, f_see: f64, q: f64, dot_l_mtc: f64) -> Self {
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
    pub fn new(m: &Muscle, hill: HillParameters, fb: &ForceBalance) -> Self {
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
    fn root(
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
            Err(HillError::SingularContraction { l_ce: input.l_ce, l_mtc: input.l_mtc })
        }
    }
}

/// Name the first non-finite output (the cold path of [`Muscle::evaluate`]).
#[cold]
fn non_finite(input: &MtcInput, outputs: [(&'static str, f64); 3]) -> HillError {
    let name = outputs.iter().find(|(_, v)| !v.is_finite()).map_or("F_MTC", |(n, _)| n);
    let MtcInput { l_ce, l_mtc, dot_l_mtc, q } = *input;
    HillError::NonFiniteOutput { name, l_ce, l_mtc, dot_l_mtc, q }
}

/// `|C_2|` below this fraction of its scale is round-off (≈ 1000 ulps).
const C2_RELATIVE_FLOOR: f64 = 1e3 * f64::EPSILON;

impl Muscle {
    /// Check the inputs of one evaluation (model.md) against this muscle's `q_0`.
    ///
    /// # Errors
    /// [`HillError::InvalidInput`] naming the first offending quantity: non-finite
    /// values, `l_CE ≤ 0`, `l_MTC ≤ 0`, `l_CE ≥ l_MTC`, `q ∉ [q_0, 1]`.
    #[inline]
    pub fn check_input(&self, input: &MtcInput) -> Result<(), HillError> {
        // Fast path: NaN fails every comparison; a finite l_MTC bounds l_CE from above.
        let MtcInput { l_ce, l_mtc, dot_l_mtc, q } = *input;
        let valid = l_ce > 0.0
            && l_ce < l_mtc
            && l_mtc.is_finite()
            && dot_l_mtc.is_finite()
            && q >= self.params().q_0
            && q <= 1.0;
        if valid { Ok(()) } else { self.input_error(input) }
    }

    /// Name the first offending input quantity (the cold path of [`Muscle::check_input`]).
    #[cold]
    fn input_error(&self, input: &MtcInput) -> Result<(), HillError> {
        let check = HillError::check_input;
        check("l_CE", input.l_ce, Allowed::Above(0.0))?;
        check("l_MTC", input.l_mtc, Allowed::Above(0.0))?;
        check("dot_l_MTC", input.dot_l_mtc, Allowed::Finite)?;
        check("q", input.q, Allowed::Closed(self.params().q_0, 1.0))?;
        check("l_CE", input.l_ce, Allowed::BelowQuantity("l_MTC", input.l_mtc))?;
        Ok(())
    }

    /// Evaluate the MTC once: `l̇_CE`, `F_MTC` and every element force (model.md steps 1–10).
    ///
    /// # Errors
    /// [`HillError::InvalidInput`] for inputs outside the model's domain
    /// (see [`Muscle::check_input`]); [`HillError::SingularContraction`] when Eq. 16
    /// has no bounded root; [`HillError::NonFiniteOutput`] when a force overflows or
    /// `l̇_CE` hits a hyperbola's pole.
    ///
    /// # Examples
    /// ```
    /// use hill_core::{ModelVariant, MtcInput, MuscleParams};
    /// let m = MuscleParams::flexor_2014().validate()?;
    /// let l_ce = m.equilibrium_l_ce(0.264, 0.5)?;
    /// let out = m.evaluate(ModelVariant::Haeufle2014,
    ///                      &MtcInput { l_ce, l_mtc: 0.264, dot_l_mtc: 0.0, q: 0.5 })?;
    /// assert!((out.f_mtc - 699.66).abs() < 0.01);   // model.md reference value
    /// assert!(out.dot_l_ce.abs() < 1e-9);
    /// # Ok::<(), hill_core::HillError>(())
    /// ```
    pub fn evaluate(
        &self,
        variant: ModelVariant,
        input: &MtcInput,
    ) -> Result<MtcOutput, HillError> {
        self.check_input(input)?;
        let (l_ce, q) = (input.l_ce, input.q);
        let fb = ForceBalance::new(
            self,
            force_length::f_isom(self, l_ce),
            parallel_elastic::force(self, l_ce),
            serial_elastic::force(self, math::abs(input.l_mtc - l_ce)),
            q,
            input.dot_l_mtc,
        );
        let mut flags = Flags::NONE;
        let conc = force_velocity::concentric(self, l_ce, fb.f_isom, q);
        let (mut hill, mut branch) = (conc, Branch::Concentric);
        let quad = Quadratic::new(self, conc, &fb);
        let mut dot_l_ce =
            quad.root(-1.0, Flags::CONCENTRIC_DISCRIMINANT_CLAMPED, &mut flags, input)?;
        if variant == ModelVariant::Haeufle2014 && dot_l_ce > 0.0 {
            hill = force_velocity::eccentric(self, conc, fb.f_isom, q);
            branch = Branch::Eccentric;
            let quad = Quadratic::new(self, hill, &fb);
            dot_l_ce = quad.root(1.0, Flags::ECCENTRIC_DISCRIMINANT_CLAMPED, &mut flags, input)?;
            if dot_l_ce < 0.0 {
                flags |= Flags::ECCENTRIC_ROOT_NEGATIVE;
            }
        }
        let f_ce = force_velocity::force(self, hill, fb.f_isom, q, dot_l_ce);
        let f_sde = serial_damping::force(self, f_ce, fb.f_pee, input.dot_l_mtc, dot_l_ce);
        let f_mtc = fb.f_see + f_sde;
        if !(f_mtc.is_finite() && f_ce.is_finite() && fb.f_pee.is_finite()) {
            return Err(non_finite(input, [("F_MTC", f_mtc), ("F_CE", f_ce), ("F_PEE", fb.f_pee)]));
        }
        Ok(MtcOutput {
            dot_l_ce,
            f_mtc,
            f_see: fb.f_see,
            f_pee: fb.f_pee,
            f_isom: fb.f_isom,
            f_ce,
            f_sde,
            branch,
            flags,
        })
    }
}

#[cfg(test)]
mod tests {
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
        assert_eq!(r, Err(HillError::SingularContraction { l_ce: 0.09, l_mtc: 0.27 }));
    }
}
