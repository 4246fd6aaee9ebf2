//! [`crate::batch::evaluate_each`] with the states grouped per muscle (feature `alloc`).
//!
//! Gathering twenty parameters per lane costs more than the model itself (a chunk of 8
//! lanes from 8 muscles needs 160 scalar loads and inserts). So a batch of many muscles
//! runs in blocks of [`BLOCK`] states: each block is counting-sorted by muscle into scratch
//! columns and run in order there, and its outputs are copied back in the caller's order.
//! A muscle with at least `L` states in the block gets whole chunks (its group padded to a
//! multiple of `L` with copies of its first state, whose results are dropped), so that
//! every chunk of it broadcasts its parameters; the muscles with fewer states share chunks
//! at the end, gathered per lane. A simulator's step with one state per muscle therefore
//! runs gathered, as in order.
//!
//! The results are those of the in-order loop lane for lane (no lane's arithmetic depends
//! on its neighbours). On an error the sorted order would name some bad state, not
//! necessarily the first: the batch is then re-run in order through the scalar path,
//! which names the first one.

use alloc::vec;
use alloc::vec::Vec;
use core::ops::Range;

use crate::contraction::ModelVariant;
use crate::params::Muscle;

use super::dispatch::{Source, in_order, scalar};
use super::{BatchError, Columns, Inputs, Selected};

/// States per block: the block's scratch (4 inputs, 2 outputs: 384 KiB) stays in L2.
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
    let mut s = Scratch::new::<L>(table.len(), BLOCK.min(n));
    for lo in (0..n).step_by(BLOCK) {
        let len = BLOCK.min(n - lo);
        let block =
            [inputs.l_ce, inputs.l_mtc, inputs.dot_l_mtc, inputs.q].map(|c| &c[lo..lo + len]);
        let sorted_len = s.sort::<L>(&which[offset + lo..offset + lo + len], block);
        let Scratch { groups, which: sorted_which, inputs: x, outputs, .. } = &mut s;
        // Whole-chunk groups with their muscle broadcast, then the small groups gathered.
        let mut ok = true;
        for &(g, a, b) in groups.iter() {
            let one = Source::One(&table[g as usize]);
            ok &= part::<L>(one, variant, x, out, outputs, a as usize..b as usize).is_ok();
        }
        let mixed = groups.last().map_or(0, |g| g.2 as usize)..sorted_len;
        let rest = Source::Table(table, &sorted_which[mixed.clone()]);
        ok &= part::<L>(rest, variant, x, out, outputs, mixed).is_ok();
        if !ok {
            // Name the first bad state of the batch (states before it are written).
            return scalar(src, variant, inputs, out, offset, 0, n);
        }
        unsort(out, &s.outputs, &s.slot[..len], lo);
    }
    Ok(())
}

/// Run the sorted states `r` of a block from the scratch inputs `x` into the scratch
/// outputs (the columns `out` has).
#[cfg_attr(not(debug_assertions), inline(always))]
fn part<const L: usize>(
    src: Source<'_>,
    variant: ModelVariant,
    x: &[Vec<f64>; 4],
    out: &Selected<'_>,
    outputs: &mut Columns,
    r: Range<usize>,
) -> Result<(), BatchError> {
    let [l_ce, l_mtc, dot_l_mtc, q] = x.each_ref().map(|c| &c[r.clone()]);
    let sorted = Inputs { l_ce, l_mtc, dot_l_mtc, q };
    in_order::<L>(src, variant, &sorted, &mut like(out, outputs, r), 0)
}

/// One block's reordering and its scratch columns.
struct Scratch {
    /// States per muscle in the block.
    count: Vec<u32>,
    /// Where muscle `g`'s states begin in sorted order (during the sort: the next free slot).
    start: Vec<u32>,
    /// The whole-chunk groups: muscle, sorted range `begin..end` (padding included).
    groups: Vec<(u32, u32, u32)>,
    /// `slot[j]`: the sorted position of block state `j`.
    slot: Vec<u32>,
    /// The muscle at each sorted position.
    which: Vec<u32>,
    /// `l_CE`, `l_MTC`, `l̇_MTC`, `q` in sorted order.
    inputs: [Vec<f64>; 4],
    /// The outputs in sorted order.
    outputs: Columns,
}

impl Scratch {
    /// Room for a block of `block` states and the padding of `muscles` groups.
    fn new<const L: usize>(muscles: usize, block: usize) -> Self {
        let room = block + (L - 1) * muscles.min(block / L);
        Scratch {
            count: vec![0; muscles],
            start: vec![0; muscles],
            groups: Vec::with_capacity(muscles.min(block / L)),
            slot: vec![0; block],
            which: vec![0; room],
            inputs: core::array::from_fn(|_| vec![0.0; room]),
            outputs: Columns::new(room),
        }
    }

    /// Sort one block's states by muscle (stable) into the scratch inputs, `which[j]` the
    /// muscle of block state `j`, `x` its input columns; return the sorted length (the
    /// states and the padding).
    fn sort<const L: usize>(&mut self, which: &[u32], x: [&[f64]; 4]) -> usize {
        self.count.fill(0);
        for &w in which {
            self.count[w as usize] += 1;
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
        let [l_ce, l_mtc, dot_l_mtc, q] = &mut self.inputs;
        for (j, &w) in which.iter().enumerate() {
            let k = self.start[w as usize];
            self.start[w as usize] = k + 1;
            self.slot[j] = k;
            let k = k as usize;
            self.which[k] = w;
            (l_ce[k], l_mtc[k], dot_l_mtc[k], q[k]) = (x[0][j], x[1][j], x[2][j], x[3][j]);
        }
        // Padding: repeat each whole-chunk group's first state up to its chunk boundary.
        for &(g, begin, end) in &self.groups {
            let (first, pad) = (begin as usize, self.start[g as usize] as usize..end as usize);
            for column in &mut self.inputs {
                let v = column[first];
                column[pad.clone()].fill(v);
            }
        }
        end as usize
    }
}

/// The scratch columns (states `r`) that `out` has.
fn like<'c>(out: &Selected<'_>, c: &'c mut Columns, r: Range<usize>) -> Selected<'c> {
    let [dot_l_ce, f_mtc, f_see, f_pee, f_isom, f_ce, f_sde] = &mut c.real;
    let real = |has: bool, c: &'c mut Vec<f64>| has.then(|| &mut c[r.clone()]);
    Selected {
        dot_l_ce: real(out.dot_l_ce.is_some(), dot_l_ce),
        f_mtc: real(out.f_mtc.is_some(), f_mtc),
        f_see: real(out.f_see.is_some(), f_see),
        f_pee: real(out.f_pee.is_some(), f_pee),
        f_isom: real(out.f_isom.is_some(), f_isom),
        f_ce: real(out.f_ce.is_some(), f_ce),
        f_sde: real(out.f_sde.is_some(), f_sde),
        branch: out.branch.is_some().then(|| &mut c.branch[r.clone()]),
        flags: out.flags.is_some().then(|| &mut c.flags[r.clone()]),
    }
}

/// Copy the sorted outputs back: `out[lo + j] = sorted[slot[j]]` for every present column.
fn unsort(out: &mut Selected<'_>, sorted: &Columns, slot: &[u32], lo: usize) {
    fn copy<T: Copy>(out: Option<&mut [T]>, sorted: &[T], slot: &[u32], lo: usize) {
        if let Some(o) = out {
            for (o, &k) in o[lo..lo + slot.len()].iter_mut().zip(slot) {
                *o = sorted[k as usize];
            }
        }
    }
    let [dot_l_ce, f_mtc, f_see, f_pee, f_isom, f_ce, f_sde] = &sorted.real;
    copy(out.dot_l_ce.as_deref_mut(), dot_l_ce, slot, lo);
    copy(out.f_mtc.as_deref_mut(), f_mtc, slot, lo);
    copy(out.f_see.as_deref_mut(), f_see, slot, lo);
    copy(out.f_pee.as_deref_mut(), f_pee, slot, lo);
    copy(out.f_isom.as_deref_mut(), f_isom, slot, lo);
    copy(out.f_ce.as_deref_mut(), f_ce, slot, lo);
    copy(out.f_sde.as_deref_mut(), f_sde, slot, lo);
    copy(out.branch.as_deref_mut(), &sorted.branch, slot, lo);
    copy(out.flags.as_deref_mut(), &sorted.flags, slot, lo);
}
