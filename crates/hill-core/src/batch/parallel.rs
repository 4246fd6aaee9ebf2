//! The parallel driver (feature `parallel`): the batch is halved recursively with
//! `rayon::join` down to chunks of at least `MIN_CHUNK` states, each run by the serial
//! kernel on a pooled thread; results are identical to the serial call.

use crate::contraction::ModelVariant;
use crate::params::Muscle;

use super::serial::{check_table, evaluate_with};
use super::{BatchError, Inputs, Outputs};

/// Smallest number of states one thread takes: below it, splitting costs more than it saves.
const MIN_CHUNK: usize = 4096;

/// Evaluate one muscle over many states on `threads` threads (rayon), same results as [`evaluate`](super::evaluate).
///
/// # Errors
/// As [`evaluate`](super::evaluate); the reported index is the lowest failing one.
pub fn evaluate_parallel(
    m: &Muscle,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: Outputs<'_>,
    threads: usize,
) -> Result<(), BatchError> {
    let n = inputs.checked_len()?;
    out.check_len(n)?;
    let chunk = n.div_ceil(threads.max(1) * 4).max(MIN_CHUNK);
    if threads <= 1 || n <= chunk {
        // Too small to split: no hand-off to the pool.
        let mut out = out;
        return evaluate_with(|_| m, variant, inputs, &mut out, 0);
    }
    crate::parallel::install(threads, || par_chunks(&|_| m, variant, inputs, out, 0, chunk))
}

/// [`evaluate_each`](super::evaluate_each) on `threads` threads (rayon), same results.
///
/// # Errors
/// As [`evaluate_each`](super::evaluate_each); the reported index is the lowest failing one.
pub fn evaluate_each_parallel(
    table: &[Muscle],
    which: &[u32],
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: Outputs<'_>,
    threads: usize,
) -> Result<(), BatchError> {
    let n = check_table(table, which, inputs)?;
    out.check_len(n)?;
    let chunk = n.div_ceil(threads.max(1) * 4).max(MIN_CHUNK);
    let muscle = |i: usize| &table[which[i] as usize];
    if threads <= 1 || n <= chunk {
        let mut out = out;
        return evaluate_with(muscle, variant, inputs, &mut out, 0);
    }
    crate::parallel::install(threads, || par_chunks(&muscle, variant, inputs, out, 0, chunk))
}

fn par_chunks<'m>(
    muscle: &(dyn Fn(usize) -> &'m Muscle + Sync),
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    mut out: Outputs<'_>,
    offset: usize,
    chunk: usize,
) -> Result<(), BatchError> {
    let n = inputs.l_ce.len();
    if n <= chunk {
        return evaluate_with(muscle, variant, inputs, &mut out, offset);
    }
    let mid = n / 2;
    let (lo_out, hi_out) = out.split_at(mid);
    let (lo_in, hi_in) = inputs.split_at(mid);
    let (lo, hi) = rayon::join(
        || par_chunks(muscle, variant, &lo_in, lo_out, offset, chunk),
        || par_chunks(muscle, variant, &hi_in, hi_out, offset + mid, chunk),
    );
    lo.and(hi)
}
