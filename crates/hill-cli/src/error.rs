//! Errors of the command line and their exit codes.

use std::fmt;
use std::io;
use std::path::PathBuf;

use hill_core::HillError;
use hill_core::arm::SimulationError;
use hill_core::dopri5::InvalidTolerance;
use hill_io::{GridFileError, ParamsFileError};

/// Why a command failed.
#[derive(Debug)]
#[non_exhaustive]
pub enum CliError {
    /// A parameter file is unreadable or invalid.
    Params(ParamsFileError),
    /// An input file could not be read.
    Read {
        /// The file (`None` for stdin).
        path: Option<PathBuf>,
        /// The operating system's error.
        source: io::Error,
    },
    /// Output could not be written.
    Write {
        /// The file (`None` for stdout).
        path: Option<PathBuf>,
        /// The operating system's error.
        source: io::Error,
    },
    /// A bad line of an input CSV file.
    Csv {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A bad grid file of `hill sweep`.
    Grid {
        /// The file.
        path: PathBuf,
        /// 1-based line number, if the problem is on one line.
        line: Option<usize>,
        /// What is wrong.
        message: String,
    },
    /// An option value the command cannot use.
    Usage(String),
    /// The model rejected a value (the core's message).
    Model(HillError),
    /// An arm simulation failed.
    Arm(SimulationError),
    /// A result came out non-finite.
    NonFinite(String),
}

impl CliError {
    /// Return the process exit code: 2 for bad input, 1 for a failed computation.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Arm(SimulationError::Setup(_)) => 2,
            CliError::Arm(_) | CliError::NonFinite(_) => 1,
            _ => 2,
        }
    }

    /// Return whether this is a closed stdout (e.g. `hill … | head`), which is not an error.
    pub fn is_broken_pipe(&self) -> bool {
        matches!(self, CliError::Write { path: None, source } if source.kind() == io::ErrorKind::BrokenPipe)
    }
}

fn name(path: &Option<PathBuf>, default: &str) -> String {
    path.as_ref().map_or(default.to_owned(), |p| p.display().to_string())
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CliError::Params(e) => write!(f, "{e}"),
            CliError::Read { path, source } => {
                write!(f, "cannot read {}: {source}", name(path, "stdin"))
            }
            CliError::Write { path, source } => {
                write!(f, "cannot write {}: {source}", name(path, "stdout"))
            }
            CliError::Csv { line, message } => write!(f, "line {line}: {message}"),
            CliError::Grid { path, line: Some(line), message } => {
                write!(f, "{}: line {line}: {message}", path.display())
            }
            CliError::Grid { path, line: None, message } => {
                write!(f, "{}: {message}", path.display())
            }
            CliError::Usage(m) | CliError::NonFinite(m) => write!(f, "{m}"),
            CliError::Model(e) => write!(f, "{e}"),
            CliError::Arm(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for CliError {}

impl From<ParamsFileError> for CliError {
    fn from(e: ParamsFileError) -> Self {
        CliError::Params(e)
    }
}

impl From<GridFileError> for CliError {
    fn from(e: GridFileError) -> Self {
        match e {
            GridFileError::Extension { path } => CliError::Usage(format!(
                "--grid {}: the file name must end in .toml (axes) or .csv (rows)",
                path.display()
            )),
            GridFileError::Read { path, source } => CliError::Read { path: Some(path), source },
            GridFileError::Grid { path, error } => {
                CliError::Grid { path, line: error.line(), message: error.to_string() }
            }
            other => CliError::Usage(other.to_string()),
        }
    }
}

impl From<hill_io::signals::SignalsError> for CliError {
    fn from(e: hill_io::signals::SignalsError) -> Self {
        match e {
            hill_io::signals::SignalsError::Read { path, source } => {
                CliError::Read { path: Some(path), source }
            }
            other => CliError::Usage(other.to_string()),
        }
    }
}

impl From<HillError> for CliError {
    fn from(e: HillError) -> Self {
        CliError::Model(e)
    }
}

impl From<InvalidTolerance> for CliError {
    fn from(e: InvalidTolerance) -> Self {
        CliError::Model(e.into())
    }
}

impl From<SimulationError> for CliError {
    fn from(e: SimulationError) -> Self {
        CliError::Arm(e)
    }
}

/// Return `x` if it is finite, otherwise a [`CliError::NonFinite`] naming `what`.
///
/// # Errors
/// [`CliError::NonFinite`].
pub fn finite(what: impl FnOnce() -> String, x: f64) -> Result<f64, CliError> {
    if x.is_finite() { Ok(x) } else { Err(CliError::NonFinite(format!("{} is {x}", what()))) }
}
