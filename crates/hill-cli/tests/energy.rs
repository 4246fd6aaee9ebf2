//! `hill drive` and `hill plantarflexion` run as processes.
//!
//! Expected values are invariants (E = H + |W|, the energy balance of the element works, the
//! documented columns) and the statements of docs/reference/plantarflexion.md about the experiment
//! — not this program's own output.

mod common;

use std::path::PathBuf;

use serde_json::Value;

fn hill(args: &[&str]) -> (i32, String, String) {
    let o = common::run(args, None);
    (o.code, o.stdout, o.stderr)
}

fn temp(name: &str, text: &str) -> PathBuf {
    common::write(&common::temp_dir("energy", "files"), name, text).into()
}

/// 0.5 s at 1 kHz: a sinusoidal joint angle and a stimulation burst.
fn signals() -> String {
    let mut s = String::from("t,angle,l_mtc,u\n");
    for k in 0..=500 {
        let t = k as f64 * 1e-3;
        let angle = 8.0 + 4.0 * (2.0 * std::f64::consts::PI * 2.0 * t).sin();
        let l = 0.315 - 0.064 * angle.to_radians();
        let u = if (0.1..0.3).contains(&t) { 0.3 } else { 0.01 };
        s.push_str(&format!("{t},{angle},{l},{u}\n"));
    }
    s
}

#[test]
fn drive_writes_every_series_and_the_angle_form_agrees() {
    let input = temp("signals.csv", &signals());
    let input = input.to_str().unwrap();
    let (code, csv, err) = hill(&["drive", "--input", input, "--dt", "0.01"]);
    assert_eq!(code, 0, "{err}");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&header[..3], ["t_s", "l_mtc_m", "dot_l_mtc_m_s"]);
    assert!(header.contains(&"energy_J_kg") && header.contains(&"p_sde_W"));
    let rows: Vec<Vec<f64>> =
        lines.map(|l| l.split(',').map(|c| c.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 51); // t = 0, 0.01, …, 0.5
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let last = rows.last().unwrap();
    let (e, h, w) = (last[col("energy_J_kg")], last[col("heat_J_kg")], last[col("work_J_kg")]);
    assert!((e - (h + w.abs())).abs() <= 1e-12 * e);
    assert!(rows.iter().all(|r| r[col("p_sde_W")] >= 0.0));
    // The same run from the angle column, lever arm and reference length.
    let (code, json, err) = hill(&[
        "drive",
        "--input",
        input,
        "--dt",
        "0.01",
        "--format",
        "json",
        "--angle-column",
        "angle",
        "--lever-arm",
        "-0.064",
        "--l-mtc-ref",
        "0.315",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&json).unwrap();
    let e_json = v["series"]["energy_J_kg"].as_array().unwrap().last().unwrap().as_f64().unwrap();
    assert!((e_json - e).abs() <= 1e-9 * e);
    let s = &v["summary"];
    assert_eq!(s["energy_model"], "haeufle2020");
    let residual = s["energy_balance_residual_J"].as_f64().unwrap();
    let w_ce = v["series"]["w_ce_J"].as_array().unwrap().last().unwrap().as_f64().unwrap();
    assert!(residual.abs() <= 1e-6 * w_ce.abs().max(1e-3), "{residual} {w_ce}");
}

#[test]
fn drive_reads_a_params_file_and_rejects_bad_input() {
    let input = temp("signals2.csv", &signals());
    let input = input.to_str().unwrap();
    let params = temp("m.toml", "[energy]\nmodel = \"umberger2003\"\nS = 1.5\n");
    let (code, json, err) = hill(&[
        "drive",
        "--input",
        input,
        "--dt",
        "0.1",
        "--format",
        "json",
        "--params",
        params.to_str().unwrap(),
        "--energy",
        "umberger2003",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["summary"]["energy_model"], "umberger2003");
    let (code, _, err) = hill(&["drive", "--input", input, "--u-column", "emg"]);
    assert_eq!(code, 2);
    assert!(err.contains("no column `emg`") && err.contains("t, angle, l_mtc, u"), "{err}");
    let bad = temp("bad.toml", "[energy]\nFT = 3\n");
    let (code, _, err) = hill(&["drive", "--input", input, "--params", bad.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("FT = 3: must be in [0, 1]"), "{err}");
    let (code, _, err) = hill(&["drive", "--input", input, "--dt", "-1"]);
    assert_eq!(code, 2);
    assert!(err.contains("--dt -1"), "{err}");
    let slack = temp("slack.csv", "t,l_mtc,u\n0,0.2,0.1\n1,0.2,0.1\n");
    let (code, _, err) = hill(&["drive", "--input", slack.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("no static equilibrium"), "{err}");
}

#[test]
fn drive_names_the_csv_line_of_a_time_that_does_not_increase() {
    // Line 1 header, 2 a comment, then samples on lines 3, 4, 6 (5 is blank): the repeated
    // time is the sample on line 6, after the one on line 4.
    let text = "t,l_mtc,u\n# ramp\n0,0.3,0.1\n0.1,0.3,0.1\n\n0.1,0.3,0.1\n0.2,0.3,0.1\n";
    let input = temp("repeated_t.csv", text);
    let (code, out, err) = hill(&["drive", "--input", input.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty(), "{out}");
    assert_eq!(
        err.trim_end(),
        "error: line 6: `t` = 0.1 must be greater than 0.1 (line 4): the samples must be in \
         strictly increasing order"
    );
    let input = temp("decreasing_t.csv", "t,l_mtc,u\n0,0.3,0.1\n-1,0.3,0.1\n");
    let (code, _, err) = hill(&["drive", "--input", input.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.starts_with("error: line 3: `t` = -1 must be greater than 0 (line 2)"), "{err}");
}

/// The full 60 s experiment, once (a minute in a debug build): the table, the CSV columns
/// of the issue and the figure.
#[test]
fn plantarflexion_prints_and_plots_the_comparison() {
    let dir = std::env::temp_dir().join(format!("hill-pf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("pf.svg");
    let csv = dir.join("pf.csv");
    let (code, _, err) = hill(&[
        "plantarflexion",
        "--format",
        "csv",
        "--output",
        csv.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t_s,energy_J_kg,heat_J_kg,work_J_kg,activation,f_mtc_N,l_ce_m"
    );
    assert_eq!(lines.count(), 6001); // every 10 ms over 0–60 s
    let figure = std::fs::read_to_string(&svg).unwrap();
    assert!(
        figure.starts_with("<svg") && figure.contains("±10 %") && figure.contains("F_MTC / F_max")
    );
    let (code, _, err) = hill(&["plantarflexion", "--rtol", "-1"]);
    assert_eq!(code, 2);
    assert!(err.contains("rtol"), "{err}");
}

/// The measured energies of the experiment (docs/reference/plantarflexion.md#plantarflexion-data):
/// (t (s), E (J/kg)) from the shipped file.
fn measured() -> Vec<(f64, f64)> {
    let path =
        concat!(env!("CARGO_MANIFEST_DIR"), "/../hill-io/data/plantarflexion/energy_measured.csv");
    let text = std::fs::read_to_string(path).unwrap();
    let row = |l: &str| -> (f64, f64) {
        let c: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        (c[1], c[2])
    };
    text.lines().skip(1).filter(|l| !l.trim().is_empty()).map(row).collect()
}

#[test]
fn plantarflexion_table_compares_at_the_measurement_times_and_json_balances_for_both_variants() {
    let want = measured();
    let (code, table, err) = hill(&["plantarflexion"]);
    assert_eq!(code, 0, "{err}");
    let rows: Vec<Vec<f64>> = table
        .lines()
        .filter_map(|l| l.split_whitespace().map(|c| c.parse::<f64>().ok()).collect())
        .filter(|r: &Vec<f64>| r.len() == 5)
        .collect();
    assert_eq!(rows.len(), want.len(), "{table}");
    let (p0, m0) = (rows[0][2], want[0].1);
    for (r, (t, e)) in rows.iter().zip(&want) {
        // t and the measured energy as in the file (printed to 0.01 s and 0.1 J/kg);
        // the "rel. 1.96 s" columns are the raw ones minus their value at 1.96 s.
        assert!((r[0] - t).abs() <= 0.005 && (r[1] - e).abs() <= 0.05, "{r:?} vs ({t}, {e})");
        assert!((r[3] - (e - m0)).abs() <= 0.05, "{r:?}");
        assert!((r[4] - (r[2] - p0)).abs() <= 0.1 + 1e-9, "{r:?}");
    }
    assert!(table.contains("at t = 60.00 s: E = ") && table.contains("flags none"), "{table}");
    let mut energies = Vec::new();
    for variant in ["haeufle2020", "umberger2003"] {
        let (code, out, err) = hill(&["plantarflexion", "--format", "json", "--energy", variant]);
        assert_eq!(code, 0, "{err}");
        let v: Value = serde_json::from_str(&out).unwrap();
        let s = &v["summary"];
        let f = |k: &str| s[k].as_f64().unwrap();
        assert_eq!(s["energy_model"], variant);
        // E = H + |W| (docs/reference/energy.md#metabolic-quantities), no flags, the tendon taut
        // throughout (docs/reference/plantarflexion.md#plantarflexion-simulation).
        assert!(
            (f("energy_J_kg") - (f("heat_J_kg") + f("work_J_kg").abs())).abs()
                <= 1e-9 * f("energy_J_kg")
        );
        assert_eq!(s["flags"].as_array().map(Vec::len), Some(0), "{variant}");
        assert!(f("min_see_stretch_m") > 0.0, "{variant}");
        assert!(f("energy_balance_residual_J").abs() <= 1e-6, "{variant}");
        energies.push(f("energy_J_kg"));
    }
    // Same mechanics (the same work), different heat models: different energies.
    assert!((energies[0] - energies[1]).abs() > 0.01 * energies[0], "{energies:?}");
}

/// `hill arm --work` as JSON with the series, at a tight tolerance.
fn arm_work_json(extra: &[&str]) -> Value {
    let mut args = vec!["arm", "--work", "--format", "json", "--series", "--rtol", "1e-10"];
    args.extend_from_slice(&["--atol", "1e-13"]);
    args.extend_from_slice(extra);
    let (code, out, err) = hill(&args);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).unwrap()
}

#[test]
fn arm_work_obeys_the_energy_balance_for_both_models() {
    for activation in ["none", "first-order"] {
        // Until t = 0.15 s, while the arm still moves (it comes to rest by t = 1 s).
        let doc = arm_work_json(&["--activation", activation, "--t-end", "0.15"]);
        let runs = doc["runs"].as_array().unwrap();
        assert_eq!(runs.len(), 2, "--model both is the default");
        for run in runs {
            let model = run["model"].as_str().unwrap();
            let f = |name: &str| {
                run[name].as_f64().unwrap_or_else(|| panic!("{model}: no number field {name}"))
            };
            let mut w_mtc_total = 0.0;
            for m in ["flexor", "extensor"] {
                let g = |n: &str| f(&format!("{m}_{n}"));
                let (w_ce, w_mtc, d_sde) = (g("w_ce_J"), g("w_mtc_J"), g("d_sde_J"));
                let (de_see, de_pee) = (g("de_see_J"), g("de_pee_J"));
                // The damper only dissipates.
                assert!(d_sde >= 0.0, "{model} {m}: D_SDE = {d_sde}");
                // W_CE = W_MTC + ΔE_SEE + ΔE_PEE + D_SDE, recomputed from the printed terms.
                let balance = w_ce - (w_mtc + de_see + de_pee + d_sde);
                assert!(balance.abs() <= 1e-6 * w_ce.abs(), "{model} {m}: {balance} of {w_ce}");
                assert!((balance - g("residual_J")).abs() <= 1e-12 * w_ce.abs());
                w_mtc_total += w_mtc;
            }
            // Independent of the muscle model: the MTCs' work on the arm is its kinetic
            // energy at the end (I φ̈ = Σ r F_MTC, no other torque; at rest at t = 0),
            // I = 0.05 kg m² (docs/reference/arm-scenario.md#arm-field-names).
            let omega = run["series"]["omega_deg_s"].as_array().unwrap();
            assert_eq!(omega[0].as_f64().unwrap(), 0.0);
            let w_end = omega.last().unwrap().as_f64().unwrap().to_radians();
            let kinetic = 0.5 * 0.05 * w_end * w_end;
            assert!(kinetic > 1e-3, "{model}: the arm moves");
            assert!(
                (w_mtc_total - kinetic).abs() <= 1e-6 * kinetic,
                "{model}: ΣW_MTC = {w_mtc_total} vs ½Iω² = {kinetic}"
            );
        }
    }
}

#[test]
fn arm_work_appears_in_every_format_and_only_when_asked() {
    let (code, csv, err) = hill(&["arm", "--work", "--format", "csv"]);
    assert_eq!(code, 0, "{err}");
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for m in ["flexor", "extensor"] {
        for n in ["w_ce_J", "w_mtc_J", "d_sde_J", "de_see_J", "de_pee_J", "residual_J"] {
            assert!(header.contains(&format!("{m}_{n}").as_str()), "{m}_{n} in {header:?}");
        }
    }
    assert_eq!(lines.clone().count(), 2);
    for line in lines {
        assert_eq!(line.split(',').count(), header.len());
    }
    let (code, plain, _) = hill(&["arm", "--format", "csv"]);
    assert_eq!(code, 0);
    assert!(!plain.contains("w_ce_J"));
    let (code, table, err) = hill(&["arm", "--work", "--model", "previous"]);
    assert_eq!(code, 0, "{err}");
    assert!(table.contains("W_CE (J)") && table.contains("extensor"), "{table}");
    let (code, _, err) = hill(&["arm", "--work", "--series", "--format", "csv"]);
    assert_eq!(code, 2);
    assert!(err.contains("--work"), "{err}");
}
