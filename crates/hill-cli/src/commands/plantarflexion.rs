//! `hill plantarflexion`: the in-vivo validation of Haeufle et al. (2020) — the GM of
//! docs/reference/plantarflexion.md#gm-muscle driven by the shipped ankle angle and EMG for 60 s,
//! its predicted energy against the ³¹P-MRS measurements, and the figure (energy with ±10 % bars;
//! a(t), F_MTC(t)).

use std::fmt::Write as _;
use std::io::Write;

use hill_core::Tolerances;
use hill_core::driven::plantarflexion::{self, ComparisonRow};
use hill_core::driven::{DrivenModel, DrivenRun, Inputs, SampleHandling};
use hill_core::energy::EnergyModel;
use hill_io::signals;

use super::drive::{run_fields, series_csv};
use crate::args::{ArmFormat, PlantarflexionArgs};
use crate::error::CliError;
use crate::render::svg::{self as plot, Line, Panel};
use crate::render::{Json, emit, table};

/// Columns of the CSV output.
const CSV_SERIES: [&str; 7] = ["t", "energy", "heat", "work", "activation", "f_mtc", "l_ce"];

/// Run `hill plantarflexion`.
///
/// # Errors
/// Bad tolerances (exit 2), a failed integration (exit 1), write errors.
pub fn run(args: &PlantarflexionArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let energy: EnergyModel = args.energy.into();
    let model = plantarflexion::model(energy)?;
    let (t, l_mtc, u) = signals::plantarflexion_inputs()?;
    let measured = signals::plantarflexion::measured()?;
    let inputs = Inputs { t: &t, l_mtc: &l_mtc, u: &u };
    let tol = Tolerances { rtol: args.tol.rtol, atol: args.tol.atol };
    let run = model
        .run(&inputs, tol, SampleHandling::Intervals, plantarflexion::OUTPUT_EVERY)
        .map_err(CliError::Arm)?;
    let rows = plantarflexion::compare(&run.samples, &measured);
    if let Some(path) = &args.plot {
        emit(Some(path), out, &figure(&run, &rows, energy))?;
    }
    let text = match args.format {
        ArmFormat::Table => report(&run, &rows, &model),
        ArmFormat::Csv => series_csv(&run.samples, &CSV_SERIES),
        ArmFormat::Json => {
            let mut fields = run_fields(&run, &model);
            fields.push(("comparison".into(), comparison_json(&rows)));
            Json::Obj(fields).render()
        }
    };
    emit(args.output.as_deref(), out, &text)
}

fn f(x: f64, digits: usize) -> String {
    format!("{x:.digits$}")
}

/// The comparison table, the heat/work split at 60 s and the run's checks.
fn report(run: &DrivenRun, rows: &[ComparisonRow], model: &DrivenModel) -> String {
    let name = model.energy.map_or("none", |e| e.model.name());
    let mut s = format!(
        "Plantarflexion, Haeufle et al. (2020): GM, energy model {name}, 60 s of 4 kHz data\n\n"
    );
    let body = rows
        .iter()
        .map(|r| {
            vec![
                f(r.t, 2),
                f(r.measured, 1),
                f(r.predicted, 1),
                f(r.measured_rel, 1),
                f(r.predicted_rel, 1),
            ]
        })
        .collect();
    s.push_str(&table::aligned(
        &[
            "t (s)",
            "measured (J/kg)",
            "predicted (J/kg)",
            "measured rel. 1.96 s",
            "predicted rel. 1.96 s",
        ],
        body,
    ));
    let last = &run.summary.last;
    let e = &last.totals;
    let _ = write!(
        s,
        "\nat t = {} s: E = {} J/kg = H {} (activation-maintenance {}, shortening-lengthening {}) \
         + |W| {} J/kg; efficiency {}\n",
        f(last.t, 2),
        f(last.energy, 2),
        f(e.heat(), 2),
        f(e.heat_am, 2),
        f(e.heat_sl, 2),
        f(e.work.abs(), 2),
        f(e.efficiency(), 4),
    );
    let sm = &run.summary;
    let flags: Vec<&str> = sm.flags.names().collect();
    let _ = writeln!(
        s,
        "checks: flags {}; smallest SEE stretch {} mm (tendon taut); l_CE/l_CE,opt in [{}, {}]; \
         {} rhs calls, {} steps ({} rejected)",
        if flags.is_empty() { "none".to_owned() } else { flags.join("|") },
        f(sm.min_see_stretch * 1e3, 3),
        f(sm.l_ce_rel_range.0, 3),
        f(sm.l_ce_rel_range.1, 3),
        sm.stats.nfev,
        sm.stats.accepted,
        sm.stats.rejected,
    );
    s
}

fn comparison_json(rows: &[ComparisonRow]) -> Json {
    let col = |g: fn(&ComparisonRow) -> f64| Json::nums(rows.iter().map(g));
    Json::Obj(vec![
        ("t_s".into(), col(|r| r.t)),
        ("measured_J_kg".into(), col(|r| r.measured)),
        ("predicted_J_kg".into(), col(|r| r.predicted)),
        ("measured_rel_J_kg".into(), col(|r| r.measured_rel)),
        ("predicted_rel_J_kg".into(), col(|r| r.predicted_rel)),
    ])
}

/// Two panels: E, H, |W| with the measurements and ±10 % bars; a(t) and F_MTC/F_max.
fn figure(run: &DrivenRun, rows: &[ComparisonRow], energy: EnergyModel) -> String {
    let pts = |g: &dyn Fn(&hill_core::driven::DrivenSample) -> f64| -> Vec<(f64, f64)> {
        run.samples.iter().step_by(2).map(|x| (x.t, g(x))).collect()
    };
    let line =
        |label: &str, color, dashed, points| Line { label: label.into(), color, dashed, points };
    let mut energy_lines = vec![
        line(&format!("E predicted ({})", energy.name()), plot::BLUE, false, pts(&|x| x.energy)),
        line("H (heat)", plot::LIGHT_BLUE, true, pts(&|x| x.totals.heat())),
        line("|W| (work)", plot::GREY, true, pts(&|x| x.totals.work.abs())),
        line(
            "E measured (31P-MRS) ±10 %",
            plot::RED,
            false,
            rows.iter().map(|r| (r.t, r.measured)).collect(),
        ),
    ];
    for r in rows {
        let (lo, hi, w) = (0.9 * r.measured, 1.1 * r.measured, 0.4);
        for points in [
            vec![(r.t, lo), (r.t, hi)],
            vec![(r.t - w, lo), (r.t + w, lo)],
            vec![(r.t - w, hi), (r.t + w, hi)],
        ] {
            energy_lines.push(line("", plot::RED, false, points));
        }
    }
    let f_max = 1.0 / plantarflexion::gm_params().f_max;
    let panels = [
        Panel {
            title: "Energy expenditure of the GM".into(),
            x_label: "t (s)".into(),
            y_label: "energy (J/kg)".into(),
            lines: energy_lines,
        },
        Panel {
            title: "Activation and MTC force".into(),
            x_label: "t (s)".into(),
            y_label: "a, F_MTC / F_max (1)".into(),
            lines: vec![
                line("a (activation)", plot::BLUE, false, pts(&|x| x.a)),
                line("F_MTC / F_max", plot::RED, false, pts(&|x| x.mtc.f_mtc * f_max)),
            ],
        },
    ];
    plot::figure(
        "Plantarflexion: model prediction vs in-vivo MRS (Haeufle et al. 2020)",
        &panels,
        1,
    )
}
