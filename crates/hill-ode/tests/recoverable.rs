//! Which failures the integrator retries: only errors the system calls recoverable
//! (`System::is_recoverable`), counted in `Stats::stage_retries`; everything else ends
//! the integration at once with the error and its time — in trial steps and in the
//! initial-step probe alike. And pure relative control (`atol = 0`).

use core::cell::Cell;
use core::convert::Infallible;

use hill_ode::{Options, SolveError, Stepper, System, solve};
use nalgebra::SVector;

type V1 = SVector<f64, 1>;
type V2 = SVector<f64, 2>;

/// `y' = 1` failing for `t > t_bad` with `error` (recoverable or not), or NaN; counts
/// the failing calls.
struct Failing {
    t_bad: f64,
    recoverable: bool,
    nan: bool,
    failures: Cell<u32>,
}

impl Failing {
    fn new(t_bad: f64, recoverable: bool, nan: bool) -> Self {
        Failing { t_bad, recoverable, nan, failures: Cell::new(0) }
    }
}

impl System<1> for Failing {
    type Error = &'static str;
    fn rhs(&self, t: f64, _y: &V1, dy: &mut V1) -> Result<(), &'static str> {
        if t <= self.t_bad {
            dy[0] = 1.0;
            return Ok(());
        }
        self.failures.set(self.failures.get() + 1);
        if self.nan {
            dy[0] = f64::NAN;
            Ok(())
        } else {
            Err("invalid parameter")
        }
    }

    fn is_recoverable(&self, _error: &&'static str) -> bool {
        self.recoverable
    }
}

fn no_observer<const N: usize>(_: hill_ode::Observation<'_, N>) {}

#[test]
fn an_unrecoverable_error_ends_the_integration_at_the_first_failing_stage() {
    let sys = Failing::new(0.25, false, false);
    let mut st = Stepper::new(&sys, 0.0, V1::new(0.0), &Options::default()).unwrap();
    let err = st.advance_to(1.0).unwrap_err();
    let SolveError::System { t, error } = err else { panic!("{err:?}") };
    assert_eq!(error, "invalid parameter");
    assert!(t > 0.25 && t <= 1.0, "t = {t}");
    // Exactly one call failed: no retry at a quarter step, nothing counted as rejected.
    assert_eq!(sys.failures.get(), 1);
    assert_eq!((st.stats().rejected, st.stats().stage_retries), (0, 0));
}

#[test]
fn a_non_finite_derivative_is_not_retried() {
    let sys = Failing::new(0.25, true, true);
    let err =
        solve(&sys, 0.0, V1::new(0.0), 1.0, &Options::default(), &mut (), no_observer).unwrap_err();
    assert!(matches!(err, SolveError::NonFiniteDerivative { component: 0, .. }), "{err:?}");
    assert_eq!(sys.failures.get(), 1);
}

#[test]
fn a_recoverable_error_is_retried_ten_times_and_counted_as_stage_retries() {
    // The domain ends at t = 0.25 for good: ten retries at quarter steps, then the error.
    let sys = Failing::new(0.25, true, false);
    let mut st = Stepper::new(&sys, 0.0, V1::new(0.0), &Options::default()).unwrap();
    let err = st.advance_to(1.0).unwrap_err();
    assert!(matches!(err, SolveError::System { error: "invalid parameter", .. }), "{err:?}");
    assert!(st.stats().stage_retries >= 10, "{:?}", st.stats());
    assert_eq!(st.stats().rejected, 0, "stage retries are not error-estimate rejections");
}

/// `y' = −y` whose right-hand side is defined only for `t ≤ t_max` (recoverably or not).
#[derive(Debug)]
struct ShortDomain {
    t_max: f64,
    recoverable: bool,
}

impl System<1> for ShortDomain {
    type Error = &'static str;
    fn rhs(&self, t: f64, y: &V1, dy: &mut V1) -> Result<(), &'static str> {
        if t > self.t_max {
            return Err("outside the domain");
        }
        dy[0] = -y[0];
        Ok(())
    }

    fn is_recoverable(&self, _error: &&'static str) -> bool {
        self.recoverable
    }
}

#[test]
fn the_initial_step_probe_retries_a_recoverable_failure_closer_to_t0() {
    // Hairer's probe sits at h₀ = 0.01 ‖y₀‖/‖f₀‖ = 0.01, outside the domain t ≤ 0.005.
    let sys = ShortDomain { t_max: 0.005, recoverable: true };
    let opts = Options::new(1e-8, 1e-10);
    let sol = solve(sys, 0.0, V1::new(1.0), 0.004, &opts, &mut (), no_observer).unwrap();
    assert!((sol.y[0] - (-0.004f64).exp()).abs() < 1e-9);
    assert!(sol.stats.stage_retries >= 1, "{:?}", sol.stats);
}

#[test]
fn the_initial_step_probe_fails_at_once_on_an_unrecoverable_error() {
    let sys = ShortDomain { t_max: 0.005, recoverable: false };
    let err = Stepper::new(sys, 0.0, V1::new(1.0), &Options::new(1e-8, 1e-10)).unwrap_err();
    let SolveError::System { t, error } = err else { panic!("{err:?}") };
    assert_eq!(error, "outside the domain");
    assert!((t - 0.01).abs() < 1e-15, "the probe's time, t = {t}");
}

/// `x'' = −x`: `(x, x') = (cos t, −sin t)` from `(1, 0)`.
struct Oscillator;

impl System<2> for Oscillator {
    type Error = Infallible;
    fn rhs(&self, _t: f64, y: &V2, dy: &mut V2) -> Result<(), Infallible> {
        *dy = V2::new(y[1], -y[0]);
        Ok(())
    }
}

#[test]
fn pure_relative_control_works_with_a_component_that_starts_at_zero() {
    // atol = 0 and x'(0) = 0: the zero weight of x' at t0 must not make h₀ = 0.
    let opts = Options::new(1e-9, 0.0);
    let sol = solve(Oscillator, 0.0, V2::new(1.0, 0.0), 2.0, &opts, &mut (), no_observer).unwrap();
    assert!((sol.y[0] - 2f64.cos()).abs() < 1e-7, "{}", sol.y[0]);
    assert!((sol.y[1] + 2f64.sin()).abs() < 1e-7, "{}", sol.y[1]);
    assert!(sol.stats.accepted > 5);
}
