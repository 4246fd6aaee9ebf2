//! The `hill` binary run as a process: every subcommand, format and error path.
//!
//! Expected values come from docs/reference/model.md (reference values, derived constants), the
//! golden files computed by the authors' code, docs/reference/arm-scenario.md (properties of the
//! scenario) and invariants such as the force balance `F_SEE + F_SDE = F_CE + F_PEE` (Eq. 1: true
//! only at the right `l̇_CE`, since `F_CE` and `F_SDE` are formed from it) — never from this
//! program's own output.

mod common;

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use common::{Out, fails, json, run, write};
use serde_json::Value;

/// Run `hill args` (see [`common::run`]); no output of this program holds a NaN or an inf.
fn hill_with(args: &[&str], stdin: Option<&str>) -> Out {
    let out = common::run(args, stdin);
    assert!(!out.stdout.contains("NaN") && !out.stdout.contains("inf"), "{}", out.stdout);
    out
}

/// Run `hill args`, expect success and a silent stderr, return stdout.
fn ok(args: &[&str]) -> String {
    ok_with(args, None)
}

fn ok_with(args: &[&str], stdin: Option<&str>) -> String {
    let out = common::ok_with(args, stdin);
    assert!(!out.contains("NaN") && !out.contains("inf"), "{out}");
    out
}

/// A fresh directory for one test's files.
fn temp_dir(test: &str) -> PathBuf {
    common::temp_dir("cli", test)
}

fn close(a: f64, b: f64, rel: f64, abs: f64) -> bool {
    (a - b).abs() <= rel * b.abs() + abs
}

/// The force balance of Eq. 1, `F_SEE + F_SDE = F_CE + F_PEE` (N), to round-off of the
/// forces: it holds only at the right root `l̇_CE`, from which `F_CE` (Eq. 3/8) and `F_SDE`
/// (Eq. 11) are formed.
fn balanced(f_see: f64, f_sde: f64, f_ce: f64, f_pee: f64) -> bool {
    close(f_see + f_sde, f_ce + f_pee, 1e-9, 1e-6)
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn golden(name: &str) -> Vec<Vec<String>> {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../hill-core/tests/data/golden").join(name);
    let text = std::fs::read_to_string(path).unwrap();
    text.lines().skip(1).map(|l| l.split(',').map(String::from).collect()).collect()
}

fn muscle_name(code: &str) -> &'static str {
    if code == "1" { "flexor" } else { "extensor" }
}

// ---------------------------------------------------------------- help

#[test]
fn help_lists_every_subcommand() {
    let help = ok(&["--help"]);
    for cmd in ["arm", "eval", "curves", "equilibrium", "params"] {
        assert!(help.contains(cmd), "{cmd}");
    }
    let arm = ok(&["arm", "--help"]);
    for opt in [
        "--model",
        "--format",
        "--output",
        "--series",
        "--plot",
        "--params",
        "--rtol",
        "--atol",
        "--t-end",
        "--activation",
    ] {
        assert!(arm.contains(opt), "{opt}");
    }
}

// ---------------------------------------------------------------- arm

#[test]
fn arm_table_lists_both_models_with_the_papers_figures() {
    let table = ok(&["arm"]);
    let lines: Vec<&str> = table.lines().collect();
    assert!(lines[0].starts_with("model") && lines[0].contains("paper t_reach"), "{table}");
    let row_2014 = lines.iter().find(|l| l.starts_with("haeufle2014")).unwrap();
    let row_prev = lines.iter().find(|l| l.starts_with("previous")).unwrap();
    // Paper, section 3: 0.29 s / 868 °/s (2014 model), 0.5 s / 572 °/s (previous model).
    assert!(row_2014.contains(" 0.29 ") && row_2014.contains(" 868 "), "{row_2014}");
    assert!(row_prev.contains(" 0.5 ") && row_prev.contains(" 572 "), "{row_prev}");
}

const SUMMARY_KEYS: [&str; 12] = [
    "model",
    "t_reach_s",
    "omega_max_deg_s",
    "t_omega_max_s",
    "phi_max_deg",
    "phi_end_deg",
    "rhs_evals",
    "steps_accepted",
    "steps_rejected",
    "stage_retries",
    "flexor_flags",
    "extensor_flags",
];

#[test]
fn arm_reports_the_flags_its_muscles_met_in_table_csv_and_json() {
    // A relaxed extensor (q_ext = q_0): the elbow overshoots and the flexor tendon goes
    // slack while its CE pushes (F_CE < 0); the default scenario meets no flag.
    let dir = temp_dir("arm-flags");
    let file = write(&dir, "relaxed.toml", "[arm]\nq_ext = 0.001\n");
    let path = file.as_str();
    let v = json(&ok(&["arm", "--format", "json", "--model", "haeufle2014", "--params", path]));
    let flexor = v["runs"][0]["flexor_flags"].as_array().unwrap();
    let names: Vec<&str> = flexor.iter().map(|f| f.as_str().unwrap()).collect();
    assert!(names.contains(&"see_slack") && names.contains(&"negative_force"), "{names:?}");
    assert!(v["runs"][0]["stage_retries"].as_u64().is_some());
    let csv = ok(&["arm", "--format", "csv", "--model", "haeufle2014", "--params", path]);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let row: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    let col = header.iter().position(|h| *h == "flexor_flags").unwrap();
    assert!(row[col].contains("see_slack"), "{csv}");
    let table = ok(&["arm", "--model", "haeufle2014", "--params", path]);
    assert!(table.lines().next().unwrap().contains("flags"), "{table}");
    assert!(table.contains("see_slack"), "{table}");
    let default = json(&ok(&["arm", "--format", "json"]));
    for run in default["runs"].as_array().unwrap() {
        assert_eq!(run["flexor_flags"].as_array().unwrap().len(), 0, "{run}");
        assert_eq!(run["extensor_flags"].as_array().unwrap().len(), 0, "{run}");
    }
}

#[test]
fn arm_json_2014_model_reaches_the_target_sooner_and_faster() {
    let v = json(&ok(&["arm", "--format", "json"]));
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    for run in runs {
        let mut keys: Vec<&str> = run.as_object().unwrap().keys().map(String::as_str).collect();
        let mut expected = SUMMARY_KEYS.to_vec();
        // Every field of the CSV summary: the paper's figures too.
        expected.extend(["paper_t_reach_s", "paper_omega_max_deg_s"]);
        keys.sort_unstable();
        expected.sort_unstable();
        assert_eq!(keys, expected);
        assert!(run["steps_accepted"].as_u64().unwrap() > 0);
    }
    assert_eq!(
        (runs[0]["model"].as_str(), runs[1]["model"].as_str()),
        (Some("haeufle2014"), Some("previous"))
    );
    // docs/reference/arm-scenario.md#arm-results-of-the-paper: the 2014 model reaches 135° sooner
    // and with a higher ω_max.
    let t = |i: usize| runs[i]["t_reach_s"].as_f64().unwrap_or(f64::INFINITY);
    let w = |i: usize| runs[i]["omega_max_deg_s"].as_f64().unwrap();
    assert!(t(0) < t(1), "t_reach {} vs {}", t(0), t(1));
    assert!(w(0) > w(1), "ω_max {} vs {}", w(0), w(1));
    assert!(runs[0]["phi_max_deg"].as_f64().unwrap() >= 134.0);
}

#[test]
fn arm_csv_summary_carries_the_same_numbers_as_json() {
    let v = json(&ok(&["arm", "--format", "json", "--model", "previous"]));
    let csv = ok(&["arm", "--format", "csv", "--model", "previous"]);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 2);
    let header: Vec<&str> = lines[0].split(',').collect();
    let row: Vec<&str> = lines[1].split(',').collect();
    let run = &v["runs"][0];
    for key in ["omega_max_deg_s", "t_omega_max_s", "phi_max_deg", "phi_end_deg"] {
        let i = header.iter().position(|h| *h == key).unwrap();
        assert_eq!(row[i].parse::<f64>().unwrap(), run[key].as_f64().unwrap(), "{key}");
    }
    let i = header.iter().position(|h| *h == "paper_omega_max_deg_s").unwrap();
    assert_eq!(row[i], "572");
}

#[test]
fn arm_series_has_every_column_and_satisfies_the_force_balance() {
    let v = json(&ok(&["arm", "--format", "json", "--series", "--model", "haeufle2014"]));
    let s = &v["runs"][0]["series"];
    let mut names = vec!["t".to_owned(), "phi_deg".into(), "omega_deg_s".into()];
    for m in ["flexor", "extensor"] {
        // The series (l_ce … q, branch) plus the path (l_mtc, lever_arm) and F_isom.
        for c in [
            "q",
            "l_mtc",
            "lever_arm",
            "l_ce",
            "dot_l_ce",
            "f_mtc",
            "f_see",
            "f_pee",
            "f_isom",
            "f_ce",
            "f_sde",
            "branch",
        ] {
            names.push(format!("{m}_{c}"));
        }
    }
    let n = s["t"].as_array().unwrap().len();
    assert!(n > 10);
    for name in &names {
        assert_eq!(s[name].as_array().map(Vec::len), Some(n), "{name}");
    }
    assert_eq!(s.as_object().unwrap().len(), names.len());
    let t = nums(&s["t"]);
    assert_eq!((t[0], t[n - 1]), (0.0, 1.0), "0 … t_end = 1 s");
    assert!(t.windows(2).all(|w| w[0] < w[1]));
    assert_eq!(nums(&s["phi_deg"])[0], 45.0, "φ(0) = 45°");
    assert_eq!(nums(&s["omega_deg_s"])[0], 0.0);
    assert!(nums(&s["flexor_q"]).iter().all(|&q| q == 0.66));
    assert!(nums(&s["extensor_q"]).iter().all(|&q| q == 0.12));
    for m in ["flexor", "extensor"] {
        let col = |c: &str| nums(&s[format!("{m}_{c}")]);
        let (see, sde, ce, pee) = (col("f_see"), col("f_sde"), col("f_ce"), col("f_pee"));
        for i in 0..n {
            assert!(balanced(see[i], sde[i], ce[i], pee[i]), "{m} force balance at {i}");
        }
        for b in s[format!("{m}_branch")].as_array().unwrap() {
            assert!(matches!(b.as_str(), Some("concentric" | "eccentric")), "{b}");
        }
    }
}

#[test]
fn arm_initial_ce_lengths_are_the_static_equilibrium() {
    // docs/reference/arm-scenario.md#arm-inputs-and-initial-state: l_CE(0) from the equilibrium at
    // l_MTC(45°) with each muscle's q.
    let v = json(&ok(&["arm", "--format", "json", "--series", "--model", "previous"]));
    let s = &v["runs"][0]["series"];
    let phi = std::f64::consts::FRAC_PI_4;
    let cases = [
        ("flexor", 0.286 - 0.014 * phi - 0.00396 * phi * phi, "0.66"),
        ("extensor", 0.2260 + 0.025 * phi, "0.12"),
    ];
    for (m, l_mtc, q) in cases {
        let l = ok(&["equilibrium", "--muscle", m, "--l-mtc", &l_mtc.to_string(), "--q", q]);
        let expected: f64 = l.trim().parse().unwrap();
        assert!(close(nums(&s[format!("{m}_l_ce")])[0], expected, 1e-12, 0.0), "{m}");
    }
}

#[test]
fn arm_flexor_forces_of_both_models_agree_at_first() {
    // docs/reference/arm-scenario.md#arm-results-of-the-paper: within 1 % over the first 20 ms.
    let v = json(&ok(&["arm", "--format", "json", "--series", "--dt", "0.001", "--t-end", "0.02"]));
    let f = |i: usize| nums(&v["runs"][i]["series"]["flexor_f_mtc"]);
    let (a, b) = (f(0), f(1));
    assert_eq!(a.len(), 21);
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() <= 0.01 * y.abs(), "{x} vs {y}");
    }
    let previous = &v["runs"][1]["series"];
    for side in ["flexor_branch", "extensor_branch"] {
        assert!(
            previous[side].as_array().unwrap().iter().all(|b| b == "concentric"),
            "previous model has no eccentric branch"
        );
    }
}

#[test]
fn arm_series_csv_on_a_time_grid() {
    let csv = ok(&["arm", "--format", "csv", "--series", "--dt", "0.1"]);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + 2 * 11, "header + 11 samples per model");
    assert!(
        lines[0].starts_with("model,t,phi_deg,omega_deg_s,flexor_q,flexor_l_mtc,"),
        "{}",
        lines[0]
    );
    let width = lines[0].split(',').count();
    assert_eq!(width, 1 + 3 + 2 * 12);
    assert!(lines[1..].iter().all(|l| l.split(',').count() == width));
    assert!(
        lines[1].starts_with("haeufle2014,0,45,0,") && lines[12].starts_with("previous,0,45,0,")
    );
    assert!(lines[11].starts_with("haeufle2014,1,"), "{}", lines[11]);
}

#[test]
fn arm_writes_output_and_plot_files() {
    let dir = temp_dir("arm-files");
    let (out, svg) = (dir.join("runs.json"), dir.join("fig5.svg"));
    let stdout = ok(&[
        "arm",
        "--format",
        "json",
        "--output",
        out.to_str().unwrap(),
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(stdout.is_empty());
    let v = json(&std::fs::read_to_string(&out).unwrap());
    assert_eq!(v["runs"].as_array().unwrap().len(), 2);
    let svg = std::fs::read_to_string(&svg).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    for needle in [
        "Elbow angle",
        "Angular velocity",
        "MTC forces",
        "φ_des = 135°",
        "stroke-dasharray",
        "#1f4e9c",
        "#c62828",
    ] {
        assert!(svg.contains(needle), "{needle}");
    }
    // Per model: angle, velocity, flexor and extensor force; plus the φ_des line.
    assert_eq!(svg.matches("<path ").count(), 2 * 4 + 1);
    assert!(!svg.contains("NaN"));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn arm_params_file_and_flags_override_it() {
    let dir = temp_dir("arm-params");
    let defaults = write(&dir, "defaults.toml", &ok(&["params"]));
    assert_eq!(
        ok(&["arm", "--format", "json", "--params", &defaults]),
        ok(&["arm", "--format", "json"])
    );

    let file = write(&dir, "short.toml", "[arm]\nt_end = 0.5\nactivation = \"hatze\"\n");
    let v = json(&ok(&[
        "arm", "--format", "json", "--series", "--model", "previous", "--params", &file,
    ]));
    let t = nums(&v["runs"][0]["series"]["t"]);
    assert_eq!(*t.last().unwrap(), 0.5);
    assert!(nums(&v["runs"][0]["series"]["flexor_q"])[0] < 0.66, "Hatze activation starts at rest");
    // Flags win over the file: back to the default scenario.
    let overridden =
        ok(&["arm", "--format", "json", "--params", &file, "--t-end", "1", "--activation", "none"]);
    assert_eq!(overridden, ok(&["arm", "--format", "json"]));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn arm_activation_dynamics_run() {
    // With dynamics the activity starts at rest and rises towards the stimulation, so the
    // motion differs from the one with the activity held at its value.
    let t_reach = |v: &Value| v["runs"][0]["t_reach_s"].as_f64().unwrap();
    let held = t_reach(&json(&ok(&["arm", "--format", "json", "--activation", "none"])));
    for a in ["first-order", "hatze", "umberger", "millard"] {
        let v = json(&ok(&["arm", "--format", "json", "--activation", a, "--series"]));
        assert_eq!(v["runs"].as_array().unwrap().len(), 2, "{a}");
        let q = nums(&v["runs"][0]["series"]["flexor_q"]);
        assert!(q[0] < 0.66 && q[q.len() - 1] > q[0], "{a}: q rises from rest, {q:?}");
        assert!((t_reach(&v) - held).abs() > 1e-3, "{a}: {} vs {held}", t_reach(&v));
    }
}

#[test]
fn arm_parameter_file_errors_exit_2() {
    let dir = temp_dir("arm-errors");
    let typo = write(&dir, "typo.toml", "[flexor]\nF_mx = 1500\n");
    let e = fails(&["arm", "--params", &typo], None, 2);
    assert!(e.contains("unknown key `F_mx` in [flexor]; did you mean `F_max`?"), "{e}");
    assert!(e.contains("typo.toml"), "{e}");

    let bad = write(&dir, "bad.toml", "[flexor]\nF_max = -1\n");
    let e = fails(&["arm", "--params", &bad], None, 2);
    assert!(e.contains("invalid parameter F_max = -1: must be finite and > 0"), "{e}");

    let syntax = write(&dir, "syntax.toml", "[arm]\nt_end = \n");
    let e = fails(&["arm", "--params", &syntax], None, 2);
    assert!(e.contains("line 2"), "{e}");

    let missing = dir.join("missing.toml");
    let e = fails(&["arm", "--params", missing.to_str().unwrap()], None, 2);
    assert!(e.contains("cannot read") && e.contains("missing.toml"), "{e}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn tolerances_below_round_off_are_refused_before_integrating() {
    // rtol = 1e-300 once ran into "muscle model failed at t = inf s"; every command that
    // integrates now refuses it up front, naming the floor 100 ε.
    let floor = "rtol = 1e-300: must be finite and >= 2.220446049250313e-14";
    let e = fails(&["arm", "--rtol", "1e-300", "--atol", "0"], None, 2);
    assert!(e.contains(floor), "{e}");
    let e = fails(&["arm", "--rtol", "1e-16", "--atol", "1e-9"], None, 2);
    assert!(e.contains("rtol = 1e-16: must be finite and >= 2.220446049250313e-14"), "{e}");
    let dir = temp_dir("tiny_rtol");
    let grid = write(&dir, "grid.toml", "q_flex = [0.5, 0.6]\n");
    let e = fails(&["sweep", "--grid", &grid, "--rtol", "1e-300", "--atol", "0"], None, 2);
    assert!(e.contains(floor), "{e}");
    std::fs::remove_dir_all(dir).unwrap();
    // The floor itself works (atol = 0: pure relative control).
    let o = ok_with(&["arm", "--rtol", "1e-13", "--atol", "0", "--format", "json"], None);
    assert!(json(&o).is_array() || json(&o).is_object());
}

#[test]
fn eval_says_on_a_terminal_that_it_reads_stdin() {
    let piped = run(&["eval"], Some("l_CE,l_MTC,dot_l_MTC,q\n0.09,0.27,0,0.5\n"));
    assert_eq!(piped.code, 0, "{}", piped.stderr);
    assert!(piped.stderr.is_empty(), "no notice for piped input: {}", piped.stderr);
    // At a terminal (util-linux `script` gives the program a pseudo-terminal and passes our
    // input through it, ending it with EOF) the notice comes first on stderr.
    let script = Command::new("script")
        .args(["-qec", &format!("{} eval", env!("CARGO_BIN_EXE_hill")), "/dev/null"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn();
    let Ok(mut child) = script else {
        eprintln!("skipped: util-linux `script` is not installed");
        return;
    };
    let input = "l_CE,l_MTC,dot_l_MTC,q\n0.09,0.27,0,0.5\n";
    child.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
    let o = child.wait_with_output().unwrap();
    let terminal = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{terminal}");
    let notice = terminal.find(hill_cli::commands::eval::TERMINAL_NOTICE);
    let row = terminal.find("F_MTC");
    assert!(notice.is_some() && row.is_some() && notice < row, "{terminal}");
}

#[test]
fn binary_input_is_escaped_in_error_messages() {
    let dir = temp_dir("binary");
    let path = dir.join("states.csv");
    std::fs::write(&path, b"l_\0CE,l_MTC,dot_l_MTC,q\n0.09,0.27,0,0.5\n").unwrap();
    let e = fails(&["eval", "--input", path.to_str().unwrap()], None, 2);
    assert!(e.starts_with("error: line 1: unknown column `l_\\0CE`; did you mean `l_CE`?"), "{e}");
    assert!(!e.trim_end().chars().any(char::is_control), "{e:?}");
    std::fs::write(&path, b"t,l_mtc,u\n0,0.3,0.1\n\x1b[2J,0.3,0.1\n").unwrap();
    let e = fails(&["drive", "--input", path.to_str().unwrap()], None, 2);
    assert!(e.contains("line 3: column `t` = `\\u{1b}[2J` is not a finite number"), "{e}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn params_name_the_exponents_nu_and_read_the_old_names() {
    let text = ok_with(&["params", "--preset", "flexor"], None);
    // docs/reference/model.md#muscle-parameters: nu_CE,des = 1.5, nu_CE,asc = 3, nu_PEE = 2.5.
    for line in ["nu_CElimb_des = 1.5", "nu_CElimb_asc = 3.0", "nu_PEE = 2.5"] {
        assert!(text.lines().any(|l| l.starts_with(line)), "{line}: {text}");
    }
    assert!(!text.contains("v_CElimb") && !text.contains("\nv_PEE"), "{text}");
    let dir = temp_dir("old_names");
    let old = write(&dir, "old.toml", "[flexor]\nv_PEE = 2.0\n");
    let new = write(&dir, "new.toml", "[flexor]\nnu_PEE = 2.0\n");
    let a = ok_with(&["arm", "--params", &old, "--model", "previous", "--format", "csv"], None);
    let b = ok_with(&["arm", "--params", &new, "--model", "previous", "--format", "csv"], None);
    assert_eq!(a, b);
    let grid = write(&dir, "grid.csv", "flexor.v_PEE\n2.0\n");
    let rows = ok_with(&["sweep", "--grid", &grid, "--model", "previous"], None);
    assert!(rows.lines().count() == 2, "{rows}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn arm_invalid_options_exit_2() {
    let e = fails(&["arm", "--t-end", "-1"], None, 2);
    assert!(e.contains("t_end = -1"), "{e}");
    let e = fails(&["arm", "--rtol", "-1"], None, 2);
    assert!(e.contains("rtol"), "{e}");
    let e = fails(&["arm", "--series"], None, 2);
    assert!(e.contains("--series"), "{e}");
    let e = fails(&["arm", "--series", "--format", "json", "--dt", "0"], None, 2);
    assert!(e.contains("--dt"), "{e}");
    // clap's own usage errors keep clap's exit code 2.
    let o = hill_with(&["arm", "--model", "fastest"], None);
    assert_eq!(o.code, 2);
    assert!(o.stderr.contains("haeufle2014"), "{}", o.stderr);
}

#[test]
fn arm_failed_integration_exits_1() {
    // A flexor path that shortens through zero as the elbow flexes: l_MTC drops below l_CE.
    let dir = temp_dir("arm-fail");
    let file = write(&dir, "path.toml", "[arm]\nflex_lmtc = [0.45, -0.2, 0.0]\n");
    let e = fails(&["arm", "--params", &file, "--model", "haeufle2014"], None, 1);
    assert!(e.contains("failed at t = ") && e.contains("l_CE"), "{e}");
    std::fs::remove_dir_all(dir).unwrap();
}

// ---------------------------------------------------------------- eval

/// Every 97th golden row as `hill eval` input, with its expected outputs.
fn golden_sample() -> (String, Vec<Vec<String>>) {
    let rows: Vec<Vec<String>> = golden("mtc_reference.csv").into_iter().step_by(97).collect();
    let mut csv = String::from("muscle,l_CE,l_MTC,dot_l_MTC,q\n");
    for r in &rows {
        csv += &format!("{},{}\n", muscle_name(&r[0]), r[1..5].join(","));
    }
    (csv, rows)
}

#[test]
fn eval_matches_the_authors_code() {
    let (input, rows) = golden_sample();
    assert!(rows.len() > 15);
    let out = ok_with(&["eval"], Some(&input));
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(
        lines[0],
        "muscle,l_CE,l_MTC,dot_l_MTC,q,F_MTC,dot_l_CE,F_SEE,F_PEE,F_isom,F_CE,F_SDE,branch,flags"
    );
    assert_eq!(lines.len(), rows.len() + 1);
    for (line, expected) in lines[1..].iter().zip(&rows) {
        let got: Vec<&str> = line.split(',').collect();
        assert_eq!(got[1..5].join(","), expected[1..5].join(","), "inputs are echoed");
        for k in 0..7 {
            let (a, b): (f64, f64) =
                (got[5 + k].parse().unwrap(), expected[5 + k].parse().unwrap());
            let floor = if k == 1 { 1e-12 } else { 1e-9 };
            assert!(close(a, b, 1e-9, floor), "column {k}: {a} vs golden {b}\n{line}");
        }
        let f = |k: usize| -> f64 { got[k].parse().unwrap() };
        assert!(balanced(f(7), f(11), f(10), f(8)), "force balance: {line}");
        // docs/reference/model.md#evaluation-order step 7: the eccentric branch exactly when the
        // concentric root is > 0.
        let golden_velocity: f64 = expected[6].parse().unwrap();
        let branch = if golden_velocity > 0.0 { "eccentric" } else { "concentric" };
        assert_eq!(got[12], branch, "{line}");
    }
}

#[test]
fn eval_outputs_writes_only_the_named_columns_and_rejects_unknown_names() {
    let (input, rows) = golden_sample();
    let out = ok_with(&["eval", "--outputs", "dot_l_CE,F_MTC"], Some(&input));
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "muscle,l_CE,l_MTC,dot_l_MTC,q,dot_l_CE,F_MTC");
    for (line, expected) in lines[1..].iter().zip(&rows) {
        let got: Vec<f64> = line.split(',').skip(5).map(|v| v.parse().unwrap()).collect();
        let want: [f64; 2] = [expected[6].parse().unwrap(), expected[5].parse().unwrap()];
        assert!(
            close(got[0], want[0], 1e-9, 1e-12) && close(got[1], want[1], 1e-9, 1e-9),
            "{line}"
        );
    }
    let err = fails(&["eval", "--outputs", "dot_l_CE,F_MT"], Some(&input), 2);
    assert!(err.contains("unknown output `F_MT`"), "{err}");
    assert!(
        err.contains("F_MTC, dot_l_CE, F_SEE, F_PEE, F_isom, F_CE, F_SDE, branch, flags"),
        "{err}"
    );
}

#[test]
fn eval_json_from_a_file_with_the_previous_model() {
    let dir = temp_dir("eval-json");
    let (input, rows) = golden_sample();
    let file = write(&dir, "states.csv", &input);
    let v = json(&ok(&["eval", "--input", &file, "--format", "json", "--model", "previous"]));
    assert_eq!(v["model"], "previous");
    let out = v["rows"].as_array().unwrap();
    assert_eq!(out.len(), rows.len());
    for (r, g) in out.iter().zip(&rows) {
        assert_eq!(r["muscle"], muscle_name(&g[0]));
        assert_eq!(r["l_CE"].as_f64().unwrap(), g[1].parse::<f64>().unwrap());
        assert_eq!(r["branch"], "concentric", "the previous model has one branch");
        let f = |k: &str| r[k].as_f64().unwrap();
        assert!(balanced(f("F_SEE"), f("F_SDE"), f("F_CE"), f("F_PEE")), "force balance: {r}");
        assert!(r["flags"].is_array(), "flags as a list of names");
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn eval_isometric_state_of_model_md() {
    // docs/reference/model.md#reference-checks: flexor at l_MTC = 0.264 m, q = 0.5, l_CE =
    // 0.0840122266 m: F_MTC = 699.66 N.
    let input = "l_CE,l_MTC,dot_l_MTC,q\n0.0840122266,0.264,0,0.5\n";
    let out = ok_with(&["eval", "--input", "-"], Some(input));
    let row: Vec<&str> = out.lines().nth(1).unwrap().split(',').collect();
    let f_mtc: f64 = row[4].parse().unwrap();
    assert!((f_mtc - 699.66).abs() < 0.01, "{f_mtc}");
    assert_eq!(row[row.len() - 1], "", "no flags");
}

#[test]
fn eval_bad_rows_report_their_line_and_exit_2() {
    let header = "l_CE,l_MTC,dot_l_MTC,q\n";
    let e = fails(&["eval"], Some(&format!("{header}0.09,0.264,0,0.5\n0.09,abc,0,0.5\n")), 2);
    assert!(e.starts_with("error: line 3: `l_MTC` = `abc` is not a number"), "{e}");
    let e = fails(&["eval"], Some(&format!("{header}\n0.3,0.264,0,0.5\n")), 2);
    assert!(e.starts_with("error: line 3: invalid input l_CE = 0.3"), "{e}");
    let e = fails(&["eval"], Some(&format!("{header}0.09,0.264,0\n")), 2);
    assert!(e.starts_with("error: line 2: expected 4 fields"), "{e}");
    let e = fails(&["eval"], Some("l_CE,l_MTC,dot_l_MTC,q,muscle\n0.09,0.27,0,0.5,biceps\n"), 2);
    assert!(e.contains("line 2") && e.contains("flexor or extensor"), "{e}");
    let e = fails(&["eval"], Some("l_ce,l_MTC,dot_l_MTC,q\n"), 2);
    assert!(e.contains("line 1: unknown column `l_ce`; did you mean `l_CE`?"), "{e}");
    let e = fails(&["eval"], Some("l_CE,l_MTC,q\n"), 2);
    assert!(e.contains("missing column `dot_l_MTC`"), "{e}");
    let e = fails(&["eval", "--input", "/nonexistent/states.csv"], None, 2);
    assert!(e.contains("/nonexistent/states.csv"), "{e}");
}

// ---------------------------------------------------------------- equilibrium

#[test]
fn equilibrium_matches_model_md() {
    for (q, l_ce) in [("0.01", 0.0893969762), ("0.5", 0.0840122266), ("1.0", 0.0806196902)] {
        let out = ok(&["equilibrium", "--l-mtc", "0.264", "--q", q]);
        let got: f64 = out.trim().parse().unwrap();
        assert!((got - l_ce).abs() < 1e-10, "q = {q}: {got}");
    }
}

#[test]
fn equilibrium_matches_the_golden_file() {
    for r in golden("equilibrium_reference.csv").iter().step_by(7) {
        let out =
            ok(&["equilibrium", "--muscle", muscle_name(&r[0]), "--l-mtc", &r[1], "--q", &r[2]]);
        let (got, expected): (f64, f64) = (out.trim().parse().unwrap(), r[3].parse().unwrap());
        assert!((got - expected).abs() < 1e-12, "{r:?}: {got}");
    }
}

#[test]
fn equilibrium_errors_exit_2() {
    // docs/reference/model.md#initial-condition: a slack tendon (l_MTC ≤ l_SEE,0 = 0.172 m) has no
    // root.
    let e = fails(&["equilibrium", "--l-mtc", "0.17", "--q", "0.5"], None, 2);
    assert!(e.contains("no static equilibrium"), "{e}");
    let e = fails(&["equilibrium", "--l-mtc", "0.264", "--q", "1.5"], None, 2);
    assert!(e.contains("q = 1.5"), "{e}");
    let o = hill_with(&["equilibrium", "--q", "0.5"], None);
    assert_eq!(o.code, 2, "clap: --l-mtc is required");
}

// ---------------------------------------------------------------- curves

fn curve(args: &[&str]) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut full = vec!["curves"];
    full.extend_from_slice(args);
    let out = ok(&full);
    let mut lines = out.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    (header, rows)
}

#[test]
fn curve_force_length_and_pee() {
    let (h, rows) = curve(&["--curve", "fl", "--q", "0.5", "--points", "50"]);
    assert_eq!(h, ["l_CE", "F_isom", "F_CE", "F_PEE"]);
    assert_eq!(rows.len(), 50);
    for r in &rows {
        assert!(r[1] > 0.0 && r[1] <= 1.0);
        assert!(close(r[2], 0.5 * r[1] * 1420.0, 1e-12, 1e-9), "isometric F_CE = q F_isom F_max");
        if r[0] < 0.9 * 0.092 {
            assert_eq!(r[3], 0.0, "no PEE force below l_PEE,0");
        }
    }
    let (h, rows) = curve(&["--curve", "pee", "--muscle", "extensor"]);
    assert_eq!(h, ["l_CE", "F_PEE"]);
    // docs/reference/model.md Eq. 12: F_PEE(l_CE = (1 + ΔW_des) l_CE,opt) = 𝓕_PEE F_max = 2 · 1550
    // N.
    let k_pee = 2.0 * 1550.0 / (0.093f64 * (0.35 + 1.0 - 0.9)).powf(2.5);
    for r in &rows {
        let expected =
            if r[0] < 0.9 * 0.093 { 0.0 } else { k_pee * (r[0] - 0.9 * 0.093).powf(2.5) };
        assert!(close(r[1], expected, 1e-12, 1e-9), "{r:?}");
    }
}

#[test]
fn curve_force_velocity_of_both_models() {
    let (h, rows) = curve(&["--curve", "fv", "--q", "1"]);
    assert_eq!(h, ["dot_l_CE", "F_CE_haeufle2014", "F_CE_previous"]);
    assert_eq!(rows.len(), 201);
    let f_iso = 1420.0; // q F_isom F_max at l_CE = l_CE,opt
    assert!(
        rows[0][1].abs() < 1e-9 && rows[0][2].abs() < 1e-9,
        "zero force at the maximum shortening velocity"
    );
    for r in &rows {
        if r[0] <= 0.0 {
            assert_eq!(r[1], r[2], "identical concentric branches");
            assert!(r[1] <= f_iso + 1e-9);
        } else {
            assert!(r[1] > f_iso && r[1] < 1.5 * f_iso, "eccentric asymptote F_e q F_isom F_max");
        }
    }
    // Eq. 9: at 0 the eccentric slope is S_e = 2 times the concentric one; the eccentric
    // hyperbola flattens towards its asymptote, the continued concentric one steepens.
    let first = rows.iter().find(|r| r[0] > 0.0).unwrap();
    let ratio = (first[1] - f_iso) / (first[2] - f_iso);
    assert!(ratio > 1.0 && ratio < 2.0, "{ratio}");
    let last = rows.last().unwrap();
    assert!(last[2] > last[1], "{last:?}");
    assert!(rows.windows(2).all(|w| w[1][1] > w[0][1]), "monotonic");
}

#[test]
fn curve_see_and_sde_follow_the_derived_constants() {
    let (h, rows) = curve(&["--curve", "see"]);
    assert_eq!(h, ["l_SEE", "F_SEE"]);
    // docs/reference/model.md#derived-constants: l_SEE,nll = 1.0425 · 0.172 m, K_SEE,l = 568 /
    // (0.017 · 0.172) N/m.
    let (nll, k_l) = (1.0425 * 0.172, 568.0 / (0.017 * 0.172));
    for r in &rows {
        if r[0] <= 0.172 {
            assert_eq!(r[1], 0.0);
        } else if r[0] >= nll {
            assert!(close(r[1], 568.0 + k_l * (r[0] - nll), 1e-9, 1e-9), "{r:?}");
        }
    }
    let (h, rows) = curve(&["--curve", "sde", "--points", "3"]);
    assert_eq!(h, ["F_MTC", "d_SE"]);
    // docs/reference/model.md#derived-constants: d_SE,max = 514.49 N·s/m; R_SE = 0.01 of it at zero
    // force.
    assert_eq!(rows.len(), 3);
    assert!((rows[2][1] - 514.49).abs() < 0.005 && (rows[0][1] - 5.1449).abs() < 5e-5, "{rows:?}");
}

#[test]
fn curves_plot_all_panels_or_one() {
    let dir = temp_dir("curves-plot");
    let all = dir.join("all.svg");
    assert!(ok(&["curves", "--plot", all.to_str().unwrap()]).is_empty());
    let svg = std::fs::read_to_string(&all).unwrap();
    for t in
        ["Force–length", "Force–velocity", "Parallel elastic", "Serial elastic", "Serial damping"]
    {
        assert!(svg.contains(t), "{t}");
    }
    let one = dir.join("fv.svg");
    ok(&["curves", "--curve", "fv", "--muscle", "extensor", "--plot", one.to_str().unwrap()]);
    let svg = std::fs::read_to_string(&one).unwrap();
    assert_eq!(svg.matches("<path ").count(), 2, "2014 and previous model");
    assert!(svg.contains("stroke-dasharray") && !svg.contains("NaN"));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn curves_errors_exit_2() {
    let e = fails(&["curves", "--curve", "fv", "--q", "2"], None, 2);
    assert!(e.contains("q = 2"), "{e}");
    let e = fails(&["curves", "--curve", "fv", "--l-ce", "-0.1"], None, 2);
    assert!(e.contains("l_CE = -0.1"), "{e}");
    assert_eq!(hill_with(&["curves"], None).code, 2, "clap: --curve or --plot");
    assert_eq!(hill_with(&["curves", "--curve", "fl", "--points", "1"], None).code, 2);
}

// ---------------------------------------------------------------- params

#[test]
fn params_prints_the_defaults_of_model_md_and_reads_back() {
    let text = ok(&["params"]);
    for section in ["[flexor]", "[extensor]", "[arm]"] {
        assert!(text.contains(section), "{section}");
    }
    for line in [
        "F_max = 1420.0 ",
        "F_max = 1550.0 ",
        "l_SEE0 = 0.187 ",
        "DeltaF_SEE0 = 620.0 ",
        "q_flex = 0.66 ",
        "activation = \"none\"",
    ] {
        assert!(text.contains(line), "{line}");
    }
    let dir = temp_dir("params");
    let file = write(&dir, "p.toml", &text);
    assert_eq!(ok(&["params", "--params", &file]), text, "normalised file is a fixed point");
    let partial = write(&dir, "partial.toml", "[extensor]\nF_max = 1600\n");
    let merged = ok(&["params", "--params", &partial]);
    assert!(merged.contains("F_max = 1600.0 ") && merged.contains("F_max = 1420.0 "));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn params_preset_prints_one_section() {
    let text = ok(&["params", "--preset", "extensor"]);
    assert!(
        text.starts_with("[extensor]\n") && !text.contains("[flexor]") && !text.contains("[arm]")
    );
    assert!(text.contains("F_max = 1550.0 ") && text.contains("l_CEopt = 0.093 "));
    assert_eq!(text.lines().count(), 21, "header + 20 keys");
    let e = hill_with(&["params", "--preset", "flexor", "--params", "x.toml"], None);
    assert_eq!(e.code, 2, "clap: --preset conflicts with --params");
}

// ---------------------------------------------------------------- sweep

/// The columns of a sweep after the parameter columns.
const SWEEP_COLUMNS: &str = "model,t_reach_s,omega_max_deg_s,t_omega_max_s,phi_max_deg,\
                             phi_end_deg,rhs_evals,steps_accepted,steps_rejected,\
                             stage_retries,flexor_flags,extensor_flags,error";

/// Return the default flexor path coefficients, read from `hill params`.
fn default_flex_lmtc() -> [f64; 3] {
    let text = ok(&["params"]);
    let line = text.lines().find(|l| l.starts_with("flex_lmtc = [")).unwrap();
    let inner = &line[line.find('[').unwrap() + 1..line.find(']').unwrap()];
    let c: Vec<f64> = inner.split(',').map(|x| x.trim().parse().unwrap()).collect();
    [c[0], c[1], c[2]]
}

/// Return a parameter file (the `hill params` format) that sets `values` (sweep names).
fn params_file(values: &[(String, f64)]) -> String {
    let mut sections: [(&str, String); 3] =
        [("flexor", String::new()), ("extensor", String::new()), ("arm", String::new())];
    let mut flex = default_flex_lmtc();
    let mut flex_set = false;
    for (name, v) in values {
        let (section, key) = match name.split_once('.') {
            Some((s, k)) => (s, k),
            None => ("arm", name.as_str()),
        };
        if let Some(i) = key.strip_prefix("flex_lmtc[") {
            flex[i[..1].parse::<usize>().unwrap()] = *v;
            flex_set = true;
            continue;
        }
        let text = &mut sections.iter_mut().find(|(s, _)| *s == section).unwrap().1;
        *text += &format!("{key} = {v:?}\n");
    }
    if flex_set {
        sections[2].1 += &format!("flex_lmtc = [{:?}, {:?}, {:?}]\n", flex[0], flex[1], flex[2]);
    }
    sections.iter().map(|(s, body)| format!("[{s}]\n{body}")).collect()
}

/// Run `hill arm --model model --format json` with a parameter file setting `values`.
fn arm_summary(dir: &Path, model: &str, values: &[(String, f64)]) -> Value {
    let file = write(dir, "run.toml", &params_file(values));
    let v = json(&ok(&["arm", "--model", model, "--format", "json", "--params", &file]));
    v["runs"][0].clone()
}

/// Check that every run of the sweep JSON `v` has `expected[i]` as parameters and the
/// summary that `hill arm` gives for them (plus `base`, the --params file's values).
fn check_against_arm(
    dir: &Path,
    text: &str,
    model: &str,
    base: &[(String, f64)],
    expected: &[Vec<(String, f64)>],
) {
    let v = json(text);
    assert_eq!(v["model"], model);
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), expected.len());
    // One line per run object (containers of scalars are written on one line).
    let lines: Vec<&str> =
        text.lines().filter(|l| l.trim_start().starts_with('{')).skip(1).collect();
    assert_eq!(lines.len(), runs.len());
    for ((run, values), line) in runs.iter().zip(expected).zip(lines) {
        let mut want: Vec<&str> = values.iter().map(|(n, _)| n.as_str()).collect();
        want.extend(SUMMARY_KEYS);
        want.push("error");
        assert_eq!(run.as_object().unwrap().len(), want.len(), "{run}");
        let at: Vec<usize> =
            want.iter().map(|k| line.find(&format!("\"{k}\":")).unwrap()).collect();
        assert!(at.is_sorted(), "columns in grid order, then the summary: {line}");
        for (name, x) in values {
            assert_eq!(run[name].as_f64().unwrap(), *x, "{name}");
        }
        assert_eq!(run["error"], Value::Null, "{run}");
        let all: Vec<(String, f64)> = base.iter().chain(values).cloned().collect();
        let arm = arm_summary(dir, model, &all);
        for key in SUMMARY_KEYS {
            assert_eq!(run[key], arm[key], "{key} of {values:?}");
        }
    }
}

fn named(pairs: &[(&str, f64)]) -> Vec<(String, f64)> {
    pairs.iter().map(|(n, x)| ((*n).to_owned(), *x)).collect()
}

/// Parse a CSV output into its header and rows of fields (no quoted fields).
fn csv_rows(text: &str) -> (String, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_owned();
    let rows = lines.map(|l| l.split(',').map(String::from).collect()).collect();
    (header, rows)
}

#[test]
fn sweep_help_lists_its_options() {
    assert!(ok(&["--help"]).contains("sweep"));
    let help = ok(&["sweep", "--help"]);
    for opt in [
        "--grid",
        "--model",
        "--threads",
        "--format",
        "--output",
        "--params",
        "--rtol",
        "--atol",
        "cartesian product",
    ] {
        assert!(help.contains(opt), "{opt}");
    }
    assert!(ok(&["eval", "--help"]).contains("--threads"));
}

#[test]
fn sweep_toml_grid_is_the_cartesian_product_and_each_run_equals_hill_arm() {
    let dir = temp_dir("sweep-toml");
    let grid = write(
        &dir,
        "grid.toml",
        "# axes in file order, the last varying fastest\n\
         I = [0.04, 0.05]\n\
         q_flex = [0.5, 0.66, 0.8]\n\
         \"extensor.F_max\" = 1400\n\
         [flexor]\n\
         F_max = [1300, 1420]\n",
    );
    let mut expected = Vec::new();
    for i in [0.04, 0.05] {
        for q in [0.5, 0.66, 0.8] {
            for f in [1300.0, 1420.0] {
                expected.push(named(&[
                    ("I", i),
                    ("q_flex", q),
                    ("extensor.F_max", 1400.0),
                    ("flexor.F_max", f),
                ]));
            }
        }
    }
    for model in ["haeufle2014", "previous"] {
        let text = ok(&["sweep", "--grid", &grid, "--model", model, "--format", "json"]);
        check_against_arm(&dir, &text, model, &[], &expected);
        let v = json(&text);

        // The CSV carries the same rows.
        let (header, rows) = csv_rows(&ok(&["sweep", "--grid", &grid, "--model", model]));
        assert_eq!(header, format!("I,q_flex,extensor.F_max,flexor.F_max,{SWEEP_COLUMNS}"));
        for (row, run) in rows.iter().zip(v["runs"].as_array().unwrap()) {
            assert_eq!(row.len(), 17);
            for (i, key) in ["I", "q_flex", "extensor.F_max", "flexor.F_max"]
                .into_iter()
                .chain(SUMMARY_KEYS)
                .enumerate()
            {
                match &run[key] {
                    Value::String(s) => assert_eq!(&row[i], s),
                    Value::Null => assert_eq!(row[i], "", "{key}: never reached is empty"),
                    Value::Array(names) => {
                        let names: Vec<&str> = names.iter().map(|n| n.as_str().unwrap()).collect();
                        assert_eq!(row[i], names.join("|"), "{key}: flag names");
                    }
                    x => assert_eq!(row[i].parse::<f64>().unwrap(), x.as_f64().unwrap()),
                }
            }
            assert_eq!(row[16], "", "no error");
        }
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn sweep_csv_grid_keeps_row_order_and_the_base_parameter_file() {
    let dir = temp_dir("sweep-csv");
    let base = write(&dir, "base.toml", "[arm]\nt_end = 0.6\n");
    let grid = write(
        &dir,
        "grid.csv",
        "# runs in file order\n\
         flex_lmtc[0], q_flex, extensor.l_SEE0\n\
         0.29,0.8,0.185\n\
         \n\
         0.286,0.5,0.19\n\
         # a comment between rows\n\
         0.283,0.66,0.187\n",
    );
    let expected: Vec<_> = [(0.29, 0.8, 0.185), (0.286, 0.5, 0.19), (0.283, 0.66, 0.187)]
        .iter()
        .map(|&(c, q, l)| named(&[("flex_lmtc[0]", c), ("q_flex", q), ("extensor.l_SEE0", l)]))
        .collect();
    let text = ok(&["sweep", "--grid", &grid, "--params", &base, "--format", "json"]);
    check_against_arm(&dir, &text, "haeufle2014", &named(&[("t_end", 0.6)]), &expected);
    let v = json(&text);
    let t_end_differs = json(&ok(&["sweep", "--grid", &grid, "--format", "json"]));
    assert_ne!(
        t_end_differs["runs"][0]["rhs_evals"], v["runs"][0]["rhs_evals"],
        "--params sets the base scenario"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn sweep_output_is_identical_on_one_and_two_threads() {
    let dir = temp_dir("sweep-threads");
    // 150 runs: several chunks of the progress loop on either thread count.
    let q: Vec<String> = (0..10).map(|i| format!("{}", 0.3 + 0.07 * i as f64)).collect();
    let inertia: Vec<String> = (0..15).map(|i| format!("{}", 0.03 + 0.002 * i as f64)).collect();
    let grid = write(
        &dir,
        "grid.toml",
        &format!("q_flex = [{}]\nI = [{}]\n", q.join(", "), inertia.join(", ")),
    );
    for format in ["csv", "json"] {
        let run = |threads: &str| {
            ok(&["sweep", "--grid", &grid, "--format", format, "--threads", threads])
        };
        let one = run("1");
        assert_eq!(one, run("2"), "{format}");
        if format == "csv" {
            assert_eq!(one.lines().count(), 151);
        }
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn sweep_invalid_value_fails_only_its_run() {
    let dir = temp_dir("sweep-invalid");
    let grid = write(&dir, "grid.csv", "q_ext,q_flex\n0.1,0.66\n3,0.66\n0.2,0.7\n");
    let out = dir.join("out.csv");
    let printed = ok(&["sweep", "--grid", &grid, "-o", out.to_str().unwrap()]);
    assert!(printed.is_empty());
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 4);
    assert_eq!(
        lines[2],
        "3,0.66,haeufle2014,,,,,,,,,,,,\"invalid parameter q_ext = 3: must be in [0.001, 1]\""
    );
    for l in [lines[1], lines[3]] {
        let f: Vec<&str> = l.split(',').collect();
        assert_eq!(f.len(), 15, "{l}");
        assert!(f[4].parse::<f64>().unwrap() > 0.0, "omega_max_deg_s: {l}");
        assert_eq!(f[14], "", "{l}");
    }

    let v = json(&ok(&["sweep", "--grid", &grid, "--format", "json"]));
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 3);
    assert!(runs[1]["error"].as_str().unwrap().contains("q_ext = 3: must be in"));
    for key in SUMMARY_KEYS.iter().skip(1) {
        assert_eq!(runs[1][key], Value::Null, "{key}");
    }
    assert_eq!(runs[1]["q_ext"].as_f64(), Some(3.0));
    assert!(runs[0]["error"].is_null() && runs[2]["error"].is_null());
    assert!(runs[2]["omega_max_deg_s"].as_f64().unwrap() > 0.0);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn sweep_bad_grids_exit_2_with_a_message() {
    let dir = temp_dir("sweep-bad");
    let cases: [(&str, &str, &str); 12] = [
        (
            "typo.toml",
            "q_flx = [0.5]\n",
            "typo.toml: line 1: unknown parameter `q_flx`; did you mean `q_flex`?",
        ),
        (
            "muscle.toml",
            "I = [0.05]\n[flexor]\nF_mx = [1300]\n",
            "muscle.toml: line 3: unknown parameter `flexor.F_mx`; did you mean `flexor.F_max`?",
        ),
        (
            "typo.csv",
            "q_flex,extensor.l_SE0\n0.5,0.1\n",
            "typo.csv: line 1: unknown parameter `extensor.l_SE0`; did you mean `extensor.l_SEE0`?",
        ),
        (
            "ragged.csv",
            "# grid\nq_flex,I\n0.5,0.05\n\n0.6\n",
            "ragged.csv: line 5: expected 2 fields as in the header (line 2), found 1",
        ),
        (
            "text.csv",
            "q_flex,I\n0.5,0.05\n0.6,heavy\n",
            "text.csv: line 3: `I` = `heavy` is not a number",
        ),
        (
            "text.toml",
            "I = [0.05]\nq_flex = [0.5, \"high\"]\n",
            "text.toml: line 2: `q_flex`: value 2 must be a number, not a string",
        ),
        (
            "empty-axis.toml",
            "I = [0.05]\nq_flex = []\n",
            "empty-axis.toml: line 2: empty sweep: `q_flex` has no values",
        ),
        (
            "no-rows.csv",
            "q_flex,I\n# nothing yet\n",
            "no-rows.csv: line 1: empty sweep: no rows of values after the header",
        ),
        ("nothing.toml", "# no axes\n", "nothing.toml: empty sweep: no parameters"),
        (
            "twice.toml",
            "\"flexor.F_max\" = 1\n[flexor]\nF_max = [2]\n",
            "twice.toml: line 3: parameter `flexor.F_max` appears twice (first on line 1)",
        ),
        ("syntax.toml", "I = [0.05\n", "syntax.toml: line 1: invalid TOML"),
        ("grid.json", "{}", "--grid "),
    ];
    for (name, text, message) in cases {
        let file = write(&dir, name, text);
        let e = fails(&["sweep", "--grid", &file], None, 2);
        let e = e.replace(&format!("{}/", dir.display()), "");
        assert!(e.starts_with(&format!("error: {message}")), "{name}: {e}");
    }
    let e = fails(&["sweep", "--grid", "grid.json"], None, 2);
    assert!(e.contains(".toml") && e.contains(".csv"), "{e}");
    let missing = dir.join("missing.csv");
    let e = fails(&["sweep", "--grid", missing.to_str().unwrap()], None, 2);
    assert!(e.contains("cannot read") && e.contains("missing.csv"), "{e}");
    let ok_grid = write(&dir, "ok.toml", "I = 0.05\n");
    let o = hill_with(&["sweep", "--grid", &ok_grid, "--threads", "0"], None);
    assert_eq!(o.code, 2, "{}", o.stderr);
    let bad_base = write(&dir, "base.toml", "[arm]\nq_flex = 7\n");
    let e = fails(&["sweep", "--grid", &ok_grid, "--params", &bad_base], None, 2);
    assert!(e.contains("q_flex = 7"), "{e}");
    std::fs::remove_dir_all(dir).unwrap();
}

// ---------------------------------------------------------------- eval --threads

#[test]
fn eval_on_two_threads_matches_one_thread_on_every_golden_row() {
    let rows = golden("mtc_reference.csv");
    assert!(rows.len() >= 2000, "enough rows to split across threads");
    let mut input = String::from("# the golden states\nmuscle,l_CE,l_MTC,dot_l_MTC,q\n");
    for r in &rows {
        input += &format!("{},{}\n", muscle_name(&r[0]), r[1..5].join(","));
    }
    for model in ["haeufle2014", "previous"] {
        for format in ["csv", "json"] {
            let run = |threads: &str| {
                ok_with(
                    &["eval", "--model", model, "--format", format, "--threads", threads],
                    Some(&input),
                )
            };
            let one = run("1");
            assert_eq!(one, run("2"), "{model} {format}");
            assert_eq!(one, run("3"), "{model} {format}");
        }
    }
    // A state the model rejects, late in the file (on the second thread's half), keeps its line.
    let mut lines: Vec<&str> = input.lines().collect();
    let bad_line = 1800;
    lines[bad_line - 1] = "flexor,0.3,0.264,0,0.5";
    let bad = lines.join("\n");
    let e1 = fails(&["eval", "--threads", "1"], Some(&bad), 2);
    let e2 = fails(&["eval", "--threads", "2"], Some(&bad), 2);
    assert_eq!(e1, e2);
    assert!(e2.starts_with(&format!("error: line {bad_line}: invalid input l_CE = 0.3")), "{e2}");
}

#[test]
fn sweep_with_invalid_tolerances_exits_2_before_running() {
    let dir = temp_dir("sweep-tol");
    let grid = write(&dir, "grid.toml", "q_flex = [0.5, 0.6]\n");
    let e = fails(&["sweep", "--grid", &grid, "--rtol", "-1"], None, 2);
    assert!(e.contains("invalid parameter rtol = -1: must be finite and >= 0"), "{e}");
    std::fs::remove_dir_all(dir).unwrap();
}

// ---------------------------------------------------------------- eval --jacobian

#[test]
fn eval_jacobian_columns_match_central_differences_of_eval() {
    // Rows: a state x, then x ± h e_j for each input j (h relative to the input's scale).
    let x = [0.088, 0.27, -0.15, 0.6];
    let scale = [0.092, 0.172, 0.2, 1.0];
    let mut input = String::from("l_CE,l_MTC,dot_l_MTC,q\n");
    let row = |v: [f64; 4]| format!("{},{},{},{}\n", v[0], v[1], v[2], v[3]);
    input += &row(x);
    for j in 0..4 {
        for sign in [1.0, -1.0] {
            let mut v = x;
            v[j] += sign * 1e-6 * scale[j];
            input += &row(v);
        }
    }
    let out = ok_with(&["eval", "--jacobian"], Some(&input));
    let lines: Vec<Vec<&str>> = out.lines().map(|l| l.split(',').collect()).collect();
    let header = &lines[0];
    assert_eq!(header.len(), 4 + 9 + 17);
    assert_eq!(header[13], "d_dot_l_CE/d_l_CE");
    assert_eq!(header[29], "kinks");
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let value = |r: usize, name: &str| lines[r][col(name)].parse::<f64>().unwrap();
    for out_name in ["dot_l_CE", "F_MTC", "F_SEE", "F_CE"] {
        for (j, in_name) in ["l_CE", "l_MTC", "dot_l_MTC", "q"].into_iter().enumerate() {
            let h = 1e-6 * scale[j];
            let fd = (value(2 + 2 * j, out_name) - value(3 + 2 * j, out_name)) / (2.0 * h);
            let d = value(1, &format!("d_{out_name}/d_{in_name}"));
            assert!(close(d, fd, 1e-5, 1e-6), "d_{out_name}/d_{in_name}: {d} vs {fd}");
        }
    }
    assert_eq!(lines[1][29], "", "no kink at this state");
    // JSON carries the same fields; at rest the branch switch is named.
    let rest = "l_CE,l_MTC,dot_l_MTC,q\n0.0840122266,0.264,0,0.5\n";
    let v = json(&ok_with(&["eval", "--jacobian", "--format", "json"], Some(rest)));
    let r = &v["rows"][0];
    assert_eq!(r["kinks"], "branch_switch");
    assert!(r["d_F_MTC/d_l_MTC"].as_f64().unwrap() > 0.0);
    // Without the flag the columns are absent.
    assert!(!ok_with(&["eval"], Some(rest)).contains("d_F_MTC"));
}

// ---------------------------------------------------------------- arm --geometry sites

#[test]
fn arm_runs_the_site_geometry_from_flags_and_from_a_parameter_file() {
    // docs/reference/site-elbow.md#forearm-and-muscles: with the default a_e the arm settles near
    // its static equilibrium at ~135°.
    let v = json(&ok(&["arm", "--format", "json", "--geometry", "sites"]));
    for run in v["runs"].as_array().unwrap() {
        let end = run["phi_end_deg"].as_f64().unwrap();
        assert!((end - 135.0).abs() < 5.0, "phi_end {end}");
    }
    let dir = std::env::temp_dir().join(format!("hill-cli-sites-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("sites.toml");
    std::fs::write(&file, "[arm]\ngeometry = \"sites\"\na_e = 0.2655\n").unwrap();
    let from_file = json(&ok(&["arm", "--format", "json", "--params", file.to_str().unwrap()]));
    assert_eq!(from_file["runs"], v["runs"]);
    // The polynomial arm is a different geometry: different numbers.
    let poly = json(&ok(&["arm", "--format", "json"]));
    assert_ne!(poly["runs"], v["runs"]);
    // A bad a_e is bad input: exit 2 with the quantity named.
    let err = fails(&["arm", "--geometry", "sites", "--a-e", "0.01"], None, 2);
    assert!(err.contains("a_e = 0.01"), "{err}");
    std::fs::write(&file, "[arm]\ngeometry = \"spline\"\n").unwrap();
    let err = fails(&["arm", "--params", file.to_str().unwrap()], None, 2);
    assert!(err.contains("geometry"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
