//! The Dormand–Prince 5(4) stepper (Hairer's `dopri5.f`, Hairer, Nørsett & Wanner,
//! *Solving ODEs I*, section II.5): FSAL stages, local extrapolation, the RMS error norm,
//! the PI step-size controller with Hairer's automatic first step, retries of trial steps
//! whose stages fail, dense output of every accepted step and event location at step
//! ends. [`Stepper`] is the step-wise API for co-simulation; [`solve`](crate::solve)
//! drives it to an end time.

use nalgebra::SVector;

use crate::dense::DenseStep;
use crate::error::{Allowed, SolveError};
use crate::events::{EventHit, EventSet, g_checked, locate_root, next_root};
use crate::math;
use crate::options::Options;
use crate::solve::Observation;
use crate::stats::Stats;
use crate::system::System;
use crate::tableau::*;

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
/// use hill_ode::{FnSystem, Options, Stepper};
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
/// # Ok::<(), hill_ode::SolveError<Infallible>>(())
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
    /// `ln(err_old)` of the PI controller (the previous accepted error, at least 1e-4).
    ln_err_old: f64,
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
            ln_err_old: math::ln(ERR_OLD_MIN),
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
                Err(e) if self.recoverable(&e) && stage_failures < MAX_STAGE_FAILURES => {
                    // A trial stage left the system's domain: retry a shorter step.
                    stage_failures += 1;
                    last_failure = Some(e);
                    self.stats.stage_retries += 1;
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

    /// Return whether `e` is a failure a shorter step may cure: a [`SolveError::System`]
    /// error that [`System::is_recoverable`] accepts.
    fn recoverable(&self, e: &SolveError<S::Error>) -> bool {
        match e {
            SolveError::System { error, .. } => self.system.is_recoverable(error),
            _ => false,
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
    ///
    /// The PI factor `err^EXPO1 / err_old^BETA` is formed as `exp(EXPO1 ln err − BETA ln err_old)`
    /// with `ln err_old` kept from the previous accepted step: one `ln` and one `exp` per
    /// step instead of two `powf`, the same factor to a few ulps.
    fn control(&mut self, err: f64, h: f64) -> (bool, f64) {
        let ln_err = math::ln(err);
        if err <= 1.0 {
            let fac = math::exp(EXPO1 * ln_err - BETA * self.ln_err_old) / SAFETY;
            let mut h_new =
                math::min(h / math::max(FACC2, math::min(FACC1, fac)), self.options.h_max());
            if self.rejected_last {
                h_new = math::min(h_new, h);
            }
            self.ln_err_old = math::max(ln_err, LN_ERR_OLD_MIN);
            self.rejected_last = false;
            (true, h_new)
        } else {
            self.rejected_last = true;
            (false, h / math::min(FACC1, math::exp(EXPO1 * ln_err) / SAFETY))
        }
    }

    /// Store the dense output of an accepted trial and move to `(t_new, y₁)` (FSAL swap).
    fn accept(&mut self, trial: &Trial<N>, h: f64, t_new: f64) {
        let [k1, _, k3, k4, k5, k6, k7] = trial.k;
        self.dense = DenseStep {
            t_start: self.t,
            t_end: t_new,
            h,
            y_start: self.y,
            y_end: trial.y1,
            y_full: trial.y1,
            k: [k1, k3, k4, k5, k6, k7],
        };
        self.t = t_new;
        self.y = trial.y1;
        self.f = k7;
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
#[inline]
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
    // A component with zero weight (atol = 0 and y0 = 0: pure relative control) says
    // nothing about the scale of the step; leave it out of the norms.
    let weighted = |i: usize, x: f64| if sc[i] > 0.0 { ratio(x, sc[i]) } else { 0.0 };
    let norm2 = |v: &SVector<f64, N>| (0..N).map(|i| weighted(i, v[i])).map(|r| r * r).sum::<f64>();
    let (dnf, dny) = (norm2(f0), norm2(y0));
    let h = if dnf <= 1e-10 || dny <= 1e-10 { 1e-6 } else { math::sqrt(dny / dnf) * 0.01 };
    let mut h = math::min(h, options.h_max());
    // The probe is a trial stage: a recoverable failure retries it closer to t0.
    let mut failures = 0;
    let f1 = loop {
        match eval(system, stats, t0 + h, &(y0 + f0 * h)) {
            Ok(f1) => break f1,
            Err(SolveError::System { t, error })
                if system.is_recoverable(&error) && failures < MAX_STAGE_FAILURES =>
            {
                failures += 1;
                stats.stage_retries += 1;
                h *= STAGE_FAILURE_SHRINK;
                if h < UNDERFLOW * math::abs(t0) || t0 + h == t0 {
                    return Err(SolveError::System { t, error });
                }
            }
            Err(e) => return Err(e),
        }
    };
    let der2 = math::sqrt(norm2(&(f1 - f0))) / h;
    let der12 = math::max(der2, math::sqrt(dnf));
    let h1 = if der12 <= 1e-15 { math::max(1e-6, h * 1e-3) } else { math::powf(0.01 / der12, 0.2) };
    Ok(math::min(math::min(100.0 * h, h1), options.h_max()))
}
