//! Parameter files: round trip, partial files, every error kind.

use hill_core::{ActivationModel, ArmScenario, MuscleParams};
use hill_io::{
    ARM_KEYS, MUSCLE_KEYS, ParamsFileError as E, load_params, parse_params, render_params,
};

fn base() -> ArmScenario {
    ArmScenario::default()
}

fn parse(text: &str) -> Result<ArmScenario, E> {
    parse_params(text, &base())
}

/// A scenario with awkward values in every section (non-terminating binary fractions,
/// tiny and huge magnitudes, integral values, the Hatze activation).
fn modified() -> ArmScenario {
    let mut s = base();
    s.flexor.f_max = 1234.0;
    s.flexor.l_ce_opt = 0.1 + 0.2 - 0.2;
    s.flexor.q_0 = 1.0e-7;
    s.extensor.delta_f_see0 = 1.0 / 3.0;
    s.extensor.r_se = 0.0;
    s.arm.inertia = 0.0523;
    s.arm.t_end = 2.0;
    s.arm.flex_lmtc = [0.3, -0.0141, 1e-9];
    s.arm.ext_lmtc = [0.22, 0.025, -0.0];
    s.arm.activation = ActivationModel::Hatze;
    s.arm.hatze.eta = 52_700.000_000_1;
    s
}

#[test]
fn defaults_round_trip_exactly() {
    let d = base();
    assert_eq!(parse_params(&render_params(&d), &modified()).unwrap(), d);
}

#[test]
fn modified_scenario_round_trips_exactly() {
    let m = modified();
    let back = parse(&render_params(&m)).unwrap();
    assert_eq!(back, m);
    assert_eq!(back.flexor.l_ce_opt.to_bits(), m.flexor.l_ce_opt.to_bits());
}

#[test]
fn render_has_every_key_with_a_comment() {
    let text = render_params(&base());
    for section in ["[flexor]", "[extensor]", "[arm]"] {
        assert_eq!(text.matches(section).count(), 1, "{section}");
    }
    for (key, _) in MUSCLE_KEYS {
        let n = text.lines().filter(|l| l.starts_with(&format!("{key} = "))).count();
        assert_eq!(n, 2, "{key}");
    }
    for (key, _) in ARM_KEYS {
        assert!(text.lines().any(|l| l.starts_with(&format!("{key} = "))), "{key}");
    }
    for line in text.lines().filter(|l| l.contains(" = ")) {
        assert!(line.contains(" # "), "no comment: {line}");
    }
    assert!(text.contains("F_max = 1420.0 "), "integral floats keep .0");
}

#[test]
fn empty_file_keeps_the_base() {
    assert_eq!(parse_params("", &modified()).unwrap(), modified());
    assert_eq!(parse("# only a comment\n").unwrap(), base());
}

#[test]
fn partial_file_changes_only_its_keys_and_accepts_integers() {
    let s =
        parse("[flexor]\nF_max = 1500\n[arm]\nphi0_deg = 0x1e\nflex_lmtc = [1, 0, 0.5]\n").unwrap();
    let mut expected = base();
    expected.flexor.f_max = 1500.0;
    expected.arm.phi0_deg = 30.0;
    expected.arm.flex_lmtc = [1.0, 0.0, 0.5];
    assert_eq!(s, expected);
}

#[test]
fn activation_names_parse() {
    for (name, model) in [
        ("none", ActivationModel::None),
        ("first-order", ActivationModel::FirstOrder),
        ("hatze", ActivationModel::Hatze),
        ("umberger", ActivationModel::Umberger),
    ] {
        let s = parse(&format!("[arm]\nactivation = \"{name}\"\n")).unwrap();
        assert_eq!(s.arm.activation, model);
    }
}

#[test]
fn syntax_error_names_its_line() {
    let err = parse("[flexor]\nF_max = 1420\nl_CEopt = = 3\n").unwrap_err();
    assert!(matches!(err, E::Syntax { line: 3, .. }), "{err:?}");
    assert!(err.to_string().starts_with("TOML syntax error at line 3, column "), "{err}");
}

#[test]
fn unknown_key_suggests_the_closest_valid_key() {
    let err = parse("[flexor]\nF_mx = 1500\n").unwrap_err();
    assert_eq!(err.to_string(), "line 2: unknown key `F_mx` in [flexor]; did you mean `F_max`?");
    let err = parse("[arm]\nphi_0_deg = 1\n").unwrap_err();
    assert!(matches!(err, E::UnknownKey { section: "arm", suggestion: Some("phi0_deg"), .. }));
    let err = parse("[arm]\n\"flex_lmtc[0]\" = 1\n").unwrap_err();
    assert!(matches!(err, E::UnknownKey { suggestion: Some("flex_lmtc"), .. }), "{err:?}");
}

#[test]
fn unknown_key_far_from_all_lists_the_valid_keys() {
    let err = parse("\n[extensor]\nxyzzy_plugh = 1\n").unwrap_err();
    let msg = err.to_string();
    assert!(
        msg.starts_with("line 3: unknown key `xyzzy_plugh` in [extensor]; valid keys: F_max, "),
        "{msg}"
    );
    assert!(msg.ends_with("q_0"), "{msg}");
}

#[test]
fn unknown_section_and_stray_key() {
    let err = parse("[flexr]\nF_max = 1\n").unwrap_err();
    assert_eq!(err.to_string(), "line 1: unknown section [flexr]; did you mean [flexor]?");
    let err = parse("F_max = 1\n").unwrap_err();
    assert!(matches!(err, E::KeyOutsideSection { line: 1, .. }), "{err:?}");
    let err = parse("flexor = 3\n").unwrap_err();
    assert!(matches!(err, E::WrongType { expected: "a table", .. }), "{err:?}");
    assert_eq!(err.to_string(), "line 1: `flexor` must be a table, found an integer");
}

#[test]
fn wrong_types_are_named() {
    let err = parse("[flexor]\nF_max = \"big\"\n").unwrap_err();
    assert_eq!(err.to_string(), "line 2: `F_max` in [flexor] must be a number, found a string");
    let err = parse("[arm]\nflex_lmtc = [0.3, 0.1]\n").unwrap_err();
    assert_eq!(
        err.to_string(),
        "line 2: `flex_lmtc` in [arm] must be an array of 3 numbers, found an array of 2 items"
    );
    let err = parse("[arm]\next_lmtc = [0.3, \"a\", 0]\n").unwrap_err();
    assert!(matches!(err, E::WrongType { .. }), "{err:?}");
    let err = parse("[arm]\nactivation = 1\n").unwrap_err();
    assert!(matches!(err, E::WrongType { .. }), "{err:?}");
    let err = parse("[arm]\nactivation = \"fast\"\n").unwrap_err();
    assert!(matches!(err, E::UnknownActivation { line: 2, .. }), "{err:?}");
}

#[test]
fn invalid_values_carry_the_cores_message() {
    let err = parse("[flexor]\n\nF_max = -1\n").unwrap_err();
    let core = MuscleParams { f_max: -1.0, ..MuscleParams::flexor_2014() }.validate().unwrap_err();
    match &err {
        E::Invalid { section, line, error } => {
            assert_eq!((*section, *line, *error), ("flexor", Some(3), core));
        }
        other => panic!("{other:?}"),
    }
    assert!(err.to_string().ends_with(&core.to_string()), "{err}");
    let err = parse("[arm]\nq_flex = 2\n").unwrap_err();
    assert!(matches!(err, E::Invalid { section: "arm", line: Some(2), .. }), "{err:?}");
    assert!(err.to_string().contains("q_flex = 2"), "{err}");
    let err = parse("[arm]\nactivation = \"first-order\"\ntau_act = 0\n").unwrap_err();
    assert!(err.to_string().contains("tau_act"), "{err}");
}

#[test]
fn invalid_base_value_is_reported_without_a_line() {
    let mut bad = base();
    bad.extensor.r_se = 2.0;
    let err = parse_params("", &bad).unwrap_err();
    assert!(matches!(err, E::Invalid { section: "extensor", line: None, .. }), "{err:?}");
}

#[test]
fn load_reads_a_file_and_names_it_in_errors() {
    let dir = std::env::temp_dir().join(format!("hill-io-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = dir.join("good.toml");
    std::fs::write(&good, render_params(&modified())).unwrap();
    assert_eq!(load_params(&good).unwrap(), modified());

    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "[flexor]\nF_mx = 1\n").unwrap();
    let err = load_params(&bad).unwrap_err();
    assert!(matches!(err.cause(), E::UnknownKey { .. }), "{err:?}");
    assert!(err.to_string().starts_with(&format!("{}: line 2: unknown key", bad.display())));

    let missing = dir.join("missing.toml");
    let err = load_params(&missing).unwrap_err();
    assert!(matches!(err, E::Read { .. }), "{err:?}");
    assert!(err.to_string().contains(&missing.display().to_string()), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn exponents_are_written_as_nu_and_the_old_v_keys_still_read() {
    let text = render_params(&base());
    for key in ["nu_CElimb_des", "nu_CElimb_asc", "nu_PEE"] {
        assert!(text.lines().any(|l| l.starts_with(&format!("{key} = "))), "{key}");
    }
    assert!(!text.contains("v_CElimb") && !text.lines().any(|l| l.starts_with("v_PEE")));
    // The exponents of docs/reference/model.md#muscle-parameters are 1.5, 3.0 and 2.5; the
    // deprecated spellings set the same fields.
    let old = parse("[flexor]\nv_CElimb_des = 1.6\nv_CElimb_asc = 3.1\nv_PEE = 2.6\n").unwrap();
    let new = parse("[flexor]\nnu_CElimb_des = 1.6\nnu_CElimb_asc = 3.1\nnu_PEE = 2.6\n").unwrap();
    assert_eq!(old, new);
    assert_eq!((new.flexor.nu_ce_des, new.flexor.nu_ce_asc, new.flexor.nu_pee), (1.6, 3.1, 2.6));
    // An invalid value under the old key is reported with its line and the current name.
    let err = parse("[extensor]\nF_max = 1500\nv_PEE = -1\n").unwrap_err();
    assert_eq!(
        err.to_string(),
        "line 3: [extensor] invalid parameter nu_PEE = -1: must be finite and > 0"
    );
}

#[test]
fn control_characters_of_a_file_are_escaped_in_messages() {
    let err = parse("[flexor]\n\"F\\u0000max\" = 1\n").unwrap_err();
    let msg = err.to_string();
    assert!(msg.starts_with("line 2: unknown key `F\\0max` in [flexor]"), "{msg}");
    assert!(!msg.contains('\0'), "{msg:?}");
    let err = parse("[\"arm\\u001b[31m\"]\nI = 1\n").unwrap_err().to_string();
    assert!(err.starts_with("line 1: unknown section [arm\\u{1b}[31m]"), "{err}");
}
