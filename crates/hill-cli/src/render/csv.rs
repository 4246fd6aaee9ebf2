//! CSV output (RFC 4180) with the `csv` crate: a writer that quotes a field only when it
//! needs it and ends lines with LF, [`field`] for a single hand-written cell, and summary
//! metrics as cells (exact number, count, flag names joined by `|`, or an empty cell when
//! missing).

use std::io::Write;

use hill_core::arm::Metric;

use super::num;
use crate::error::CliError;

/// Return a CSV writer on `out`: fields quoted only when needed, LF line ends.
pub fn writer<W: Write>(out: W) -> csv::Writer<W> {
    csv::WriterBuilder::new().terminator(csv::Terminator::Any(b'\n')).from_writer(out)
}

/// Translate a CSV writer's error (writing to stdout or a buffer).
pub fn error(e: csv::Error) -> CliError {
    let source = match e.into_kind() {
        csv::ErrorKind::Io(e) => e,
        other => std::io::Error::other(format!("{other:?}")),
    };
    CliError::Write { path: None, source }
}

/// Return the text a [`writer`] on a `Vec` wrote.
///
/// # Errors
/// [`CliError::Write`] if the last records cannot be flushed.
pub fn text(w: csv::Writer<Vec<u8>>) -> Result<String, CliError> {
    let bytes =
        w.into_inner().map_err(|e| CliError::Write { path: None, source: e.into_error() })?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Return `field` quoted as CSV needs it (for a header or cell written by hand).
pub fn field(field: &str) -> String {
    if field.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", field.replace('"', "\"\""))
    } else {
        field.to_owned()
    }
}

/// Return a metric as a CSV cell (empty when missing).
pub fn metric_cell(m: Metric) -> String {
    match m {
        Metric::Real(x) => num(x),
        Metric::Missing => String::new(),
        Metric::Count(n) => n.to_string(),
        Metric::Flags(f) => f.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_single_field_is_quoted_when_needed() {
        assert_eq!(field("plain"), "plain");
        assert_eq!(field("a, \"b\""), "\"a, \"\"b\"\"\"");
    }

    #[test]
    fn fields_are_quoted_only_when_needed() {
        let mut w = writer(Vec::new());
        w.write_record(["plain", "a, \"b\"", "two\nlines", ""]).unwrap();
        assert_eq!(text(w).unwrap(), "plain,\"a, \"\"b\"\"\",\"two\nlines\",\n");
    }
}
