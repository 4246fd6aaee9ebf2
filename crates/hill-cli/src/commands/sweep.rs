//! `hill sweep`: run the arm scenario for every parameter set of a grid file.
//!
//! The grid file (TOML axes or CSV rows) is read by [`hill_io::load_grid`]; the runs go to
//! [`hill_core::sweep::sweep_parallel`] in chunks, so that a progress bar can advance
//! between them; the rows are those of one call. Output: one CSV row or JSON object per
//! run with its parameters, the summary metrics and the error of a failed run.

use std::fmt::Write as _;
use std::io::Write;
use std::num::NonZeroUsize;
use std::time::{Duration, Instant};

use hill_core::arm::{ArmError, Metric, Summary};
use hill_core::{ArmScenario, ModelVariant, Tolerances};
use hill_io::{Grid, load_grid};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};

use crate::args::{DataFormat, SweepArgs};
use crate::error::CliError;
use crate::render::{Json, csv, emit, num};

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
    let grid = load_grid(&args.grid)?;
    let base = super::load_scenario(args.params.as_deref())?;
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
            scenarios.push(grid.scenario(base, i).map_err(|e| CliError::Usage(e.to_string()))?);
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

fn csv(grid: &Grid, variant: ModelVariant, outcomes: &[Outcome]) -> String {
    let mut s = format!("{},model,{},error\n", grid.names().join(","), Summary::KEYS.join(","));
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
                    s.push_str(&csv::metric_cell(metric));
                }
                s.push_str(",\n");
            }
            Err(e) => {
                let empty = ",".repeat(Summary::KEYS.len() + 1);
                let _ = writeln!(s, "{empty}{}", csv::field(e));
            }
        }
    }
    s
}

fn json(grid: &Grid, variant: ModelVariant, outcomes: &[Outcome]) -> Json {
    let runs = outcomes.iter().enumerate().map(|(i, o)| {
        let params = grid.names().iter().cloned().zip(grid.values(i).into_iter().map(Json::Num));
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
    fn chunked_runs_equal_one_sweep_parallel_call() {
        // 3 chunks on 1 thread (64 runs each), 2 on 2 threads, with a failing run.
        let g = hill_io::parse_grid_toml(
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
}
