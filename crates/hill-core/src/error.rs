//! Typed errors of the model: [`HillError`] for invalid parameters and inputs, singular
//! contraction dynamics (Eq. 16 with `C_2 = C_1 = 0`), non-finite outputs and a failed
//! equilibrium; every message names the quantity, its value and the allowed range
//! ([`Allowed`], shared with the integrator).

use core::fmt;

pub use hill_ode::{Allowed, Num};

/// Everything that can go wrong in hill-core.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum HillError {
    /// A muscle, activation or scenario parameter is non-finite or physically impossible.
    InvalidParameter {
        /// Parameter name as in the "code name" column of docs/reference/model.md#muscle-parameters
        /// (e.g. `F_max`).
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range.
        allowed: Allowed,
    },
    /// An input of a model evaluation (state, length, velocity, activity) is out of range.
    InvalidInput {
        /// Quantity name (e.g. `l_CE`, `q`).
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The allowed range.
        allowed: Allowed,
    },
    /// The root of Eq. 16 that Eq. 19 selects is unbounded: `C_2` vanishes (the root
    /// `(−C_1 ± √D)/(2 C_2)` escapes to infinity), or `C_2` and `C_1` both vanish
    /// (`l̇_CE` is not determined at all). [`Self::vanished`] says which.
    SingularContraction {
        /// CE length (m).
        l_ce: f64,
        /// MTC length (m).
        l_mtc: f64,
        /// `C_2` of Eq. 17 (N·s²/m²) at the failing root.
        c2: f64,
        /// `C_1` of Eq. 17 (N·s/m) at the failing root.
        c1: f64,
    },
    /// An output came out non-finite (e.g. `l̇_CE` on the pole `l_CE,opt B` of the
    /// concentric hyperbola in the previous model, or absurd lengths).
    NonFiniteOutput {
        /// Output name (`F_CE`, `F_PEE`, `F_MTC`, or the discriminant of Eq. 19).
        name: &'static str,
        /// CE length (m).
        l_ce: f64,
        /// MTC length (m).
        l_mtc: f64,
        /// MTC velocity (m/s).
        dot_l_mtc: f64,
        /// Activity.
        q: f64,
    },
    /// The static equilibrium has no root in the bracket (e.g. slack tendon, `l_MTC ≤ l_SEE,0`).
    NoEquilibrium {
        /// MTC length (m).
        l_mtc: f64,
        /// Activity.
        q: f64,
        /// Lower bracket end `l_CE` (m).
        lo: f64,
        /// Upper bracket end `l_CE` (m).
        hi: f64,
        /// Force imbalance at `lo` (N).
        f_lo: f64,
        /// Force imbalance at `hi` (N).
        f_hi: f64,
    },
    /// The initial fixed point of Hatze activation and static equilibrium, `q(l_CE) ↔ l_CE(q)`, did
    /// not converge (docs/reference/arm-scenario.md#arm-inputs-and-initial-state).
    ActivationNotConverged {
        /// MTC length (m).
        l_mtc: f64,
        /// Iterations spent.
        iterations: u32,
        /// The last change of `l_CE` (m).
        change: f64,
    },
    /// The equilibrium solver hit its iteration cap before converging.
    EquilibriumNotConverged {
        /// MTC length (m).
        l_mtc: f64,
        /// Activity.
        q: f64,
        /// Iterations spent.
        iterations: u32,
        /// Current bracket width (m).
        width: f64,
    },
}

impl HillError {
    /// Build an [`HillError::InvalidParameter`] unless `allowed` admits `value`.
    ///
    /// # Errors
    /// `InvalidParameter` naming `name`, `value` and `allowed`.
    pub fn check_parameter(name: &'static str, value: f64, allowed: Allowed) -> Result<f64, Self> {
        if allowed.admits(value) {
            Ok(value)
        } else {
            Err(HillError::InvalidParameter { name, value, allowed })
        }
    }

    /// Build an [`HillError::InvalidInput`] unless `allowed` admits `value`.
    ///
    /// # Errors
    /// `InvalidInput` naming `name`, `value` and `allowed`.
    pub fn check_input(name: &'static str, value: f64, allowed: Allowed) -> Result<f64, Self> {
        if allowed.admits(value) {
            Ok(value)
        } else {
            Err(HillError::InvalidInput { name, value, allowed })
        }
    }
}

impl HillError {
    /// Return whether a shorter integration step may avoid this error: a trial state
    /// outside the model's domain ([`Self::InvalidInput`]) or a non-finite output at such a
    /// state ([`Self::NonFiniteOutput`]). Invalid parameters, singular coefficients and
    /// failed initial-state solves are not: an integrator fails at once on them.
    pub const fn is_recoverable(&self) -> bool {
        matches!(self, HillError::InvalidInput { .. } | HillError::NonFiniteOutput { .. })
    }

    /// For [`Self::SingularContraction`], name what vanished: `"C_2"` or `"C_2 and C_1"`.
    pub fn vanished(&self) -> Option<&'static str> {
        match *self {
            HillError::SingularContraction { c1: 0.0, .. } => Some("C_2 and C_1"),
            HillError::SingularContraction { .. } => Some("C_2"),
            _ => None,
        }
    }
}

impl fmt::Display for HillError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            HillError::InvalidParameter { name, value, allowed } => {
                write!(f, "invalid parameter {name} = {}: {allowed}", Num(value))
            }
            HillError::InvalidInput { name, value, allowed } => {
                write!(f, "invalid input {name} = {}: {allowed}", Num(value))
            }
            HillError::SingularContraction { l_ce, l_mtc, c2, c1: c1 @ 0.0 } => write!(
                f,
                "singular contraction dynamics at l_CE = {} m, l_MTC = {} m: \
                 C_2 = {} and C_1 = {} of Eq. 16 both vanish, so dot_l_CE is not determined",
                Num(l_ce),
                Num(l_mtc),
                Num(c2),
                Num(c1)
            ),
            HillError::SingularContraction { l_ce, l_mtc, c2, c1 } => write!(
                f,
                "singular contraction dynamics at l_CE = {} m, l_MTC = {} m: \
                 C_2 = {} of Eq. 16 vanishes (C_1 = {}), so the root of Eq. 19 is unbounded",
                Num(l_ce),
                Num(l_mtc),
                Num(c2),
                Num(c1)
            ),
            HillError::NonFiniteOutput { name, l_ce, l_mtc, dot_l_mtc, q } => write!(
                f,
                "{name} is not finite at l_CE = {} m, l_MTC = {} m, \
                 dot_l_MTC = {} m/s, q = {}: the state is outside the model's numerical range",
                Num(l_ce),
                Num(l_mtc),
                Num(dot_l_mtc),
                Num(q)
            ),
            HillError::NoEquilibrium { l_mtc, q, lo, hi, f_lo, f_hi } => write!(
                f,
                "no static equilibrium for l_MTC = {} m, q = {}: force imbalance \
                 {} N at l_CE = {} m and {} N at l_CE = {} m have the same sign \
                 (slack tendon needs l_MTC > l_SEE0)",
                Num(l_mtc),
                Num(q),
                Num(f_lo),
                Num(lo),
                Num(f_hi),
                Num(hi)
            ),
            HillError::ActivationNotConverged { l_mtc, iterations, change } => write!(
                f,
                "initial state for l_MTC = {} m: the Hatze activation / static equilibrium \
                 fixed point did not converge in {iterations} iterations (last l_CE change {} m)",
                Num(l_mtc),
                Num(change)
            ),
            HillError::EquilibriumNotConverged { l_mtc, q, iterations, width } => write!(
                f,
                "static equilibrium for l_MTC = {} m, q = {} did not converge in \
                 {iterations} iterations (bracket width {} m)",
                Num(l_mtc),
                Num(q),
                Num(width)
            ),
        }
    }
}

impl core::error::Error for HillError {}

impl From<hill_ode::InvalidTolerance> for HillError {
    /// A bad tolerance is an [`HillError::InvalidParameter`] (`rtol`, `atol`, `rtol + atol`).
    fn from(e: hill_ode::InvalidTolerance) -> Self {
        HillError::InvalidParameter { name: e.name, value: e.value, allowed: e.allowed }
    }
}

/// Why an integrated run failed: the arm scenario ([`crate::arm`]), a driven muscle
/// ([`crate::driven`]) or a sweep of either.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum SimulationError {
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

impl core::fmt::Display for SimulationError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SimulationError::Setup(e) => write!(f, "{e}"),
            SimulationError::Model { t, error } => {
                write!(f, "muscle model failed at t = {} s: {error}", Num(*t))
            }
            SimulationError::Integration { t, reason } => {
                write!(f, "integration failed at t = {} s: {reason}", Num(*t))
            }
        }
    }
}

impl core::error::Error for SimulationError {}

impl From<HillError> for SimulationError {
    fn from(e: HillError) -> Self {
        SimulationError::Setup(e)
    }
}

impl SimulationError {
    /// Translate an integrator failure (time in s).
    pub(crate) fn from_solve(e: hill_ode::SolveError<HillError>) -> Self {
        match e {
            hill_ode::SolveError::System { t, error } => SimulationError::Model { t, error },
            hill_ode::SolveError::InvalidOption { name, value, allowed }
            | hill_ode::SolveError::InvalidTime { name, value, allowed } => {
                SimulationError::Setup(HillError::InvalidParameter { name, value, allowed })
            }
            hill_ode::SolveError::StepSizeUnderflow { t, .. } => {
                SimulationError::Integration { t, reason: "step size underflow" }
            }
            hill_ode::SolveError::StepBudgetExhausted { t, .. } => {
                SimulationError::Integration { t, reason: "step budget exhausted" }
            }
            hill_ode::SolveError::NonFiniteState { t, .. } => {
                SimulationError::Integration { t, reason: "non-finite state" }
            }
            hill_ode::SolveError::NonFiniteDerivative { t, .. } => {
                SimulationError::Integration { t, reason: "non-finite derivative" }
            }
            hill_ode::SolveError::NonFiniteEvent { t, .. } => SimulationError::Integration {
                t,
                reason: "non-finite event function (muscle model failed)",
            },
            // `SolveError` is non-exhaustive: a future runtime failure of the integrator.
            other => SimulationError::Integration {
                t: other.t().unwrap_or(0.0),
                reason: "integrator failed",
            },
        }
    }
}
