//! Sampled signals for driven simulations: a CSV table of named numeric columns, plain
//! or gzip-compressed (recognised by its magic bytes), and the plantarflexion data of
//! Haeufle et al. (2020) shipped in `crates/hill-io/data/plantarflexion/` (BSD, see its `LICENSE-data`).
//!
//! The format: one header line of column names, then one row of numbers per sample,
//! comma-separated; blank lines and lines starting with `#` are skipped, cells are
//! trimmed, a UTF-8 byte-order mark is ignored.

use std::fmt;
use std::io::Read;
use std::path::{Path, PathBuf};

use crate::printable::printable;

/// Why a signal table was rejected. Lines are 1-based.
#[derive(Debug)]
#[non_exhaustive]
pub enum SignalsError {
    /// The file could not be read or decompressed.
    Read {
        /// The file (empty for built-in data).
        path: PathBuf,
        /// The operating system's or decoder's error.
        source: std::io::Error,
    },
    /// No header line.
    Empty,
    /// A row with a different number of cells than the header.
    Ragged {
        /// The line.
        line: usize,
        /// Cells found.
        found: usize,
        /// Cells in the header.
        expected: usize,
    },
    /// A cell that is not a finite number.
    NotANumber {
        /// The line.
        line: usize,
        /// The column name.
        column: String,
        /// The cell's text.
        text: String,
    },
    /// A column that must increase strictly (the sample times) does not.
    NotIncreasing {
        /// The line of the offending sample.
        line: usize,
        /// The column name.
        column: String,
        /// The offending value.
        value: f64,
        /// The line of the sample before it.
        previous_line: usize,
        /// The value of the sample before it.
        previous: f64,
    },
    /// A requested column the header does not have.
    MissingColumn {
        /// The requested name.
        name: String,
        /// The header's names.
        available: Vec<String>,
    },
}

impl fmt::Display for SignalsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SignalsError::Read { path, source } => {
                write!(f, "cannot read signal file {}: {source}", path.display())
            }
            SignalsError::Empty => write!(f, "signal file has no header line"),
            SignalsError::Ragged { line, found, expected } => {
                write!(f, "line {line}: {found} cells, but the header has {expected} columns")
            }
            SignalsError::NotANumber { line, column, text } => write!(
                f,
                "line {line}: column `{}` = `{}` is not a finite number",
                printable(column),
                printable(text)
            ),
            SignalsError::NotIncreasing { line, column, value, previous_line, previous } => {
                write!(
                    f,
                    "line {line}: `{}` = {value} must be greater than {previous} (line \
                     {previous_line}): the samples must be in strictly increasing order",
                    printable(column)
                )
            }
            SignalsError::MissingColumn { name, available } => {
                let available: Vec<String> =
                    available.iter().map(|n| printable(n).to_string()).collect();
                write!(
                    f,
                    "no column `{}` in the signal file; columns: {}",
                    printable(name),
                    available.join(", ")
                )
            }
        }
    }
}

impl std::error::Error for SignalsError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            SignalsError::Read { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// A table of named numeric columns.
#[derive(Debug, Clone, PartialEq)]
pub struct Signals {
    /// Column names, in file order.
    pub names: Vec<String>,
    /// One vector per column, same order as `names`.
    pub columns: Vec<Vec<f64>>,
    /// The 1-based file line of each row (for messages about a sample).
    pub lines: Vec<usize>,
}

impl Signals {
    /// Parse CSV bytes, gzip-compressed or not.
    ///
    /// # Errors
    /// [`SignalsError`] for a bad gzip stream, a missing header, ragged rows or non-numbers.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, SignalsError> {
        let text = if bytes.starts_with(&[0x1f, 0x8b]) {
            let mut s = String::new();
            flate2::read::GzDecoder::new(bytes)
                .read_to_string(&mut s)
                .map_err(|source| SignalsError::Read { path: PathBuf::new(), source })?;
            s
        } else {
            String::from_utf8(bytes.to_vec()).map_err(|e| SignalsError::Read {
                path: PathBuf::new(),
                source: std::io::Error::new(std::io::ErrorKind::InvalidData, e),
            })?
        };
        Self::parse(&text)
    }

    /// Read a file (plain or `.gz`).
    ///
    /// # Errors
    /// [`SignalsError::Read`] with the path, else as [`Self::from_bytes`].
    pub fn load(path: &Path) -> Result<Self, SignalsError> {
        let bytes = std::fs::read(path)
            .map_err(|source| SignalsError::Read { path: path.to_path_buf(), source })?;
        Self::from_bytes(&bytes).map_err(|e| match e {
            SignalsError::Read { source, .. } => {
                SignalsError::Read { path: path.to_path_buf(), source }
            }
            other => other,
        })
    }

    fn parse(text: &str) -> Result<Self, SignalsError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let (_, header) = lines.next().ok_or(SignalsError::Empty)?;
        let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
        let mut columns: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
        let mut rows = Vec::new();
        for (line, row) in lines {
            rows.push(line);
            let mut found = 0;
            for (j, cell) in row.split(',').enumerate() {
                found += 1;
                let Some(col) = columns.get_mut(j) else { continue };
                let cell = cell.trim();
                match cell.parse::<f64>() {
                    Ok(v) if v.is_finite() => col.push(v),
                    _ => {
                        return Err(SignalsError::NotANumber {
                            line,
                            column: names[j].clone(),
                            text: cell.to_string(),
                        });
                    }
                }
            }
            if found != names.len() {
                return Err(SignalsError::Ragged { line, found, expected: names.len() });
            }
        }
        Ok(Signals { names, columns, lines: rows })
    }

    /// Return the column `name` after checking that it increases strictly (sample times).
    ///
    /// # Errors
    /// [`SignalsError::MissingColumn`] as [`Self::column`]; [`SignalsError::NotIncreasing`]
    /// with the lines of the first sample that is not greater than the one before it.
    pub fn increasing_column(&self, name: &str) -> Result<&[f64], SignalsError> {
        let values = self.column(name)?;
        // Every cell is finite (checked when parsing), so `<=` is "not greater".
        match values.windows(2).position(|w| w[1] <= w[0]) {
            None => Ok(values),
            Some(i) => Err(SignalsError::NotIncreasing {
                line: self.lines[i + 1],
                column: name.to_string(),
                value: values[i + 1],
                previous_line: self.lines[i],
                previous: values[i],
            }),
        }
    }

    /// Return the column `name`.
    ///
    /// # Errors
    /// [`SignalsError::MissingColumn`] listing the available names.
    pub fn column(&self, name: &str) -> Result<&[f64], SignalsError> {
        match self.names.iter().position(|n| n == name) {
            Some(i) => Ok(&self.columns[i]),
            None => Err(SignalsError::MissingColumn {
                name: name.to_string(),
                available: self.names.clone(),
            }),
        }
    }
}

/// The plantarflexion data of Haeufle et al. (2020), built into the binary.
pub mod plantarflexion {
    use super::{Signals, SignalsError};

    /// `signals_60s.csv.gz`: `time_s, ankle_angle_deg, gm_norm_MVC` at 4 kHz, 0–60 s.
    const SIGNALS_GZ: &[u8] = include_bytes!(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/plantarflexion/signals_60s.csv.gz"
    ));
    /// `energy_measured.csv`: `matlab_index_into_exp_data, exp_data_time_s, Energy_exp_J_per_kg`.
    const MEASURED_CSV: &[u8] = include_bytes!(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/data/plantarflexion/energy_measured.csv"
    ));

    /// Time column (s).
    pub const TIME: &str = "time_s";
    /// Ankle angle column (deg).
    pub const ANGLE: &str = "ankle_angle_deg";
    /// Normalised GM EMG column (1), the stimulation.
    pub const EMG: &str = "gm_norm_MVC";

    /// Return the measured signals.
    ///
    /// # Errors
    /// Only if the built-in data were corrupted.
    pub fn signals() -> Result<Signals, SignalsError> {
        Signals::from_bytes(SIGNALS_GZ)
    }

    /// Return the measured energies: `(time_s, energy_J_per_kg)` at the 11 MRS times.
    ///
    /// # Errors
    /// Only if the built-in data were corrupted.
    pub fn measured() -> Result<Vec<(f64, f64)>, SignalsError> {
        let s = Signals::from_bytes(MEASURED_CSV)?;
        let (t, e) = (s.column("exp_data_time_s")?, s.column("Energy_exp_J_per_kg")?);
        Ok(t.iter().copied().zip(e.iter().copied()).collect())
    }
}

/// Sample times (s), MTC lengths (m) and raw stimulations (1) of a driven simulation.
pub type DrivenColumns = (Vec<f64>, Vec<f64>, Vec<f64>);

/// The plantarflexion inputs as a driven simulation takes them: `(t, l_MTU, u_raw)`.
///
/// `l_MTU` from the ankle angle by [`hill_core::driven::plantarflexion::l_mtu`].
///
/// # Errors
/// Only if the built-in data were corrupted.
pub fn plantarflexion_inputs() -> Result<DrivenColumns, SignalsError> {
    use hill_core::driven::plantarflexion::l_mtu;
    let s = plantarflexion::signals()?;
    let t = s.column(plantarflexion::TIME)?.to_vec();
    let l = s.column(plantarflexion::ANGLE)?.iter().map(|&a| l_mtu(a)).collect();
    let u = s.column(plantarflexion::EMG)?.to_vec();
    Ok((t, l, u))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_plain_text_with_comments_and_bom() {
        let s = Signals::from_bytes("\u{feff}# c\nt, x\n0, 1\n\n0.5,2.5\n".as_bytes()).unwrap();
        assert_eq!(s.names, ["t", "x"]);
        assert_eq!(s.column("x").unwrap(), [1.0, 2.5]);
        assert!(matches!(s.column("y"), Err(SignalsError::MissingColumn { .. })));
        let e = Signals::from_bytes(b"t,x\n0,1\n1\n").unwrap_err();
        assert_eq!(e.to_string(), "line 3: 1 cells, but the header has 2 columns");
        let e = Signals::from_bytes(b"t,x\n0,nan\n").unwrap_err();
        assert_eq!(e.to_string(), "line 2: column `x` = `nan` is not a finite number");
    }

    #[test]
    fn non_increasing_times_name_both_lines() {
        let s = Signals::from_bytes(b"t,x\n0,1\n# note\n0.5,1\n\n0.5,2\n1,3\n").unwrap();
        assert_eq!(s.lines, [2, 4, 6, 7]);
        let e = s.increasing_column("t").unwrap_err();
        assert_eq!(
            e.to_string(),
            "line 6: `t` = 0.5 must be greater than 0.5 (line 4): the samples must be in \
             strictly increasing order"
        );
        assert!(s.increasing_column("x").is_err());
        let ok = Signals::from_bytes(b"t\n0\n1e-9\n2\n").unwrap();
        assert_eq!(ok.increasing_column("t").unwrap(), [0.0, 1e-9, 2.0]);
    }

    #[test]
    fn binary_bytes_are_escaped_in_messages() {
        let e = Signals::from_bytes(b"t,x\n0,\x001\n").unwrap_err();
        assert_eq!(e.to_string(), "line 2: column `x` = `\\01` is not a finite number");
        let s = Signals::from_bytes(b"t\x1b,x\n0,1\n").unwrap();
        let e = s.column("t").unwrap_err().to_string();
        assert_eq!(e, "no column `t` in the signal file; columns: t\\u{1b}, x");
    }

    #[test]
    fn built_in_data_have_the_documented_shape() {
        // README of the data: 240 001 rows, 0–60 s at 4 kHz; 11 energies at 1.96 … 51.96 s.
        let s = plantarflexion::signals().unwrap();
        let t = s.column(plantarflexion::TIME).unwrap();
        assert_eq!(t.len(), 240_001);
        assert_eq!((t[0], t[240_000]), (0.0, 60.0));
        let m = plantarflexion::measured().unwrap();
        assert_eq!(m.len(), 11);
        assert!((m[0].0 - 1.96).abs() < 1e-9 && m[0].1 == 0.0);
    }
}
