//! The elbow-arm scenario of the paper's section 3 (arm-scenario.md): one flexor and
//! one extensor MTC drive a single-joint elbow, Eq. 20.

use nalgebra::SVector;

use crate::activation::{ActivationModel, FirstOrder, Hatze};
use crate::contraction::{ModelVariant, MtcInput, MtcOutput};
use crate::dopri5::{DenseStep, Event, Observation, Options, SolveError, System, solve};
use crate::error::{Allowed, HillError};
use crate::params::{Muscle, MuscleParams};
use crate::roots::{self, Bracket};

/// Degrees per radian.
const DEG: f64 = 180.0 / core::f64::consts::PI;

/// The scenario's numbers (arm-scenario.md "Field names"); every one a default that may be overridden.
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
    /// `tau_act` (s): first-order activation time constant.
    pub tau_act: f64,
    /// Hatze constants `hatze_m`, `hatze_c`, `hatze_eta`, `hatze_k`, `hatze_q0`, `hatze_nu`.
    pub hatze: Hatze,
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
            hatze: Hatze::KISTEMAKER_2006,
        }
    }
}

impl ArmParams {
    /// The arm-scenario.md field names, in its order: as keys of the `[arm]` section of
    /// a parameter file and as Python keywords (`flex_lmtc`/`ext_lmtc` are 3-element
    /// polynomials, `activation` an [`ActivationModel`] name, the rest scalars).
    pub const KEYS: [&'static str; 17] = [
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
        "hatze_m",
        "hatze_c",
        "hatze_eta",
        "hatze_k",
        "hatze_q0",
        "hatze_nu",
    ];

    /// Names of the scalar fields reachable by [`Self::get_mut`]: the scalar [`Self::KEYS`]
    /// and the polynomial coefficients `flex_lmtc[0]` … `ext_lmtc[2]`.
    pub const NAMES: [&'static str; 20] = [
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
        "hatze_m",
        "hatze_c",
        "hatze_eta",
        "hatze_k",
        "hatze_q0",
        "hatze_nu",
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
            "hatze_m" => &mut self.hatze.m,
            "hatze_c" => &mut self.hatze.c,
            "hatze_eta" => &mut self.hatze.eta,
            "hatze_k" => &mut self.hatze.k,
            "hatze_q0" => &mut self.hatze.q0,
            "hatze_nu" => &mut self.hatze.nu,
            _ => return None,
        })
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

/// One muscle of the arm: validated parameters, path polynomial and stimulation.
#[derive(Debug, Clone, Copy, PartialEq)]
struct ArmMuscle {
    muscle: Muscle,
    lmtc: [f64; 3],
    u: f64,
}

impl ArmMuscle {
    /// `l_MTC(φ)` (m) and `dl_MTC/dφ` (m/rad); the lever arm is `r = −dl_MTC/dφ`.
    fn path(&self, phi: f64) -> (f64, f64) {
        let [c0, c1, c2] = self.lmtc;
        (c0 + c1 * phi + c2 * phi * phi, c1 + 2.0 * c2 * phi)
    }
}

/// What one muscle does at one instant of the arm simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuscleSample {
    /// Activity `q` seen by the muscle (1).
    pub q: f64,
    /// MTC length (m).
    pub l_mtc: f64,
    /// Lever arm `r = −dl_MTC/dφ` (m).
    pub lever_arm: f64,
    /// CE length (m).
    pub l_ce: f64,
    /// The MTC evaluation (forces, `l̇_CE`, branch, flags).
    pub mtc: MtcOutput,
}

impl MuscleSample {
    /// Names of the real-valued series of one muscle, in [`MuscleSample::values`] order
    /// (front ends prefix them `flexor_` / `extensor_`).
    pub const SERIES: [&'static str; 11] = [
        "q",
        "l_mtc",
        "lever_arm",
        "l_ce",
        "dot_l_ce",
        "f_mtc",
        "f_see",
        "f_pee",
        "f_isom",
        "f_ce",
        "f_sde",
    ];

    /// Return the real-valued quantities in [`MuscleSample::SERIES`] order.
    pub fn values(&self) -> [f64; 11] {
        let m = &self.mtc;
        [
            self.q,
            self.l_mtc,
            self.lever_arm,
            self.l_ce,
            m.dot_l_ce,
            m.f_mtc,
            m.f_see,
            m.f_pee,
            m.f_isom,
            m.f_ce,
            m.f_sde,
        ]
    }
}

/// The arm's equations of motion for one model variant, ready for an integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmModel {
    flexor: ArmMuscle,
    extensor: ArmMuscle,
    arm: ArmParams,
    variant: ModelVariant,
}

impl ArmScenario {
    /// Validate every parameter and build the equations of motion for `variant`.
    ///
    /// # Errors
    /// [`HillError::InvalidParameter`] naming the first bad muscle or arm parameter.
    pub fn model(&self, variant: ModelVariant) -> Result<ArmModel, HillError> {
        let a = &self.arm;
        let flexor = self.flexor.validate()?;
        let extensor = self.extensor.validate()?;
        let check = HillError::check_parameter;
        check("I", a.inertia, Allowed::Above(0.0))?;
        check("q_flex", a.q_flex, Allowed::Closed(flexor.params().q_0, 1.0))?;
        check("q_ext", a.q_ext, Allowed::Closed(extensor.params().q_0, 1.0))?;
        check("phi0_deg", a.phi0_deg, Allowed::Finite)?;
        check("phi_des_deg", a.phi_des_deg, Allowed::Finite)?;
        check("reach_tol_deg", a.reach_tol_deg, Allowed::AtLeast(0.0))?;
        check("t_end", a.t_end, Allowed::Above(0.0))?;
        for (name, c) in [("flex_lmtc", a.flex_lmtc), ("ext_lmtc", a.ext_lmtc)] {
            for v in c {
                check(name, v, Allowed::Finite)?;
            }
        }
        match a.activation {
            ActivationModel::None => {}
            ActivationModel::FirstOrder => FirstOrder { tau: a.tau_act }.validate()?,
            ActivationModel::Hatze => a.hatze.validate()?,
        }
        Ok(ArmModel {
            flexor: ArmMuscle { muscle: flexor, lmtc: a.flex_lmtc, u: a.q_flex },
            extensor: ArmMuscle { muscle: extensor, lmtc: a.ext_lmtc, u: a.q_ext },
            arm: *a,
            variant,
        })
    }
}

impl ArmModel {
    /// Return the number of state components: 4, or 6 with activation dynamics.
    pub fn dim(&self) -> usize {
        match self.arm.activation {
            ActivationModel::None => 4,
            _ => 6,
        }
    }

    /// Return the model variant.
    pub fn variant(&self) -> ModelVariant {
        self.variant
    }

    /// Return the arm parameters.
    pub fn arm(&self) -> &ArmParams {
        &self.arm
    }

    /// Return the initial activation state: the resting value (`q_0`, or `γ = 0` for Hatze).
    fn resting_activation(&self, m: &ArmMuscle) -> f64 {
        match self.arm.activation {
            ActivationModel::Hatze => 0.0,
            _ => m.muscle.params().q_0,
        }
    }

    /// Return the activity seen by muscle `m` for activation state `act` at CE length `l_ce`.
    fn activity(&self, m: &ArmMuscle, act: f64, l_ce: f64) -> Result<f64, HillError> {
        match self.arm.activation {
            ActivationModel::None => Ok(m.u),
            ActivationModel::FirstOrder => {
                Ok(FirstOrder { tau: self.arm.tau_act }.activity(act, m.muscle.params().q_0))
            }
            ActivationModel::Hatze => {
                self.arm.hatze.activity(act, l_ce / m.muscle.params().l_ce_opt)
            }
        }
    }

    /// Return the activation state's rate for muscle `m`.
    fn activation_rate(&self, m: &ArmMuscle, act: f64) -> f64 {
        match self.arm.activation {
            ActivationModel::None => 0.0,
            ActivationModel::FirstOrder => FirstOrder { tau: self.arm.tau_act }.rate(m.u, act),
            ActivationModel::Hatze => self.arm.hatze.rate(m.u, act),
        }
    }

    /// Write the initial state into `y` (length [`Self::dim`]): `φ(0) = phi0_deg`, `φ̇(0) = 0`,
    /// each `l_CE(0)` from the static equilibrium at `l_MTC(φ(0))` and that muscle's initial q.
    ///
    /// # Errors
    /// [`HillError::InvalidInput`] if `y` has the wrong length; the equilibrium's errors.
    pub fn initial_state(&self, y: &mut [f64]) -> Result<(), HillError> {
        self.check_len(y.len())?;
        let phi = self.arm.phi0_deg / DEG;
        y[state::PHI] = phi;
        y[state::OMEGA] = 0.0;
        for (m, l_idx, a_idx) in self.muscles() {
            let act = self.resting_activation(m);
            let l_mtc = m.path(phi).0;
            let q_guess = self.activity(m, act, m.muscle.params().l_ce_opt)?;
            let mut l_ce = m.muscle.equilibrium_l_ce(l_mtc, q_guess)?;
            if self.arm.activation == ActivationModel::Hatze {
                // q depends on l_CE: iterate the fixed point q(l_CE) ↔ l_CE(q) to convergence.
                for _ in 0..50 {
                    let next = m.muscle.equilibrium_l_ce(l_mtc, self.activity(m, act, l_ce)?)?;
                    let done = crate::math::abs(next - l_ce) <= 4.0 * f64::EPSILON * l_ce;
                    l_ce = next;
                    if done {
                        break;
                    }
                }
            }
            y[l_idx] = l_ce;
            if self.dim() == 6 {
                y[a_idx] = act;
            }
        }
        Ok(())
    }

    fn muscles(&self) -> [(&ArmMuscle, usize, usize); 2] {
        [
            (&self.flexor, state::L_CE_FLEX, state::ACT_FLEX),
            (&self.extensor, state::L_CE_EXT, state::ACT_EXT),
        ]
    }

    fn check_len(&self, len: usize) -> Result<(), HillError> {
        let dim = self.dim() as f64;
        HillError::check_input("state length", len as f64, Allowed::Closed(dim, dim))?;
        Ok(())
    }

    /// Evaluate one muscle at state `y` (of length [`Self::dim`], not checked here).
    #[inline]
    fn muscle_at(
        &self,
        (m, l_idx, a_idx): (&ArmMuscle, usize, usize),
        y: &[f64],
    ) -> Result<MuscleSample, HillError> {
        let l_ce = y[l_idx];
        let act = if y.len() == 6 { y[a_idx] } else { m.u };
        let q = self.activity(m, act, l_ce)?;
        let (l_mtc, dl_dphi) = m.path(y[state::PHI]);
        let input = MtcInput { l_ce, l_mtc, dot_l_mtc: dl_dphi * y[state::OMEGA], q };
        let mtc = m.muscle.evaluate(self.variant, &input)?;
        Ok(MuscleSample { q, l_mtc, lever_arm: -dl_dphi, l_ce, mtc })
    }

    /// Evaluate both muscles at state `y` (length [`Self::dim`]): flexor first.
    ///
    /// # Errors
    /// The muscle model's input errors (e.g. `l_CE ≥ l_MTC`), a wrong state length.
    pub fn muscle_samples(&self, y: &[f64]) -> Result<[MuscleSample; 2], HillError> {
        self.check_len(y.len())?;
        let [f, e] = self.muscles();
        Ok([self.muscle_at(f, y)?, self.muscle_at(e, y)?])
    }

    /// Write `dy/dt` at `(t, y)` into `dy` (Eq. 20 plus each muscle's `l̇_CE` and activation rate).
    ///
    /// ```text
    /// φ̇' = (r_flex F_flex + r_ext F_ext)/I,  l_CE' = l̇_CE (Eq. 19)
    /// ```
    ///
    /// # Errors
    /// As [`Self::muscle_samples`]; a `dy` of the wrong length.
    pub fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), HillError> {
        self.check_len(y.len())?;
        self.check_len(dy.len())?;
        self.derivatives(y, dy)
    }

    /// [`Self::rhs`] without the length checks (`y` and `dy` have length [`Self::dim`]).
    #[inline]
    fn derivatives(&self, y: &[f64], dy: &mut [f64]) -> Result<(), HillError> {
        let [fm, em] = self.muscles();
        let (f, e) = (self.muscle_at(fm, y)?, self.muscle_at(em, y)?);
        dy[state::PHI] = y[state::OMEGA];
        dy[state::OMEGA] =
            (f.lever_arm * f.mtc.f_mtc + e.lever_arm * e.mtc.f_mtc) / self.arm.inertia;
        dy[state::L_CE_FLEX] = f.mtc.dot_l_ce;
        dy[state::L_CE_EXT] = e.mtc.dot_l_ce;
        if y.len() == 6 {
            dy[state::ACT_FLEX] = self.activation_rate(&self.flexor, y[state::ACT_FLEX]);
            dy[state::ACT_EXT] = self.activation_rate(&self.extensor, y[state::ACT_EXT]);
        }
        Ok(())
    }
}

/// Solver tolerances of one run (scalar, applied to every state component).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances { rtol: 1e-6, atol: 1e-9 }
    }
}

impl Tolerances {
    /// Check the tolerances as the integrator will (finite, ≥ 0, not both zero).
    ///
    /// # Errors
    /// [`HillError::InvalidParameter`] naming `rtol`, `atol` or `rtol + atol`.
    pub fn validate(&self) -> Result<(), HillError> {
        match Options::<1>::new(self.rtol, self.atol).validate::<HillError>() {
            Ok(()) => Ok(()),
            Err(SolveError::InvalidOption { name, value, allowed }) => {
                Err(HillError::InvalidParameter { name, value, allowed })
            }
            Err(_) => Ok(()),
        }
    }
}

/// When the observer of [`ArmModel::simulate`] is called.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SampleTimes<'a> {
    /// At `t = 0` and after every accepted step.
    Steps,
    /// At these times (ascending, within `[0, t_end]`), from the dense output.
    At(&'a [f64]),
}

/// The state of the arm and both muscles at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time (s).
    pub t: f64,
    /// Elbow angle φ (°).
    pub phi_deg: f64,
    /// Angular velocity φ̇ (°/s).
    pub omega_deg_s: f64,
    /// State vector; the first [`ArmModel::dim`] entries are used.
    pub y: [f64; 6],
    /// Flexor, then extensor.
    pub muscles: [MuscleSample; 2],
}

/// The summary of one run (arm-scenario.md "What a run reports").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    /// Model variant simulated.
    pub model: ModelVariant,
    /// First time `φ ≥ φ_des − tol` (s), `None` if never reached.
    pub t_reach_s: Option<f64>,
    /// Peak angular velocity (°/s).
    pub omega_max_deg_s: f64,
    /// Time of the peak angular velocity (s).
    pub t_omega_max_s: f64,
    /// Peak elbow angle (°).
    pub phi_max_deg: f64,
    /// Elbow angle at `t_end` (°).
    pub phi_end_deg: f64,
    /// Right-hand-side evaluations.
    pub rhs_evals: u64,
    /// Accepted steps.
    pub steps_accepted: u64,
    /// Rejected steps.
    pub steps_rejected: u64,
}

/// The value of one [`Summary`] metric.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Metric {
    /// A real number (s, °, °/s).
    Real(f64),
    /// No value (`t_reach_s` when the target is never reached).
    Missing,
    /// A count (rhs calls, steps).
    Count(u64),
}

impl Summary {
    /// Names of the metrics, in [`Summary::metrics`] order: with `model` first, the keys of
    /// the CLI's JSON run object and of Python's `simulate_arm(...).summary`.
    pub const KEYS: [&'static str; 8] = [
        "t_reach_s",
        "omega_max_deg_s",
        "t_omega_max_s",
        "phi_max_deg",
        "phi_end_deg",
        "rhs_evals",
        "steps_accepted",
        "steps_rejected",
    ];

    /// Return whether metric `index` (into [`Summary::KEYS`]) is a [`Metric::Count`]
    /// (the work counters) rather than a real number.
    pub const fn is_count(index: usize) -> bool {
        index >= 5
    }

    /// Return every metric with its name, in [`Summary::KEYS`] order.
    pub fn metrics(&self) -> [(&'static str, Metric); 8] {
        let values = [
            self.t_reach_s.map_or(Metric::Missing, Metric::Real),
            Metric::Real(self.omega_max_deg_s),
            Metric::Real(self.t_omega_max_s),
            Metric::Real(self.phi_max_deg),
            Metric::Real(self.phi_end_deg),
            Metric::Count(self.rhs_evals),
            Metric::Count(self.steps_accepted),
            Metric::Count(self.steps_rejected),
        ];
        core::array::from_fn(|i| (Self::KEYS[i], values[i]))
    }
}

/// The paper's figures for the side-by-side table (section 3): `(model, t_reach (s), ω_max (°/s))`.
pub const PAPER: [(ModelVariant, f64, f64); 2] =
    [(ModelVariant::Haeufle2014, 0.29, 868.0), (ModelVariant::Previous, 0.5, 572.0)];

/// Why a run failed.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum ArmError {
    /// A parameter, tolerance or sample time is invalid (nothing was integrated).
    Setup(HillError),
    /// The muscle model rejected a state during the integration.
    Model {
        /// Time (s).
        t: f64,
        /// The model's error.
        error: HillError,
    },
    /// The integrator failed (step size underflow, step budget, non-finite derivative).
    Integration {
        /// Time (s).
        t: f64,
        /// What went wrong.
        reason: &'static str,
    },
}

impl core::fmt::Display for ArmError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            ArmError::Setup(e) => write!(f, "{e}"),
            ArmError::Model { t, error } => write!(f, "muscle model failed at t = {t} s: {error}"),
            ArmError::Integration { t, reason } => {
                write!(f, "integration failed at t = {t} s: {reason}")
            }
        }
    }
}

impl core::error::Error for ArmError {}

impl From<HillError> for ArmError {
    fn from(e: HillError) -> Self {
        ArmError::Setup(e)
    }
}

impl ArmModel {
    /// Integrate the scenario from 0 to `t_end` with the crate's Dormand–Prince 5(4) and
    /// summarise it; `observer` sees every sample (see [`SampleTimes`]).
    ///
    /// `t_reach`, the peak of `φ̇` and the peak of `φ` are located on the dense output
    /// (zero crossings of `φ − φ_target` and `φ̇` as events, of the interpolated `φ̈`
    /// within each step), so they do not depend on where the steps happen to fall.
    ///
    /// # Errors
    /// [`ArmError::Setup`] for bad tolerances or sample times, otherwise the integration's
    /// error with the time at which it happened.
    pub fn simulate(
        &self,
        tol: Tolerances,
        times: SampleTimes<'_>,
        observer: &mut dyn FnMut(&Sample),
    ) -> Result<Summary, ArmError> {
        if let SampleTimes::At(t_eval) = times {
            self.check_times(t_eval)?;
        }
        match self.dim() {
            4 => self.simulate_n::<4>(tol, times, observer),
            _ => self.simulate_n::<6>(tol, times, observer),
        }
    }

    /// Check that sample times are finite, ascending and within `[0, t_end]`.
    fn check_times(&self, t_eval: &[f64]) -> Result<(), HillError> {
        let mut prev = 0.0;
        for &t in t_eval {
            HillError::check_input("t_eval", t, Allowed::Closed(prev, self.arm.t_end))?;
            prev = t;
        }
        Ok(())
    }

    /// Build the [`Sample`] of state `y` at time `t`.
    fn sample(&self, t: f64, y: &[f64]) -> Result<Sample, HillError> {
        let mut full = [0.0; 6];
        full[..y.len()].copy_from_slice(y);
        Ok(Sample {
            t,
            phi_deg: y[state::PHI] * DEG,
            omega_deg_s: y[state::OMEGA] * DEG,
            y: full,
            muscles: self.muscle_samples(y)?,
        })
    }

    fn simulate_n<const N: usize>(
        &self,
        tol: Tolerances,
        times: SampleTimes<'_>,
        observer: &mut dyn FnMut(&Sample),
    ) -> Result<Summary, ArmError> {
        let mut y0 = SVector::<f64, N>::zeros();
        self.initial_state(y0.as_mut_slice())?;
        let options = Options::new(tol.rtol, tol.atol);
        let phi_target = (self.arm.phi_des_deg - self.arm.reach_tol_deg) / DEG;
        let mut events = (
            Event::new(move |_: &Ode<'_>, _t, y: &SVector<f64, N>| y[state::PHI] - phi_target)
                .rising(),
            Event::new(|_: &Ode<'_>, _t, y: &SVector<f64, N>| y[state::OMEGA]).falling(),
        );
        let mut peaks = Peaks::new(y0[state::PHI], y0[state::OMEGA]);
        let mut sampler = Sampler { model: self, times, next: 0, error: None, observer };
        sampler.start(y0.as_slice());
        let solution =
            solve(Ode { model: self }, 0.0, y0, self.arm.t_end, &options, &mut events, |obs| {
                match obs {
                    Observation::Event(hit) => peaks.event(hit.index, hit.t, hit.y.as_slice()),
                    Observation::Step(step) => {
                        peaks.step(step);
                        sampler.step(step);
                    }
                }
            })
            .map_err(ArmError::from_solve)?;
        if let Some(e) = sampler.error {
            return Err(ArmError::Model { t: e.0, error: e.1 });
        }
        Ok(Summary {
            model: self.variant,
            t_reach_s: peaks.t_reach,
            omega_max_deg_s: peaks.omega_max.1 * DEG,
            t_omega_max_s: peaks.omega_max.0,
            phi_max_deg: peaks.phi_max * DEG,
            phi_end_deg: solution.y[state::PHI] * DEG,
            rhs_evals: solution.stats.nfev,
            steps_accepted: solution.stats.accepted,
            steps_rejected: solution.stats.rejected,
        })
    }
}

/// The arm's ODE as a [`System`] of dimension `N` (4, or 6 with activation dynamics).
struct Ode<'a> {
    model: &'a ArmModel,
}

impl<const N: usize> System<N> for Ode<'_> {
    type Error = HillError;
    fn rhs(&self, _t: f64, y: &SVector<f64, N>, dy: &mut SVector<f64, N>) -> Result<(), HillError> {
        self.model.derivatives(y.as_slice(), dy.as_mut_slice())
    }
}

/// Running extremes and the reach time, from step ends and located events.
struct Peaks {
    t_reach: Option<f64>,
    /// `(t, φ̇)` of the largest `φ̇` so far (rad/s).
    omega_max: (f64, f64),
    /// Largest `φ` so far (rad).
    phi_max: f64,
}

impl Peaks {
    fn new(phi0: f64, omega0: f64) -> Self {
        Peaks { t_reach: None, omega_max: (0.0, omega0), phi_max: phi0 }
    }

    /// Take a state into account (step ends and event points).
    fn point(&mut self, t: f64, y: &[f64]) {
        if y[state::OMEGA] > self.omega_max.1 {
            self.omega_max = (t, y[state::OMEGA]);
        }
        self.phi_max = self.phi_max.max(y[state::PHI]);
    }

    /// Take an accepted step into account: its end, and a maximum of `φ̇` inside it.
    ///
    /// The dense output's derivative equals `φ̈` at both step ends (Hermite), so a sign
    /// change `+ → −` brackets the peak, located by Brent on the interpolant's derivative
    /// — no extra right-hand-side calls.
    fn step<const N: usize>(&mut self, step: &DenseStep<N>) {
        self.point(step.t_end(), step.y_end().as_slice());
        let accel = |t: f64| step.derivative(t)[state::OMEGA];
        let (t0, t1) = (step.t_start(), step.t_end());
        let (a0, a1) = (accel(t0), accel(t1));
        if a0 > 0.0 && a1 <= 0.0 && t1 > t0 {
            let mut g = |t| Ok::<f64, core::convert::Infallible>(accel(t));
            let t = match roots::brent(&mut g, (t0, a0), (t1, a1), t1, 100) {
                Ok(Bracket::Converged { root, .. } | Bracket::Exhausted { root, .. }) => root.0,
                Err(never) => match never {},
            };
            self.point(t, step.eval(t).as_slice());
        }
    }

    /// Event 0 is the target crossing; event 1 a maximum of `φ`.
    fn event(&mut self, index: usize, t: f64, y: &[f64]) {
        if index == 0 && self.t_reach.is_none() {
            self.t_reach = Some(t);
        }
        self.point(t, y);
    }
}

/// Calls the observer at the requested times.
struct Sampler<'a, 'o> {
    model: &'a ArmModel,
    times: SampleTimes<'a>,
    next: usize,
    error: Option<(f64, HillError)>,
    observer: &'o mut dyn FnMut(&Sample),
}

impl Sampler<'_, '_> {
    fn emit(&mut self, t: f64, y: &[f64]) {
        if self.error.is_some() {
            return;
        }
        match self.model.sample(t, y) {
            Ok(s) => (self.observer)(&s),
            Err(e) => self.error = Some((t, e)),
        }
    }

    /// Sample the initial state (always with `Steps`; with `At` for times equal to 0).
    fn start(&mut self, y0: &[f64]) {
        match self.times {
            SampleTimes::Steps => self.emit(0.0, y0),
            SampleTimes::At(ts) => {
                while self.next < ts.len() && ts[self.next] <= 0.0 {
                    self.next += 1;
                    self.emit(0.0, y0);
                }
            }
        }
    }

    fn step<const N: usize>(&mut self, step: &DenseStep<N>) {
        match self.times {
            SampleTimes::Steps => self.emit(step.t_end(), step.y_end().as_slice()),
            SampleTimes::At(ts) => {
                while self.next < ts.len() && ts[self.next] <= step.t_end() {
                    let t = ts[self.next];
                    self.next += 1;
                    let y = if t == step.t_end() { *step.y_end() } else { step.eval(t) };
                    self.emit(t, y.as_slice());
                }
            }
        }
    }
}

impl ArmError {
    fn from_solve(e: SolveError<HillError>) -> Self {
        match e {
            SolveError::System { t, error } => ArmError::Model { t, error },
            SolveError::InvalidOption { name, value, allowed }
            | SolveError::InvalidTime { name, value, allowed } => {
                ArmError::Setup(HillError::InvalidParameter { name, value, allowed })
            }
            SolveError::StepSizeUnderflow { t, .. } => {
                ArmError::Integration { t, reason: "step size underflow" }
            }
            SolveError::StepBudgetExhausted { t, .. } => {
                ArmError::Integration { t, reason: "step budget exhausted" }
            }
            SolveError::NonFiniteState { t, .. } => {
                ArmError::Integration { t, reason: "non-finite state" }
            }
            SolveError::NonFiniteDerivative { t, .. } => {
                ArmError::Integration { t, reason: "non-finite derivative" }
            }
            SolveError::NonFiniteEvent { t, .. } => ArmError::Integration {
                t,
                reason: "non-finite event function (muscle model failed)",
            },
        }
    }
}

/// A run with its samples (needs the `alloc` feature).
#[cfg(feature = "alloc")]
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// The summary.
    pub summary: Summary,
    /// Every sample, in time order.
    pub samples: alloc::vec::Vec<Sample>,
}

#[cfg(feature = "alloc")]
impl ArmModel {
    /// Simulate and collect the samples: every accepted step, or the times `t_eval`.
    ///
    /// # Errors
    /// As [`ArmModel::simulate`].
    pub fn run(&self, tol: Tolerances, t_eval: Option<&[f64]>) -> Result<Run, ArmError> {
        let mut samples = alloc::vec::Vec::new();
        let times = t_eval.map_or(SampleTimes::Steps, SampleTimes::At);
        let summary = self.simulate(tol, times, &mut |s| samples.push(*s))?;
        Ok(Run { summary, samples })
    }
}
