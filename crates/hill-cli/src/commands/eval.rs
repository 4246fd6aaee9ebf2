//! `hill eval`: evaluate the MTC model (Eq. 16–19 per state, through hill-core's batch)
//! for the states of a CSV file (`l_CE,l_MTC,dot_l_MTC,q[,muscle]`), as CSV or JSON.

use std::fmt::Write as _;
use std::io::{Read, Write};
use std::path::Path;

use hill_core::batch;
use hill_core::{ModelVariant, MtcInput, MtcOutput, Muscle};

use crate::args::{DataFormat, EvalArgs};
use crate::error::{CliError, finite};
use crate::render::{Json, emit, num};

mod jacobian;

/// The input columns every file must have.
const INPUTS: [&str; 4] = ["l_CE", "l_MTC", "dot_l_MTC", "q"];
/// The optional muscle column.
const MUSCLE: &str = "muscle";
/// The output columns, after the input columns.
const OUTPUTS: [&str; 9] =
    ["F_MTC", "dot_l_CE", "F_SEE", "F_PEE", "F_isom", "F_CE", "F_SDE", "branch", "flags"];

/// Run `hill eval`.
///
/// # Errors
/// Unreadable input or parameter file, a bad header or row (with its line), write errors.
pub fn run(args: &EvalArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let text = read_input(args.input.as_deref())?;
    let s = super::load_scenario(args.params.as_deref())?;
    let muscles = [s.flexor.validate()?, s.extensor.validate()?];
    let variant = args.model.into();
    let mut table = evaluate(&text, &muscles, variant, args.threads as usize)?;
    if args.jacobian {
        table.jacobian = Some(jacobian::partials(&table.rows, &muscles, variant)?);
    }
    let rendered = match args.format {
        DataFormat::Csv => table.csv(),
        DataFormat::Json => table.json(variant).render(),
    };
    emit(args.output.as_deref(), out, &rendered)
}

fn read_input(path: Option<&Path>) -> Result<String, CliError> {
    let mut text = String::new();
    let result = match path {
        Some(p) if p != Path::new("-") => std::fs::read_to_string(p).map(|t| text = t),
        _ => std::io::stdin().read_to_string(&mut text).map(|_| ()),
    };
    result.map_err(|source| CliError::Read {
        path: path.filter(|p| *p != Path::new("-")).map(Path::to_path_buf),
        source,
    })?;
    Ok(text)
}

/// Where each column is.
struct Header {
    names: Vec<String>,
    inputs: [usize; 4],
    muscle: Option<usize>,
}

/// One evaluated row.
struct Row {
    line: usize,
    fields: Vec<String>,
    input: MtcInput,
    muscle: &'static str,
    out: MtcOutput,
}

/// The evaluated file.
struct Table {
    header: Header,
    rows: Vec<Row>,
    /// With `--jacobian`: each row's partial derivatives.
    jacobian: Option<Vec<jacobian::Partials>>,
}

fn csv_error(line: usize, message: String) -> CliError {
    CliError::Csv { line, message }
}

/// Evaluate every row of the CSV `text` with `muscles` = [flexor, extensor] on `threads`
/// threads.
///
/// The first bad row in file order is reported, whatever the thread count: rows are parsed
/// up to the first one that does not parse, those before it are evaluated, and a failed
/// evaluation or non-finite output before the unparsable row wins.
fn evaluate(
    text: &str,
    muscles: &[Muscle; 2],
    variant: ModelVariant,
    threads: usize,
) -> Result<Table, CliError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let Some((line, first)) = lines.next() else {
        return Err(csv_error(
            1,
            format!("empty input: expected a header line {}", INPUTS.join(",")),
        ));
    };
    let header = parse_header(line, first)?;
    let mut parsed = Vec::new();
    let mut unparsable = None;
    for (line, l) in lines {
        match parse_row(&header, line, l) {
            Ok(r) => parsed.push(r),
            Err(e) => {
                unparsable = Some(e);
                break;
            }
        }
    }
    let (outputs, failed) = evaluate_rows(&parsed, muscles, variant, threads)?;
    let mut rows = Vec::with_capacity(parsed.len());
    for (p, out) in parsed.into_iter().zip(outputs) {
        for (name, x) in OUTPUTS.iter().zip(numbers(&out)) {
            finite(|| format!("line {}: {name}", p.line), x)?;
        }
        rows.push(Row {
            line: p.line,
            fields: p.fields,
            input: p.input,
            muscle: MUSCLE_NAMES[p.muscle],
            out,
        });
    }
    if let Some(e) = failed.or(unparsable) {
        return Err(e);
    }
    Ok(Table { header, rows, jacobian: None })
}

/// The muscle column's values, in `muscles` order.
const MUSCLE_NAMES: [&str; 2] = ["flexor", "extensor"];

/// Evaluate `rows` with [`batch::evaluate_each_parallel`] (serial for one thread or a small
/// batch); return the outputs before the first failing row and that row's error.
fn evaluate_rows(
    rows: &[Parsed],
    muscles: &[Muscle; 2],
    variant: ModelVariant,
    threads: usize,
) -> Result<(Vec<MtcOutput>, Option<CliError>), CliError> {
    let n = rows.len();
    let column = |f: fn(&MtcInput) -> f64| rows.iter().map(|r| f(&r.input)).collect::<Vec<_>>();
    let (l_ce, l_mtc) = (column(|i| i.l_ce), column(|i| i.l_mtc));
    let (dot_l_mtc, q) = (column(|i| i.dot_l_mtc), column(|i| i.q));
    let which: Vec<u32> = rows.iter().map(|r| r.muscle as u32).collect();
    let inputs = batch::Inputs { l_ce: &l_ce, l_mtc: &l_mtc, dot_l_mtc: &dot_l_mtc, q: &q };
    let mut cols = batch::Columns::new(n);
    let outputs = cols.outputs();
    let result = batch::evaluate_each_parallel(muscles, &which, variant, &inputs, outputs, threads);
    let (done, failed) = match result {
        Ok(()) => (n, None),
        Err(batch::BatchError::State { index, error }) => {
            (index, Some(csv_error(rows[index].line, error.to_string())))
        }
        Err(e) => return Err(CliError::Usage(e.to_string())),
    };
    let outputs = (0..done).map(|i| cols.row(i)).collect();
    Ok((outputs, failed))
}

fn parse_header(line: usize, text: &str) -> Result<Header, CliError> {
    let names: Vec<String> = text.split(',').map(|f| f.trim().to_owned()).collect();
    let known = INPUTS.iter().copied().chain([MUSCLE]);
    for (i, n) in names.iter().enumerate() {
        if !known.clone().any(|k| k == n) {
            let hint = hill_io::closest(n, known.clone())
                .map_or(String::new(), |k| format!("; did you mean `{k}`?"));
            let all = known.clone().collect::<Vec<_>>().join(", ");
            return Err(csv_error(line, format!("unknown column `{n}`{hint} (columns: {all})")));
        }
        if names[..i].contains(n) {
            return Err(csv_error(line, format!("column `{n}` appears twice")));
        }
    }
    let find = |c: &str| names.iter().position(|n| n == c);
    let mut inputs = [0; 4];
    for (slot, c) in inputs.iter_mut().zip(INPUTS) {
        *slot = find(c).ok_or_else(|| {
            csv_error(
                line,
                format!(
                    "missing column `{c}`: the header needs {} (and optionally muscle)",
                    INPUTS.join(",")
                ),
            )
        })?;
    }
    let muscle = find(MUSCLE);
    Ok(Header { names, inputs, muscle })
}

/// One parsed input row, not yet evaluated.
struct Parsed {
    line: usize,
    fields: Vec<String>,
    input: MtcInput,
    /// Index into [`MUSCLE_NAMES`].
    muscle: usize,
}

fn parse_row(h: &Header, line: usize, text: &str) -> Result<Parsed, CliError> {
    let fields: Vec<String> = text.split(',').map(|f| f.trim().to_owned()).collect();
    if fields.len() != h.names.len() {
        let msg =
            format!("expected {} fields as in the header, found {}", h.names.len(), fields.len());
        return Err(csv_error(line, msg));
    }
    let value = |c: usize| {
        let f = &fields[h.inputs[c]];
        f.parse::<f64>()
            .map_err(|_| csv_error(line, format!("`{}` = `{f}` is not a number", INPUTS[c])))
    };
    let input = MtcInput { l_ce: value(0)?, l_mtc: value(1)?, dot_l_mtc: value(2)?, q: value(3)? };
    let muscle = match h.muscle.map(|i| fields[i].as_str()) {
        None | Some("flexor") => 0,
        Some("extensor") => 1,
        Some(other) => {
            return Err(csv_error(
                line,
                format!("`muscle` = `{other}` must be flexor or extensor"),
            ));
        }
    };
    Ok(Parsed { line, fields, input, muscle })
}

fn numbers(o: &MtcOutput) -> [f64; 7] {
    [o.f_mtc, o.dot_l_ce, o.f_see, o.f_pee, o.f_isom, o.f_ce, o.f_sde]
}

impl Table {
    fn csv(&self) -> String {
        let jac = self.jacobian.as_deref();
        let (names, outputs) = (self.header.names.join(","), OUTPUTS.join(","));
        let mut s = format!("{names},{outputs}{}\n", jacobian::csv_header(jac));
        for (i, r) in self.rows.iter().enumerate() {
            let values: Vec<String> = numbers(&r.out).into_iter().map(num).collect();
            let (branch, flags) = (r.out.branch.name(), r.out.flags);
            let d = jacobian::csv_fields(jac, i);
            let _ = writeln!(s, "{},{},{branch},{flags}{d}", r.fields.join(","), values.join(","));
        }
        s
    }

    fn json(&self, variant: ModelVariant) -> Json {
        let rows = self.rows.iter().enumerate().map(|(row, r)| {
            let i = &r.input;
            let inputs = INPUTS.iter().zip([i.l_ce, i.l_mtc, i.dot_l_mtc, i.q]);
            let outputs = OUTPUTS.iter().zip(numbers(&r.out));
            let mut fields = vec![("line".to_owned(), Json::Int(r.line as u64))];
            fields.push((MUSCLE.into(), Json::Str(r.muscle.into())));
            fields.extend(inputs.chain(outputs).map(|(k, x)| ((*k).to_owned(), Json::Num(x))));
            fields.push(("branch".into(), Json::Str(r.out.branch.name().into())));
            fields.push(("flags".into(), Json::Str(r.out.flags.to_string())));
            fields.extend(jacobian::json_fields(self.jacobian.as_deref(), row));
            Json::Obj(fields)
        });
        Json::Obj(vec![
            ("model".into(), Json::Str(variant.name().into())),
            ("rows".into(), Json::Arr(rows.collect())),
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hill_core::MuscleParams;

    fn muscles() -> [Muscle; 2] {
        [MuscleParams::flexor_2014(), MuscleParams::extensor_2014()].map(|p| p.validate().unwrap())
    }

    fn csv_line(e: CliError) -> usize {
        match e {
            CliError::Csv { line, .. } => line,
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn header_errors_name_the_column() {
        let m = muscles();
        let e =
            evaluate("l_ce,l_MTC,dot_l_MTC,q\n", &m, ModelVariant::Haeufle2014, 1).err().unwrap();
        assert!(e.to_string().contains("did you mean `l_CE`?"), "{e}");
        let e = evaluate("\n# c\nl_CE,l_MTC,q\n", &m, ModelVariant::Haeufle2014, 1).err().unwrap();
        assert!(e.to_string().starts_with("line 3: missing column `dot_l_MTC`"), "{e}");
        let e = evaluate("", &m, ModelVariant::Haeufle2014, 1).err().unwrap();
        assert_eq!(csv_line(e), 1);
    }

    #[test]
    fn rows_keep_their_line_numbers_and_columns_any_order() {
        let text =
            "q,muscle,l_MTC,l_CE,dot_l_MTC\n\n0.5,extensor,0.28,0.09,0\n0.5,flexor,0.264,x,0\n";
        let e = evaluate(text, &muscles(), ModelVariant::Previous, 1).err().unwrap();
        assert_eq!(csv_line(e), 4);
        let t = evaluate(
            &text[..text.rfind("0.5,flexor").unwrap()],
            &muscles(),
            ModelVariant::Previous,
            1,
        )
        .unwrap();
        assert_eq!(t.rows[0].line, 3);
        assert_eq!(t.rows[0].muscle, "extensor");
        assert_eq!(t.rows[0].input.l_ce, 0.09);
    }

    #[test]
    fn threads_report_the_first_bad_row_in_file_order() {
        let m = muscles();
        let good = "0.09,0.28,0,0.5\n".repeat(3000);
        let header = "l_CE,l_MTC,dot_l_MTC,q\n";
        let v = ModelVariant::Haeufle2014;
        // An invalid state at line 2502 (evaluated on another thread), unparsable line 2999.
        let mut text = format!("{header}{good}");
        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        lines[2501] = "0.3,0.264,0,0.5".into();
        lines[2998] = "0.09,x,0,0.5".into();
        text = lines.join("\n");
        for threads in [1, 2, 3] {
            let e = evaluate(&text, &m, v, threads).err().unwrap();
            assert_eq!(csv_line(e), 2502, "{threads} threads");
        }
        lines[2501] = "0.09,0.28,0,0.5".into();
        text = lines.join("\n");
        for threads in [1, 2] {
            let e = evaluate(&text, &m, v, threads).err().unwrap();
            assert_eq!(csv_line(e), 2999, "{threads} threads");
        }
        lines[2998] = "0.09,0.28,0,0.5".into();
        text = lines.join("\n");
        let one = evaluate(&text, &m, v, 1).unwrap();
        let two = evaluate(&text, &m, v, 2).unwrap();
        assert_eq!(one.csv(), two.csv());
        assert_eq!(one.rows.len(), 3000);
    }
}
