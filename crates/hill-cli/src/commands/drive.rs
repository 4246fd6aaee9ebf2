//! `hill drive`: one muscle driven by sampled `l_MTC(t)` (or a joint angle) and `u(t)`,
//! with activation dynamics, element powers and metabolic energy (hill-core `driven`).

use std::io::Write;

use hill_core::Tolerances;
use hill_core::activation::Umberger;
use hill_core::driven::{
    DrivenActivation, DrivenModel, DrivenRun, DrivenSample, Inputs, SampleHandling,
};
use hill_core::driven::{mtc_length_from_angle, plantarflexion};
use hill_core::energy::EnergySpec;
use hill_io::signals::Signals;

use crate::args::{DataFormat, DriveActivation, DriveArgs};
use crate::error::CliError;
use crate::render::csv::field;
use crate::render::{Json, emit, num};

/// Run `hill drive`.
///
/// # Errors
/// Bad options, files or parameters (exit 2), a failed integration (exit 1), write errors.
pub fn run(args: &DriveArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let signals = Signals::load(&args.input)?;
    let t = signals.increasing_column(&args.time_column)?.to_vec();
    let l_mtc: Vec<f64> = match &args.angle_column {
        Some(name) => {
            let (r, l_ref) =
                (args.lever_arm.unwrap_or(f64::NAN), args.l_mtc_ref.unwrap_or(f64::NAN));
            let angle = signals.column(name)?;
            angle.iter().map(|&a| mtc_length_from_angle(l_ref, r, a.to_radians())).collect()
        }
        None => signals.column(&args.l_mtc_column)?.to_vec(),
    };
    let u = signals.column(&args.u_column)?.to_vec();
    let model = model(args)?;
    let every = every(args.dt, &t)?;
    let inputs = Inputs { t: &t, l_mtc: &l_mtc, u: &u };
    let tol = Tolerances { rtol: args.tol.rtol, atol: args.tol.atol };
    let run = model.run(&inputs, tol, SampleHandling::Intervals, every).map_err(CliError::Arm)?;
    let text = match args.format {
        DataFormat::Csv => series_csv(&run.samples, &DrivenSample::SERIES),
        DataFormat::Json => run_json(&run, &model).render(),
    };
    emit(args.output.as_deref(), out, &text)
}

/// Build the driven model: the GM of the plantarflexion experiment or the `--params` file.
fn model(args: &DriveArgs) -> Result<DrivenModel, CliError> {
    let (muscle, spec, overrides) = match &args.params {
        Some(path) => {
            let f = hill_io::load_driven_params(path)?;
            (f.muscle, f.energy, f.energy_overrides)
        }
        None => (plantarflexion::gm_params(), EnergySpec::default(), Vec::new()),
    };
    let muscle = muscle.validate()?;
    let energy = match args.energy.model() {
        Some(m) => {
            let mut e = EnergySpec { model: m, ..spec }
                .params(muscle.params().f_max, muscle.params().l_ce_opt)?;
            for (name, x) in overrides {
                if let Some(slot) = e.get_mut(name) {
                    *slot = x;
                }
            }
            Some(e)
        }
        None => None,
    };
    let umberger = Umberger::from_fast_twitch(spec.ft);
    let activation = match args.activation {
        DriveActivation::Umberger => DrivenActivation::Umberger(umberger),
        DriveActivation::FirstOrder => {
            DrivenActivation::from_name("first-order", args.tau_act, umberger)
                .unwrap_or(DrivenActivation::None)
        }
        DriveActivation::None => DrivenActivation::None,
    };
    let m = DrivenModel { muscle, variant: args.model.into(), activation, energy };
    m.validate()?;
    Ok(m)
}

/// Return how many input samples lie between outputs for spacing `dt` (s).
fn every(dt: Option<f64>, t: &[f64]) -> Result<usize, CliError> {
    let Some(dt) = dt else { return Ok(1) };
    let span = t.last().copied().unwrap_or(0.0) - t.first().copied().unwrap_or(0.0);
    let mean = span / (t.len().max(2) - 1) as f64;
    let k = (dt / mean).round();
    if !(dt > 0.0 && k.is_finite() && k >= 1.0) {
        return Err(CliError::Usage(format!(
            "--dt {dt}: must be > 0 and at least the sample spacing ({mean} s)"
        )));
    }
    Ok(k as usize)
}

/// Return the column name of series `name` (with its unit suffix, e.g. `energy_J_kg`).
pub(crate) fn column_name(name: &str) -> String {
    let i = DrivenSample::SERIES.iter().position(|s| *s == name).unwrap_or(0);
    match DrivenSample::UNITS[i] {
        "" => name.to_owned(),
        unit => format!("{name}_{unit}"),
    }
}

/// Return the CSV of `samples`, one row per sample, the series `names` as columns.
pub(crate) fn series_csv(samples: &[DrivenSample], names: &[&str]) -> String {
    let idx: Vec<usize> =
        names.iter().filter_map(|n| DrivenSample::SERIES.iter().position(|s| s == n)).collect();
    let header: Vec<String> = names.iter().map(|n| field(&column_name(n))).collect();
    let mut s = header.join(",");
    s.push('\n');
    for x in samples {
        let v = x.values();
        let row: Vec<String> = idx.iter().map(|&i| num(v[i])).collect();
        s.push_str(&row.join(","));
        s.push('\n');
    }
    s
}

/// Return the run as JSON: the model choices, a summary, and every series.
pub(crate) fn run_json(run: &DrivenRun, model: &DrivenModel) -> Json {
    Json::Obj(run_fields(run, model))
}

/// Return the fields of [`run_json`]: `summary` and `series`.
pub(crate) fn run_fields(run: &DrivenRun, model: &DrivenModel) -> Vec<(String, Json)> {
    let s = &run.summary;
    let name = |x: Option<&'static str>| x.map_or(Json::Null, |n| Json::Str(n.into()));
    let summary = Json::Obj(vec![
        ("energy_model".into(), name(model.energy.map(|e| e.model.name()))),
        ("activation".into(), Json::Str(model.activation.name().into())),
        ("model".into(), Json::Str(model.variant.name().into())),
        ("mass_kg".into(), model.energy.map_or(Json::Null, |e| Json::Num(e.mass))),
        ("energy_J_kg".into(), Json::Num(s.last.energy)),
        ("heat_J_kg".into(), Json::Num(s.last.totals.heat())),
        ("work_J_kg".into(), Json::Num(s.last.totals.work)),
        ("efficiency".into(), Json::Num(s.last.totals.efficiency())),
        ("energy_balance_residual_J".into(), Json::Num(s.last.work.residual())),
        ("flags".into(), Json::strs(s.flags.names())),
        ("min_see_stretch_m".into(), Json::Num(s.min_see_stretch)),
        ("l_ce_rel_min".into(), Json::Num(s.l_ce_rel_range.0)),
        ("l_ce_rel_max".into(), Json::Num(s.l_ce_rel_range.1)),
        ("rhs_evals".into(), Json::Int(s.stats.nfev)),
        ("steps_accepted".into(), Json::Int(s.stats.accepted)),
        ("steps_rejected".into(), Json::Int(s.stats.rejected)),
    ]);
    let series = DrivenSample::SERIES
        .iter()
        .enumerate()
        .map(|(i, n)| (column_name(n), Json::nums(run.samples.iter().map(|x| x.values()[i]))))
        .collect();
    vec![("summary".into(), summary), ("series".into(), Json::Obj(series))]
}
