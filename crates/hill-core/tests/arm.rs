//! The elbow-arm scenario: the properties docs/reference/arm-scenario.md says must hold.

use hill_core::arm::{Sample, SampleTimes, SimulationError};
use hill_core::{
    ActivationModel, ArmScenario, Branch, HillError, ModelVariant, Summary, Tolerances,
};

fn run(v: ModelVariant, tol: Tolerances) -> Summary {
    ArmScenario::default().model(v).unwrap().simulate(tol, SampleTimes::Steps, &mut |_| {}).unwrap()
}

fn samples(s: &ArmScenario, v: ModelVariant, t_eval: Option<&[f64]>) -> Vec<Sample> {
    s.model(v).unwrap().run(Tolerances::default(), t_eval).unwrap().samples
}

#[test]
fn the_2014_model_reaches_the_target_sooner_and_faster() {
    let new = run(ModelVariant::Haeufle2014, Tolerances::default());
    let old = run(ModelVariant::Previous, Tolerances::default());
    let (t_new, t_old) = (new.t_reach_s.unwrap(), old.t_reach_s.unwrap());
    assert!(t_new < t_old, "t_reach {t_new} vs {t_old}");
    assert!(new.omega_max_deg_s > old.omega_max_deg_s);
    assert!(new.phi_max_deg >= 134.0 && old.phi_max_deg >= 134.0);
}

#[test]
fn flexor_forces_agree_at_first_and_part_once_the_extensor_lengthens_fast() {
    let t: Vec<f64> = (0..=200).map(|i| i as f64 * 0.001).collect();
    let s = ArmScenario::default();
    let new = samples(&s, ModelVariant::Haeufle2014, Some(&t));
    let old = samples(&s, ModelVariant::Previous, Some(&t));
    assert_eq!(new.len(), t.len());
    for (a, b) in new.iter().zip(&old).take_while(|(a, _)| a.t <= 0.02) {
        let (fa, fb) = (a.muscles[0].mtc.f_mtc, b.muscles[0].mtc.f_mtc);
        assert!((fa - fb).abs() <= 0.01 * fb.abs(), "t = {}: {fa} vs {fb}", a.t);
    }
    // The extensor is lengthening on the eccentric branch in the 2014 model ...
    let eccentric = new.iter().filter(|s| s.muscles[1].mtc.branch == Branch::Eccentric).count();
    assert!(eccentric > 10, "{eccentric} eccentric extensor samples");
    // ... and the flexor forces part later on.
    let parted = new.iter().zip(&old).any(|(a, b)| {
        let (fa, fb) = (a.muscles[0].mtc.f_mtc, b.muscles[0].mtc.f_mtc);
        (fa - fb).abs() > 0.1 * fb.abs()
    });
    assert!(parted);
}

#[test]
fn summary_is_tolerance_independent_to_within_the_tolerance() {
    for v in ModelVariant::ALL {
        let loose = run(v, Tolerances { rtol: 1e-6, atol: 1e-9 });
        let tight = run(v, Tolerances { rtol: 1e-9, atol: 1e-12 });
        let close = |a: f64, b: f64, what: &str| {
            assert!((a - b).abs() <= 1e-4 * b.abs().max(1.0), "{v:?} {what}: {a} vs {b}");
        };
        close(loose.t_reach_s.unwrap(), tight.t_reach_s.unwrap(), "t_reach");
        close(loose.omega_max_deg_s, tight.omega_max_deg_s, "omega_max");
        close(loose.t_omega_max_s, tight.t_omega_max_s, "t_omega_max");
        close(loose.phi_max_deg, tight.phi_max_deg, "phi_max");
        close(loose.phi_end_deg, tight.phi_end_deg, "phi_end");
        assert!(tight.rhs_evals > loose.rhs_evals);
    }
}

#[test]
fn the_arm_starts_at_rest_in_muscle_equilibrium() {
    for v in ModelVariant::ALL {
        let first = samples(&ArmScenario::default(), v, None)[0];
        assert_eq!(first.t, 0.0);
        assert_eq!(first.omega_deg_s, 0.0);
        assert!((first.phi_deg - 45.0).abs() < 1e-12);
        for m in first.muscles {
            assert!(m.mtc.dot_l_ce.abs() < 1e-10, "dot_l_CE(0) = {}", m.mtc.dot_l_ce);
        }
    }
}

#[test]
fn events_match_the_sampled_time_series() {
    let s = ArmScenario::default();
    let model = s.model(ModelVariant::Haeufle2014).unwrap();
    let run = model.run(Tolerances { rtol: 1e-9, atol: 1e-12 }, None).unwrap();
    let sum = run.summary;
    let peak = run.samples.iter().map(|s| s.omega_deg_s).fold(f64::MIN, f64::max);
    assert!(peak <= sum.omega_max_deg_s + 1e-9 && peak > sum.omega_max_deg_s - 1.0);
    let first = run.samples.iter().find(|s| s.phi_deg >= 134.0).unwrap();
    let t_reach = sum.t_reach_s.unwrap();
    assert!(t_reach <= first.t && t_reach > first.t - 0.01);
    assert_eq!(run.samples.last().unwrap().phi_deg, sum.phi_end_deg);
}

#[test]
fn activation_dynamics_run_and_start_from_rest() {
    for act in [ActivationModel::FirstOrder, ActivationModel::Hatze] {
        let mut s = ArmScenario::default();
        s.arm.activation = act;
        let model = s.model(ModelVariant::Haeufle2014).unwrap();
        assert_eq!(model.dim(), 6);
        let run = model.run(Tolerances::default(), None).unwrap();
        let q0 = run.samples[0].muscles[0].q;
        let q_end = run.samples.last().unwrap().muscles[0].q;
        assert!(q0 < 0.01, "{act:?}: q(0) = {q0}");
        assert!(q_end > 0.5, "{act:?}: q(T) = {q_end}");
        assert!(run.summary.omega_max_deg_s > 0.0);
    }
}

#[test]
fn invalid_scenarios_are_rejected_before_integrating() {
    let mut s = ArmScenario::default();
    s.arm.inertia = 0.0;
    let err = s.model(ModelVariant::Haeufle2014).unwrap_err();
    assert_eq!(err.to_string(), "invalid parameter I = 0: must be finite and > 0");
    let mut s = ArmScenario::default();
    s.arm.q_flex = 1.5;
    assert_eq!(
        s.model(ModelVariant::Previous).unwrap_err().to_string(),
        "invalid parameter q_flex = 1.5: must be in [0.001, 1]"
    );
    let model = ArmScenario::default().model(ModelVariant::Haeufle2014).unwrap();
    let err = model.run(Tolerances::default(), Some(&[0.5, 0.2])).unwrap_err();
    assert_eq!(err.to_string(), "invalid input t_eval = 0.2: must be in [0.5, 1]");
    let err = model.run(Tolerances { rtol: -1.0, atol: 1e-9 }, None).unwrap_err();
    assert!(
        matches!(err, SimulationError::Setup(HillError::InvalidParameter { name: "rtol", .. })),
        "{err:?}"
    );
}

#[test]
fn a_muscle_failure_mid_run_reports_its_time() {
    // A flexor path that shortens through zero as the elbow flexes: l_CE ≥ l_MTC eventually.
    let mut s = ArmScenario::default();
    s.arm.flex_lmtc = [0.45, -0.2, 0.0];
    let err =
        s.model(ModelVariant::Haeufle2014).unwrap().run(Tolerances::default(), None).unwrap_err();
    let SimulationError::Model { t, error } = err else { panic!("{err:?}") };
    assert!(t > 0.0 && t < 1.0);
    assert!(matches!(error, HillError::InvalidInput { .. }));
    // Stage states left the domain first (recoverable: retried at quarter steps) until
    // the trajectory itself did.
    assert!(error.is_recoverable(), "{error:?}");
    assert!(err.to_string().starts_with("muscle model failed at t = "), "{err}");
}

#[test]
fn rhs_checks_the_state_length() {
    let model = ArmScenario::default().model(ModelVariant::Haeufle2014).unwrap();
    let mut dy = [0.0; 3];
    let err = model.rhs(0.0, &[0.0; 3], &mut dy).unwrap_err();
    assert_eq!(err.to_string(), "invalid input state length = 3: must be in [4, 4]");
}

#[test]
fn summary_metrics_are_named_and_ordered_like_the_fields() {
    let s = run(ModelVariant::Haeufle2014, Tolerances::default());
    let m = s.metrics();
    assert_eq!(m.map(|(k, _)| k), Summary::KEYS);
    use hill_core::arm::Metric;
    assert_eq!(m[0].1, Metric::Real(s.t_reach_s.unwrap()));
    assert_eq!(m[1].1, Metric::Real(s.omega_max_deg_s));
    assert_eq!(m[4].1, Metric::Real(s.phi_end_deg));
    assert_eq!(m[5].1, Metric::Count(s.rhs_evals));
    assert_eq!(m[7].1, Metric::Count(s.steps_rejected));
    for (i, (_, metric)) in m.iter().enumerate() {
        assert_eq!(Summary::is_count(i), matches!(metric, Metric::Count(_)));
    }
    let never = Summary { t_reach_s: None, ..s };
    assert_eq!(never.metrics()[0].1, Metric::Missing);
}

#[test]
fn tolerances_are_checked_as_the_integrator_checks_them() {
    assert!(Tolerances::default().validate().is_ok());
    let err = Tolerances { rtol: -1.0, atol: 1e-9 }.validate().unwrap_err();
    assert_eq!(err.to_string(), "invalid parameter rtol = -1: must be finite and >= 0");
    let err = Tolerances { rtol: 0.0, atol: 0.0 }.validate().unwrap_err();
    assert!(err.to_string().starts_with("invalid parameter rtol + atol = 0"), "{err}");
    assert!(Tolerances { rtol: f64::NAN, atol: 1e-9 }.validate().is_err());
}

/// Along the arm runs of both models, the work done by the CEs equals the work
/// done on the load plus the change of stored elastic energy plus the dissipated energy
/// (OpenSim's muscle tests check the same balance), to ≤ 1e-6 of the total work.
///
/// At rtol = 1e-8: the work itself is integrated only to ≈ 1.5e-5 at the default 1e-6 (the
/// 2014 model's stiff start; W_CE moves by that much between rtol 1e-6 and 1e-10), and the
/// balance residual follows the integration error (1.5e-5, 1.4e-6, 2.7e-7 at 1e-6, 1e-7, 1e-8).
#[test]
fn mechanical_energy_balances_along_both_arm_runs() {
    use hill_core::arm::SampleTimes;
    let scenario = ArmScenario::default();
    for variant in ModelVariant::ALL {
        let model = scenario.model(variant).unwrap();
        let tol = Tolerances { rtol: 1e-8, atol: 1e-11 };
        let (summary, work) =
            model.simulate_with_work(tol, SampleTimes::Steps, &mut |_| {}).unwrap();
        // The ledger does not change the integration.
        assert_eq!(summary, model.simulate(tol, SampleTimes::Steps, &mut |_| {}).unwrap());
        for w in work {
            let total = w.ce.abs().max(w.mtc.abs());
            assert!(total > 0.1, "{variant:?}: {w:?}");
            assert!(
                w.residual().abs() <= 1e-6 * total,
                "{variant:?}: residual {} of {total}",
                w.residual()
            );
            assert!(w.sde >= 0.0);
        }
    }
}

/// The Umberger/He activation as a third activation model: the arm runs with it and its
/// activation states rise from q_0 towards the stimulations.
#[test]
fn umberger_activation_drives_the_arm() {
    let mut scenario = ArmScenario::default();
    scenario.arm.activation = ActivationModel::Umberger;
    let model = scenario.model(ModelVariant::Haeufle2014).unwrap();
    let run = model.run(Tolerances::default(), None).unwrap();
    let last = run.samples.last().unwrap();
    // ȧ = (u − a)(c₁u + c₂) > 0 while a < u: the flexor's activation ends between q_0 and u.
    let a = last.y[hill_core::arm::state::ACT_FLEX];
    assert!(a > 0.5 && a < scenario.arm.q_flex, "{a}");
    let mut bad = scenario;
    bad.arm.umberger.c2 = -1.0;
    assert!(bad.model(ModelVariant::Haeufle2014).unwrap_err().to_string().contains("umberger_c2"));
}
