//! The serial kernel: one [`Muscle::evaluate`] per state, in order, writing each result
//! into the output columns (the contraction dynamics of Eq. 16–19 per state, no
//! allocation). Output `i` is bit for bit the scalar call on input `i`.

use crate::contraction::ModelVariant;
use crate::error::HillError;
use crate::params::Muscle;

use super::{BatchError, Inputs, Outputs};

/// Evaluate one muscle over many states; output `i` equals [`Muscle::evaluate`] of input `i`.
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
    evaluate_with(|_| m, variant, inputs, out, 0)
}

/// Evaluate many muscles: state `i` uses `table[which[i]]`.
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
    check_table(table, which, inputs)?;
    evaluate_with(|i| &table[which[i] as usize], variant, inputs, out, 0)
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

/// Evaluate `muscle(offset + i)` at input `i` into output `i`: the kernel every driver runs.
pub(super) fn evaluate_with<'m>(
    muscle: impl Fn(usize) -> &'m Muscle,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Outputs<'_>,
    offset: usize,
) -> Result<(), BatchError> {
    let n = inputs.checked_len()?;
    out.check_len(n)?;
    for i in 0..n {
        let o = muscle(offset + i)
            .evaluate(variant, &inputs.get(i))
            .map_err(|error| BatchError::State { index: offset + i, error })?;
        out.set(i, &o);
    }
    Ok(())
}
