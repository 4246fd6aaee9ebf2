//! The arm's exact Jacobians against central differences of its right-hand side, along
//! simulated runs, for every activation model, both model variants and both geometries
//! (the paper's polynomials and the straight lines of docs/reference/site-elbow.md).

use hill_core::arm::Geometry;
use hill_core::{ActivationModel, ArmModel, ArmScenario, HillError, ModelVariant, Tolerances};

/// Typical magnitude of each state component: φ (rad), φ̇ (rad/s), l_CE (m), activation (1).
const SCALE: [f64; 6] = [1.0, 10.0, 0.09, 0.09, 1.0, 1.0];

fn scenario(activation: ActivationModel, geometry: Geometry) -> ArmScenario {
    let mut s = ArmScenario::default();
    s.arm.activation = activation;
    s.arm.geometry = geometry;
    s
}

fn model(activation: ActivationModel, v: ModelVariant, g: Geometry) -> ArmModel {
    scenario(activation, g).model(v).unwrap()
}

/// States along a run, away from the branch switch and, for MuJoCo's muscle activation,
/// from its hard switch between the activation and deactivation time constants at
/// `u = act` (central differences would straddle either).
fn states(m: &ArmModel) -> Vec<Vec<f64>> {
    let t: Vec<f64> = (1..=60).map(|i| i as f64 * 0.005).collect();
    let run = m.run(Tolerances::default(), Some(&t)).unwrap();
    let u = [m.arm().q_flex, m.arm().q_ext];
    let off_switch = |y: &[f64]| {
        m.arm().activation != ActivationModel::Millard
            || (0..2).all(|k| (y[4 + k] - u[k]).abs() > 1e-4)
    };
    run.samples
        .iter()
        .filter(|s| s.muscles.iter().all(|ms| ms.mtc.dot_l_ce.abs() > 2e-3))
        .map(|s| s.y[..m.dim()].to_vec())
        .filter(|y| off_switch(y))
        .collect()
}

fn rhs(m: &ArmModel, y: &[f64]) -> Vec<f64> {
    let mut dy = vec![0.0; y.len()];
    m.rhs(0.0, y, &mut dy).unwrap();
    dy
}

#[test]
fn arm_jacobian_matches_central_differences() {
    let mut checked = 0;
    for (activation, g) in
        ActivationModel::ALL.into_iter().flat_map(|a| Geometry::ALL.map(|g| (a, g)))
    {
        for v in ModelVariant::ALL {
            let m = model(activation, v, g);
            let dim = m.dim();
            for y in states(&m) {
                let mut jac = vec![0.0; dim * dim];
                m.jacobian(0.0, &y, &mut jac).unwrap();
                for j in 0..dim {
                    let h = 1e-7 * SCALE[j];
                    let (mut yp, mut ym) = (y.clone(), y.clone());
                    yp[j] += h;
                    ym[j] -= h;
                    let (fp, fm) = (rhs(&m, &yp), rhs(&m, &ym));
                    for i in 0..dim {
                        let fd = (fp[i] - fm[i]) / (2.0 * h);
                        // Compare on the row's scale: |∂f_i/∂y_k| · SCALE[k], largest over k.
                        let row = (0..dim)
                            .map(|k| (jac[i * dim + k] * SCALE[k]).abs())
                            .fold(0.0, f64::max);
                        let err = (jac[i * dim + j] - fd).abs() * SCALE[j];
                        assert!(
                            err <= 1e-6 * row + 1e-12,
                            "{activation:?} {v:?} {g:?} ∂f{i}/∂y{j}: {} vs {fd} at {y:?}",
                            jac[i * dim + j]
                        );
                    }
                }
                checked += 1;
            }
        }
    }
    assert!(checked > 200, "{checked} states");
}

#[test]
fn stimulation_jacobian_matches_differences_of_the_parameters() {
    for (activation, g) in
        ActivationModel::ALL.into_iter().flat_map(|a| Geometry::ALL.map(|g| (a, g)))
    {
        for v in ModelVariant::ALL {
            let m = model(activation, v, g);
            let dim = m.dim();
            for y in states(&m).into_iter().step_by(7) {
                let mut out = vec![0.0; 2 * dim];
                m.stimulation_jacobian(0.0, &y, &mut out).unwrap();
                for k in 0..2 {
                    let h = 1e-6;
                    let shifted = |d: f64| {
                        let mut s = scenario(activation, g);
                        if k == 0 {
                            s.arm.q_flex += d
                        } else {
                            s.arm.q_ext += d
                        }
                        rhs(&s.model(v).unwrap(), &y)
                    };
                    let (fp, fm) = (shifted(h), shifted(-h));
                    for i in 0..dim {
                        let fd = (fp[i] - fm[i]) / (2.0 * h);
                        let got = out[i * 2 + k];
                        assert!(
                            (got - fd).abs() <= 1e-6 * fd.abs() + 1e-9 * (1.0 + got.abs()),
                            "{activation:?} {v:?} {g:?} ∂f{i}/∂u{k}: {got} vs {fd}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn arm_jacobian_rejects_wrong_lengths() {
    let m = model(ActivationModel::None, ModelVariant::Haeufle2014, Geometry::Polynomials);
    let mut y = vec![0.0; 4];
    m.initial_state(&mut y).unwrap();
    let mut jac = vec![0.0; 15];
    let e = m.jacobian(0.0, &y, &mut jac).unwrap_err();
    assert!(matches!(e, HillError::InvalidInput { name: "jacobian length", .. }), "{e:?}");
    let e = m.jacobian(0.0, &y[..3], &mut [0.0; 16]).unwrap_err();
    assert!(matches!(e, HillError::InvalidInput { name: "state length", .. }), "{e:?}");
    // At the initial state (at rest: l̇_CE = 0 exactly) the branch switch is flagged.
    let kinks = m.jacobian(0.0, &y, &mut [0.0; 16]).unwrap();
    assert!(kinks.contains(hill_core::Kinks::BRANCH_SWITCH), "{kinks:?}");
}
