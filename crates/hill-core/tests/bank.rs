//! The muscle bank (`hill_core::bank`) against an independent continuous-time reference:
//! one flexor driven along a prescribed MTC path `l_MTC(t)` through a loaded-muscle relax
//! transition (activity 0.66 → 0.02 → 0.3 at 0.4 s and 0.8 s), the reference being the
//! muscle ODE `l̇_CE = f(l_CE, l_MTC(t), l̇_MTC(t), q(t))` integrated by Dormand–Prince at
//! rtol 1e-12 with the switch times as segment ends.

use hill_core::bank::{Kinematics, MuscleBank, Path, Report, State};
use hill_core::dopri5::{FnSystem, Options, Stepper};
use hill_core::{
    ActivationDynamics, ActivationModel, HillError, ModelVariant, MtcInput, Muscle, MuscleParams,
};
use nalgebra::SVector;

/// The prescribed MTC path (m, m/s): the flexor at its reference length, moving slowly.
fn path(t: f64) -> (f64, f64) {
    let w = 2.0 * std::f64::consts::PI * 1.5;
    (0.264 + 0.012 * (w * t).sin(), 0.012 * w * (w * t).cos())
}

/// The activity pattern: flex, relax, co-contract (switch times 0.4 s and 0.8 s).
const SEGMENTS: [(f64, f64, f64); 3] = [(0.0, 0.4, 0.66), (0.4, 0.8, 0.02), (0.8, 1.2, 0.3)];

fn flexor() -> Muscle {
    MuscleParams::flexor_2014().validate().unwrap()
}

/// `l_CE` of the reference at the end of every segment and at every 10 ms.
fn reference(m: &Muscle, variant: ModelVariant, l_ce0: f64) -> Vec<(f64, f64)> {
    let mut out = vec![(0.0, l_ce0)];
    let mut y = SVector::<f64, 1>::new(l_ce0);
    for (t0, t1, q) in SEGMENTS {
        let sys = FnSystem::new(move |t: f64, y: &SVector<f64, 1>, dy: &mut SVector<f64, 1>| {
            let (l_mtc, dot_l_mtc) = path(t);
            let input = MtcInput { l_ce: y[0], l_mtc, dot_l_mtc, q };
            dy[0] = m.evaluate(variant, &input)?.dot_l_ce;
            Ok::<(), HillError>(())
        });
        let options = Options::new(1e-12, 1e-15);
        let mut stepper = Stepper::new(sys, t0, y, &options).unwrap();
        for k in 1..=40 {
            let t = t0 + (t1 - t0) * k as f64 / 40.0;
            stepper.advance_to(t).unwrap();
            out.push((t, stepper.y()[0]));
        }
        y = *stepper.y();
    }
    out
}

/// Run one muscle through the pattern with engine step `dt`; `l_CE` at the reference times.
fn bank_run(bank: &MuscleBank, dt: f64, l_ce0: f64, times: &[f64]) -> Vec<f64> {
    let (mut l_ce, mut act) = ([l_ce0], [0.0]);
    let mut out = vec![l_ce0];
    let mut limits = [0u8];
    let steps = (1.2 / dt).round() as usize;
    let mut next = 1;
    for k in 0..steps {
        let (t0, t1) = (k as f64 * dt, (k + 1) as f64 * dt);
        let q = SEGMENTS.iter().find(|s| t0 >= s.0 - 1e-12 && t0 < s.1 - 1e-12).unwrap().2;
        let (l0, v0) = path(t0);
        let (l1, v1) = path(t1);
        let start = Kinematics { l_mtc: &[l0], dot_l_mtc: &[v0] };
        let end = Kinematics { l_mtc: &[l1], dot_l_mtc: &[v1] };
        let report = Report { limits: Some(&mut limits), ..Report::default() };
        let state = State { l_ce: &mut l_ce, act: &mut act };
        bank.step(dt, &Path::Hermite { start, end }, &[q], state, report).unwrap();
        assert_eq!(limits[0], 0, "a safeguard acted at t = {t1} with dt = {dt}");
        while next < times.len() && (times[next] - t1).abs() < 1e-9 {
            out.push(l_ce[0]);
            next += 1;
        }
    }
    assert_eq!(out.len(), times.len());
    out
}

#[test]
fn the_relax_transition_converges_without_errors_at_every_step_size() {
    let m = flexor();
    for variant in ModelVariant::ALL {
        let bank = MuscleBank::new(variant, &[m], &[ActivationDynamics::default()]).unwrap();
        let l_ce0 = m.equilibrium_l_ce(path(0.0).0, 0.66).unwrap();
        let reference = reference(&m, variant, l_ce0);
        let times: Vec<f64> = reference.iter().map(|r| r.0).collect();
        let mut errors = Vec::new();
        for dt in [5e-3, 2e-3, 1e-3, 5e-4, 1e-4] {
            let got = bank_run(&bank, dt, l_ce0, &times);
            let err =
                got.iter().zip(&reference).map(|(g, r)| (g - r.1).abs()).fold(0.0_f64, f64::max);
            println!("{} dt = {dt:e} s: max |l_CE − reference| = {err:.3e} m", variant.name());
            errors.push((dt, err));
        }
        // The error falls at least like dt (second order where the solution is smooth;
        // the relax transient right after a switch costs order) until the reference's
        // own tolerance is reached.
        for w in errors.windows(2) {
            let ((dt_a, e_a), (dt_b, e_b)) = (w[0], w[1]);
            assert!(e_b <= e_a * dt_b / dt_a || e_b < 1e-9, "{variant:?}: {errors:?}");
        }
        // Within 0.1 % of l_CE,opt at the 2 ms step, 0.001 % at 0.1 ms.
        assert!(errors[1].1 < 1e-3 * m.params().l_ce_opt, "{errors:?}");
        assert!(errors[4].1 < 1e-5 * m.params().l_ce_opt, "{errors:?}");
    }
}

#[test]
fn activation_relaxes_exactly_over_a_step() {
    let m = flexor();
    let mut act_dyn = ActivationDynamics::new(ActivationModel::FirstOrder);
    act_dyn.first_order.tau = 0.02;
    let bank = MuscleBank::new(ModelVariant::Haeufle2014, &[m], &[act_dyn]).unwrap();
    let (l0, _) = path(0.0);
    let (mut l_ce, mut act) = ([0.0], [0.1]);
    let kin = Kinematics { l_mtc: &[l0], dot_l_mtc: &[0.0] };
    bank.equilibrium(&kin, &[0.8], State { l_ce: &mut l_ce, act: &mut act }, None).unwrap();
    assert_eq!(act[0], 0.1, "the equilibrium keeps the activation state");
    let dt = 3e-3;
    let path = Path::Linear { start: kin };
    bank.step(dt, &path, &[0.8], State { l_ce: &mut l_ce, act: &mut act }, Report::default())
        .unwrap();
    // q̇ = (u − q)/τ from q(0) = 0.1: q(dt) = u + (q0 − u) e^{−dt/τ}.
    let exact = 0.8 + (0.1 - 0.8) * (-dt / 0.02_f64).exp();
    assert!((act[0] - exact).abs() < 1e-15, "{} vs {exact}", act[0]);
}

#[test]
fn steps_far_beyond_the_muscle_time_constant_stay_in_the_domain() {
    // A loaded muscle released at once with a 20 ms step: the CE lengthens with a time
    // constant of a few ms. The step must not fail; l_CE stays below l_MTC.
    let m = flexor();
    let bank = MuscleBank::new(ModelVariant::Haeufle2014, &[m], &[ActivationDynamics::default()])
        .unwrap()
        .with_substeps(1)
        .unwrap();
    let l_mtc = 0.28;
    let (mut l_ce, mut act) = ([m.equilibrium_l_ce(l_mtc, 1.0).unwrap()], [0.0]);
    let (mut flags, mut limits) = ([0u8], [0u8]);
    let path = Path::Linear { start: Kinematics { l_mtc: &[l_mtc], dot_l_mtc: &[0.0] } };
    for _ in 0..50 {
        let report = Report { flags: Some(&mut flags), limits: Some(&mut limits), f_mtc: None };
        let state = State { l_ce: &mut l_ce, act: &mut act };
        bank.step(0.02, &path, &[m.params().q_0], state, report).unwrap();
        assert!(l_ce[0] > 0.0 && l_ce[0] < l_mtc, "{}", l_ce[0]);
    }
    // It settles at the relaxed equilibrium.
    let relaxed = m.equilibrium_l_ce(l_mtc, m.params().q_0).unwrap();
    assert!((l_ce[0] - relaxed).abs() < 1e-6, "{} vs {relaxed}", l_ce[0]);
}

#[test]
fn bad_inputs_name_the_muscle_and_the_quantity() {
    let m = flexor();
    let bank =
        MuscleBank::new(ModelVariant::Haeufle2014, &[m, m], &[ActivationDynamics::default(); 2])
            .unwrap();
    let (mut l_ce, mut act) = ([0.09, 0.09], [0.0, 0.0]);
    let mut step = |dt: f64, l_mtc: [f64; 2], u: [f64; 2]| {
        let path = Path::Linear { start: Kinematics { l_mtc: &l_mtc, dot_l_mtc: &[0.0; 2] } };
        let state = State { l_ce: &mut l_ce, act: &mut act };
        bank.step(dt, &path, &u, state, Report::default()).unwrap_err()
    };
    let err = step(0.0, [0.27; 2], [0.5; 2]);
    assert!(err.to_string().contains("dt = 0: must be finite and > 0"), "{err}");
    let err = step(1e-3, [0.27, f64::NAN], [0.5; 2]);
    assert_eq!(err.index, 1);
    assert!(err.to_string().contains("l_MTC = NaN"), "{err}");
    let err = step(1e-3, [0.27; 2], [0.5, 1.5]);
    assert_eq!(err.index, 1);
    assert!(err.to_string().contains("q = 1.5: must be in [0.001, 1]"), "{err}");
}

/// A bank of varied muscles (parameters, activation models) on every dispatch level equals
/// the same muscles stepped one by one (`f64`), to round-off.
#[test]
fn lanes_equal_the_scalar_scheme_for_every_muscle_and_activation_model() {
    use hill_core::activation::Millard;
    use hill_core::batch::Level;
    let base = MuscleParams::flexor_2014();
    let models = [
        ActivationModel::None,
        ActivationModel::FirstOrder,
        ActivationModel::Hatze,
        ActivationModel::Umberger,
        ActivationModel::Millard,
    ];
    let n = 21; // two chunks of 8, one of 4 and a scalar tail
    let muscles: Vec<Muscle> = (0..n)
        .map(|k| {
            let p = if k % 3 == 0 { MuscleParams::extensor_2014() } else { base };
            MuscleParams { f_max: p.f_max * (1.0 + 0.03 * k as f64), ..p }.validate().unwrap()
        })
        .collect();
    let activation: Vec<ActivationDynamics> = (0..n)
        .map(|k| {
            let mut a = ActivationDynamics::new(models[k % models.len()]);
            a.millard =
                Millard { smoothing: if k % 2 == 0 { 0.0 } else { 0.2 }, ..Millard::MUJOCO };
            a
        })
        .collect();
    let l_mtc: Vec<f64> = (0..n).map(|k| 0.255 + 0.002 * k as f64).collect();
    let v0: Vec<f64> = (0..n).map(|k| 0.3 * ((k as f64) - 10.0) / 10.0).collect();
    let u: Vec<f64> =
        (0..n).map(|k| if k % 4 == 0 { 0.02 } else { 0.2 + 0.03 * k as f64 }).collect();
    let act0: Vec<f64> = (0..n).map(|k| if k % 5 == 2 { 0.0 } else { 0.5 }).collect();
    let start = Kinematics { l_mtc: &l_mtc, dot_l_mtc: &v0 };
    for variant in ModelVariant::ALL {
        let bank =
            MuscleBank::new(variant, &muscles, &activation).unwrap().with_substeps(2).unwrap();
        let mut l_ce0 = vec![0.0; n];
        let mut act = act0.clone();
        bank.equilibrium(&start, &u, State { l_ce: &mut l_ce0, act: &mut act }, None).unwrap();
        // The reference: each muscle alone (the scheme on f64).
        let alone: Vec<(f64, f64, f64, u8)> = (0..n)
            .map(|k| {
                let one = MuscleBank::new(variant, &muscles[k..=k], &activation[k..=k])
                    .unwrap()
                    .with_substeps(2)
                    .unwrap();
                let (mut l, mut a) = ([l_ce0[k]], [act0[k]]);
                let (mut f, mut fl) = ([0.0], [0u8]);
                let kin = Kinematics { l_mtc: &l_mtc[k..=k], dot_l_mtc: &v0[k..=k] };
                let report = Report { f_mtc: Some(&mut f), flags: Some(&mut fl), limits: None };
                one.step(
                    3e-3,
                    &Path::Linear { start: kin },
                    &u[k..=k],
                    State { l_ce: &mut l, act: &mut a },
                    report,
                )
                .unwrap();
                (l[0], a[0], f[0], fl[0])
            })
            .collect();
        for level in Level::ALL.into_iter().filter(|l| l.is_available()) {
            let (mut l, mut a) = (l_ce0.clone(), act0.clone());
            let (mut f, mut fl) = (vec![0.0; n], vec![0u8; n]);
            let report = Report { f_mtc: Some(&mut f), flags: Some(&mut fl), limits: None };
            bank.step_at(
                level,
                3e-3,
                &Path::Linear { start },
                &u,
                State { l_ce: &mut l, act: &mut a },
                report,
            )
            .unwrap();
            for k in 0..n {
                let (l1, a1, f1, fl1) = alone[k];
                let what =
                    format!("{} {} muscle {k} ({:?})", level.name(), variant.name(), models[k % 5]);
                assert!((l[k] - l1).abs() <= 1e-12 * l1, "{what}: l_CE {} vs {l1}", l[k]);
                assert_eq!(a[k], a1, "{what}: act");
                assert!(
                    (f[k] - f1).abs() <= 1e-12 * f1.abs().max(1.0),
                    "{what}: F_MTC {} vs {f1}",
                    f[k]
                );
                assert_eq!(fl[k], fl1, "{what}: flags");
            }
        }
    }
}
