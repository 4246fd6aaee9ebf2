//! `hill-ode`: a Dormand–Prince 5(4) ODE integrator with dense output and event
//! location, `#![no_std]` and allocation-free, with nalgebra [`SVector`](nalgebra::SVector) states.
//!
//! An explicit Runge–Kutta pair of orders 5 and 4 (Dormand & Prince 1980) with
//! first-same-as-last (FSAL) stages, following E. Hairer's `dopri5.f`
//! (Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed., section II.5):
//!
//! * local extrapolation: the 5th-order solution is propagated;
//! * error norm `err = √(1/N Σᵢ (δᵢ / scᵢ)²)` with
//!   `scᵢ = atolᵢ + rtolᵢ · max(|y₀ᵢ|, |y₁ᵢ|)`; a step is accepted when `err ≤ 1`;
//! * PI step control `h_new = h / fac`,
//!   `fac = clamp(err^(0.2 − 0.75 β) / (err_old^β · 0.9), 1/10, 1/0.2)`, `β = 0.04`
//!   (formed as `exp` of logarithms: no `powf` per step),
//!   with no step growth directly after a rejection;
//! * Hairer's automatic initial step (`hinit`) unless a first step is given;
//! * Shampine's 4th-order continuous extension ([`DenseStep`]) of every accepted step,
//!   formed only where it is evaluated;
//! * zero crossings of event functions `g(t, y)` located by Brent's method on the
//!   dense output ([`Event`]).
//!
//! Everything is allocation-free and generic over the state dimension `N`.
//! Integration runs forward in time (`t_end ≥ t0`).
//!
//! **Failing stages.** A right-hand side that fails inside a trial step with an error
//! its [`System::is_recoverable`] accepts (e.g. a state pushed out of the model's domain
//! by a too-long step) rejects that step; it is retried with a quarter of the step
//! size, as SUNDIALS CVODE does for recoverable right-hand-side failures, and counted in
//! [`Stats::stage_retries`]. After ten such failures in a row the failure is returned.
//! Every other failure — an error the system calls unrecoverable, a non-finite
//! derivative — ends the integration at once with the error and its time. The
//! automatic initial step's probe follows the same rule.
//!
//! **Pure relative control.** `atol = 0` is allowed where `rtol > 0`: a component is
//! then weighted by `rtol · max(|y₀ᵢ|, |y₁ᵢ|)` over each step (as in SciPy's `solve_ivp`),
//! and one that is exactly zero at `t0` is left out of the initial-step estimate
//! rather than dividing by its zero weight.
//!
//! **Cost accounting** ([`Stats::nfev`]): one right-hand-side call at `t0`, one more
//! for the automatic initial step, six per attempted step (accepted or rejected), and
//! one to refresh the FSAL derivative after [`Stepper::system_mut`] or after a
//! terminal event when integration continues; a stage retry adds the calls its failed
//! attempt made (one to six) and a retried initial-step probe one each. Event
//! functions are not counted.
//!
//! ```
//! use core::convert::Infallible;
//! use hill_ode::{solve, Options, System};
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
//! # Ok::<(), hill_ode::SolveError<Infallible>>(())
//! ```
//!
//! # Layout
//!
//! | module | contents |
//! |---|---|
//! | `system` | [`System`] (the problem `y' = f(t, y)`), [`FnSystem`] (a closure as a system) |
//! | `options` | [`Options`], [`Tolerance`] (scalar or per component), [`Tolerances`] (a scalar pair) |
//! | `tableau` | Butcher tableau, error weights, dense-output and controller constants |
//! | `stepper` | [`Stepper`]: the step-wise API, step-size control, initial step |
//! | `dense` | [`DenseStep`]: the continuous extension of an accepted step |
//! | `events` | [`Event`], [`EventSet`], [`Direction`], [`EventHit`] and their location |
//! | `solve` | [`solve`], [`Observation`], [`Solution`] |
//! | `stats`, `error` | [`Stats`]; [`SolveError`], [`InvalidTolerance`], [`Allowed`] |
//! | [`roots`] | Brent's bracketed root finder (also an advanced API for dependent crates) |
//! | [`math`] | the float functions of the selected backend (`std` or `libm`) |
//!
//! Features: `std` (default) or `libm` select the float functions (`sqrt`, `powf`);
//! one of them is required. `hill-core` (the Haeufle et al. 2014 muscle model)
//! re-exports this crate as `hill_core::dopri5`.
#![no_std]
#![deny(missing_docs)]
#![warn(clippy::std_instead_of_core)]

#[cfg(feature = "std")]
extern crate std;

mod dense;
mod error;
mod events;
pub mod math;
mod number;
mod options;
pub mod roots;
mod solve;
mod stats;
mod stepper;
mod system;
mod tableau;

pub use dense::DenseStep;
pub use error::{Allowed, InvalidTolerance, SolveError};
pub use events::{Direction, DynEvent, Event, EventHit, EventSet};
pub use number::Num;
pub use options::{Options, Tolerance, Tolerances};
pub use solve::{Observation, Solution, solve};
pub use stats::Stats;
pub use stepper::Stepper;
pub use system::{FnSystem, System};

/// The README's example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
