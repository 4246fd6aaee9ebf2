//! The one-call driver [`solve`]: integrate from `(t0, y0)` to `t_end` with events,
//! showing every accepted step and located event to an observer ([`Observation`]),
//! and return the final state ([`Solution`]).

use nalgebra::SVector;

use crate::dense::DenseStep;
use crate::error::SolveError;
use crate::events::{EventHit, EventSet};
use crate::options::Options;
use crate::stats::Stats;
use crate::stepper::Stepper;
use crate::system::System;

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
/// use hill_ode::{solve, Event, FnSystem, Observation, Options};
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
/// # Ok::<(), hill_ode::SolveError<Infallible>>(())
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
    Ok(Solution { t: stepper.t(), y: *stepper.y(), stats: stepper.stats(), event })
}
