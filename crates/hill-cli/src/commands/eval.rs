//! `hill eval`: evaluate the MTC model (Eq. 16–19 per state, through hill-core's batch)
//! for the states of a CSV file (`l_CE,l_MTC,dot_l_MTC,q[,muscle]`), as CSV or JSON.

use std::fmt::Write as _;
use std::io::{Read, Write};
use std::path::Path;

use hill_core::batch::{self, Column, Selected};
use hill_core::{ModelVariant, MtcInput, MtcOutput, Muscle};

use crate::args::{DataFormat, EvalArgs};
use crate::error::{CliError, finite};
use crate::render::{Json, emit, num};

mod jacobian;

/// The input columns every file must have.
const INPUTS: [&str; 4] = ["l_CE", "l_MTC", "dot_l_MTC", "q"];
/// The optional muscle column.
const MUSCLE: &str = "muscle";
/// The output columns, after the input columns, when `--outputs` is not given: the core's
/// order with `F_MTC` first.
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

/// Run `hill eval`.
///
/// # Errors
/// Unreadable input or parameter file, a bad header or row (with its line), write errors.
pub fn run(args: &EvalArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let text = read_input(args.input.as_deref())?;
    let s = super::load_scenario(args.params.as_deref())?;
    let muscles = [s.flexor.validate()?, s.extensor.validate()?];
    let variant = args.model.into();
    let columns = output_columns(args.outputs.as_deref())?;
    let mut table = evaluate(&text, &muscles, variant, args.threads as usize, &columns)?;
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
    /// The output columns computed and written, in order.
    columns: Vec<Column>,
    /// With `--jacobian`: each row's partial derivatives.
    jacobian: Option<Vec<jacobian::Partials>>,
}

fn csv_error(line: usize, message: String) -> CliError {
    CliError::Csv { line, message }
}

/// Evaluate every row of the CSV `text` with `muscles` = [flexor, extensor] on `threads`
/// threads, computing the output `columns`.
///
/// The first bad row in file order is reported, whatever the thread count: rows are parsed
/// up to the first one that does not parse, those before it are evaluated, and a failed
/// evaluation or non-finite output before the unparsable row wins.
fn evaluate(
    text: &str,
    muscles: &[Muscle; 2],
    variant: ModelVariant,
    threads: usize,
    columns: &[Column],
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
    let (outputs, failed) = evaluate_rows(&parsed, muscles, variant, threads, columns)?;
    let mut rows = Vec::with_capacity(parsed.len());
    for (p, out) in parsed.into_iter().zip(outputs) {
        for &c in columns {
            if let Some(x) = number(&out, c) {
                finite(|| format!("line {}: {c}", p.line), x)?;
            }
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
    Ok(Table { header, rows, columns: columns.to_vec(), jacobian: None })
}

/// The muscle column's values, in `muscles` order.
const MUSCLE_NAMES: [&str; 2] = ["flexor", "extensor"];

/// Evaluate `rows` with [`batch::evaluate_selected_each_parallel`] (serial for one thread or a
/// small batch), computing only `columns` (the others stay zero in the returned outputs);
/// return the outputs before the first failing row and that row's error.
fn evaluate_rows(
    rows: &[Parsed],
    muscles: &[Muscle; 2],
    variant: ModelVariant,
    threads: usize,
    columns: &[Column],
) -> Result<(Vec<MtcOutput>, Option<CliError>), CliError> {
    let n = rows.len();
    let column = |f: fn(&MtcInput) -> f64| rows.iter().map(|r| f(&r.input)).collect::<Vec<_>>();
    let (l_ce, l_mtc) = (column(|i| i.l_ce), column(|i| i.l_mtc));
    let (dot_l_mtc, q) = (column(|i| i.dot_l_mtc), column(|i| i.q));
    let which: Vec<u32> = rows.iter().map(|r| r.muscle as u32).collect();
    let inputs = batch::Inputs { l_ce: &l_ce, l_mtc: &l_mtc, dot_l_mtc: &dot_l_mtc, q: &q };
    let mut cols = batch::Columns::new(n);
    let mut out = Selected::from(cols.outputs());
    for c in Column::ALL.into_iter().filter(|c| !columns.contains(c)) {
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

/// Output `c` of `o` as text (numbers as [`num`] prints them).
fn text(o: &MtcOutput, c: Column) -> String {
    match c {
        Column::Branch => o.branch.name().to_owned(),
        Column::Flags => o.flags.to_string(),
        _ => number(o, c).map_or_else(String::new, num),
    }
}

impl Table {
    fn csv(&self) -> String {
        let jac = self.jacobian.as_deref();
        let names: Vec<&str> = self.columns.iter().map(|c| c.name()).collect();
        let header = self.header.names.join(",");
        let mut s = format!("{header},{}{}\n", names.join(","), jacobian::csv_header(jac));
        for (i, r) in self.rows.iter().enumerate() {
            let values: Vec<String> = self.columns.iter().map(|&c| text(&r.out, c)).collect();
            let d = jacobian::csv_fields(jac, i);
            let _ = writeln!(s, "{},{}{d}", r.fields.join(","), values.join(","));
        }
        s
    }

    fn json(&self, variant: ModelVariant) -> Json {
        let rows = self.rows.iter().enumerate().map(|(row, r)| {
            let i = &r.input;
            let inputs = INPUTS.iter().zip([i.l_ce, i.l_mtc, i.dot_l_mtc, i.q]);
            let mut fields = vec![("line".to_owned(), Json::Int(r.line as u64))];
            fields.push((MUSCLE.into(), Json::Str(r.muscle.into())));
            fields.extend(inputs.map(|(k, x)| ((*k).to_owned(), Json::Num(x))));
            for &c in &self.columns {
                let value = number(&r.out, c).map_or_else(|| Json::Str(text(&r.out, c)), Json::Num);
                fields.push((c.name().to_owned(), value));
            }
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

    fn eval_all(
        text: &str,
        m: &[Muscle; 2],
        v: ModelVariant,
        threads: usize,
    ) -> Result<Table, CliError> {
        evaluate(text, m, v, threads, &default_outputs())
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
        let all = eval_all(text, &muscles(), ModelVariant::Haeufle2014, 1).unwrap();
        let two = evaluate(
            text,
            &muscles(),
            ModelVariant::Haeufle2014,
            1,
            &[Column::DotLCe, Column::FMtc],
        )
        .unwrap();
        let csv = two.csv();
        assert!(csv.starts_with("l_CE,l_MTC,dot_l_MTC,q,dot_l_CE,F_MTC\n"), "{csv}");
        let (o, fields) = (all.rows[0].out, csv.lines().nth(1).unwrap());
        assert_eq!(fields, format!("0.09,0.27,0.1,0.5,{},{}", num(o.dot_l_ce), num(o.f_mtc)));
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
            eval_all("l_ce,l_MTC,dot_l_MTC,q\n", &m, ModelVariant::Haeufle2014, 1).err().unwrap();
        assert!(e.to_string().contains("did you mean `l_CE`?"), "{e}");
        let e = eval_all("\n# c\nl_CE,l_MTC,q\n", &m, ModelVariant::Haeufle2014, 1).err().unwrap();
        assert!(e.to_string().starts_with("line 3: missing column `dot_l_MTC`"), "{e}");
        let e = eval_all("", &m, ModelVariant::Haeufle2014, 1).err().unwrap();
        assert_eq!(csv_line(e), 1);
    }

    #[test]
    fn rows_keep_their_line_numbers_and_columns_any_order() {
        let text =
            "q,muscle,l_MTC,l_CE,dot_l_MTC\n\n0.5,extensor,0.28,0.09,0\n0.5,flexor,0.264,x,0\n";
        let e = eval_all(text, &muscles(), ModelVariant::Previous, 1).err().unwrap();
        assert_eq!(csv_line(e), 4);
        let t = eval_all(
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
            let e = eval_all(&text, &m, v, threads).err().unwrap();
            assert_eq!(csv_line(e), 2502, "{threads} threads");
        }
        lines[2501] = "0.09,0.28,0,0.5".into();
        text = lines.join("\n");
        for threads in [1, 2] {
            let e = eval_all(&text, &m, v, threads).err().unwrap();
            assert_eq!(csv_line(e), 2999, "{threads} threads");
        }
        lines[2998] = "0.09,0.28,0,0.5".into();
        text = lines.join("\n");
        let one = eval_all(&text, &m, v, 1).unwrap();
        let two = eval_all(&text, &m, v, 2).unwrap();
        assert_eq!(one.csv(), two.csv());
        assert_eq!(one.rows.len(), 3000);
    }
}
