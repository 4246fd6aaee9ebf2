//! The `hill` command line: [`args`] declares the options (clap), [`commands`] has one
//! file per subcommand that calls hill-core (and hill-io for files), [`render`] writes
//! tables, CSV, JSON and SVG. No model maths lives here.
//!
//! [`run`] takes the parsed [`args::Cli`] and the writers, so everything but stdin
//! can be exercised without a process.
#![deny(missing_docs)]

pub mod args;
pub mod commands;
pub mod error;
pub mod render;

use std::io::Write;
use std::process::ExitCode;

use crate::args::{Cli, Command};
use crate::commands::{arm, curves, drive, equilibrium, eval, params, plantarflexion, sweep};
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
        Command::Equilibrium(a) => equilibrium::run(a, out),
        Command::Params(a) => params::run(a, out),
        Command::Drive(a) => drive::run(a, out),
        Command::Plantarflexion(a) => plantarflexion::run(a, out),
    }
}
