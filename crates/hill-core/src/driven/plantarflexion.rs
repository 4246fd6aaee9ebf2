//! The plantarflexion experiment of Haeufle et al. (2020) (docs/reference/plantarflexion.md): the
//! gastrocnemius medialis (GM) with the authors' `muscle_param_GM_exp`
//! values, driven by the measured ankle angle and EMG for 60 s.
//!
//! ```text
//! l_MTU(t) = l_MTU,ref + r φ(t),  r = −0.064 m,  l_MTU,ref = 0.315 m   (φ in rad)
//! u(t) = gm_norm_MVC saturated to [0.001, 1];  a(0) = u_raw(0)
//! ```
//! The data (4 kHz signals and the ³¹P-MRS energies) are read by `hill-io`.

use super::{DrivenActivation, DrivenModel};
use crate::activation::Umberger;
use crate::contraction::ModelVariant;
use crate::energy::metabolic::{EnergyModel, EnergyParams, muscle_mass};
use crate::error::HillError;
use crate::params::MuscleParams;

/// Fast-twitch fibre fraction `FT` of the GM (1).
pub const FT: f64 = 0.45;
/// Muscle volume (m³).
pub const VOLUME: f64 = 379.89e-6;
/// Optimal CE length `l_CE,opt` (m).
pub const L_CE_OPT: f64 = 0.0574;
/// Pennation angle (deg); enters only the PCSA (hence `F_max` and the mass).
pub const PENNATION_DEG: f64 = 27.0;
/// Muscle tension (N/m²): `F_max = tension · PCSA`.
pub const TENSION: f64 = 0.25e6;
/// Muscle density `ρ` (kg/m³).
pub const RHO: f64 = 1059.7;
/// Reference MTU length `l_MTU,ref` (m), at ankle angle 0.
pub const L_MTU_REF: f64 = 0.315;
/// Lever arm `r` (m): a larger ankle angle shortens the MTU.
pub const LEVER_ARM: f64 = -0.064;
/// Umberger's slow-twitch maximal velocity (`l_CE,opt`/s) used by the `umberger2003` variant.
pub const V_MAX_ST: f64 = 12.0 / 2.5;
/// Umberger's `S` used by the `umberger2003` variant here (1.0 = anaerobic, as `haeufle2020`).
pub const S_UMBERGER: f64 = 1.0;

/// Return the pennation angle in rad.
fn pennation() -> f64 {
    PENNATION_DEG.to_radians()
}

/// Return the GM's muscle parameters (2014 model, `muscle_param_GM_exp`).
///
/// ```text
/// PCSA = volume / l_CE,opt · cos(pennation),  F_max = tension · PCSA (≈ 1474 N)
/// A_rel,0 = 0.1 + 0.4 FT,  B_rel,0 = 12 A_rel,0,  l_SEE,0 = l_MTU,ref − l_CE,opt,  ΔF_SEE,0 = 0.4 F_max
/// ```
pub fn gm_params() -> MuscleParams {
    let pcsa = VOLUME / L_CE_OPT * crate::numeric::math::cos(pennation());
    let f_max = TENSION * pcsa;
    let a_rel0 = 0.1 + 0.4 * FT;
    MuscleParams {
        f_max,
        l_ce_opt: L_CE_OPT,
        delta_w_des: 0.35,
        delta_w_asc: 0.35,
        nu_ce_des: 1.5,
        nu_ce_asc: 3.0,
        a_rel0,
        b_rel0: 12.0 * a_rel0,
        s_e: 2.0,
        f_e: 1.5,
        l_pee0_rel: 0.9,
        nu_pee: 2.5,
        f_pee: 2.0,
        l_see0: L_MTU_REF - L_CE_OPT,
        delta_u_see_nll: 0.0425,
        delta_u_see_l: 0.017,
        delta_f_see0: 0.4 * f_max,
        d_se: 0.3,
        r_se: 0.01,
        q_0: 0.001,
    }
}

/// Return the GM's mass `ρ · volume · cos(pennation)` (kg, ≈ 0.35869).
pub fn gm_mass() -> f64 {
    muscle_mass(RHO, VOLUME, pennation())
}

/// Return the GM's energy parameters for `model` (docs/reference/energy.md#energy-parameters).
pub fn gm_energy(model: EnergyModel) -> EnergyParams {
    match model {
        EnergyModel::Haeufle2020 => EnergyParams::haeufle2020(FT, gm_mass()),
        EnergyModel::Umberger2003 => {
            EnergyParams::umberger2003(FT, V_MAX_ST, S_UMBERGER, gm_mass())
        }
    }
}

/// Return the experiment's model: GM, 2014 model, Umberger activation, energy `model`.
///
/// # Errors
/// None for the built-in values; the parameter check's error otherwise.
pub fn model(energy: EnergyModel) -> Result<DrivenModel, HillError> {
    Ok(DrivenModel {
        muscle: gm_params().validate()?,
        variant: ModelVariant::Haeufle2014,
        activation: DrivenActivation::Umberger(Umberger::from_fast_twitch(FT)),
        energy: Some(gm_energy(energy)),
    })
}

/// Return `l_MTU` (m) at ankle angle `angle_deg` (deg).
pub fn l_mtu(angle_deg: f64) -> f64 {
    super::mtc_length_from_angle(L_MTU_REF, LEVER_ARM, angle_deg.to_radians())
}

/// Output spacing of the experiment's runs: every 40th sample of the 4 kHz input (10 ms),
/// which contains every measurement time (1.96 s + 5 s k).
pub const OUTPUT_EVERY: usize = 40;

/// One row of the comparison with the ³¹P-MRS energies (J/kg).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ComparisonRow {
    /// Measurement time (s).
    pub t: f64,
    /// Measured energy (J/kg).
    pub measured: f64,
    /// Predicted energy `E(t)` (J/kg).
    pub predicted: f64,
    /// Measured energy minus its value at the first measurement time (J/kg).
    pub measured_rel: f64,
    /// Predicted energy minus its value at the first measurement time (J/kg).
    pub predicted_rel: f64,
}

/// Return the predicted energy at `t` (J/kg), linear between the two samples around it.
///
/// `samples` must be in time order and cover `t`; outside they are clamped to the ends.
pub fn energy_at(samples: &[super::DrivenSample], t: f64) -> f64 {
    let k = samples.partition_point(|s| s.t < t);
    match (k.checked_sub(1).and_then(|i| samples.get(i)), samples.get(k)) {
        (Some(a), Some(b)) if b.t > a.t => {
            a.energy + (b.energy - a.energy) * (t - a.t) / (b.t - a.t)
        }
        (_, Some(b)) => b.energy,
        (Some(a), None) => a.energy,
        (None, None) => f64::NAN,
    }
}

/// Compare predicted with measured energies `(t, E)`; relative values are taken against the
/// first measurement (1.96 s).
#[cfg(feature = "alloc")]
pub fn compare(
    samples: &[super::DrivenSample],
    measured: &[(f64, f64)],
) -> alloc::vec::Vec<ComparisonRow> {
    let Some(&(t0, e0)) = measured.first() else { return alloc::vec::Vec::new() };
    let p0 = energy_at(samples, t0);
    measured
        .iter()
        .map(|&(t, e)| {
            let p = energy_at(samples, t);
            ComparisonRow {
                t,
                measured: e,
                predicted: p,
                measured_rel: e - e0,
                predicted_rel: p - p0,
            }
        })
        .collect()
}
