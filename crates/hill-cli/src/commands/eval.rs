//! `hill eval`: evaluate the MTC model (Eq. 16–19 per state, through hill-core's batch) for the
//! states of a CSV file (`l_CE,l_MTC,dot_l_MTC,q[,muscle]`), as CSV or JSON, streaming.
//!
//! The states are read record by record ([`hill_io::StatesReader`], RFC 4180 with the
//! `csv` crate), evaluated in chunks of [`CHUNK`] rows with
//! [`batch::evaluate_selected_each_parallel`] and written chunk by chunk, so memory stays bounded
//! by one chunk whatever the file's length. A chunk's rows are written only once the whole
//! chunk has succeeded: an input of up to [`CHUNK`] rows gives all of its output or none,
//! a longer one keeps the chunks before a bad row. The output repeats the input columns
//! and adds the output columns ([`OUTPUTS`], or those `--outputs` names, in its order,
//! computed alone through [`batch::evaluate_selected_each_parallel`]) and with
//! `--jacobian` the partial derivatives (`eval/jacobian.rs`); since all those columns are passed
//! over when read, an output file reads back through `hill eval` unchanged.

use std::fs::File;
use std::io::{BufReader, BufWriter, IsTerminal, Read, Write};
use std::path::Path;

use hill_core::batch::{self, Column, Selected};
use hill_core::{ModelVariant, MtcInput, MtcOutput, Muscle};
use hill_io::{CsvError, MUSCLE_NAMES, State, StatesReader};
use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};

use crate::args::{DataFormat, EvalArgs};
use crate::error::{CliError, finite};
use crate::render::{csv as csv_out, num};

/// The output columns, after the input columns.
pub const OUTPUTS: [&str; 9] =
    ["F_MTC", "dot_l_CE", "F_SEE", "F_PEE", "F_isom", "F_CE", "F_SDE", "branch", "flags"];

/// States evaluated per batch call (the memory bound of a run).
pub const CHUNK: usize = 1 << 14;

mod jacobian;

/// The output columns, after the input columns, when `--outputs` is not given: the core's
/// order with `F_MTC` first (the names of [`OUTPUTS`]).
fn default_outputs() -> Vec<Column> {
    let mut columns = Column::ALL.to_vec();
    columns.swap(0, 1);
    columns
}

/// Parse `--outputs` (names as the output header prints them, any ASCII case).
///
/// # Errors
/// [`CliError::Usage`] for an unknown or repeated name, listing the valid ones.
fn output_columns(names: Option<&[String]>) -> Result<Vec<Column>, CliError> {
    let Some(names) = names else { return Ok(default_outputs()) };
    let valid = || default_outputs().iter().map(|c| c.name()).collect::<Vec<_>>().join(", ");
    let mut columns = Vec::with_capacity(names.len());
    for name in names.iter().map(|n| n.trim()) {
        let c = Column::from_name(name).ok_or_else(|| {
            CliError::Usage(format!("unknown output `{name}` (valid outputs: {})", valid()))
        })?;
        if columns.contains(&c) {
            return Err(CliError::Usage(format!("output `{name}` is listed twice")));
        }
        columns.push(c);
    }
    if columns.is_empty() {
        return Err(CliError::Usage(format!("--outputs is empty (valid outputs: {})", valid())));
    }
    Ok(columns)
}

/// What `hill eval` writes after the input columns.
struct Outputs {
    /// The output columns computed and written, in order.
    columns: Vec<Column>,
    /// With `--jacobian`: the partial-derivative columns and kinks too.
    jacobian: bool,
}

/// Run `hill eval`.
///
/// # Errors
/// Unreadable input or parameter file, a bad header or row (with its line), write errors.
/// The rows before a bad row have been written when its error is returned.
pub fn run(args: &EvalArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let s = super::load_scenario(args.params.as_deref())?;
    let muscles = [s.flexor.validate()?, s.extensor.validate()?];
    let outputs =
        Outputs { columns: output_columns(args.outputs.as_deref())?, jacobian: args.jacobian };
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
    let threads = args.threads as usize;
    let result = evaluate(input, sink, args.format, &muscles, variant, threads, &outputs);
    let flushed = sink.flush().map_err(|e| write_error(target, e));
    result.and(flushed)
}

fn write_error(path: Option<&Path>, source: std::io::Error) -> CliError {
    CliError::Write { path: path.map(Path::to_path_buf), source }
}

/// What `hill eval` says on stderr before reading states typed at a terminal, so that a
/// call without `--input` does not look like a hang.
pub const TERMINAL_NOTICE: &str = "hill eval: reading states from the terminal: a header \
line l_CE,l_MTC,dot_l_MTC,q[,muscle], then one state per line; end the input with Ctrl-D \
(Ctrl-Z, Enter on Windows), or give a file with --input FILE";

fn open_input(path: Option<&Path>) -> Result<Box<dyn Read>, CliError> {
    match path {
        Some(p) if p != Path::new("-") => match File::open(p) {
            Ok(f) => Ok(Box::new(BufReader::new(f))),
            Err(source) => Err(CliError::Read { path: Some(p.to_path_buf()), source }),
        },
        _ => {
            let stdin = std::io::stdin();
            if stdin.is_terminal() {
                // The notice is a courtesy: a closed stderr must not stop the evaluation.
                let _ = writeln!(std::io::stderr(), "{TERMINAL_NOTICE}");
            }
            Ok(Box::new(stdin.lock()))
        }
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
    columns: Vec<Column>,
}

/// The row format with its buffer.
enum Format {
    Csv(Box<csv::Writer<Vec<u8>>>),
    Json { buf: Vec<u8>, rows: usize },
}

/// One row of the JSON output: line, muscle, inputs, the selected outputs in order
/// (branch as its name, flags as a list of names) and the partials with `--jacobian`.
struct JsonRow<'a> {
    line: u64,
    muscle: &'a str,
    input: &'a MtcInput,
    output: &'a MtcOutput,
    columns: &'a [Column],
    partials: Option<&'a jacobian::Partials>,
}

impl Serialize for JsonRow<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(None)?;
        map.serialize_entry("line", &self.line)?;
        map.serialize_entry("muscle", self.muscle)?;
        let i = self.input;
        for (k, x) in INPUTS.iter().zip([i.l_ce, i.l_mtc, i.dot_l_mtc, i.q]) {
            map.serialize_entry(k, &x)?;
        }
        let o = self.output;
        for &c in self.columns {
            match c {
                Column::Branch => map.serialize_entry(c.name(), &o.branch)?,
                Column::Flags => map.serialize_entry(c.name(), &o.flags)?,
                _ => map.serialize_entry(c.name(), &number(o, c))?,
            }
        }
        if let Some(p) = self.partials {
            for (name, x) in jacobian::names().zip(p.values) {
                map.serialize_entry(&name, &x)?;
            }
            map.serialize_entry(jacobian::KINKS, &p.kinks.to_string())?;
        }
        map.end()
    }
}

/// The input columns, as `hill eval` names them.
const INPUTS: [&str; 4] = ["l_CE", "l_MTC", "dot_l_MTC", "q"];

/// The real output `c` of `o` (`None` for branch and flags).
fn number(o: &MtcOutput, c: Column) -> Option<f64> {
    Some(match c {
        Column::DotLCe => o.dot_l_ce,
        Column::FMtc => o.f_mtc,
        Column::FSee => o.f_see,
        Column::FPee => o.f_pee,
        Column::FIsom => o.f_isom,
        Column::FCe => o.f_ce,
        Column::FSde => o.f_sde,
        Column::Branch | Column::Flags => return None,
    })
}

/// Output `c` of `o` as a CSV cell (numbers as [`num`] prints them, flags joined by `|`).
fn text(o: &MtcOutput, c: Column) -> String {
    match c {
        Column::Branch => o.branch.name().to_owned(),
        Column::Flags => o.flags.to_string(),
        _ => number(o, c).map_or_else(String::new, num),
    }
}

impl<'w> Sink<'w> {
    fn start(
        format: DataFormat,
        out: &'w mut dyn Write,
        header: &[&str],
        variant: ModelVariant,
        outputs: &Outputs,
    ) -> Result<Self, CliError> {
        let format = match format {
            DataFormat::Csv => {
                let mut w = csv_out::writer(Vec::new());
                let mut names: Vec<String> = header.iter().map(|&h| h.to_owned()).collect();
                names.extend(outputs.columns.iter().map(|c| c.name().to_owned()));
                if outputs.jacobian {
                    names.extend(jacobian::names().chain([jacobian::KINKS.to_owned()]));
                }
                w.write_record(&names).map_err(csv_out::error)?;
                Format::Csv(Box::new(w))
            }
            DataFormat::Json => {
                let model = serde_json::to_string(variant.name()).unwrap_or_default();
                let buf = format!("{{\"model\": {model}, \"rows\": [").into_bytes();
                Format::Json { buf, rows: 0 }
            }
        };
        Ok(Sink { out, format, columns: outputs.columns.clone() })
    }

    fn row(
        &mut self,
        state: &State,
        fields: &[String],
        o: &MtcOutput,
        partials: Option<&jacobian::Partials>,
    ) -> Result<(), CliError> {
        match &mut self.format {
            Format::Csv(w) => {
                let mut record: Vec<String> = fields.to_vec();
                record.extend(self.columns.iter().map(|&c| text(o, c)));
                if let Some(p) = partials {
                    record.extend(p.values.iter().map(|&x| num(x)));
                    record.push(p.kinks.to_string());
                }
                w.write_record(&record).map_err(csv_out::error)
            }
            Format::Json { buf, rows } => {
                buf.extend_from_slice(if *rows == 0 { b"\n  " } else { b",\n  " });
                *rows += 1;
                let row = JsonRow {
                    line: state.line,
                    muscle: MUSCLE_NAMES[state.muscle],
                    input: &state.input,
                    output: o,
                    columns: &self.columns,
                    partials,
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
    outputs: &Outputs,
) -> Result<(), CliError> {
    // Every column `hill eval` may write is passed over, so that any output reads back.
    let derived: Vec<String> = jacobian::names().chain([jacobian::KINKS.to_owned()]).collect();
    let pass_over: Vec<&str> =
        OUTPUTS.into_iter().chain(derived.iter().map(String::as_str)).collect();
    let mut reader = StatesReader::new(input, &pass_over).map_err(csv_error)?;
    let header = reader.table().header();
    let echo: Vec<usize> = (0..header.len()).filter(|&i| !reader.is_passed_over(i)).collect();
    let names: Vec<&str> = echo.iter().map(|&i| header[i].as_str()).collect();
    let mut sink = Sink::start(format, out, &names, variant, outputs)?;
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
        let failed = evaluate_chunk(&chunk, &echo, muscles, variant, threads, outputs, &mut sink)?;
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
    outputs: &Outputs,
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
    let mut out = Selected::from(cols.outputs());
    for c in Column::ALL.into_iter().filter(|c| !outputs.columns.contains(c)) {
        match c {
            Column::DotLCe => out.dot_l_ce = None,
            Column::FMtc => out.f_mtc = None,
            Column::FSee => out.f_see = None,
            Column::FPee => out.f_pee = None,
            Column::FIsom => out.f_isom = None,
            Column::FCe => out.f_ce = None,
            Column::FSde => out.f_sde = None,
            Column::Branch => out.branch = None,
            Column::Flags => out.flags = None,
        }
    }
    let result =
        batch::evaluate_selected_each_parallel(muscles, &which, variant, &inputs, out, threads);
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
        let numbers = outputs.columns.iter().filter_map(|&c| number(&o, c).map(|x| (c, x)));
        if let Some((c, x)) = numbers.clone().find(|(_, x)| !x.is_finite()) {
            failed = Some(finite(|| format!("line {}: {c}", state.line), x).unwrap_err());
            break;
        }
        let partials = if outputs.jacobian {
            match jacobian::partials(state, &muscles[state.muscle], variant) {
                Ok(p) => Some(p),
                Err(e) => {
                    failed = Some(e);
                    break;
                }
            }
        } else {
            None
        };
        sink.row(state, &chunk.fields[i * width..(i + 1) * width], &o, partials.as_ref())?;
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

    fn eval_with(
        text: &str,
        threads: usize,
        format: DataFormat,
        outputs: &Outputs,
    ) -> (String, Result<(), CliError>) {
        let mut out = Vec::new();
        let v = ModelVariant::Haeufle2014;
        let r = evaluate(text.as_bytes(), &mut out, format, &muscles(), v, threads, outputs);
        (String::from_utf8(out).unwrap(), r)
    }

    fn eval(text: &str, threads: usize) -> (String, Result<(), CliError>) {
        let all = Outputs { columns: default_outputs(), jacobian: false };
        eval_with(text, threads, DataFormat::Csv, &all)
    }

    #[test]
    fn default_outputs_are_the_documented_columns() {
        let names: Vec<&str> = default_outputs().iter().map(|c| c.name()).collect();
        assert_eq!(names, OUTPUTS);
    }

    #[test]
    fn outputs_select_columns_in_the_given_order() {
        let names = |s: &str| s.split(',').map(String::from).collect::<Vec<_>>();
        let cols = output_columns(Some(&names("f_mtc,dot_l_CE"))).unwrap();
        assert_eq!(cols, [Column::FMtc, Column::DotLCe]);
        let e = output_columns(Some(&names("dot_l_CE,force"))).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(
            e.to_string().contains("unknown output `force` (valid outputs: F_MTC, dot_l_CE"),
            "{e}"
        );
        assert!(output_columns(Some(&names("F_MTC,F_MTC"))).is_err());
        let text = "l_CE,l_MTC,dot_l_MTC,q\n0.09,0.27,0.1,0.5\n";
        let (all, r) = eval(text, 1);
        r.unwrap();
        let two = Outputs { columns: vec![Column::DotLCe, Column::FMtc], jacobian: false };
        let (csv, r) = eval_with(text, 1, DataFormat::Csv, &two);
        r.unwrap();
        assert!(csv.starts_with("l_CE,l_MTC,dot_l_MTC,q,dot_l_CE,F_MTC\n"), "{csv}");
        // The full output's F_MTC (column 4) and dot_l_CE (column 5), swapped.
        let full: Vec<&str> = all.lines().nth(1).unwrap().split(',').collect();
        let want = format!("0.09,0.27,0.1,0.5,{},{}", full[5], full[4]);
        assert_eq!(csv.lines().nth(1).unwrap(), want);
        let (json, r) = eval_with(text, 1, DataFormat::Json, &two);
        r.unwrap();
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        let row = v["rows"][0].as_object().unwrap();
        let keys: Vec<&str> = row.keys().map(String::as_str).collect();
        assert!(keys.contains(&"dot_l_CE") && keys.contains(&"F_MTC"), "{json}");
        assert!(!keys.contains(&"F_SEE") && !keys.contains(&"flags"), "{json}");
        assert_eq!(
            row["F_MTC"].as_f64().unwrap().to_string(),
            full[4].parse::<f64>().unwrap().to_string()
        );
    }

    #[test]
    fn jacobian_columns_follow_the_selected_outputs_and_read_back() {
        let text = "l_CE,l_MTC,dot_l_MTC,q\n0.09,0.27,0.1,0.5\n";
        let jac = Outputs { columns: vec![Column::FMtc], jacobian: true };
        let (csv, r) = eval_with(text, 1, DataFormat::Csv, &jac);
        r.unwrap();
        let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
        assert_eq!(header.len(), 4 + 1 + 16 + 1, "{csv}");
        assert_eq!(header[5], "d_dot_l_CE/d_l_CE");
        assert_eq!(header[21], "kinks");
        // The output reads back as input (its derived columns passed over).
        let (again, r) = eval_with(&csv, 1, DataFormat::Csv, &jac);
        r.unwrap();
        assert_eq!(again, csv);
        let (json, r) = eval_with(text, 1, DataFormat::Json, &jac);
        r.unwrap();
        let v: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert!(v["rows"][0]["d_F_CE/d_q"].is_f64(), "{json}");
        assert!(v["rows"][0]["kinks"].is_string(), "{json}");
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
