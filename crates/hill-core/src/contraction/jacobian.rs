//! Exact derivatives of one MTC evaluation: the Jacobian of `l̇_CE`, `F_MTC`, `F_SEE`
//! and `F_CE` with respect to the inputs `(l_CE, l_MTC, l̇_MTC, q)`, from the model's own
//! equations run on forward-mode dual numbers (`numeric::dual`): every element, both
//! hyperbolas, the eccentric parameters of Eq. 10–11 that depend on `F_isom(l_CE)` and `q`,
//! and the root of Eq. 19 itself are differentiated as they are evaluated.
//!
//! Non-smooth points are stated, not hidden: at `l̇_CE = 0` (branch switch), `l_CE = l_CE,opt`
//! (limb switch), `l_CE = l_PEE,0`, `l_SEE = l_SEE,0` and `l_SEE = l_SEE,nll` the returned
//! derivative is the one-sided derivative of the piece the value uses (a select takes the
//! derivative of the side it takes), and [`Kinks`] flags a state within [`KINK_TOLERANCE`]
//! of such a point. Powers are differentiated in closed form (`d(x√x)/dx = 1.5 √x`), so
//! `x = 0` never gives `0 · ∞`. Where the authors' code clamps `l̇_CE` to 0 (negative
//! discriminant, see [`Flags`](super::Flags)), `l̇_CE` is locally constant and its row is zero.

use crate::error::HillError;
use crate::numeric::dual::Dual;
use crate::numeric::math;
use crate::numeric::real::Coef;
use crate::params::Muscle;

use super::evaluation::{Input, evaluate, evaluation_error};
use super::{ModelVariant, MtcInput, MtcOutput};

/// Relative distance to a non-smooth point below which [`Kinks`] flags it.
///
/// Scales: `l_CE,opt` for the limb switch, `l_PEE,0` for the PEE, `l_SEE,0` for both SEE
/// points, `l_CE,opt B_rel,0` (m/s) for the branch switch at `l̇_CE = 0`. A finite-difference
/// step larger than this times the scale may straddle the point.
pub const KINK_TOLERANCE: f64 = 1e-8;

/// The non-smooth points of the model a state lies close to (a bit set).
///
/// The derivative returned there is the one-sided derivative of the piece the value uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Kinks(u8);

impl Kinks {
    /// Near no non-smooth point.
    pub const NONE: Kinks = Kinks(0);
    /// `l̇_CE ≈ 0` in [`ModelVariant::Haeufle2014`]: concentric ↔ eccentric (slope ratio `S_e`, Eq. 9).
    pub const BRANCH_SWITCH: Kinks = Kinks(1);
    /// `l_CE ≈ l_CE,opt`: ascending ↔ descending limb of Eq. 2 (and `L_A` of Eq. 4–5).
    pub const LIMB_SWITCH: Kinks = Kinks(2);
    /// `l_CE ≈ l_PEE,0`: the PEE becomes taut (Eq. 12).
    pub const PEE_SLACK: Kinks = Kinks(4);
    /// `l_SEE ≈ l_SEE,0`: the SEE becomes taut (Eq. 14).
    pub const SEE_SLACK: Kinks = Kinks(8);
    /// `l_SEE ≈ l_SEE,nll`: the SEE turns linear (Eq. 14).
    pub const SEE_LINEAR: Kinks = Kinks(16);

    const NAMED: [(Kinks, &'static str); 5] = [
        (Kinks::BRANCH_SWITCH, "branch_switch"),
        (Kinks::LIMB_SWITCH, "limb_switch"),
        (Kinks::PEE_SLACK, "pee_slack"),
        (Kinks::SEE_SLACK, "see_slack"),
        (Kinks::SEE_LINEAR, "see_linear"),
    ];

    /// Flag the kinks of `m` within [`KINK_TOLERANCE`] of the state `(l_CE, l_SEE, l̇_CE)`.
    pub fn near(m: &Muscle, variant: ModelVariant, l_ce: f64, l_see: f64, dot_l_ce: f64) -> Self {
        let p = m.params();
        let close = |x: f64, at: f64, scale: f64| math::abs(x - at) <= KINK_TOLERANCE * scale;
        let mut k = Kinks::NONE;
        let v_scale = p.l_ce_opt * p.b_rel0;
        if variant == ModelVariant::Haeufle2014 && close(dot_l_ce, 0.0, v_scale) {
            k |= Kinks::BRANCH_SWITCH;
        }
        if close(l_ce, p.l_ce_opt, p.l_ce_opt) {
            k |= Kinks::LIMB_SWITCH;
        }
        if close(l_ce, m.l_pee0(), m.l_pee0()) {
            k |= Kinks::PEE_SLACK;
        }
        if close(l_see, p.l_see0, p.l_see0) {
            k |= Kinks::SEE_SLACK;
        }
        if close(l_see, m.l_see_nll(), p.l_see0) {
            k |= Kinks::SEE_LINEAR;
        }
        k
    }
}

super::flags::named_bits!(Kinks, 0x1f, "kink");

/// The partial derivatives of one evaluation: one row of 4 partials per output.
///
/// Every row is `[∂/∂l_CE, ∂/∂l_MTC, ∂/∂l̇_MTC, ∂/∂q]` ([`MtcJacobian::WRT`]); units are the
/// output's unit over the input's (e.g. `∂F_MTC/∂l_CE` in N/m, `∂l̇_CE/∂l̇_MTC` in 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MtcJacobian {
    /// Row of `l̇_CE` (m/s), Eq. 19.
    pub d_dot_l_ce: [f64; 4],
    /// Row of `F_MTC` (N).
    pub d_f_mtc: [f64; 4],
    /// Row of `F_SEE` (N), Eq. 14.
    pub d_f_see: [f64; 4],
    /// Row of `F_CE` (N), Eq. 3 / 8.
    pub d_f_ce: [f64; 4],
    /// Non-smooth points within [`KINK_TOLERANCE`]: the rows are one-sided there.
    pub kinks: Kinks,
}

impl MtcJacobian {
    /// Names of the inputs, in the order of every row's entries.
    pub const WRT: [&'static str; 4] = ["l_ce", "l_mtc", "dot_l_mtc", "q"];
}

impl Muscle {
    /// Evaluate the MTC once and differentiate it: [`Muscle::evaluate`]'s outputs and the
    /// rows of `∂l̇_CE`, `∂F_MTC`, `∂F_SEE`, `∂F_CE` with respect to `(l_CE, l_MTC, l̇_MTC, q)`.
    ///
    /// The outputs equal [`Muscle::evaluate`]'s bit for bit (the dual numbers' values are
    /// computed with the same operations).
    ///
    /// # Errors
    /// As [`Muscle::evaluate`]; [`HillError::NonFiniteOutput`] naming `d_dot_l_CE` when a
    /// partial is not finite (a double root, or an exponent `ν < 1` at its zero stretch,
    /// where the slope is infinite).
    ///
    /// # Examples
    /// ```
    /// use hill_core::{ModelVariant, MtcInput, MuscleParams};
    /// let m = MuscleParams::flexor_2014().validate()?;
    /// let input = MtcInput { l_ce: 0.09, l_mtc: 0.27, dot_l_mtc: 0.1, q: 0.5 };
    /// let (out, jac) = m.evaluate_with_jacobian(ModelVariant::Haeufle2014, &input)?;
    /// // A stiffer pull on the tendon lengthens the CE faster.
    /// assert!(jac.d_dot_l_ce[1] > 0.0);
    /// assert_eq!(out, m.evaluate(ModelVariant::Haeufle2014, &input)?);
    /// # Ok::<(), hill_core::HillError>(())
    /// ```
    pub fn evaluate_with_jacobian(
        &self,
        variant: ModelVariant,
        input: &MtcInput,
    ) -> Result<(MtcOutput, MtcJacobian), HillError> {
        self.check_input(input)?;
        let x =
            Input { l_ce: input.l_ce, l_mtc: input.l_mtc, dot_l_mtc: input.dot_l_mtc, q: input.q };
        let e = evaluate(self.consts(), variant, &seeded(x));
        if e.error {
            return Err(evaluation_error(&e, input));
        }
        let jac = MtcJacobian {
            d_dot_l_ce: e.dot_l_ce.d,
            d_f_mtc: e.f_mtc.d,
            d_f_see: e.f_see.d,
            d_f_ce: e.f_ce.d,
            kinks: Kinks::near(self, variant, input.l_ce, input.l_mtc - input.l_ce, e.dot_l_ce.v),
        };
        let rows = [jac.d_dot_l_ce, jac.d_f_mtc, jac.d_f_see, jac.d_f_ce];
        if rows.iter().flatten().all(|d| d.is_finite()) {
            Ok((e.output(), jac))
        } else {
            let MtcInput { l_ce, l_mtc, dot_l_mtc, q } = *input;
            Err(HillError::NonFiniteOutput { name: "d_dot_l_CE", l_ce, l_mtc, dot_l_mtc, q })
        }
    }
}

/// The inputs as the variables `(l_CE, l_MTC, l̇_MTC, q)` of a dual evaluation.
#[cfg_attr(not(debug_assertions), inline(always))]
pub(crate) fn seeded<C: Coef>(x: Input<C>) -> Input<Dual<C, 4>> {
    Input {
        l_ce: Dual::variable(x.l_ce, 0),
        l_mtc: Dual::variable(x.l_mtc, 1),
        dot_l_mtc: Dual::variable(x.dot_l_mtc, 2),
        q: Dual::variable(x.q, 3),
    }
}
