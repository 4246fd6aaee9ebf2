//! The simulation driver: integrate an [`ArmModel`] from its equilibrium start to `t_end`
//! with the Dormand–Prince 5(4) integrator (`hill_ode`), locate the reach time and the
//! peaks of `φ̇` and `φ` on the dense output, and show samples (every step or given
//! times) to an observer; [`ArmModel::run`] collects them (feature `alloc`).

use core::cell::Cell;

use nalgebra::SVector;

use crate::contraction::Flags;
use crate::dopri5::{DenseStep, Event, Observation, Options, System, Tolerances, solve};
use crate::error::{Allowed, HillError};
use crate::numeric::roots::{self, Bracket};

use super::DEG;
use super::motion::{ArmModel, MuscleSample};
use super::params::state;
use super::summary::Summary;
use super::work::WorkQuadrature;
use crate::error::SimulationError;

/// When the observer of [`ArmModel::simulate`] is called.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SampleTimes<'a> {
    /// Never: a summary-only run (no muscle evaluations beyond the integrator's).
    None,
    /// At `t = 0` and after every accepted step.
    Steps,
    /// At these times (ascending, within `[0, t_end]`), from the dense output.
    At(&'a [f64]),
}

/// The state of the arm and both muscles at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Elbow angle φ (°).
    pub phi_deg: f64,
    /// Angular velocity φ̇ (°/s).
    pub omega_deg_s: f64,
    /// State vector; the first [`ArmModel::dim`] entries are used.
    pub y: [f64; 6],
    /// Flexor, then extensor.
    pub muscles: [MuscleSample; 2],
}

impl ArmModel {
    /// Integrate the scenario from 0 to `t_end` with the crate's Dormand–Prince 5(4) and
    /// summarise it; `observer` sees every sample (see [`SampleTimes`]).
    ///
    /// `t_reach`, the peak of `φ̇` and the peak of `φ` are located on the dense output
    /// (zero crossings of `φ − φ_target` and `φ̇` as events, of the interpolated `φ̈`
    /// within each step), so they do not depend on where the steps happen to fall. An
    /// arm that starts at or past the target (`phi0_deg ≥ phi_des_deg − reach_tol_deg`)
    /// reaches it at `t = 0`.
    ///
    /// # Errors
    /// [`SimulationError::Setup`] for bad tolerances or sample times, otherwise the integration's
    /// error with the time at which it happened.
    pub fn simulate(
        &self,
        tol: Tolerances,
        times: SampleTimes<'_>,
        observer: &mut dyn FnMut(&Sample),
    ) -> Result<Summary, SimulationError> {
        self.simulate_observed(tol, times, observer, None)
    }

    /// [`Self::simulate`], with the work ledger (if any) shown every accepted step.
    pub(super) fn simulate_observed(
        &self,
        tol: Tolerances,
        times: SampleTimes<'_>,
        observer: &mut dyn FnMut(&Sample),
        ledger: Option<&mut WorkQuadrature<'_>>,
    ) -> Result<Summary, SimulationError> {
        if let SampleTimes::At(t_eval) = times {
            self.check_times(t_eval)?;
        }
        match self.dim() {
            4 => self.simulate_n::<4>(tol, times, observer, ledger),
            _ => self.simulate_n::<6>(tol, times, observer, ledger),
        }
    }

    /// Check that sample times are finite, ascending and within `[0, t_end]`.
    fn check_times(&self, t_eval: &[f64]) -> Result<(), HillError> {
        let mut prev = 0.0;
        for &t in t_eval {
            HillError::check_input("t_eval", t, Allowed::Closed(prev, self.arm.t_end))?;
            prev = t;
        }
        Ok(())
    }

    /// Build the [`Sample`] of state `y` at time `t`.
    fn sample(&self, t: f64, y: &[f64]) -> Result<Sample, HillError> {
        let mut full = [0.0; 6];
        full[..y.len()].copy_from_slice(y);
        Ok(Sample {
            t,
            phi_deg: y[state::PHI] * DEG,
            omega_deg_s: y[state::OMEGA] * DEG,
            y: full,
            muscles: self.muscle_samples(y)?,
        })
    }

    fn simulate_n<const N: usize>(
        &self,
        tol: Tolerances,
        times: SampleTimes<'_>,
        observer: &mut dyn FnMut(&Sample),
        mut ledger: Option<&mut WorkQuadrature<'_>>,
    ) -> Result<Summary, SimulationError> {
        let mut y0 = SVector::<f64, N>::zeros();
        self.initial_state(y0.as_mut_slice())?;
        let options = Options::new(tol.rtol, tol.atol);
        let phi_target = (self.arm.phi_des_deg - self.arm.reach_tol_deg) / DEG;
        let mut events = (
            Event::new(move |_: &&Ode<'_>, _t, y: &SVector<f64, N>| y[state::PHI] - phi_target)
                .rising(),
            Event::new(|_: &&Ode<'_>, _t, y: &SVector<f64, N>| y[state::OMEGA]).falling(),
        );
        let mut peaks = Peaks::new(y0[state::PHI], y0[state::OMEGA]);
        if y0[state::PHI] >= phi_target {
            // Already at or past the target: the event "φ reaches φ_target" happens at t0.
            peaks.t_reach = Some(0.0);
        }
        let mut sampler = Sampler { model: self, times, next: 0, error: None, observer };
        sampler.start(y0.as_slice());
        let ode = Ode { model: self, flags: Cell::new([Flags::NONE; 2]) };
        let solution =
            solve(&ode, 0.0, y0, self.arm.t_end, &options, &mut events, |obs| match obs {
                Observation::Event(hit) => peaks.event(hit.index, hit.t, hit.y.as_slice()),
                Observation::Step(step) => {
                    peaks.step(step);
                    sampler.step(step);
                    if let Some(l) = ledger.as_deref_mut() {
                        l.step(step);
                    }
                }
            })
            .map_err(SimulationError::from_solve)?;
        if let Some(e) = sampler.error {
            return Err(SimulationError::Model { t: e.0, error: e.1 });
        }
        let [flexor_flags, extensor_flags] = ode.flags.get();
        Ok(Summary {
            model: self.variant,
            t_reach_s: peaks.t_reach,
            omega_max_deg_s: peaks.omega_max.1 * DEG,
            t_omega_max_s: peaks.omega_max.0,
            phi_max_deg: peaks.phi_max * DEG,
            phi_end_deg: solution.y[state::PHI] * DEG,
            rhs_evals: solution.stats.nfev,
            steps_accepted: solution.stats.accepted,
            steps_rejected: solution.stats.rejected,
            stage_retries: solution.stats.stage_retries,
            flexor_flags,
            extensor_flags,
        })
    }
}

/// The arm's ODE as a [`System`] of dimension `N` (4, or 6 with activation dynamics),
/// collecting the union of both muscles' flags over every right-hand-side call.
struct Ode<'a> {
    model: &'a ArmModel,
    flags: Cell<[Flags; 2]>,
}

impl<const N: usize> System<N> for Ode<'_> {
    type Error = HillError;
    #[inline]
    fn rhs(&self, _t: f64, y: &SVector<f64, N>, dy: &mut SVector<f64, N>) -> Result<(), HillError> {
        let [f, e] = self.model.derivatives(y.as_slice(), dy.as_mut_slice())?;
        let [uf, ue] = self.flags.get();
        self.flags.set([uf | f, ue | e]);
        Ok(())
    }

    /// A trial state outside the muscle model's domain is cured by a shorter step;
    /// invalid parameters or singular coefficients are not.
    fn is_recoverable(&self, error: &HillError) -> bool {
        error.is_recoverable()
    }
}

/// Running extremes and the reach time, from step ends and located events.
struct Peaks {
    t_reach: Option<f64>,
    /// `(t, φ̇)` of the largest `φ̇` so far (rad/s).
    omega_max: (f64, f64),
    /// Largest `φ` so far (rad).
    phi_max: f64,
}

impl Peaks {
    fn new(phi0: f64, omega0: f64) -> Self {
        Peaks { t_reach: None, omega_max: (0.0, omega0), phi_max: phi0 }
    }

    /// Take a state into account (step ends and event points).
    fn point(&mut self, t: f64, y: &[f64]) {
        if y[state::OMEGA] > self.omega_max.1 {
            self.omega_max = (t, y[state::OMEGA]);
        }
        self.phi_max = self.phi_max.max(y[state::PHI]);
    }

    /// Take an accepted step into account: its end, and a maximum of `φ̇` inside it.
    ///
    /// The dense output's derivative equals `φ̈` at both step ends (Hermite), so a sign
    /// change `+ → −` brackets the peak, located by Brent on the interpolant's derivative
    /// — no extra right-hand-side calls.
    fn step<const N: usize>(&mut self, step: &DenseStep<N>) {
        self.point(step.t_end(), step.y_end().as_slice());
        let accel = |t: f64| step.derivative(t)[state::OMEGA];
        let (t0, t1) = (step.t_start(), step.t_end());
        let (a0, a1) = (accel(t0), accel(t1));
        if a0 > 0.0 && a1 <= 0.0 && t1 > t0 {
            let mut g = |t| Ok::<f64, core::convert::Infallible>(accel(t));
            let t = match roots::brent(&mut g, (t0, a0), (t1, a1), t1, 100) {
                Ok(Bracket::Converged { root, .. } | Bracket::Exhausted { root, .. }) => root.0,
                Err(never) => match never {},
            };
            self.point(t, step.eval(t).as_slice());
        }
    }

    /// Event 0 is the target crossing; event 1 a maximum of `φ`.
    fn event(&mut self, index: usize, t: f64, y: &[f64]) {
        if index == 0 && self.t_reach.is_none() {
            self.t_reach = Some(t);
        }
        self.point(t, y);
    }
}

/// Calls the observer at the requested times.
struct Sampler<'a, 'o> {
    model: &'a ArmModel,
    times: SampleTimes<'a>,
    next: usize,
    error: Option<(f64, HillError)>,
    observer: &'o mut dyn FnMut(&Sample),
}

impl Sampler<'_, '_> {
    fn emit(&mut self, t: f64, y: &[f64]) {
        if self.error.is_some() {
            return;
        }
        match self.model.sample(t, y) {
            Ok(s) => (self.observer)(&s),
            Err(e) => self.error = Some((t, e)),
        }
    }

    /// Sample the initial state (always with `Steps`; with `At` for times equal to 0).
    fn start(&mut self, y0: &[f64]) {
        match self.times {
            SampleTimes::None => {}
            SampleTimes::Steps => self.emit(0.0, y0),
            SampleTimes::At(ts) => {
                while self.next < ts.len() && ts[self.next] <= 0.0 {
                    self.next += 1;
                    self.emit(0.0, y0);
                }
            }
        }
    }

    fn step<const N: usize>(&mut self, step: &DenseStep<N>) {
        match self.times {
            SampleTimes::None => {}
            SampleTimes::Steps => self.emit(step.t_end(), step.y_end().as_slice()),
            SampleTimes::At(ts) => {
                while self.next < ts.len() && ts[self.next] <= step.t_end() {
                    let t = ts[self.next];
                    self.next += 1;
                    let y = if t == step.t_end() { *step.y_end() } else { step.eval(t) };
                    self.emit(t, y.as_slice());
                }
            }
        }
    }
}

/// A run with its samples (needs the `alloc` feature).
#[cfg(feature = "alloc")]
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// The summary.
    pub summary: Summary,
    /// Every sample, in time order.
    pub samples: alloc::vec::Vec<Sample>,
}

#[cfg(feature = "alloc")]
impl ArmModel {
    /// Simulate and collect the samples: every accepted step, or the times `t_eval`.
    ///
    /// # Errors
    /// As [`ArmModel::simulate`].
    pub fn run(&self, tol: Tolerances, t_eval: Option<&[f64]>) -> Result<Run, SimulationError> {
        let mut samples = alloc::vec::Vec::new();
        let times = t_eval.map_or(SampleTimes::Steps, SampleTimes::At);
        let summary = self.simulate(tol, times, &mut |s| samples.push(*s))?;
        Ok(Run { summary, samples })
    }
}
