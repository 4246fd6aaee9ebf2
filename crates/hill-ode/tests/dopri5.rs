//! Dormand–Prince 5(4): convergence order, tolerance proportionality, dense output,
//! events, SciPy agreement, failure paths, step-wise API and work statistics.
//!
//! Expected values come from analytic solutions or from SciPy's `solve_ivp(RK45)`
//! (`tests/data/scipy_reference/`), never from this integrator's own output.

use core::convert::Infallible;
use core::f64::consts::{FRAC_PI_2, PI};
use std::fmt;

use approx::assert_abs_diff_eq;
use hill_ode::{
    Direction, Event, FnSystem, Observation, Options, SolveError, Stepper, System, Tolerance, solve,
};
use nalgebra::SVector;
use proptest::prelude::*;

type V1 = SVector<f64, 1>;
type V2 = SVector<f64, 2>;

/// `y' = −λ y`, solution `y₀ e^{−λ t}`.
#[derive(Debug)]
struct Decay(f64);

impl System<1> for Decay {
    type Error = Infallible;
    fn rhs(&self, _t: f64, y: &V1, dy: &mut V1) -> Result<(), Infallible> {
        dy[0] = -self.0 * y[0];
        Ok(())
    }
}

/// `x'' = −x` as `(x, v)`; from `(1, 0)` the solution is `(cos t, −sin t)`.
#[derive(Debug, Clone, Copy)]
struct Oscillator;

impl System<2> for Oscillator {
    type Error = Infallible;
    fn rhs(&self, _t: f64, y: &V2, dy: &mut V2) -> Result<(), Infallible> {
        *dy = V2::new(y[1], -y[0]);
        Ok(())
    }
}

fn cos_sin(t: f64) -> V2 {
    V2::new(t.cos(), -t.sin())
}

/// Van der Pol oscillator, `μ = 1`.
#[derive(Debug)]
struct VanDerPol;

impl System<2> for VanDerPol {
    type Error = Infallible;
    fn rhs(&self, _t: f64, y: &V2, dy: &mut V2) -> Result<(), Infallible> {
        *dy = V2::new(y[1], (1.0 - y[0] * y[0]) * y[1] - y[0]);
        Ok(())
    }
}

/// Lotka–Volterra with `a = 1.5, b = 1, c = 3, d = 1` (as in make_reference.py).
#[derive(Debug)]
struct LotkaVolterra;

impl System<2> for LotkaVolterra {
    type Error = Infallible;
    fn rhs(&self, _t: f64, y: &V2, dy: &mut V2) -> Result<(), Infallible> {
        *dy = V2::new(1.5 * y[0] - y[0] * y[1], -3.0 * y[1] + y[0] * y[1]);
        Ok(())
    }
}

/// `y' = 1`.
#[derive(Debug)]
struct Ramp;

impl System<1> for Ramp {
    type Error = Infallible;
    fn rhs(&self, _t: f64, _y: &V1, dy: &mut V1) -> Result<(), Infallible> {
        dy[0] = 1.0;
        Ok(())
    }
}

/// Options that force steps of exactly `h` (tolerances so loose every step is accepted).
fn fixed_step<const N: usize>(h: f64) -> Options<N> {
    Options::new(1e10, 1e10).with_max_step(h).with_first_step(h)
}

/// Least-squares slope of `ln e` against `ln h`.
fn log_log_slope(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (xs, ys): (Vec<f64>, Vec<f64>) = points.iter().map(|&(h, e)| (h.ln(), e.ln())).unzip();
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

fn no_observer<const N: usize>(_: Observation<'_, N>) {}

// ---------------------------------------------------------------- convergence order

#[test]
fn fixed_steps_converge_with_order_five_on_exponential_decay() {
    let points: Vec<(f64, f64)> = [4u32, 8, 16, 32]
        .iter()
        .map(|&n| {
            let h = 2.0 / f64::from(n);
            let sol =
                solve(Decay(1.0), 0.0, V1::new(1.0), 2.0, &fixed_step(h), &mut (), no_observer)
                    .unwrap();
            assert_eq!(sol.stats.accepted, u64::from(n));
            assert_eq!(sol.stats.rejected, 0);
            (h, (sol.y[0] - (-2.0f64).exp()).abs())
        })
        .collect();
    let slope = log_log_slope(&points);
    println!("exponential decay: (h, error) = {points:?}, slope {slope:.3}");
    assert!((4.5..5.7).contains(&slope), "slope {slope}");
}

#[test]
fn fixed_steps_converge_with_order_five_on_harmonic_oscillator() {
    let t_end = 2.0 * PI;
    let points: Vec<(f64, f64)> = [8u32, 16, 32, 64]
        .iter()
        .map(|&n| {
            let h = t_end / f64::from(n);
            let sol = solve(
                Oscillator,
                0.0,
                V2::new(1.0, 0.0),
                t_end,
                &fixed_step(h),
                &mut (),
                no_observer,
            )
            .unwrap();
            assert_eq!(sol.stats.accepted, u64::from(n));
            (h, (sol.y - cos_sin(t_end)).norm())
        })
        .collect();
    let slope = log_log_slope(&points);
    println!("harmonic oscillator: (h, error) = {points:?}, slope {slope:.3}");
    assert!((4.5..5.7).contains(&slope), "slope {slope}");
}

// ---------------------------------------------------------------- tolerance proportionality

#[test]
fn global_error_decreases_with_tolerance() {
    let t_end = 10.0;
    let mut errors = Vec::new();
    for k in 3..=11 {
        let rtol = 10f64.powi(-k);
        let options = Options::new(rtol, rtol * 1e-2);
        let sol = solve(Oscillator, 0.0, V2::new(1.0, 0.0), t_end, &options, &mut (), no_observer)
            .unwrap();
        errors.push((rtol, (sol.y - cos_sin(t_end)).norm(), sol.stats.nfev));
    }
    println!("(rtol, global error, nfev) = {errors:?}");
    for w in errors.windows(2) {
        assert!(w[1].1 < w[0].1, "error did not decrease: {w:?}");
        assert!(w[1].2 > w[0].2, "work did not increase: {w:?}");
    }
    for &(rtol, err, _) in &errors {
        assert!(err < 100.0 * rtol, "error {err} at rtol {rtol}");
    }
    let slope = log_log_slope(&errors.iter().map(|&(r, e, _)| (r, e)).collect::<Vec<_>>());
    println!("slope of error against rtol: {slope:.3}");
    assert!((0.7..1.2).contains(&slope), "slope {slope}");
}

#[test]
fn per_component_tolerance_is_honoured() {
    let tight = Options {
        rtol: Tolerance::per_component(V2::new(1e-10, 1e-10)),
        atol: Tolerance::per_component(V2::new(1e-12, 1e-12)),
        ..Options::default()
    };
    let loose_v = Options { rtol: Tolerance::per_component(V2::new(1e-10, 1e-3)), ..tight };
    let a = solve(Oscillator, 0.0, V2::new(1.0, 0.0), 5.0, &tight, &mut (), no_observer).unwrap();
    let b = solve(Oscillator, 0.0, V2::new(1.0, 0.0), 5.0, &loose_v, &mut (), no_observer).unwrap();
    let scalar = Options::new(1e-10, 1e-12);
    let c = solve(Oscillator, 0.0, V2::new(1.0, 0.0), 5.0, &scalar, &mut (), no_observer).unwrap();
    assert_eq!(a.stats, c.stats, "per-component equal to scalar must behave identically");
    assert_eq!(a.y, c.y);
    assert!(b.stats.nfev <= a.stats.nfev);
    assert!((a.y - cos_sin(5.0)).norm() < 1e-9);
}

// ---------------------------------------------------------------- dense output

#[test]
fn dense_output_local_error_is_fourth_order_or_better() {
    // One step of size h from the exact state; interpolation error at interior points.
    let mut points = Vec::new();
    for k in 0..5 {
        let h = 0.8 / 2f64.powi(k);
        let mut st = Stepper::new(Oscillator, 0.0, V2::new(1.0, 0.0), &fixed_step(h)).unwrap();
        st.step().unwrap();
        assert_eq!(st.last_step().t_end(), h);
        let err = [0.1, 0.3, 0.5, 0.7, 0.9]
            .iter()
            .map(|s| (st.dense(s * h).unwrap() - cos_sin(s * h)).norm())
            .fold(0.0, f64::max);
        points.push((h, err));
    }
    let slope = log_log_slope(&points);
    println!("dense output: (h, max interior error) = {points:?}, slope {slope:.3}");
    assert!(slope > 4.5, "slope {slope}: a 4th-order interpolant has local error O(h^5)");
}

#[test]
fn dense_output_matches_solution_between_adaptive_steps() {
    let mut worst: f64 = 0.0;
    let mut steps = 0;
    let observer = |o: Observation<'_, 2>| {
        if let Observation::Step(d) = o {
            steps += 1;
            assert_eq!(d.get(d.t_start() - 1e-3), None);
            assert_eq!(d.get(d.t_end()), Some(*d.y_end()));
            for j in 0..=10 {
                // (t_start + (t_end − t_start) may round past t_end: clamp.)
                let t = d.t_start() + (d.t_end() - d.t_start()) * f64::from(j) / 10.0;
                let t = t.min(d.t_end());
                worst = worst.max((d.get(t).unwrap() - cos_sin(t)).norm());
            }
        }
    };
    let sol = solve(
        Oscillator,
        0.0,
        V2::new(1.0, 0.0),
        10.0,
        &Options::new(1e-9, 1e-12),
        &mut (),
        observer,
    )
    .unwrap();
    println!("dense output worst error at rtol 1e-9: {worst:.2e} over {steps} steps");
    assert_eq!(steps, sol.stats.accepted);
    assert!(worst < 1e-8, "{worst}");
}

#[test]
fn observer_records_a_time_series_at_requested_times() {
    let t_eval = [0.0, 0.25, 1.0, 2.0, 3.3, 7.0];
    let mut out = [V2::zeros(); 6];
    let mut next = 0;
    let observer = |o: Observation<'_, 2>| {
        if let Observation::Step(d) = o {
            while next < t_eval.len() && d.contains(t_eval[next]) {
                out[next] = d.eval(t_eval[next]);
                next += 1;
            }
        }
    };
    solve(Oscillator, 0.0, V2::new(1.0, 0.0), 7.0, &Options::new(1e-11, 1e-13), &mut (), observer)
        .unwrap();
    assert_eq!(next, t_eval.len());
    for (t, y) in t_eval.iter().zip(&out) {
        assert_abs_diff_eq!(y[0], t.cos(), epsilon = 1e-9);
        assert_abs_diff_eq!(y[1], -t.sin(), epsilon = 1e-9);
    }
}

// ---------------------------------------------------------------- events

#[test]
fn event_on_linear_ramp_located_exactly() {
    let mut half = Event::new(|_, _t, y: &V1| y[0] - 0.5).terminal();
    let sol =
        solve(Ramp, 0.0, V1::new(0.0), 2.0, &Options::default(), &mut half, no_observer).unwrap();
    let hit = sol.event.expect("terminal event");
    assert_abs_diff_eq!(hit.t, 0.5, epsilon = 1e-12);
    assert_abs_diff_eq!(hit.y[0], 0.5, epsilon = 1e-12);
    assert_eq!((hit.index, hit.direction, hit.terminal), (0, Direction::Rising, true));
    assert_eq!((sol.t, sol.y), (hit.t, hit.y));
}

#[test]
fn event_on_exponential_decay_located_to_1e_10() {
    // e^{−t} = 1/4 at t = ln 4.
    let mut quarter = Event::new(|_: &Decay, _t, y: &V1| y[0] - 0.25).falling().terminal();
    let options = Options::new(1e-12, 1e-14);
    let sol =
        solve(Decay(1.0), 0.0, V1::new(1.0), 5.0, &options, &mut quarter, no_observer).unwrap();
    let hit = sol.event.unwrap();
    assert_abs_diff_eq!(hit.t, 4f64.ln(), epsilon = 1e-10);
    assert_eq!(hit.direction, Direction::Falling);
}

#[test]
fn oscillator_zero_crossings_respect_direction_filter() {
    // x = cos t: falling zeros at π/2 + 2kπ, rising zeros at 3π/2 + 2kπ.
    let options = Options::new(1e-12, 1e-14);
    for (direction, first) in
        [(Direction::Falling, FRAC_PI_2), (Direction::Rising, 3.0 * FRAC_PI_2)]
    {
        let mut ev = [Event::new(|_, _t, y: &V2| y[0]).with_direction(direction)];
        let mut hits = Vec::new();
        let obs = |o: Observation<'_, 2>| {
            if let Observation::Event(h) = o {
                hits.push(*h);
            }
        };
        let sol = solve(Oscillator, 0.0, V2::new(1.0, 0.0), 20.0, &options, &mut ev, obs).unwrap();
        assert_eq!(sol.t, 20.0);
        assert!(sol.event.is_none());
        assert_eq!(hits.len(), 3, "{hits:?}");
        for (k, hit) in hits.iter().enumerate() {
            assert_abs_diff_eq!(hit.t, first + 2.0 * PI * k as f64, epsilon = 1e-10);
            assert_eq!(hit.direction, direction);
            assert!(!hit.terminal);
            assert_abs_diff_eq!(hit.y[0], 0.0, epsilon = 1e-10);
        }
    }
    let mut either = Event::new(|_, _t, y: &V2| y[0]);
    let mut count = 0;
    let obs = |o: Observation<'_, 2>| count += usize::from(matches!(o, Observation::Event(_)));
    solve(Oscillator, 0.0, V2::new(1.0, 0.0), 20.0, &options, &mut either, obs).unwrap();
    assert_eq!(count, 6);
}

#[test]
fn terminal_event_stops_and_integration_can_resume() {
    let options = Options::new(1e-12, 1e-14);
    let mut zero = Event::new(|_, _t, y: &V2| y[0]).terminal();
    let mut st = Stepper::new(Oscillator, 0.0, V2::new(1.0, 0.0), &options).unwrap();
    let hit = st.advance_to_with(10.0, &mut zero, no_observer).unwrap().unwrap();
    assert_abs_diff_eq!(hit.t, FRAC_PI_2, epsilon = 1e-10);
    assert_eq!(st.t(), hit.t);
    assert_eq!(*st.y(), hit.y);
    assert_eq!(st.last_step().t_end(), hit.t);
    assert_abs_diff_eq!(st.y()[1], -1.0, epsilon = 1e-10);
    // Resuming does not report the same crossing again; the next one is at 3π/2.
    let hit = st.advance_to_with(10.0, &mut zero, no_observer).unwrap().unwrap();
    assert_abs_diff_eq!(hit.t, 3.0 * FRAC_PI_2, epsilon = 1e-10);
    assert_eq!(hit.direction, Direction::Rising);
    st.advance_to(10.0).unwrap();
    assert_eq!(st.t(), 10.0);
    assert!((st.y() - cos_sin(10.0)).norm() < 1e-10);
}

#[test]
fn events_calling_the_rhs_find_a_velocity_maximum() {
    // v = −sin t is maximal where the acceleration v' = −cos t falls through zero: t = 3π/2.
    let accel = |s: &Oscillator, t: f64, y: &V2| {
        let mut dy = V2::zeros();
        s.rhs(t, y, &mut dy).unwrap();
        dy[1]
    };
    let mut events = (
        Event::new(accel).falling(), // v maximum (non-terminal)
        Event::new(|_, _t, y: &V2| y[1] + 0.5).rising(), // v = −1/2 rising: t = 5π/6
        Event::new(|_, t, _y: &V2| t - 5.0).terminal(), // stop at t = 5
    );
    let mut hits = Vec::new();
    let obs = |o: Observation<'_, 2>| {
        if let Observation::Event(h) = o {
            hits.push(*h);
        }
    };
    let sol = solve(
        Oscillator,
        0.0,
        V2::new(1.0, 0.0),
        100.0,
        &Options::new(1e-12, 1e-14),
        &mut events,
        obs,
    )
    .unwrap();
    assert_eq!(hits.iter().map(|h| h.index).collect::<Vec<_>>(), [1, 0, 2], "{hits:?}");
    assert_abs_diff_eq!(hits[0].t, 5.0 * PI / 6.0, epsilon = 1e-10);
    assert_abs_diff_eq!(hits[1].t, 3.0 * FRAC_PI_2, epsilon = 1e-10);
    assert_abs_diff_eq!(hits[1].y[1], 1.0, epsilon = 1e-10);
    assert_abs_diff_eq!(sol.t, 5.0, epsilon = 1e-12);
    assert_eq!(sol.event.map(|h| h.index), Some(2));
    // Nothing after the terminal event at t = 5 is reported.
    assert!(hits.iter().all(|h| h.t <= 5.0 + 1e-12));
}

#[test]
fn simultaneous_events_are_reported_in_time_order() {
    // Ramp y = t: thresholds 0.7, 0.2, 0.45 in one set, reported chronologically.
    let mut events = [0.7, 0.2, 0.45].map(|c| Event::new(move |_: &Ramp, _t, y: &V1| y[0] - c));
    let mut order = Vec::new();
    let obs = |o: Observation<'_, 1>| {
        if let Observation::Event(h) = o {
            order.push((h.index, h.t));
        }
    };
    let options = Options::default().with_first_step(1.0);
    solve(Ramp, 0.0, V1::new(0.0), 1.0, &options, &mut events, obs).unwrap();
    assert_eq!(order.iter().map(|p| p.0).collect::<Vec<_>>(), [1, 2, 0]);
    for ((_, t), c) in order.iter().zip([0.2, 0.45, 0.7]) {
        assert_abs_diff_eq!(*t, c, epsilon = 1e-14);
    }
}

#[test]
fn events_after_a_terminal_event_in_the_same_step_are_not_reported() {
    // One step of the ramp y = t covers all thresholds; the terminal one at 0.45 ends it.
    let mut events = (
        Event::new(|_: &Ramp, _t, y: &V1| y[0] - 0.2),
        Event::new(|_: &Ramp, _t, y: &V1| y[0] - 0.45).terminal(),
        Event::new(|_: &Ramp, _t, y: &V1| y[0] - 0.7),
    );
    let mut order = Vec::new();
    let obs = |o: Observation<'_, 1>| match o {
        Observation::Event(h) => order.push(h.index),
        Observation::Step(d) => assert_abs_diff_eq!(d.t_end(), 0.45, epsilon = 1e-15),
    };
    let options = Options::default().with_first_step(1.0);
    let sol = solve(Ramp, 0.0, V1::new(0.0), 1.0, &options, &mut events, obs).unwrap();
    assert_eq!(sol.stats.accepted, 1);
    assert_eq!(order, [0, 1]);
    assert_abs_diff_eq!(sol.t, 0.45, epsilon = 1e-15);
}

// ---------------------------------------------------------------- SciPy agreement

/// Read `tests/data/scipy_reference/<name>.csv` as rows `(t, y0, y1)`.
fn scipy_reference(name: &str) -> Vec<(f64, V2)> {
    let path = format!("{}/tests/data/scipy_reference/{name}.csv", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with('t'))
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.trim().parse().unwrap()).collect();
            (v[0], V2::new(v[1], v[2]))
        })
        .collect()
}

/// Compare advance_to landing points and dense output with the SciPy reference.
fn check_against_scipy<S: System<2, Error = Infallible>>(system: S, name: &str, y0: V2) {
    let reference = scipy_reference(name);
    assert!(reference.len() >= 5);
    // Reference and this run both use rtol = 1e-10, atol = 1e-12.
    let options = Options::new(1e-10, 1e-12);
    // Both runs carry a global error of a few rtol; allow 50 rtol relative to (1 + |y|).
    let tol = |y: f64| 50.0 * 1e-10 * (1.0 + y.abs());
    let mut st = Stepper::new(system, 0.0, y0, &options).unwrap();
    let mut worst: f64 = 0.0;
    for &(t, y_ref) in &reference {
        st.advance_to(t).unwrap();
        assert_eq!(st.t(), t);
        for i in 0..2 {
            let d = (st.y()[i] - y_ref[i]).abs();
            worst = worst.max(d);
            assert!(
                d < tol(y_ref[i]),
                "{name} t = {t}: y[{i}] = {} vs SciPy {}",
                st.y()[i],
                y_ref[i]
            );
        }
    }
    println!("{name}: max |rust − scipy| = {worst:.2e}, stats {:?}", st.stats());
}

#[test]
fn van_der_pol_agrees_with_scipy_rk45() {
    check_against_scipy(VanDerPol, "van_der_pol", V2::new(2.0, 0.0));
}

#[test]
fn lotka_volterra_agrees_with_scipy_rk45() {
    check_against_scipy(LotkaVolterra, "lotka_volterra", V2::new(10.0, 5.0));
}

#[test]
fn dense_output_agrees_with_scipy_rk45() {
    let reference = scipy_reference("van_der_pol");
    let mut next = 0;
    let mut worst: f64 = 0.0;
    let obs = |o: Observation<'_, 2>| {
        if let Observation::Step(d) = o {
            while next < reference.len() && d.contains(reference[next].0) {
                worst = worst.max((d.eval(reference[next].0) - reference[next].1).amax());
                next += 1;
            }
        }
    };
    solve(VanDerPol, 0.0, V2::new(2.0, 0.0), 20.0, &Options::new(1e-10, 1e-12), &mut (), obs)
        .unwrap();
    assert_eq!(next, reference.len());
    println!("van der Pol dense output: max |rust − scipy| = {worst:.2e}");
    assert!(worst < 50.0 * 1e-10 * 3.0, "{worst}"); // 50 rtol (1 + |y|), |y| ≤ 2.1
}

// ---------------------------------------------------------------- failures

/// `y' = y²` from `y(0) = 1`: blows up at `t = 1`.
#[derive(Debug)]
struct BlowUp;

impl System<1> for BlowUp {
    type Error = Infallible;
    fn rhs(&self, _t: f64, y: &V1, dy: &mut V1) -> Result<(), Infallible> {
        dy[0] = y[0] * y[0];
        Ok(())
    }
}

#[test]
fn step_size_underflow_near_a_singularity() {
    let err =
        solve(BlowUp, 0.0, V1::new(1.0), 2.0, &Options::new(1e-8, 1e-8), &mut (), no_observer)
            .unwrap_err();
    let SolveError::StepSizeUnderflow { t, h } = err else { panic!("{err:?}") };
    assert!((0.99..1.01).contains(&t), "t = {t}"); // numerical blow-up time ≈ 1
    assert!(h < 16.0 * f64::EPSILON * t.abs() || t + h == t);
    assert_eq!(err.t(), Some(t));
    assert!(
        err.to_string().starts_with(&format!(
            "step size underflow at t = {}: h = {}",
            hill_ode::Num(t),
            hill_ode::Num(h)
        )),
        "{err}"
    );
}

#[test]
fn step_budget_exhausted() {
    let options = Options::new(1e-10, 1e-12).with_max_steps(5);
    let err = solve(Oscillator, 0.0, V2::new(1.0, 0.0), 100.0, &options, &mut (), no_observer)
        .unwrap_err();
    let SolveError::StepBudgetExhausted { t, max_steps: 5 } = err else { panic!("{err:?}") };
    assert!(t > 0.0 && t < 100.0);
    assert_eq!(err.to_string(), format!("step budget of 5 attempts exhausted at t = {t}"));
    // The budget counts per call: a stepper can continue with a fresh budget.
    let mut st = Stepper::new(Oscillator, 0.0, V2::new(1.0, 0.0), &options).unwrap();
    for _ in 0..20 {
        st.step().unwrap();
    }
    assert_eq!(st.stats().accepted, 20);
}

/// `y' = 1` whose right-hand side turns NaN (or an error) after `t_bad`.
#[derive(Debug)]
struct Faulty {
    t_bad: f64,
    nan: bool,
}

#[derive(Debug, PartialEq)]
struct Overheated(f64);

impl fmt::Display for Overheated {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "motor overheated at {} degC", self.0)
    }
}

impl std::error::Error for Overheated {}

impl System<1> for Faulty {
    type Error = Overheated;
    fn rhs(&self, t: f64, _y: &V1, dy: &mut V1) -> Result<(), Overheated> {
        if t <= self.t_bad {
            dy[0] = 1.0;
            Ok(())
        } else if self.nan {
            dy[0] = f64::NAN;
            Ok(())
        } else {
            Err(Overheated(90.0))
        }
    }
}

#[test]
fn non_finite_derivative_reports_time_and_component() {
    let sys = Faulty { t_bad: 0.5, nan: true };
    let err =
        solve(sys, 0.0, V1::new(0.0), 1.0, &Options::default(), &mut (), no_observer).unwrap_err();
    let SolveError::NonFiniteDerivative { t, component: 0 } = err else { panic!("{err:?}") };
    assert!(t > 0.5 && t <= 1.0, "t = {t}");
    assert_eq!(err.to_string(), format!("non-finite derivative component dy[0] at t = {t}"));
}

#[test]
fn non_finite_state_is_rejected() {
    let err = Stepper::new(Oscillator, 0.0, V2::new(1.0, f64::INFINITY), &Options::default())
        .unwrap_err();
    assert_eq!(err, SolveError::NonFiniteState { t: 0.0, component: 1 });
    assert_eq!(err.to_string(), "non-finite state component y[1] at t = 0");
}

#[test]
fn system_error_is_wrapped_with_its_time() {
    let sys = Faulty { t_bad: 0.25, nan: false };
    let err =
        solve(sys, 0.0, V1::new(0.0), 1.0, &Options::default(), &mut (), no_observer).unwrap_err();
    let SolveError::System { t, error: Overheated(90.0) } = err else { panic!("{err:?}") };
    assert!(t > 0.25 && t <= 1.0, "t = {t}");
    assert_eq!(
        err.to_string(),
        format!("right-hand side failed at t = {t}: motor overheated at 90 degC")
    );
    let source = std::error::Error::source(&err).expect("source");
    assert_eq!(source.to_string(), "motor overheated at 90 degC");
}

#[test]
fn non_finite_event_value_is_an_error() {
    let mut bad = Event::new(|_, t, _y: &V1| if t < 0.3 { 1.0 } else { f64::NAN });
    let err = solve(Ramp, 0.0, V1::new(0.0), 1.0, &Options::default(), &mut bad, no_observer)
        .unwrap_err();
    let SolveError::NonFiniteEvent { t, index: 0 } = err else { panic!("{err:?}") };
    assert_eq!(err.to_string(), format!("non-finite value of event function 0 at t = {t}"));
}

#[test]
fn invalid_options_are_rejected_with_messages() {
    let base = Options::<2>::default();
    let cases: [(Options<2>, &str); 8] = [
        (
            Options { rtol: Tolerance::scalar(-1e-6), ..base },
            "invalid integrator option rtol = -1e-6: must be finite and >= 0",
        ),
        (
            Options { atol: Tolerance::scalar(f64::NAN), ..base },
            "invalid integrator option atol = NaN: must be finite and >= 0",
        ),
        (
            Options::new(0.0, 0.0),
            "invalid integrator option rtol + atol = 0: must be finite and > 0",
        ),
        (
            Options {
                atol: Tolerance::per_component(V2::new(1e-9, 0.0)),
                rtol: Tolerance::per_component(V2::new(1e-6, 0.0)),
                ..base
            },
            "invalid integrator option rtol + atol = 0: must be finite and > 0",
        ),
        (base.with_max_step(0.0), "invalid integrator option max_step = 0: must be finite and > 0"),
        (
            base.with_max_step(f64::INFINITY),
            "invalid integrator option max_step = inf: must be finite and > 0",
        ),
        (
            base.with_first_step(-0.1),
            "invalid integrator option first_step = -0.1: must be finite and > 0",
        ),
        (
            base.with_max_steps(0),
            "invalid integrator option max_steps = 0: must be finite and >= 1",
        ),
    ];
    for (options, message) in cases {
        let err = Stepper::new(Oscillator, 0.0, V2::new(1.0, 0.0), &options).unwrap_err();
        assert!(matches!(err, SolveError::InvalidOption { .. }), "{err:?}");
        assert_eq!(err.to_string(), message);
        assert_eq!(err.t(), None);
    }
}

#[test]
fn invalid_times_are_rejected_with_messages() {
    let err =
        Stepper::new(Oscillator, f64::NAN, V2::new(1.0, 0.0), &Options::default()).unwrap_err();
    assert_eq!(err.to_string(), "invalid time t0 = NaN: must be finite");
    let mut st = Stepper::new(Oscillator, 1.0, V2::new(1.0, 0.0), &Options::default()).unwrap();
    let err = st.advance_to(0.5).unwrap_err();
    assert_eq!(err.to_string(), "invalid time t_target = 0.5: must be finite and >= 1");
    let err = st.advance_to(f64::INFINITY).unwrap_err();
    assert!(matches!(err, SolveError::InvalidTime { name: "t_target", .. }));
    st.advance_to(1.0).unwrap();
    assert_eq!(st.stats().accepted, 0);
}

// ---------------------------------------------------------------- step-wise API

#[test]
fn advance_to_lands_on_targets_and_matches_one_solve() {
    let options = Options::new(1e-10, 1e-12);
    let targets = [0.1, 0.35, 0.350001, 1.0, 2.5, 4.0, 7.25];
    let mut st = Stepper::new(VanDerPol, 0.0, V2::new(2.0, 0.0), &options).unwrap();
    for &t in &targets {
        st.advance_to(t).unwrap();
        assert_eq!(st.t(), t);
        assert_eq!(st.last_step().t_end(), t);
        assert_eq!(st.dense(t), Some(*st.y()));
    }
    let one =
        solve(VanDerPol, 0.0, V2::new(2.0, 0.0), 7.25, &options, &mut (), no_observer).unwrap();
    let diff = (st.y() - one.y).amax();
    println!("advance_to vs solve: |Δy| = {diff:.2e}; stats {:?} vs {:?}", st.stats(), one.stats);
    assert!(diff < 1e-8, "{diff}");
}

#[test]
fn step_size_proposal_survives_a_clipped_step() {
    let mut st =
        Stepper::new(Oscillator, 0.0, V2::new(1.0, 0.0), &Options::new(1e-8, 1e-10)).unwrap();
    st.advance_to(1.0).unwrap();
    let h = st.h();
    st.advance_to(1.0 + 1e-6).unwrap();
    assert_eq!(st.last_step().t_end() - st.last_step().t_start(), st.t() - 1.0);
    assert!(st.h() >= h, "proposal {} shrank below {h}", st.h());
}

#[test]
fn step_takes_one_accepted_step_and_reports_its_interval() {
    let mut st =
        Stepper::new(Oscillator, 0.0, V2::new(1.0, 0.0), &Options::new(1e-8, 1e-10)).unwrap();
    assert_eq!(st.last_step().t_end(), 0.0);
    assert_eq!(st.dense(0.0), Some(V2::new(1.0, 0.0)));
    let h = st.h();
    st.step().unwrap();
    let last = *st.last_step();
    assert_eq!((last.t_start(), last.t_end()), (0.0, st.t()));
    assert!(st.t() <= h);
    assert_eq!(last.y_start(), &V2::new(1.0, 0.0));
    assert!((st.y() - cos_sin(st.t())).norm() < 1e-9);
    assert_eq!(st.dense(st.t() * 1.5), None);
}

/// `y' = u` with a piecewise-constant input `u` set between co-simulation steps.
#[derive(Debug)]
struct Driven {
    u: f64,
}

impl System<1> for Driven {
    type Error = Infallible;
    fn rhs(&self, _t: f64, _y: &V1, dy: &mut V1) -> Result<(), Infallible> {
        dy[0] = self.u;
        Ok(())
    }
}

#[test]
fn system_mut_between_steps_refreshes_the_derivative() {
    let mut st = Stepper::new(Driven { u: 1.0 }, 0.0, V1::new(0.0), &Options::default()).unwrap();
    st.advance_to(1.0).unwrap();
    let before = st.stats();
    st.system_mut().u = -2.0;
    st.advance_to(2.0).unwrap();
    assert_abs_diff_eq!(st.y()[0], 1.0 - 2.0, epsilon = 1e-12);
    let after = st.stats();
    let attempts = (after.accepted + after.rejected) - (before.accepted + before.rejected);
    assert_eq!(
        after.nfev - before.nfev,
        1 + 6 * attempts,
        "one refresh of f(t, y) after system_mut"
    );
    assert_eq!(st.system().u, -2.0);
}

#[test]
fn closure_systems_work_through_fn_system_and_references() {
    let sys = FnSystem::new(|_t, y: &V1, dy: &mut V1| {
        dy[0] = -y[0];
        Ok::<(), Infallible>(())
    });
    let sol =
        solve(&sys, 0.0, V1::new(1.0), 1.0, &Options::new(1e-10, 1e-12), &mut (), no_observer)
            .unwrap();
    assert_abs_diff_eq!(sol.y[0], (-1.0f64).exp(), epsilon = 1e-9);
}

// ---------------------------------------------------------------- statistics

#[test]
fn statistics_follow_the_documented_accounting() {
    // Automatic first step: 1 (f(t0)) + 1 (hinit) + 6 per attempted step.
    let sol = solve(
        VanDerPol,
        0.0,
        V2::new(2.0, 0.0),
        20.0,
        &Options::new(1e-6, 1e-9),
        &mut (),
        no_observer,
    )
    .unwrap();
    let s = sol.stats;
    assert_eq!(s.nfev, 2 + 6 * (s.accepted + s.rejected));
    // A far too large first step forces rejections: 1 + 6 per attempted step.
    let options = Options::new(1e-8, 1e-10).with_first_step(5.0);
    let mut steps = 0;
    let obs = |o: Observation<'_, 2>| steps += u64::from(matches!(o, Observation::Step(_)));
    let sol = solve(VanDerPol, 0.0, V2::new(2.0, 0.0), 20.0, &options, &mut (), obs).unwrap();
    let s = sol.stats;
    println!("stats with first_step = 5: {s:?}");
    assert!(s.rejected >= 1);
    assert_eq!(s.nfev, 1 + 6 * (s.accepted + s.rejected));
    assert_eq!(steps, s.accepted);
    // A terminal event adds one evaluation only when integration continues past it.
    let mut st = Stepper::new(Oscillator, 0.0, V2::new(1.0, 0.0), &Options::default()).unwrap();
    st.advance_to_with(10.0, &mut Event::new(|_, _t, y: &V2| y[0]).terminal(), no_observer)
        .unwrap();
    st.advance_to(10.0).unwrap();
    let s = st.stats();
    assert_eq!(s.nfev, 2 + 6 * (s.accepted + s.rejected) + 1);
}

#[test]
fn max_step_bounds_every_step() {
    let options = Options::new(1e-3, 1e-6).with_max_step(0.1);
    let mut widest: f64 = 0.0;
    let obs = |o: Observation<'_, 2>| {
        if let Observation::Step(d) = o {
            widest = widest.max(d.t_end() - d.t_start());
        }
    };
    let sol = solve(Oscillator, 0.0, V2::new(1.0, 0.0), 10.0, &options, &mut (), obs).unwrap();
    assert!(widest <= 0.1 * 1.01, "{widest}");
    assert!(sol.stats.accepted >= 100);
}

proptest! {
    #[test]
    fn decay_matches_exponential_and_lands_on_target(lambda in -2.0f64..3.0, y0 in -5.0f64..5.0, t_end in 0.01f64..4.0) {
        let sol = solve(Decay(lambda), 0.0, V1::new(y0), t_end, &Options::new(1e-10, 1e-12), &mut (), no_observer).unwrap();
        prop_assert_eq!(sol.t, t_end);
        let exact = y0 * (-lambda * t_end).exp();
        prop_assert!((sol.y[0] - exact).abs() <= 1e-8 * (1.0 + exact.abs()), "{} vs {}", sol.y[0], exact);
        prop_assert_eq!(sol.stats.nfev, 2 + 6 * (sol.stats.accepted + sol.stats.rejected));
    }
}

/// The dense output's derivative is Hermite at both step ends and differentiates `eval`.
#[test]
fn dense_derivative_matches_the_rhs_at_step_ends_and_differentiates_eval() {
    use hill_ode::{FnSystem, Observation, Options, solve};
    let rhs = |_t: f64, y: &SVector<f64, 2>, dy: &mut SVector<f64, 2>| {
        dy[0] = y[1];
        dy[1] = -y[0] + 0.3 * (1.0 - y[0] * y[0]) * y[1];
        Ok::<(), core::convert::Infallible>(())
    };
    let f = |y: &SVector<f64, 2>| {
        let mut dy = SVector::<f64, 2>::zeros();
        rhs(0.0, y, &mut dy).unwrap();
        dy
    };
    let mut steps = 0;
    solve(
        FnSystem::new(rhs),
        0.0,
        SVector::<f64, 2>::new(2.0, 0.0),
        5.0,
        &Options::new(1e-8, 1e-10),
        &mut (),
        |obs| {
            let Observation::Step(step) = obs else { return };
            steps += 1;
            for (t, y) in [(step.t_start(), step.y_start()), (step.t_end(), step.y_end())] {
                let (got, want) = (step.derivative(t), f(y));
                assert!(
                    (got - want).norm() <= 1e-9 * (1.0 + want.norm()),
                    "t = {t}: {got} vs {want}"
                );
            }
            let (t, h) =
                (0.5 * (step.t_start() + step.t_end()), 1e-6 * (step.t_end() - step.t_start()));
            let fd = (step.eval(t + h) - step.eval(t - h)) / (2.0 * h);
            assert!((step.derivative(t) - fd).norm() <= 1e-6 * (1.0 + fd.norm()));
        },
    )
    .unwrap();
    assert!(steps > 10);
}

/// `y' = −50 y` on the domain `y > −0.5`: the true solution stays positive, but the
/// explicit stages of an over-long step overshoot below the domain.
struct Stiffish;

impl System<1> for Stiffish {
    type Error = &'static str;
    fn rhs(&self, _t: f64, y: &V1, dy: &mut V1) -> Result<(), &'static str> {
        if y[0] <= -0.5 {
            return Err("left the domain");
        }
        dy[0] = -50.0 * y[0];
        Ok(())
    }
    fn is_recoverable(&self, _error: &&'static str) -> bool {
        true
    }
}

/// `y' = 1` on the domain `y < 1.5`, which the trajectory leaves at `t = 1.5`.
struct Bounded;

impl System<1> for Bounded {
    type Error = &'static str;
    fn rhs(&self, _t: f64, y: &V1, dy: &mut V1) -> Result<(), &'static str> {
        if y[0] >= 1.5 {
            return Err("left the domain");
        }
        dy[0] = 1.0;
        Ok(())
    }
    fn is_recoverable(&self, _error: &&'static str) -> bool {
        true
    }
}

#[test]
fn a_stage_outside_the_domain_rejects_the_step_and_retries_shorter() {
    let opts = Options::new(1e-6, 1e-9).with_first_step(0.5);
    let sol = solve(Stiffish, 0.0, V1::new(1.0), 1.0, &opts, &mut (), no_observer).unwrap();
    assert!((sol.y[0] - (-50.0f64).exp()).abs() < 1e-9);
    assert!(sol.stats.stage_retries >= 1, "{:?}", sol.stats);
}

#[test]
fn a_trajectory_that_leaves_the_domain_reports_the_systems_error_at_the_boundary() {
    let err = solve(Bounded, 0.0, V1::new(0.0), 2.0, &Options::default(), &mut (), no_observer)
        .unwrap_err();
    let SolveError::System { t, error } = err else { panic!("{err:?}") };
    assert_eq!(error, "left the domain");
    assert!((1.4..=1.5 + 1e-9).contains(&t), "t = {t}");
}
