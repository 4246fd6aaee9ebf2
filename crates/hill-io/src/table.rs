//! Reading CSV tables (RFC 4180) with BurntSushi's `csv` crate: the states of `hill eval`
//! and the rows of a sweep grid.
//!
//! A table is a header line of column names, then one record per line. Fields may be
//! quoted (`"a, b"`, `""` for a quote inside), lines may end in LF or CRLF, a UTF-8 byte
//! order mark before the header is skipped, lines starting with `#` and blank lines are
//! ignored, and spaces around fields are trimmed. [`CsvTable`] reads one record at a time
//! into a reused buffer, so a file of any length is read in bounded memory; every error
//! ([`CsvError`]) carries its 1-based line number and, where one is concerned, the column.
//!
//! Line numbers are counted here, not taken from the `csv` crate's record positions (which
//! point before skipped comment and blank lines and count CRLF late): the input passes
//! through [`Lines`], which turns CRLF and lone CR into LF and ends the input with a LF, so
//! that a record's first line is the reader's line after it, less one, less the line breaks
//! inside its quoted fields.

use std::fmt;
use std::io::{self, Read};

use csv::{ReaderBuilder, StringRecord};

use crate::printable::printable;

/// Why a CSV table could not be read.
#[derive(Debug)]
#[non_exhaustive]
pub enum CsvError {
    /// The input could not be read.
    Read(io::Error),
    /// The CSV itself is malformed (e.g. invalid UTF-8), at `line` if known.
    Syntax {
        /// 1-based line number, if known.
        line: Option<u64>,
        /// The `csv` crate's description.
        message: String,
    },
    /// There is no header line.
    Empty {
        /// What the header should contain.
        expected: String,
    },
    /// A header name is not a known column.
    UnknownColumn {
        /// 1-based line number of the header.
        line: u64,
        /// The name as written.
        column: String,
        /// The closest known name, if one is close.
        suggestion: Option<String>,
        /// The known names, comma-separated.
        allowed: String,
    },
    /// A header name is empty.
    EmptyColumn {
        /// 1-based line number of the header.
        line: u64,
        /// 1-based position of the empty name.
        position: usize,
    },
    /// A header name appears twice.
    DuplicateColumn {
        /// 1-based line number of the header.
        line: u64,
        /// The repeated name.
        column: String,
    },
    /// A required column is absent from the header.
    MissingColumn {
        /// 1-based line number of the header.
        line: u64,
        /// The absent column.
        column: String,
        /// What the header needs.
        required: String,
    },
    /// A record has a different number of fields than the header.
    FieldCount {
        /// 1-based line number of the record.
        line: u64,
        /// 1-based line number of the header.
        header_line: u64,
        /// Fields in the header.
        expected: usize,
        /// Fields in the record.
        found: usize,
    },
    /// A field that must be a number is not one.
    NotANumber {
        /// 1-based line number of the record.
        line: u64,
        /// The column's name.
        column: String,
        /// The field as written.
        value: String,
    },
    /// A field has a value outside the allowed set.
    BadValue {
        /// 1-based line number of the record.
        line: u64,
        /// The column's name.
        column: String,
        /// The field as written.
        value: String,
        /// The allowed values, in words.
        allowed: String,
    },
}

impl CsvError {
    /// Return the 1-based line number the error is on, if it is on one.
    pub fn line(&self) -> Option<u64> {
        match self {
            CsvError::Read(_) | CsvError::Empty { .. } => None,
            CsvError::Syntax { line, .. } => *line,
            CsvError::UnknownColumn { line, .. }
            | CsvError::EmptyColumn { line, .. }
            | CsvError::DuplicateColumn { line, .. }
            | CsvError::MissingColumn { line, .. }
            | CsvError::FieldCount { line, .. }
            | CsvError::NotANumber { line, .. }
            | CsvError::BadValue { line, .. } => Some(*line),
        }
    }

    fn from_csv(e: csv::Error) -> CsvError {
        let line = e.position().map(csv::Position::line);
        match e.into_kind() {
            csv::ErrorKind::Io(e) => CsvError::Read(e),
            kind => {
                let message = match kind {
                    csv::ErrorKind::Utf8 { err, .. } => format!("invalid UTF-8 ({err})"),
                    other => format!("{other:?}"),
                };
                CsvError::Syntax { line, message }
            }
        }
    }
}

impl fmt::Display for CsvError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(line) = self.line() {
            write!(f, "line {line}: ")?;
        }
        match self {
            CsvError::Read(e) => write!(f, "cannot read the CSV input: {e}"),
            CsvError::Syntax { message, .. } => write!(f, "malformed CSV: {message}"),
            CsvError::Empty { expected } => {
                write!(f, "empty input: expected a header line {expected}")
            }
            CsvError::UnknownColumn { column, suggestion, allowed, .. } => {
                write!(f, "unknown column `{}`", printable(column))?;
                if let Some(s) = suggestion {
                    write!(f, "; did you mean `{s}`?")?;
                }
                write!(f, " (columns: {allowed})")
            }
            CsvError::EmptyColumn { position, .. } => {
                write!(f, "empty column name at position {position} of the header")
            }
            CsvError::DuplicateColumn { column, .. } => {
                write!(f, "column `{}` appears twice", printable(column))
            }
            CsvError::MissingColumn { column, required, .. } => {
                write!(f, "missing column `{column}`: the header needs {required}")
            }
            CsvError::FieldCount { header_line, expected, found, .. } => write!(
                f,
                "expected {expected} fields as in the header (line {header_line}), found {found}"
            ),
            CsvError::NotANumber { column, value, .. } => {
                write!(f, "`{}` = `{}` is not a number", printable(column), printable(value))
            }
            CsvError::BadValue { column, value, allowed, .. } => {
                write!(f, "`{}` = `{}` must be {allowed}", printable(column), printable(value))
            }
        }
    }
}

impl std::error::Error for CsvError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            CsvError::Read(e) => Some(e),
            _ => None,
        }
    }
}

/// A CSV table being read: the header, then one record at a time.
///
/// # Examples
/// ```
/// let text = "\u{feff}# states\r\nname,\"x, m\"\r\n\r\n\"a \"\"b\"\"\", 1.5\r\n";
/// let mut t = hill_io::CsvTable::new(text.as_bytes(), "name,x")?;
/// assert_eq!(t.header(), ["name", "x, m"]);
/// assert!(t.next_record()?);
/// assert_eq!((t.line(), t.field(0)), (4, "a \"b\""));
/// assert_eq!(t.number(1)?, 1.5);
/// assert!(!t.next_record()?);
/// # Ok::<(), hill_io::CsvError>(())
/// ```
pub struct CsvTable<R> {
    reader: csv::Reader<Lines<R>>,
    header: Vec<String>,
    header_line: u64,
    record: StringRecord,
    line: u64,
}

/// An input with LF line ends only, ending in a LF (see the module documentation).
struct Lines<R> {
    inner: R,
    /// The last byte passed on was a CR turned into LF: drop a LF that follows.
    after_cr: bool,
    /// The last byte passed on, if any.
    last: Option<u8>,
    /// The final LF was added (or was not needed).
    finished: bool,
    /// Bytes passed on.
    total: u64,
}

impl<R: Read> Read for Lines<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        if buf.is_empty() {
            return Ok(0);
        }
        loop {
            let n = self.inner.read(buf)?;
            if n == 0 {
                if self.finished || matches!(self.last, None | Some(b'\n')) {
                    self.finished = true;
                    return Ok(0);
                }
                self.finished = true;
                self.total += 1;
                buf[0] = b'\n';
                return Ok(1);
            }
            let mut out = 0;
            for i in 0..n {
                let b = buf[i];
                let skip = b == b'\n' && self.after_cr;
                self.after_cr = b == b'\r';
                if !skip {
                    buf[out] = if b == b'\r' { b'\n' } else { b };
                    out += 1;
                }
            }
            if out > 0 {
                self.last = Some(buf[out - 1]);
                self.total += out as u64;
                return Ok(out);
            }
        }
    }
}

impl<R> fmt::Debug for CsvTable<R> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("CsvTable")
            .field("header", &self.header)
            .field("header_line", &self.header_line)
            .field("line", &self.line)
            .finish_non_exhaustive()
    }
}

impl<R: Read> CsvTable<R> {
    /// Start reading `input` and read its header line.
    ///
    /// `expected` describes the header for the error of an empty input.
    ///
    /// # Errors
    /// [`CsvError::Empty`] if there is no header, [`CsvError::EmptyColumn`] and
    /// [`CsvError::DuplicateColumn`] for bad names, read and syntax errors.
    pub fn new(input: R, expected: &str) -> Result<Self, CsvError> {
        let lines = Lines { inner: input, after_cr: false, last: None, finished: false, total: 0 };
        let reader = ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .comment(Some(b'#'))
            .from_reader(lines);
        let record = StringRecord::new();
        let mut t = CsvTable { reader, header: Vec::new(), header_line: 0, record, line: 0 };
        if !t.read()? {
            return Err(CsvError::Empty { expected: expected.to_owned() });
        }
        t.header_line = t.line();
        t.header = t.record.iter().map(str::to_owned).collect();
        for (i, name) in t.header.iter().enumerate() {
            let line = t.header_line;
            if name.is_empty() {
                return Err(CsvError::EmptyColumn { line, position: i + 1 });
            }
            if t.header[..i].contains(name) {
                return Err(CsvError::DuplicateColumn { line, column: name.clone() });
            }
        }
        Ok(t)
    }

    /// Read the next non-blank record; return `false` at the end of the input.
    fn read(&mut self) -> Result<bool, CsvError> {
        loop {
            if !self.reader.read_record(&mut self.record).map_err(CsvError::from_csv)? {
                return Ok(false);
            }
            let inner_breaks =
                self.record.iter().map(|f| f.matches('\n').count() as u64).sum::<u64>();
            // A quoted field still open at the end of the input took in the final LF, which
            // then ends no line of its own.
            let lines = self.reader.get_ref();
            let at_end = lines.finished && self.reader.position().byte() == lines.total;
            let open = at_end && self.record.iter().next_back().is_some_and(|f| f.ends_with('\n'));
            let end = if open { 0 } else { 1 };
            self.line = self.reader.position().line().saturating_sub(end + inner_breaks).max(1);
            self.record.trim();
            let blank = self.record.len() == 1 && self.record[0].is_empty();
            if !blank {
                return Ok(true);
            }
        }
    }

    /// Return the column names, trimmed and unquoted.
    pub fn header(&self) -> &[String] {
        &self.header
    }

    /// Return the 1-based line number of the header.
    pub fn header_line(&self) -> u64 {
        self.header_line
    }

    /// Return the position of the column `name`, if the header has it.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|n| n == name)
    }

    /// Read the next record; return `false` at the end of the input.
    ///
    /// # Errors
    /// [`CsvError::FieldCount`] if the record's length differs from the header's, read and
    /// syntax errors.
    pub fn next_record(&mut self) -> Result<bool, CsvError> {
        if !self.read()? {
            return Ok(false);
        }
        if self.record.len() != self.header.len() {
            return Err(CsvError::FieldCount {
                line: self.line(),
                header_line: self.header_line,
                expected: self.header.len(),
                found: self.record.len(),
            });
        }
        Ok(true)
    }

    /// Return the 1-based line number where the current record starts.
    pub fn line(&self) -> u64 {
        self.line
    }

    /// Return field `i` of the current record (trimmed, unquoted).
    ///
    /// # Panics
    /// If `i` is not below the number of columns.
    pub fn field(&self, i: usize) -> &str {
        &self.record[i]
    }

    /// Return the current record's fields.
    pub fn fields(&self) -> impl Iterator<Item = &str> {
        self.record.iter()
    }

    /// Return field `i` of the current record as a number.
    ///
    /// # Errors
    /// [`CsvError::NotANumber`] naming the line, the column and the field.
    ///
    /// # Panics
    /// If `i` is not below the number of columns.
    pub fn number(&self, i: usize) -> Result<f64, CsvError> {
        let f = &self.record[i];
        f.parse::<f64>().map_err(|_| CsvError::NotANumber {
            line: self.line(),
            column: self.header[i].clone(),
            value: f.to_owned(),
        })
    }

    /// Return a [`CsvError::BadValue`] for field `i` of the current record.
    pub fn bad_value(&self, i: usize, allowed: &str) -> CsvError {
        CsvError::BadValue {
            line: self.line(),
            column: self.header[i].clone(),
            value: self.record[i].to_owned(),
            allowed: allowed.to_owned(),
        }
    }
}

/// Return the header error for `name`, which is not one of `known`, with the closest name.
pub fn unknown_column<'a>(
    line: u64,
    name: &str,
    known: impl Iterator<Item = &'a str> + Clone,
) -> CsvError {
    CsvError::UnknownColumn {
        line,
        column: name.to_owned(),
        suggestion: crate::closest(name, known.clone()).map(str::to_owned),
        allowed: known.collect::<Vec<_>>().join(", "),
    }
}
