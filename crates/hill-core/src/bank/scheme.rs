//! One sub-step of the bank's scheme (see the module docs of [`super`]), written once for
//! every coefficient type: `f64` (one muscle) and lanes (a chunk of muscles, through the
//! batch kernel's dispatch). The two stages' evaluations are the model's generic evaluation
//! on dual numbers, which give `l̇_CE` with its exact derivatives in the same pass.

use crate::constants::Consts;
use crate::contraction::evaluation::{Input, evaluate, valid};
use crate::contraction::{FlagMasks, ModelVariant};
use crate::numeric::dual::Dual;
use crate::numeric::real::{Coef, Real};

/// `γ = 1 − 1/√2` of the two-stage SDIRK method (the L-stable, stiffly accurate choice).
pub(super) const GAMMA: f64 = 1.0 - core::f64::consts::FRAC_1_SQRT_2;

/// Smallest admitted Newton denominator `1 − γ h J` (a locally unstable muscle is damped,
/// and flagged).
const W_FLOOR: f64 = 0.5;

/// What a sub-step needs besides `l_CE`: the MTC path at both ends and the activity.
#[derive(Debug, Clone, Copy)]
pub(super) struct Drive<C> {
    /// `l_MTC`, `l̇_MTC`, `l̈_MTC` at the start (m, m/s, m/s²).
    pub(super) start: [C; 3],
    /// `l_MTC`, `l̇_MTC` at the end (m, m/s).
    pub(super) end: [C; 2],
    /// The activity at the start and at the end for the start's `l_CE` (1).
    pub(super) q: [C; 2],
    /// `q̇` at the start (1/s).
    pub(super) q_rate: C,
    /// `∂q/∂l_CE` (1/m): Hatze's length dependence, 0 for the other activation models.
    pub(super) dq_dl: C,
}

/// The result of one sub-step.
#[derive(Debug, Clone, Copy)]
pub(super) struct Substep<C: Coef> {
    /// `l_CE` at the end (m).
    pub(super) l_ce: C,
    /// `F_MTC` at the start (N).
    pub(super) f_mtc: C,
    /// The corner cases of both evaluations.
    pub(super) flags: [FlagMasks<C::Mask>; 2],
    /// Where a safeguard acted: `[tendon gap, CE halved, unstable]`.
    pub(super) limits: [C::Mask; 3],
    /// Lanes whose inputs were outside the domain or whose evaluation was an error.
    pub(super) failed: C::Mask,
}

/// One SDIRK sub-step of length `h` from `l_CE = y` (see the module docs of [`super`]).
#[cfg_attr(not(debug_assertions), inline(always))]
pub(super) fn substep<C: Coef>(
    c: &Consts<C>,
    variant: ModelVariant,
    y: C,
    d: &Drive<C>,
    h: f64,
) -> Substep<C>
where
    Dual<C, 1>: Real<Coef = C, Mask = C::Mask>,
    Dual<C, 2>: Real<Coef = C, Mask = C::Mask>,
{
    let [l0, v0, acc0] = d.start;
    let [l1, v1] = d.end;
    let zero = y.constant(0.0);
    // Stage 1 at (t, y): f, J = ∂f/∂l_CE and f_t = ∂f/∂t in one dual evaluation.
    let x0 = Input {
        l_ce: Dual::variable(y, 0),
        l_mtc: Dual { v: l0, d: [zero, v0] },
        dot_l_mtc: Dual { v: v0, d: [zero, acc0] },
        q: Dual { v: d.q[0], d: [d.dq_dl, d.q_rate] },
    };
    let start = evaluate(c, variant, &x0);
    let [j, f_t] = start.dot_l_ce.d;
    let f = start.dot_l_ce.v;
    // The admitted range of l_CE over the sub-step.
    let gap = (l0 - y).min(c.l_see0) * 0.5;
    let (lo, hi) = (y * 0.5, l1 - gap);
    let (w0, unstable0) = denominator(h, j);
    let y1 = y + (f + f_t * (GAMMA * h)) * (GAMMA * h) / w0;
    let (y1, gap1, halved1) = clamp(y1, lo, hi);
    // Stage 2: one Newton step on g(Y) = Y − y − (1 − γ) h f₁ − γ h f(t + h, Y) from Y₁.
    let x1 = Input {
        l_ce: Dual::variable(y1, 0),
        l_mtc: Dual::lift(l1),
        dot_l_mtc: Dual::lift(v1),
        q: Dual { v: d.dq_dl.mul_add(y1 - y, d.q[1]), d: [d.dq_dl] },
    };
    let stage = evaluate(c, variant, &x1);
    let f1 = (y1 - y) / (GAMMA * h);
    let g = y1 - y - f1 * ((1.0 - GAMMA) * h) - stage.dot_l_ce.v * (GAMMA * h);
    let (w1, unstable1) = denominator(h, stage.dot_l_ce.d[0]);
    let (l_ce, gap2, halved2) = clamp(y1 - g / w1, lo, hi);
    let failed = !(valid(c, &values(&x0)) & valid(c, &values(&x1))) | start.error | stage.error;
    Substep {
        l_ce,
        f_mtc: start.f_mtc.v,
        flags: [start.flags, stage.flags],
        limits: [gap1 | gap2, halved1 | halved2, unstable0 | unstable1],
        failed,
    }
}

/// `1 − γ h J`, floored at [`W_FLOOR`], and where the floor acted.
#[cfg_attr(not(debug_assertions), inline(always))]
fn denominator<C: Coef>(h: f64, j: C) -> (C, C::Mask) {
    let w = -(j * (GAMMA * h)) + 1.0;
    let floor = w.constant(W_FLOOR);
    let unstable = w.lt(floor);
    (w.max(floor), unstable)
}

/// `x` clamped into `[lo, hi]`, and where each bound acted.
#[cfg_attr(not(debug_assertions), inline(always))]
fn clamp<C: Coef>(x: C, lo: C, hi: C) -> (C, C::Mask, C::Mask) {
    let (above, below) = (x.gt(hi), x.lt(lo));
    (C::select(above, hi, C::select(below, lo, x)), above, below & !above)
}

/// The values of a dual input.
#[cfg_attr(not(debug_assertions), inline(always))]
fn values<C: Coef, const N: usize>(x: &Input<Dual<C, N>>) -> Input<C> {
    Input { l_ce: x.l_ce.v, l_mtc: x.l_mtc.v, dot_l_mtc: x.dot_l_mtc.v, q: x.q.v }
}
