//! The rapier elbow against hill-core's site-geometry arm (docs/reference/site-elbow.md), both
//! models: the time φ first reaches 130° within 1 ms, the peak φ̇ within 0.5 %, φ(0.5 s) within
//! 0.2°. The reference integrates the same equations as one ODE with Dormand–Prince at rtol 1e-9.

use hill_core::arm::{Geometry, SampleTimes, Tolerances};
use hill_core::{ArmScenario, ModelVariant};
use hill_rapier::elbow::{ElbowConfig, ElbowSample, run};

struct Figures {
    t_130: f64,
    omega_max: f64,
    phi_half: f64,
}

fn reference(variant: ModelVariant) -> Figures {
    let mut s = ArmScenario::default();
    s.arm.geometry = Geometry::Sites;
    s.arm.phi_des_deg = 130.0;
    s.arm.reach_tol_deg = 0.0;
    let model = s.model(variant).unwrap();
    let mut phi_half = f64::NAN;
    let tol = Tolerances { rtol: 1e-9, atol: 1e-12 };
    let summary =
        model.simulate(tol, SampleTimes::At(&[0.5]), &mut |x| phi_half = x.phi_deg).unwrap();
    Figures { t_130: summary.t_reach_s.unwrap(), omega_max: summary.omega_max_deg_s, phi_half }
}

fn rapier(variant: ModelVariant) -> Figures {
    let config = ElbowConfig { variant, ..ElbowConfig::default() };
    let mut samples: Vec<ElbowSample> = Vec::with_capacity(10_001);
    run(&config, 1.0, |s| samples.push(*s)).unwrap();
    assert_eq!(samples.len(), 10_001);
    let crossing = samples.windows(2).find(|w| w[0].phi_deg < 130.0 && w[1].phi_deg >= 130.0);
    let [a, b] = crossing.expect("phi never reaches 130 deg") else { unreachable!() };
    let t_130 = a.t + (130.0 - a.phi_deg) / (b.phi_deg - a.phi_deg) * (b.t - a.t);
    let omega_max = samples.iter().map(|s| s.omega_deg_s).fold(f64::NEG_INFINITY, f64::max);
    let half = samples.iter().find(|s| (s.t - 0.5).abs() < 1e-9).unwrap();
    // docs/reference/site-elbow.md#site-elbow-in-rapier: both muscles pull (F_MTC >= 0) throughout.
    assert!(samples.iter().all(|s| s.flexor_f_mtc >= 0.0 && s.extensor_f_mtc >= 0.0));
    Figures { t_130, omega_max, phi_half: half.phi_deg }
}

fn compare(variant: ModelVariant) {
    let (r, x) = (reference(variant), rapier(variant));
    println!(
        "{variant:?}: t_130 {:.6} vs {:.6} s, omega_max {:.3} vs {:.3} deg/s, phi(0.5) {:.4} vs {:.4} deg",
        x.t_130, r.t_130, x.omega_max, r.omega_max, x.phi_half, r.phi_half
    );
    assert!((x.t_130 - r.t_130).abs() <= 1e-3, "t_130 {} vs {}", x.t_130, r.t_130);
    assert!((x.omega_max / r.omega_max - 1.0).abs() <= 5e-3, "{} vs {}", x.omega_max, r.omega_max);
    assert!((x.phi_half - r.phi_half).abs() <= 0.2, "{} vs {}", x.phi_half, r.phi_half);
}

#[test]
fn rapier_elbow_matches_the_core_site_arm_haeufle2014() {
    compare(ModelVariant::Haeufle2014);
}

#[test]
fn rapier_elbow_matches_the_core_site_arm_previous() {
    compare(ModelVariant::Previous);
}

#[test]
fn bad_settings_are_named() {
    let bad = ElbowConfig { a_e: 0.01, ..ElbowConfig::default() };
    let err = hill_rapier::elbow::Elbow::new(&bad).err().unwrap().to_string();
    assert!(err.contains("a_e = 0.01"), "{err}");
    let bad = ElbowConfig { dt: 0.0, ..ElbowConfig::default() };
    assert!(hill_rapier::elbow::Elbow::new(&bad).err().unwrap().to_string().contains("dt = 0"));
}

/// Run the elbow with element work for 0.15 s (the forearm still moves; it reaches 130°
/// after 0.17–0.9 s) at rapier step `dt`; return `ΣW_MTC`, `½ I ω²` at the end and the
/// largest balance residual relative to its `|W_CE|`.
fn work_and_kinetic(variant: ModelVariant, dt: f64) -> (f64, f64, f64) {
    use hill_rapier::elbow::Elbow;
    let config = ElbowConfig { variant, work: true, dt, ..ElbowConfig::default() };
    let mut elbow = Elbow::new(&config).unwrap();
    for _ in 0..(0.15 / dt).round() as usize {
        elbow.step().unwrap();
    }
    let work = elbow.muscles.work().expect("built with work");
    let (mut w_mtc, mut residual) = (0.0, 0.0_f64);
    for (name, w) in elbow.muscles.names().iter().zip(&work) {
        // The damper only dissipates.
        assert!(w.sde >= 0.0, "{variant:?} {name}: {w:?}");
        // W_CE = W_MTC + ΔE_SEE + ΔE_PEE + D_SDE to the error of the trapezoid over the
        // rapier steps: 2e-3 of |W_CE| (≈ 1–10 J) at dt = 1e-4 (measured 4e-4).
        assert!(w.residual().abs() <= 2e-3 * w.ce.abs(), "{variant:?} {name}: {w:?}");
        residual = residual.max(w.residual().abs() / w.ce.abs());
        w_mtc += w.mtc;
    }
    let omega = elbow.sample().omega_deg_s.to_radians();
    (w_mtc, 0.5 * config.inertia * omega * omega, residual)
}

#[test]
fn rapier_muscle_work_obeys_the_energy_balance() {
    for variant in [ModelVariant::Haeufle2014, ModelVariant::Previous] {
        // Independent check through rapier: the muscles' work on the forearm (the only
        // torque; it starts at rest) is its kinetic energy ½ I ω², up to the coupling's
        // force hold and rapier's step, both first order in dt: the gap is small and
        // halves with the step (measured: 0.7 % → 0.36 % and 2.7 % → 1.4 %).
        let (w1, k1, r1) = work_and_kinetic(variant, 1e-4);
        let (w2, k2, r2) = work_and_kinetic(variant, 5e-5);
        // The balance residual shrinks with the step: first order here (half the step, half
        // the residual; ≥ 1.6×), because rapier's symplectic Euler gives each step's end
        // velocities at first order in dt, so the Hermite path's acceleration jumps from
        // step to step (on the smooth path of hill-core's own test it is second order).
        assert!(r2 * 1.6 <= r1, "{variant:?}: residual {r1:e} → {r2:e}");
        let (gap1, gap2) = ((w1 / k1 - 1.0).abs(), (w2 / k2 - 1.0).abs());
        println!("{variant:?}: ΣW_MTC/½Iω² − 1 = {gap1:e} (dt 1e-4), {gap2:e} (dt 5e-5)");
        assert!(k1 > 1e-3 && gap1 <= 5e-2, "{variant:?}: {w1} vs {k1}");
        assert!((0.4..=0.6).contains(&(gap2 / gap1)), "{variant:?}: {gap1} → {gap2}");
    }
    let plain = hill_rapier::elbow::Elbow::new(&ElbowConfig::default()).unwrap();
    assert!(plain.muscles.work().is_none());
}
