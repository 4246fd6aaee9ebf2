//! `hill params`: print a complete parameter file (the default scenario with `--params`
//! applied), or one muscle preset, in the TOML format of `hill-io`.

use std::io::Write;

use hill_core::MuscleParams;

use crate::args::{MuscleChoice, ParamsArgs};
use crate::error::CliError;
use crate::render::emit;

/// Run `hill params`.
///
/// # Errors
/// A bad parameter file (exit 2), write errors.
pub fn run(a: &ParamsArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let text = match a.preset {
        Some(MuscleChoice::Flexor) => {
            hill_io::render_muscle("flexor", &MuscleParams::flexor_2014())
        }
        Some(MuscleChoice::Extensor) => {
            hill_io::render_muscle("extensor", &MuscleParams::extensor_2014())
        }
        None => hill_io::render_params(&super::load_scenario(a.params.as_deref())?),
    };
    emit(None, out, &text)
}
