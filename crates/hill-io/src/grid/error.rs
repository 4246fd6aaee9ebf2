//! What can be wrong with a sweep grid: [`GridError`] for the text (with its 1-based
//! line where there is one), [`GridFileError`] for a grid file (name, read, contents).

use std::fmt;
use std::path::PathBuf;

use hill_core::{ArmScenario, ModelVariant, MuscleParams};

use super::MAX_RUNS;
use crate::keys::alternatives;
use crate::printable::printable;

/// The model names a `model` column may hold: "haeufle2014 or previous".
fn variant_names() -> String {
    alternatives(ModelVariant::ALL.iter().map(|v| v.name()), "")
}

/// Why the text of a grid was rejected; [`GridError::line`] says where (1-based).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum GridError {
    /// The TOML parser rejected the text.
    InvalidToml {
        /// Line of the error.
        line: usize,
        /// The parser's message.
        message: String,
    },
    /// A TOML grid without any parameter.
    NoParameters,
    /// A CSV grid without a header line.
    NoHeader,
    /// An empty field in the CSV header.
    EmptyName {
        /// The header's line.
        line: usize,
    },
    /// A name [`ArmScenario::set`] does not know (or a non-numeric field).
    UnknownParameter {
        /// Where the name is.
        line: Option<usize>,
        /// The name.
        name: String,
    },
    /// A name given twice.
    Duplicate {
        /// Where the second one is.
        line: Option<usize>,
        /// The name.
        name: String,
        /// Where the first one is.
        first_line: Option<usize>,
    },
    /// A TOML axis without values.
    EmptyAxis {
        /// The key's line.
        line: usize,
        /// The name.
        name: String,
    },
    /// A TOML value that is not a number or an array of numbers.
    WrongType {
        /// The value's line.
        line: usize,
        /// The name.
        name: String,
        /// The 1-based position in the array, `None` for a single value of the wrong type.
        index: Option<usize>,
        /// What was found (`a string`, `an array`, …).
        found: String,
    },
    /// A CSV row with another number of fields than the header.
    FieldCount {
        /// The row's line.
        line: usize,
        /// Fields in the header.
        expected: usize,
        /// The header's line.
        header_line: usize,
        /// Fields in the row.
        found: usize,
    },
    /// A CSV field that is not a number.
    NotANumber {
        /// The row's line.
        line: usize,
        /// The column's name.
        name: String,
        /// The field.
        field: String,
    },
    /// A CSV header without rows.
    NoRows {
        /// The header's line.
        header_line: usize,
    },
    /// A CSV grid's `model` field that names no model.
    UnknownModel {
        /// The row's line.
        line: usize,
        /// The field.
        value: String,
    },
    /// The CSV itself is malformed (e.g. invalid UTF-8).
    MalformedCsv {
        /// Where, if known.
        line: Option<usize>,
        /// The CSV reader's message (with its line).
        message: String,
    },
    /// More than [`MAX_RUNS`] runs.
    TooLarge {
        /// The number of runs.
        runs: f64,
    },
}

impl GridError {
    /// Return the 1-based line the problem is on, if it is on one line.
    pub fn line(&self) -> Option<usize> {
        match *self {
            GridError::InvalidToml { line, .. }
            | GridError::EmptyName { line }
            | GridError::EmptyAxis { line, .. }
            | GridError::WrongType { line, .. }
            | GridError::FieldCount { line, .. }
            | GridError::NotANumber { line, .. }
            | GridError::UnknownModel { line, .. }
            | GridError::NoRows { header_line: line } => Some(line),
            GridError::UnknownParameter { line, .. }
            | GridError::Duplicate { line, .. }
            | GridError::MalformedCsv { line, .. } => line,
            GridError::NoParameters | GridError::NoHeader | GridError::TooLarge { .. } => None,
        }
    }
}

impl fmt::Display for GridError {
    /// The message without the line (see [`GridError::line`]).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GridError::InvalidToml { message, .. } => {
                write!(f, "invalid TOML: {}", printable(message))
            }
            GridError::NoParameters => {
                write!(f, "empty sweep: no parameters (expected e.g. `q_flex = [0.5, 0.66]`)")
            }
            GridError::NoHeader => {
                write!(f, "empty sweep: no header line of parameter names (and no rows)")
            }
            GridError::EmptyName { .. } => write!(f, "empty parameter name in the header"),
            GridError::UnknownParameter { name, .. } => write!(f, "{}", unknown_parameter(name)),
            GridError::Duplicate { name, first_line, .. } => {
                write!(f, "parameter `{}` appears twice", printable(name))?;
                match first_line {
                    Some(l) => write!(f, " (first on line {l})"),
                    None => Ok(()),
                }
            }
            GridError::EmptyAxis { name, .. } => {
                write!(f, "empty sweep: `{}` has no values", printable(name))
            }
            GridError::WrongType { name, index: Some(i), found, .. } => {
                write!(f, "`{}`: value {i} must be a number, not {found}", printable(name))
            }
            GridError::WrongType { name, index: None, found, .. } => {
                write!(
                    f,
                    "`{}` must be a number or a list of numbers, not {found}",
                    printable(name)
                )
            }
            GridError::FieldCount { expected, header_line, found, .. } => write!(
                f,
                "expected {expected} fields as in the header (line {header_line}), found {found}"
            ),
            GridError::NotANumber { name, field, .. } => {
                write!(f, "`{}` = `{}` is not a number", printable(name), printable(field))
            }
            GridError::NoRows { .. } => {
                write!(f, "empty sweep: no rows of values after the header")
            }
            GridError::UnknownModel { value, .. } => {
                write!(f, "`model` = `{}` must be {}", printable(value), variant_names())
            }
            GridError::MalformedCsv { line: Some(line), message } => {
                let m = message.strip_prefix(&format!("line {line}: ")).unwrap_or(message);
                write!(f, "{m}")
            }
            GridError::MalformedCsv { line: None, message } => write!(f, "{message}"),
            GridError::TooLarge { runs } => write!(
                f,
                "sweep too large: {runs} runs (at most {MAX_RUNS}); split it into several grids"
            ),
        }
    }
}

impl std::error::Error for GridError {}

/// Why a grid file was rejected.
#[derive(Debug)]
#[non_exhaustive]
pub enum GridFileError {
    /// The file name ends neither in `.toml` nor in `.csv`.
    Extension {
        /// The file.
        path: PathBuf,
    },
    /// The file could not be read.
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The file's text is not a valid grid.
    Grid {
        /// The file.
        path: PathBuf,
        /// What is wrong, and where.
        error: GridError,
    },
}

impl fmt::Display for GridFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GridFileError::Extension { path } => write!(
                f,
                "{}: the file name must end in .toml (axes) or .csv (rows)",
                path.display()
            ),
            GridFileError::Read { path, source } => {
                write!(f, "cannot read {}: {source}", path.display())
            }
            GridFileError::Grid { path, error } => match error.line() {
                Some(line) => write!(f, "{}: line {line}: {error}", path.display()),
                None => write!(f, "{}: {error}", path.display()),
            },
        }
    }
}

impl std::error::Error for GridFileError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            GridFileError::Read { source, .. } => Some(source),
            GridFileError::Grid { error, .. } => Some(error),
            GridFileError::Extension { .. } => None,
        }
    }
}

/// Return the message for the unknown sweep parameter `name`, with the closest valid name.
pub fn unknown_parameter(name: &str) -> String {
    if name.rsplit('.').next() == Some("activation") {
        return format!(
            "`{}` cannot be swept (it is not a number): set it in the --params file",
            printable(name)
        );
    }
    let names: Vec<String> = ArmScenario::names().map(|n| n.to_string()).collect();
    let candidates = || names.iter().map(String::as_str);
    // A muscle key without its section: suggest the flexor's.
    let muscle_key = || {
        let keys = MuscleParams::NAMES;
        crate::closest(name, keys).map(|k| format!("flexor.{k}"))
    };
    let hint = crate::closest(name, candidates()).map(str::to_owned).or_else(muscle_key);
    match hint {
        Some(n) => format!("unknown parameter `{}`; did you mean `{n}`?", printable(name)),
        None => {
            let arm: Vec<&str> = candidates().filter(|n| !n.contains('.')).collect();
            format!(
                "unknown parameter `{}`: expected an arm parameter ({}) or \
                 flexor.KEY / extensor.KEY with a muscle key of `hill params`",
                printable(name),
                arm.join(", ")
            )
        }
    }
}
