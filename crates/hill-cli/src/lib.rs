//! The `hill` command line: each subcommand parses its options, calls hill-core and
//! formats the result. No model maths lives here.
//!
//! [`run`] takes the parsed [`args::Cli`] and the writers, so everything but stdin
//! can be exercised without a process.
#![deny(missing_docs)]

pub mod args;
mod arm;
mod curves;
pub mod error;
mod eval;
pub mod output;
pub mod plot;
mod sweep;

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use hill_core::ArmScenario;

use crate::args::{Cli, Command, EquilibriumArgs, MuscleChoice, ParamsArgs};
use crate::error::CliError;

/// Run one command; on failure write `error: …` to `err` and return its exit code.
pub fn run(cli: Cli, out: &mut impl Write, err: &mut impl Write) -> ExitCode {
    match dispatch(&cli.command, out) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.is_broken_pipe() => ExitCode::SUCCESS,
        Err(e) => {
            let _ = writeln!(err, "error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

/// Run one command, writing its output to `out`.
///
/// # Errors
/// The command's [`CliError`].
pub fn dispatch(command: &Command, out: &mut dyn Write) -> Result<(), CliError> {
    match command {
        Command::Arm(a) => arm::run(a, out),
        Command::Eval(a) => eval::run(a, out),
        Command::Sweep(a) => sweep::run(a, out),
        Command::Curves(a) => curves::run(a, out),
        Command::Equilibrium(a) => equilibrium(a, out),
        Command::Params(a) => params(a, out),
    }
}

/// Return the default scenario with the parameter file at `path` applied, if any.
fn load_scenario(path: Option<&Path>) -> Result<ArmScenario, CliError> {
    match path {
        Some(p) => Ok(hill_io::load_params(p)?),
        None => Ok(ArmScenario::default()),
    }
}

fn equilibrium(a: &EquilibriumArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let s = load_scenario(a.params.as_deref())?;
    let p = match a.muscle {
        MuscleChoice::Flexor => s.flexor,
        MuscleChoice::Extensor => s.extensor,
    };
    let l_ce = p.validate()?.equilibrium_l_ce(a.l_mtc, a.q)?;
    let l_ce = error::finite(|| "l_CE".into(), l_ce)?;
    output::emit(None, out, &format!("{}\n", output::num(l_ce)))
}

fn params(a: &ParamsArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let text = match a.preset {
        Some(MuscleChoice::Flexor) => {
            hill_io::render_muscle("flexor", &hill_core::MuscleParams::flexor_2014())
        }
        Some(MuscleChoice::Extensor) => {
            hill_io::render_muscle("extensor", &hill_core::MuscleParams::extensor_2014())
        }
        None => hill_io::render_params(&load_scenario(a.params.as_deref())?),
    };
    output::emit(None, out, &text)
}
