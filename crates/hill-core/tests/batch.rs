//! The batch API equals the scalar path (to the ≤ 1 ulp of the SIMD kernel's `exp`).
#![allow(clippy::needless_range_loop)] // columns are indexed in parallel

use hill_core::batch::{self, BatchError, Columns, Inputs, Level, Selected};
use hill_core::{Branch, HillError, ModelVariant, MtcInput, Muscle, MuscleParams};

/// The test's view of the batch columns: compare state `i` with the scalar call (real outputs
/// within 1e-13 relative, floor 1e-12 absolute; branch and flags identical).
fn assert_matches(c: &Columns, i: usize, m: &Muscle, v: ModelVariant, input: &MtcInput) {
    let o = m.evaluate(v, input).unwrap();
    let row = c.row(i);
    let got = [row.dot_l_ce, row.f_mtc, row.f_see, row.f_pee, row.f_isom, row.f_ce, row.f_sde];
    let want = [o.dot_l_ce, o.f_mtc, o.f_see, o.f_pee, o.f_isom, o.f_ce, o.f_sde];
    for (g, w) in got.iter().zip(want) {
        assert!((g - w).abs() <= (1e-13 * w.abs()).max(1e-12), "state {i}: {g:e} vs {w:e}");
    }
    assert_eq!(c.branch[i], (o.branch == Branch::Eccentric) as u8);
    assert_eq!(c.flags[i], o.flags.bits());
    assert_eq!(row.branch, o.branch);
    assert_eq!(row.flags, o.flags);
}

/// A deterministic spread of states over the physiological domain (both branches).
fn states(n: usize, p: &MuscleParams) -> [Vec<f64>; 4] {
    let mut cols = [vec![], vec![], vec![], vec![]];
    for i in 0..n {
        let x = (i as f64 * 0.618_033_988_749_895).fract();
        let y = (i as f64 * 0.414_213_562_373_095).fract();
        let l_ce = (0.6 + 0.8 * x) * p.l_ce_opt;
        cols[0].push(l_ce);
        cols[1].push(l_ce + (0.99 + 0.08 * y) * p.l_see0);
        cols[2].push(3.0 * (x - y));
        cols[3].push(10f64.powf(-3.0 * y * x));
    }
    cols
}

fn inputs(c: &[Vec<f64>; 4]) -> Inputs<'_> {
    Inputs { l_ce: &c[0], l_mtc: &c[1], dot_l_mtc: &c[2], q: &c[3] }
}

#[test]
fn batch_equals_scalar_calls() {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let cols = states(5000, m.params());
    for v in ModelVariant::ALL {
        let mut out = Columns::new(5000);
        batch::evaluate(&m, v, &inputs(&cols), &mut out.outputs()).unwrap();
        for i in 0..5000 {
            let input = MtcInput {
                l_ce: cols[0][i],
                l_mtc: cols[1][i],
                dot_l_mtc: cols[2][i],
                q: cols[3][i],
            };
            assert_matches(&out, i, &m, v, &input);
        }
        assert!(out.branch.contains(&1) || v == ModelVariant::Previous);
    }
}

#[test]
fn per_muscle_batch_uses_each_states_own_muscle() {
    let table = [
        MuscleParams::flexor_2014().validate().unwrap(),
        MuscleParams::extensor_2014().validate().unwrap(),
    ];
    let cols = states(1000, table[0].params());
    let which: Vec<u32> = (0..1000).map(|i| (i % 2) as u32).collect();
    let mut out = Columns::new(1000);
    batch::evaluate_each(
        &table,
        &which,
        ModelVariant::Haeufle2014,
        &inputs(&cols),
        &mut out.outputs(),
    )
    .unwrap();
    for i in 0..1000 {
        let input =
            MtcInput { l_ce: cols[0][i], l_mtc: cols[1][i], dot_l_mtc: cols[2][i], q: cols[3][i] };
        assert_matches(&out, i, &table[which[i] as usize], ModelVariant::Haeufle2014, &input);
    }
    let bad = vec![0u32, 2];
    let two = [vec![0.09, 0.09], vec![0.27, 0.27], vec![0.0, 0.0], vec![0.5, 0.5]];
    let mut out = Columns::new(2);
    let err = batch::evaluate_each(
        &table,
        &bad,
        ModelVariant::Haeufle2014,
        &inputs(&two),
        &mut out.outputs(),
    )
    .unwrap_err();
    assert_eq!(err.to_string(), "state 1: invalid input muscle index = 2: must be finite and < 2");
}

#[test]
fn batch_reports_the_first_bad_state_and_length_mismatches() {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let mut cols = states(100, m.params());
    cols[3][42] = f64::NAN;
    cols[3][77] = 2.0;
    let mut out = Columns::new(100);
    let err = batch::evaluate(&m, ModelVariant::Haeufle2014, &inputs(&cols), &mut out.outputs())
        .unwrap_err();
    assert!(matches!(
        err,
        BatchError::State { index: 42, error: HillError::InvalidInput { name: "q", .. } }
    ));
    assert_eq!(err.to_string(), "state 42: invalid input q = NaN: must be in [0.001, 1]");
    cols[1].pop();
    let err = batch::evaluate(&m, ModelVariant::Haeufle2014, &inputs(&cols), &mut out.outputs())
        .unwrap_err();
    assert_eq!(err.to_string(), "column l_MTC has 99 entries, expected 100 (as l_CE)");
    let cols = states(99, m.params());
    let err = batch::evaluate(&m, ModelVariant::Haeufle2014, &inputs(&cols), &mut out.outputs())
        .unwrap_err();
    assert_eq!(err, BatchError::LengthMismatch { name: "dot_l_CE", len: 100, expected: 99 });
}

#[cfg(feature = "parallel")]
#[test]
fn parallel_batch_equals_serial_and_reports_the_lowest_bad_index() {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let mut cols = states(50_000, m.params());
    let mut serial = Columns::new(50_000);
    batch::evaluate(&m, ModelVariant::Haeufle2014, &inputs(&cols), &mut serial.outputs()).unwrap();
    for threads in [1, 2, 3] {
        let mut par = Columns::new(50_000);
        batch::evaluate_parallel(
            &m,
            ModelVariant::Haeufle2014,
            &inputs(&cols),
            par.outputs(),
            threads,
        )
        .unwrap();
        assert_eq!(par.real, serial.real);
        assert_eq!(par.real[0], serial.real[0]);
        assert_eq!(par.flags, serial.flags);
        assert_eq!(par.branch, serial.branch);
    }
    cols[0][40_000] = -1.0;
    cols[0][30_000] = f64::INFINITY;
    let mut par = Columns::new(50_000);
    let err =
        batch::evaluate_parallel(&m, ModelVariant::Haeufle2014, &inputs(&cols), par.outputs(), 2)
            .unwrap_err();
    assert!(matches!(err, BatchError::State { index: 30_000, .. }), "{err:?}");
}

#[cfg(feature = "parallel")]
#[test]
fn parallel_per_muscle_batch_equals_serial() {
    let table = [
        MuscleParams::flexor_2014().validate().unwrap(),
        MuscleParams::extensor_2014().validate().unwrap(),
    ];
    let cols = states(20_000, table[0].params());
    let which: Vec<u32> = (0..20_000).map(|i| ((i / 7) % 2) as u32).collect();
    let mut serial = Columns::new(20_000);
    batch::evaluate_each(
        &table,
        &which,
        ModelVariant::Haeufle2014,
        &inputs(&cols),
        &mut serial.outputs(),
    )
    .unwrap();
    let mut par = Columns::new(20_000);
    batch::evaluate_each_parallel(
        &table,
        &which,
        ModelVariant::Haeufle2014,
        &inputs(&cols),
        par.outputs(),
        2,
    )
    .unwrap();
    assert_eq!(par.real, serial.real);
    assert_eq!(par.real[0], serial.real[0]);
    assert_eq!(par.flags, serial.flags);
}

/// A simulator may evaluate its muscles on a spawned thread (2 MiB of stack by default) or
/// on a controller's small stack: every dispatch level runs, one muscle and a table, with
/// good and bad states, on a thread of 256 KiB, and gives the main thread's results.
#[test]
fn the_batch_runs_on_a_small_stack_at_every_level() {
    let table = [
        MuscleParams::flexor_2014().validate().unwrap(),
        MuscleParams::extensor_2014().validate().unwrap(),
    ];
    let mut cols = states(300, table[0].params());
    let which: Vec<u32> = (0..300).map(|i| (i % 7 % 2) as u32).collect();
    let mut run = move || {
        let mut results = vec![];
        for level in Level::ALL {
            let mut one = Columns::new(300);
            let mut each = Columns::new(300);
            let v = ModelVariant::Haeufle2014;
            let sel = &mut Selected::from(one.outputs());
            batch::evaluate_selected_at(level, &table[0], v, &inputs(&cols), sel).unwrap();
            let sel = &mut Selected::from(each.outputs());
            batch::evaluate_selected_each_at(level, &table, &which, v, &inputs(&cols), sel)
                .unwrap();
            cols[3][200] = f64::NAN;
            let sel = &mut Selected::from(one.outputs());
            let err = batch::evaluate_selected_at(level, &table[0], v, &inputs(&cols), sel);
            cols[3][200] = 0.5;
            results.push((one.real, each.real, err.unwrap_err().to_string()));
        }
        results
    };
    let small = std::thread::Builder::new().stack_size(256 * 1024).spawn(run.clone()).unwrap();
    let on_small_stack = small.join().expect("the small-stack thread ran to the end");
    assert_eq!(on_small_stack, run());
    for (_, _, err) in &on_small_stack {
        assert_eq!(err, "state 200: invalid input q = NaN: must be in [0.001, 1]");
    }
}
