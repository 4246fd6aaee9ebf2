//! `hill eval`: evaluate the MTC model (Eq. 16–19 per state, through hill-core's batch) for the
//! states of a CSV file (`l_CE,l_MTC,dot_l_MTC,q[,muscle]`), as CSV or JSON, streaming.
//!
//! The states are read record by record ([`hill_io::StatesReader`], RFC 4180 with the
//! `csv` crate), evaluated in chunks of [`CHUNK`] rows with
//! [`batch::evaluate_each_parallel`] and written chunk by chunk, so memory stays bounded
//! by one chunk whatever the file's length. A chunk's rows are written only once the whole
//! chunk has succeeded: an input of up to [`CHUNK`] rows gives all of its output or none,
//! a longer one keeps the chunks before a bad row. The output repeats the input columns
//! and adds [`OUTPUTS`]; since those columns are passed over when read, an output file
//! reads back through `hill eval` unchanged.

use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::Path;

use hill_core::batch;
use hill_core::{ModelVariant, MtcInput, MtcOutput, Muscle};
use hill_io::{CsvError, MUSCLE_NAMES, State, StatesReader};
use serde::Serialize;

use crate::args::{DataFormat, EvalArgs};
use crate::error::{CliError, finite};
use crate::render::{csv as csv_out, num};

/// The output columns, after the input columns.
pub const OUTPUTS: [&str; 9] =
    ["F_MTC", "dot_l_CE", "F_SEE", "F_PEE", "F_isom", "F_CE", "F_SDE", "branch", "flags"];

/// States evaluated per batch call (the memory bound of a run).
pub const CHUNK: usize = 1 << 14;

/// Run `hill eval`.
///
/// # Errors
/// Unreadable input or parameter file, a bad header or row (with its line), write errors.
/// The rows before a bad row have been written when its error is returned.
pub fn run(args: &EvalArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let s = super::load_scenario(args.params.as_deref())?;
    let muscles = [s.flexor.validate()?, s.extensor.validate()?];
    let input = open_input(args.input.as_deref())?;
    let target = args.output.as_deref();
    let mut file;
    let mut stdout;
    let sink: &mut dyn Write = match target {
        Some(p) => {
            let f = File::create(p).map_err(|source| write_error(Some(p), source))?;
            file = BufWriter::new(f);
            &mut file
        }
        None => {
            stdout = BufWriter::new(out);
            &mut stdout
        }
    };
    let variant = args.model.into();
    let result = evaluate(input, sink, args.format, &muscles, variant, args.threads as usize);
    let flushed = sink.flush().map_err(|e| write_error(target, e));
    result.and(flushed)
}

fn write_error(path: Option<&Path>, source: std::io::Error) -> CliError {
    CliError::Write { path: path.map(Path::to_path_buf), source }
}

fn open_input(path: Option<&Path>) -> Result<Box<dyn Read>, CliError> {
    match path {
        Some(p) if p != Path::new("-") => match File::open(p) {
            Ok(f) => Ok(Box::new(BufReader::new(f))),
            Err(source) => Err(CliError::Read { path: Some(p.to_path_buf()), source }),
        },
        _ => Ok(Box::new(std::io::stdin().lock())),
    }
}

/// The rows of one chunk: the states and the echoed fields, flat.
#[derive(Default)]
struct Chunk {
    states: Vec<State>,
    /// The echoed fields of every row, `echo.len()` per row.
    fields: Vec<String>,
}

/// Where the rows go: CSV or JSON, one row at a time into a buffer that
/// [`Sink::commit`] passes on to `out` (the rows of one chunk at most).
struct Sink<'w> {
    out: &'w mut dyn Write,
    format: Format,
}

/// The row format with its buffer.
enum Format {
    Csv(Box<csv::Writer<Vec<u8>>>),
    Json { buf: Vec<u8>, rows: usize },
}

/// One row of the JSON output.
#[derive(Serialize)]
struct JsonRow<'a> {
    line: u64,
    muscle: &'a str,
    #[serde(flatten)]
    input: &'a MtcInput,
    #[serde(flatten)]
    output: &'a MtcOutput,
}

impl<'w> Sink<'w> {
    fn start(
        format: DataFormat,
        out: &'w mut dyn Write,
        header: &[&str],
        variant: ModelVariant,
    ) -> Result<Self, CliError> {
        let format = match format {
            DataFormat::Csv => {
                let mut w = csv_out::writer(Vec::new());
                w.write_record(header.iter().chain(&OUTPUTS)).map_err(csv_out::error)?;
                Format::Csv(Box::new(w))
            }
            DataFormat::Json => {
                let model = serde_json::to_string(variant.name()).unwrap_or_default();
                let buf = format!("{{\"model\": {model}, \"rows\": [").into_bytes();
                Format::Json { buf, rows: 0 }
            }
        };
        Ok(Sink { out, format })
    }

    fn row(&mut self, state: &State, fields: &[String], o: &MtcOutput) -> Result<(), CliError> {
        match &mut self.format {
            Format::Csv(w) => {
                let numbers = [o.f_mtc, o.dot_l_ce, o.f_see, o.f_pee, o.f_isom, o.f_ce, o.f_sde];
                let cells = numbers.map(num);
                let flags = o.flags.to_string();
                let record = fields
                    .iter()
                    .map(String::as_str)
                    .chain(cells.iter().map(String::as_str))
                    .chain([o.branch.name(), flags.as_str()]);
                w.write_record(record).map_err(csv_out::error)
            }
            Format::Json { buf, rows } => {
                buf.extend_from_slice(if *rows == 0 { b"\n  " } else { b",\n  " });
                *rows += 1;
                let row = JsonRow {
                    line: state.line,
                    muscle: MUSCLE_NAMES[state.muscle],
                    input: &state.input,
                    output: o,
                };
                serde_json::to_writer(&mut *buf, &row).map_err(|e| write_error(None, e.into()))
            }
        }
    }

    /// Take the buffered text.
    fn take(&mut self) -> Result<Vec<u8>, CliError> {
        match &mut self.format {
            Format::Csv(w) => {
                let full = std::mem::replace(&mut **w, csv_out::writer(Vec::new()));
                full.into_inner().map_err(|e| write_error(None, e.into_error()))
            }
            Format::Json { buf, .. } => Ok(std::mem::take(buf)),
        }
    }

    /// Pass the buffered rows on to the output.
    fn commit(&mut self) -> Result<(), CliError> {
        let text = self.take()?;
        self.out.write_all(&text).map_err(|e| write_error(None, e))
    }

    /// Drop the buffered rows (of a failed chunk).
    fn discard(&mut self) {
        let _ = self.take();
    }

    /// Write the end of the output.
    fn finish(mut self) -> Result<(), CliError> {
        if let Format::Json { buf, rows } = &mut self.format {
            buf.extend_from_slice(if *rows == 0 { b"]}\n" } else { b"\n]}\n" });
        }
        self.commit()
    }
}

fn csv_error(e: CsvError) -> CliError {
    CliError::Csv { line: e.line().map_or(1, |l| l as usize), message: strip_line(&e) }
}

/// Return the message of `e` without its `line N: ` prefix (the CLI adds its own).
fn strip_line(e: &CsvError) -> String {
    let m = e.to_string();
    match e.line() {
        Some(l) => m.strip_prefix(&format!("line {l}: ")).map_or(m.clone(), str::to_owned),
        None => m,
    }
}

/// Evaluate every state of `input` with `muscles` = [flexor, extensor] on `threads`
/// threads and write the rows to `out` as `format`.
///
/// The first bad row in file order is reported, whatever the thread count: a chunk is
/// read up to its first unparsable row, its rows before that are evaluated and written,
/// and a failed evaluation or non-finite output before the unparsable row wins.
fn evaluate(
    input: impl Read,
    out: &mut dyn Write,
    format: DataFormat,
    muscles: &[Muscle; 2],
    variant: ModelVariant,
    threads: usize,
) -> Result<(), CliError> {
    let mut reader = StatesReader::new(input, &OUTPUTS).map_err(csv_error)?;
    let header = reader.table().header();
    let echo: Vec<usize> = (0..header.len()).filter(|&i| !reader.is_passed_over(i)).collect();
    let names: Vec<&str> = echo.iter().map(|&i| header[i].as_str()).collect();
    let mut sink = Sink::start(format, out, &names, variant)?;
    let mut chunk = Chunk::default();
    loop {
        chunk.states.clear();
        chunk.fields.clear();
        let mut unparsable = None;
        while chunk.states.len() < CHUNK {
            match reader.next_state() {
                Ok(Some(s)) => {
                    chunk.states.push(s);
                    let t = reader.table();
                    chunk.fields.extend(echo.iter().map(|&i| t.field(i).to_owned()));
                }
                Ok(None) => break,
                Err(e) => {
                    unparsable = Some(csv_error(e));
                    break;
                }
            }
        }
        let done = chunk.states.len() < CHUNK || unparsable.is_some();
        let failed = evaluate_chunk(&chunk, &echo, muscles, variant, threads, &mut sink)?;
        if let Some(e) = failed.or(unparsable) {
            sink.discard();
            return Err(e);
        }
        if done {
            return sink.finish();
        }
        sink.commit()?;
    }
}

/// Evaluate one chunk and buffer its rows; return the error of its first failing row, if
/// any.
fn evaluate_chunk(
    chunk: &Chunk,
    echo: &[usize],
    muscles: &[Muscle; 2],
    variant: ModelVariant,
    threads: usize,
    sink: &mut Sink<'_>,
) -> Result<Option<CliError>, CliError> {
    let rows = &chunk.states;
    let n = rows.len();
    let column = |f: fn(&MtcInput) -> f64| rows.iter().map(|r| f(&r.input)).collect::<Vec<_>>();
    let (l_ce, l_mtc) = (column(|i| i.l_ce), column(|i| i.l_mtc));
    let (dot_l_mtc, q) = (column(|i| i.dot_l_mtc), column(|i| i.q));
    let which: Vec<u32> = rows.iter().map(|r| r.muscle as u32).collect();
    let inputs = batch::Inputs { l_ce: &l_ce, l_mtc: &l_mtc, dot_l_mtc: &dot_l_mtc, q: &q };
    let mut cols = batch::Columns::new(n);
    let result =
        batch::evaluate_each_parallel(muscles, &which, variant, &inputs, cols.outputs(), threads);
    let (good, mut failed) = match result {
        Ok(()) => (n, None),
        Err(batch::BatchError::State { index, error }) => (
            index,
            Some(CliError::Csv { line: rows[index].line as usize, message: error.to_string() }),
        ),
        Err(e) => return Err(CliError::Usage(e.to_string())),
    };
    let width = echo.len();
    for (i, state) in rows.iter().enumerate().take(good) {
        let o = cols.row(i);
        let numbers = [o.f_mtc, o.dot_l_ce, o.f_see, o.f_pee, o.f_isom, o.f_ce, o.f_sde];
        if let Some((name, x)) = OUTPUTS.iter().zip(numbers).find(|(_, x)| !x.is_finite()) {
            failed = Some(finite(|| format!("line {}: {name}", state.line), x).unwrap_err());
            break;
        }
        sink.row(state, &chunk.fields[i * width..(i + 1) * width], &o)?;
    }
    Ok(failed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use hill_core::MuscleParams;

    fn muscles() -> [Muscle; 2] {
        [MuscleParams::flexor_2014(), MuscleParams::extensor_2014()].map(|p| p.validate().unwrap())
    }

    fn eval(text: &str, threads: usize) -> (String, Result<(), CliError>) {
        let mut out = Vec::new();
        let r = evaluate(
            text.as_bytes(),
            &mut out,
            DataFormat::Csv,
            &muscles(),
            ModelVariant::Haeufle2014,
            threads,
        );
        (String::from_utf8(out).unwrap(), r)
    }

    fn csv_line(e: CliError) -> usize {
        match e {
            CliError::Csv { line, .. } => line,
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn header_errors_name_the_column() {
        let e = eval("l_ce,l_MTC,dot_l_MTC,q\n", 1).1.unwrap_err();
        assert!(e.to_string().contains("did you mean `l_CE`?"), "{e}");
        let e = eval("\n# c\nl_CE,l_MTC,q\n", 1).1.unwrap_err();
        assert!(e.to_string().starts_with("line 3: missing column `dot_l_MTC`"), "{e}");
        assert_eq!(csv_line(eval("", 1).1.unwrap_err()), 1);
    }

    #[test]
    fn threads_report_the_first_bad_row_in_file_order_across_chunks() {
        // Two chunks and a bit: an invalid state in the second chunk, an unparsable line
        // in the third; the chunks before the bad row's are written.
        let n = 2 * CHUNK + 100;
        let header = "l_CE,l_MTC,dot_l_MTC,q\n";
        let mut lines: Vec<String> = vec!["0.09,0.28,0,0.5".into(); n];
        let bad_state = CHUNK + 7;
        let unparsable = 2 * CHUNK + 50;
        lines[bad_state] = "0.3,0.264,0,0.5".into();
        lines[unparsable] = "0.09,x,0,0.5".into();
        let text = format!("{header}{}\n", lines.join("\n"));
        for threads in [1, 2, 3] {
            let (out, r) = eval(&text, threads);
            assert_eq!(csv_line(r.unwrap_err()), bad_state + 2, "{threads} threads");
            assert_eq!(out.lines().count(), 1 + CHUNK, "header and the first chunk");
        }
        lines[bad_state] = "0.09,0.28,0,0.5".into();
        let text = format!("{header}{}\n", lines.join("\n"));
        let (out, r) = eval(&text, 2);
        assert_eq!(csv_line(r.unwrap_err()), unparsable + 2);
        assert_eq!(out.lines().count(), 1 + 2 * CHUNK, "header and two chunks");
        let (out, r) = eval("l_CE,l_MTC,dot_l_MTC,q\n0.09,0.28,0,0.5\n0.09,x,0,0.5\n", 1);
        assert!(r.is_err() && out.is_empty(), "one chunk: all or nothing");
        lines[unparsable] = "0.09,0.28,0,0.5".into();
        let text = format!("{header}{}\n", lines.join("\n"));
        let (one, r1) = eval(&text, 1);
        let (two, r2) = eval(&text, 2);
        assert!(r1.is_ok() && r2.is_ok());
        assert_eq!(one, two);
        assert_eq!(one.lines().count(), n + 1);
    }
}
