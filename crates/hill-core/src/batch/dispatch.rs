//! Runtime choice of the instruction set for the batch kernel and the chunk loop around it.
//!
//! The states of a batch run in structure-of-arrays chunks of `L` lanes through
//! [`simd::evaluate`] (4 lanes with AVX2, 8 with AVX-512, 4 portable lanes with the
//! target's compile-time features otherwise), the remainder through the scalar
//! [`Muscle::evaluate`]. A chunk the kernel declines (an invalid input or an error state) is
//! re-run through the scalar path, so that the error names the first bad state and its value.
//! On x86-64 `pulp` detects the CPU once and runs the kernel inside a function compiled for
//! that instruction set; the crate itself has no `unsafe`.

use core::sync::atomic::{AtomicU8, Ordering};

use crate::contraction::ModelVariant;
use crate::numeric::lanes::F;
#[cfg(feature = "alloc")]
use crate::numeric::lanes::each_lane;
use crate::params::Muscle;

use super::simd::{self, LaneInput, LaneMuscle, LaneOutput};
use super::{BatchError, Inputs, Selected};

/// An instruction set the batch kernel runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Level {
    /// The reference loop: [`Muscle::evaluate`] per state, bit for bit.
    Scalar,
    /// Branch-free lanes with the target's compile-time features (SSE2 on x86-64).
    Portable,
    /// AVX2 (x86-64-v3), 4 lanes (detected at run time).
    Avx2,
    /// AVX-512F/DQ/VL, 8 lanes (x86-64, detected at run time).
    Avx512,
}

impl Level {
    /// Every level, slowest first.
    pub const ALL: [Level; 4] = [Level::Scalar, Level::Portable, Level::Avx2, Level::Avx512];

    /// Return the lower-case name (`scalar`, `portable`, `avx2`, `avx512`).
    pub const fn name(self) -> &'static str {
        match self {
            Level::Scalar => "scalar",
            Level::Portable => "portable",
            Level::Avx2 => "avx2",
            Level::Avx512 => "avx512",
        }
    }

    /// Return whether this CPU can run the level.
    pub fn is_available(self) -> bool {
        match self {
            Level::Scalar | Level::Portable => true,
            #[cfg(target_arch = "x86_64")]
            Level::Avx2 => pulp::x86::V3::try_new().is_some(),
            #[cfg(target_arch = "x86_64")]
            Level::Avx512 => pulp::x86::V4::try_new().is_some(),
            #[cfg(not(target_arch = "x86_64"))]
            Level::Avx2 | Level::Avx512 => false,
        }
    }

    /// Return the best level this CPU runs (detected once, then cached).
    pub fn detect() -> Level {
        static BEST: AtomicU8 = AtomicU8::new(u8::MAX);
        match BEST.load(Ordering::Relaxed) {
            i if (i as usize) < Self::ALL.len() => Self::ALL[i as usize],
            _ => {
                let best = [Level::Avx512, Level::Avx2]
                    .into_iter()
                    .find(|l| l.is_available())
                    .unwrap_or(Level::Portable);
                let index = Self::ALL.iter().position(|&l| l == best).unwrap_or(1);
                BEST.store(index as u8, Ordering::Relaxed);
                best
            }
        }
    }
}

/// Where the muscle of state `i` comes from.
#[derive(Debug, Clone, Copy)]
pub(super) enum Source<'a> {
    /// One muscle for every state.
    One(&'a Muscle),
    /// State `i` uses `table[which[i]]` (indices checked beforehand).
    Table(&'a [Muscle], &'a [u32]),
}

impl Source<'_> {
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(super) fn muscle(&self, i: usize) -> &Muscle {
        match *self {
            Source::One(m) => m,
            Source::Table(table, which) => &table[which[i] as usize],
        }
    }
}

/// Evaluate `inputs` (state `j` is batch state `offset + j`) at `level` into `out`.
///
/// An unavailable level runs the best available one below it. Lengths must have been checked.
pub(crate) fn run(
    level: Level,
    src: Source<'_>,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
    offset: usize,
) -> Result<(), BatchError> {
    let n = inputs.l_ce.len();
    match level {
        Level::Scalar => scalar(src, variant, inputs, out, offset, 0, n),
        #[cfg(target_arch = "x86_64")]
        Level::Avx512 | Level::Avx2 => {
            if let (Level::Avx512, Some(simd)) = (level, pulp::x86::V4::try_new()) {
                let op = Kernel::<8> { src, variant, inputs, out, offset };
                return pulp::Simd::vectorize(simd, op);
            }
            match pulp::x86::V3::try_new() {
                Some(simd) => {
                    let op = Kernel::<4> { src, variant, inputs, out, offset };
                    pulp::Simd::vectorize(simd, op)
                }
                None => lanes::<4>(src, variant, inputs, out, offset),
            }
        }
        _ => lanes::<4>(src, variant, inputs, out, offset),
    }
}

/// The chunk loop as a `pulp` operation (compiled inside the instruction set's function).
#[cfg(target_arch = "x86_64")]
struct Kernel<'s, 'i, 'o, 'p, const L: usize> {
    src: Source<'s>,
    variant: ModelVariant,
    inputs: &'i Inputs<'i>,
    out: &'o mut Selected<'p>,
    offset: usize,
}

#[cfg(target_arch = "x86_64")]
impl<const L: usize> pulp::WithSimd for Kernel<'_, '_, '_, '_, L> {
    type Output = Result<(), BatchError>;

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn with_simd<S: pulp::Simd>(self, _: S) -> Self::Output {
        lanes::<L>(self.src, self.variant, self.inputs, self.out, self.offset)
    }
}

/// Run the states through the kernel: one muscle, or a table of muscles (grouped per
/// muscle with `alloc`, [`super::grouped`]; in order otherwise).
#[cfg_attr(not(debug_assertions), inline(always))]
fn lanes<const L: usize>(
    src: Source<'_>,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
    offset: usize,
) -> Result<(), BatchError> {
    #[cfg(feature = "alloc")]
    if let Source::Table(table, which) = src {
        return super::grouped::run::<L>(table, which, variant, inputs, out, offset);
    }
    in_order::<L>(src, variant, inputs, out, offset)
}

/// Run full chunks of `L` states in order through the kernel, the rest through the scalar
/// path: one muscle's parameters broadcast, a table's gathered per lane.
#[cfg_attr(not(debug_assertions), inline(always))]
pub(super) fn in_order<const L: usize>(
    src: Source<'_>,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
    offset: usize,
) -> Result<(), BatchError> {
    let n = inputs.l_ce.len();
    let full = n - n % L;
    match src {
        Source::One(m) => {
            let m = LaneMuscle::<L>::gather(|_| m);
            for i in (0..full).step_by(L) {
                chunk(&m, src, variant, inputs, out, offset, i)?;
            }
        }
        Source::Table(..) => {
            for i in (0..full).step_by(L) {
                let m = LaneMuscle::<L>::gather(|j| src.muscle(offset + i + j));
                chunk(&m, src, variant, inputs, out, offset, i)?;
            }
        }
    }
    scalar(src, variant, inputs, out, offset, full, n)
}

/// Evaluate states `i..i + L` with the muscle lanes `m`; a chunk the kernel declines runs
/// through the scalar path.
#[cfg_attr(not(debug_assertions), inline(always))]
fn chunk<const L: usize>(
    m: &LaneMuscle<L>,
    src: Source<'_>,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
    offset: usize,
    i: usize,
) -> Result<(), BatchError> {
    let x = LaneInput {
        l_ce: load(inputs.l_ce, i),
        l_mtc: load(inputs.l_mtc, i),
        dot_l_mtc: load(inputs.dot_l_mtc, i),
        q: load(inputs.q, i),
    };
    match simd::evaluate::<L>(m, variant, &x, out.flags.is_some()) {
        Some(o) => {
            store(out, i, &o);
            Ok(())
        }
        None => scalar(src, variant, inputs, out, offset, i, i + L),
    }
}

/// Evaluate the states `lo + idx[k]`, one per lane (`idx` has `L` entries; a repeated one
/// is evaluated twice, to the same result), with the muscle lanes `m`, and write their
/// outputs in place; a chunk the kernel declines runs through the scalar path.
#[cfg(feature = "alloc")]
#[cfg_attr(not(debug_assertions), inline(always))]
#[allow(clippy::too_many_arguments)] // the chunk's place: source, inputs, outputs, offset, states
pub(super) fn chunk_at<const L: usize>(
    m: &LaneMuscle<L>,
    src: Source<'_>,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
    offset: usize,
    lo: usize,
    idx: &[u32],
) -> Result<(), BatchError> {
    let x = LaneInput {
        l_ce: load_at(inputs.l_ce, lo, idx),
        l_mtc: load_at(inputs.l_mtc, lo, idx),
        dot_l_mtc: load_at(inputs.dot_l_mtc, lo, idx),
        q: load_at(inputs.q, lo, idx),
    };
    match simd::evaluate::<L>(m, variant, &x, out.flags.is_some()) {
        Some(o) => {
            store_at(out, lo, idx, &o);
            Ok(())
        }
        None => idx.iter().try_for_each(|&j| {
            let j = lo + j as usize;
            scalar(src, variant, inputs, out, offset, j, j + 1)
        }),
    }
}

#[cfg(feature = "alloc")]
#[cfg_attr(not(debug_assertions), inline(always))]
fn load_at<const L: usize>(column: &[f64], lo: usize, idx: &[u32]) -> F<L> {
    F(each_lane!(L, 0.0, |k| column[lo + idx[k] as usize]))
}

#[cfg(feature = "alloc")]
/// Write the present columns of the states `lo + idx[k]` from lane `k`.
#[cfg_attr(not(debug_assertions), inline(always))]
fn store_at<const L: usize>(out: &mut Selected<'_>, lo: usize, idx: &[u32], o: &LaneOutput<L>) {
    fn put<T: Copy, const L: usize>(c: Option<&mut [T]>, lo: usize, idx: &[u32], v: &[T; L]) {
        if let Some(c) = c {
            for (&j, &v) in idx.iter().zip(v) {
                c[lo + j as usize] = v;
            }
        }
    }
    put(out.dot_l_ce.as_deref_mut(), lo, idx, &o.dot_l_ce.0);
    put(out.f_mtc.as_deref_mut(), lo, idx, &o.f_mtc.0);
    put(out.f_see.as_deref_mut(), lo, idx, &o.f_see.0);
    put(out.f_pee.as_deref_mut(), lo, idx, &o.f_pee.0);
    put(out.f_isom.as_deref_mut(), lo, idx, &o.f_isom.0);
    put(out.f_ce.as_deref_mut(), lo, idx, &o.f_ce.0);
    put(out.f_sde.as_deref_mut(), lo, idx, &o.f_sde.0);
    put(out.branch.as_deref_mut(), lo, idx, &o.eccentric.bits(1));
    put(out.flags.as_deref_mut(), lo, idx, &o.flags);
}

#[cfg_attr(not(debug_assertions), inline(always))]
fn load<const L: usize>(column: &[f64], i: usize) -> F<L> {
    let mut lanes = [0.0; L];
    lanes.copy_from_slice(&column[i..i + L]);
    F(lanes)
}

/// Write the present columns of lanes `i..i + L`.
#[cfg_attr(not(debug_assertions), inline(always))]
fn store<const L: usize>(out: &mut Selected<'_>, i: usize, o: &LaneOutput<L>) {
    macro_rules! put {
        ($($f:ident),*) => {$(
            if let Some(c) = out.$f.as_deref_mut() { c[i..i + L].copy_from_slice(&o.$f.0); }
        )*};
    }
    put!(dot_l_ce, f_mtc, f_see, f_pee, f_isom, f_ce, f_sde);
    if let Some(c) = out.branch.as_deref_mut() {
        c[i..i + L].copy_from_slice(&o.eccentric.bits(1));
    }
    if let Some(c) = out.flags.as_deref_mut() {
        c[i..i + L].copy_from_slice(&o.flags);
    }
}

/// The reference path for states `lo..hi`: [`Muscle::evaluate`] per state.
pub(super) fn scalar(
    src: Source<'_>,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
    offset: usize,
    lo: usize,
    hi: usize,
) -> Result<(), BatchError> {
    for j in lo..hi {
        let o = src
            .muscle(offset + j)
            .evaluate(variant, &inputs.get(j))
            .map_err(|error| BatchError::State { index: offset + j, error })?;
        out.set(j, &o);
    }
    Ok(())
}
