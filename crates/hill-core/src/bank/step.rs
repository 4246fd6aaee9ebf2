//! One engine step of the bank: whole chunks of muscles through the scheme on lanes (the
//! batch kernel's instruction set, chosen at run time), the rest one by one through the same
//! scheme on `f64`. A chunk whose evaluation fails (a state outside the domain at the start,
//! an unbounded root) is re-run muscle by muscle, which names the failing muscle.

use crate::batch::LaneOp;
use crate::constants::Consts;
use crate::contraction::FlagMasks;
use crate::error::HillError;
use crate::numeric::lanes::Lanes;
use crate::numeric::real::Mask;

use super::scheme::{self, Drive};
use super::{BankError, Limits, MuscleBank, Path, PathSegment, Report, State};

/// One call of [`MuscleBank::step`] (inputs checked).
pub(super) struct Step<'a, 'p, 's, 'r> {
    pub(super) bank: &'a MuscleBank,
    pub(super) dt: f64,
    pub(super) path: &'a Path<'p>,
    pub(super) u: &'a [f64],
    pub(super) state: State<'s>,
    pub(super) report: Report<'r>,
}

/// What one muscle's step reports.
#[derive(Debug, Clone, Copy)]
struct Outcome {
    l_ce: f64,
    act: f64,
    f_mtc: f64,
    flags: u8,
    limits: u8,
}

impl LaneOp for Step<'_, '_, '_, '_> {
    type Output = Result<(), BankError>;

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn run<L: Lanes>(mut self, t: L::Token) -> Self::Output {
        let n = self.bank.len();
        let full = n - n % L::LANES;
        for i in (0..full).step_by(L::LANES) {
            match self.chunk::<L>(t, i) {
                Some(out) => {
                    for (k, o) in out.iter().enumerate().take(L::LANES) {
                        self.write(i + k, o);
                    }
                }
                None => (i..i + L::LANES).try_for_each(|j| self.one(j))?,
            }
        }
        (full..n).try_for_each(|j| self.one(j))
    }

    fn scalar(mut self) -> Self::Output {
        (0..self.bank.len()).try_for_each(|j| self.one(j))
    }
}

impl Step<'_, '_, '_, '_> {
    /// The drive of muscle `i` over the sub-step `[t, t + h]` of its path, with the
    /// activation state `act` at `t` and `l_CE = l_ce`; and the activation state at `t + h`.
    fn drive(
        &self,
        i: usize,
        seg: &PathSegment,
        t: f64,
        h: f64,
        l_ce: f64,
        act: f64,
    ) -> Result<(Drive<f64>, f64), HillError> {
        let (m, a) = self.bank.muscle(i);
        let (q_0, l_opt) = (m.params().q_0, m.params().l_ce_opt);
        let u = self.u[i];
        let act_end = a.relax(u, act, h);
        let (l0, v0, acc0) = seg.at_with_acceleration(t);
        let (l1, v1) = seg.at(t + h);
        let q0 = a.activity(u, act, l_ce, q_0, l_opt)?;
        let q1 = a.activity(u, act_end, l_ce, q_0, l_opt)?;
        let (dq_dact, dq_dl) = a.activity_slopes(act, l_ce, q_0, l_opt)?;
        let drive = Drive {
            start: [l0, v0, acc0],
            end: [l1, v1],
            q: [q0, q1],
            q_rate: dq_dact * a.rate(u, act),
            dq_dl,
        };
        Ok((drive, act_end))
    }

    /// Step muscle `i` alone (the scheme on `f64`) and write its state and report.
    fn one(&mut self, i: usize) -> Result<(), BankError> {
        let at = |error| BankError { index: i, error };
        let out = self.advance_one(i).map_err(at)?;
        self.write(i, &out);
        Ok(())
    }

    /// The step of muscle `i` on `f64`.
    fn advance_one(&self, i: usize) -> Result<Outcome, HillError> {
        let bank = self.bank;
        let (m, _) = bank.muscle(i);
        let seg = self.path.segment(i, self.dt);
        let h = self.dt / bank.substeps() as f64;
        let (mut l_ce, mut act) = (self.state.l_ce[i], self.state.act[i]);
        let mut out = Outcome { l_ce, act, f_mtc: 0.0, flags: 0, limits: 0 };
        for k in 0..bank.substeps() {
            let t = h * k as f64;
            let (drive, act_end) = self.drive(i, &seg, t, h, l_ce, act)?;
            let s = scheme::substep(m.consts(), bank.variant(), l_ce, &drive, h);
            if s.failed {
                return Err(self.stage_error(i, l_ce, act, &drive));
            }
            if k == 0 {
                out.f_mtc = s.f_mtc;
            }
            out.flags |= s.flags[0].scalar().bits() | s.flags[1].scalar().bits();
            out.limits |= limit_bits(&s.limits);
            (l_ce, act) = (s.l_ce, act_end);
        }
        (out.l_ce, out.act) = (l_ce, act);
        Ok(out)
    }

    /// The error of a failed scalar sub-step (the cold path): the start state's input, or
    /// else the model's error at it.
    #[cold]
    fn stage_error(&self, i: usize, l_ce: f64, act: f64, d: &Drive<f64>) -> HillError {
        let (m, _) = self.bank.muscle(i);
        let input = self.bank.input(i, l_ce, d.start[0], d.start[1], self.u[i], act);
        match input.and_then(|x| m.evaluate_with_jacobian(self.bank.variant(), &x).map(|_| x)) {
            Err(e) => e,
            // The start is fine: the second stage (clamped inside the domain) failed.
            Ok(x) => HillError::NonFiniteOutput {
                name: "dot_l_CE",
                l_ce: x.l_ce,
                l_mtc: d.end[0],
                dot_l_mtc: d.end[1],
                q: d.q[1],
            },
        }
    }

    /// Step the muscles `i..i + L` on lanes; `None` when a lane fails (nothing written).
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn chunk<L: Lanes>(&self, t: L::Token, i: usize) -> Option<[Outcome; 8]> {
        let bank = self.bank;
        let c = Consts::<L>::gather(t, |k| bank.muscle(i + k).0.consts());
        let h = self.dt / bank.substeps() as f64;
        let mut out = [Outcome { l_ce: 0.0, act: 0.0, f_mtc: 0.0, flags: 0, limits: 0 }; 8];
        let segs: [PathSegment; 8] =
            core::array::from_fn(|k| self.path.segment((i + k).min(bank.len() - 1), self.dt));
        for (k, o) in out.iter_mut().enumerate().take(L::LANES) {
            (o.l_ce, o.act) = (self.state.l_ce[i + k], self.state.act[i + k]);
        }
        for step in 0..bank.substeps() {
            let t0 = h * step as f64;
            let mut drives =
                [Drive { start: [0.0; 3], end: [0.0; 2], q: [0.0; 2], q_rate: 0.0, dq_dl: 0.0 }; 8];
            let mut act_end = [0.0; 8];
            for k in 0..L::LANES {
                let (d, a) = self.drive(i + k, &segs[k], t0, h, out[k].l_ce, out[k].act).ok()?;
                (drives[k], act_end[k]) = (d, a);
            }
            let lanes = |f: fn(&Drive<f64>) -> f64| L::from_fn(t, |k| f(&drives[k]));
            let drive = Drive {
                start: [lanes(|d| d.start[0]), lanes(|d| d.start[1]), lanes(|d| d.start[2])],
                end: [lanes(|d| d.end[0]), lanes(|d| d.end[1])],
                q: [lanes(|d| d.q[0]), lanes(|d| d.q[1])],
                q_rate: lanes(|d| d.q_rate),
                dq_dl: lanes(|d| d.dq_dl),
            };
            let y = L::from_fn(t, |k| out[k].l_ce);
            let s = scheme::substep(&c, bank.variant(), y, &drive, h);
            if s.failed.any() {
                return None;
            }
            let flags = [s.flags[0].lanes(), s.flags[1].lanes()];
            let limits = [s.limits[0].lanes(), s.limits[1].lanes(), s.limits[2].lanes()];
            for (k, o) in out.iter_mut().enumerate().take(L::LANES) {
                if step == 0 {
                    o.f_mtc = s.f_mtc.lane(k);
                }
                o.flags |= FlagMasks::<L::Mask>::lane(&flags[0], k)
                    | FlagMasks::<L::Mask>::lane(&flags[1], k);
                o.limits |= lane_limit_bits(&limits, k);
                (o.l_ce, o.act) = (s.l_ce.lane(k), act_end[k]);
            }
        }
        Some(out)
    }

    /// Write muscle `i`'s outcome.
    fn write(&mut self, i: usize, o: &Outcome) {
        self.state.l_ce[i] = o.l_ce;
        self.state.act[i] = o.act;
        if let Some(c) = self.report.f_mtc.as_deref_mut() {
            c[i] = o.f_mtc;
        }
        if let Some(c) = self.report.flags.as_deref_mut() {
            c[i] = o.flags;
        }
        if let Some(c) = self.report.limits.as_deref_mut() {
            c[i] = o.limits;
        }
    }
}

/// The [`Limits`] bits of a scalar sub-step's safeguards.
fn limit_bits(m: &[bool; 3]) -> u8 {
    let names = [Limits::TENDON_GAP, Limits::CE_HALVED, Limits::UNSTABLE];
    names.iter().zip(m).fold(0, |b, (l, &on)| if on { b | l.bits() } else { b })
}

/// The [`Limits`] bits of lane `k` of a lane sub-step's safeguards.
fn lane_limit_bits(m: &[u64; 3], k: usize) -> u8 {
    limit_bits(&m.map(|bits| (bits >> k) & 1 == 1))
}
