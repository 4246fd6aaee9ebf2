//! `hill sweep`: run the arm scenario for every parameter set of a grid file.
//!
//! A grid is a list of parameter names (as [`ArmScenario::set`] spells them) and one
//! value per name and run: the cartesian product of the axes of a TOML file, or the rows of
//! a CSV file. The runs go to [`hill_core::sweep::sweep_parallel`] in chunks, so that a
//! progress bar can advance between them; the rows are those of one call.

use std::fmt::Write as _;
use std::io::Write;
use std::num::NonZeroUsize;
use std::path::Path;
use std::time::{Duration, Instant};

use hill_core::arm::{ArmError, Metric, Summary};
use hill_core::{ArmScenario, ModelVariant, Tolerances};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};
use toml::Spanned;
use toml::de::{DeTable, DeValue};

use crate::args::{DataFormat, SweepArgs};
use crate::error::CliError;
use crate::output::{Json, emit, num};

/// Most runs one sweep may have.
const MAX_RUNS: usize = 10_000_000;

/// Runs per thread in one chunk (one progress-bar update per chunk).
const CHUNK_PER_THREAD: usize = 64;

/// The progress bar appears once a sweep has taken this long.
const SHOW_PROGRESS_AFTER: Duration = Duration::from_secs(1);

/// Run `hill sweep`.
///
/// # Errors
/// A bad grid or parameter file (exit 2), write errors. Failed runs are not errors: they
/// are reported in their row.
pub fn run(args: &SweepArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let grid = Grid::load(&args.grid)?;
    let base = crate::load_scenario(args.params.as_deref())?;
    let variant: ModelVariant = args.model.into();
    let tol = Tolerances { rtol: args.rtol, atol: args.atol };
    tol.validate()?;
    let threads = args.threads.map_or_else(
        || std::thread::available_parallelism().map_or(1, NonZeroUsize::get),
        |n| n as usize,
    );
    let results = run_all(&grid, &base, variant, tol, threads)?;
    let outcomes: Vec<Outcome> = results.into_iter().map(outcome).collect();
    let text = match args.format {
        DataFormat::Csv => csv(&grid, variant, &outcomes),
        DataFormat::Json => json(&grid, variant, &outcomes).render(),
    };
    emit(args.output.as_deref(), out, &text)
}

/// Simulate every run of `grid` on `threads` threads, in chunks, with a progress bar.
fn run_all(
    grid: &Grid,
    base: &ArmScenario,
    variant: ModelVariant,
    tol: Tolerances,
    threads: usize,
) -> Result<Vec<Result<Summary, ArmError>>, CliError> {
    let n = grid.len();
    let chunk = CHUNK_PER_THREAD * threads.max(1);
    let bar = ProgressBar::with_draw_target(Some(n as u64), ProgressDrawTarget::hidden());
    if let Ok(style) =
        ProgressStyle::with_template("{wide_bar} {human_pos}/{human_len} runs  {rate}  eta {eta}")
    {
        bar.set_style(style.with_key("rate", |s: &ProgressState, w: &mut dyn std::fmt::Write| {
            let _ = write!(w, "{:.0} runs/s", s.per_sec());
        }));
    }
    let start = Instant::now();
    let mut shown = false;
    let mut results = Vec::with_capacity(n);
    let mut scenarios = Vec::with_capacity(chunk.min(n));
    for first in (0..n).step_by(chunk) {
        scenarios.clear();
        for i in first..(first + chunk).min(n) {
            scenarios.push(grid.scenario(base, i)?);
        }
        results.extend(hill_core::sweep::sweep_parallel(&scenarios, variant, tol, threads));
        if !shown && start.elapsed() >= SHOW_PROGRESS_AFTER {
            shown = true;
            bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        bar.set_position(results.len() as u64);
    }
    bar.finish_and_clear();
    Ok(results)
}

/// A run's summary, or why it failed.
type Outcome = Result<Summary, String>;

/// Return the summary if every metric is finite, otherwise the message.
fn outcome(result: Result<Summary, ArmError>) -> Outcome {
    let s = result.map_err(|e| e.to_string())?;
    let non_finite = s.metrics().into_iter().find_map(|(name, m)| match m {
        Metric::Real(x) if !x.is_finite() => Some(format!("{name} is {x}")),
        _ => None,
    });
    non_finite.map_or(Ok(s), Err)
}

/// The parameter sets of a sweep.
#[derive(Debug)]
struct Grid {
    /// Parameter names, in file order.
    names: Vec<String>,
    /// The values of each run.
    runs: Runs,
}

/// How the runs' values are stored.
#[derive(Debug)]
enum Runs {
    /// One axis per name; the runs are the cartesian product, the last axis varying fastest.
    Product(Vec<Vec<f64>>),
    /// One row of values per run.
    Rows(Vec<Vec<f64>>),
}

impl Grid {
    /// Read the grid file at `path` (`.toml` or `.csv`).
    fn load(path: &Path) -> Result<Grid, CliError> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        let parse = match ext.as_deref() {
            Some("toml") => parse_toml,
            Some("csv") => parse_csv,
            _ => {
                return Err(CliError::Usage(format!(
                    "--grid {}: the file name must end in .toml (axes) or .csv (rows)",
                    path.display()
                )));
            }
        };
        let text = std::fs::read_to_string(path)
            .map_err(|source| CliError::Read { path: Some(path.to_path_buf()), source })?;
        parse(&text).map_err(|(line, message)| CliError::Grid {
            path: path.to_path_buf(),
            line,
            message,
        })
    }

    /// Return the number of runs.
    fn len(&self) -> usize {
        match &self.runs {
            Runs::Product(axes) => axes.iter().map(Vec::len).product(),
            Runs::Rows(rows) => rows.len(),
        }
    }

    /// Return the values of run `i`, in [`Grid::names`] order.
    fn values(&self, mut i: usize) -> Vec<f64> {
        match &self.runs {
            Runs::Rows(rows) => rows[i].clone(),
            Runs::Product(axes) => {
                let mut v = vec![0.0; axes.len()];
                for (slot, axis) in v.iter_mut().zip(axes).rev() {
                    *slot = axis[i % axis.len()];
                    i /= axis.len();
                }
                v
            }
        }
    }

    /// Return `base` with the values of run `i` set.
    fn scenario(&self, base: &ArmScenario, i: usize) -> Result<ArmScenario, CliError> {
        let mut s = *base;
        for (name, x) in self.names.iter().zip(self.values(i)) {
            s.set(name, x).map_err(|_| CliError::Usage(unknown(name)))?;
        }
        Ok(s)
    }
}

/// A grid error: the line (if any) and the message.
type GridError = (Option<usize>, String);

/// Check that `name` is a parameter [`ArmScenario::set`] knows.
fn check_name(name: &str) -> Result<(), String> {
    if ArmScenario::default().set(name, 0.0).is_ok() { Ok(()) } else { Err(unknown(name)) }
}

/// Return the message for the unknown parameter `name`, with the closest valid name.
fn unknown(name: &str) -> String {
    if name.rsplit('.').next() == Some("activation") {
        return format!(
            "`{name}` cannot be swept (it is not a number): set it in the --params file"
        );
    }
    let names: Vec<String> = ArmScenario::names().map(|n| n.to_string()).collect();
    let candidates = || names.iter().map(String::as_str);
    // A muscle key without its section: suggest the flexor's.
    let muscle_key = || {
        let keys = hill_core::MuscleParams::NAMES;
        hill_io::closest(name, keys).map(|k| format!("flexor.{k}"))
    };
    let hint = hill_io::closest(name, candidates()).map(str::to_owned).or_else(muscle_key);
    match hint {
        Some(n) => format!("unknown parameter `{name}`; did you mean `{n}`?"),
        None => {
            let arm: Vec<&str> = candidates().filter(|n| !n.contains('.')).collect();
            format!(
                "unknown parameter `{name}`: expected an arm parameter ({}) or \
                 flexor.KEY / extensor.KEY with a muscle key of `hill params`",
                arm.join(", ")
            )
        }
    }
}

/// Check that `names` has no duplicates; `line(i)` is where name `i` is.
fn check_unique(names: &[String], line: impl Fn(usize) -> Option<usize>) -> Result<(), GridError> {
    for (i, n) in names.iter().enumerate() {
        if let Some(first) = names[..i].iter().position(|m| m == n) {
            let also = line(first).map_or(String::new(), |l| format!(" (first on line {l})"));
            return Err((line(i), format!("parameter `{n}` appears twice{also}")));
        }
    }
    Ok(())
}

/// Parse a CSV grid: a header of names, one row of values per run.
fn parse_csv(text: &str) -> Result<Grid, GridError> {
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let Some((header_line, header)) = lines.next() else {
        return Err((None, "empty sweep: no header line of parameter names (and no rows)".into()));
    };
    let names: Vec<String> = header.split(',').map(|f| f.trim().to_owned()).collect();
    for n in &names {
        if n.is_empty() {
            return Err((Some(header_line), "empty parameter name in the header".into()));
        }
        check_name(n).map_err(|m| (Some(header_line), m))?;
    }
    check_unique(&names, |_| Some(header_line))?;
    let mut rows = Vec::new();
    for (line, text) in lines {
        let fields: Vec<&str> = text.split(',').map(str::trim).collect();
        if fields.len() != names.len() {
            let msg = format!(
                "expected {} fields as in the header (line {header_line}), found {}",
                names.len(),
                fields.len()
            );
            return Err((Some(line), msg));
        }
        let row = names
            .iter()
            .zip(&fields)
            .map(|(n, f)| {
                f.parse::<f64>().map_err(|_| (Some(line), format!("`{n}` = `{f}` is not a number")))
            })
            .collect::<Result<Vec<f64>, _>>()?;
        rows.push(row);
    }
    if rows.is_empty() {
        return Err((Some(header_line), "empty sweep: no rows of values after the header".into()));
    }
    if rows.len() > MAX_RUNS {
        return Err((None, too_many(rows.len())));
    }
    Ok(Grid { names, runs: Runs::Rows(rows) })
}

fn too_many(n: impl std::fmt::Display) -> String {
    format!("sweep too large: {n} runs (at most {MAX_RUNS}); split it into several grids")
}

/// One `name = value(s)` of a TOML grid.
struct Leaf<'a, 'i> {
    name: String,
    at: usize,
    value: &'a Spanned<DeValue<'i>>,
}

/// Parse a TOML grid: one axis per key, the runs are the cartesian product.
fn parse_toml(text: &str) -> Result<Grid, GridError> {
    let line = |at: usize| Some(text.get(..at).unwrap_or(text).matches('\n').count() + 1);
    let doc = DeTable::parse(text).map_err(|e| {
        let at = e.span().map_or(0, |s| s.start);
        (line(at), format!("invalid TOML: {}", e.message().trim()))
    })?;
    let mut leaves = Vec::new();
    flatten(doc.get_ref(), "", &mut leaves);
    leaves.sort_by_key(|l| l.at);
    if leaves.is_empty() {
        return Err((
            None,
            "empty sweep: no parameters (expected e.g. `q_flex = [0.5, 0.66]`)".into(),
        ));
    }
    let mut names = Vec::new();
    let mut axes = Vec::new();
    for leaf in &leaves {
        check_name(&leaf.name).map_err(|m| (line(leaf.at), m))?;
        let axis = axis(&leaf.name, leaf.value).map_err(|(at, m)| (line(at), m))?;
        if axis.is_empty() {
            let msg = format!("empty sweep: `{}` has no values", leaf.name);
            return Err((line(leaf.at), msg));
        }
        names.push(leaf.name.clone());
        axes.push(axis);
    }
    check_unique(&names, |i| line(leaves[i].at))?;
    let runs =
        axes.iter().try_fold(1usize, |n, a| n.checked_mul(a.len())).filter(|&n| n <= MAX_RUNS);
    if runs.is_none() {
        let product: f64 = axes.iter().map(|a| a.len() as f64).product();
        return Err((None, too_many(product)));
    }
    Ok(Grid { names, runs: Runs::Product(axes) })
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

/// Return the values of the axis `name` (a number or an array of numbers).
fn axis(name: &str, v: &Spanned<DeValue<'_>>) -> Result<Vec<f64>, (usize, String)> {
    let found = |v: &Spanned<DeValue<'_>>| match v.get_ref() {
        DeValue::Array(_) => "an array".to_owned(),
        other => {
            let t = other.type_str();
            let article = if t.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
            format!("{article} {t}")
        }
    };
    match v.get_ref() {
        DeValue::Array(items) => items
            .iter()
            .enumerate()
            .map(|(i, item)| {
                number(item.get_ref()).ok_or_else(|| {
                    let msg =
                        format!("`{name}`: value {} must be a number, not {}", i + 1, found(item));
                    (item.span().start, msg)
                })
            })
            .collect(),
        value => number(value).map(|x| vec![x]).ok_or_else(|| {
            let msg = format!("`{name}` must be a number or a list of numbers, not {}", found(v));
            (v.span().start, msg)
        }),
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

/// Return `field` quoted as CSV needs it.
fn csv_field(field: &str) -> String {
    if field.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", field.replace('"', "\"\""))
    } else {
        field.to_owned()
    }
}

/// Return a metric as a CSV cell (empty when missing).
fn metric_cell(m: Metric) -> String {
    match m {
        Metric::Real(x) => num(x),
        Metric::Missing => String::new(),
        Metric::Count(n) => n.to_string(),
    }
}

fn csv(grid: &Grid, variant: ModelVariant, outcomes: &[Outcome]) -> String {
    let mut s = format!("{},model,{},error\n", grid.names.join(","), Summary::KEYS.join(","));
    for (i, o) in outcomes.iter().enumerate() {
        for x in grid.values(i) {
            s.push_str(&num(x));
            s.push(',');
        }
        s.push_str(variant.name());
        match o {
            Ok(m) => {
                for (_, metric) in m.metrics() {
                    s.push(',');
                    s.push_str(&metric_cell(metric));
                }
                s.push_str(",\n");
            }
            Err(e) => {
                let _ = writeln!(s, ",,,,,,,,,{}", csv_field(e));
            }
        }
    }
    s
}

fn json(grid: &Grid, variant: ModelVariant, outcomes: &[Outcome]) -> Json {
    let runs = outcomes.iter().enumerate().map(|(i, o)| {
        let params = grid.names.iter().cloned().zip(grid.values(i).into_iter().map(Json::Num));
        let mut fields: Vec<(String, Json)> = params.collect();
        fields.push(("model".into(), Json::Str(variant.name().into())));
        let metrics = match o {
            Ok(m) => m.metrics().map(|(_, v)| Json::metric(v)),
            Err(_) => std::array::from_fn(|_| Json::Null),
        };
        fields.extend(Summary::KEYS.map(str::to_owned).into_iter().zip(metrics));
        let error = o.as_ref().err().map_or(Json::Null, |e| Json::Str(e.clone()));
        fields.push(("error".into(), error));
        Json::Obj(fields)
    });
    Json::Obj(vec![
        ("model".into(), Json::Str(variant.name().into())),
        ("runs".into(), Json::Arr(runs.collect())),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn product_runs_last_axis_fastest() {
        let g = parse_toml("b = [1, 2, 3]\na = [10, 20]\n[flexor]\nF_max = 5\n");
        let e = g.unwrap_err();
        assert!(e.1.contains("unknown parameter `b`"), "{e:?}");
        let g = parse_toml("q_flex = [1, 2, 3]\nI = [10, 20]\n[flexor]\nF_max = 5\n").unwrap();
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
        let g = parse_toml(
            "\"extensor.l_SEE0\" = [0.1]\nflexor.F_max = [1, 2]\nt_end = 0.5\n\
             [arm]\nI = 0x10\n[extensor]\nF_max = [3e3, 4_000]\n",
        )
        .unwrap();
        assert_eq!(g.names, ["extensor.l_SEE0", "flexor.F_max", "t_end", "I", "extensor.F_max"]);
        assert_eq!(g.values(3), [0.1, 2.0, 0.5, 16.0, 4000.0]);
    }

    #[test]
    fn grid_errors_name_the_line() {
        let e = parse_toml("q_flex = [0.5]\nI = [1, \"x\"]\n").unwrap_err();
        assert_eq!(e.0, Some(2));
        assert!(e.1.contains("`I`: value 2 must be a number, not a string"), "{e:?}");
        let e = parse_toml("q_flex = [0.5]\n[flexor]\nF_max = []\n").unwrap_err();
        assert_eq!(e.0, Some(3));
        assert!(e.1.starts_with("empty sweep"), "{e:?}");
        let e = parse_toml("I = [1]\n\"flexor.F_max\" = 1\n[flexor]\nF_max = 2\n").unwrap_err();
        assert_eq!(e.0, Some(4));
        assert!(e.1.contains("appears twice (first on line 2)"), "{e:?}");
        let e = parse_csv("# c\nq_flex,I\n0.5,1\n\n0.5\n").unwrap_err();
        assert_eq!(e.0, Some(5));
        let e = parse_csv("q_flex,activation\n").unwrap_err();
        assert!(e.1.contains("cannot be swept"), "{e:?}");
        let e = parse_csv("F_max\n1\n").unwrap_err();
        assert!(e.1.contains("did you mean `flexor.F_max`?"), "{e:?}");
        let e = parse_toml("a = [").unwrap_err();
        assert!(e.1.starts_with("invalid TOML"), "{e:?}");
        let ten = "[1, 2, 3, 4, 5, 6, 7, 8, 9, 10]";
        let names = ["I", "q_flex", "q_ext", "t_end", "phi0_deg", "tau_act", "hatze_m"];
        let axes: String = names.iter().map(|n| format!("{n} = {ten}\n")).collect();
        assert_eq!(parse_toml(&axes).unwrap().len(), MAX_RUNS);
        let e = parse_toml(&format!("{axes}hatze_c = {ten}\n")).unwrap_err();
        assert!(e.1.starts_with("sweep too large: 100000000 runs"), "{e:?}");
    }

    #[test]
    fn chunked_runs_equal_one_sweep_parallel_call() {
        // 3 chunks on 1 thread (64 runs each), 2 on 2 threads, with a failing run.
        let g = parse_toml(
            "t_end = 0.15\nq_ext = [0.01, 3, 0.02]\nq_flex = [0.3, 0.5, 0.7, 0.9]\n\
             I = [0.03, 0.035, 0.04, 0.045, 0.05, 0.055, 0.06, 0.065, 0.07, 0.075, 0.08, 0.085]\n",
        )
        .unwrap();
        assert_eq!(g.len(), 144);
        let base = ArmScenario::default();
        let all: Vec<ArmScenario> = (0..g.len()).map(|i| g.scenario(&base, i).unwrap()).collect();
        let (v, tol) = (ModelVariant::Haeufle2014, Tolerances::default());
        let one_call = hill_core::sweep::sweep_parallel(&all, v, tol, 2);
        assert!(one_call[48].is_err() && one_call[0].is_ok() && one_call[96].is_ok());
        for threads in [1, 2, 3] {
            assert_eq!(run_all(&g, &base, v, tol, threads).unwrap(), one_call);
        }
    }

    #[test]
    fn csv_fields_are_quoted_when_needed() {
        assert_eq!(csv_field("plain"), "plain");
        assert_eq!(csv_field("a, \"b\""), "\"a, \"\"b\"\"\"");
    }
}
