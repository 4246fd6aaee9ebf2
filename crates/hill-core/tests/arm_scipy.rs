//! The elbow-arm runs pinned to SciPy: `tests/data/scipy_reference/arm.csv` holds the arm of
//! docs/reference/arm-scenario.md integrated by `solve_ivp(RK45, rtol = 1e-10, atol = 1e-12)` on an
//! independent Python implementation of docs/reference/model.md (`arm_model.py`, itself checked
//! against the golden rows). Both the states at fixed times and the summary metrics must agree.

use hill_core::arm::SampleTimes;
use hill_core::{ArmScenario, ModelVariant, Summary, Tolerances};

/// `(model, states at times [(t, y)], summary [t_reach, ω_max, t(ω_max), φ_max, φ_end])`.
type Reference = (ModelVariant, Vec<(f64, [f64; 4])>, [f64; 5]);

fn reference() -> Vec<Reference> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/scipy_reference/arm.csv");
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut out: Vec<Reference> = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let cells: Vec<&str> = line.split(',').collect();
        let v = ModelVariant::from_name(cells[0]).unwrap();
        let nums: Vec<f64> = cells[2..].iter().map(|c| c.parse().unwrap()).collect();
        if out.last().is_none_or(|r| r.0 != v) {
            out.push((v, Vec::new(), [f64::NAN; 5]));
        }
        let entry = out.last_mut().unwrap();
        match cells[1] {
            "state" => entry.1.push((nums[0], [nums[1], nums[2], nums[3], nums[4]])),
            "summary" => entry.2.copy_from_slice(&nums),
            other => panic!("unknown row kind {other}"),
        }
    }
    assert_eq!(out.len(), 2, "both models");
    out
}

/// Run `v` with `tol`, sampling at the reference times.
fn run(v: ModelVariant, tol: Tolerances, times: &[f64]) -> (Summary, Vec<[f64; 4]>) {
    let model = ArmScenario::default().model(v).unwrap();
    let mut states = Vec::new();
    let summary = model
        .simulate(tol, SampleTimes::At(times), &mut |s| {
            states.push([s.y[0], s.y[1], s.y[2], s.y[3]]);
        })
        .unwrap();
    (summary, states)
}

/// Compare with SciPy at relative tolerance `rel` (floors: 1 for φ̇ in rad/s, 1e-3 for the rest).
fn compare(tol: Tolerances, rel: f64, rel_events: f64) {
    for (v, states, summary) in reference() {
        let times: Vec<f64> = states.iter().map(|s| s.0).collect();
        let (ours, ys) = run(v, tol, &times);
        assert_eq!(ys.len(), times.len());
        for ((t, want), got) in states.iter().zip(&ys) {
            for (i, (g, w)) in got.iter().zip(want).enumerate() {
                let floor = if i == 1 { 1.0 } else { 1e-3 };
                let e = (g - w).abs() / w.abs().max(floor);
                assert!(e <= rel, "{v:?} t = {t} y[{i}]: {g} vs SciPy {w} (rel {e:e})");
            }
        }
        let got = [
            ours.t_reach_s.unwrap_or(f64::NAN),
            ours.omega_max_deg_s,
            ours.t_omega_max_s,
            ours.phi_max_deg,
            ours.phi_end_deg,
        ];
        let names = ["t_reach_s", "omega_max_deg_s", "t_omega_max_s", "phi_max_deg", "phi_end_deg"];
        for ((name, g), w) in names.iter().zip(got).zip(summary) {
            if w.is_nan() {
                assert!(g.is_nan(), "{v:?} {name}: {g}, SciPy never reaches the target");
                continue;
            }
            let e = (g - w).abs() / w.abs().max(1e-3);
            assert!(e <= rel_events, "{v:?} {name}: {g} vs SciPy {w} (rel {e:e})");
        }
    }
}

#[test]
fn arm_runs_at_the_reference_tolerance_agree_with_scipy() {
    compare(Tolerances { rtol: 1e-10, atol: 1e-12 }, 1e-7, 1e-7);
}

#[test]
fn arm_runs_at_the_default_tolerance_agree_with_scipy() {
    // Two 5(4) pairs at rtol 1e-6 against the tight reference: a few times the tolerance.
    compare(Tolerances::default(), 1e-4, 1e-4);
}
