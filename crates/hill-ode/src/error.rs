//! How things go wrong: [`SolveError`] for an integration (bad options or times,
//! step-size underflow, exhausted budget, non-finite values, a failing right-hand side),
//! [`InvalidTolerance`] for a bad [`Tolerances`](crate::Tolerances) pair, and
//! [`Allowed`], the range a rejected value should have been in.

use core::fmt;

use crate::number::Num;

/// The values a quantity may take, as printed in error messages.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Allowed {
    /// Any finite number.
    Finite,
    /// Finite and strictly greater than the bound.
    Above(f64),
    /// Finite and at least the bound.
    AtLeast(f64),
    /// Finite and strictly below the bound.
    Below(f64),
    /// Finite and in the closed interval `[lo, hi]`.
    Closed(f64, f64),
    /// Finite and strictly below another quantity (its name and value).
    BelowQuantity(&'static str, f64),
}

impl fmt::Display for Allowed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Allowed::Finite => write!(f, "must be finite"),
            Allowed::Above(b) => write!(f, "must be finite and > {}", Num(b)),
            Allowed::AtLeast(b) => write!(f, "must be finite and >= {}", Num(b)),
            Allowed::Below(b) => write!(f, "must be finite and < {}", Num(b)),
            Allowed::Closed(lo, hi) => write!(f, "must be in [{}, {}]", Num(lo), Num(hi)),
            Allowed::BelowQuantity(name, v) => {
                write!(f, "must be finite and < {name} = {}", Num(v))
            }
        }
    }
}

impl Allowed {
    /// Return whether `value` lies in the allowed range (NaN and ±∞ never do).
    #[inline]
    pub fn admits(&self, value: f64) -> bool {
        value.is_finite()
            && match *self {
                Allowed::Finite => true,
                Allowed::Above(b) => value > b,
                Allowed::AtLeast(b) => value >= b,
                Allowed::Below(b) => value < b,
                Allowed::Closed(lo, hi) => (lo..=hi).contains(&value),
                Allowed::BelowQuantity(_, v) => value < v,
            }
    }
}

/// Why an integration failed; every runtime variant carries the time `t` (units of `t`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum SolveError<E> {
    /// An [`Options`](crate::Options) field is out of range.
    InvalidOption {
        /// Field name (`rtol`, `atol`, `rtol + atol`, `max_step`, `first_step`, `max_steps`).
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range.
        allowed: Allowed,
    },
    /// The initial time or a target time is non-finite or lies behind the current time.
    InvalidTime {
        /// `t0` or `t_target`.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range.
        allowed: Allowed,
    },
    /// The controller asked for a step `h < 16 ε |t|` (or one that does not advance `t`).
    StepSizeUnderflow {
        /// Time reached.
        t: f64,
        /// The step size proposed.
        h: f64,
    },
    /// [`Options::max_steps`](crate::Options::max_steps) step attempts did not reach the target.
    StepBudgetExhausted {
        /// Time reached.
        t: f64,
        /// The budget.
        max_steps: u64,
    },
    /// A state component is NaN or infinite (initial state, or after a step ending at `t`).
    NonFiniteState {
        /// Time of the state.
        t: f64,
        /// Index of the first offending component.
        component: usize,
    },
    /// The right-hand side returned a NaN or infinite component at time `t`.
    NonFiniteDerivative {
        /// Time of the evaluation.
        t: f64,
        /// Index of the first offending component.
        component: usize,
    },
    /// An event function returned NaN or ±∞ at time `t`.
    NonFiniteEvent {
        /// Time of the evaluation.
        t: f64,
        /// Index of the event in its [`EventSet`](crate::EventSet).
        index: usize,
    },
    /// [`System::rhs`](crate::System::rhs) returned an error at time `t`.
    System {
        /// Time of the evaluation.
        t: f64,
        /// The system's error.
        error: E,
    },
}

impl<E> SolveError<E> {
    /// Return the time at which a runtime failure happened (`None` for invalid arguments).
    pub fn t(&self) -> Option<f64> {
        match *self {
            SolveError::InvalidOption { .. } | SolveError::InvalidTime { .. } => None,
            SolveError::StepSizeUnderflow { t, .. }
            | SolveError::StepBudgetExhausted { t, .. }
            | SolveError::NonFiniteState { t, .. }
            | SolveError::NonFiniteDerivative { t, .. }
            | SolveError::NonFiniteEvent { t, .. }
            | SolveError::System { t, .. } => Some(t),
        }
    }
}

impl<E: fmt::Display> fmt::Display for SolveError<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolveError::InvalidOption { name, value, allowed } => {
                write!(f, "invalid integrator option {name} = {}: {allowed}", Num(*value))
            }
            SolveError::InvalidTime { name, value, allowed } => {
                write!(f, "invalid time {name} = {}: {allowed}", Num(*value))
            }
            SolveError::StepSizeUnderflow { t, h } => {
                write!(
                    f,
                    "step size underflow at t = {}: h = {} is below 16 eps |t|",
                    Num(*t),
                    Num(*h)
                )
            }
            SolveError::StepBudgetExhausted { t, max_steps } => {
                write!(f, "step budget of {max_steps} attempts exhausted at t = {}", Num(*t))
            }
            SolveError::NonFiniteState { t, component } => {
                write!(f, "non-finite state component y[{component}] at t = {}", Num(*t))
            }
            SolveError::NonFiniteDerivative { t, component } => {
                write!(f, "non-finite derivative component dy[{component}] at t = {}", Num(*t))
            }
            SolveError::NonFiniteEvent { t, index } => {
                write!(f, "non-finite value of event function {index} at t = {}", Num(*t))
            }
            SolveError::System { t, error } => {
                write!(f, "right-hand side failed at t = {}: {error}", Num(*t))
            }
        }
    }
}

impl<E: core::error::Error + 'static> core::error::Error for SolveError<E> {
    fn source(&self) -> Option<&(dyn core::error::Error + 'static)> {
        match self {
            SolveError::System { error, .. } => Some(error),
            _ => None,
        }
    }
}

/// A [`Tolerances`](crate::Tolerances) value out of range (from
/// [`Tolerances::validate`](crate::Tolerances::validate)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InvalidTolerance {
    /// `rtol`, `atol` or `rtol + atol`.
    pub name: &'static str,
    /// The rejected value.
    pub value: f64,
    /// The allowed range.
    pub allowed: Allowed,
}

impl fmt::Display for InvalidTolerance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let InvalidTolerance { name, value, allowed } = self;
        write!(f, "invalid parameter {name} = {}: {allowed}", Num(*value))
    }
}

impl core::error::Error for InvalidTolerance {}
