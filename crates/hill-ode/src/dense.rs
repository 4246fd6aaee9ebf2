//! Dense output: Shampine's 4th-order continuous extension of each accepted step
//! (Hairer's `contd5`), evaluated anywhere inside the step together with its time
//! derivative, without new right-hand-side calls.

use nalgebra::SVector;

/// Shampine's 4th-order continuous extension of one accepted step `[t_start, t_end]`.
///
/// `u(t) = r₁ + s (r₂ + s₁ (r₃ + s (r₄ + s₁ r₅)))`, `s = (t − t_start)/h`, `s₁ = 1 − s`,
/// with Hairer's `rcont1..rcont5`. `t_end < t_start + h` after a terminal event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseStep<const N: usize> {
    pub(crate) t_start: f64,
    pub(crate) t_end: f64,
    pub(crate) h: f64,
    pub(crate) y_end: SVector<f64, N>,
    pub(crate) r: [SVector<f64, N>; 5],
}

impl<const N: usize> DenseStep<N> {
    /// Return the degenerate step `[t, t]` with constant state `y`.
    pub(crate) fn point(t: f64, y: SVector<f64, N>) -> Self {
        DenseStep {
            t_start: t,
            t_end: t,
            h: 0.0,
            y_end: y,
            r: [y, SVector::zeros(), SVector::zeros(), SVector::zeros(), SVector::zeros()],
        }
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
        &self.r[0]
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
        if self.h == 0.0 {
            return self.r[0];
        }
        let s = (t - self.t_start) / self.h;
        let s1 = 1.0 - s;
        let [r1, r2, r3, r4, r5] = &self.r;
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
        let s = (t - self.t_start) / self.h;
        let s1 = 1.0 - s;
        let [_, r2, r3, r4, r5] = &self.r;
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
