//! [`crate::batch::evaluate_each`] with the states grouped per muscle, without allocation.
//!
//! Gathering twenty constants per lane costs more than the model itself (a chunk of 8
//! lanes from 8 muscles needs 160 scalar loads and inserts). So a batch of many muscles
//! runs in blocks of [`BLOCK`] states: each block's state indices are sorted by muscle (a
//! stable radix sort, one pass per byte of the muscle index, in two index arrays on the
//! stack), and every muscle's states run in whole chunks with its constants broadcast; what
//! is left of each muscle (fewer states than a chunk) is moved to the front of the index
//! array and runs in chunks gathered per lane, the last few through the scalar path. A
//! block of one muscle runs in order, unsorted, and so does a batch too small to sort.
//!
//! The results are those of the in-order loop lane for lane (no lane's arithmetic depends
//! on its neighbours). On an error the sorted order would name some bad state, not
//! necessarily the first: the batch is then re-run in order through the scalar path,
//! which names the first one.

use crate::constants::Consts;
use crate::contraction::ModelVariant;
use crate::numeric::lanes::Lanes;
use crate::params::Muscle;

use super::dispatch::{Source, chunk_or_scalar, in_order, scalar, with_known_exponents};
use super::simd::At;
use super::{BatchError, Inputs, Selected};

/// States per block: two `u16` index arrays of this length live on the stack (16 KiB).
const BLOCK: usize = 4096;

/// Evaluate `inputs`, state `j` on `table[which[offset + j]]` (indices checked), grouped.
#[cfg_attr(not(debug_assertions), inline(always))]
pub(super) fn run<L: Lanes>(
    t: L::Token,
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
        return in_order::<L>(t, Source::One(one), variant, inputs, out, offset);
    }
    if n < 4 * L::LANES {
        return in_order::<L>(t, src, variant, inputs, out, offset);
    }
    let (mut order, mut spare) = ([0u16; BLOCK], [0u16; BLOCK]);
    for lo in (0..n).step_by(BLOCK) {
        let len = BLOCK.min(n - lo);
        let block_which = &which[offset + lo..offset + lo + len];
        if block_which.iter().all(|&w| w == block_which[0]) {
            // One muscle: the block in order, its constants broadcast.
            let one = Source::One(&table[block_which[0] as usize]);
            let rows = &inputs.rows(lo, len);
            in_order::<L>(t, one, variant, rows, &mut out.rows(lo, len), offset + lo)?;
            continue;
        }
        sort(block_which, table.len(), &mut order[..len], &mut spare[..len]);
        let block = Block::<L> { t, table, which, variant, inputs, offset, lo };
        if block.run(&mut order[..len], out).is_err() {
            // Name the first bad state of the batch (states before it are written).
            return scalar(src, variant, inputs, out, offset, 0, n);
        }
    }
    Ok(())
}

/// One sorted block: states `lo + k` of the batch part, `k < BLOCK`.
struct Block<'a, L: Lanes> {
    t: L::Token,
    table: &'a [Muscle],
    which: &'a [u32],
    variant: ModelVariant,
    inputs: &'a Inputs<'a>,
    offset: usize,
    lo: usize,
}

impl<L: Lanes> Block<'_, L> {
    /// The muscle of block state `k`.
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn muscle(&self, k: u16) -> u32 {
        self.which[self.offset + self.lo + k as usize]
    }

    /// Evaluate the block's states in sorted `order` (which it reuses for the leftovers).
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn run(&self, order: &mut [u16], out: &mut Selected<'_>) -> Result<(), BatchError> {
        let src = Source::Table(self.table, self.which);
        let (variant, inputs, offset) = (self.variant, self.inputs, self.offset);
        // Whole chunks of each muscle, its constants broadcast; leftovers to the front.
        let (mut read, mut left) = (0, 0);
        while read < order.len() {
            let g = self.muscle(order[read]);
            let end = read + order[read..].iter().take_while(|&&k| self.muscle(k) == g).count();
            let whole = end - (end - read) % L::LANES;
            if whole > read {
                let mut c = Consts::<L>::gather(self.t, |_| self.table[g as usize].consts());
                with_known_exponents!(c, {
                    for k in (read..whole).step_by(L::LANES) {
                        let place = At(self.lo, &order[k..k + L::LANES]);
                        chunk_or_scalar(self.t, &c, src, variant, inputs, out, offset, place)?;
                    }
                });
            }
            order.copy_within(whole..end, left);
            left += end - whole;
            read = end;
        }
        // The leftovers of all muscles, gathered per lane; the last few one by one.
        let mut chunks = order[..left].chunks_exact(L::LANES);
        for idx in &mut chunks {
            let c =
                Consts::<L>::gather(self.t, |k| self.table[self.muscle(idx[k]) as usize].consts());
            chunk_or_scalar(self.t, &c, src, variant, inputs, out, offset, At(self.lo, idx))?;
        }
        for &k in chunks.remainder() {
            let j = self.lo + k as usize;
            scalar(src, variant, inputs, out, offset, j, j + 1)?;
        }
        Ok(())
    }
}

/// Sort the block indices `0..which.len()` by muscle `which[k]` (stable): a least-significant
/// digit radix sort, one pass per byte of the largest muscle index.
fn sort(which: &[u32], muscles: usize, order: &mut [u16], spare: &mut [u16]) {
    for (k, o) in order.iter_mut().enumerate() {
        *o = k as u16;
    }
    let passes = (usize::BITS - (muscles.max(2) - 1).leading_zeros()).div_ceil(8);
    let (mut src, mut dst) = (order, spare);
    for pass in 0..passes {
        let digit = |k: u16| ((which[k as usize] >> (8 * pass)) & 0xff) as usize;
        let mut start = [0u32; 257];
        for &k in src.iter() {
            start[digit(k) + 1] += 1;
        }
        for d in 0..256 {
            start[d + 1] += start[d];
        }
        for &k in src.iter() {
            let d = digit(k);
            dst[start[d] as usize] = k;
            start[d] += 1;
        }
        core::mem::swap(&mut src, &mut dst);
    }
    if passes % 2 == 1 {
        // The sorted indices are in `spare`: copy them back.
        dst.copy_from_slice(src);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_radix_sort_is_a_stable_sort_by_muscle() {
        for muscles in [2usize, 7, 256, 257, 70_000] {
            let which: [u32; 600] = core::array::from_fn(|k| ((k * 7919 + 13) % muscles) as u32);
            let (mut order, mut spare) = ([0u16; 600], [0u16; 600]);
            sort(&which, muscles, &mut order, &mut spare);
            for w in order.windows(2) {
                let (a, b) = (which[w[0] as usize], which[w[1] as usize]);
                assert!(a < b || (a == b && w[0] < w[1]), "{muscles}: {w:?}");
            }
            let mut seen = order;
            seen.sort_unstable();
            assert!(seen.iter().enumerate().all(|(k, &o)| o as usize == k), "a permutation");
        }
    }
}
