//! What the caller controls: relative and absolute tolerances (scalar or per component,
//! [`Tolerance`]; the common scalar pair [`Tolerances`]), step-size bounds, the first
//! step and the step budget ([`Options`]), each checked before integration starts.

use nalgebra::SVector;

use crate::error::{Allowed, InvalidTolerance, SolveError};

/// The smallest relative tolerance the integrator accepts: `100 ε ≈ 2.2e-14`, SciPy's
/// floor for `solve_ivp` (which raises a smaller `rtol` to it; here it is refused).
///
/// Below it the error scale `atol + rtol·|y|` of a component with `atol = 0` lies under the
/// round-off of `y` itself, so no step can meet it: the step size collapses until the
/// solution leaves the model's domain. A positive `atol` does not rescue a smaller `rtol`
/// either, since `atol` has the units of `y` and may be as small as it is.
pub const MIN_RTOL: f64 = 100.0 * f64::EPSILON;

/// A scalar relative and absolute tolerance pair, applied to every state component.
///
/// ```
/// use hill_ode::{Options, Tolerances};
/// let tol = Tolerances { rtol: 1e-8, atol: 1e-10 };
/// tol.validate()?;
/// let options: Options<3> = tol.into();
/// assert_eq!(options.rtol.get(2), 1e-8);
/// assert!(Tolerances { rtol: 0.0, atol: 0.0 }.validate().is_err());
/// let tiny = Tolerances { rtol: 1e-300, atol: 0.0 }.validate().unwrap_err();
/// assert_eq!(tiny.to_string(), "invalid parameter rtol = 1e-300: must be finite and >= 2.220446049250313e-14");
/// # Ok::<(), hill_ode::InvalidTolerance>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances { rtol: 1e-6, atol: 1e-9 }
    }
}

impl Tolerances {
    /// Check the tolerances as the integrator will: `rtol` finite and at least
    /// 100 ε (`MIN_RTOL`), `atol` finite and ≥ 0.
    ///
    /// # Errors
    /// [`InvalidTolerance`] naming `rtol`, `atol` or `rtol + atol`.
    pub fn validate(&self) -> Result<(), InvalidTolerance> {
        match Options::<1>::from(*self).validate::<()>() {
            Err(SolveError::InvalidOption { name, value, allowed }) => {
                Err(InvalidTolerance { name, value, allowed })
            }
            _ => Ok(()),
        }
    }
}

impl<const N: usize> From<Tolerances> for Options<N> {
    /// Default options with these scalar tolerances.
    fn from(tol: Tolerances) -> Self {
        Options::new(tol.rtol, tol.atol)
    }
}

/// A relative or absolute tolerance, common to all components or one per component.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tolerance<const N: usize> {
    /// The same tolerance for every component.
    Scalar(f64),
    /// One tolerance per state component.
    PerComponent(SVector<f64, N>),
}

impl<const N: usize> Tolerance<N> {
    /// Return the same tolerance `x` for every component.
    pub const fn scalar(x: f64) -> Self {
        Tolerance::Scalar(x)
    }

    /// Return one tolerance per component.
    pub const fn per_component(v: SVector<f64, N>) -> Self {
        Tolerance::PerComponent(v)
    }

    /// Return the tolerance of component `i`.
    ///
    /// # Panics
    /// If `i ≥ N` for a per-component tolerance.
    pub fn get(&self, i: usize) -> f64 {
        match self {
            Tolerance::Scalar(x) => *x,
            Tolerance::PerComponent(v) => v[i],
        }
    }
}

impl<const N: usize> From<f64> for Tolerance<N> {
    fn from(x: f64) -> Self {
        Tolerance::Scalar(x)
    }
}

impl<const N: usize> From<SVector<f64, N>> for Tolerance<N> {
    fn from(v: SVector<f64, N>) -> Self {
        Tolerance::PerComponent(v)
    }
}

/// Integrator options; [`Options::default`] is `rtol = 1e-6`, `atol = 1e-9`, no step
/// limit, automatic first step, 100 000 step attempts.
///
/// Fixed steps of size `h` (e.g. for convergence studies): tolerances so loose that every
/// step is accepted, `Options::new(1e10, 1e10).with_max_step(h).with_first_step(h)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options<const N: usize> {
    /// Relative tolerance (dimensionless, ≥ 100 ε, `MIN_RTOL`).
    pub rtol: Tolerance<N>,
    /// Absolute tolerance (units of `y`, ≥ 0; `atolᵢ + rtolᵢ > 0`).
    pub atol: Tolerance<N>,
    /// Upper bound on the step size (units of `t`, > 0); `None` for no bound. A step
    /// stretched to land on a target may exceed it by up to 1 %.
    pub max_step: Option<f64>,
    /// First step size (units of `t`, > 0, clipped to `max_step`); `None` for Hairer's estimate.
    pub first_step: Option<f64>,
    /// Maximum number of step attempts (accepted + rejected) per call of
    /// [`Stepper::step`](crate::Stepper::step), [`Stepper::advance_to`](crate::Stepper::advance_to), [`Stepper::advance_to_with`](crate::Stepper::advance_to_with) or [`solve`](crate::solve).
    pub max_steps: u64,
}

impl<const N: usize> Default for Options<N> {
    fn default() -> Self {
        Options::new(1e-6, 1e-9)
    }
}

impl<const N: usize> Options<N> {
    /// Return default options with scalar tolerances `rtol` and `atol`.
    pub const fn new(rtol: f64, atol: f64) -> Self {
        Options {
            rtol: Tolerance::Scalar(rtol),
            atol: Tolerance::Scalar(atol),
            max_step: None,
            first_step: None,
            max_steps: 100_000,
        }
    }

    /// Return these options with step sizes bounded by `h_max`.
    pub const fn with_max_step(mut self, h_max: f64) -> Self {
        self.max_step = Some(h_max);
        self
    }

    /// Return these options with first step `h0`.
    pub const fn with_first_step(mut self, h0: f64) -> Self {
        self.first_step = Some(h0);
        self
    }

    /// Return these options with a budget of `n` step attempts per call.
    pub const fn with_max_steps(mut self, n: u64) -> Self {
        self.max_steps = n;
        self
    }

    /// Check every option; `Ok` means [`Stepper::new`](crate::Stepper::new) accepts them.
    ///
    /// # Errors
    /// [`SolveError::InvalidOption`] naming the first bad option.
    pub fn validate<E>(&self) -> Result<(), SolveError<E>> {
        let check = |name, value, allowed: Allowed| {
            if allowed.admits(value) {
                Ok(())
            } else {
                Err(SolveError::InvalidOption { name, value, allowed })
            }
        };
        for i in 0..N {
            let (rtol, atol) = (self.rtol.get(i), self.atol.get(i));
            check("rtol", rtol, Allowed::AtLeast(0.0))?;
            check("atol", atol, Allowed::AtLeast(0.0))?;
            check("rtol + atol", rtol + atol, Allowed::Above(0.0))?;
            check("rtol", rtol, Allowed::AtLeast(MIN_RTOL))?;
        }
        if let Some(h) = self.max_step {
            check("max_step", h, Allowed::Above(0.0))?;
        }
        if let Some(h) = self.first_step {
            check("first_step", h, Allowed::Above(0.0))?;
        }
        check("max_steps", self.max_steps as f64, Allowed::AtLeast(1.0))
    }

    /// Return the step-size bound (`+∞` if none).
    #[inline]
    pub(crate) fn h_max(&self) -> f64 {
        self.max_step.unwrap_or(f64::INFINITY)
    }

    /// Return the error scale `scᵢ = atolᵢ + rtolᵢ · yᵢ` for a magnitude `yᵢ ≥ 0`.
    #[inline]
    pub(crate) fn scale(&self, i: usize, y_abs: f64) -> f64 {
        self.atol.get(i) + self.rtol.get(i) * y_abs
    }
}

#[cfg(test)]
mod tests {
    use super::{MIN_RTOL, Options, Tolerances};
    use crate::error::SolveError;
    use core::convert::Infallible;
    use std::format;
    use std::string::{String, ToString};

    fn message(rtol: f64, atol: f64) -> Option<String> {
        Options::<2>::new(rtol, atol).validate::<Infallible>().err().map(|e| e.to_string())
    }

    #[test]
    fn relative_tolerances_below_round_off_are_refused_whatever_atol() {
        let floor = "must be finite and >= 2.220446049250313e-14";
        assert_eq!(
            message(1e-300, 0.0),
            Some(format!("invalid integrator option rtol = 1e-300: {floor}"))
        );
        assert_eq!(
            message(1e-15, 1e-9),
            Some(format!("invalid integrator option rtol = 1e-15: {floor}"))
        );
        assert_eq!(
            message(0.0, 1e-9),
            Some(format!("invalid integrator option rtol = 0: {floor}"))
        );
        // Both zero keeps its own message; the floor itself and anything above it pass.
        assert!(message(0.0, 0.0).unwrap().contains("rtol + atol = 0"));
        assert_eq!(message(MIN_RTOL, 0.0), None);
        assert_eq!(message(1e-13, 0.0), None);
        assert_eq!(message(1e10, 1e10), None);
    }

    #[test]
    fn tolerances_validate_with_the_same_rule() {
        let err = Tolerances { rtol: 1e-20, atol: 1e-12 }.validate().unwrap_err();
        assert_eq!((err.name, err.value), ("rtol", 1e-20));
        assert!(Tolerances { rtol: MIN_RTOL, atol: 0.0 }.validate().is_ok());
        let solve: Result<(), SolveError<Infallible>> =
            Options::<1>::new(f64::EPSILON, 0.0).validate();
        assert!(matches!(solve, Err(SolveError::InvalidOption { name: "rtol", .. })));
    }
}
