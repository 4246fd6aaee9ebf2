//! Conformance with the authors' own code: every row of `tests/data/golden/` (in this crate,
//! so that the published package carries the test and its data).

use hill_core::batch::{self, Columns, Inputs, Level};
use hill_core::{Flags, ModelVariant, MtcInput, Muscle, MuscleParams};

fn golden(name: &str) -> Vec<Vec<f64>> {
    let path = format!("{}/tests/data/golden/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines().skip(1).map(|line| line.split(',').map(|v| v.parse().unwrap()).collect()).collect()
}

fn muscle(id: f64) -> Muscle {
    match id as u8 {
        1 => MuscleParams::flexor_2014(),
        2 => MuscleParams::extensor_2014(),
        other => panic!("unknown muscle {other}"),
    }
    .validate()
    .unwrap()
}

/// Relative error with the golden README's absolute floor.
fn rel_err(got: f64, want: f64, floor: f64) -> f64 {
    (got - want).abs() / want.abs().max(floor)
}

#[test]
fn every_mtc_row_matches_the_authors_code() {
    let rows = golden("mtc_reference.csv");
    assert_eq!(rows.len(), 2000);
    let names = ["F_MTC", "dot_l_CE", "F_SEE", "F_PEE", "F_isom", "F_CE", "F_SDE"];
    let mut worst = 0.0_f64;
    let mut flagged = [0usize; 2];
    for (i, r) in rows.iter().enumerate() {
        let input = MtcInput { l_ce: r[1], l_mtc: r[2], dot_l_mtc: r[3], q: r[4] };
        let out = muscle(r[0]).evaluate(ModelVariant::Haeufle2014, &input).unwrap();
        // The only flags the golden domain may raise are the physical ones, and exactly
        // where the authors' own values show them: a negative F_CE or F_MTC, a slack SEE.
        let (f_mtc, f_ce) = (r[5], r[10]);
        let l_see0 = muscle(r[0]).params().l_see0;
        let mut want = Flags::NONE;
        if f_ce < 0.0 || f_mtc < 0.0 {
            want |= Flags::NEGATIVE_FORCE;
        }
        if (r[2] - r[1]).abs() <= l_see0 {
            want |= Flags::SEE_SLACK;
        }
        assert_eq!(out.flags, want, "row {i}: flags {} vs golden-implied {}", out.flags, want);
        flagged[0] += usize::from(want.contains(Flags::NEGATIVE_FORCE));
        flagged[1] += usize::from(want.contains(Flags::SEE_SLACK));
        let got = [out.f_mtc, out.dot_l_ce, out.f_see, out.f_pee, out.f_isom, out.f_ce, out.f_sde];
        for (k, (&g, &w)) in got.iter().zip(&r[5..]).enumerate() {
            let floor = if names[k] == "dot_l_CE" { 1e-12 } else { 1e-9 };
            let e = rel_err(g, w, floor);
            worst = worst.max(e);
            assert!(e <= 1e-9, "row {i} {}: got {g:e}, golden {w:e}, rel {e:e}", names[k]);
        }
    }
    println!("worst relative deviation over 2000 rows: {worst:e}");
    println!("rows flagged negative_force: {}, see_slack: {}", flagged[0], flagged[1]);
    assert!(flagged[0] > 0 && flagged[1] > 0, "the golden domain has both kinds of rows");
    // The repository's README states this figure (to two digits); the published crate has
    // no README of the workspace, and skips the check.
    let readme = format!("{}/../../README.md", env!("CARGO_MANIFEST_DIR"));
    if let Ok(text) = std::fs::read_to_string(&readme) {
        let figure = format!(
            "worst relative deviation over all 2000 states and seven outputs is {worst:.1e}"
        );
        let stated = text.split_whitespace().collect::<Vec<_>>().join(" ");
        assert!(stated.contains(&figure), "README.md must say: {figure}");
    }
}

/// The same rows through the batch path (one table of both muscles), at every dispatch
/// level this CPU runs (each forced), within 1e-9 of the golden data.
#[test]
fn every_mtc_row_matches_through_the_batch_path_at_every_level() {
    let rows = golden("mtc_reference.csv");
    let table = [muscle(1.0), muscle(2.0)];
    let which: Vec<u32> = rows.iter().map(|r| r[0] as u32 - 1).collect();
    let col = |k: usize| rows.iter().map(|r| r[k]).collect::<Vec<f64>>();
    let (l_ce, l_mtc, dot_l_mtc, q) = (col(1), col(2), col(3), col(4));
    let inputs = Inputs { l_ce: &l_ce, l_mtc: &l_mtc, dot_l_mtc: &dot_l_mtc, q: &q };
    let levels: Vec<Level> = Level::ALL.into_iter().filter(|l| l.is_available()).collect();
    assert!(levels.contains(&Level::Portable));
    for level in levels {
        let mut out = Columns::new(rows.len());
        let mut sel = batch::Selected::from(out.outputs());
        batch::evaluate_selected_each_at(
            level,
            &table,
            &which,
            ModelVariant::Haeufle2014,
            &inputs,
            &mut sel,
        )
        .unwrap();
        let mut worst = 0.0_f64;
        for (i, r) in rows.iter().enumerate() {
            let o = out.row(i);
            let input = MtcInput { l_ce: r[1], l_mtc: r[2], dot_l_mtc: r[3], q: r[4] };
            let scalar = table[which[i] as usize].evaluate(ModelVariant::Haeufle2014, &input);
            let want = scalar.unwrap().flags;
            assert_eq!(
                o.flags,
                want,
                "{} row {i}: flags {} vs scalar {}",
                level.name(),
                o.flags,
                want
            );
            let got = [o.f_mtc, o.dot_l_ce, o.f_see, o.f_pee, o.f_isom, o.f_ce, o.f_sde];
            for (k, (&g, &w)) in got.iter().zip(&r[5..]).enumerate() {
                let e = rel_err(g, w, if k == 1 { 1e-12 } else { 1e-9 });
                worst = worst.max(e);
                assert!(e <= 1e-9, "{} row {i} column {k}: got {g:e}, golden {w:e}", level.name());
            }
        }
        println!("batch at {}: worst relative deviation {worst:e}", level.name());
    }
}

#[test]
fn every_equilibrium_row_matches_the_authors_code() {
    let rows = golden("equilibrium_reference.csv");
    assert_eq!(rows.len(), 96);
    for r in rows {
        let got = muscle(r[0]).equilibrium_l_ce(r[1], r[2]).unwrap();
        assert!(
            (got - r[3]).abs() <= 1e-12,
            "l_MTC {} q {}: got {got}, golden {}",
            r[1],
            r[2],
            r[3]
        );
    }
}

#[test]
fn reference_values_of_model_md() {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    for (q, want) in [(0.01, 0.0893969762), (0.5, 0.0840122266), (1.0, 0.0806196902)] {
        let l_ce = m.equilibrium_l_ce(0.264, q).unwrap();
        assert!((l_ce - want).abs() < 1e-10, "q = {q}: {l_ce}");
    }
    let l_ce = m.equilibrium_l_ce(0.264, 0.5).unwrap();
    let out = m
        .evaluate(
            ModelVariant::Haeufle2014,
            &MtcInput { l_ce, l_mtc: 0.264, dot_l_mtc: 0.0, q: 0.5 },
        )
        .unwrap();
    assert!((out.f_mtc - 699.66).abs() < 0.005, "F_MTC = {}", out.f_mtc);
    assert!(out.flags.is_empty(), "a taut tendon at equilibrium meets no flag: {}", out.flags);
    // docs/reference/model.md#derived-constants: d_SE,max = 514.49 N s/m for the flexor.
    assert!((m.d_se_max() - 514.49).abs() < 0.005);
}
