//! The elbow-arm scenario of the paper's section 3 (docs/reference/arm-scenario.md): one flexor and
//! one extensor MTC drive a single-joint elbow, Eq. 20. `params` holds the scenario's numbers and
//! names, `motion` the equations of motion, `driver` the integration with event location and
//! sampling, `summary` what a run reports and how it fails, `jacobian` the exact `∂f/∂y` of the
//! right-hand side (for implicit solvers) and `∂f/∂u` of the stimulations, `work` the muscles'
//! mechanical work along a run. The solver tolerances are the integrator's [`Tolerances`]
//! (re-exported from `hill_ode`).

mod driver;
mod jacobian;
mod motion;
mod params;
mod summary;
mod work;

pub use crate::dopri5::Tolerances;
pub use crate::error::SimulationError;
#[cfg(feature = "alloc")]
pub use driver::Run;
pub use driver::{Sample, SampleTimes};
pub use motion::{ArmModel, MuscleSample};
pub use params::{ArmParams, ArmScenario, Geometry, sites, state};
pub use summary::{Metric, PAPER, Summary};

/// The old name of [`SimulationError`] (it is not specific to the arm).
#[deprecated(since = "0.1.1", note = "renamed `hill_core::SimulationError`")]
pub type ArmError = SimulationError;

/// Degrees per radian.
const DEG: f64 = 180.0 / core::f64::consts::PI;
