//! What a run reports (docs/reference/arm-scenario.md#arm-outputs): the [`Summary`] (reach
//! time, peak angular velocity and angle, final angle, work counters) with its metrics
//! for tables, the paper's figures ([`PAPER`]) and why a run failed ([`SimulationError`]).

use crate::contraction::{Flags, ModelVariant};

/// The summary of one run (docs/reference/arm-scenario.md#arm-outputs).
///
/// With the `serde` feature it serializes with its field names (the [`Summary::KEYS`],
/// `model` as its name, a never-reached `t_reach_s` as `null`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Summary {
    /// Model variant simulated.
    pub model: ModelVariant,
    /// First time `φ ≥ φ_des − tol` (s), `None` if never reached; `0` when the arm starts
    /// at or past the target (`phi0_deg ≥ phi_des_deg − reach_tol_deg`).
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
    /// Rejected steps (error estimate above the tolerance).
    pub steps_rejected: u64,
    /// Trial steps retried at a quarter size because a stage left the muscle model's
    /// domain (the integrator's `Stats::stage_retries`).
    pub stage_retries: u64,
    /// Union of the flexor's [`Flags`] over every muscle evaluation of the integration:
    /// each right-hand-side call, i.e. every Runge–Kutta stage of accepted and rejected
    /// trial steps and the initial-step probe (not the evaluations made for samples).
    pub flexor_flags: Flags,
    /// Union of the extensor's [`Flags`], as [`Self::flexor_flags`].
    pub extensor_flags: Flags,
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
    /// A set of flags (shown as the list of their names).
    Flags(Flags),
}

impl Summary {
    /// Names of the metrics, in [`Summary::metrics`] order: with `model` first, the keys of
    /// the CLI's JSON run object and of Python's `simulate_arm(...).summary`.
    pub const KEYS: [&'static str; 11] = [
        "t_reach_s",
        "omega_max_deg_s",
        "t_omega_max_s",
        "phi_max_deg",
        "phi_end_deg",
        "rhs_evals",
        "steps_accepted",
        "steps_rejected",
        "stage_retries",
        "flexor_flags",
        "extensor_flags",
    ];

    /// Return whether metric `index` (into [`Summary::KEYS`]) is a [`Metric::Count`]
    /// (the work counters).
    pub const fn is_count(index: usize) -> bool {
        index >= 5 && index <= 8
    }

    /// Return whether metric `index` (into [`Summary::KEYS`]) is a [`Metric::Flags`].
    pub const fn is_flags(index: usize) -> bool {
        index >= 9 && index < Self::KEYS.len()
    }

    /// Return every metric with its name, in [`Summary::KEYS`] order.
    pub fn metrics(&self) -> [(&'static str, Metric); 11] {
        let values = [
            self.t_reach_s.map_or(Metric::Missing, Metric::Real),
            Metric::Real(self.omega_max_deg_s),
            Metric::Real(self.t_omega_max_s),
            Metric::Real(self.phi_max_deg),
            Metric::Real(self.phi_end_deg),
            Metric::Count(self.rhs_evals),
            Metric::Count(self.steps_accepted),
            Metric::Count(self.steps_rejected),
            Metric::Count(self.stage_retries),
            Metric::Flags(self.flexor_flags),
            Metric::Flags(self.extensor_flags),
        ];
        core::array::from_fn(|i| (Self::KEYS[i], values[i]))
    }
}

/// The paper's figures for the side-by-side table (section 3): `(model, t_reach (s), ω_max (°/s))`.
pub const PAPER: [(ModelVariant, f64, f64); 2] =
    [(ModelVariant::Haeufle2014, 0.29, 868.0), (ModelVariant::Previous, 0.5, 572.0)];
