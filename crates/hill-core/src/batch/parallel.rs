//! The parallel driver (feature `parallel`): the batch is halved recursively with
//! `rayon::join` (on multiples of 8 states, so every part runs whole chunks of lanes) down
//! to parts of at least `MIN_CHUNK` states, each run by the SIMD kernel on a pooled thread;
//! results are identical to the single-threaded call.

use crate::contraction::ModelVariant;
use crate::params::Muscle;

use super::dispatch::{self, Level, Source};
use super::serial::check_table;
use super::{BatchError, Inputs, Outputs, Selected};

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
    evaluate_selected_parallel(m, variant, inputs, Selected::from(out), threads)
}

/// [`evaluate_selected`](super::evaluate_selected) on `threads` threads (rayon), same results.
///
/// # Errors
/// As [`evaluate`](super::evaluate); the reported index is the lowest failing one.
pub fn evaluate_selected_parallel(
    m: &Muscle,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: Selected<'_>,
    threads: usize,
) -> Result<(), BatchError> {
    let n = inputs.checked_len()?;
    out.check_len(n)?;
    par(Level::detect(), Source::One(m), variant, inputs, out, threads)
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
    let out = Selected::from(out);
    evaluate_selected_each_parallel(table, which, variant, inputs, out, threads)
}

/// [`evaluate_selected_each`](super::evaluate_selected_each) on `threads` threads (rayon), same results.
///
/// # Errors
/// As [`evaluate_each`](super::evaluate_each); the reported index is the lowest failing one.
pub fn evaluate_selected_each_parallel(
    table: &[Muscle],
    which: &[u32],
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: Selected<'_>,
    threads: usize,
) -> Result<(), BatchError> {
    let n = check_table(table, which, inputs)?;
    out.check_len(n)?;
    par(Level::detect(), Source::Table(table, which), variant, inputs, out, threads)
}

/// Split the batch over `threads` threads in chunks of at least [`MIN_CHUNK`] states.
fn par(
    level: Level,
    src: Source<'_>,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    mut out: Selected<'_>,
    threads: usize,
) -> Result<(), BatchError> {
    let n = inputs.l_ce.len();
    let chunk = n.div_ceil(threads.max(1) * 4).max(MIN_CHUNK);
    if threads <= 1 || n <= chunk {
        // Too small to split: no hand-off to the pool.
        return dispatch::run(level, src, variant, inputs, &mut out, 0);
    }
    crate::parallel::install(threads, || par_chunks(level, src, variant, inputs, out, 0, chunk))
}

fn par_chunks(
    level: Level,
    src: Source<'_>,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    mut out: Selected<'_>,
    offset: usize,
    chunk: usize,
) -> Result<(), BatchError> {
    let n = inputs.l_ce.len();
    if n <= chunk {
        return dispatch::run(level, src, variant, inputs, &mut out, offset);
    }
    // Split on a multiple of 8 so that every part runs full chunks of lanes.
    let mid = (n / 2) & !7;
    let (lo_out, hi_out) = out.split_at(mid);
    let (lo_in, hi_in) = inputs.split_at(mid);
    let (lo, hi) = rayon::join(
        || par_chunks(level, src, variant, &lo_in, lo_out, offset, chunk),
        || par_chunks(level, src, variant, &hi_in, hi_out, offset + mid, chunk),
    );
    lo.and(hi)
}
