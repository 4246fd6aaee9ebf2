//! `hill arm`: simulate the elbow-arm scenario (paper section 3, Eq. 20) for one or both
//! models and report it: a side-by-side table with the paper's figures, CSV or JSON
//! (summary and optional time series), and the Fig. 5 look-alike as SVG.

use std::fmt::Write as _;
use std::io::Write;

use hill_core::arm::{ArmError, Metric, MuscleSample, PAPER, Run, Sample, SampleTimes, Summary};
use hill_core::{ArmScenario, ModelVariant, Tolerances};

use crate::args::{ArmArgs, ArmFormat};
use crate::error::{CliError, finite};
use crate::render::svg::{self as plot, Line, Panel};
use crate::render::{Json, emit, num, table};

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
    let scenario = scenario(args)?;
    let tol = Tolerances { rtol: args.rtol, atol: args.atol };
    let grid = args.dt.map(|dt| grid(dt, scenario.arm.t_end)).transpose()?;
    let keep = args.series || args.plot.is_some();
    let runs = args
        .model
        .variants()
        .iter()
        .map(|&v| simulate(&scenario, v, tol, grid.as_deref(), keep))
        .collect::<Result<Vec<_>, _>>()?;
    for r in &runs {
        check_finite(r)?;
    }
    if let Some(path) = &args.plot {
        emit(Some(path), out, &figure(&runs, scenario.arm.phi_des_deg))?;
    }
    let text = match args.format {
        ArmFormat::Table => table(&runs),
        ArmFormat::Csv if args.series => series_csv(&runs),
        ArmFormat::Csv => summary_csv(&runs),
        ArmFormat::Json => json(&runs, args.series).render(),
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

/// Return the sample times `0, dt, 2 dt, … ≤ t_end`.
fn grid(dt: f64, t_end: f64) -> Result<Vec<f64>, CliError> {
    let n = t_end / dt;
    if !(dt > 0.0 && dt.is_finite() && n.is_finite() && n <= MAX_GRID) {
        return Err(CliError::Usage(format!(
            "--dt {dt}: must be > 0 and give at most {MAX_GRID} samples up to t_end = {t_end} s"
        )));
    }
    let last = (n * (1.0 + 1e-12)).floor() as u64;
    Ok((0..=last).map(|k| (k as f64 * dt).min(t_end)).collect())
}

fn simulate(
    s: &ArmScenario,
    v: ModelVariant,
    tol: Tolerances,
    grid: Option<&[f64]>,
    keep: bool,
) -> Result<Run, CliError> {
    let model = s.model(v).map_err(ArmError::Setup)?;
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

fn summary_csv(runs: &[Run]) -> String {
    let mut s = String::from(
        "model,t_reach_s,paper_t_reach_s,omega_max_deg_s,paper_omega_max_deg_s,t_omega_max_s,\
         phi_max_deg,phi_end_deg,rhs_evals,steps_accepted,steps_rejected,stage_retries,\
         flexor_flags,extensor_flags\n",
    );
    for r in runs {
        let m = &r.summary;
        let (p_reach, p_omega) =
            paper(m.model).map_or((String::new(), String::new()), |(t, w)| (num(t), num(w)));
        let _ = writeln!(
            s,
            "{},{},{p_reach},{},{p_omega},{},{},{},{},{},{},{},{},{}",
            m.model.name(),
            m.t_reach_s.map_or(String::new(), num),
            num(m.omega_max_deg_s),
            num(m.t_omega_max_s),
            num(m.phi_max_deg),
            num(m.phi_end_deg),
            m.rhs_evals,
            m.steps_accepted,
            m.steps_rejected,
            m.stage_retries,
            m.flexor_flags,
            m.extensor_flags
        );
    }
    s
}

fn series_csv(runs: &[Run]) -> String {
    let mut s = format!("model,{}\n", series_columns().join(","));
    for r in runs {
        for sample in &r.samples {
            s.push_str(r.summary.model.name());
            for cell in sample_cells(sample) {
                s.push(',');
                match cell {
                    Cell::Num(x) => s.push_str(&num(x)),
                    Cell::Branch(b) => s.push_str(b),
                }
            }
            s.push('\n');
        }
    }
    s
}

fn json(runs: &[Run], series: bool) -> Json {
    let runs = runs
        .iter()
        .map(|r| {
            let mut fields = summary_json(&r.summary);
            if series {
                fields.push(("series".into(), series_json(&r.samples)));
            }
            Json::Obj(fields)
        })
        .collect();
    Json::Obj(vec![("runs".into(), Json::Arr(runs))])
}

fn summary_json(s: &Summary) -> Vec<(String, Json)> {
    let metrics = s.metrics().map(|(k, m)| (k.to_owned(), Json::metric(m)));
    std::iter::once(("model".to_owned(), Json::Str(s.model.name().into()))).chain(metrics).collect()
}

fn series_json(samples: &[Sample]) -> Json {
    let rows: Vec<Vec<Cell>> = samples.iter().map(sample_cells).collect();
    let column = |i: usize| {
        let cells = rows.iter().map(|r| match r[i] {
            Cell::Num(x) => Json::Num(x),
            Cell::Branch(b) => Json::Str(b.into()),
        });
        Json::Arr(cells.collect())
    };
    let fields = series_columns().into_iter().enumerate().map(|(i, name)| (name, column(i)));
    Json::Obj(fields.collect())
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
}
