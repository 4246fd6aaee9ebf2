//! `hill arm --work`: each muscle's element work along the arm run,
//! computed by hill-core's `ArmModel::simulate_with_work` (element powers integrated by
//! Gauss–Legendre quadrature on the dense output, stored energies in closed form) and
//! laid out here as named fields for the table, CSV and JSON.

use hill_core::arm::{Run, SampleTimes, SimulationError};
use hill_core::energy::MechanicalWork;
use hill_core::{ArmScenario, ModelVariant, Tolerances};

use crate::error::{CliError, finite};
use crate::render::table;

/// The two muscles, in the order of hill-core's ledgers.
const MUSCLES: [&str; 2] = ["flexor", "extensor"];

/// Return the CSV/JSON column names of [`fields`]: `<muscle>_<term>_J` for hill-core's
/// `MechanicalWork::TERMS` (`w_ce`, `w_mtc`, `d_sde`, `de_see`, `de_pee`, `residual`).
pub fn columns() -> Vec<String> {
    MUSCLES
        .iter()
        .flat_map(|m| MechanicalWork::TERMS.iter().map(move |n| format!("{m}_{n}_J")))
        .collect()
}

/// Return the named work fields of both muscles (`flexor_w_ce_J`, …; J), in [`columns`] order.
pub fn fields(work: &[MechanicalWork; 2]) -> Vec<(String, f64)> {
    columns().into_iter().zip(work.iter().flat_map(MechanicalWork::terms)).collect()
}

/// Simulate like `hill arm` and keep both muscles' work: the samples (every accepted
/// step, or `grid`) when `keep`.
///
/// # Errors
/// Bad parameters (exit 2), a failed integration (exit 1), a non-finite work value.
pub fn simulate(
    s: &ArmScenario,
    v: ModelVariant,
    tol: Tolerances,
    grid: Option<&[f64]>,
    keep: bool,
) -> Result<(Run, [MechanicalWork; 2]), CliError> {
    let model = s.model(v).map_err(SimulationError::Setup)?;
    let (run, work) = if keep {
        model.run_with_work(tol, grid)?
    } else {
        let (summary, work) = model.simulate_with_work(tol, SampleTimes::None, &mut |_| {})?;
        (Run { summary, samples: Vec::new() }, work)
    };
    for (name, x) in fields(&work) {
        finite(|| format!("{}: {name}", v.name()), x)?;
    }
    Ok((run, work))
}

/// Return the table block printed after the summary: one row per model and muscle.
pub fn table(runs: &[(ModelVariant, [MechanicalWork; 2])]) -> String {
    let header = [
        "model",
        "muscle",
        "W_CE (J)",
        "W_MTC (J)",
        "D_SDE (J)",
        "ΔE_SEE (J)",
        "ΔE_PEE (J)",
        "residual (J)",
    ];
    let rows = runs
        .iter()
        .flat_map(|(v, work)| {
            MUSCLES.iter().zip(work).map(move |(muscle, w)| {
                let mut row = vec![v.name().to_owned(), (*muscle).to_owned()];
                row.extend(w.terms().map(|x| format!("{x:.6e}")));
                row
            })
        })
        .collect();
    let mut s = String::from("\nmechanical work of each muscle's elements over the run:\n");
    s.push_str(&table::aligned(&header, rows));
    s.push_str(
        "residual = W_CE − (W_MTC + ΔE_SEE + ΔE_PEE + D_SDE), zero up to the integration error.\n",
    );
    s
}
