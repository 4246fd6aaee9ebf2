//! The implicit residual form of the contraction dynamics (as Moco's DeGroote muscle
//! offers): the force balance of Eq. 1, `R = F_SEE + F_SDE − F_CE − F_PEE` (N), as a
//! function of `(l_CE, l̇_CE, l_MTC, l̇_MTC, q)` with `l̇_CE` a free variable, and its
//! exact gradient from the element slopes of `jacobian.rs`. Collocation solvers impose
//! `R = 0` instead of solving Eq. 16; at the `l̇_CE` of [`Muscle::evaluate`] `R` vanishes.

use crate::elements::{
    force_length, force_velocity, parallel_elastic, serial_damping, serial_elastic,
};
use crate::error::{Allowed, HillError};
use crate::params::Muscle;

use super::jacobian::{Forces, Kinks};
use super::{Branch, ModelVariant, MtcInput};

/// The inputs of the implicit residual form: the MTC inputs plus `l̇_CE` as a free variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResidualInput {
    /// CE length `l_CE` (m).
    pub l_ce: f64,
    /// CE velocity `l̇_CE` (m/s), the collocation variable.
    pub dot_l_ce: f64,
    /// MTC length `l_MTC` (m).
    pub l_mtc: f64,
    /// MTC velocity `l̇_MTC` (m/s).
    pub dot_l_mtc: f64,
    /// Activity `q` (1), in `[q_0, 1]`.
    pub q: f64,
}

/// The force-balance residual `R = F_SEE + F_SDE − F_CE − F_PEE` (N) and its gradient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Residual {
    /// `R` (N): zero where `l̇_CE` solves Eq. 1.
    pub value: f64,
    /// `[∂R/∂l_CE, ∂R/∂l̇_CE, ∂R/∂l_MTC, ∂R/∂l̇_MTC, ∂R/∂q]` ([`Residual::WRT`]).
    pub gradient: [f64; 5],
    /// The hyperbola of `F_CE`: eccentric for `l̇_CE > 0` in [`ModelVariant::Haeufle2014`].
    pub branch: Branch,
    /// Non-smooth points within [`KINK_TOLERANCE`](super::jacobian::KINK_TOLERANCE): the gradient is one-sided there.
    pub kinks: Kinks,
}

impl Residual {
    /// Names of the inputs, in the order of [`Residual::gradient`].
    pub const WRT: [&'static str; 5] = ["l_ce", "dot_l_ce", "l_mtc", "dot_l_mtc", "q"];
}

impl Muscle {
    /// Return the force-balance residual `R = F_SEE + F_SDE − F_CE − F_PEE` (N) at a given
    /// `l̇_CE`, with its gradient: the implicit form of the contraction dynamics (Eq. 1)
    /// for collocation solvers that treat `l̇_CE` as a variable.
    ///
    /// `F_CE` is on the eccentric hyperbola (Eq. 8, 10–11) for `l̇_CE > 0` in
    /// [`ModelVariant::Haeufle2014`], on the concentric one (Eq. 3) otherwise; `F_SDE` is
    /// Eq. 13 at this `l̇_CE`. `R = 0` exactly at the `l̇_CE` of [`Muscle::evaluate`].
    ///
    /// # Errors
    /// [`HillError::InvalidInput`] as [`Muscle::check_input`], or naming `dot_l_CE` when it is
    /// not finite; [`HillError::NonFiniteOutput`] naming `R` on the hyperbola's pole
    /// `l̇_CE = l_CE,opt B` (or a non-finite slope there).
    ///
    /// # Examples
    /// ```
    /// use hill_core::ResidualInput;
    /// use hill_core::{ModelVariant, MtcInput, MuscleParams};
    /// let m = MuscleParams::flexor_2014().validate()?;
    /// let input = MtcInput { l_ce: 0.09, l_mtc: 0.27, dot_l_mtc: -0.2, q: 0.5 };
    /// let v = m.evaluate(ModelVariant::Haeufle2014, &input)?.dot_l_ce;
    /// let r = m.residual(ModelVariant::Haeufle2014, &ResidualInput {
    ///     l_ce: 0.09, dot_l_ce: v, l_mtc: 0.27, dot_l_mtc: -0.2, q: 0.5,
    /// })?;
    /// assert!(r.value.abs() < 1e-9);
    /// # Ok::<(), hill_core::HillError>(())
    /// ```
    pub fn residual(
        &self,
        variant: ModelVariant,
        input: &ResidualInput,
    ) -> Result<Residual, HillError> {
        let ResidualInput { l_ce, dot_l_ce: v, l_mtc, dot_l_mtc, q } = *input;
        let mtc = MtcInput { l_ce, l_mtc, dot_l_mtc, q };
        self.check_input(&mtc)?;
        HillError::check_input("dot_l_CE", v, Allowed::Finite)?;
        let branch = if variant == ModelVariant::Haeufle2014 && v > 0.0 {
            Branch::Eccentric
        } else {
            Branch::Concentric
        };
        let f_isom = force_length::f_isom(self, l_ce);
        let conc = force_velocity::concentric(self, l_ce, f_isom, q);
        let hill = match branch {
            Branch::Concentric => conc,
            Branch::Eccentric => force_velocity::eccentric(self, conc, f_isom, q),
        };
        let forces = Forces {
            f_isom,
            f_pee: parallel_elastic::force(self, l_ce),
            f_see: serial_elastic::force(self, l_mtc - l_ce),
            f_ce: force_velocity::force(self, hill, f_isom, q, v),
            branch,
        };
        let f_sde = serial_damping::force(self, forces.f_ce, forces.f_pee, dot_l_mtc, v);
        let value = forces.f_see + f_sde - forces.f_ce - forces.f_pee;
        let p = self.partials(&mtc, &forces, v);
        let r = |k| p.residual(k);
        let gradient = [r(0), r(4), r(1), r(2), r(3)];
        if value.is_finite() && gradient.iter().all(|g| g.is_finite()) {
            let kinks = Kinks::near(self, variant, l_ce, l_mtc - l_ce, v);
            Ok(Residual { value, gradient, branch, kinks })
        } else {
            Err(HillError::NonFiniteOutput { name: "R", l_ce, l_mtc, dot_l_mtc, q })
        }
    }
}
