//! The states file of `hill eval`: one MTC state (l_CE, l_MTC, l̇_MTC, q; SI units) per
//! CSV record, optionally with the muscle it belongs to.
//!
//! The header names the columns in any order: [`STATE_COLUMNS`] are required, [`MUSCLE`]
//! (`flexor` or `extensor`, default `flexor`) is optional, and the caller may list further
//! columns that are accepted and passed over (`hill eval` passes over its own output
//! columns, so that its output reads back). [`StatesReader`] reads one record at a time
//! ([`crate::CsvTable`]), so a file of any length is read in bounded memory.

use std::io::Read;

use hill_core::MtcInput;

use crate::table::{CsvError, CsvTable, unknown_column};

/// The state columns every states file has, in [`MtcInput`] order.
pub const STATE_COLUMNS: [&str; 4] = ["l_CE", "l_MTC", "dot_l_MTC", "q"];

/// The optional muscle column.
pub const MUSCLE: &str = "muscle";

/// The values of the muscle column, by muscle index (0 flexor, 1 extensor).
pub const MUSCLE_NAMES: [&str; 2] = ["flexor", "extensor"];

/// One state of a states file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// 1-based line number of its record.
    pub line: u64,
    /// The MTC state.
    pub input: MtcInput,
    /// The muscle: an index into [`MUSCLE_NAMES`].
    pub muscle: usize,
}

/// A states file being read.
///
/// # Examples
/// ```
/// let text = "q,l_CE,l_MTC,dot_l_MTC,muscle\n0.5,0.09,0.28,0,extensor\n";
/// let mut r = hill_io::StatesReader::new(text.as_bytes(), &[])?;
/// let s = r.next_state()?.expect("one state");
/// assert_eq!((s.line, s.muscle, s.input.l_ce, s.input.q), (2, 1, 0.09, 0.5));
/// assert!(r.next_state()?.is_none());
/// # Ok::<(), hill_io::CsvError>(())
/// ```
#[derive(Debug)]
pub struct StatesReader<R> {
    table: CsvTable<R>,
    inputs: [usize; 4],
    muscle: Option<usize>,
    passed_over: Vec<bool>,
}

impl<R: Read> StatesReader<R> {
    /// Read the header of the states file `input`; `pass_over` are further column names
    /// that are accepted and not read.
    ///
    /// # Errors
    /// [`CsvError::Empty`], [`CsvError::UnknownColumn`] (with the closest name),
    /// [`CsvError::DuplicateColumn`], [`CsvError::MissingColumn`], read and syntax errors.
    pub fn new(input: R, pass_over: &[&str]) -> Result<Self, CsvError> {
        let table = CsvTable::new(input, &STATE_COLUMNS.join(","))?;
        let line = table.header_line();
        let known =
            || STATE_COLUMNS.iter().copied().chain([MUSCLE]).chain(pass_over.iter().copied());
        let mut passed_over = Vec::with_capacity(table.header().len());
        for name in table.header() {
            if !known().any(|k| k == name) {
                return Err(unknown_column(line, name, known()));
            }
            passed_over.push(pass_over.contains(&name.as_str()));
        }
        let mut inputs = [0; 4];
        for (slot, c) in inputs.iter_mut().zip(STATE_COLUMNS) {
            *slot = table.column(c).ok_or_else(|| CsvError::MissingColumn {
                line,
                column: c.to_owned(),
                required: format!("{} (and optionally {MUSCLE})", STATE_COLUMNS.join(",")),
            })?;
        }
        let muscle = table.column(MUSCLE);
        Ok(StatesReader { table, inputs, muscle, passed_over })
    }

    /// Return the table (header, and the fields of the state last read).
    pub fn table(&self) -> &CsvTable<R> {
        &self.table
    }

    /// Return whether column `i` is one of the passed-over columns.
    pub fn is_passed_over(&self, i: usize) -> bool {
        self.passed_over[i]
    }

    /// Read the next state; `None` at the end of the file.
    ///
    /// # Errors
    /// [`CsvError::FieldCount`], [`CsvError::NotANumber`], [`CsvError::BadValue`] for a
    /// muscle other than `flexor`/`extensor`, each with its line; read and syntax errors.
    pub fn next_state(&mut self) -> Result<Option<State>, CsvError> {
        if !self.table.next_record()? {
            return Ok(None);
        }
        let t = &self.table;
        let [a, b, c, d] = self.inputs;
        let input = MtcInput {
            l_ce: t.number(a)?,
            l_mtc: t.number(b)?,
            dot_l_mtc: t.number(c)?,
            q: t.number(d)?,
        };
        let muscle = match self.muscle {
            None => 0,
            Some(i) => MUSCLE_NAMES
                .iter()
                .position(|m| *m == t.field(i))
                .ok_or_else(|| t.bad_value(i, "flexor or extensor"))?,
        };
        Ok(Some(State { line: t.line(), input, muscle }))
    }
}
