//! The `serde` feature: the data types serialize with the names of the parameter file,
//! docs/reference/arm-scenario.md#arm-field-names and the CLI, flags and models as names, and read
//! back exactly.

use hill_core::arm::Summary;
use hill_core::{
    ActivationModel, ArmScenario, Branch, Flags, ModelVariant, MtcInput, MuscleParams,
};
use serde_json::{Value, json};

#[test]
fn muscle_parameters_use_the_code_names_in_order() {
    let v = serde_json::to_value(MuscleParams::flexor_2014()).unwrap();
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    // serde_json's map is sorted; the names are those of docs/reference/model.md#muscle-parameters,
    // every one once.
    let mut names = MuscleParams::NAMES.to_vec();
    names.sort_unstable();
    assert_eq!(keys, names);
    // docs/reference/model.md#muscle-parameters: the flexor.
    assert_eq!(v["F_max"], 1420.0);
    assert_eq!(v["l_CEopt"], 0.092);
    assert_eq!(v["l_SEE0"], 0.172);
    let text = serde_json::to_string(&MuscleParams::flexor_2014()).unwrap();
    assert!(text.starts_with("{\"F_max\":1420.0,\"l_CEopt\":0.092,"), "{text}");
}

#[test]
fn a_scenario_reads_back_exactly() {
    let mut s = ArmScenario::default();
    s.arm.activation = ActivationModel::FirstOrder;
    s.arm.geometry = hill_core::arm::Geometry::Sites;
    s.arm.flex_lmtc = [0.3, -0.1 / 3.0, 1e-300];
    s.extensor.f_max = 1234.5678901234567;
    let text = serde_json::to_string(&s).unwrap();
    let back: ArmScenario = serde_json::from_str(&text).unwrap();
    assert_eq!(back, s);
    let v: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["arm"]["activation"], "first-order");
    assert_eq!(v["arm"]["geometry"], "sites");
    assert_eq!(v["arm"]["I"], 0.05, "I = 0.05 kg m² (docs/reference/arm-scenario.md)");
    assert_eq!(v["arm"]["hatze_k"], 2.9);
    assert_eq!(v["arm"]["flex_lmtc"][1].as_f64().unwrap(), -0.1 / 3.0);
}

#[test]
fn unknown_missing_and_misspelt_names_are_errors() {
    let mut v = serde_json::to_value(MuscleParams::extensor_2014()).unwrap();
    v.as_object_mut().unwrap().insert("F_mx".into(), json!(1.0));
    let e = serde_json::from_value::<MuscleParams>(v.clone()).unwrap_err().to_string();
    assert!(e.contains("unknown field `F_mx`"), "{e}");
    v.as_object_mut().unwrap().remove("F_mx");
    v.as_object_mut().unwrap().remove("q_0");
    let e = serde_json::from_value::<MuscleParams>(v).unwrap_err().to_string();
    assert!(e.contains("missing field `q_0`"), "{e}");
    let mut s = serde_json::to_value(ArmScenario::default()).unwrap();
    s["arm"]["activation"] = json!("second-order");
    let e = serde_json::from_value::<ArmScenario>(s).unwrap_err().to_string();
    assert!(e.contains("second-order"), "{e}");
    let e = serde_json::from_str::<Flags>("[\"c2_near_zero\", \"slack\"]").unwrap_err();
    assert!(e.to_string().contains("slack"), "{e}");
}

#[test]
fn flags_models_and_branches_are_names() {
    let f = Flags::C2_NEAR_ZERO | Flags::CONCENTRIC_DISCRIMINANT_CLAMPED;
    let text = serde_json::to_string(&f).unwrap();
    assert_eq!(text, "[\"concentric_discriminant_clamped\",\"c2_near_zero\"]");
    assert_eq!(serde_json::from_str::<Flags>(&text).unwrap(), f);
    assert_eq!(serde_json::to_string(&Flags::NONE).unwrap(), "[]");
    assert_eq!(serde_json::to_string(&ModelVariant::Haeufle2014).unwrap(), "\"haeufle2014\"");
    assert_eq!(
        serde_json::from_str::<ModelVariant>("\"previous\"").unwrap(),
        ModelVariant::Previous
    );
    assert_eq!(serde_json::to_string(&Branch::Eccentric).unwrap(), "\"eccentric\"");
}

#[test]
fn mtc_values_use_the_cli_column_names() {
    // docs/reference/model.md#reference-checks: the flexor at l_MTC = 0.264 m, q = 0.5 in its
    // static equilibrium.
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let input = MtcInput { l_ce: 0.0840122266, l_mtc: 0.264, dot_l_mtc: 0.0, q: 0.5 };
    let out = m.evaluate(ModelVariant::Haeufle2014, &input).unwrap();
    let v = serde_json::to_value(out).unwrap();
    assert!((v["F_MTC"].as_f64().unwrap() - 699.66).abs() < 0.01, "{v}");
    assert_eq!(v["flags"], json!([]));
    assert!(v["branch"].is_string());
    let i = serde_json::to_value(input).unwrap();
    assert_eq!(i, json!({"l_CE": 0.0840122266, "l_MTC": 0.264, "dot_l_MTC": 0.0, "q": 0.5}));
}

#[test]
fn a_summary_reads_back_and_a_missed_target_is_null() {
    let model = ArmScenario::default().model(ModelVariant::Previous).unwrap();
    let mut s: Summary = model
        .simulate(Default::default(), hill_core::arm::SampleTimes::Steps, &mut |_| {})
        .unwrap();
    let text = serde_json::to_string(&s).unwrap();
    assert_eq!(serde_json::from_str::<Summary>(&text).unwrap(), s);
    s.t_reach_s = None;
    let v = serde_json::to_value(s).unwrap();
    assert!(v["t_reach_s"].is_null());
    assert_eq!(v["model"], "previous");
    for key in Summary::KEYS {
        assert!(v.get(key).is_some(), "{key} missing from {v}");
    }
}
