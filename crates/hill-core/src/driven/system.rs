//! The driven MTC as a [`System`] for DOPRI5: one sample interval ([`SegmentSystem`]) or
//! the whole piecewise-linear input ([`Continuous`]).

use core::cell::Cell;

use nalgebra::SVector;

use super::{DIM, DrivenModel, Inputs, Monitor};
use crate::dopri5::System;
use crate::error::HillError;

/// The linear pieces of `l_MTC(t)` and the saturated `u(t)` on one sample interval `[t_k, t_k+1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Segment {
    t0: f64,
    l0: f64,
    dl: f64,
    u0: f64,
    du: f64,
}

impl Segment {
    /// The pieces on interval `k` (`0 ≤ k < n − 1`).
    pub(crate) fn new(model: &DrivenModel, inputs: &Inputs<'_>, k: usize) -> Self {
        let (t0, t1) = (inputs.t[k], inputs.t[k + 1]);
        let h = t1 - t0;
        let (u0, u1) = (model.saturate(inputs.u[k]), model.saturate(inputs.u[k + 1]));
        let (l0, l1) = (inputs.l_mtc[k], inputs.l_mtc[k + 1]);
        Segment { t0, l0, dl: (l1 - l0) / h, u0, du: (u1 - u0) / h }
    }

    /// Return `(l_MTC, l̇_MTC, u)` at `t` on this piece (also outside the interval).
    #[inline]
    pub(crate) fn at(&self, t: f64) -> (f64, f64, f64) {
        let s = t - self.t0;
        (self.l0 + self.dl * s, self.dl, self.u0 + self.du * s)
    }

    /// Wrap this piece in a system.
    pub(crate) fn system<'a>(
        self,
        model: &'a DrivenModel,
        a0: f64,
        monitor: &'a Monitor,
    ) -> SegmentSystem<'a> {
        SegmentSystem { segment: self, a0, monitor, model }
    }
}

/// Write `dy/dt` at `(t, y)` with the inputs of `segment` (the shared body of both systems).
#[inline]
fn derivatives(
    model: &DrivenModel,
    segment: &Segment,
    a0: f64,
    monitor: &Monitor,
    (t, y, dy): (f64, &SVector<f64, DIM>, &mut SVector<f64, DIM>),
) -> Result<(), HillError> {
    model.eval(t, segment.at(t), a0, y, Some(dy), Some(monitor)).map(|_| ())
}

/// The right-hand side on one interval: smooth, since the inputs are linear on it.
pub(crate) struct SegmentSystem<'a> {
    /// The current interval's pieces (replaced between intervals).
    pub(crate) segment: Segment,
    a0: f64,
    monitor: &'a Monitor,
    model: &'a DrivenModel,
}

impl System<DIM> for SegmentSystem<'_> {
    type Error = HillError;
    #[inline]
    fn rhs(
        &self,
        t: f64,
        y: &SVector<f64, DIM>,
        dy: &mut SVector<f64, DIM>,
    ) -> Result<(), HillError> {
        derivatives(self.model, &self.segment, self.a0, self.monitor, (t, y, dy))
    }

    /// A trial stage outside the muscle model's domain (e.g. an activation overshooting
    /// below `q_0`) is cured by a shorter step; invalid parameters are not.
    fn is_recoverable(&self, error: &HillError) -> bool {
        error.is_recoverable()
    }
}

/// The right-hand side over the whole input: the interval containing `t` is looked up.
pub(crate) struct Continuous<'a> {
    pub(crate) model: &'a DrivenModel,
    pub(crate) inputs: &'a Inputs<'a>,
    pub(crate) a0: f64,
    pub(crate) monitor: &'a Monitor,
    /// Interval of the previous call (the next call is usually in it or the one after).
    pub(crate) hint: Cell<usize>,
}

impl Continuous<'_> {
    /// Return the interval `k` with `t_k ≤ t < t_k+1` (the last one for `t ≥ t_n−1`).
    fn interval(&self, t: f64) -> usize {
        let ts = self.inputs.t;
        let last = ts.len() - 2;
        let k = self.hint.get().min(last);
        let k = if ts[k] <= t && (k == last || t < ts[k + 1]) {
            k
        } else {
            ts.partition_point(|&x| x <= t).saturating_sub(1).min(last)
        };
        self.hint.set(k);
        k
    }
}

impl System<DIM> for Continuous<'_> {
    type Error = HillError;
    fn rhs(
        &self,
        t: f64,
        y: &SVector<f64, DIM>,
        dy: &mut SVector<f64, DIM>,
    ) -> Result<(), HillError> {
        let seg = Segment::new(self.model, self.inputs, self.interval(t));
        derivatives(self.model, &seg, self.a0, self.monitor, (t, y, dy))
    }

    /// As for [`SegmentSystem`]: out-of-domain trial stages are retried with a shorter step.
    fn is_recoverable(&self, error: &HillError) -> bool {
        error.is_recoverable()
    }
}
