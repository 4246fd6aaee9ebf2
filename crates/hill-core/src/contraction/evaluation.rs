//! One evaluation of the MTC (model.md "Evaluation order"): check the inputs, evaluate
//! the elements — force–length (Eq. 2), PEE (Eq. 12), SEE (Eq. 14) — solve the contraction
//! dynamics (Eq. 16–19) on the concentric (Eq. 3) and, for the 2014 model, the eccentric
//! (Eq. 8) hyperbola, and return `l̇_CE` with the element forces and `F_MTC`.

use crate::elements::force_velocity;
use crate::elements::{force_length, parallel_elastic, serial_damping, serial_elastic};
use crate::error::{Allowed, HillError};
use crate::numeric::math;
use crate::params::Muscle;

use super::quadratic::{ForceBalance, Quadratic, non_finite};
use super::{Branch, Flags, ModelVariant, MtcInput, MtcOutput};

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
        if f_ce < 0.0 || f_mtc < 0.0 {
            flags |= Flags::NEGATIVE_FORCE;
        }
        if math::abs(input.l_mtc - l_ce) <= self.params().l_see0 {
            flags |= Flags::SEE_SLACK;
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
