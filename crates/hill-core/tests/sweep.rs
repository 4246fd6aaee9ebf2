//! Sweeps equal the same runs done one by one.

use hill_core::arm::SimulationError;
use hill_core::sweep::{self, UnknownParameter};
use hill_core::{ArmScenario, HillError, ModelVariant, Tolerances};

fn grid() -> Vec<ArmScenario> {
    let mut runs = vec![];
    for i in 0..12 {
        let mut s = ArmScenario::default();
        s.set("q_flex", 0.3 + 0.05 * i as f64).unwrap();
        s.set("I", 0.04 + 0.002 * i as f64).unwrap();
        s.set("extensor.DeltaF_SEE0", 500.0 + 10.0 * i as f64).unwrap();
        runs.push(s);
    }
    runs[5].set("q_ext", 3.0).unwrap(); // invalid in one row only
    runs
}

#[test]
fn sweep_rows_equal_single_runs_in_input_order() {
    let runs = grid();
    let rows = sweep::sweep(&runs, ModelVariant::Haeufle2014, Tolerances::default());
    assert_eq!(rows.len(), runs.len());
    for (s, row) in runs.iter().zip(&rows) {
        let single = match s.model(ModelVariant::Haeufle2014) {
            Ok(m) => m.run(Tolerances::default(), None).map(|r| r.summary),
            Err(e) => Err(SimulationError::Setup(e)),
        };
        assert_eq!(row, &single);
    }
    assert_eq!(
        rows[5].unwrap_err().to_string(),
        "invalid parameter q_ext = 3: must be in [0.001, 1]"
    );
    assert!(rows.iter().enumerate().all(|(i, r)| r.is_ok() == (i != 5)));
}

#[cfg(feature = "parallel")]
#[test]
fn parallel_sweep_is_identical_for_1_and_2_threads() {
    let runs = grid();
    let serial = sweep::sweep(&runs, ModelVariant::Previous, Tolerances::default());
    for threads in [1, 2] {
        assert_eq!(
            sweep::sweep_parallel(&runs, ModelVariant::Previous, Tolerances::default(), threads),
            serial
        );
    }
}

#[test]
fn unknown_names_are_rejected_and_every_listed_name_is_settable() {
    let mut s = ArmScenario::default();
    assert_eq!(s.set("flexor.F_mx", 1.0), Err(UnknownParameter));
    assert_eq!(s.set("elbow.I", 1.0), Err(UnknownParameter));
    assert_eq!(s.set("activation", 1.0), Err(UnknownParameter));
    for name in ArmScenario::names() {
        s.set(&name.to_string(), 0.5).unwrap();
    }
    assert_eq!(s.flexor.f_max, 0.5);
    assert_eq!(s.arm.ext_lmtc[2], 0.5);
    assert!(matches!(s.model(ModelVariant::Haeufle2014), Err(HillError::InvalidParameter { .. })));
}

#[test]
fn empty_sweep_is_empty() {
    assert!(sweep::sweep(&[], ModelVariant::Haeufle2014, Tolerances::default()).is_empty());
}
