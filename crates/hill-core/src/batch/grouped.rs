//! [`crate::batch::evaluate_each`] with the states grouped per muscle (feature `alloc`).
//!
//! Gathering twenty parameters per lane costs more than the model itself (a chunk of 8
//! lanes from 8 muscles needs 160 scalar loads and inserts). So a batch of many muscles
//! runs in blocks of [`BLOCK`] states: each block's state indices are counting-sorted by
//! muscle, and every chunk of `L` sorted indices loads its states' inputs from the
//! caller's columns, runs, and writes its outputs straight back to those states. A muscle
//! with at least `L` states in the block gets whole chunks (its index list padded to a
//! multiple of `L` with its first state, evaluated again to the same result), so that
//! every chunk of it broadcasts its parameters; the muscles with fewer states share chunks
//! at the end, gathered per lane. A block of one muscle runs in order, unsorted, and so
//! does a simulator's step with a state or two per muscle (gathered, as in order).
//!
//! The results are those of the in-order loop lane for lane (no lane's arithmetic depends
//! on its neighbours). On an error the sorted order would name some bad state, not
//! necessarily the first: the batch is then re-run in order through the scalar path,
//! which names the first one.

use alloc::vec;
use alloc::vec::Vec;

use crate::contraction::ModelVariant;
use crate::params::Muscle;

use super::dispatch::{Source, chunk_at, in_order, scalar};
use super::simd::LaneMuscle;
use super::{BatchError, Inputs, Selected};

/// States per block: the block's inputs (4 × 64 KiB) and its sorted indices stay in L2
/// while its chunks load from them.
const BLOCK: usize = 8_192;

/// Evaluate `inputs`, state `j` on `table[which[offset + j]]` (indices checked), grouped.
#[cfg_attr(not(debug_assertions), inline(always))]
pub(super) fn run<const L: usize>(
    table: &[Muscle],
    which: &[u32],
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
    offset: usize,
) -> Result<(), BatchError> {
    let n = inputs.l_ce.len();
    let src = Source::Table(table, which);
    if let [one] = table {
        return in_order::<L>(Source::One(one), variant, inputs, out, offset);
    }
    if n < 4 * L {
        return in_order::<L>(src, variant, inputs, out, offset);
    }
    let mut s = Order::new::<L>(table.len(), BLOCK.min(n));
    for lo in (0..n).step_by(BLOCK) {
        let len = BLOCK.min(n - lo);
        if block::<L>(&mut s, table, which, variant, inputs, out, offset, lo, len).is_err() {
            // Name the first bad state of the batch (states before it are written).
            return scalar(src, variant, inputs, out, offset, 0, n);
        }
    }
    Ok(())
}

/// Evaluate the states `lo..lo + len` of a block, grouped by muscle.
#[cfg_attr(not(debug_assertions), inline(always))]
#[allow(clippy::too_many_arguments)] // run's arguments plus the block and its order
fn block<const L: usize>(
    s: &mut Order,
    table: &[Muscle],
    which: &[u32],
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
    offset: usize,
    lo: usize,
    len: usize,
) -> Result<(), BatchError> {
    let src = Source::Table(table, which);
    let block_which = &which[offset + lo..offset + lo + len];
    if let Some(g) = s.sort::<L>(block_which) {
        // One muscle: the block in order, its parameters broadcast.
        let one = Source::One(&table[g as usize]);
        let rows = &inputs.rows(lo, len);
        return in_order::<L>(one, variant, rows, &mut out.rows(lo, len), offset + lo);
    }
    // Whole-chunk groups with their muscle broadcast, then the small groups gathered.
    for &(g, a, b) in &s.groups {
        let m = LaneMuscle::<L>::gather(|_| &table[g as usize]);
        for idx in s.order[a as usize..b as usize].chunks_exact(L) {
            chunk_at(&m, src, variant, inputs, out, offset, lo, idx)?;
        }
    }
    let mixed = s.groups.last().map_or(0, |g| g.2 as usize)..s.len;
    let mut chunks = s.order[mixed].chunks_exact(L);
    for idx in &mut chunks {
        let m = LaneMuscle::<L>::gather(|k| src.muscle(offset + lo + idx[k] as usize));
        chunk_at(&m, src, variant, inputs, out, offset, lo, idx)?;
    }
    for &j in chunks.remainder() {
        let j = lo + j as usize;
        scalar(src, variant, inputs, out, offset, j, j + 1)?;
    }
    Ok(())
}

/// One block's order: its state indices sorted by muscle.
struct Order {
    /// States per muscle in the block.
    count: Vec<u32>,
    /// Where muscle `g`'s states begin in sorted order (during the sort: the next free slot).
    start: Vec<u32>,
    /// The whole-chunk groups: muscle, sorted range `begin..end` (padding included).
    groups: Vec<(u32, u32, u32)>,
    /// `order[k]`: the block state at sorted position `k`.
    order: Vec<u32>,
    /// The sorted length (the states and the padding).
    len: usize,
}

impl Order {
    /// Room for a block of `block` states and the padding of `muscles` groups.
    fn new<const L: usize>(muscles: usize, block: usize) -> Self {
        let room = block + (L - 1) * muscles.min(block / L);
        Order {
            count: vec![0; muscles],
            start: vec![0; muscles],
            groups: Vec::with_capacity(muscles.min(block / L)),
            order: vec![0; room],
            len: 0,
        }
    }

    /// Sort one block's states by muscle (stable), `which[j]` the muscle of block state `j`.
    /// Return the muscle if there is only one (then nothing is sorted).
    fn sort<const L: usize>(&mut self, which: &[u32]) -> Option<u32> {
        self.count.fill(0);
        for &w in which {
            self.count[w as usize] += 1;
        }
        if let Some(&w) = which.first()
            && self.count[w as usize] as usize == which.len()
        {
            return Some(w);
        }
        // Groups of at least L states first, each padded to whole chunks; then the rest.
        let mut end = 0;
        self.groups.clear();
        for (g, (s, &c)) in self.start.iter_mut().zip(&self.count).enumerate() {
            if c as usize >= L {
                *s = end;
                let len = (c as usize).next_multiple_of(L) as u32;
                self.groups.push((g as u32, end, end + len));
                end += len;
            }
        }
        for (s, &c) in self.start.iter_mut().zip(&self.count).filter(|(_, c)| (**c as usize) < L) {
            *s = end;
            end += c;
        }
        for (j, &w) in which.iter().enumerate() {
            let k = self.start[w as usize];
            self.start[w as usize] = k + 1;
            self.order[k as usize] = j as u32;
        }
        // Padding: repeat each whole-chunk group's first state up to its chunk boundary.
        for &(g, begin, end) in &self.groups {
            let first = self.order[begin as usize];
            self.order[self.start[g as usize] as usize..end as usize].fill(first);
        }
        self.len = end as usize;
        None
    }
}
