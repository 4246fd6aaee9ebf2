//! Files and formats of the `hill` binary: RFC 4180 CSV in and out (quoting, CRLF, byte order
//! mark, comments), outputs that read back, JSON with every field, numbers in shortest round-trip
//! form, plot file names, `hill sweep --model both` and negative option values.
//! Expected values come from docs/reference/model.md, the paper's figures, or invariants (an output
//! read back gives the same output).

mod common;

use std::path::PathBuf;

use common::write;
use serde_json::Value;

fn ok(args: &[&str], stdin: Option<&str>) -> String {
    common::ok_with(args, stdin)
}

/// Run `hill args`, expect a usage or input error (exit 2), return stderr.
fn fails(args: &[&str], stdin: Option<&str>) -> String {
    common::fails(args, stdin, 2)
}

fn temp_dir(test: &str) -> PathBuf {
    common::temp_dir("formats", test)
}

/// docs/reference/model.md#reference-checks: the flexor at l_MTC = 0.264 m, q = 0.5 in its static
/// equilibrium, F_MTC = 699.66 N.
const ISOMETRIC: &str = "0.0840122266,0.264,0,0.5";

#[test]
fn eval_reads_rfc_4180_quoting_crlf_a_bom_and_comments() {
    let input = "\u{feff}# measured\r\n\"l_CE\",\"l_MTC\",dot_l_MTC,\"q\",muscle\r\n\r\n\
                 \"0.0840122266\",0.264,\"0\",0.5,\"flexor\"\r\n# done\r\n";
    let out = ok(&["eval"], Some(input));
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 2, "{out}");
    assert!(lines[0].starts_with("l_CE,l_MTC,dot_l_MTC,q,muscle,F_MTC,"), "{out}");
    let row: Vec<&str> = lines[1].split(',').collect();
    let f_mtc: f64 = row[5].parse().unwrap();
    assert!((f_mtc - 699.66).abs() < 0.01, "{f_mtc}");
    // A line number after CRLF lines, comments and a blank line is the file's.
    let bad = "# c\r\nl_CE,l_MTC,dot_l_MTC,q\r\n\r\n0.09,0.28,0,0.5\r\n0.09,\"x\",0,0.5\r\n";
    let e = fails(&["eval"], Some(bad));
    assert!(e.starts_with("error: line 5: `l_MTC` = `x` is not a number"), "{e}");
}

#[test]
fn eval_output_reads_back_unchanged() {
    let input = format!(
        "muscle,l_CE,l_MTC,dot_l_MTC,q\nflexor,{ISOMETRIC}\nextensor,0.09,0.28,-0.3,1\n\
         flexor,0.09,0.2,0.1,0.5\n"
    );
    let once = ok(&["eval"], Some(&input));
    let twice = ok(&["eval"], Some(&once));
    assert_eq!(once, twice);
    // A slack-tendon state has a negative CE force; every row has 14 cells.
    assert!(once.lines().all(|l| l.split(',').count() == 14), "{once}");
}

#[test]
fn eval_json_rows_have_names_for_flags_and_branch() {
    let input = format!("l_CE,l_MTC,dot_l_MTC,q\n{ISOMETRIC}\n");
    let v: Value = serde_json::from_str(&ok(&["eval", "--format", "json"], Some(&input))).unwrap();
    let row = &v["rows"][0];
    assert_eq!(row["line"], 2);
    assert_eq!(row["muscle"], "flexor");
    assert_eq!(row["flags"], serde_json::json!([]));
    let branch = row["branch"].as_str().unwrap();
    assert!(["concentric", "eccentric"].contains(&branch), "{branch}");
    assert_eq!(row["l_CE"], 0.0840122266);
}

#[test]
fn arm_json_carries_every_field_of_the_csv() {
    let csv = ok(&["arm", "--format", "csv"], None);
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let v: Value = serde_json::from_str(&ok(&["arm", "--format", "json"], None)).unwrap();
    for run in v["runs"].as_array().unwrap() {
        for column in &header {
            assert!(run.get(*column).is_some(), "{column} missing from {run}");
        }
    }
    // Paper, section 3: t_reach 0.29 s / 0.5 s, ω_max 868 °/s / 572 °/s.
    assert_eq!(v["runs"][0]["paper_t_reach_s"], 0.29);
    assert_eq!(v["runs"][0]["paper_omega_max_deg_s"], 868.0);
    assert_eq!(v["runs"][1]["paper_t_reach_s"], 0.5);
    assert_eq!(v["runs"][1]["paper_omega_max_deg_s"], 572.0);
}

#[test]
fn series_times_on_a_dt_grid_are_k_dt_in_the_steps_digits() {
    let out =
        ok(&["arm", "--model", "previous", "--format", "csv", "--series", "--dt", "0.1"], None);
    let t: Vec<&str> = out.lines().skip(1).map(|l| l.split(',').nth(1).unwrap()).collect();
    assert_eq!(t, ["0", "0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7", "0.8", "0.9", "1"]);
    let v: Value = serde_json::from_str(&ok(
        &["arm", "--model", "previous", "--format", "json", "--series", "--dt", "0.1"],
        None,
    ))
    .unwrap();
    assert_eq!(v["runs"][0]["series"]["t"][3], serde_json::json!(0.3));
}

#[test]
fn numbers_in_messages_are_short_and_scientific_when_tiny_or_huge() {
    let e =
        fails(&["eval"], Some("l_CE,l_MTC,dot_l_MTC,q\n0.09,0.28,0,0.000000052715822444918015\n"));
    assert!(e.contains("q = 5.2715822444918015e-8: must be in [0.001, 1]"), "{e}");
    let e = fails(&["eval"], Some("l_CE,l_MTC,dot_l_MTC,q\n1e300,0.28,0,0.5\n"));
    assert!(e.contains("l_CE = 1e300"), "{e}");
    assert!(e.len() < 200, "{e}");
    let e = fails(&["arm", "--dt", "1e-300"], None);
    assert!(e.starts_with("error: --dt 1e-300: "), "{e}");
    let e = fails(&["equilibrium", "--l-mtc", "0.00000001", "--q", "0.5"], None);
    assert!(!e.contains("0.0000000"), "{e}");
}

#[test]
fn plot_files_must_be_svg() {
    let dir = temp_dir("plot");
    let png = dir.join("arm.png");
    let e = fails(&["arm", "--plot", png.to_str().unwrap()], None);
    assert!(e.contains("arm.png") && e.contains(".svg"), "{e}");
    assert!(!png.exists(), "nothing written");
    let e = fails(&["curves", "--plot", dir.join("curves.pdf").to_str().unwrap()], None);
    assert!(e.contains(".svg"), "{e}");
    let svg = dir.join("ARM.SVG");
    ok(&["arm", "--model", "previous", "--plot", svg.to_str().unwrap()], None);
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn negative_option_values_work_with_a_space_and_an_equals_sign() {
    for args in [["--rtol", "-1"], ["--rtol=-1", ""]] {
        let args: Vec<&str> = ["arm"].into_iter().chain(args).filter(|a| !a.is_empty()).collect();
        let e = fails(&args, None);
        assert!(
            e.starts_with("error: invalid parameter rtol = -1: must be finite and >= 0"),
            "{e}"
        );
    }
    let e = fails(&["curves", "--curve", "fl", "--q=-0.5"], None);
    assert!(e.contains("q = -0.5"), "{e}");
    let e = fails(&["equilibrium", "--l-mtc", "-0.2", "--q", "0.5"], None);
    assert!(e.contains("l_MTC = -0.2"), "{e}");
}

#[test]
fn sweep_model_both_has_a_model_column_like_arm() {
    let dir = temp_dir("both");
    let grid = write(&dir, "grid.toml", "t_end = 0.3\nq_flex = [0.5, 0.7]\n");
    let out = ok(&["sweep", "--grid", &grid, "--model", "both", "--threads", "1"], None);
    let rows: Vec<Vec<&str>> = out.lines().skip(1).map(|l| l.split(',').collect()).collect();
    let runs: Vec<(&str, &str, &str)> = rows.iter().map(|r| (r[0], r[1], r[2])).collect();
    assert_eq!(
        runs,
        [
            ("0.3", "0.5", "haeufle2014"),
            ("0.3", "0.5", "previous"),
            ("0.3", "0.7", "haeufle2014"),
            ("0.3", "0.7", "previous")
        ]
    );
    // Each row equals the single-model sweep of its model.
    for model in ["haeufle2014", "previous"] {
        let one = ok(&["sweep", "--grid", &grid, "--model", model, "--threads", "1"], None);
        let mine: Vec<&str> = out.lines().skip(1).filter(|l| l.contains(model)).collect();
        assert_eq!(mine, one.lines().skip(1).collect::<Vec<_>>());
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn sweep_csv_output_with_quoted_errors_reads_back_as_the_same_sweep() {
    let dir = temp_dir("readback");
    // q_ext = 3 is invalid (q ≤ 1): its row has an error message with commas, quoted.
    let grid = write(&dir, "grid.csv", "t_end,q_ext\n0.2,0.1\n0.2,3\n");
    let first = ok(&["sweep", "--grid", &grid, "--model", "both", "--threads", "1"], None);
    assert!(first.contains("\"invalid"), "a quoted error message: {first}");
    let again = write(&dir, "again.csv", &first);
    let second = ok(&["sweep", "--grid", &again, "--threads", "2"], None);
    assert_eq!(first, second, "the model column sets each row's model");
    // As JSON, the rows are the same runs, streamed into one document.
    let v: Value = serde_json::from_str(&ok(
        &["sweep", "--grid", &again, "--format", "json", "--threads", "1"],
        None,
    ))
    .unwrap();
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 4);
    assert_eq!(runs[1]["model"], "previous");
    assert!(runs[2]["error"].as_str().unwrap().contains("q_ext"), "{}", runs[2]);
    assert!(runs[2]["t_reach_s"].is_null());
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn sweep_grid_csv_errors_keep_lines_and_columns() {
    let dir = temp_dir("grid-errors");
    let g = write(&dir, "g.csv", "\u{feff}q_flex,model\r\n0.5,haeufle2014\r\n0.5,fast\r\n");
    let e = fails(&["sweep", "--grid", &g], None);
    assert!(e.contains("line 3: `model` = `fast` must be haeufle2014 or previous"), "{e}");
    let g = write(&dir, "h.csv", "q_flex,\"I\"\n0.5,\"0,05\"\n");
    let e = fails(&["sweep", "--grid", &g], None);
    assert!(e.contains("line 2: `I` = `0,05` is not a number"), "{e}");
    std::fs::remove_dir_all(dir).unwrap();
}
