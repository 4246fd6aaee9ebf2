//! `hill arm`: simulate the elbow-arm scenario (paper section 3, Eq. 20) for one or both
//! models and report it: a side-by-side table with the paper's figures, CSV or JSON
//! (summary and optional time series), and the Fig. 5 look-alike as SVG; with `--work`,
//! each muscle's element work ([`super::arm_work`]).

use std::io::Write;

use hill_core::arm::{
    Metric, MuscleSample, PAPER, Run, Sample, SampleTimes, SimulationError, Summary,
};
use hill_core::energy::MechanicalWork;
use hill_core::{ArmScenario, ModelVariant, Tolerances};
use serde::Serialize;
use serde::ser::{SerializeMap, SerializeSeq, Serializer};

use super::arm_work;
use crate::args::{ArmArgs, ArmFormat};
use crate::error::{CliError, finite};
use crate::render::svg::{self as plot, Line, Panel};
use crate::render::{csv as csv_out, emit, json_text, num, table};

/// Most samples `--dt` may ask for per run.
const MAX_GRID: f64 = 1e7;

/// Run `hill arm`.
///
/// # Errors
/// Bad options or parameters (exit 2), a failed integration (exit 1), write errors.
pub fn run(args: &ArmArgs, out: &mut dyn Write) -> Result<(), CliError> {
    if args.series && args.format == ArmFormat::Table {
        return Err(CliError::Usage("--series needs --format csv or --format json".into()));
    }
    if args.work && args.series && args.format == ArmFormat::Csv {
        return Err(CliError::Usage(
            "--work with --format csv adds columns to the summaries, not to --series rows; \
             use --format json for both"
                .into(),
        ));
    }
    if let Some(path) = &args.plot {
        plot::check_svg_path("--plot", path)?;
    }
    let scenario = scenario(args)?;
    let tol = Tolerances { rtol: args.rtol, atol: args.atol };
    let grid = args.dt.map(|dt| grid(dt, scenario.arm.t_end)).transpose()?;
    let keep = args.series || args.plot.is_some();
    let mut runs = Vec::new();
    let mut works = Vec::new();
    for &v in args.model.variants() {
        if args.work {
            let (run, work) = arm_work::simulate(&scenario, v, tol, grid.as_deref(), keep)?;
            runs.push(run);
            works.push((v, work));
        } else {
            runs.push(simulate(&scenario, v, tol, grid.as_deref(), keep)?);
        }
    }
    let work = |i: usize| works.get(i).map(|w| &w.1);
    for r in &runs {
        check_finite(r)?;
    }
    if let Some(path) = &args.plot {
        emit(Some(path), out, &figure(&runs, scenario.arm.phi_des_deg))?;
    }
    let text = match args.format {
        ArmFormat::Table if args.work => table(&runs) + &arm_work::table(&works),
        ArmFormat::Table => table(&runs),
        ArmFormat::Csv if args.series => series_csv(&runs)?,
        ArmFormat::Csv => summary_csv(&runs, work)?,
        ArmFormat::Json => json(&runs, args.series, work)?,
    };
    emit(args.output.as_deref(), out, &text)
}

fn scenario(args: &ArmArgs) -> Result<ArmScenario, CliError> {
    let mut s = super::load_scenario(args.params.as_deref())?;
    if let Some(t) = args.t_end {
        s.arm.t_end = t;
    }
    if let Some(a) = args.activation {
        s.arm.activation = a.into();
    }
    if let Some(g) = args.geometry {
        s.arm.geometry = g.into();
    }
    if let Some(a_e) = args.a_e {
        s.arm.a_e = a_e;
    }
    Ok(s)
}

/// Return the sample times `0, dt, 2 dt, … ≤ t_end`, each `k·dt` rounded to the decimals
/// of `dt` as written (`0.3`, not `0.30000000000000004`, for `dt = 0.1`).
fn grid(dt: f64, t_end: f64) -> Result<Vec<f64>, CliError> {
    let n = t_end / dt;
    if !(dt > 0.0 && dt.is_finite() && n.is_finite() && n <= MAX_GRID) {
        return Err(CliError::Usage(format!(
            "--dt {}: must be > 0 and give at most {MAX_GRID} samples up to t_end = {} s",
            num(dt),
            num(t_end)
        )));
    }
    let last = (n * (1.0 + 1e-12)).floor() as u64;
    let digits = decimals(dt);
    let round = |t: f64| format!("{t:.digits$}").parse::<f64>().unwrap_or(t);
    Ok((0..=last).map(|k| round(k as f64 * dt).min(t_end)).collect())
}

/// Return the number of decimals of the shortest representation of `x` (`0.025` → 3,
/// `1e-7` → 7, `2` → 0).
fn decimals(x: f64) -> usize {
    let s = format!("{x:e}");
    let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
    let fraction = mantissa.split_once('.').map_or(0, |(_, f)| f.len()) as i64;
    let exponent: i64 = exponent.parse().unwrap_or(0);
    (fraction - exponent).clamp(0, 400) as usize
}

fn simulate(
    s: &ArmScenario,
    v: ModelVariant,
    tol: Tolerances,
    grid: Option<&[f64]>,
    keep: bool,
) -> Result<Run, CliError> {
    let model = s.model(v).map_err(SimulationError::Setup)?;
    if keep {
        return Ok(model.run(tol, grid)?);
    }
    let summary = model.simulate(tol, SampleTimes::None, &mut |_| {})?;
    Ok(Run { summary, samples: Vec::new() })
}

/// One cell of the time series: a number or a branch name.
#[derive(Debug, Clone, Copy)]
enum Cell {
    Num(f64),
    Branch(&'static str),
}

/// Return the series column names: `t, phi_deg, omega_deg_s`, then per muscle
/// [`MuscleSample::SERIES`] and `branch`, prefixed `flexor_` / `extensor_`.
fn series_columns() -> Vec<String> {
    let mut names: Vec<String> = ["t", "phi_deg", "omega_deg_s"].map(String::from).to_vec();
    for prefix in ["flexor", "extensor"] {
        let columns = MuscleSample::SERIES.iter().chain(&["branch"]);
        names.extend(columns.map(|c| format!("{prefix}_{c}")));
    }
    names
}

/// Return the cells of one sample, in [`series_columns`] order.
fn sample_cells(s: &Sample) -> Vec<Cell> {
    let mut cells: Vec<Cell> = [s.t, s.phi_deg, s.omega_deg_s].map(Cell::Num).to_vec();
    for m in &s.muscles {
        cells.extend(m.values().map(Cell::Num));
        cells.push(Cell::Branch(m.mtc.branch.name()));
    }
    cells
}

fn check_finite(r: &Run) -> Result<(), CliError> {
    let s = &r.summary;
    let model = s.model.name();
    for (name, metric) in s.metrics() {
        if let Metric::Real(x) = metric {
            finite(|| format!("{model}: {name}"), x)?;
        }
    }
    for sample in &r.samples {
        for (name, cell) in series_columns().iter().zip(sample_cells(sample)) {
            if let Cell::Num(x) = cell {
                finite(|| format!("{model}: {name} at t = {} s", sample.t), x)?;
            }
        }
    }
    Ok(())
}

fn paper(model: ModelVariant) -> Option<(f64, f64)> {
    PAPER.iter().find(|p| p.0 == model).map(|p| (p.1, p.2))
}

fn table(runs: &[Run]) -> String {
    let header = [
        "model",
        "t_reach (s)",
        "paper t_reach",
        "ω_max (°/s)",
        "paper ω_max",
        "t(ω_max) (s)",
        "φ_max (°)",
        "φ(T) (°)",
        "rhs evals",
        "steps acc/rej/retry",
        "flags (flexor; extensor)",
    ];
    let rows: Vec<Vec<String>> = runs.iter().map(|r| table_row(&r.summary)).collect();
    let mut s = table::aligned(&header, rows);
    s.push_str("paper: Haeufle et al. (2014), section 3; its arm geometry is not published, so equal numbers are not expected.\n");
    s
}

fn table_row(s: &Summary) -> Vec<String> {
    let (p_reach, p_omega) = paper(s.model)
        .map_or(("—".into(), "—".into()), |(t, w)| (format!("{t}"), format!("{w}")));
    vec![
        s.model.name().to_owned(),
        s.t_reach_s.map_or("never".into(), |t| format!("{t:.4}")),
        p_reach,
        format!("{:.1}", s.omega_max_deg_s),
        p_omega,
        format!("{:.4}", s.t_omega_max_s),
        format!("{:.2}", s.phi_max_deg),
        format!("{:.2}", s.phi_end_deg),
        s.rhs_evals.to_string(),
        format!("{}/{}/{}", s.steps_accepted, s.steps_rejected, s.stage_retries),
        flags_cell(s),
    ]
}

/// Return both muscles' flag unions for the table (`—` when none was met).
fn flags_cell(s: &Summary) -> String {
    if s.flexor_flags.is_empty() && s.extensor_flags.is_empty() {
        return "—".into();
    }
    let name = |f: hill_core::Flags| if f.is_empty() { "—".to_owned() } else { f.to_string() };
    format!("{}; {}", name(s.flexor_flags), name(s.extensor_flags))
}

/// The columns of `--format csv` (summaries): the model, the metrics with the paper's
/// figures beside theirs.
fn summary_columns() -> Vec<&'static str> {
    let mut names = vec!["model"];
    for key in Summary::KEYS {
        names.push(key);
        match key {
            "t_reach_s" => names.push("paper_t_reach_s"),
            "omega_max_deg_s" => names.push("paper_omega_max_deg_s"),
            _ => {}
        }
    }
    names
}

/// The summaries as CSV; `work(i)` is run `i`'s element work, if asked for (extra columns).
fn summary_csv<'a>(
    runs: &[Run],
    work: impl Fn(usize) -> Option<&'a [MechanicalWork; 2]>,
) -> Result<String, CliError> {
    let mut w = csv_out::writer(Vec::new());
    let mut header: Vec<String> = summary_columns().into_iter().map(String::from).collect();
    if work(0).is_some() {
        header.extend(arm_work::columns());
    }
    w.write_record(&header).map_err(csv_out::error)?;
    for (i, r) in runs.iter().enumerate() {
        let m = &r.summary;
        let paper = paper(m.model);
        let mut record = vec![m.model.name().to_owned()];
        for (key, metric) in m.metrics() {
            record.push(csv_out::metric_cell(metric));
            match key {
                "t_reach_s" => record.push(paper.map_or(String::new(), |p| num(p.0))),
                "omega_max_deg_s" => record.push(paper.map_or(String::new(), |p| num(p.1))),
                _ => {}
            }
        }
        if let Some(work) = work(i) {
            record.extend(arm_work::fields(work).into_iter().map(|(_, x)| num(x)));
        }
        w.write_record(&record).map_err(csv_out::error)?;
    }
    csv_out::text(w)
}

fn series_csv(runs: &[Run]) -> Result<String, CliError> {
    let mut w = csv_out::writer(Vec::new());
    let columns = series_columns();
    w.write_record(std::iter::once("model").chain(columns.iter().map(String::as_str)))
        .map_err(csv_out::error)?;
    for r in runs {
        for sample in &r.samples {
            let cells = sample_cells(sample).into_iter().map(|cell| match cell {
                Cell::Num(x) => num(x),
                Cell::Branch(b) => b.to_owned(),
            });
            let record = std::iter::once(r.summary.model.name().to_owned()).chain(cells);
            w.write_record(record).map_err(csv_out::error)?;
        }
    }
    csv_out::text(w)
}

/// One run of `--format json`: the summary's fields, the paper's figures and the series.
#[derive(Serialize)]
struct RunJson<'a> {
    #[serde(flatten)]
    summary: &'a Summary,
    paper_t_reach_s: Option<f64>,
    paper_omega_max_deg_s: Option<f64>,
    /// `--work`: the fields of [`arm_work::fields`].
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    work: Option<WorkFields>,
    #[serde(skip_serializing_if = "Option::is_none")]
    series: Option<Series<'a>>,
}

/// Named work values (J), serialised as fields of the run's object.
struct WorkFields(Vec<(String, f64)>);

impl Serialize for WorkFields {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (name, x) in &self.0 {
            map.serialize_entry(name, x)?;
        }
        map.end()
    }
}

/// The time series as an object of columns ([`series_columns`]), each an array.
struct Series<'a>(&'a [Sample]);

/// Column `i` of a [`Series`].
struct Column<'a>(&'a [Sample], usize);

impl Serialize for Series<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let columns = series_columns();
        let mut map = s.serialize_map(Some(columns.len()))?;
        for (i, name) in columns.iter().enumerate() {
            map.serialize_entry(name, &Column(self.0, i))?;
        }
        map.end()
    }
}

impl Serialize for Column<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(self.0.len()))?;
        for sample in self.0 {
            match sample_cells(sample)[self.1] {
                Cell::Num(x) => seq.serialize_element(&x)?,
                Cell::Branch(b) => seq.serialize_element(b)?,
            }
        }
        seq.end()
    }
}

fn json<'a>(
    runs: &[Run],
    series: bool,
    work: impl Fn(usize) -> Option<&'a [MechanicalWork; 2]>,
) -> Result<String, CliError> {
    let runs: Vec<RunJson<'_>> = runs
        .iter()
        .enumerate()
        .map(|(i, r)| {
            let paper = paper(r.summary.model);
            RunJson {
                summary: &r.summary,
                paper_t_reach_s: paper.map(|p| p.0),
                paper_omega_max_deg_s: paper.map(|p| p.1),
                work: work(i).map(|w| WorkFields(arm_work::fields(w))),
                series: series.then_some(Series(&r.samples)),
            }
        })
        .collect();
    #[derive(Serialize)]
    struct Doc<'a> {
        runs: Vec<RunJson<'a>>,
    }
    json_text(&Doc { runs })
}

fn model_label(v: ModelVariant) -> &'static str {
    match v {
        ModelVariant::Haeufle2014 => "2014 model",
        _ => "previous model",
    }
}

fn style(v: ModelVariant) -> (&'static str, &'static str, bool) {
    match v {
        ModelVariant::Haeufle2014 => (plot::BLUE, plot::LIGHT_BLUE, false),
        _ => (plot::RED, plot::LIGHT_RED, true),
    }
}

/// Return one line of `f(sample)` over time per run, in its model's style (`light`: the
/// paler colour, for the extensor), labelled `label(model)`.
fn lines(
    runs: &[Run],
    label: impl Fn(&str) -> String,
    light: bool,
    f: impl Fn(&Sample) -> f64,
) -> Vec<Line> {
    let line = |r: &Run| {
        let (dark, pale, dashed) = style(r.summary.model);
        Line {
            label: label(model_label(r.summary.model)),
            color: if light { pale } else { dark },
            dashed,
            points: r.samples.iter().map(|s| (s.t, f(s))).collect(),
        }
    };
    runs.iter().map(line).collect()
}

/// Return the Fig. 5 look-alike: angle (with φ_des), angular velocity, both MTC forces.
fn figure(runs: &[Run], phi_des: f64) -> String {
    let t_max = runs.iter().flat_map(|r| r.samples.last()).map(|s| s.t).fold(0.0, f64::max);
    let mut angle = lines(runs, str::to_owned, false, |s| s.phi_deg);
    angle.push(Line {
        label: format!("φ_des = {phi_des}°"),
        color: plot::GREY,
        dashed: true,
        points: vec![(0.0, phi_des), (t_max, phi_des)],
    });
    let omega = lines(runs, str::to_owned, false, |s| s.omega_deg_s);
    let mut forces = lines(runs, |m| format!("flexor, {m}"), false, |s| s.muscles[0].mtc.f_mtc);
    forces.extend(lines(runs, |m| format!("extensor, {m}"), true, |s| s.muscles[1].mtc.f_mtc));
    let panel = |title: &str, y_label: &str, lines| Panel {
        title: title.into(),
        x_label: "t (s)".into(),
        y_label: y_label.into(),
        lines,
    };
    let panels = [
        panel("Elbow angle", "φ (°)", angle),
        panel("Angular velocity", "φ̇ (°/s)", omega),
        panel("MTC forces", "F_MTC (N)", forces),
    ];
    plot::figure("Elbow-arm scenario (cf. Haeufle et al. 2014, Fig. 5)", &panels, 1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_ends_at_t_end_without_overshoot() {
        assert_eq!(grid(0.25, 1.0).unwrap(), vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        let g = grid(0.1, 1.0).unwrap();
        assert_eq!(g.len(), 11);
        assert!(*g.last().unwrap() <= 1.0);
        assert!(grid(0.0, 1.0).is_err());
        assert!(grid(f64::NAN, 1.0).is_err());
        assert!(grid(1e-12, 1.0).is_err());
    }

    #[test]
    fn grid_times_are_k_dt_rounded_to_the_decimals_of_dt() {
        let g = grid(0.1, 1.0).unwrap();
        let printed: Vec<String> = g.iter().map(|&t| num(t)).collect();
        assert_eq!(
            printed,
            ["0", "0.1", "0.2", "0.3", "0.4", "0.5", "0.6", "0.7", "0.8", "0.9", "1"]
        );
        assert_eq!(num(grid(0.025, 0.1).unwrap()[3]), "0.075");
        assert_eq!(num(grid(1e-7, 1e-6).unwrap()[3]), "3e-7");
        assert_eq!((decimals(0.1), decimals(0.025), decimals(2.0), decimals(1e-7)), (1, 3, 0, 7));
    }
}
