//! Parsing the two grid formats: a TOML file of axes (a number or an array of numbers
//! per key; `[arm]` keys unprefixed, `[flexor]` / `[extensor]` keys or dotted keys
//! `flexor.F_max` for the muscles) and a CSV file (a header of names, one row per run;
//! RFC 4180 through [`CsvTable`], blank lines and `#` comments skipped, an optional
//! `model` column). Every error names its line.

use hill_core::arm::Summary;
use hill_core::{ArmScenario, ModelVariant};
use toml::Spanned;
use toml::de::{DeTable, DeValue};

use super::{Grid, GridError, MAX_RUNS, Runs};
use crate::table::{CsvError, CsvTable};

/// Check that `name` is a parameter [`ArmScenario::set`] knows.
fn check_name(name: &str, line: Option<usize>) -> Result<(), GridError> {
    if ArmScenario::default().set(name, 0.0).is_ok() {
        Ok(())
    } else {
        Err(GridError::UnknownParameter { line, name: name.to_owned() })
    }
}

/// Check that `names` has no duplicates; `line(i)` is where name `i` is.
fn check_unique(names: &[String], line: impl Fn(usize) -> Option<usize>) -> Result<(), GridError> {
    for (i, n) in names.iter().enumerate() {
        if let Some(first) = names[..i].iter().position(|m| m == n) {
            let first_line = line(first);
            return Err(GridError::Duplicate { line: line(i), name: n.clone(), first_line });
        }
    }
    Ok(())
}

/// Return whether `name` is a column of a sweep's own output that a CSV grid passes over
/// (so that the output of `hill sweep` reads back as a grid): a summary metric
/// ([`Summary::KEYS`]) or `error`. A `model` column, also written by `hill sweep`, is
/// read: it sets the model of its row.
pub fn is_result_column(name: &str) -> bool {
    name == "error" || Summary::KEYS.contains(&name)
}

/// The optional model column of a CSV grid.
pub const MODEL_COLUMN: &str = "model";

/// Translate a CSV reading error.
fn csv_error(e: CsvError) -> GridError {
    let line = e.line().map(|l| l as usize);
    match e {
        CsvError::Empty { .. } => GridError::NoHeader,
        CsvError::EmptyColumn { line, .. } => GridError::EmptyName { line: line as usize },
        CsvError::DuplicateColumn { line, column } => {
            let line = Some(line as usize);
            GridError::Duplicate { line, name: column, first_line: line }
        }
        CsvError::FieldCount { line, header_line, expected, found } => GridError::FieldCount {
            line: line as usize,
            expected,
            header_line: header_line as usize,
            found,
        },
        CsvError::NotANumber { line, column, value } => {
            GridError::NotANumber { line: line as usize, name: column, field: value }
        }
        other => GridError::MalformedCsv { line, message: other.to_string() },
    }
}

/// Parse a CSV grid: a header of names, one row of values per run (RFC 4180 with the
/// `csv` crate: quoted fields, CRLF, a byte order mark; blank lines and `#` comments
/// skipped). Result columns ([`is_result_column`]) are passed over and a [`MODEL_COLUMN`] sets
/// each row's model, so that a sweep's CSV output is itself a grid of the same runs.
///
/// # Errors
/// The [`GridError`] of the first problem: no header, an empty, unknown or repeated
/// name, a row of another length, a field that is not a number, an unknown model, no
/// rows, too many rows, malformed CSV.
pub fn parse_grid_csv(text: &str) -> Result<Grid, GridError> {
    let mut t = CsvTable::new(text.as_bytes(), "of parameter names").map_err(csv_error)?;
    let header_line = t.header_line() as usize;
    let mut names = Vec::new();
    let mut columns = Vec::new();
    let mut model = None;
    for (i, n) in t.header().iter().enumerate() {
        if n == MODEL_COLUMN {
            model = Some(i);
        } else if !is_result_column(n) {
            check_name(n, Some(header_line))?;
            names.push(n.clone());
            columns.push(i);
        }
    }
    let mut rows = Vec::new();
    let mut models = Vec::new();
    while t.next_record().map_err(csv_error)? {
        let row = columns.iter().map(|&i| t.number(i)).collect::<Result<Vec<f64>, _>>();
        rows.push(row.map_err(csv_error)?);
        if let Some(i) = model {
            let m = ModelVariant::from_name(t.field(i)).ok_or_else(|| GridError::UnknownModel {
                line: t.line() as usize,
                value: t.field(i).to_owned(),
            })?;
            models.push(m);
        }
        if rows.len() > MAX_RUNS {
            return Err(GridError::TooLarge { runs: rows.len() as f64 });
        }
    }
    if rows.is_empty() {
        return Err(GridError::NoRows { header_line });
    }
    Ok(Grid { names, runs: Runs::Rows(rows), models })
}

/// One `name = value(s)` of a TOML grid.
struct Leaf<'a, 'i> {
    name: String,
    at: usize,
    value: &'a Spanned<DeValue<'i>>,
}

/// Parse a TOML grid: one axis per key, the runs are the cartesian product.
///
/// # Errors
/// The [`GridError`] of the first problem: invalid TOML, no keys, an unknown or repeated
/// name, a value that is not a number or an array of numbers, an empty axis, too many runs.
pub fn parse_grid_toml(text: &str) -> Result<Grid, GridError> {
    let line = |at: usize| text.get(..at).unwrap_or(text).matches('\n').count() + 1;
    let doc = DeTable::parse(text).map_err(|e| {
        let at = e.span().map_or(0, |s| s.start);
        GridError::InvalidToml { line: line(at), message: e.message().trim().to_owned() }
    })?;
    let mut leaves = Vec::new();
    flatten(doc.get_ref(), "", &mut leaves);
    leaves.sort_by_key(|l| l.at);
    if leaves.is_empty() {
        return Err(GridError::NoParameters);
    }
    let mut names = Vec::new();
    let mut axes = Vec::new();
    for leaf in &leaves {
        check_name(&leaf.name, Some(line(leaf.at)))?;
        let axis = axis(&leaf.name, leaf.value, line)?;
        if axis.is_empty() {
            return Err(GridError::EmptyAxis { line: line(leaf.at), name: leaf.name.clone() });
        }
        names.push(leaf.name.clone());
        axes.push(axis);
    }
    check_unique(&names, |i| Some(line(leaves[i].at)))?;
    let runs =
        axes.iter().try_fold(1usize, |n, a| n.checked_mul(a.len())).filter(|&n| n <= MAX_RUNS);
    if runs.is_none() {
        let product: f64 = axes.iter().map(|a| a.len() as f64).product();
        return Err(GridError::TooLarge { runs: product });
    }
    Ok(Grid { names, runs: Runs::Product(axes), models: Vec::new() })
}

/// Collect the non-table values of `table` with their dotted names (`[arm]` keys unprefixed).
fn flatten<'a, 'i>(table: &'a DeTable<'i>, prefix: &str, leaves: &mut Vec<Leaf<'a, 'i>>) {
    for (key, value) in table {
        let key_name: &str = key.get_ref();
        let name = match prefix {
            "" | "arm" => key_name.to_owned(),
            p => format!("{p}.{key_name}"),
        };
        match value.get_ref() {
            DeValue::Table(t) => flatten(t, &name, leaves),
            _ => leaves.push(Leaf { name, at: key.span().start, value }),
        }
    }
}

/// Return the values of the axis `name` (a number or an array of numbers); `line(at)` is
/// the line of byte offset `at`.
fn axis(
    name: &str,
    v: &Spanned<DeValue<'_>>,
    line: impl Fn(usize) -> usize,
) -> Result<Vec<f64>, GridError> {
    let found = |v: &Spanned<DeValue<'_>>| match v.get_ref() {
        DeValue::Array(_) => "an array".to_owned(),
        other => {
            let t = other.type_str();
            let article = if t.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
            format!("{article} {t}")
        }
    };
    let wrong = |item: &Spanned<DeValue<'_>>, index| GridError::WrongType {
        line: line(item.span().start),
        name: name.to_owned(),
        index,
        found: found(item),
    };
    match v.get_ref() {
        DeValue::Array(items) => items
            .iter()
            .enumerate()
            .map(|(i, item)| number(item.get_ref()).ok_or_else(|| wrong(item, Some(i + 1))))
            .collect(),
        value => number(value).map(|x| vec![x]).ok_or_else(|| wrong(v, None)),
    }
}

/// Return a TOML float or integer as `f64`.
fn number(v: &DeValue<'_>) -> Option<f64> {
    match v {
        DeValue::Float(x) => x.as_str().parse().ok(),
        DeValue::Integer(i) if i.radix() == 10 => i.as_str().parse().ok(),
        DeValue::Integer(i) => i64::from_str_radix(i.as_str(), i.radix()).ok().map(|i| i as f64),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The line and message of a grid error, as the CLI reports them.
    fn err(r: Result<Grid, GridError>) -> (Option<usize>, String) {
        let e = r.unwrap_err();
        (e.line(), e.to_string())
    }

    #[test]
    fn product_runs_last_axis_fastest() {
        let g = parse_grid_toml("b = [1, 2, 3]\na = [10, 20]\n[flexor]\nF_max = 5\n");
        let e = err(g);
        assert!(e.1.contains("unknown parameter `b`"), "{e:?}");
        let g = parse_grid_toml("q_flex = [1, 2, 3]\nI = [10, 20]\n[flexor]\nF_max = 5\n").unwrap();
        assert_eq!(g.names, ["q_flex", "I", "flexor.F_max"]);
        assert_eq!(g.len(), 6);
        let all: Vec<Vec<f64>> = (0..6).map(|i| g.values(i)).collect();
        assert_eq!(all[0], [1.0, 10.0, 5.0]);
        assert_eq!(all[1], [1.0, 20.0, 5.0]);
        assert_eq!(all[2], [2.0, 10.0, 5.0]);
        assert_eq!(all[5], [3.0, 20.0, 5.0]);
    }

    #[test]
    fn toml_keys_in_file_order_dotted_and_arm_section() {
        let g = parse_grid_toml(
            "\"extensor.l_SEE0\" = [0.1]\nflexor.F_max = [1, 2]\nt_end = 0.5\n\
             [arm]\nI = 0x10\n[extensor]\nF_max = [3e3, 4_000]\n",
        )
        .unwrap();
        assert_eq!(g.names, ["extensor.l_SEE0", "flexor.F_max", "t_end", "I", "extensor.F_max"]);
        assert_eq!(g.values(3), [0.1, 2.0, 0.5, 16.0, 4000.0]);
    }

    #[test]
    fn csv_grids_are_rfc_4180_and_read_a_sweeps_own_output() {
        let text = "\u{feff}\"q_flex\",model,t_reach_s,error\r\n# c\r\n0.5,previous,,\"a, \"\"b\"\"\"\r\n\
                    0.6,haeufle2014,0.2,\r\n";
        let g = parse_grid_csv(text).unwrap();
        assert_eq!(g.names(), ["q_flex"]);
        assert_eq!((g.values(0), g.values(1)), (vec![0.5], vec![0.6]));
        assert_eq!(g.model(0), Some(ModelVariant::Previous));
        assert_eq!(g.model(1), Some(ModelVariant::Haeufle2014));
        let e = err(parse_grid_csv("q_flex,model\n0.5,hill1938\n"));
        assert_eq!(e, (Some(2), "`model` = `hill1938` must be haeufle2014 or previous".into()));
        assert_eq!(parse_grid_csv("q_flex\n0.5\n").unwrap().model(0), None);
    }

    #[test]
    fn grid_errors_name_the_line() {
        let e = err(parse_grid_toml("q_flex = [0.5]\nI = [1, \"x\"]\n"));
        assert_eq!(e.0, Some(2));
        assert!(e.1.contains("`I`: value 2 must be a number, not a string"), "{e:?}");
        let e = err(parse_grid_toml("q_flex = [0.5]\n[flexor]\nF_max = []\n"));
        assert_eq!(e.0, Some(3));
        assert!(e.1.starts_with("empty sweep"), "{e:?}");
        let e = err(parse_grid_toml("I = [1]\n\"flexor.F_max\" = 1\n[flexor]\nF_max = 2\n"));
        assert_eq!(e.0, Some(4));
        assert!(e.1.contains("appears twice (first on line 2)"), "{e:?}");
        let e = err(parse_grid_csv("# c\nq_flex,I\n0.5,1\n\n0.5\n"));
        assert_eq!(e.0, Some(5));
        let e = err(parse_grid_csv("q_flex,activation\n"));
        assert!(e.1.contains("cannot be swept"), "{e:?}");
        let e = err(parse_grid_csv("F_max\n1\n"));
        assert!(e.1.contains("did you mean `flexor.F_max`?"), "{e:?}");
        let e = err(parse_grid_toml("a = ["));
        assert!(e.1.starts_with("invalid TOML"), "{e:?}");
        let ten = "[1, 2, 3, 4, 5, 6, 7, 8, 9, 10]";
        let names = ["I", "q_flex", "q_ext", "t_end", "phi0_deg", "tau_act", "hatze_m"];
        let axes: String = names.iter().map(|n| format!("{n} = {ten}\n")).collect();
        assert_eq!(parse_grid_toml(&axes).unwrap().len(), MAX_RUNS);
        let e = err(parse_grid_toml(&format!("{axes}hatze_c = {ten}\n")));
        assert!(e.1.starts_with("sweep too large: 100000000 runs"), "{e:?}");
    }
}
