//! What can be wrong with a parameter file.

use std::fmt;
use std::path::PathBuf;

use hill_core::{ActivationModel, HillError};

use crate::keys::alternatives;
use crate::printable::printable;

/// Why a parameter file was rejected. Lines are 1-based.
#[derive(Debug)]
#[non_exhaustive]
pub enum ParamsFileError {
    /// The file could not be read.
    Read {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The text is not valid TOML.
    Syntax {
        /// Line of the error.
        line: usize,
        /// Column of the error (1-based, in chars).
        column: usize,
        /// The TOML parser's message.
        message: String,
    },
    /// A table other than `[flexor]`, `[extensor]`, `[arm]`.
    UnknownSection {
        /// The table's name.
        section: String,
        /// Line of its header.
        line: usize,
        /// The closest valid section name, if any is close.
        suggestion: Option<&'static str>,
    },
    /// A key outside every section.
    KeyOutsideSection {
        /// The key.
        key: String,
        /// Its line.
        line: usize,
    },
    /// A key its section does not have.
    UnknownKey {
        /// `flexor`, `extensor` or `arm`.
        section: &'static str,
        /// The key.
        key: String,
        /// Its line.
        line: usize,
        /// The closest valid key, if any is close.
        suggestion: Option<&'static str>,
    },
    /// A value of the wrong TOML type (e.g. a string where a number belongs).
    WrongType {
        /// `flexor`, `extensor` or `arm` (empty for a section that is not a table).
        section: &'static str,
        /// The key.
        key: String,
        /// Line of the value.
        line: usize,
        /// What the key takes.
        expected: &'static str,
        /// What the file has.
        found: String,
    },
    /// An `activation` name other than `none`, `first-order`, `hatze`, `umberger`.
    UnknownActivation {
        /// The name given.
        name: String,
        /// Its line.
        line: usize,
    },
    /// A value the model rejects: the core's validation message.
    Invalid {
        /// `flexor`, `extensor` or `arm`.
        section: &'static str,
        /// Line of the offending key, when the file sets it.
        line: Option<usize>,
        /// The core's error (names the parameter, its value and the allowed range).
        error: HillError,
    },
    /// An error in the file at `path` (from [`crate::load_params`]).
    InFile {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        error: Box<ParamsFileError>,
    },
}

impl ParamsFileError {
    /// Return the error without the [`ParamsFileError::InFile`] wrapper.
    pub fn cause(&self) -> &ParamsFileError {
        match self {
            ParamsFileError::InFile { error, .. } => error.cause(),
            other => other,
        }
    }
}

fn suggest(f: &mut fmt::Formatter<'_>, s: Option<&str>, open: &str, close: &str) -> fmt::Result {
    match s {
        Some(s) => write!(f, "; did you mean {open}{s}{close}?"),
        None => Ok(()),
    }
}

impl fmt::Display for ParamsFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use ParamsFileError as E;
        match self {
            E::Read { path, source } => {
                write!(f, "cannot read parameter file {}: {source}", path.display())
            }
            E::Syntax { line, column, message } => {
                let message = printable(message);
                write!(f, "TOML syntax error at line {line}, column {column}: {message}")
            }
            E::UnknownSection { section, line, suggestion } => {
                write!(f, "line {line}: unknown section [{}]", printable(section))?;
                suggest(f, *suggestion, "[", "]")?;
                if suggestion.is_none() {
                    write!(f, "; the sections are [flexor], [extensor] and [arm]")?;
                }
                Ok(())
            }
            E::KeyOutsideSection { key, line } => write!(
                f,
                "line {line}: key `{}` outside a section; put it under [flexor], [extensor] or [arm]",
                printable(key)
            ),
            E::UnknownKey { section, key, line, suggestion } => {
                write!(f, "line {line}: unknown key `{}` in [{section}]", printable(key))?;
                suggest(f, *suggestion, "`", "`")?;
                if suggestion.is_none() {
                    let keys: Vec<_> = crate::keys::keys_of(section).collect();
                    write!(f, "; valid keys: {}", keys.join(", "))?;
                }
                Ok(())
            }
            E::WrongType { section, key, line, expected, found } => {
                let at =
                    if section.is_empty() { String::new() } else { format!(" in [{section}]") };
                write!(f, "line {line}: `{}`{at} must be {expected}, found {found}", printable(key))
            }
            E::UnknownActivation { name, line } => write!(
                f,
                "line {line}: unknown activation `{}` in [arm]; expected {}",
                printable(name),
                alternatives(ActivationModel::ALL.iter().map(|a| a.name()), "\"")
            ),
            E::Invalid { section, line, error } => {
                if let Some(line) = line {
                    write!(f, "line {line}: ")?;
                }
                write!(f, "[{section}] {error}")
            }
            E::InFile { path, error } => write!(f, "{}: {error}", path.display()),
        }
    }
}

impl std::error::Error for ParamsFileError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ParamsFileError::Read { source, .. } => Some(source),
            ParamsFileError::Invalid { error, .. } => Some(error),
            ParamsFileError::InFile { error, .. } => Some(error.as_ref()),
            _ => None,
        }
    }
}
