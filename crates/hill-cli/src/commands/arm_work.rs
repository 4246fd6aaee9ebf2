//! `hill arm --work`: each muscle's element work along the arm run (issue 13, item 1),
//! computed by hill-core's `ArmModel::simulate_with_work` (element powers integrated by
//! Gauss–Legendre quadrature on the dense output, stored energies in closed form) and
//! laid out here as named fields for the table, CSV and JSON.

use hill_core::arm::{ArmError, Run, SampleTimes};
use hill_core::energy::MechanicalWork;
use hill_core::{ArmScenario, ModelVariant, Tolerances};

use crate::error::{CliError, finite};
use crate::render::table;

/// The per-muscle work fields (J), in output order; each is prefixed `flexor_` or
/// `extensor_` in CSV and JSON.
pub const FIELDS: [(&str, &str); 6] = [
    ("w_ce_J", "W_CE: work done by the contractile element, ∫ −F_CE l̇_CE dt"),
    ("w_mtc_J", "W_MTC: work done by the MTC on the arm, ∫ −F_MTC l̇_MTC dt"),
    ("d_sde_J", "D_SDE: energy dissipated in the serial damper, ∫ F_SDE l̇_SEE dt (≥ 0)"),
    ("de_see_J", "ΔE_SEE: change of the tendon's stored energy, end − start"),
    ("de_pee_J", "ΔE_PEE: change of the parallel spring's stored energy, end − start"),
    ("balance_J", "W_CE − (W_MTC + ΔE_SEE + ΔE_PEE + D_SDE): zero up to the integration error"),
];

/// The two muscles, in the order of hill-core's ledgers.
const MUSCLES: [&str; 2] = ["flexor", "extensor"];

/// Return the values of [`FIELDS`] for one muscle's ledger (J).
fn values(w: &MechanicalWork) -> [f64; 6] {
    [w.ce, w.mtc, w.sde, w.delta_e_see(), w.delta_e_pee(), w.residual()]
}

/// Return the named work fields of both muscles (`flexor_w_ce_J`, …), in output order.
pub fn fields(work: &[MechanicalWork; 2]) -> Vec<(String, f64)> {
    let mut out = Vec::with_capacity(12);
    for (muscle, w) in MUSCLES.iter().zip(work) {
        for ((name, _), x) in FIELDS.iter().zip(values(w)) {
            out.push((format!("{muscle}_{name}"), x));
        }
    }
    out
}

/// Return the CSV/JSON column names of [`fields`].
pub fn columns() -> Vec<String> {
    MUSCLES.iter().flat_map(|m| FIELDS.iter().map(move |(n, _)| format!("{m}_{n}"))).collect()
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
    let model = s.model(v).map_err(ArmError::Setup)?;
    let times = match (keep, grid) {
        (false, _) => SampleTimes::None,
        (true, Some(g)) => SampleTimes::At(g),
        (true, None) => SampleTimes::Steps,
    };
    let mut samples = Vec::new();
    let (summary, work) = model.simulate_with_work(tol, times, &mut |x| samples.push(*x))?;
    for (name, x) in fields(&work) {
        finite(|| format!("{}: {name}", v.name()), x)?;
    }
    Ok((Run { summary, samples }, work))
}

/// Return the table block printed after the summary: one row per model and muscle.
pub fn table(runs: &[(ModelVariant, [MechanicalWork; 2])]) -> String {
    let header =
        ["model", "muscle", "W_CE (J)", "W_MTC (J)", "D_SDE (J)", "ΔE_SEE (J)", "ΔE_PEE (J)", "balance (J)"];
    let rows = runs
        .iter()
        .flat_map(|(v, work)| {
            MUSCLES.iter().zip(work).map(move |(muscle, w)| {
                let mut row = vec![v.name().to_owned(), (*muscle).to_owned()];
                row.extend(values(w).map(|x| format!("{x:.6e}")));
                row
            })
        })
        .collect();
    let mut s = String::from("\nmechanical work of each muscle's elements over the run:\n");
    s.push_str(&table::aligned(&header, rows));
    s.push_str("balance = W_CE − (W_MTC + ΔE_SEE + ΔE_PEE + D_SDE), zero up to the integration error.\n");
    s
}
