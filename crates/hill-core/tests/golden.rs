//! Conformance with the authors' own code: every row of `tests/data/golden/` (in this crate,
//! so that the published package carries the test and its data).

use hill_core::{ModelVariant, MtcInput, Muscle, MuscleParams};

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
    for (i, r) in rows.iter().enumerate() {
        let input = MtcInput { l_ce: r[1], l_mtc: r[2], dot_l_mtc: r[3], q: r[4] };
        let out = muscle(r[0]).evaluate(ModelVariant::Haeufle2014, &input).unwrap();
        assert!(out.flags.is_empty(), "row {i}: unexpected flags {}", out.flags);
        let got = [out.f_mtc, out.dot_l_ce, out.f_see, out.f_pee, out.f_isom, out.f_ce, out.f_sde];
        for (k, (&g, &w)) in got.iter().zip(&r[5..]).enumerate() {
            let floor = if names[k] == "dot_l_CE" { 1e-12 } else { 1e-9 };
            let e = rel_err(g, w, floor);
            worst = worst.max(e);
            assert!(e <= 1e-9, "row {i} {}: got {g:e}, golden {w:e}, rel {e:e}", names[k]);
        }
    }
    println!("worst relative deviation over 2000 rows: {worst:e}");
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
    // model.md: d_SE,max = 514.49 N s/m for the flexor.
    assert!((m.d_se_max() - 514.49).abs() < 0.005);
}
