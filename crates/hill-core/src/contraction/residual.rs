//! The implicit residual form of the contraction dynamics (as Moco's DeGroote muscle
//! offers): the force balance of Eq. 1, `R = F_SEE + F_SDE − F_CE − F_PEE` (N), as a
//! function of `(l_CE, l̇_CE, l_MTC, l̇_MTC, q)` with `l̇_CE` a free variable, and its
//! exact gradient from the same equations on dual numbers. Collocation solvers impose
//! `R = 0` instead of solving Eq. 16; at the `l̇_CE` of [`Muscle::evaluate`] `R` vanishes.

use crate::constants::Consts;
use crate::elements::force_length::isometric;
use crate::elements::force_velocity::{ce_force, concentric_hill, eccentric_hill, select_hill};
use crate::elements::parallel_elastic::pee;
use crate::elements::serial_damping::sde;
use crate::elements::serial_elastic::see;
use crate::error::{Allowed, HillError};
use crate::numeric::dual::Dual;
use crate::numeric::real::Real;
use crate::params::Muscle;

use super::evaluation::Input;
use super::jacobian::Kinks;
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

/// `R = F_SEE + F_SDE − F_CE − F_PEE` (N) at a given `l̇_CE` for any number type, with the
/// hyperbola of `F_CE`.
#[cfg_attr(not(debug_assertions), inline(always))]
pub(crate) fn residual<R: Real>(
    c: &Consts<R::Coef>,
    variant: ModelVariant,
    x: &Input<R>,
    dot_l_ce: R,
) -> (R, R::Mask) {
    let zero = dot_l_ce.constant(0.0);
    let eccentric =
        if variant == ModelVariant::Haeufle2014 { dot_l_ce.gt(zero) } else { zero.lt(zero) };
    let f_isom = isometric(c, x.l_ce);
    let conc = concentric_hill(c, x.l_ce, f_isom, x.q);
    let hill = select_hill(eccentric, eccentric_hill(c, conc, f_isom, x.q), conc);
    let f_pee = pee(c, x.l_ce);
    let f_see = see(c, (x.l_mtc - x.l_ce).abs());
    let f_ce = ce_force(c, hill, f_isom, x.q, dot_l_ce);
    let f_sde = sde(c, f_ce, f_pee, x.dot_l_mtc, dot_l_ce);
    (f_see + f_sde - f_ce - f_pee, eccentric)
}

impl Muscle {
    /// Return the force-balance residual `R = F_SEE + F_SDE − F_CE − F_PEE` (N) at a given
    /// `l̇_CE`, with its gradient: the implicit form of the contraction dynamics (Eq. 1)
    /// for collocation solvers that treat `l̇_CE` as a variable.
    ///
    /// `F_CE` is on the eccentric hyperbola (Eq. 8, 10–11) for `l̇_CE > 0` in
    /// [`ModelVariant::Haeufle2014`], on the concentric one (Eq. 3) otherwise; `F_SDE` is
    /// Eq. 13 at this `l̇_CE`. `R = 0` at the `l̇_CE` of [`Muscle::evaluate`] (to round-off).
    /// The gradient comes from the same equations run on dual numbers.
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
        self.check_input(&MtcInput { l_ce, l_mtc, dot_l_mtc, q })?;
        HillError::check_input("dot_l_CE", v, Allowed::Finite)?;
        let x = Input {
            l_ce: Dual::<f64, 5>::variable(l_ce, 0),
            l_mtc: Dual::variable(l_mtc, 2),
            dot_l_mtc: Dual::variable(dot_l_mtc, 3),
            q: Dual::variable(q, 4),
        };
        let (r, eccentric) = residual(self.consts(), variant, &x, Dual::variable(v, 1));
        if r.v.is_finite() && r.d.iter().all(|g| g.is_finite()) {
            let branch = if eccentric { Branch::Eccentric } else { Branch::Concentric };
            let kinks = Kinks::near(self, variant, l_ce, l_mtc - l_ce, v);
            Ok(Residual { value: r.v, gradient: r.d, branch, kinks })
        } else {
            Err(HillError::NonFiniteOutput { name: "R", l_ce, l_mtc, dot_l_mtc, q })
        }
    }
}
