//! Parameter sweeps: many arm scenarios (section 3), each set by parameter name
//! ([`ArmScenario::set`](crate::ArmScenario::set)), one summary per run, in input order,
//! optionally on a rayon pool (feature `parallel`) with identical results.

use alloc::vec::Vec;

use crate::arm::{ArmScenario, SampleTimes, SimulationError, Summary, Tolerances};
use crate::contraction::ModelVariant;
use crate::params::MuscleParams;

/// A parameter name that [`ArmScenario::set`] does not know.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnknownParameter;

impl ArmScenario {
    /// Set the scalar parameter `name` to `value` (not validated here: runs validate).
    ///
    /// Names: the arm fields of [`crate::ArmParams::NAMES`] (`I`, `q_flex`, `flex_lmtc[0]`, …),
    /// and muscle parameters as `flexor.<code name>` / `extensor.<code name>`
    /// (e.g. `flexor.F_max`, `extensor.l_SEE0`).
    ///
    /// # Errors
    /// [`UnknownParameter`] for any other name.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), UnknownParameter> {
        let slot = match name.split_once('.') {
            Some(("flexor", key)) => self.flexor.get_mut(key),
            Some(("extensor", key)) => self.extensor.get_mut(key),
            Some(_) => None,
            None => self.arm.get_mut(name),
        };
        *slot.ok_or(UnknownParameter)? = value;
        Ok(())
    }

    /// Iterate over every name [`ArmScenario::set`] accepts.
    pub fn names() -> impl Iterator<Item = SweepName> {
        let arm = crate::ArmParams::NAMES.into_iter().map(SweepName::Arm);
        let flexor = MuscleParams::NAMES.into_iter().map(SweepName::Flexor);
        let extensor = MuscleParams::NAMES.into_iter().map(SweepName::Extensor);
        arm.chain(flexor).chain(extensor)
    }
}

/// A sweepable parameter name, displayed as [`ArmScenario::set`] expects it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepName {
    /// An arm field.
    Arm(&'static str),
    /// A flexor parameter.
    Flexor(&'static str),
    /// An extensor parameter.
    Extensor(&'static str),
}

impl core::fmt::Display for SweepName {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            SweepName::Arm(n) => f.write_str(n),
            SweepName::Flexor(n) => write!(f, "flexor.{n}"),
            SweepName::Extensor(n) => write!(f, "extensor.{n}"),
        }
    }
}

/// Simulate one scenario and return its summary.
///
/// # Errors
/// The scenario's validation or integration error.
pub fn run_one(
    s: &ArmScenario,
    variant: ModelVariant,
    tol: Tolerances,
) -> Result<Summary, SimulationError> {
    s.model(variant)?.simulate(tol, SampleTimes::None, &mut |_| {})
}

/// Simulate every scenario in turn; row `i` is run `i`'s summary or error.
pub fn sweep(
    runs: &[ArmScenario],
    variant: ModelVariant,
    tol: Tolerances,
) -> Vec<Result<Summary, SimulationError>> {
    runs.iter().map(|s| run_one(s, variant, tol)).collect()
}

/// Simulate every scenario on `threads` threads (rayon); identical rows to [`sweep`].
#[cfg(feature = "parallel")]
pub fn sweep_parallel(
    runs: &[ArmScenario],
    variant: ModelVariant,
    tol: Tolerances,
    threads: usize,
) -> Vec<Result<Summary, SimulationError>> {
    use rayon::prelude::*;
    crate::parallel::install(threads, || {
        runs.par_iter().map(|s| run_one(s, variant, tol)).collect()
    })
}
