//! `hill eval --jacobian`: the exact partial derivatives of every evaluated row as extra
//! columns, from hill-core's `Muscle::evaluate_with_jacobian` (translation only).
//!
//! 16 columns `d_<output>/d_<input>` for the outputs `dot_l_CE`, `F_MTC`, `F_SEE`, `F_CE`
//! and the inputs `l_CE`, `l_MTC`, `dot_l_MTC`, `q` (SI units: output unit over input
//! unit), then `kinks` (non-smooth points within `KINK_TOLERANCE`, joined by `|`, where
//! the partials are one-sided, on the side the value uses).

use hill_core::{Kinks, ModelVariant, Muscle};

use super::{INPUTS, MUSCLE_NAMES, Row, csv_error};
use crate::error::CliError;
use crate::render::{Json, num};

/// The differentiated outputs, in the order of the columns.
const OUTPUTS: [&str; 4] = ["dot_l_CE", "F_MTC", "F_SEE", "F_CE"];

/// One row's partials (outputs × inputs, row-major) and kinks.
pub(super) struct Partials {
    values: [f64; 16],
    kinks: Kinks,
}

/// Return the column names: `d_dot_l_CE/d_l_CE`, …, `d_F_CE/d_q`, `kinks`.
fn names() -> impl Iterator<Item = String> {
    OUTPUTS
        .into_iter()
        .flat_map(|o| INPUTS.into_iter().map(move |i| format!("d_{o}/d_{i}")))
        .chain(["kinks".to_owned()])
}

/// Differentiate every row with its muscle.
///
/// # Errors
/// The row's line when a partial is not finite (see `Muscle::evaluate_with_jacobian`).
pub(super) fn partials(
    rows: &[Row],
    muscles: &[Muscle; 2],
    variant: ModelVariant,
) -> Result<Vec<Partials>, CliError> {
    rows.iter()
        .map(|r| {
            let m = &muscles[MUSCLE_NAMES.iter().position(|n| *n == r.muscle).unwrap_or(0)];
            let (_, j) = m
                .evaluate_with_jacobian(variant, &r.input)
                .map_err(|e| csv_error(r.line, e.to_string()))?;
            let rows = [j.d_dot_l_ce, j.d_f_mtc, j.d_f_see, j.d_f_ce];
            let values = core::array::from_fn(|k| rows[k / 4][k % 4]);
            Ok(Partials { values, kinks: j.kinks })
        })
        .collect()
}

/// The header suffix (`,d_…,kinks`), empty without `--jacobian`.
pub(super) fn csv_header(jac: Option<&[Partials]>) -> String {
    jac.map_or(String::new(), |_| names().map(|n| format!(",{n}")).collect())
}

/// The fields of row `i` (`,…`), empty without `--jacobian`.
pub(super) fn csv_fields(jac: Option<&[Partials]>, i: usize) -> String {
    jac.map_or(String::new(), |p| {
        let values = p[i].values.iter().map(|x| format!(",{}", num(*x)));
        values.chain([format!(",{}", p[i].kinks)]).collect()
    })
}

/// The JSON fields of row `i`, none without `--jacobian`.
pub(super) fn json_fields(jac: Option<&[Partials]>, i: usize) -> Vec<(String, Json)> {
    let Some(p) = jac else { return Vec::new() };
    let values =
        p[i].values.iter().map(|x| Json::Num(*x)).chain([Json::Str(p[i].kinks.to_string())]);
    names().zip(values).collect()
}
