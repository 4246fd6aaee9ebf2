//! The single-threaded entry points: one muscle ([`evaluate`], [`evaluate_selected`]) or a
//! table of muscles with an index per state ([`evaluate_each`], [`evaluate_selected_each`]),
//! all running the SIMD kernel (`simd`, through `dispatch`) on the CPU's best instruction set,
//! and `_at` variants that force a [`Level`] for tests and benches.

use crate::contraction::ModelVariant;
use crate::error::HillError;
use crate::params::Muscle;

use super::dispatch::{self, Level, Source};
use super::{BatchError, Inputs, Outputs, Selected};

/// Evaluate one muscle over many states; output `i` is [`Muscle::evaluate`] of input `i`
/// (bit for bit at [`Level::Scalar`], to ≤ 1e-12 relative on the lane levels, which fuse
/// multiply-adds and evaluate `e^x` in vector registers).
///
/// Runs the SIMD kernel on the best instruction set of the CPU ([`Level::detect`]).
///
/// # Errors
/// [`BatchError::LengthMismatch`], or [`BatchError::State`] for the lowest failing index
/// (outputs before it are written, the rest are unspecified).
pub fn evaluate(
    m: &Muscle,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Outputs<'_>,
) -> Result<(), BatchError> {
    evaluate_selected(m, variant, inputs, &mut Selected::from(out.reborrow()))
}

/// [`evaluate`] writing only the columns present in `out` (e.g. `l̇_CE` and `F_MTC`).
///
/// # Errors
/// As [`evaluate`]; errors do not depend on which columns are selected.
///
/// # Examples
/// ```
/// use hill_core::batch::{self, Inputs, Selected};
/// use hill_core::{ModelVariant, MuscleParams};
/// let m = MuscleParams::flexor_2014().validate().expect("valid preset");
/// let (l_ce, l_mtc, dot_l_mtc, q) = ([0.09; 5], [0.27; 5], [0.1; 5], [0.5; 5]);
/// let (mut dot_l_ce, mut f_mtc) = ([0.0; 5], [0.0; 5]);
/// let inputs = Inputs { l_ce: &l_ce, l_mtc: &l_mtc, dot_l_mtc: &dot_l_mtc, q: &q };
/// let mut out = Selected { dot_l_ce: Some(&mut dot_l_ce), f_mtc: Some(&mut f_mtc), ..Default::default() };
/// batch::evaluate_selected(&m, ModelVariant::Haeufle2014, &inputs, &mut out)?;
/// assert!(f_mtc.iter().all(|&f| f > 0.0));
/// # Ok::<(), hill_core::batch::BatchError>(())
/// ```
pub fn evaluate_selected(
    m: &Muscle,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
) -> Result<(), BatchError> {
    evaluate_selected_at(Level::detect(), m, variant, inputs, out)
}

/// [`evaluate_selected`] on a forced instruction set (for tests and benches; an unavailable
/// level runs the best available one below it).
///
/// # Errors
/// As [`evaluate`].
#[doc(hidden)]
pub fn evaluate_selected_at(
    level: Level,
    m: &Muscle,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
) -> Result<(), BatchError> {
    let n = inputs.checked_len()?;
    out.check_len(n)?;
    dispatch::run(level, Source::One(m), variant, inputs, out, 0)
}

/// Evaluate many muscles: state `i` uses `table[which[i]]`.
///
/// The states are grouped per muscle in blocks of 4096 (a radix sort of their indices on
/// the stack, no allocation; each chunk loads its states' inputs and writes their outputs
/// in place), so that a muscle's states run with its constants broadcast; the states of
/// muscles with fewer states than one chunk in a block run with their constants gathered
/// per lane. The results are the same either way, lane for lane.
///
/// # Errors
/// As [`evaluate`]; an out-of-range `which[i]` is a [`BatchError::State`] naming `muscle index`.
pub fn evaluate_each(
    table: &[Muscle],
    which: &[u32],
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Outputs<'_>,
) -> Result<(), BatchError> {
    evaluate_selected_each(table, which, variant, inputs, &mut Selected::from(out.reborrow()))
}

/// [`evaluate_each`] writing only the columns present in `out`.
///
/// # Errors
/// As [`evaluate_each`].
pub fn evaluate_selected_each(
    table: &[Muscle],
    which: &[u32],
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
) -> Result<(), BatchError> {
    evaluate_selected_each_at(Level::detect(), table, which, variant, inputs, out)
}

/// [`evaluate_selected_each`] on a forced instruction set (for tests and benches).
///
/// # Errors
/// As [`evaluate_each`].
#[doc(hidden)]
pub fn evaluate_selected_each_at(
    level: Level,
    table: &[Muscle],
    which: &[u32],
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
) -> Result<(), BatchError> {
    let n = check_table(table, which, inputs)?;
    out.check_len(n)?;
    dispatch::run(level, Source::Table(table, which), variant, inputs, out, 0)
}

/// Check that `which` has one valid table index per input state; return the batch length.
pub(super) fn check_table(
    table: &[Muscle],
    which: &[u32],
    inputs: &Inputs<'_>,
) -> Result<usize, BatchError> {
    let n = inputs.checked_len()?;
    if which.len() != n {
        return Err(BatchError::LengthMismatch { name: "muscle", len: which.len(), expected: n });
    }
    match which.iter().position(|&w| w as usize >= table.len()) {
        Some(index) => {
            let allowed = crate::Allowed::Below(table.len() as f64);
            let error = HillError::InvalidInput {
                name: "muscle index",
                value: which[index] as f64,
                allowed,
            };
            Err(BatchError::State { index, error })
        }
        None => Ok(n),
    }
}
