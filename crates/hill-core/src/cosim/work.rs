//! Element work of a co-simulated muscle (issue 13, item 1): the element powers of
//! `energy::mechanical` (`P_CE`, `P_MTC`, `P_SDE`) integrated over each engine step.
//!
//! Inside [`CoupledMuscle::advance`](super::CoupledMuscle::advance) the muscle ODE is
//! solved by Dormand–Prince 5(4) along the step's Hermite path `l_MTC(s)`; every accepted
//! step `[t₀, t₀ + h]` of that solver adds
//!
//! ```text
//! ∫ P dt ≈ h Σᵢ wᵢ P(t₀ + xᵢ h, y_dense(t₀ + xᵢ h))      (3-point Gauss–Legendre)
//! ```
//!
//! with `l_MTC`, `l̇_MTC` from the path and `l_CE`, activation from the step's dense
//! output. The rule is exact for polynomials of degree ≤ 5 in `t` (local error
//! `O(h⁷)`); the dense output is fourth-order accurate, so the ledger follows the
//! muscle ODE's tolerance (`rtol`), not the engine step `dt`. The stored energies are
//! taken in closed form at the reset state and at the end of every engine step, so
//! the balance `W_CE = W_MTC + ΔE_SEE + ΔE_PEE + D_SDE` holds to that tolerance.
//! The integration (steps, states, forces) is the same with and without the ledger.

use crate::arm::ArmError;
use crate::dopri5::{DenseStep, Observation, Stepper};
use crate::energy::mechanical::GAUSS3;
use crate::energy::{ElementPowers, MechanicalWork};
use crate::error::HillError;

use super::{CosimError, MuscleOde};

/// Add the Gauss–Legendre quadrature of the element powers over one accepted `step`.
///
/// # Errors
/// The MTC evaluation's error at a quadrature node, with the node's time.
fn add_step(
    ode: &MuscleOde,
    step: &DenseStep<2>,
    ledger: &mut MechanicalWork,
) -> Result<(), (f64, HillError)> {
    let (t0, h) = (step.t_start(), step.t_end() - step.t_start());
    for (x, w) in GAUSS3 {
        let t = t0 + x * h;
        let (input, out) = ode.evaluate(t, &step.eval(t)).map_err(|e| (t, e))?;
        ledger.add(w * h, &ElementPowers::new(&input, &out));
    }
    Ok(())
}

/// Advance `stepper` to `t_end` like `Stepper::advance_to`, adding every accepted step's
/// element work to `ledger`.
///
/// # Errors
/// [`CosimError::Step`]: the integration failed, or the MTC evaluation at a quadrature
/// node did (with its time).
pub(super) fn advance_with_work(
    stepper: &mut Stepper<MuscleOde, 2>,
    t_end: f64,
    ledger: &mut MechanicalWork,
) -> Result<(), CosimError> {
    let ode = *stepper.system();
    let mut failure = None;
    stepper
        .advance_to_with(t_end, &mut (), |obs| {
            if let (Observation::Step(step), None) = (obs, &failure) {
                failure = add_step(&ode, step, ledger).err();
            }
        })
        .map_err(|e| CosimError::Step(ArmError::from_solve(e)))?;
    match failure {
        Some((t, error)) => Err(CosimError::Step(ArmError::Model { t, error })),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::super::CoupledMuscle;
    use crate::numeric::math;
    use crate::{ActivationDynamics, ActivationModel, ModelVariant, MuscleParams};

    /// Drive a muscle along the prescribed path `l_MTC(t) = l₀ + A sin(2π f t)` (exact
    /// length and velocity at every engine step) and return it.
    fn drive(variant: ModelVariant, activation: ActivationModel, dt: f64) -> CoupledMuscle {
        let m = MuscleParams::flexor_2014().validate().unwrap();
        let dynamics = ActivationDynamics::new(activation);
        let mut c = CoupledMuscle::new(m, variant, dynamics).with_work();
        let (l0, amp, omega) = (0.264, 0.012, 2.0 * core::f64::consts::PI * 2.0);
        let path = |t: f64| (l0 + amp * math::sin(omega * t), amp * omega * math::cos(omega * t));
        let (l, v) = path(0.0);
        c.reset(0.0, l, v, 0.3).unwrap();
        let steps = (1.0 / dt).round() as usize;
        for k in 1..=steps {
            let t = k as f64 * dt;
            // Stimulation switched on and off during the run (held over each step).
            let u = if (0.2..0.6).contains(&t) { 0.9 } else { 0.3 };
            let (l, v) = path(t);
            c.advance(dt, l, v, u).unwrap();
        }
        c
    }

    #[test]
    fn cosim_work_obeys_the_energy_balance() {
        for variant in [ModelVariant::Haeufle2014, ModelVariant::Previous] {
            for activation in [ActivationModel::None, ActivationModel::FirstOrder] {
                let c = drive(variant, activation, 1e-3);
                let w = *c.work().unwrap();
                // Invariant: the damper only dissipates.
                assert!(w.sde >= 0.0, "{variant:?} {activation:?}: D_SDE = {}", w.sde);
                // The path has a net work on the load and the CE does work: a real ledger.
                assert!(w.ce.abs() > 1e-3 && w.mtc.abs() > 1e-4, "{w:?}");
                // Energy balance to the muscle ODE's tolerance (rtol 1e-9): the terms are
                // O(0.1–1 J), so 1e-6 relative of the largest leaves the quadrature and
                // dense-output error (~rtol) a wide margin and still catches a wrong sign
                // or a missed step.
                let scale = w.ce.abs().max(w.mtc.abs()).max(w.sde);
                assert!(w.residual().abs() <= 1e-6 * scale, "{variant:?} {activation:?}: {w:?}");
                // The end energies are those of the final state.
                let e_see = crate::energy::mechanical::e_see(c.muscle(), 0.264 - c.l_ce());
                assert!((w.e_see_end - e_see).abs() <= 1e-12 * e_see.max(1.0));
            }
        }
    }

    #[test]
    fn the_ledger_does_not_change_the_integration_and_is_off_by_default() {
        let m = MuscleParams::flexor_2014().validate().unwrap();
        let mut plain = CoupledMuscle::new(m, ModelVariant::Haeufle2014, Default::default());
        assert!(plain.work().is_none());
        plain.reset(0.0, 0.264, 0.0, 0.3).unwrap();
        let mut tracked = plain.clone().with_work();
        tracked.reset(0.0, 0.264, 0.0, 0.3).unwrap();
        for k in 1..=50 {
            let l = 0.264 + 1e-4 * k as f64;
            plain.advance(1e-3, l, 0.1, 0.6).unwrap();
            tracked.advance(1e-3, l, 0.1, 0.6).unwrap();
        }
        assert_eq!(plain.l_ce(), tracked.l_ce());
        assert_eq!(plain.rhs_evals(), tracked.rhs_evals());
        assert!(plain.work().is_none());
        // Reset starts a new ledger.
        tracked.reset(0.0, 0.264, 0.0, 0.3).unwrap();
        let w = tracked.work().unwrap();
        assert_eq!((w.ce, w.mtc, w.sde, w.residual()), (0.0, 0.0, 0.0, 0.0));
    }
}
