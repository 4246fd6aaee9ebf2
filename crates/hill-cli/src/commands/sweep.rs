//! `hill sweep`: run the arm scenario for every parameter set of a grid file.
//!
//! The grid file (TOML axes or CSV rows) is read by [`hill_io::load_grid`]; the runs go to
//! [`hill_core::sweep::sweep_parallel`] in chunks, so that a progress bar can advance
//! between them; the rows are those of one call, written as each chunk is done (a sweep
//! of any size is never one `String`). Output: one CSV row or JSON object per run and
//! model with its parameters, the model, the summary metrics and the error of a failed
//! run. The CSV output is itself a grid (`hill_io::parse_grid_csv` passes over the result
//! columns and reads the model column), so it reads back into the same runs.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::num::NonZeroUsize;
use std::path::Path;
use std::time::{Duration, Instant};

use hill_core::arm::{Metric, SimulationError, Summary};
use hill_core::{ArmScenario, ModelVariant, Tolerances};
use hill_io::{Grid, load_grid};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressState, ProgressStyle};

use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};

use crate::args::{DataFormat, ModelChoice, SweepArgs};
use crate::error::CliError;
use crate::render::{csv as csv_out, json, num};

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
    let tol = Tolerances { rtol: args.rtol, atol: args.atol };
    tol.validate()?;
    let threads = args.threads.map_or_else(
        || std::thread::available_parallelism().map_or(1, NonZeroUsize::get),
        |n| n as usize,
    );
    let jobs = Jobs { grid: &grid, variants: args.model.variants() };
    let target = args.output.as_deref();
    let mut file;
    let mut stdout;
    let sink: &mut dyn Write = match target {
        Some(p) => {
            let f = File::create(p).map_err(|source| write_error(target, source))?;
            file = BufWriter::new(f);
            &mut file
        }
        None => {
            stdout = BufWriter::new(out);
            &mut stdout
        }
    };
    let mut rows = Rows::start(sink, args.format, &grid, model_label(args.model))?;
    run_all(&jobs, &base, tol, threads, &mut |job, result| rows.row(sink, &grid, job, result))?;
    rows.finish(sink)?;
    sink.flush().map_err(|e| write_error(target, e))
}

fn write_error(path: Option<&Path>, source: std::io::Error) -> CliError {
    CliError::Write { path: path.map(Path::to_path_buf), source }
}

/// The name of `--model` in the JSON output.
fn model_label(m: ModelChoice) -> &'static str {
    match m {
        ModelChoice::Both => "both",
        other => other.variants()[0].name(),
    }
}

/// The runs of a sweep: each grid run once per model (its `model` column's, or each of
/// `variants`).
struct Jobs<'a> {
    grid: &'a Grid,
    variants: &'a [ModelVariant],
}

/// One run of one model.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Job {
    /// The grid run.
    run: usize,
    /// The model.
    variant: ModelVariant,
}

impl Jobs<'_> {
    fn len(&self) -> usize {
        (0..self.grid.len()).map(|i| self.grid.model(i).map_or(self.variants.len(), |_| 1)).sum()
    }

    fn iter(&self) -> impl Iterator<Item = Job> + '_ {
        (0..self.grid.len()).flat_map(move |run| {
            let own = self.grid.model(run).map(|m| vec![m]);
            own.unwrap_or_else(|| self.variants.to_vec())
                .into_iter()
                .map(move |variant| Job { run, variant })
        })
    }
}

/// Simulate every job on `threads` threads, in chunks, with a progress bar; hand each
/// result to `emit` in job order as its chunk is done (memory bounded by one chunk).
fn run_all(
    jobs: &Jobs<'_>,
    base: &ArmScenario,
    tol: Tolerances,
    threads: usize,
    emit: &mut dyn FnMut(Job, Result<Summary, SimulationError>) -> Result<(), CliError>,
) -> Result<(), CliError> {
    let n = jobs.len();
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
    let mut done = 0;
    let mut all = jobs.iter().peekable();
    let mut batch: Vec<Job> = Vec::with_capacity(chunk.min(n));
    while all.peek().is_some() {
        batch.clear();
        batch.extend(all.by_ref().take(chunk));
        let mut results: Vec<Option<Result<Summary, SimulationError>>> = vec![None; batch.len()];
        for &variant in &ModelVariant::ALL {
            let (index, scenarios): (Vec<usize>, Vec<ArmScenario>) = batch
                .iter()
                .enumerate()
                .filter(|(_, j)| j.variant == variant)
                .map(|(k, j)| Ok((k, jobs.grid.scenario(base, j.run)?)))
                .collect::<Result<Vec<_>, hill_io::GridError>>()
                .map_err(|e| CliError::Usage(e.to_string()))?
                .into_iter()
                .unzip();
            let out = hill_core::sweep::sweep_parallel(&scenarios, variant, tol, threads);
            for (k, r) in index.into_iter().zip(out) {
                results[k] = Some(r);
            }
        }
        for (job, r) in batch.iter().zip(results) {
            if let Some(r) = r {
                emit(*job, r)?;
            }
        }
        done += batch.len();
        if !shown && start.elapsed() >= SHOW_PROGRESS_AFTER {
            shown = true;
            bar.set_draw_target(ProgressDrawTarget::stderr());
        }
        bar.set_position(done as u64);
    }
    bar.finish_and_clear();
    Ok(())
}

/// A run's summary, or why it failed.
type Outcome = Result<Summary, String>;

/// Return the summary if every metric is finite, otherwise the message.
fn outcome(result: Result<Summary, SimulationError>) -> Outcome {
    let s = result.map_err(|e| e.to_string())?;
    let non_finite = s.metrics().into_iter().find_map(|(name, m)| match m {
        Metric::Real(x) if !x.is_finite() => Some(format!("{name} is {x}")),
        _ => None,
    });
    non_finite.map_or(Ok(s), Err)
}

/// One run of the JSON output: parameters, model, metrics (null when failed), error.
struct JsonRun<'a> {
    grid: &'a Grid,
    job: Job,
    outcome: &'a Outcome,
}

impl Serialize for JsonRun<'_> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let names = self.grid.names();
        let mut map = s.serialize_map(Some(names.len() + Summary::KEYS.len() + 2))?;
        for (name, x) in names.iter().zip(self.grid.values(self.job.run)) {
            map.serialize_entry(name, &x)?;
        }
        map.serialize_entry("model", &self.job.variant)?;
        for (i, key) in Summary::KEYS.iter().enumerate() {
            match self.outcome {
                Ok(m) => match m.metrics()[i].1 {
                    Metric::Real(x) => map.serialize_entry(key, &x)?,
                    Metric::Count(c) => map.serialize_entry(key, &c)?,
                    Metric::Missing => map.serialize_entry(key, &None::<f64>)?,
                    Metric::Flags(f) => map.serialize_entry(key, &f)?,
                },
                Err(_) => map.serialize_entry(key, &None::<f64>)?,
            }
        }
        map.serialize_entry("error", &self.outcome.as_ref().err())?;
        map.end()
    }
}

/// The output being written, row by row.
enum Rows {
    Csv(Box<csv::Writer<Vec<u8>>>),
    Json(json::Rows),
}

impl Rows {
    fn start(
        out: &mut dyn Write,
        format: DataFormat,
        grid: &Grid,
        model: &str,
    ) -> Result<Rows, CliError> {
        match format {
            DataFormat::Csv => {
                let mut w = csv_out::writer(Vec::new());
                let header = grid.names().iter().map(String::as_str).chain(["model"]);
                let header = header.chain(Summary::KEYS).chain(["error"]);
                w.write_record(header).map_err(csv_out::error)?;
                let mut rows = Rows::Csv(Box::new(w));
                rows.flush(out)?;
                Ok(rows)
            }
            DataFormat::Json => Ok(Rows::Json(json::Rows::start(out, "model", &model, "runs")?)),
        }
    }

    fn row(
        &mut self,
        out: &mut dyn Write,
        grid: &Grid,
        job: Job,
        result: Result<Summary, SimulationError>,
    ) -> Result<(), CliError> {
        let outcome = outcome(result);
        match self {
            Rows::Csv(w) => {
                let mut record: Vec<String> = grid.values(job.run).into_iter().map(num).collect();
                record.push(job.variant.name().to_owned());
                match &outcome {
                    Ok(m) => {
                        record.extend(m.metrics().map(|(_, metric)| csv_out::metric_cell(metric)));
                        record.push(String::new());
                    }
                    Err(e) => {
                        record.extend(Summary::KEYS.map(|_| String::new()));
                        record.push(e.clone());
                    }
                }
                w.write_record(&record).map_err(csv_out::error)?;
                self.flush(out)
            }
            Rows::Json(rows) => rows.row(out, &JsonRun { grid, job, outcome: &outcome }),
        }
    }

    /// Pass the CSV writer's buffered text on to `out`.
    fn flush(&mut self, out: &mut dyn Write) -> Result<(), CliError> {
        if let Rows::Csv(w) = self {
            let full = std::mem::replace(&mut **w, csv_out::writer(Vec::new()));
            let bytes = full
                .into_inner()
                .map_err(|e| CliError::Write { path: None, source: e.into_error() })?;
            out.write_all(&bytes).map_err(|source| CliError::Write { path: None, source })?;
        }
        Ok(())
    }

    fn finish(self, out: &mut dyn Write) -> Result<(), CliError> {
        match self {
            Rows::Csv(_) => Ok(()),
            Rows::Json(rows) => rows.finish(out),
        }
    }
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
        let jobs = Jobs { grid: &g, variants: &[v] };
        for threads in [1, 2, 3] {
            let mut got = Vec::new();
            run_all(&jobs, &base, tol, threads, &mut |_, r| {
                got.push(r);
                Ok(())
            })
            .unwrap();
            assert_eq!(got, one_call);
        }
    }
}
