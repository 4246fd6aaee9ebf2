//! Mechanical power and work of each element of the MTC.
//!
//! The elements of Eq. 1 exchange power at the two velocities of the model,
//! `l̇_CE` and `l̇_SEE = l̇_MTC − l̇_CE` (the SEE and the SDE sit side by side
//! between the CE–PEE node and the MTC's end; `l_SEE = l_MTC − l_CE` for a CE
//! shorter than the MTC, which every evaluation checks):
//!
//! ```text
//! P_CE  = −F_CE  · l̇_CE            (W) power the CE delivers (> 0 while it shortens)
//! P_PEE = F_PEE  · l̇_CE  = dE_PEE/dt (W) rate of PEE stored energy
//! P_SEE = F_SEE  · l̇_SEE = dE_SEE/dt (W) rate of SEE stored energy
//! P_SDE = F_SDE  · l̇_SEE ≥ 0         (W) dissipated by the serial damper, Eq. 13
//! P_MTC = −F_MTC · l̇_MTC            (W) power the MTC delivers to its load
//! ```
//!
//! With the force balance `F_CE + F_PEE = F_SEE + F_SDE = F_MTC` (Eq. 1) these obey
//! `P_CE = P_MTC + P_PEE + P_SEE + P_SDE` at every state: the work the CE does
//! goes to the load, into the springs, or into heat in the damper. The stored
//! energies are the integrals of Eq. 12 and Eq. 14 in closed form, so the
//! balance can be checked along a simulation against integrated powers.

use crate::contraction::{MtcInput, MtcOutput};
use crate::numeric::math;
use crate::params::Muscle;

/// Return the energy stored in the PEE at CE length `l_ce` (J), the integral of Eq. 12.
///
/// ```text
/// E_PEE = K_PEE (l_CE − l_PEE,0)^(ν_PEE+1) / (ν_PEE + 1)   for l_CE > l_PEE,0, else 0
/// ```
pub fn e_pee(m: &Muscle, l_ce: f64) -> f64 {
    let stretch = l_ce - m.l_pee0();
    if stretch <= 0.0 {
        return 0.0;
    }
    let nu = m.params().nu_pee;
    m.k_pee() * math::powf(stretch, nu + 1.0) / (nu + 1.0)
}

/// Return the energy stored in the SEE at length `l_see` (J), the integral of Eq. 14.
///
/// ```text
/// E_SEE = K_SEE,nl (l_SEE − l_SEE,0)^(ν_SEE+1) / (ν_SEE + 1)        l_SEE,0 < l_SEE < l_SEE,nll
/// E_SEE = E_SEE(l_SEE,nll) + ΔF_SEE,0 x + K_SEE,l x² / 2,  x = l_SEE − l_SEE,nll    l_SEE ≥ l_SEE,nll
/// ```
/// and 0 for a slack tendon (`l_SEE ≤ l_SEE,0`).
pub fn e_see(m: &Muscle, l_see: f64) -> f64 {
    let p = m.params();
    let nu = m.nu_see();
    let power_law = |x: f64| m.k_see_nl() * math::powf(x, nu + 1.0) / (nu + 1.0);
    if l_see <= p.l_see0 {
        0.0
    } else if l_see < m.l_see_nll() {
        power_law(l_see - p.l_see0)
    } else {
        let x = l_see - m.l_see_nll();
        power_law(m.l_see_nll() - p.l_see0) + p.delta_f_see0 * x + 0.5 * m.k_see_l() * x * x
    }
}

/// The mechanical power of every element at one state (W); see the module text for signs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ElementPowers {
    /// `P_CE = −F_CE l̇_CE` (W): power delivered by the contractile element.
    pub ce: f64,
    /// `P_PEE = F_PEE l̇_CE` (W): rate of change of the PEE's stored energy.
    pub pee: f64,
    /// `P_SEE = F_SEE (l̇_MTC − l̇_CE)` (W): rate of change of the SEE's stored energy.
    pub see: f64,
    /// `P_SDE = F_SDE (l̇_MTC − l̇_CE)` (W): power dissipated in the serial damper (≥ 0).
    pub sde: f64,
    /// `P_MTC = −F_MTC l̇_MTC` (W): power delivered by the whole MTC.
    pub mtc: f64,
}

impl ElementPowers {
    /// Compute the element powers of one evaluation `out` at `input`.
    pub fn new(input: &MtcInput, out: &MtcOutput) -> Self {
        let dot_l_see = input.dot_l_mtc - out.dot_l_ce;
        ElementPowers {
            ce: -out.f_ce * out.dot_l_ce,
            pee: out.f_pee * out.dot_l_ce,
            see: out.f_see * dot_l_see,
            sde: out.f_sde * dot_l_see,
            mtc: -out.f_mtc * input.dot_l_mtc,
        }
    }

    /// Return `P_CE − (P_MTC + P_PEE + P_SEE + P_SDE)` (W), zero up to round-off by Eq. 1.
    pub fn imbalance(&self) -> f64 {
        self.ce - (self.mtc + self.pee + self.see + self.sde)
    }
}

/// Mechanical work of every element accumulated over a simulation (J).
///
/// The path integrals of [`ElementPowers`] (`ce`, `mtc`, `sde`) and the stored
/// energies at the start and the end (closed form, [`e_see`], [`e_pee`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MechanicalWork {
    /// `W_CE = ∫ P_CE dt` (J): work done by the CE.
    pub ce: f64,
    /// `W_MTC = ∫ P_MTC dt` (J): work done by the MTC on its load.
    pub mtc: f64,
    /// `D_SDE = ∫ P_SDE dt` (J): energy dissipated in the serial damper (≥ 0).
    pub sde: f64,
    /// `E_SEE` at the start (J).
    pub e_see_start: f64,
    /// `E_SEE` at the end (J).
    pub e_see_end: f64,
    /// `E_PEE` at the start (J).
    pub e_pee_start: f64,
    /// `E_PEE` at the end (J).
    pub e_pee_end: f64,
}

impl MechanicalWork {
    /// Start a ledger at CE length `l_ce` and MTC length `l_mtc` (all works zero).
    pub fn start(m: &Muscle, l_ce: f64, l_mtc: f64) -> Self {
        let (e_see, e_pee) = (e_see(m, l_mtc - l_ce), e_pee(m, l_ce));
        MechanicalWork {
            e_see_start: e_see,
            e_see_end: e_see,
            e_pee_start: e_pee,
            e_pee_end: e_pee,
            ..Self::default()
        }
    }

    /// Record the stored energies at the current end state.
    pub fn set_end(&mut self, m: &Muscle, l_ce: f64, l_mtc: f64) {
        self.e_see_end = e_see(m, l_mtc - l_ce);
        self.e_pee_end = e_pee(m, l_ce);
    }

    /// Add `weight · P` (J) of the element powers `p` (W) to the path integrals: one node
    /// of a quadrature rule, `weight` (s) being the node's weight times the interval.
    #[inline]
    pub fn add(&mut self, weight: f64, p: &ElementPowers) {
        self.ce += weight * p.ce;
        self.mtc += weight * p.mtc;
        self.sde += weight * p.sde;
    }

    /// Names of [`Self::terms`], as the front ends print them (`w_ce`, …; all in J).
    pub const TERMS: [&'static str; 6] = ["w_ce", "w_mtc", "d_sde", "de_see", "de_pee", "residual"];

    /// Return the terms of the energy balance (J): `[W_CE, W_MTC, D_SDE, ΔE_SEE, ΔE_PEE,
    /// residual]`, named by [`Self::TERMS`].
    pub fn terms(&self) -> [f64; 6] {
        [self.ce, self.mtc, self.sde, self.delta_e_see(), self.delta_e_pee(), self.residual()]
    }

    /// Return the change of the SEE's stored energy `E_SEE,end − E_SEE,start` (J).
    pub fn delta_e_see(&self) -> f64 {
        self.e_see_end - self.e_see_start
    }

    /// Return the change of the PEE's stored energy `E_PEE,end − E_PEE,start` (J).
    pub fn delta_e_pee(&self) -> f64 {
        self.e_pee_end - self.e_pee_start
    }

    /// Return `W_CE − (W_MTC + ΔE_SEE + ΔE_PEE + D_SDE)` (J): zero for an exact integration.
    pub fn residual(&self) -> f64 {
        self.ce - (self.mtc + self.delta_e_see() + self.delta_e_pee() + self.sde)
    }
}

/// Nodes (on `[0, 1]`) and weights of 3-point Gauss–Legendre quadrature, exact for
/// polynomials of degree ≤ 5; the work ledgers apply it to the element powers on each
/// accepted step's dense output (`∫ P dt ≈ h Σ wᵢ P(t₀ + xᵢ h)`).
pub const GAUSS3: [(f64, f64); 3] = [
    (0.5 - 0.387_298_334_620_741_7, 5.0 / 18.0),
    (0.5, 8.0 / 18.0),
    (0.5 + 0.387_298_334_620_741_7, 5.0 / 18.0),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{MuscleParams, parallel_elastic, serial_elastic};

    /// Central difference of `f` at `x` with step `h`.
    fn slope(f: impl Fn(f64) -> f64, x: f64, h: f64) -> f64 {
        (f(x + h) - f(x - h)) / (2.0 * h)
    }

    #[test]
    fn stored_energies_are_the_integrals_of_the_forces() {
        let m = MuscleParams::flexor_2014().validate().unwrap();
        let p = *m.params();
        // dE/dl = F on each piece, away from the piece boundaries (independent of the closed form's algebra).
        for i in 1..40 {
            let l_ce = m.l_pee0() + i as f64 * 1e-3;
            let d = slope(|l| e_pee(&m, l), l_ce, 1e-7);
            let f = parallel_elastic::force(&m, l_ce);
            assert!((d - f).abs() <= 1e-6 * f.max(1.0), "{l_ce}: {d} vs {f}");
        }
        for i in 1..60 {
            let l_see = p.l_see0 * (1.0 + i as f64 * 1.5e-3);
            let d = slope(|l| e_see(&m, l), l_see, 1e-8);
            let f = serial_elastic::force(&m, l_see);
            assert!((d - f).abs() <= 1e-5 * f.max(1.0), "{l_see}: {d} vs {f}");
        }
        // Continuity at l_SEE,nll and zero when slack.
        let nll = m.l_see_nll();
        assert!((e_see(&m, nll * (1.0 + 1e-12)) - e_see(&m, nll * (1.0 - 1e-12))).abs() < 1e-9);
        assert_eq!(e_see(&m, p.l_see0), 0.0);
        assert_eq!(e_pee(&m, 0.5 * m.l_pee0()), 0.0);
        // Linear-part energy by hand: F rises linearly from ΔF_SEE,0, so the extra energy over
        // x is the trapezoid ΔF_SEE,0 x + K_l x²/2.
        let x = 2e-3;
        let trapezoid = 0.5 * (p.delta_f_see0 + serial_elastic::force(&m, nll + x)) * x;
        assert!((e_see(&m, nll + x) - e_see(&m, nll) - trapezoid).abs() < 1e-9);
    }

    #[test]
    fn element_powers_balance_at_any_state() {
        let m = MuscleParams::flexor_2014().validate().unwrap();
        for (l_mtc, dot_l_mtc, q) in [(0.264, 0.3, 0.5), (0.27, -0.4, 0.9), (0.26, 0.0, 0.2)] {
            let l_ce = m.equilibrium_l_ce(l_mtc, q).unwrap() * 0.99;
            let input = MtcInput { l_ce, l_mtc, dot_l_mtc, q };
            let out = m.evaluate(crate::ModelVariant::Haeufle2014, &input).unwrap();
            let p = ElementPowers::new(&input, &out);
            assert!(p.imbalance().abs() <= 1e-9 * (p.ce.abs() + p.mtc.abs() + 1.0), "{p:?}");
            assert!(p.sde >= 0.0);
        }
    }
}
