//! `hill eval --jacobian`: the exact partial derivatives of every evaluated row as extra
//! columns, from hill-core's `Muscle::evaluate_with_jacobian` (translation only).
//!
//! 16 columns `d_<output>/d_<input>` for the outputs `dot_l_CE`, `F_MTC`, `F_SEE`, `F_CE`
//! and the inputs `l_CE`, `l_MTC`, `dot_l_MTC`, `q` (SI units: output unit over input
//! unit), then `kinks` (non-smooth points within `KINK_TOLERANCE`, joined by `|`, where
//! the partials are one-sided, on the side the value uses). The row sink of `hill eval`
//! writes them after the selected outputs, in CSV and JSON.

use hill_core::{Kinks, ModelVariant, Muscle};
use hill_io::State;

use super::INPUTS;
use crate::error::CliError;

/// The differentiated outputs, in the order of the columns.
const OUTPUTS: [&str; 4] = ["dot_l_CE", "F_MTC", "F_SEE", "F_CE"];

/// The name of the kinks column, after the 16 partials.
pub(super) const KINKS: &str = "kinks";

/// One row's partials (outputs × inputs, row-major) and kinks.
pub(super) struct Partials {
    /// `d_<output>/d_<input>` in [`names`] order.
    pub(super) values: [f64; 16],
    /// The non-smooth points the state is near.
    pub(super) kinks: Kinks,
}

/// Return the partials' column names: `d_dot_l_CE/d_l_CE`, …, `d_F_CE/d_q`.
pub(super) fn names() -> impl Iterator<Item = String> {
    OUTPUTS.into_iter().flat_map(|o| INPUTS.into_iter().map(move |i| format!("d_{o}/d_{i}")))
}

/// Differentiate one row with its muscle.
///
/// # Errors
/// The row's line when a partial is not finite (see `Muscle::evaluate_with_jacobian`).
pub(super) fn partials(
    state: &State,
    muscle: &Muscle,
    variant: ModelVariant,
) -> Result<Partials, CliError> {
    let (_, j) = muscle
        .evaluate_with_jacobian(variant, &state.input)
        .map_err(|e| CliError::Csv { line: state.line as usize, message: e.to_string() })?;
    let rows = [j.d_dot_l_ce, j.d_f_mtc, j.d_f_see, j.d_f_ce];
    let values = core::array::from_fn(|k| rows[k / 4][k % 4]);
    Ok(Partials { values, kinks: j.kinks })
}
