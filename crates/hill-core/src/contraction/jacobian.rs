//! Exact derivatives of one MTC evaluation: the Jacobian of `l̇_CE`, `F_MTC`, `F_SEE`
//! and `F_CE` with respect to the inputs `(l_CE, l_MTC, l̇_MTC, q)` by implicit
//! differentiation of Eq. 16, and the implicit residual form of the force balance (Eq. 1).
//!
//! Eq. 16 is the force balance multiplied by the pole distance of the hyperbola:
//!
//! ```text
//! C_2 v² + C_1 v + C_0 = (l_CE,opt B − v) · R(v),   R = F_SEE + F_SDE − F_CE − F_PEE
//! ```
//!
//! (multiply `R` by `l_CE,opt B − v` and collect powers of `v = l̇_CE`: the coefficients are
//! those of Eq. 17–18). At a root `R = 0`, so the implicit derivative of the quadratic,
//! `∂v = −(∂C_2 v² + ∂C_1 v + ∂C_0)/(2 C_2 v + C_1)`, equals `∂v = −∂_x R / ∂_v R`
//! exactly. That second form is the one evaluated: it needs only the element slopes at
//! fixed `v` (each beside its element's equation), which [`Muscle::residual`] shares
//! (`residual.rs`).
//! The slopes run through every element and both branches, including the eccentric
//! parameters `A_rel,e`, `B_rel,e` of Eq. 10–11 that depend on `F_isom(l_CE)` and `q`.
//!
//! Non-smooth points are stated, not hidden: at `l̇_CE = 0` (branch switch), `l_CE = l_CE,opt`
//! (limb switch), `l_CE = l_PEE,0`, `l_SEE = l_SEE,0` and `l_SEE = l_SEE,nll` the returned
//! derivative is the one-sided derivative of the piece the value uses, and [`Kinks`] flags
//! a state within [`KINK_TOLERANCE`] of such a point. Powers are differentiated in closed
//! form (`d(x√x)/dx = 1.5 √x`), so `x = 0` never gives `0 · ∞`.

use crate::elements::force_velocity::{self, HillParameters, HillSlopes};
use crate::elements::{force_length, parallel_elastic, serial_damping, serial_elastic};
use crate::error::HillError;
use crate::numeric::math;
use crate::params::Muscle;

use super::{Branch, Flags, ModelVariant, MtcInput, MtcOutput};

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

/// Element forces of one state and their partials at fixed `l̇_CE`.
///
/// Rows are over `(l_CE, l_MTC, l̇_MTC, q, l̇_CE)`; the elastic forces do not depend on the
/// last entry.
pub(super) struct Partials {
    pub(super) f_see: [f64; 4],
    pub(super) f_pee: [f64; 4],
    pub(super) f_ce: [f64; 5],
    pub(super) f_sde: [f64; 5],
}

impl Partials {
    /// `∂R/∂x_k` for `k < 4` and `∂R/∂l̇_CE` at `k = 4`.
    #[inline(always)]
    pub(super) fn residual(&self, k: usize) -> f64 {
        let elastic = if k < 4 { self.f_see[k] - self.f_pee[k] } else { 0.0 };
        elastic + self.f_sde[k] - self.f_ce[k]
    }
}

/// The forces of one state at a given `l̇_CE` (N), and the hyperbola used.
#[derive(Debug, Clone, Copy)]
pub(super) struct Forces {
    pub(super) f_isom: f64,
    pub(super) f_pee: f64,
    pub(super) f_see: f64,
    pub(super) f_ce: f64,
    pub(super) branch: Branch,
}

impl Muscle {
    /// The element partials at fixed `dot_l_ce` (every input checked by the caller).
    #[inline]
    pub(super) fn partials(&self, input: &MtcInput, forces: &Forces, dot_l_ce: f64) -> Partials {
        let MtcInput { l_ce, l_mtc, dot_l_mtc, q } = *input;
        let Forces { f_isom, f_pee, f_ce, branch, .. } = *forces;
        let d_f_isom = force_length::slope(self, l_ce, f_isom);
        let k_pee = parallel_elastic::stiffness(self, l_ce);
        // l_SEE = |l_MTC − l_CE| = l_MTC − l_CE for valid inputs (l_CE < l_MTC).
        let k_see = serial_elastic::stiffness(self, l_mtc - l_ce);
        let conc = force_velocity::concentric(self, l_ce, f_isom, q);
        let conc_slopes = force_velocity::concentric_slopes(self, l_ce, f_isom, d_f_isom, q);
        let (hill, slopes): (HillParameters, HillSlopes) = match branch {
            Branch::Concentric => (conc, conc_slopes),
            Branch::Eccentric => (
                force_velocity::eccentric(self, conc, f_isom, q),
                force_velocity::eccentric_slopes(self, conc, conc_slopes, f_isom, d_f_isom, q),
            ),
        };
        let [ce_l, ce_q, ce_v] =
            force_velocity::force_slopes(self, hill, slopes, f_isom, d_f_isom, q, dot_l_ce);
        let [sde_f, sde_mtc, sde_v] =
            serial_damping::slopes(self, f_ce, f_pee, dot_l_mtc, dot_l_ce);
        Partials {
            f_see: [-k_see, k_see, 0.0, 0.0],
            f_pee: [k_pee, 0.0, 0.0, 0.0],
            f_ce: [ce_l, 0.0, 0.0, ce_q, ce_v],
            f_sde: [sde_f * (ce_l + k_pee), 0.0, sde_mtc, sde_f * ce_q, sde_f * ce_v + sde_v],
        }
    }

    /// Evaluate the MTC once and differentiate it: [`Muscle::evaluate`]'s outputs and the
    /// rows of `∂l̇_CE`, `∂F_MTC`, `∂F_SEE`, `∂F_CE` with respect to `(l_CE, l_MTC, l̇_MTC, q)`.
    ///
    /// ```text
    /// ∂l̇_CE = −∂_x R / ∂_v R           (implicit differentiation of Eq. 16 at its root)
    /// ∂F    = ∂_x F + ∂_v F · ∂l̇_CE    (F = F_CE, F_SDE; F_MTC = F_SEE + F_SDE)
    /// ```
    /// evaluated as `∂F_MTC = (c_v ∂_x M − m_v ∂_x C)/(c_v − m_v)` with `M = F_SEE + F_SDE`,
    /// `C = F_CE + F_PEE`, `m_v = ∂_v M`, `c_v = ∂_v C > 0` (equal by the balance `M = C`; for the
    /// usual `m_v ≤ 0` a weighted mean of both sides, without cancellation),
    /// and `∂F_CE = ∂F_MTC − ∂F_PEE`.
    /// Where the authors' code clamps `l̇_CE` to 0 (negative discriminant, see [`Flags`]),
    /// `l̇_CE` is locally constant and its row is zero.
    ///
    /// # Errors
    /// As [`Muscle::evaluate`]; [`HillError::NonFiniteOutput`] naming `d_dot_l_CE` when a
    /// partial is not finite (a double root, `∂_v R = 0`, or an exponent `ν < 1` at its
    /// zero stretch, where the slope is infinite).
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
        let out = self.evaluate(variant, input)?;
        let forces = Forces {
            f_isom: out.f_isom,
            f_pee: out.f_pee,
            f_see: out.f_see,
            f_ce: out.f_ce,
            branch: out.branch,
        };
        let v = out.dot_l_ce;
        let p = self.partials(input, &forces, v);
        let clamped =
            Flags::CONCENTRIC_DISCRIMINANT_CLAMPED | Flags::ECCENTRIC_DISCRIMINANT_CLAMPED;
        let r_v = p.residual(4);
        let mut jac = MtcJacobian {
            d_dot_l_ce: [0.0; 4],
            d_f_mtc: [0.0; 4],
            d_f_see: p.f_see,
            d_f_ce: [0.0; 4],
            kinks: Kinks::near(self, variant, input.l_ce, input.l_mtc - input.l_ce, v),
        };
        let locally_constant = out.flags.bits() & clamped.bits() != 0;
        // The balance F_SEE + F_SDE = F_CE + F_PEE holds along the solution, so ∂F_MTC is the
        // weighted mean (c_v ∂_x M + |m_v| ∂_x C)/(c_v + |m_v|) of the two sides' partials:
        // free of the cancellation in ∂_x M + m_v ∂l̇_CE (a soft CE at low q).
        let (m_v, c_v) = (p.f_sde[4], p.f_ce[4]);
        for k in 0..4 {
            let m_x = p.f_see[k] + p.f_sde[k];
            if locally_constant {
                jac.d_f_ce[k] = p.f_ce[k];
                jac.d_f_mtc[k] = m_x;
            } else {
                let c_x = p.f_ce[k] + p.f_pee[k];
                jac.d_dot_l_ce[k] = -p.residual(k) / r_v;
                jac.d_f_mtc[k] = (c_v * m_x - m_v * c_x) / (c_v - m_v);
                jac.d_f_ce[k] = jac.d_f_mtc[k] - p.f_pee[k];
            }
        }
        let rows = [jac.d_dot_l_ce, jac.d_f_mtc, jac.d_f_ce];
        if rows.iter().flatten().all(|d| d.is_finite()) {
            Ok((out, jac))
        } else {
            let MtcInput { l_ce, l_mtc, dot_l_mtc, q } = *input;
            Err(HillError::NonFiniteOutput { name: "d_dot_l_CE", l_ce, l_mtc, dot_l_mtc, q })
        }
    }
}
