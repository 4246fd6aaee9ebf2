//! The corner cases a simulation must report rather than hide:
//! flags reaching the summary, non-physical forces, events at the start, up-front
//! validation of the Hatze constants, pure relative tolerance, summary-only runs.

use hill_core::arm::SampleTimes;
use hill_core::{
    ActivationModel, ArmScenario, Flags, HillError, ModelVariant, MtcInput, MuscleParams, Summary,
    Tolerances,
};

fn summary(s: &ArmScenario, v: ModelVariant, tol: Tolerances) -> Summary {
    s.model(v).unwrap().simulate(tol, SampleTimes::None, &mut |_| {}).unwrap()
}

#[test]
fn a_slack_tendon_with_a_pushing_ce_is_flagged_negative_force_and_see_slack() {
    // The example: l_SEE = 0.11 m < l_SEE,0 = 0.172 m, F_CE ≈ −31 N.
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let input = MtcInput { l_ce: 0.09, l_mtc: 0.2, dot_l_mtc: 0.1, q: 0.5 };
    let out = m.evaluate(ModelVariant::Haeufle2014, &input).unwrap();
    assert!(out.f_ce < -30.0 && out.f_ce > -32.0, "F_CE = {}", out.f_ce);
    assert_eq!(out.f_see, 0.0);
    assert!(out.flags.contains(Flags::NEGATIVE_FORCE | Flags::SEE_SLACK), "{}", out.flags);
    assert_eq!(out.flags.to_string(), "negative_force|see_slack");
    // Seven named flags (bits 1 to 64); bit 128 is left free (Python's INVALID_INPUT).
    assert_eq!(Flags::NAMES.len(), 7);
    assert_eq!(Flags::from_bits_truncate(0xff).names().count(), 7);
    assert_eq!(Flags::from_bits_truncate(0xff).bits(), 0x7f);
}

#[test]
fn the_summary_carries_the_union_of_the_flags_of_every_step() {
    // Every step end is a right-hand-side state (the FSAL stage), so the summary's union
    // contains every flag seen in the per-step samples, muscle by muscle.
    for v in ModelVariant::ALL {
        let run =
            ArmScenario::default().model(v).unwrap().run(Tolerances::default(), None).unwrap();
        let mut seen = [Flags::NONE; 2];
        for s in &run.samples {
            for (k, m) in s.muscles.iter().enumerate() {
                seen[k] |= m.mtc.flags;
            }
        }
        let got = [run.summary.flexor_flags, run.summary.extensor_flags];
        for k in 0..2 {
            assert!(
                got[k].contains(seen[k]),
                "{v:?} muscle {k}: {} vs samples {}",
                got[k],
                seen[k]
            );
        }
    }
}

#[test]
fn a_run_through_a_slack_tendon_says_so_in_its_summary() {
    // A relaxed extensor (q_ext = q_0) does not brake the flexion: the elbow overshoots and
    // the flexor's MTC shortens faster than its CE, so the flexor tendon goes slack
    // (l_MTC − l_CE < l_SEE,0) and the CE force turns negative. The default scenario does not.
    let mut s = ArmScenario::default();
    s.arm.q_ext = 0.001;
    let run = s.model(ModelVariant::Haeufle2014).unwrap().run(Tolerances::default(), None).unwrap();
    let l_see0 = s.flexor.l_see0;
    let slack = run.samples.iter().any(|x| x.muscles[0].l_mtc - x.muscles[0].l_ce <= l_see0);
    let pushing = run.samples.iter().any(|x| x.muscles[0].mtc.f_ce < 0.0);
    assert!(slack && pushing, "the scenario must slacken the flexor tendon");
    let flags = run.summary.flexor_flags;
    assert!(flags.contains(Flags::SEE_SLACK | Flags::NEGATIVE_FORCE), "{flags}");
    for v in ModelVariant::ALL {
        let default = summary(&ArmScenario::default(), v, Tolerances::default());
        assert!(default.flexor_flags.is_empty() && default.extensor_flags.is_empty(), "{v:?}");
    }
}

#[test]
fn an_arm_that_starts_past_the_target_reaches_it_at_t0() {
    for phi0 in [134.0, 140.0] {
        let mut s = ArmScenario::default();
        s.arm.phi0_deg = phi0; // ≥ phi_des_deg − reach_tol_deg = 134°
        for v in ModelVariant::ALL {
            let got = summary(&s, v, Tolerances::default());
            assert_eq!(got.t_reach_s, Some(0.0), "{v:?} phi0 = {phi0}");
        }
    }
    // Just below the target it is reached later, not at t0.
    let mut s = ArmScenario::default();
    s.arm.phi0_deg = 133.0;
    let t = summary(&s, ModelVariant::Haeufle2014, Tolerances::default()).t_reach_s;
    assert!(t.is_none_or(|t| t > 0.0), "{t:?}");
}

#[test]
fn a_hatze_q0_below_the_muscles_q0_is_rejected_before_the_run() {
    let mut s = ArmScenario::default();
    s.arm.activation = ActivationModel::Hatze;
    s.arm.hatze.q0 = 0.0005; // the muscles' q_0 is 0.001
    let err = s.model(ModelVariant::Haeufle2014).unwrap_err();
    assert!(
        matches!(err, HillError::InvalidParameter { name: "hatze_q0", value: 0.0005, .. }),
        "{err:?}"
    );
    assert_eq!(err.to_string(), "invalid parameter hatze_q0 = 0.0005: must be in [0.001, 1]");
    // Without Hatze dynamics the constant is unused and not checked against q_0.
    s.arm.activation = ActivationModel::None;
    assert!(s.model(ModelVariant::Haeufle2014).is_ok());
}

#[test]
fn pure_relative_tolerance_runs_and_agrees_with_the_default_run() {
    // φ̇(0) = 0 with atol = 0: the run must not fail with a step-size underflow at t = 0.
    for v in ModelVariant::ALL {
        let rel = summary(&ArmScenario::default(), v, Tolerances { rtol: 1e-7, atol: 0.0 });
        let tight = summary(&ArmScenario::default(), v, Tolerances { rtol: 1e-10, atol: 1e-12 });
        let close = |a: f64, b: f64, what| {
            assert!((a - b).abs() <= 1e-4 * b.abs().max(1.0), "{v:?} {what}: {a} vs {b}")
        };
        close(rel.t_reach_s.unwrap(), tight.t_reach_s.unwrap(), "t_reach");
        close(rel.omega_max_deg_s, tight.omega_max_deg_s, "omega_max");
        close(rel.phi_end_deg, tight.phi_end_deg, "phi_end");
    }
}

#[test]
fn a_summary_only_run_is_the_run_with_samples_minus_the_samples() {
    for v in ModelVariant::ALL {
        let model = ArmScenario::default().model(v).unwrap();
        let mut calls = 0;
        let none = model.simulate(Tolerances::default(), SampleTimes::None, &mut |_| calls += 1);
        let steps = model.simulate(Tolerances::default(), SampleTimes::Steps, &mut |_| {});
        assert_eq!(calls, 0);
        assert_eq!(none.unwrap(), steps.unwrap());
    }
}

#[test]
fn the_summary_names_its_new_metrics() {
    let s = summary(&ArmScenario::default(), ModelVariant::Haeufle2014, Tolerances::default());
    let keys: Vec<&str> = s.metrics().iter().map(|(k, _)| *k).collect();
    assert_eq!(&keys[8..], ["stage_retries", "flexor_flags", "extensor_flags"]);
    assert!(Summary::is_flags(9) && Summary::is_flags(10) && !Summary::is_count(9));
    assert!(Summary::is_count(8) && !Summary::is_flags(8));
    use hill_core::arm::Metric;
    assert_eq!(s.metrics()[9].1, Metric::Flags(s.flexor_flags));
    assert_eq!(s.metrics()[8].1, Metric::Count(s.stage_retries));
}
