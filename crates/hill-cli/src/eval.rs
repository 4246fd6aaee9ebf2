//! `hill eval`: evaluate the MTC model for the states of a CSV file.

use std::fmt::Write as _;
use std::io::{Read, Write};
use std::path::Path;

use hill_core::{ModelVariant, MtcInput, MtcOutput, Muscle};

use crate::args::{DataFormat, EvalArgs};
use crate::error::{CliError, finite};
use crate::output::{Json, emit, num};

/// The input columns every file must have.
const INPUTS: [&str; 4] = ["l_CE", "l_MTC", "dot_l_MTC", "q"];
/// The optional muscle column.
const MUSCLE: &str = "muscle";
/// The output columns, after the input columns.
const OUTPUTS: [&str; 9] = [
    "F_MTC", "dot_l_CE", "F_SEE", "F_PEE", "F_isom", "F_CE", "F_SDE", "branch", "flags",
];

/// Run `hill eval`.
///
/// # Errors
/// Unreadable input or parameter file, a bad header or row (with its line), write errors.
pub fn run(args: &EvalArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let text = read_input(args.input.as_deref())?;
    let s = crate::load_scenario(args.params.as_deref())?;
    let muscles = [s.flexor.validate()?, s.extensor.validate()?];
    let variant = args.model.into();
    let table = evaluate(&text, &muscles, variant)?;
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
}

fn csv_error(line: usize, message: String) -> CliError {
    CliError::Csv { line, message }
}

/// Evaluate every row of the CSV `text` with `muscles` = [flexor, extensor].
fn evaluate(text: &str, muscles: &[Muscle; 2], variant: ModelVariant) -> Result<Table, CliError> {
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
    let rows = lines
        .map(|(line, l)| row(&header, line, l, muscles, variant))
        .collect::<Result<_, _>>()?;
    Ok(Table { header, rows })
}

fn parse_header(line: usize, text: &str) -> Result<Header, CliError> {
    let names: Vec<String> = text.split(',').map(|f| f.trim().to_owned()).collect();
    let known = INPUTS.iter().copied().chain([MUSCLE]);
    for (i, n) in names.iter().enumerate() {
        if !known.clone().any(|k| k == n) {
            let hint = hill_io::closest(n, known.clone())
                .map_or(String::new(), |k| format!("; did you mean `{k}`?"));
            let all = known.clone().collect::<Vec<_>>().join(", ");
            return Err(csv_error(
                line,
                format!("unknown column `{n}`{hint} (columns: {all})"),
            ));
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
    Ok(Header {
        names,
        inputs,
        muscle,
    })
}

fn row(
    h: &Header,
    line: usize,
    text: &str,
    muscles: &[Muscle; 2],
    variant: ModelVariant,
) -> Result<Row, CliError> {
    let fields: Vec<String> = text.split(',').map(|f| f.trim().to_owned()).collect();
    if fields.len() != h.names.len() {
        let msg = format!(
            "expected {} fields as in the header, found {}",
            h.names.len(),
            fields.len()
        );
        return Err(csv_error(line, msg));
    }
    let value = |c: usize| {
        let f = &fields[h.inputs[c]];
        f.parse::<f64>()
            .map_err(|_| csv_error(line, format!("`{}` = `{f}` is not a number", INPUTS[c])))
    };
    let input = MtcInput {
        l_ce: value(0)?,
        l_mtc: value(1)?,
        dot_l_mtc: value(2)?,
        q: value(3)?,
    };
    let (index, muscle) = match h.muscle.map(|i| fields[i].as_str()) {
        None | Some("flexor") => (0, "flexor"),
        Some("extensor") => (1, "extensor"),
        Some(other) => {
            return Err(csv_error(
                line,
                format!("`muscle` = `{other}` must be flexor or extensor"),
            ));
        }
    };
    let out = muscles[index]
        .evaluate(variant, &input)
        .map_err(|e| csv_error(line, e.to_string()))?;
    for (name, x) in OUTPUTS.iter().zip(numbers(&out)) {
        finite(|| format!("line {line}: {name}"), x)?;
    }
    Ok(Row {
        line,
        fields,
        input,
        muscle,
        out,
    })
}

fn numbers(o: &MtcOutput) -> [f64; 7] {
    [
        o.f_mtc, o.dot_l_ce, o.f_see, o.f_pee, o.f_isom, o.f_ce, o.f_sde,
    ]
}

impl Table {
    fn csv(&self) -> String {
        let mut s = format!("{},{}\n", self.header.names.join(","), OUTPUTS.join(","));
        for r in &self.rows {
            let values: Vec<String> = numbers(&r.out).into_iter().map(num).collect();
            let (branch, flags) = (r.out.branch.name(), r.out.flags);
            let _ = writeln!(
                s,
                "{},{},{branch},{flags}",
                r.fields.join(","),
                values.join(",")
            );
        }
        s
    }

    fn json(&self, variant: ModelVariant) -> Json {
        let rows = self.rows.iter().map(|r| {
            let i = &r.input;
            let inputs = INPUTS.iter().zip([i.l_ce, i.l_mtc, i.dot_l_mtc, i.q]);
            let outputs = OUTPUTS.iter().zip(numbers(&r.out));
            let mut fields = vec![("line".to_owned(), Json::Int(r.line as u64))];
            fields.push((MUSCLE.into(), Json::Str(r.muscle.into())));
            fields.extend(
                inputs
                    .chain(outputs)
                    .map(|(k, x)| ((*k).to_owned(), Json::Num(x))),
            );
            fields.push(("branch".into(), Json::Str(r.out.branch.name().into())));
            fields.push(("flags".into(), Json::Str(r.out.flags.to_string())));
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
        let e = evaluate("l_ce,l_MTC,dot_l_MTC,q\n", &m, ModelVariant::Haeufle2014)
            .err()
            .unwrap();
        assert!(e.to_string().contains("did you mean `l_CE`?"), "{e}");
        let e = evaluate("\n# c\nl_CE,l_MTC,q\n", &m, ModelVariant::Haeufle2014)
            .err()
            .unwrap();
        assert!(
            e.to_string()
                .starts_with("line 3: missing column `dot_l_MTC`"),
            "{e}"
        );
        let e = evaluate("", &m, ModelVariant::Haeufle2014).err().unwrap();
        assert_eq!(csv_line(e), 1);
    }

    #[test]
    fn rows_keep_their_line_numbers_and_columns_any_order() {
        let text =
            "q,muscle,l_MTC,l_CE,dot_l_MTC\n\n0.5,extensor,0.28,0.09,0\n0.5,flexor,0.264,x,0\n";
        let e = evaluate(text, &muscles(), ModelVariant::Previous)
            .err()
            .unwrap();
        assert_eq!(csv_line(e), 4);
        let t = evaluate(
            &text[..text.rfind("0.5,flexor").unwrap()],
            &muscles(),
            ModelVariant::Previous,
        )
        .unwrap();
        assert_eq!(t.rows[0].line, 3);
        assert_eq!(t.rows[0].muscle, "extensor");
        assert_eq!(t.rows[0].input.l_ce, 0.09);
    }
}
