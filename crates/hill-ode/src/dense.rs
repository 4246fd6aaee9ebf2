//! Dense output: Shampine's 4th-order continuous extension of each accepted step
//! (Hairer's `contd5`), evaluated anywhere inside the step together with its time
//! derivative, without new right-hand-side calls.

use nalgebra::SVector;

use crate::tableau::{D1, D3, D4, D5, D6, D7};

/// Shampine's 4th-order continuous extension of one accepted step `[t_start, t_end]`.
///
/// `u(t) = r₁ + s (r₂ + s₁ (r₃ + s (r₄ + s₁ r₅)))`, `s = (t − t_start)/h`, `s₁ = 1 − s`,
/// with Hairer's `rcont1..rcont5`. `t_end < t_start + h` after a terminal event.
///
/// The step keeps its stage derivatives and forms the coefficients `r₁…r₅` only when
/// the interpolant is evaluated ([`Self::eval`], [`Self::derivative`] inside the step),
/// so a run that never samples between step ends or locates no event pays nothing
/// for the dense output. The derivative at the step's ends is the stage derivative
/// itself (`f(t_start, y_start)` and `f(t_start + h, y_end)`), as the Hermite
/// interpolant's is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseStep<const N: usize> {
    pub(crate) t_start: f64,
    pub(crate) t_end: f64,
    pub(crate) h: f64,
    pub(crate) y_start: SVector<f64, N>,
    pub(crate) y_end: SVector<f64, N>,
    /// The 5th-order end state `y(t_start + h)` (`y_end` unless truncated at an event).
    pub(crate) y_full: SVector<f64, N>,
    /// Stage derivatives `k₁, k₃, k₄, k₅, k₆, k₇` of the step (`k₂` has no dense weight).
    pub(crate) k: [SVector<f64, N>; 6],
}

impl<const N: usize> DenseStep<N> {
    /// Return the degenerate step `[t, t]` with constant state `y`.
    pub(crate) fn point(t: f64, y: SVector<f64, N>) -> Self {
        DenseStep {
            t_start: t,
            t_end: t,
            h: 0.0,
            y_start: y,
            y_end: y,
            y_full: y,
            k: [SVector::zeros(); 6],
        }
    }

    /// Return Hairer's `rcont1..rcont5` of this step.
    #[inline]
    fn coefficients(&self) -> [SVector<f64, N>; 5] {
        let [k1, k3, k4, k5, k6, k7] = &self.k;
        let h = self.h;
        let y_diff = self.y_full - self.y_start;
        let bspl = k1 * h - y_diff;
        let r5 = (k1 * D1 + k3 * D3 + k4 * D4 + k5 * D5 + k6 * D6 + k7 * D7) * h;
        [self.y_start, y_diff, bspl, y_diff - k7 * h - bspl, r5]
    }

    /// Return the step's start time.
    pub fn t_start(&self) -> f64 {
        self.t_start
    }

    /// Return the step's end time.
    pub fn t_end(&self) -> f64 {
        self.t_end
    }

    /// Return the state at [`Self::t_start`].
    pub fn y_start(&self) -> &SVector<f64, N> {
        &self.y_start
    }

    /// Return the state at [`Self::t_end`] (exactly the integrator's state).
    pub fn y_end(&self) -> &SVector<f64, N> {
        &self.y_end
    }

    /// Return whether `t_start ≤ t ≤ t_end`.
    pub fn contains(&self, t: f64) -> bool {
        (self.t_start..=self.t_end).contains(&t)
    }

    /// Evaluate the interpolant at `t` (extrapolates outside the step; see [`Self::get`]).
    pub fn eval(&self, t: f64) -> SVector<f64, N> {
        if t == self.t_end {
            return self.y_end;
        }
        if self.h == 0.0 || t == self.t_start {
            return self.y_start;
        }
        let s = (t - self.t_start) / self.h;
        let s1 = 1.0 - s;
        let [r1, r2, r3, r4, r5] = &self.coefficients();
        r1 + (r2 + (r3 + (r4 + r5 * s1) * s) * s1) * s
    }

    /// Return the time derivative of the interpolant at `t` (units of `y` per unit of `t`).
    ///
    /// The interpolant is a Hermite fit: its derivative equals `f(t, y)` at both ends of
    /// the step, so extremes of a component can be located without new rhs calls.
    pub fn derivative(&self, t: f64) -> SVector<f64, N> {
        if self.h == 0.0 {
            return SVector::zeros();
        }
        if t == self.t_start {
            return self.k[0];
        }
        if t == self.t_start + self.h {
            return self.k[5];
        }
        let s = (t - self.t_start) / self.h;
        let s1 = 1.0 - s;
        let [_, r2, r3, r4, r5] = &self.coefficients();
        // u = r1 + s·D, D = r2 + s1·C, C = r3 + s·B, B = r4 + s1·r5.
        let b = r4 + r5 * s1;
        let c = r3 + b * s;
        let dc = b - r5 * s;
        let d = r2 + c * s1;
        let dd = dc * s1 - c;
        (d + dd * s) / self.h
    }

    /// Evaluate the interpolant at `t`, or return `None` if `t` lies outside the step.
    pub fn get(&self, t: f64) -> Option<SVector<f64, N>> {
        self.contains(t).then(|| self.eval(t))
    }
}
