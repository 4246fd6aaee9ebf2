//! One evaluation of the MTC (docs/reference/model.md, "Evaluation order"), written once for
//! every number type: the elements — force–length (Eq. 2), PEE (Eq. 12), SEE (Eq. 14) —,
//! the contraction dynamics (Eq. 16–19) on the concentric (Eq. 3) and, for the 2014 model,
//! the eccentric (Eq. 8) hyperbola, and `l̇_CE` with the element forces and `F_MTC`
//! ([`evaluate`]); the input check as a mask ([`valid`]); and the scalar API on top of
//! them, [`Muscle::evaluate`], which turns masks into typed errors and flags.

use crate::constants::Consts;
use crate::elements::force_length::isometric;
use crate::elements::force_velocity::{ce_force, concentric_hill, eccentric_hill, select_hill};
use crate::elements::parallel_elastic::pee;
use crate::elements::serial_damping::sde;
use crate::elements::serial_elastic::see;
use crate::error::{Allowed, HillError};
use crate::numeric::real::{Mask, Real};
use crate::params::Muscle;

use super::flags::FlagMasks;
use super::quadratic::{ForceBalance, Quadratic, Root};
use super::{Branch, ModelVariant, MtcInput, MtcOutput, real_outputs};

/// The inputs of one evaluation in the number type `R`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Input<R> {
    /// `l_CE` (m).
    pub(crate) l_ce: R,
    /// `l_MTC` (m).
    pub(crate) l_mtc: R,
    /// `l̇_MTC` (m/s).
    pub(crate) dot_l_mtc: R,
    /// `q` (1).
    pub(crate) q: R,
}

macro_rules! define_evaluation {
    ($([$f:ident, $col:ident, $name:literal, $unit:literal, $doc:literal])*) => {
        /// Everything one evaluation computes, in the number type `R`, with its corner cases
        /// as masks (see [`FlagMasks`]) and the lanes whose result is an error.
        #[derive(Debug, Clone, Copy)]
        pub(crate) struct Evaluation<R: Real> {
            $(
                #[doc = $doc]
                pub(crate) $f: R,
            )*
            /// Lanes on the eccentric hyperbola.
            pub(crate) eccentric: R::Mask,
            /// The corner cases met.
            pub(crate) flags: FlagMasks<R::Mask>,
            /// The root that decided `l̇_CE` (for error messages).
            pub(crate) root: Root<R>,
            /// Lanes whose result is an error (an overflowing discriminant, an unbounded root,
            /// a non-finite force).
            pub(crate) error: R::Mask,
        }

        impl<R: Real<Coef = f64, Mask = bool>> Evaluation<R> {
            /// The outputs of a scalar evaluation (of its values, for dual numbers).
            #[cfg_attr(not(debug_assertions), inline(always))]
            pub(crate) fn output(&self) -> MtcOutput {
                MtcOutput {
                    $($f: self.$f.value(),)*
                    branch: if self.eccentric { Branch::Eccentric } else { Branch::Concentric },
                    flags: self.flags.scalar(),
                }
            }
        }
    };
}
real_outputs!(define_evaluation!());

/// The input check of [`Muscle::check_input`] as a mask: finite inputs, `0 < l_CE < l_MTC`,
/// `q ∈ [q_0, 1]`.
#[cfg_attr(not(debug_assertions), inline(always))]
pub(crate) fn valid<R: Real>(c: &Consts<R::Coef>, x: &Input<R>) -> R::Mask {
    // NaN fails every comparison; a finite l_MTC bounds l_CE from above.
    let zero = x.l_ce.constant(0.0);
    x.l_ce.gt(zero)
        & x.l_ce.lt(x.l_mtc)
        & x.l_mtc.is_finite()
        & x.dot_l_mtc.is_finite()
        & x.q.ge(R::lift(c.q_0))
        & x.q.le(x.q.constant(1.0))
}

/// Evaluate the MTC once (docs/reference/model.md, steps 1–10) for inputs that passed
/// [`valid`].
#[cfg_attr(not(debug_assertions), inline(always))]
pub(crate) fn evaluate<R: Real>(
    c: &Consts<R::Coef>,
    variant: ModelVariant,
    x: &Input<R>,
) -> Evaluation<R> {
    let zero = x.l_ce.constant(0.0);
    let f_isom = isometric(c, x.l_ce);
    let f_pee = pee(c, x.l_ce);
    let l_see = (x.l_mtc - x.l_ce).abs();
    let f_see = see(c, l_see);
    let fb = ForceBalance::new(c, f_isom, f_pee, f_see, x.q);
    let conc = concentric_hill(c, x.l_ce, f_isom, x.q);
    let rc = Quadratic::new(c, conc, &fb, x.dot_l_mtc).root(-1.0);
    let mut flags = FlagMasks::concentric(&rc);
    let mut error = rc.disc_overflow() | rc.unbounded();
    let (mut hill, mut root, mut eccentric) = (conc, rc, zero.lt(zero));
    // The eccentric pass, Eq. 8–11, where the concentric root is > 0 in the 2014 model.
    if variant == ModelVariant::Haeufle2014 {
        eccentric = rc.value.gt(zero);
        if eccentric.any() {
            let he = eccentric_hill(c, conc, f_isom, x.q);
            let re = Quadratic::new(c, he, &fb, x.dot_l_mtc).root(1.0);
            error = error | (eccentric & (re.disc_overflow() | re.unbounded()));
            flags.add_eccentric(eccentric, &re);
            hill = select_hill(eccentric, he, conc);
            root = select_root(eccentric, re, rc);
        }
    }
    let dot_l_ce = root.value;
    let f_ce = ce_force(c, hill, f_isom, x.q, dot_l_ce);
    let f_sde = sde(c, f_ce, f_pee, x.dot_l_mtc, dot_l_ce);
    let f_mtc = f_see + f_sde;
    let finite = f_mtc.value().is_finite() & f_ce.value().is_finite() & f_pee.value().is_finite();
    flags.add_physical(f_ce.lt(zero) | f_mtc.lt(zero), l_see.le(R::lift(c.l_see0)), f_isom);
    Evaluation {
        dot_l_ce,
        f_mtc,
        f_see,
        f_pee,
        f_isom,
        f_ce,
        f_sde,
        eccentric,
        flags,
        root,
        error: error | !finite,
    }
}

/// Per lane the root of `m` or of `other`.
#[cfg_attr(not(debug_assertions), inline(always))]
fn select_root<R: Real>(m: R::Mask, a: Root<R>, b: Root<R>) -> Root<R> {
    Root {
        value: R::select(m, a.value, b.value),
        disc: R::select(m, a.disc, b.disc),
        c2: R::select(m, a.c2, b.c2),
        c1: R::select(m, a.c1, b.c1),
        clamped: (m & a.clamped) | (!m & b.clamped),
        c2_small: (m & a.c2_small) | (!m & b.c2_small),
    }
}

impl Muscle {
    /// Check the inputs of one evaluation (docs/reference/model.md) against this muscle's `q_0`.
    ///
    /// # Errors
    /// [`HillError::InvalidInput`] naming the first offending quantity: non-finite
    /// values, `l_CE ≤ 0`, `l_MTC ≤ 0`, `l_CE ≥ l_MTC`, `q ∉ [q_0, 1]`.
    #[inline]
    pub fn check_input(&self, input: &MtcInput) -> Result<(), HillError> {
        if valid(self.consts(), &Input::from(*input)) { Ok(()) } else { self.input_error(input) }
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

    /// Evaluate the MTC once: `l̇_CE`, `F_MTC` and every element force
    /// (docs/reference/model.md, steps 1–10).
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
    /// assert!((out.f_mtc - 699.66).abs() < 0.01);   // docs/reference/model.md reference value
    /// assert!(out.dot_l_ce.abs() < 1e-9);
    /// # Ok::<(), hill_core::HillError>(())
    /// ```
    pub fn evaluate(
        &self,
        variant: ModelVariant,
        input: &MtcInput,
    ) -> Result<MtcOutput, HillError> {
        self.check_input(input)?;
        let e = evaluate(self.consts(), variant, &Input::from(*input));
        if e.error {
            return Err(evaluation_error(&e, input));
        }
        Ok(e.output())
    }
}

impl From<MtcInput> for Input<f64> {
    #[inline(always)]
    fn from(x: MtcInput) -> Self {
        Input { l_ce: x.l_ce, l_mtc: x.l_mtc, dot_l_mtc: x.dot_l_mtc, q: x.q }
    }
}

/// The error of a failed scalar evaluation (the cold path of [`Muscle::evaluate`]): an
/// overflowing discriminant or a non-finite force is [`HillError::NonFiniteOutput`]
/// naming it, an unbounded root [`HillError::SingularContraction`] with its coefficients.
#[cold]
pub(crate) fn evaluation_error<R: Real<Coef = f64, Mask = bool>>(
    e: &Evaluation<R>,
    input: &MtcInput,
) -> HillError {
    let MtcInput { l_ce, l_mtc, dot_l_mtc, q } = *input;
    let non_finite = |name| HillError::NonFiniteOutput { name, l_ce, l_mtc, dot_l_mtc, q };
    let r = &e.root;
    if !r.disc.value().is_finite() {
        return non_finite("C_1^2 - 4 C_2 C_0");
    }
    if !(r.clamped || r.value.value().is_finite()) {
        return HillError::SingularContraction { l_ce, l_mtc, c2: r.c2.value(), c1: r.c1.value() };
    }
    let outputs = [("F_MTC", e.f_mtc), ("F_CE", e.f_ce), ("F_PEE", e.f_pee)];
    let name = outputs.iter().find(|(_, v)| !v.value().is_finite()).map_or("F_MTC", |(n, _)| n);
    non_finite(name)
}
