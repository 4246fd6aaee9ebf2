//! How results are written: exact number formatting ([`num`]), the output destination
//! ([`emit`]: a file or stdout), and the formats — `table` (aligned text columns),
//! `csv` (the csv crate's writer and metric cells), `json` (serde_json, whole or row by
//! row) and `svg`
//! (hand-written line charts). Commands build their rows; these modules only format.

use std::io::Write;
use std::path::Path;

use crate::error::CliError;

pub mod csv;
pub mod json;
pub mod svg;
pub mod table;

pub use json::{Json, text as json_text};

/// Format `x` with the shortest digits that parse back to exactly `x`.
///
/// Plain decimals for `1e-5 ≤ |x| < 1e16` (and 0), scientific notation otherwise.
pub fn num(x: f64) -> String {
    hill_core::Num(x).to_string()
}

/// Write `text` to the file `path`, or to `out` when there is none.
///
/// # Errors
/// [`CliError::Write`] naming the file (or stdout).
pub fn emit(path: Option<&Path>, out: &mut dyn Write, text: &str) -> Result<(), CliError> {
    let result = match path {
        Some(p) => std::fs::write(p, text),
        None => out.write_all(text.as_bytes()).and_then(|()| out.flush()),
    };
    result.map_err(|source| CliError::Write { path: path.map(Path::to_path_buf), source })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_exact_and_short() {
        for x in [0.1, 1420.0, -0.00396, 1e-300, 6.02e23, 0.0, 1.0 / 3.0] {
            assert_eq!(num(x).parse::<f64>().unwrap().to_bits(), x.to_bits());
        }
        assert_eq!(num(0.1), "0.1");
        assert_eq!(num(1e-7), "1e-7");
        assert_eq!(num(1e20), "1e20");
    }
}
