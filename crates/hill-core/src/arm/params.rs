//! The arm scenario's configuration (docs/reference/arm-scenario.md#arm-field-names): the arm's
//! numbers ([`ArmParams`]: inertia, stimulations, muscle paths, initial and target angle, end time,
//! activation dynamics), the full [`ArmScenario`] with both muscles' parameters, and the index of
//! each component of the state vector ([`state`]).

use crate::activation::{
    ActivationDynamics, ActivationModel, FirstOrder, Hatze, Millard, Umberger,
};
use crate::params::MuscleParams;

/// The scenario's numbers (docs/reference/arm-scenario.md#arm-field-names); every one a default
/// that may be overridden.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmParams {
    /// `I` (kg·m²): forearm and hand inertia about the elbow.
    pub inertia: f64,
    /// `q_flex` (1): flexor activity (stimulation `u` with activation dynamics on).
    pub q_flex: f64,
    /// `q_ext` (1): extensor activity (stimulation `u` with activation dynamics on).
    pub q_ext: f64,
    /// `phi0_deg` (°): initial elbow angle.
    pub phi0_deg: f64,
    /// `phi_des_deg` (°): desired elbow angle.
    pub phi_des_deg: f64,
    /// `reach_tol_deg` (°): the target counts as reached at `φ ≥ φ_des − tol`.
    pub reach_tol_deg: f64,
    /// `t_end` (s): simulated time.
    pub t_end: f64,
    /// `flex_lmtc` (m): flexor `l_MTC(φ)` polynomial coefficients in powers of φ (rad).
    pub flex_lmtc: [f64; 3],
    /// `ext_lmtc` (m): extensor `l_MTC(φ)` polynomial coefficients in powers of φ (rad).
    pub ext_lmtc: [f64; 3],
    /// `activation`: activation dynamics.
    pub activation: ActivationModel,
    /// `tau_act` (s): first-order activation time constant (and MuJoCo's muscle activation
    /// time constant with `activation = "millard"`).
    pub tau_act: f64,
    /// `tau_deact` (s): deactivation time constant of `activation = "millard"`.
    pub tau_deact: f64,
    /// Hatze constants `hatze_m`, `hatze_c`, `hatze_eta`, `hatze_k`, `hatze_q0`, `hatze_nu`.
    pub hatze: Hatze,
    /// Umberger/He constants `umberger_c1`, `umberger_c2` (1/s); default:
    /// docs/reference/energy.md#umberger-activation's values for 45 % fast-twitch fibres.
    pub umberger: Umberger,
    /// `geometry`: how `l_MTC(φ)` is defined ([`Geometry::Polynomials`] by default).
    pub geometry: Geometry,
    /// `a_e` (m): distance of the extensor origin behind the hinge on the upper arm,
    /// used by [`Geometry::Sites`] (docs/reference/site-elbow.md).
    pub a_e: f64,
}

/// How the scenario defines the muscles' lengths `l_MTC(φ)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Geometry {
    /// docs/reference/arm-scenario.md#arm-mechanics: the polynomials `flex_lmtc`, `ext_lmtc` (the
    /// paper's arm).
    #[default]
    Polynomials,
    /// docs/reference/site-elbow.md: straight lines between attachment points ([`sites`]), the
    /// elbow a multibody engine can express (MuJoCo sites, rapier body points).
    Sites,
}

impl Geometry {
    /// Every geometry, in declaration order.
    pub const ALL: [Geometry; 2] = [Geometry::Polynomials, Geometry::Sites];

    /// Return the name used by files and front ends (`polynomials`, `sites`).
    pub const fn name(self) -> &'static str {
        match self {
            Geometry::Polynomials => "polynomials",
            Geometry::Sites => "sites",
        }
    }

    /// Parse a name as returned by [`Self::name`].
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|g| g.name() == name)
    }
}

/// The attachment points of docs/reference/site-elbow.md#frame-and-attachment-points along the x
/// axis of their body (m): the upper arm lies along −x, the forearm along +x at φ = 0, the hinge at
/// the origin.
pub mod sites {
    /// Flexor origin on the upper arm: `(−FLEXOR_ORIGIN, 0, 0)` (m).
    pub const FLEXOR_ORIGIN: f64 = 0.25;
    /// Flexor insertion on the forearm: `(FLEXOR_INSERTION, 0, 0)` (m).
    pub const FLEXOR_INSERTION: f64 = 0.03;
    /// Extensor insertion on the forearm, behind the hinge (olecranon) (m).
    pub const EXTENSOR_INSERTION: f64 = -0.025;
    /// Default extensor origin distance `a_e` (m): static equilibrium near φ ≈ 135°.
    pub const A_E: f64 = 0.2655;
}

impl Default for ArmParams {
    fn default() -> Self {
        ArmParams {
            inertia: 0.05,
            q_flex: 0.66,
            q_ext: 0.12,
            phi0_deg: 45.0,
            phi_des_deg: 135.0,
            reach_tol_deg: 1.0,
            t_end: 1.0,
            flex_lmtc: [0.286, -0.014, -0.00396],
            ext_lmtc: [0.2260, 0.025, 0.0],
            activation: ActivationModel::None,
            tau_act: 0.01,
            tau_deact: 0.04,
            hatze: Hatze::KISTEMAKER_2006,
            umberger: Umberger::from_fast_twitch(0.45),
            geometry: Geometry::Polynomials,
            a_e: sites::A_E,
        }
    }
}

impl ArmParams {
    /// The field names of docs/reference/arm-scenario.md#arm-field-names, in its order: as keys of
    /// the `[arm]` section of a parameter file and as Python keywords (`flex_lmtc`/`ext_lmtc` are
    /// 3-element polynomials, `activation` an [`ActivationModel`] name, the rest scalars).
    pub const KEYS: [&'static str; 22] = [
        "I",
        "q_flex",
        "q_ext",
        "phi0_deg",
        "phi_des_deg",
        "reach_tol_deg",
        "t_end",
        "flex_lmtc",
        "ext_lmtc",
        "activation",
        "tau_act",
        "tau_deact",
        "hatze_m",
        "hatze_c",
        "hatze_eta",
        "hatze_k",
        "hatze_q0",
        "hatze_nu",
        "umberger_c1",
        "umberger_c2",
        "geometry",
        "a_e",
    ];

    /// Names of the scalar fields reachable by [`Self::get_mut`]: the scalar [`Self::KEYS`]
    /// and the polynomial coefficients `flex_lmtc[0]` … `ext_lmtc[2]`.
    pub const NAMES: [&'static str; 24] = [
        "I",
        "q_flex",
        "q_ext",
        "phi0_deg",
        "phi_des_deg",
        "reach_tol_deg",
        "t_end",
        "flex_lmtc[0]",
        "flex_lmtc[1]",
        "flex_lmtc[2]",
        "ext_lmtc[0]",
        "ext_lmtc[1]",
        "ext_lmtc[2]",
        "tau_act",
        "tau_deact",
        "hatze_m",
        "hatze_c",
        "hatze_eta",
        "hatze_k",
        "hatze_q0",
        "hatze_nu",
        "umberger_c1",
        "umberger_c2",
        "a_e",
    ];

    /// Return a mutable reference to the scalar field named `name` (one of [`Self::NAMES`]).
    pub fn get_mut(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "I" => &mut self.inertia,
            "q_flex" => &mut self.q_flex,
            "q_ext" => &mut self.q_ext,
            "phi0_deg" => &mut self.phi0_deg,
            "phi_des_deg" => &mut self.phi_des_deg,
            "reach_tol_deg" => &mut self.reach_tol_deg,
            "t_end" => &mut self.t_end,
            "flex_lmtc[0]" => &mut self.flex_lmtc[0],
            "flex_lmtc[1]" => &mut self.flex_lmtc[1],
            "flex_lmtc[2]" => &mut self.flex_lmtc[2],
            "ext_lmtc[0]" => &mut self.ext_lmtc[0],
            "ext_lmtc[1]" => &mut self.ext_lmtc[1],
            "ext_lmtc[2]" => &mut self.ext_lmtc[2],
            "tau_act" => &mut self.tau_act,
            "tau_deact" => &mut self.tau_deact,
            "hatze_m" => &mut self.hatze.m,
            "hatze_c" => &mut self.hatze.c,
            "hatze_eta" => &mut self.hatze.eta,
            "hatze_k" => &mut self.hatze.k,
            "hatze_q0" => &mut self.hatze.q0,
            "hatze_nu" => &mut self.hatze.nu,
            "umberger_c1" => &mut self.umberger.c1,
            "umberger_c2" => &mut self.umberger.c2,
            "a_e" => &mut self.a_e,
            _ => return None,
        })
    }

    /// Return the activation dynamics with this scenario's constants.
    pub fn activation_dynamics(&self) -> ActivationDynamics {
        ActivationDynamics {
            model: self.activation,
            first_order: FirstOrder { tau: self.tau_act },
            hatze: self.hatze,
            umberger: self.umberger,
            millard: Millard { tau_act: self.tau_act, tau_deact: self.tau_deact, smoothing: 0.0 },
        }
    }

    /// Return the value of the scalar field named `name`.
    pub fn get(&self, name: &str) -> Option<f64> {
        let mut copy = *self;
        copy.get_mut(name).map(|v| *v)
    }
}

/// The full scenario: both muscles' parameters and the arm's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmScenario {
    /// Flexor parameters (default [`MuscleParams::flexor_2014`]).
    pub flexor: MuscleParams,
    /// Extensor parameters (default [`MuscleParams::extensor_2014`]).
    pub extensor: MuscleParams,
    /// Arm, activity and activation parameters.
    pub arm: ArmParams,
}

impl Default for ArmScenario {
    fn default() -> Self {
        ArmScenario {
            flexor: MuscleParams::flexor_2014(),
            extensor: MuscleParams::extensor_2014(),
            arm: ArmParams::default(),
        }
    }
}

/// Index of each state component in `y = [φ, φ̇, l_CE,flex, l_CE,ext, (act_flex, act_ext)]`.
pub mod state {
    /// Elbow angle φ (rad).
    pub const PHI: usize = 0;
    /// Angular velocity φ̇ (rad/s).
    pub const OMEGA: usize = 1;
    /// Flexor CE length (m).
    pub const L_CE_FLEX: usize = 2;
    /// Extensor CE length (m).
    pub const L_CE_EXT: usize = 3;
    /// Flexor activation state (q or γ), present with activation dynamics.
    pub const ACT_FLEX: usize = 4;
    /// Extensor activation state.
    pub const ACT_EXT: usize = 5;
}
