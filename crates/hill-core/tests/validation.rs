//! Every validation error path, each with its message.

use hill_core::{HillError, ModelVariant, MtcInput, MuscleParams};

fn param_error(name: &str, value: f64) -> String {
    let mut p = MuscleParams::flexor_2014();
    *p.get_mut(name).unwrap() = value;
    let err = p.validate().unwrap_err();
    match err {
        HillError::InvalidParameter { name: n, value: v, .. } => {
            assert_eq!(n, name);
            assert!(v.to_bits() == value.to_bits() || (v.is_nan() && value.is_nan()));
        }
        other => panic!("{name}: unexpected {other:?}"),
    }
    err.to_string()
}

#[test]
fn presets_validate() {
    MuscleParams::flexor_2014().validate().unwrap();
    MuscleParams::extensor_2014().validate().unwrap();
}

#[test]
fn every_parameter_rejects_non_finite_values() {
    for name in MuscleParams::NAMES {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let msg = param_error(name, bad);
            assert!(msg.starts_with(&format!("invalid parameter {name} = {bad}: ")), "{msg}");
        }
    }
}

#[test]
fn physically_impossible_parameters_are_rejected_with_their_range() {
    let cases: &[(&str, f64, &str)] = &[
        ("F_max", 0.0, "must be finite and > 0"),
        ("l_CEopt", -0.1, "must be finite and > 0"),
        ("DeltaW_limb_des", 0.0, "must be finite and > 0"),
        ("DeltaW_limb_asc", -1.0, "must be finite and > 0"),
        ("nu_CElimb_des", 0.0, "must be finite and > 0"),
        ("nu_CElimb_asc", -3.0, "must be finite and > 0"),
        ("A_rel0", 0.0, "must be finite and > 0"),
        ("B_rel0", -2.25, "must be finite and > 0"),
        ("S_eccentric", 0.0, "must be finite and > 0"),
        ("F_eccentric", 1.0, "must be finite and > 1"),
        ("L_PEE0", 0.0, "must be finite and > 0"),
        ("L_PEE0", 1.35, "must be finite and < 1.35"),
        ("nu_PEE", 0.0, "must be finite and > 0"),
        ("F_PEE", -0.5, "must be finite and >= 0"),
        ("l_SEE0", 0.0, "must be finite and > 0"),
        ("DeltaU_SEEnll", 0.0, "must be finite and > 0"),
        ("DeltaU_SEEl", -0.017, "must be finite and > 0"),
        ("DeltaF_SEE0", 0.0, "must be finite and > 0"),
        ("D_SE", 0.0, "must be finite and > 0"),
        ("R_SE", -0.01, "must be in [0, 1]"),
        ("R_SE", 1.5, "must be in [0, 1]"),
        ("q_0", 0.0, "must be in ["),
        ("q_0", 1.5, "must be in ["),
    ];
    for &(name, value, range) in cases {
        let msg = param_error(name, value);
        assert!(msg.starts_with(&format!("invalid parameter {name} = {value}: {range}")), "{msg}");
    }
}

#[test]
fn boundary_values_are_accepted() {
    for (name, value) in
        [("R_SE", 0.0), ("R_SE", 1.0), ("F_PEE", 0.0), ("q_0", 1.0), ("F_eccentric", 1.0001)]
    {
        let mut p = MuscleParams::flexor_2014();
        *p.get_mut(name).unwrap() = value;
        assert!(p.validate().is_ok(), "{name} = {value}");
    }
}

#[test]
fn parameter_names_are_complete_and_unique() {
    let p = MuscleParams::flexor_2014();
    for (i, name) in MuscleParams::NAMES.iter().enumerate() {
        assert!(p.get(name).is_some(), "{name}");
        assert!(!MuscleParams::NAMES[..i].contains(name));
    }
    assert_eq!(p.get("f_max"), None);
    assert_eq!(p.get("F_max"), Some(1420.0));
}

fn input_error(input: MtcInput) -> String {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let err = m.evaluate(ModelVariant::Haeufle2014, &input).unwrap_err();
    assert!(matches!(err, HillError::InvalidInput { .. }), "{err:?}");
    err.to_string()
}

#[test]
fn invalid_inputs_are_rejected_by_name() {
    let ok = MtcInput { l_ce: 0.09, l_mtc: 0.27, dot_l_mtc: 0.0, q: 0.5 };
    let cases = [
        (MtcInput { l_ce: f64::NAN, ..ok }, "invalid input l_CE = NaN: must be finite and > 0"),
        (MtcInput { l_ce: 0.0, ..ok }, "invalid input l_CE = 0: must be finite and > 0"),
        (MtcInput { l_mtc: -0.27, ..ok }, "invalid input l_MTC = -0.27: must be finite and > 0"),
        (
            MtcInput { l_mtc: f64::INFINITY, ..ok },
            "invalid input l_MTC = inf: must be finite and > 0",
        ),
        (MtcInput { dot_l_mtc: f64::NAN, ..ok }, "invalid input dot_l_MTC = NaN: must be finite"),
        (MtcInput { q: 0.0, ..ok }, "invalid input q = 0: must be in [0.001, 1]"),
        (MtcInput { q: 1.0000001, ..ok }, "invalid input q = 1.0000001: must be in [0.001, 1]"),
        (MtcInput { q: f64::NAN, ..ok }, "invalid input q = NaN: must be in [0.001, 1]"),
        (
            MtcInput { l_ce: 0.27, ..ok },
            "invalid input l_CE = 0.27: must be finite and < l_MTC = 0.27",
        ),
        (
            MtcInput { l_ce: 0.3, ..ok },
            "invalid input l_CE = 0.3: must be finite and < l_MTC = 0.27",
        ),
    ];
    for (input, msg) in cases {
        assert_eq!(input_error(input), msg);
    }
}

#[test]
fn q_0_is_configurable() {
    let p = MuscleParams { q_0: 0.01, ..MuscleParams::flexor_2014() };
    let m = p.validate().unwrap();
    let input = MtcInput { l_ce: 0.09, l_mtc: 0.27, dot_l_mtc: 0.0, q: 0.005 };
    let err = m.evaluate(ModelVariant::Previous, &input).unwrap_err();
    assert_eq!(err.to_string(), "invalid input q = 0.005: must be in [0.01, 1]");
    let m0 = MuscleParams { q_0: 0.0001, ..p }.validate().unwrap();
    assert!(m0.evaluate(ModelVariant::Previous, &input).is_ok());
}

#[test]
fn slack_tendon_has_no_equilibrium_and_says_so() {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let err = m.equilibrium_l_ce(0.17, 0.5).unwrap_err();
    let HillError::NoEquilibrium { l_mtc, q, lo, hi, f_lo, f_hi } = err else { panic!("{err:?}") };
    assert_eq!((l_mtc, q, lo, hi), (0.17, 0.5, 0.0, 0.17));
    assert!(f_lo > 0.0 && f_hi > 0.0);
    let msg = err.to_string();
    assert!(msg.starts_with("no static equilibrium for l_MTC = 0.17 m, q = 0.5:"), "{msg}");
    assert!(msg.contains("l_SEE0"), "{msg}");
}

#[test]
fn equilibrium_rejects_invalid_inputs() {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    assert_eq!(
        m.equilibrium_l_ce(f64::NAN, 0.5).unwrap_err().to_string(),
        "invalid input l_MTC = NaN: must be finite and > 0"
    );
    assert_eq!(
        m.equilibrium_l_ce(0.264, 2.0).unwrap_err().to_string(),
        "invalid input q = 2: must be in [0.001, 1]"
    );
}

#[test]
fn try_from_params_validates() {
    let bad = MuscleParams { r_se: 2.0, ..MuscleParams::flexor_2014() };
    assert!(hill_core::Muscle::try_from(bad).is_err());
}

#[test]
fn a_pole_of_the_previous_models_hyperbola_is_an_error_not_infinity() {
    // Found by fuzzing the Python bindings: l̇_CE lands on l_CE,opt B_rel of Eq. 3.
    let m = MuscleParams::extensor_2014().validate().unwrap();
    let input = MtcInput {
        l_ce: 0.6734977348611358,
        l_mtc: 0.7431720067343056,
        dot_l_mtc: 48.870908147191045,
        q: 0.7431720067343056,
    };
    match m.evaluate(ModelVariant::Previous, &input) {
        Err(e @ HillError::NonFiniteOutput { .. }) => {
            assert!(e.to_string().contains("is not finite at l_CE = 0.6734977348611358 m"), "{e}")
        }
        Ok(out) => {
            // Either the pole is hit (error above) or every output is finite.
            for x in [out.f_mtc, out.f_ce, out.f_sde, out.dot_l_ce] {
                assert!(x.is_finite());
            }
        }
        Err(other) => panic!("{other:?}"),
    }
    let absurd = MtcInput { l_ce: 0.09, l_mtc: 4.4e300, dot_l_mtc: 0.0, q: 0.5 };
    let err = m.evaluate(ModelVariant::Haeufle2014, &absurd).unwrap_err();
    assert!(matches!(err, HillError::NonFiniteOutput { .. }), "{err:?}");
}
