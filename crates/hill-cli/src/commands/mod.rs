//! One file per subcommand: `arm` (simulate the elbow-arm scenario, paper section 3;
//! `arm_work` its `--work` output),
//! `eval` (MTC evaluations of a CSV of states, Eq. 16–19), `curves` (the element
//! characteristics, Eq. 2–14), `equilibrium` (section 2.6), `params` (parameter files)
//! `sweep` (many arm runs from a grid file), `drive` (one muscle driven by sampled inputs,
//! with energy) and `plantarflexion` (the in-vivo experiment of Haeufle et al. 2020). Each parses nothing itself (see
//! [`crate::args`]), calls hill-core and hands its rows to [`crate::render`].

use std::path::Path;

use hill_core::ArmScenario;

use crate::error::CliError;

pub mod arm;
pub mod arm_work;
pub mod curves;
pub mod drive;
pub mod equilibrium;
pub mod eval;
pub mod params;
pub mod plantarflexion;
pub mod sweep;

/// Return the default scenario with the parameter file at `path` applied, if any.
fn load_scenario(path: Option<&Path>) -> Result<ArmScenario, CliError> {
    match path {
        Some(p) => Ok(hill_io::load_params(p)?),
        None => Ok(ArmScenario::default()),
    }
}
