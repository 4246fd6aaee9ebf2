//! Dormand–Prince 5(4) integrator with dense output and event location.
//!
//! An explicit Runge–Kutta pair of orders 5 and 4 (Dormand & Prince 1980) with
//! first-same-as-last (FSAL) stages, following E. Hairer's `dopri5.f`
//! (Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed., section II.5):
//!
//! * local extrapolation: the 5th-order solution is propagated;
//! * error norm `err = √(1/N Σᵢ (δᵢ / scᵢ)²)` with
//!   `scᵢ = atolᵢ + rtolᵢ · max(|y₀ᵢ|, |y₁ᵢ|)`; a step is accepted when `err ≤ 1`;
//! * PI step control `h_new = h / fac`,
//!   `fac = clamp(err^(0.2 − 0.75 β) / (err_old^β · 0.9), 1/10, 1/0.2)`, `β = 0.04`,
//!   with no step growth directly after a rejection;
//! * Hairer's automatic initial step (`hinit`) unless a first step is given;
//! * Shampine's 4th-order continuous extension ([`DenseStep`]) for every accepted step;
//! * zero crossings of event functions `g(t, y)` located by Brent's method on the
//!   dense output ([`Event`]).
//!
//! Everything is allocation-free and generic over the state dimension `N`.
//! Integration runs forward in time (`t_end ≥ t0`).
//!
//! **Failing stages.** A right-hand side that fails inside a trial step (returns an
//! error or a non-finite derivative, e.g. a muscle state pushed out of the model's
//! domain by a too-long step) rejects that step; it is retried with a quarter of the
//! step size, as SUNDIALS CVODE does for recoverable right-hand-side failures. After
//! ten such failures in a row the failure is returned.
//!
//! **Cost accounting** ([`Stats::nfev`]): one right-hand-side call at `t0`, one more
//! for the automatic initial step, six per attempted step (accepted or rejected), and
//! one to refresh the FSAL derivative after [`Stepper::system_mut`] or after a
//! terminal event when integration continues. Event functions are not counted.
//!
//! ```
//! use core::convert::Infallible;
//! use hill_core::dopri5::{solve, Options, System};
//! use nalgebra::SVector;
//!
//! /// `y' = −y`.
//! struct Decay;
//! impl System<1> for Decay {
//!     type Error = Infallible;
//!     fn rhs(&self, _t: f64, y: &SVector<f64, 1>, dy: &mut SVector<f64, 1>) -> Result<(), Infallible> {
//!         dy[0] = -y[0];
//!         Ok(())
//!     }
//! }
//!
//! let y0 = SVector::<f64, 1>::new(1.0);
//! let sol = solve(Decay, 0.0, y0, 1.0, &Options::new(1e-10, 1e-12), &mut (), |_| {})?;
//! assert_eq!(sol.t, 1.0);
//! assert!((sol.y[0] - (-1.0f64).exp()).abs() < 1e-10);
//! # Ok::<(), hill_core::dopri5::SolveError<Infallible>>(())
//! ```

use core::fmt;

use nalgebra::SVector;

use crate::error::Allowed;
use crate::math;
use crate::roots;

// Butcher tableau of Dormand & Prince (1980), as in Hairer's dopri5.f.
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
// Error estimate: 5th-order minus embedded 4th-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
// Shampine's continuous extension.
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

// Step-size controller (Hairer's defaults).
const SAFETY: f64 = 0.9;
const BETA: f64 = 0.04;
const EXPO1: f64 = 0.2 - BETA * 0.75;
/// `1 / fac1` with `fac1 = 0.2`: the step shrinks at most 5-fold.
const FACC1: f64 = 1.0 / 0.2;
/// `1 / fac2` with `fac2 = 10`: the step grows at most 10-fold.
const FACC2: f64 = 1.0 / 10.0;
/// Initial `err_old` of the PI controller.
const ERR_OLD_MIN: f64 = 1e-4;
/// A step shorter than `UNDERFLOW · |t|` is a step-size underflow.
const UNDERFLOW: f64 = 16.0 * f64::EPSILON;
/// Consecutive trial steps whose stages may fail (rhs error or non-finite value) before
/// the failure is returned; as SUNDIALS CVODE's `maxncf` for recoverable rhs failures.
const MAX_STAGE_FAILURES: u32 = 10;
/// Step-size factor after a failed trial stage (CVODE's `eta_cf`).
const STAGE_FAILURE_SHRINK: f64 = 0.25;
/// Iteration cap of the event root finder (Brent needs far fewer).
const ROOT_ITERATIONS: u32 = 100;

/// A system of ordinary differential equations `y' = f(t, y)` of dimension `N`.
pub trait System<const N: usize> {
    /// Error the right-hand side may return; use [`core::convert::Infallible`] if none.
    type Error;

    /// Write `dy = f(t, y)`.
    ///
    /// # Errors
    /// Any `Self::Error`; the integrator stops with [`SolveError::System`] at `t`.
    fn rhs(&self, t: f64, y: &SVector<f64, N>, dy: &mut SVector<f64, N>)
    -> Result<(), Self::Error>;
}

impl<S: System<N> + ?Sized, const N: usize> System<N> for &S {
    type Error = S::Error;

    fn rhs(&self, t: f64, y: &SVector<f64, N>, dy: &mut SVector<f64, N>) -> Result<(), S::Error> {
        (**self).rhs(t, y, dy)
    }
}

/// A [`System`] made from a closure `f(t, y, dy) -> Result<(), E>`.
///
/// ```
/// use core::convert::Infallible;
/// use hill_core::dopri5::{FnSystem, System};
/// use nalgebra::SVector;
/// let sys = FnSystem::new(|_t, y: &SVector<f64, 1>, dy: &mut SVector<f64, 1>| {
///     dy[0] = -y[0];
///     Ok::<(), Infallible>(())
/// });
/// let mut dy = SVector::zeros();
/// sys.rhs(0.0, &SVector::<f64, 1>::new(2.0), &mut dy).unwrap();
/// assert_eq!(dy[0], -2.0);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct FnSystem<F>(pub F);

impl<F> FnSystem<F> {
    /// Wrap `f`; the bound lets the compiler infer the closure's argument types.
    pub fn new<E, const N: usize>(f: F) -> Self
    where
        F: Fn(f64, &SVector<f64, N>, &mut SVector<f64, N>) -> Result<(), E>,
    {
        FnSystem(f)
    }
}

impl<F, E, const N: usize> System<N> for FnSystem<F>
where
    F: Fn(f64, &SVector<f64, N>, &mut SVector<f64, N>) -> Result<(), E>,
{
    type Error = E;

    fn rhs(&self, t: f64, y: &SVector<f64, N>, dy: &mut SVector<f64, N>) -> Result<(), E> {
        (self.0)(t, y, dy)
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
    /// Relative tolerance (dimensionless, ≥ 0).
    pub rtol: Tolerance<N>,
    /// Absolute tolerance (units of `y`, ≥ 0; `atolᵢ + rtolᵢ > 0`).
    pub atol: Tolerance<N>,
    /// Upper bound on the step size (units of `t`, > 0); `None` for no bound. A step
    /// stretched to land on a target may exceed it by up to 1 %.
    pub max_step: Option<f64>,
    /// First step size (units of `t`, > 0, clipped to `max_step`); `None` for Hairer's estimate.
    pub first_step: Option<f64>,
    /// Maximum number of step attempts (accepted + rejected) per call of
    /// [`Stepper::step`], [`Stepper::advance_to`], [`Stepper::advance_to_with`] or [`solve`].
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

    /// Check every option; `Ok` means [`Stepper::new`] accepts them.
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
    fn h_max(&self) -> f64 {
        self.max_step.unwrap_or(f64::INFINITY)
    }

    /// Return the error scale `scᵢ = atolᵢ + rtolᵢ · yᵢ` for a magnitude `yᵢ ≥ 0`.
    fn scale(&self, i: usize, y_abs: f64) -> f64 {
        self.atol.get(i) + self.rtol.get(i) * y_abs
    }
}

/// Work counters of an integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Right-hand-side evaluations (see the module docs for the accounting).
    pub nfev: u64,
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected step attempts (error estimate > 1), including any before the first
    /// accepted step (Hairer's `nrejct` omits those).
    pub rejected: u64,
}

/// Why an integration failed; every runtime variant carries the time `t` (units of `t`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum SolveError<E> {
    /// An [`Options`] field is out of range.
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
    /// [`Options::max_steps`] step attempts did not reach the target.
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
        /// Index of the event in its [`EventSet`].
        index: usize,
    },
    /// [`System::rhs`] returned an error at time `t`.
    System {
        /// Time of the evaluation.
        t: f64,
        /// The system's error.
        error: E,
    },
}

impl<E> SolveError<E> {
    /// Return whether this is a failure of the right-hand side inside a trial step
    /// (an error or a non-finite derivative), which a shorter step may avoid.
    fn is_stage_failure(&self) -> bool {
        matches!(self, SolveError::System { .. } | SolveError::NonFiniteDerivative { .. })
    }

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
                write!(f, "invalid integrator option {name} = {value}: {allowed}")
            }
            SolveError::InvalidTime { name, value, allowed } => {
                write!(f, "invalid time {name} = {value}: {allowed}")
            }
            SolveError::StepSizeUnderflow { t, h } => {
                write!(f, "step size underflow at t = {t}: h = {h} is below 16 eps |t|")
            }
            SolveError::StepBudgetExhausted { t, max_steps } => {
                write!(f, "step budget of {max_steps} attempts exhausted at t = {t}")
            }
            SolveError::NonFiniteState { t, component } => {
                write!(f, "non-finite state component y[{component}] at t = {t}")
            }
            SolveError::NonFiniteDerivative { t, component } => {
                write!(f, "non-finite derivative component dy[{component}] at t = {t}")
            }
            SolveError::NonFiniteEvent { t, index } => {
                write!(f, "non-finite value of event function {index} at t = {t}")
            }
            SolveError::System { t, error } => {
                write!(f, "right-hand side failed at t = {t}: {error}")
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

/// Shampine's 4th-order continuous extension of one accepted step `[t_start, t_end]`.
///
/// `u(t) = r₁ + s (r₂ + s₁ (r₃ + s (r₄ + s₁ r₅)))`, `s = (t − t_start)/h`, `s₁ = 1 − s`,
/// with Hairer's `rcont1..rcont5`. `t_end < t_start + h` after a terminal event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseStep<const N: usize> {
    t_start: f64,
    t_end: f64,
    h: f64,
    y_end: SVector<f64, N>,
    r: [SVector<f64, N>; 5],
}

impl<const N: usize> DenseStep<N> {
    /// Return the degenerate step `[t, t]` with constant state `y`.
    fn point(t: f64, y: SVector<f64, N>) -> Self {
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

/// The sense of a zero crossing of an event function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Direction {
    /// From `g < 0` to `g ≥ 0`.
    Rising,
    /// From `g > 0` to `g ≤ 0`.
    Falling,
    /// Either sense.
    #[default]
    Either,
}

impl Direction {
    /// Return the crossing sense of `g₀ → g₁` if it matches this filter.
    fn crossing(self, g0: f64, g1: f64) -> Option<Direction> {
        let sense = if g0 < 0.0 && g1 >= 0.0 {
            Direction::Rising
        } else if g0 > 0.0 && g1 <= 0.0 {
            Direction::Falling
        } else {
            return None;
        };
        (self == Direction::Either || self == sense).then_some(sense)
    }
}

/// An event function `g(system, t, y) → f64` whose zero crossings are located.
///
/// Build with [`Event::new`] and refine with [`Event::rising`], [`Event::falling`],
/// [`Event::terminal`]. `g` receives the system so it may call [`System::rhs`] (e.g. an
/// acceleration whose zero marks a velocity extremum). Crossings are detected from the
/// signs of `g` at step ends (two crossings within one step cancel) and refined by
/// Brent's method on the dense output to a few ulps of `t`. A non-finite `g` (e.g. NaN
/// returned when the `rhs` call inside `g` fails) stops with [`SolveError::NonFiniteEvent`].
///
/// ```
/// use hill_core::dopri5::{Direction, Event};
/// use nalgebra::SVector;
/// struct Ball;
/// let ground = Event::new(|_: &Ball, _t, y: &SVector<f64, 2>| y[0]).falling().terminal();
/// assert!(ground.is_terminal());
/// assert_eq!(ground.direction(), Direction::Falling);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Event<G: ?Sized> {
    direction: Direction,
    terminal: bool,
    /// `g` at the start of the current step.
    g_start: f64,
    /// Root located in the current step and its sense, until reported.
    root: Option<(f64, Direction)>,
    g: G,
}

/// The unsized form of [`Event`] that an [`EventSet`] hands to the integrator.
pub type DynEvent<'a, S, const N: usize> = Event<dyn FnMut(&S, f64, &SVector<f64, N>) -> f64 + 'a>;

impl<G> Event<G> {
    /// Return a non-terminal event on `g` that fires in either direction.
    pub fn new<S, const N: usize>(g: G) -> Self
    where
        G: FnMut(&S, f64, &SVector<f64, N>) -> f64,
    {
        Event { direction: Direction::Either, terminal: false, g_start: f64::NAN, root: None, g }
    }

    /// Return this event firing only on `direction` crossings.
    pub fn with_direction(mut self, direction: Direction) -> Self {
        self.direction = direction;
        self
    }

    /// Return this event firing only where `g` rises through zero.
    pub fn rising(self) -> Self {
        self.with_direction(Direction::Rising)
    }

    /// Return this event firing only where `g` falls through zero.
    pub fn falling(self) -> Self {
        self.with_direction(Direction::Falling)
    }

    /// Return this event stopping the integration when it fires.
    pub fn terminal(mut self) -> Self {
        self.terminal = true;
        self
    }
}

impl<G: ?Sized> Event<G> {
    /// Return the crossing direction this event reacts to.
    pub fn direction(&self) -> Direction {
        self.direction
    }

    /// Return whether this event stops the integration.
    pub fn is_terminal(&self) -> bool {
        self.terminal
    }
}

/// A fixed collection of [`Event`]s, indexed `0..len()`.
///
/// Implemented for `()` (no events), a single [`Event`], tuples of up to six events
/// with different closure types, arrays and slices of events, and `&mut` of any of these.
pub trait EventSet<S, const N: usize> {
    /// Return the number of events.
    fn len(&self) -> usize;

    /// Return whether there are no events.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Return event `index`, or `None` if `index ≥ len()`.
    fn get(&mut self, index: usize) -> Option<&mut DynEvent<'_, S, N>>;
}

impl<S, const N: usize> EventSet<S, N> for () {
    fn len(&self) -> usize {
        0
    }

    fn get(&mut self, _index: usize) -> Option<&mut DynEvent<'_, S, N>> {
        None
    }
}

impl<S, const N: usize, E: EventSet<S, N> + ?Sized> EventSet<S, N> for &mut E {
    fn len(&self) -> usize {
        (**self).len()
    }

    fn get(&mut self, index: usize) -> Option<&mut DynEvent<'_, S, N>> {
        (**self).get(index)
    }
}

impl<S, const N: usize, G> EventSet<S, N> for Event<G>
where
    G: FnMut(&S, f64, &SVector<f64, N>) -> f64,
{
    fn len(&self) -> usize {
        1
    }

    fn get(&mut self, index: usize) -> Option<&mut DynEvent<'_, S, N>> {
        (index == 0).then_some(self as &mut DynEvent<'_, S, N>)
    }
}

impl<S, const N: usize, G> EventSet<S, N> for [Event<G>]
where
    G: FnMut(&S, f64, &SVector<f64, N>) -> f64,
{
    fn len(&self) -> usize {
        <[Event<G>]>::len(self)
    }

    fn get(&mut self, index: usize) -> Option<&mut DynEvent<'_, S, N>> {
        self.get_mut(index).map(|e| e as &mut DynEvent<'_, S, N>)
    }
}

impl<S, const N: usize, const M: usize, G> EventSet<S, N> for [Event<G>; M]
where
    G: FnMut(&S, f64, &SVector<f64, N>) -> f64,
{
    fn len(&self) -> usize {
        M
    }

    fn get(&mut self, index: usize) -> Option<&mut DynEvent<'_, S, N>> {
        self.get_mut(index).map(|e| e as &mut DynEvent<'_, S, N>)
    }
}

/// Implement [`EventSet`] for a tuple of events `(Event<G0>, Event<G1>, …)`.
macro_rules! tuple_event_set {
    ($len:literal; $($idx:tt $g:ident),+) => {
        impl<S, const N: usize, $($g),+> EventSet<S, N> for ($(Event<$g>,)+)
        where
            $($g: FnMut(&S, f64, &SVector<f64, N>) -> f64,)+
        {
            fn len(&self) -> usize {
                $len
            }

            fn get(&mut self, index: usize) -> Option<&mut DynEvent<'_, S, N>> {
                match index {
                    $($idx => Some(&mut self.$idx as &mut DynEvent<'_, S, N>),)+
                    _ => None,
                }
            }
        }
    };
}

tuple_event_set!(1; 0 G0);
tuple_event_set!(2; 0 G0, 1 G1);
tuple_event_set!(3; 0 G0, 1 G1, 2 G2);
tuple_event_set!(4; 0 G0, 1 G1, 2 G2, 3 G3);
tuple_event_set!(5; 0 G0, 1 G1, 2 G2, 3 G3, 4 G4);
tuple_event_set!(6; 0 G0, 1 G1, 2 G2, 3 G3, 4 G4, 5 G5);

/// A located zero crossing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventHit<const N: usize> {
    /// Index of the event in its [`EventSet`].
    pub index: usize,
    /// Crossing time (units of `t`), on the side of the root where `g` has its new sign.
    pub t: f64,
    /// State at `t` from the dense output.
    pub y: SVector<f64, N>,
    /// Sense of the crossing ([`Direction::Rising`] or [`Direction::Falling`]).
    pub direction: Direction,
    /// Whether the event stopped the integration.
    pub terminal: bool,
}

/// What an observer is shown while integrating.
#[derive(Debug, Clone, Copy)]
pub enum Observation<'a, const N: usize> {
    /// An accepted step (ending at an event time if a terminal event fired in it).
    Step(&'a DenseStep<N>),
    /// A located event, reported before the step that contains it, in time order.
    Event(&'a EventHit<N>),
}

/// Final state of [`solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solution<const N: usize> {
    /// Final time: `t_end`, or the time of the terminal event.
    pub t: f64,
    /// State at [`Self::t`].
    pub y: SVector<f64, N>,
    /// Work counters.
    pub stats: Stats,
    /// The terminal event that stopped the integration, if any.
    pub event: Option<EventHit<N>>,
}

/// Stage derivatives and results of one trial step.
struct Trial<const N: usize> {
    k: [SVector<f64, N>; 7],
    y1: SVector<f64, N>,
    err: f64,
}

/// A Dormand–Prince 5(4) integrator advanced step by step (for co-simulation).
///
/// Holds the system, the time `t`, state `y`, the FSAL derivative `f(t, y)`, the proposed
/// next step `h`, the controller memory, the last accepted [`DenseStep`] and [`Stats`].
///
/// ```
/// use core::convert::Infallible;
/// use hill_core::dopri5::{FnSystem, Options, Stepper};
/// use nalgebra::SVector;
/// let sys = FnSystem::new(|_t, _y: &SVector<f64, 1>, dy: &mut SVector<f64, 1>| {
///     dy[0] = 1.0;
///     Ok::<(), Infallible>(())
/// });
/// let mut st = Stepper::new(sys, 0.0, SVector::<f64, 1>::new(0.0), &Options::default())?;
/// for k in 1..=4 {
///     st.advance_to(0.25 * k as f64)?;
///     assert_eq!(st.t(), 0.25 * k as f64);
/// }
/// assert!((st.y()[0] - 1.0).abs() < 1e-12);
/// # Ok::<(), hill_core::dopri5::SolveError<Infallible>>(())
/// ```
#[derive(Debug, Clone)]
pub struct Stepper<S, const N: usize> {
    system: S,
    options: Options<N>,
    t: f64,
    y: SVector<f64, N>,
    /// `f(t, y)` (first stage of the next step) when `f_valid`.
    f: SVector<f64, N>,
    f_valid: bool,
    h: f64,
    err_old: f64,
    rejected_last: bool,
    dense: DenseStep<N>,
    stats: Stats,
}

impl<S: System<N>, const N: usize> Stepper<S, N> {
    /// Start at `(t0, y0)`: validate, evaluate `f(t0, y0)` and choose the first step.
    ///
    /// # Errors
    /// [`SolveError::InvalidOption`], [`SolveError::InvalidTime`] for a non-finite `t0`,
    /// [`SolveError::NonFiniteState`] for a non-finite `y0`, and the right-hand-side
    /// failures [`SolveError::System`] / [`SolveError::NonFiniteDerivative`].
    pub fn new(
        system: S,
        t0: f64,
        y0: SVector<f64, N>,
        options: &Options<N>,
    ) -> Result<Self, SolveError<S::Error>> {
        options.validate()?;
        if !t0.is_finite() {
            return Err(SolveError::InvalidTime {
                name: "t0",
                value: t0,
                allowed: Allowed::Finite,
            });
        }
        check_state(t0, &y0)?;
        let mut stats = Stats::default();
        let f = eval(&system, &mut stats, t0, &y0)?;
        let h = match options.first_step {
            Some(h) => math::min(h, options.h_max()),
            None => hinit(&system, &mut stats, options, t0, &y0, &f)?,
        };
        Ok(Stepper {
            system,
            options: *options,
            t: t0,
            y: y0,
            f,
            f_valid: true,
            h,
            err_old: ERR_OLD_MIN,
            rejected_last: false,
            dense: DenseStep::point(t0, y0),
            stats,
        })
    }

    /// Return the current time.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Return the current state.
    pub fn y(&self) -> &SVector<f64, N> {
        &self.y
    }

    /// Return the step size proposed for the next step (units of `t`).
    pub fn h(&self) -> f64 {
        self.h
    }

    /// Return the work counters so far.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Return the options in use.
    pub fn options(&self) -> &Options<N> {
        &self.options
    }

    /// Return the system.
    pub fn system(&self) -> &S {
        &self.system
    }

    /// Return the system for modification (e.g. new inputs between co-simulation steps).
    ///
    /// The cached derivative `f(t, y)` is discarded and recomputed before the next step.
    pub fn system_mut(&mut self) -> &mut S {
        self.f_valid = false;
        &mut self.system
    }

    /// Return the system, consuming the stepper.
    pub fn into_system(self) -> S {
        self.system
    }

    /// Return the last accepted step `[t_start, t_end]` with its interpolant
    /// (the point `[t0, t0]` before the first step).
    pub fn last_step(&self) -> &DenseStep<N> {
        &self.dense
    }

    /// Evaluate the dense output at `t` within the last accepted step, else `None`.
    pub fn dense(&self, t: f64) -> Option<SVector<f64, N>> {
        self.dense.get(t)
    }

    /// Take one accepted step of the proposed size (retrying rejected attempts).
    ///
    /// # Errors
    /// [`SolveError::StepSizeUnderflow`], [`SolveError::StepBudgetExhausted`],
    /// [`SolveError::NonFiniteState`], [`SolveError::NonFiniteDerivative`], [`SolveError::System`].
    pub fn step(&mut self) -> Result<(), SolveError<S::Error>> {
        self.refresh_f()?;
        self.accepted_step(None, &mut 0)
    }

    /// Integrate to exactly `t_target ≥ t` (the last step is clipped to land on it).
    ///
    /// The step-size proposal of the unclipped controller survives for the next call.
    ///
    /// # Errors
    /// [`SolveError::InvalidTime`] if `t_target` is non-finite or `< t`, else as [`Self::step`].
    pub fn advance_to(&mut self, t_target: f64) -> Result<(), SolveError<S::Error>> {
        self.advance_to_with(t_target, &mut (), |_| {}).map(|_| ())
    }

    /// Integrate to `t_target` like [`Self::advance_to`], locating `events` and showing
    /// every accepted step and event to `observer`.
    ///
    /// Stops early at the first terminal event: the state becomes the dense-output state
    /// at the event and the event is returned. Event functions are re-evaluated at the
    /// start of each call, so a system changed between calls is handled.
    ///
    /// # Errors
    /// As [`Self::advance_to`], plus [`SolveError::NonFiniteEvent`].
    pub fn advance_to_with<Ev: EventSet<S, N> + ?Sized>(
        &mut self,
        t_target: f64,
        events: &mut Ev,
        mut observer: impl FnMut(Observation<'_, N>),
    ) -> Result<Option<EventHit<N>>, SolveError<S::Error>> {
        if !(t_target.is_finite() && t_target >= self.t) {
            let allowed = Allowed::AtLeast(self.t);
            return Err(SolveError::InvalidTime { name: "t_target", value: t_target, allowed });
        }
        if t_target == self.t {
            return Ok(None);
        }
        self.refresh_f()?;
        self.start_events(events)?;
        let mut attempts = 0;
        while self.t < t_target {
            self.accepted_step(Some(t_target), &mut attempts)?;
            if let Some(hit) = self.finish_step(events, &mut observer)? {
                return Ok(Some(hit));
            }
        }
        Ok(None)
    }

    /// Recompute the FSAL derivative `f(t, y)` if it was invalidated.
    fn refresh_f(&mut self) -> Result<(), SolveError<S::Error>> {
        if !self.f_valid {
            self.f = eval(&self.system, &mut self.stats, self.t, &self.y)?;
            self.f_valid = true;
        }
        Ok(())
    }

    /// Take one accepted step, not beyond `limit`; count attempts against the budget.
    fn accepted_step(
        &mut self,
        limit: Option<f64>,
        attempts: &mut u64,
    ) -> Result<(), SolveError<S::Error>> {
        let mut rejected_here = false;
        let mut stage_failures = 0;
        let mut last_failure = None;
        loop {
            if *attempts >= self.options.max_steps {
                return Err(SolveError::StepBudgetExhausted {
                    t: self.t,
                    max_steps: self.options.max_steps,
                });
            }
            if self.h.is_nan()
                || self.h < UNDERFLOW * math::abs(self.t)
                || self.t + self.h == self.t
            {
                // Shrinking towards a boundary the system rejects: report the system's error.
                return Err(
                    last_failure.unwrap_or(SolveError::StepSizeUnderflow { t: self.t, h: self.h })
                );
            }
            let (h, t_new) = match limit {
                Some(tl) if self.t + 1.01 * self.h >= tl => (tl - self.t, tl),
                _ => (self.h, self.t + self.h),
            };
            *attempts += 1;
            let trial = match self.trial(h, t_new) {
                Ok(trial) => {
                    stage_failures = 0;
                    trial
                }
                Err(e) if e.is_stage_failure() && stage_failures < MAX_STAGE_FAILURES => {
                    // A trial stage left the system's domain: retry a shorter step.
                    stage_failures += 1;
                    last_failure = Some(e);
                    self.stats.rejected += 1;
                    rejected_here = true;
                    self.rejected_last = true;
                    self.h = h * STAGE_FAILURE_SHRINK;
                    continue;
                }
                Err(e) => return Err(e),
            };
            let (accepted, h_new) = self.control(trial.err, h);
            if accepted {
                check_state(t_new, &trial.y1)?;
                self.accept(&trial, h, t_new);
                // A step clipped to the target says nothing against the longer proposal.
                let keep = h < self.h && !rejected_here;
                self.h = if keep { math::max(h_new, self.h) } else { h_new };
                return Ok(());
            }
            self.stats.rejected += 1;
            rejected_here = true;
            self.h = h_new;
        }
    }

    /// Evaluate the six new stages of a step `h` from `(t, y)` ending at `t_new`.
    fn trial(&mut self, h: f64, t_new: f64) -> Result<Trial<N>, SolveError<S::Error>> {
        let (t, y, k1) = (self.t, self.y, self.f);
        let (sys, stats) = (&self.system, &mut self.stats);
        let k2 = eval(sys, stats, t + C2 * h, &(y + k1 * (h * A21)))?;
        let k3 = eval(sys, stats, t + C3 * h, &(y + (k1 * A31 + k2 * A32) * h))?;
        let y4 = y + (k1 * A41 + k2 * A42 + k3 * A43) * h;
        let k4 = eval(sys, stats, t + C4 * h, &y4)?;
        let y5 = y + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * h;
        let k5 = eval(sys, stats, t + C5 * h, &y5)?;
        let y6 = y + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * h;
        let k6 = eval(sys, stats, t_new, &y6)?;
        let y1 = y + (k1 * A71 + k3 * A73 + k4 * A74 + k5 * A75 + k6 * A76) * h;
        let k7 = eval(sys, stats, t_new, &y1)?;
        let delta = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
        let err = self.error_norm(&delta, &y, &y1);
        Ok(Trial { k: [k1, k2, k3, k4, k5, k6, k7], y1, err })
    }

    /// Return `√(1/N Σᵢ (δᵢ / scᵢ)²)` with `scᵢ = atolᵢ + rtolᵢ max(|y₀ᵢ|, |y₁ᵢ|)`.
    fn error_norm(
        &self,
        delta: &SVector<f64, N>,
        y0: &SVector<f64, N>,
        y1: &SVector<f64, N>,
    ) -> f64 {
        let sum: f64 = (0..N)
            .map(|i| {
                let sc = self.options.scale(i, math::max(math::abs(y0[i]), math::abs(y1[i])));
                ratio(delta[i], sc)
            })
            .map(|r| r * r)
            .sum();
        math::sqrt(sum / N.max(1) as f64)
    }

    /// Decide on a trial step `h` with error `err`; return `(accepted, next step size)`.
    fn control(&mut self, err: f64, h: f64) -> (bool, f64) {
        let fac11 = math::powf(err, EXPO1);
        if err <= 1.0 {
            let fac = fac11 / math::powf(self.err_old, BETA) / SAFETY;
            let mut h_new =
                math::min(h / math::max(FACC2, math::min(FACC1, fac)), self.options.h_max());
            if self.rejected_last {
                h_new = math::min(h_new, h);
            }
            self.err_old = math::max(err, ERR_OLD_MIN);
            self.rejected_last = false;
            (true, h_new)
        } else {
            self.rejected_last = true;
            (false, h / math::min(FACC1, fac11 / SAFETY))
        }
    }

    /// Store the dense output of an accepted trial and move to `(t_new, y₁)` (FSAL swap).
    fn accept(&mut self, trial: &Trial<N>, h: f64, t_new: f64) {
        let [k1, _, k3, k4, k5, k6, k7] = &trial.k;
        let y_diff = trial.y1 - self.y;
        let bspl = k1 * h - y_diff;
        let r5 = (k1 * D1 + k3 * D3 + k4 * D4 + k5 * D5 + k6 * D6 + k7 * D7) * h;
        let r = [self.y, y_diff, bspl, y_diff - k7 * h - bspl, r5];
        self.dense = DenseStep { t_start: self.t, t_end: t_new, h, y_end: trial.y1, r };
        self.t = t_new;
        self.y = trial.y1;
        self.f = *k7;
        self.stats.accepted += 1;
    }

    /// Evaluate every event function at the current state.
    fn start_events<Ev: EventSet<S, N> + ?Sized>(
        &self,
        events: &mut Ev,
    ) -> Result<(), SolveError<S::Error>> {
        for index in 0..events.len() {
            if let Some(ev) = events.get(index) {
                ev.g_start = g_checked(ev, &self.system, index, self.t, &self.y)?;
                ev.root = None;
            }
        }
        Ok(())
    }

    /// Locate events in the last step, report them and the step; stop at a terminal one.
    fn finish_step<Ev: EventSet<S, N> + ?Sized>(
        &mut self,
        events: &mut Ev,
        observer: &mut impl FnMut(Observation<'_, N>),
    ) -> Result<Option<EventHit<N>>, SolveError<S::Error>> {
        let t_stop = self.locate_events(events)?;
        let mut stop = None;
        while let Some((index, t, direction, terminal)) = next_root(events, t_stop) {
            let hit = EventHit { index, t, y: self.dense.eval(t), direction, terminal };
            observer(Observation::Event(&hit));
            if terminal && stop.is_none() {
                stop = Some(hit);
            }
        }
        if let Some(hit) = &stop {
            self.truncate(hit.t, hit.y);
        }
        observer(Observation::Step(&self.dense));
        Ok(stop)
    }

    /// Find each event's root in the last step; return the earliest terminal root time.
    fn locate_events<Ev: EventSet<S, N> + ?Sized>(
        &self,
        events: &mut Ev,
    ) -> Result<f64, SolveError<S::Error>> {
        let (dense, sys) = (&self.dense, &self.system);
        let mut t_stop = f64::INFINITY;
        for index in 0..events.len() {
            let Some(ev) = events.get(index) else {
                continue;
            };
            let (g0, g1) = (ev.g_start, g_checked(ev, sys, index, dense.t_end, &dense.y_end)?);
            ev.g_start = g1;
            let Some(sense) = ev.direction.crossing(g0, g1) else {
                continue;
            };
            let t = locate_root(ev, sys, index, dense, g0, g1)?;
            ev.root = Some((t, sense));
            if ev.terminal {
                t_stop = math::min(t_stop, t);
            }
        }
        Ok(t_stop)
    }

    /// Move the state back to an event at `t` inside the last step.
    fn truncate(&mut self, t: f64, y: SVector<f64, N>) {
        if t < self.t {
            self.t = t;
            self.y = y;
            self.f_valid = false;
            self.dense.t_end = t;
            self.dense.y_end = y;
        }
    }
}

/// Integrate `system` from `(t0, y0)` to `t_end`, locating `events` and showing each
/// accepted step and event to `observer` (which may record a time series via
/// [`DenseStep::get`]); stop early at a terminal event.
///
/// # Errors
/// Every [`SolveError`]: invalid options or times, step-size underflow, exhausted budget,
/// non-finite state, derivative or event value, or an error of [`System::rhs`].
///
/// # Examples
/// ```
/// use core::convert::Infallible;
/// use hill_core::dopri5::{solve, Event, FnSystem, Observation, Options};
/// use nalgebra::SVector;
/// // Harmonic oscillator x'' = −x from x = 1: x crosses zero falling at t = π/2.
/// let sys = FnSystem::new(|_t, y: &SVector<f64, 2>, dy: &mut SVector<f64, 2>| {
///     *dy = SVector::<f64, 2>::new(y[1], -y[0]);
///     Ok::<(), Infallible>(())
/// });
/// let mut zero = Event::new(|_, _t, y: &SVector<f64, 2>| y[0]).falling().terminal();
/// let mut steps = 0;
/// let obs = |o: Observation<'_, 2>| if let Observation::Step(_) = o { steps += 1 };
/// let sol = solve(sys, 0.0, SVector::<f64, 2>::new(1.0, 0.0), 10.0, &Options::new(1e-10, 1e-12), &mut zero, obs)?;
/// assert!((sol.t - core::f64::consts::FRAC_PI_2).abs() < 1e-10);
/// assert_eq!(sol.event.map(|e| e.index), Some(0));
/// assert_eq!(steps as u64, sol.stats.accepted);
/// # Ok::<(), hill_core::dopri5::SolveError<Infallible>>(())
/// ```
pub fn solve<S: System<N>, Ev: EventSet<S, N> + ?Sized, const N: usize>(
    system: S,
    t0: f64,
    y0: SVector<f64, N>,
    t_end: f64,
    options: &Options<N>,
    events: &mut Ev,
    observer: impl FnMut(Observation<'_, N>),
) -> Result<Solution<N>, SolveError<S::Error>> {
    let mut stepper = Stepper::new(system, t0, y0, options)?;
    let event = stepper.advance_to_with(t_end, events, observer)?;
    Ok(Solution { t: stepper.t, y: stepper.y, stats: stepper.stats, event })
}

/// Return `dy = f(t, y)`, counting the call and rejecting non-finite components.
fn eval<S: System<N>, const N: usize>(
    system: &S,
    stats: &mut Stats,
    t: f64,
    y: &SVector<f64, N>,
) -> Result<SVector<f64, N>, SolveError<S::Error>> {
    let mut dy = SVector::zeros();
    stats.nfev += 1;
    system.rhs(t, y, &mut dy).map_err(|error| SolveError::System { t, error })?;
    match dy.iter().position(|v| !v.is_finite()) {
        Some(component) => Err(SolveError::NonFiniteDerivative { t, component }),
        None => Ok(dy),
    }
}

/// Reject a state with a non-finite component.
fn check_state<E, const N: usize>(t: f64, y: &SVector<f64, N>) -> Result<(), SolveError<E>> {
    match y.iter().position(|v| !v.is_finite()) {
        Some(component) => Err(SolveError::NonFiniteState { t, component }),
        None => Ok(()),
    }
}

/// Return `x / sc`, with `0 / 0 = 0` (a zero component under pure relative tolerance).
fn ratio(x: f64, sc: f64) -> f64 {
    if x == 0.0 { 0.0 } else { x / sc }
}

/// Hairer's initial step: `h₀ = 0.01 ‖y₀‖/‖f₀‖`, then `h = min(100 h₀, (0.01 / max(‖f₀‖, ‖f'‖))^(1/5), h_max)`
/// with `‖f'‖ ≈ ‖f(t₀ + h₀, y₀ + h₀ f₀) − f₀‖ / h₀` (norms weighted by `atol + rtol |y₀|`).
fn hinit<S: System<N>, const N: usize>(
    system: &S,
    stats: &mut Stats,
    options: &Options<N>,
    t0: f64,
    y0: &SVector<f64, N>,
    f0: &SVector<f64, N>,
) -> Result<f64, SolveError<S::Error>> {
    let sc = SVector::<f64, N>::from_fn(|i, _| options.scale(i, math::abs(y0[i])));
    let norm2 =
        |v: &SVector<f64, N>| (0..N).map(|i| ratio(v[i], sc[i])).map(|r| r * r).sum::<f64>();
    let (dnf, dny) = (norm2(f0), norm2(y0));
    let h = if dnf <= 1e-10 || dny <= 1e-10 { 1e-6 } else { math::sqrt(dny / dnf) * 0.01 };
    let h = math::min(h, options.h_max());
    let f1 = eval(system, stats, t0 + h, &(y0 + f0 * h))?;
    let der2 = math::sqrt(norm2(&(f1 - f0))) / h;
    let der12 = math::max(der2, math::sqrt(dnf));
    let h1 = if der12 <= 1e-15 { math::max(1e-6, h * 1e-3) } else { math::powf(0.01 / der12, 0.2) };
    Ok(math::min(math::min(100.0 * h, h1), options.h_max()))
}

/// Return `g(t, y)` of event `index`, rejecting a non-finite value.
fn g_checked<S, E, const N: usize>(
    ev: &mut DynEvent<'_, S, N>,
    system: &S,
    index: usize,
    t: f64,
    y: &SVector<f64, N>,
) -> Result<f64, SolveError<E>> {
    let g = (ev.g)(system, t, y);
    if g.is_finite() { Ok(g) } else { Err(SolveError::NonFiniteEvent { t, index }) }
}

/// Locate the root of `g(t, u(t))` on the dense output `u` where `g` goes `g₀ → g₁`.
///
/// Brent's method to a bracket of a few ulps; returns the bracket end where `g` already
/// has its new sign (or is zero), so the crossing is not seen again from there.
fn locate_root<S, E, const N: usize>(
    ev: &mut DynEvent<'_, S, N>,
    system: &S,
    index: usize,
    dense: &DenseStep<N>,
    g0: f64,
    g1: f64,
) -> Result<f64, SolveError<E>> {
    let (ta, tb) = (dense.t_start, dense.t_end);
    if g1 == 0.0 {
        return Ok(tb);
    }
    let scale = math::max(math::abs(ta), math::abs(tb));
    let mut g = |t: f64| g_checked(ev, system, index, t, &dense.eval(t));
    let (b, fb, c) = match roots::brent(&mut g, (ta, g0), (tb, g1), scale, ROOT_ITERATIONS)? {
        roots::Bracket::Converged { root, other } | roots::Bracket::Exhausted { root, other } => {
            (root.0, root.1, other.0)
        }
    };
    Ok(if fb == 0.0 || (fb > 0.0) == (g1 > 0.0) { b } else { c })
}

/// Take the earliest unreported root at or before `t_stop` out of `events`.
fn next_root<S, const N: usize, Ev: EventSet<S, N> + ?Sized>(
    events: &mut Ev,
    t_stop: f64,
) -> Option<(usize, f64, Direction, bool)> {
    let mut best: Option<(usize, f64)> = None;
    for index in 0..events.len() {
        if let Some((t, _)) = events.get(index).and_then(|ev| ev.root)
            && t <= t_stop
            && best.is_none_or(|(_, tb)| t < tb)
        {
            best = Some((index, t));
        }
    }
    let ev = events.get(best?.0)?;
    let (t, sense) = ev.root.take()?;
    Some((best?.0, t, sense, ev.terminal))
}
