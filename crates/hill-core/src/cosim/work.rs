//! Element work of co-simulated muscles: the element powers of `energy::mechanical`
//! (`P_CE`, `P_MTC`, `P_SDE`) integrated over each engine step by the trapezoidal rule
//! from the evaluations at both ends of the step,
//!
//! ```text
//! ∫ P dt ≈ dt (P(t) + P(t + dt))/2
//! ```
//!
//! second order like the bank's scheme. The stored energies are taken in closed form at
//! the reset state and at the end of every engine step, so the balance
//! `W_CE = W_MTC + ΔE_SEE + ΔE_PEE + D_SDE` holds to `O(dt²)`: the residual is the
//! quadrature's error on the rates of the stored energies. What no ledger of the muscle can
//! see is the force hold: the engine applies `F_MTC(t)` over the whole step, so the work the
//! bodies receive differs from `W_MTC` at first order in `dt`.

use crate::energy::{ElementPowers, MechanicalWork};

/// Add one engine step of length `dt` (s) with the powers `start` and `end` at its ends.
pub(super) fn add_step(
    w: &mut MechanicalWork,
    dt: f64,
    start: &ElementPowers,
    end: &ElementPowers,
) {
    w.add(0.5 * dt, start);
    w.add(0.5 * dt, end);
}

#[cfg(test)]
mod tests {
    use super::super::CoupledSet;
    use crate::bank::MuscleBank;
    use crate::numeric::math;
    use crate::{ActivationDynamics, ActivationModel, ModelVariant, MuscleParams};

    /// Drive a muscle along the prescribed path `l_MTC(t) = l₀ + A sin(2π f t)` (exact
    /// length and velocity at every engine step) and return it.
    fn drive(variant: ModelVariant, activation: ActivationModel, dt: f64) -> CoupledSet {
        let m = MuscleParams::flexor_2014().validate().unwrap();
        let bank = MuscleBank::new(variant, &[m], &[ActivationDynamics::new(activation)]).unwrap();
        let mut c = CoupledSet::new(bank).with_work();
        let (l0, amp, omega) = (0.264, 0.012, 2.0 * core::f64::consts::PI * 2.0);
        let path = |t: f64| (l0 + amp * math::sin(omega * t), amp * omega * math::cos(omega * t));
        let (l, v) = path(0.0);
        c.reset(0.0, &[l], &[v], &[0.3]).unwrap();
        let steps = (1.0 / dt).round() as usize;
        for k in 1..=steps {
            let t = k as f64 * dt;
            // Stimulation switched on and off during the run (held over each step).
            let u = if (0.2..0.6).contains(&t) { 0.9 } else { 0.3 };
            let (l, v) = path(t);
            c.advance(dt, &[l], &[v], &[u]).unwrap();
        }
        c
    }

    #[test]
    fn cosim_work_obeys_the_energy_balance_at_second_order() {
        for variant in [ModelVariant::Haeufle2014, ModelVariant::Previous] {
            for activation in [ActivationModel::None, ActivationModel::FirstOrder] {
                let (coarse, fine) =
                    (drive(variant, activation, 1e-3), drive(variant, activation, 2.5e-4));
                let (w, w_fine) = (*coarse.work(0).unwrap(), *fine.work(0).unwrap());
                // Invariant: the damper only dissipates.
                assert!(w.sde >= 0.0, "{variant:?} {activation:?}: D_SDE = {}", w.sde);
                // The path has a net work on the load and the CE does work: a real ledger.
                assert!(w.ce.abs() > 1e-3 && w.mtc.abs() > 1e-4, "{w:?}");
                // The balance's residual is the trapezoid's O(dt²) error on the stored
                // energies' rates (the terms are O(1–30 J), the residual 3 % of them at 1 ms
                // on this stiff, fast path, 0.03 % at 0.1 ms); a quarter of the step makes it
                // about 16× smaller (≥ 12×: second order).
                let scale = w.ce.abs().max(w.mtc.abs()).max(w.sde);
                assert!(w.residual().abs() <= 5e-2 * scale, "{variant:?} {activation:?}: {w:?}");
                assert!(
                    w_fine.residual().abs() * 12.0 <= w.residual().abs() + 1e-12 * scale,
                    "{variant:?} {activation:?}: {} vs {}",
                    w.residual(),
                    w_fine.residual()
                );
                // The end energies are those of the final state.
                let e_see = crate::energy::mechanical::e_see(
                    coarse.bank().muscle(0).0,
                    0.264 - coarse.l_ce()[0],
                );
                assert!((w.e_see_end - e_see).abs() <= 1e-12 * e_see.max(1.0));
            }
        }
    }

    #[test]
    fn the_ledger_does_not_change_the_integration_and_is_off_by_default() {
        let m = MuscleParams::flexor_2014().validate().unwrap();
        let bank = MuscleBank::new(ModelVariant::Haeufle2014, &[m], &[Default::default()]).unwrap();
        let mut plain = CoupledSet::new(bank);
        assert!(plain.work(0).is_none());
        plain.reset(0.0, &[0.264], &[0.0], &[0.3]).unwrap();
        let mut tracked = plain.clone().with_work();
        tracked.reset(0.0, &[0.264], &[0.0], &[0.3]).unwrap();
        for k in 1..=50 {
            let l = 0.264 + 1e-4 * k as f64;
            plain.advance(1e-3, &[l], &[0.1], &[0.6]).unwrap();
            tracked.advance(1e-3, &[l], &[0.1], &[0.6]).unwrap();
        }
        assert_eq!(plain.l_ce(), tracked.l_ce());
        assert!(plain.work(0).is_none());
        // Reset starts a new ledger.
        tracked.reset(0.0, &[0.264], &[0.0], &[0.3]).unwrap();
        let w = tracked.work(0).unwrap();
        assert_eq!((w.ce, w.mtc, w.sde, w.residual()), (0.0, 0.0, 0.0, 0.0));
    }
}
