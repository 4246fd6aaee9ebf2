//! Runtime choice of the instruction set for the batch kernel and the chunk loop around it.
//!
//! The states of a batch run in structure-of-arrays chunks of lanes through the model's
//! generic evaluation ([`simd::chunk`]: one AVX2 register of 4 lanes or one AVX-512 register
//! of 8 with fused multiply-adds, 4 portable lanes with the target's compile-time features
//! otherwise), the remainder through the scalar [`Muscle::evaluate`]. A chunk the kernel
//! declines (an invalid input or an error state) is re-run through the scalar path, so that
//! the error names the first bad state and its value. On x86-64 `pulp` detects the CPU once
//! and runs the kernel inside a function compiled for that instruction set; the crate itself
//! has no `unsafe`.

use core::sync::atomic::{AtomicU8, Ordering};

use crate::constants::Consts;
use crate::contraction::ModelVariant;
use crate::numeric::lanes::{F, Lanes};
use crate::params::Muscle;

use super::simd::{self, Place, Run};
use super::{BatchError, Inputs, Selected};

/// An instruction set the batch kernel runs on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Level {
    /// The reference loop: [`Muscle::evaluate`] per state.
    Scalar,
    /// Lanes with the target's compile-time features (SSE2 on x86-64), no FMA.
    Portable,
    /// AVX2 + FMA (x86-64-v3), 4 lanes in one register (detected at run time).
    Avx2,
    /// AVX-512F/DQ/VL, 8 lanes in one register (x86-64, detected at run time).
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

/// An operation on lanes, run at the instruction set [`dispatch`] picks: `run` with the
/// level's lane type and its token (inside a function compiled for that level), `scalar`
/// for [`Level::Scalar`].
pub(crate) trait LaneOp {
    /// What the operation returns.
    type Output;
    /// Run on lanes `L`.
    fn run<L: Lanes>(self, t: L::Token) -> Self::Output;
    /// Run without lanes.
    fn scalar(self) -> Self::Output;
}

/// Run `op` at `level` (an unavailable level runs the best available one below it).
pub(crate) fn dispatch<Op: LaneOp>(level: Level, op: Op) -> Op::Output {
    match level {
        Level::Scalar => op.scalar(),
        #[cfg(target_arch = "x86_64")]
        Level::Avx512 | Level::Avx2 => {
            use crate::numeric::native::V;
            use pulp::Simd;
            use pulp::x86::{V3, V4};
            if let (Level::Avx512, Some(t)) = (level, V4::try_new()) {
                return Simd::vectorize(t, Native::<V<V4>, Op> { t, op });
            }
            match V3::try_new() {
                Some(t) => Simd::vectorize(t, Native::<V<V3>, Op> { t, op }),
                None => op.run::<F<4>>(()),
            }
        }
        _ => op.run::<F<4>>(()),
    }
}

/// A [`LaneOp`] as a `pulp` operation (compiled inside the instruction set's function).
#[cfg(target_arch = "x86_64")]
struct Native<L: Lanes, Op> {
    t: L::Token,
    op: Op,
}

#[cfg(target_arch = "x86_64")]
impl<L: Lanes, Op: LaneOp> pulp::WithSimd for Native<L, Op> {
    type Output = Op::Output;

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn with_simd<S: pulp::Simd>(self, _: S) -> Self::Output {
        self.op.run::<L>(self.t)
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
    dispatch(level, Batch { src, variant, inputs, out, offset })
}

/// One batch call as a [`LaneOp`].
struct Batch<'s, 'i, 'o, 'p> {
    src: Source<'s>,
    variant: ModelVariant,
    inputs: &'i Inputs<'i>,
    out: &'o mut Selected<'p>,
    offset: usize,
}

impl LaneOp for Batch<'_, '_, '_, '_> {
    type Output = Result<(), BatchError>;

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn run<L: Lanes>(self, t: L::Token) -> Self::Output {
        lanes::<L>(t, self.src, self.variant, self.inputs, self.out, self.offset)
    }

    fn scalar(self) -> Self::Output {
        let n = self.inputs.l_ce.len();
        scalar(self.src, self.variant, self.inputs, self.out, self.offset, 0, n)
    }
}

/// Run the states through the kernel: one muscle in order, a table grouped per muscle
/// ([`super::grouped`]).
#[cfg_attr(not(debug_assertions), inline(always))]
fn lanes<L: Lanes>(
    t: L::Token,
    src: Source<'_>,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
    offset: usize,
) -> Result<(), BatchError> {
    match src {
        Source::Table(table, which) => {
            super::grouped::run::<L>(t, table, which, variant, inputs, out, offset)
        }
        Source::One(_) => in_order::<L>(t, src, variant, inputs, out, offset),
    }
}

/// Run `$body` with the lane constants `$c`; where every lane has the exponents of the 2014
/// sets, restate them first so that the compiler sees them as constants (`$body` is
/// compiled twice: with fixed powers, and choosing the power per call — same results).
macro_rules! with_known_exponents {
    ($c:ident, $body:block) => {
        if $c.has_2014_exponents() {
            $c.restate_2014_exponents();
            $body
        } else {
            $body
        }
    };
}
pub(super) use with_known_exponents;

/// Run full chunks of `L` states in order through the kernel, the rest through the scalar
/// path: one muscle's constants broadcast, a table's gathered per lane.
#[cfg_attr(not(debug_assertions), inline(always))]
pub(super) fn in_order<L: Lanes>(
    t: L::Token,
    src: Source<'_>,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
    offset: usize,
) -> Result<(), BatchError> {
    let n = inputs.l_ce.len();
    let full = n - n % L::LANES;
    // Every column re-sliced to exactly n rows: the chunks' bounds checks fold away.
    let inputs = &inputs.rows(0, n);
    let out = &mut out.rows(0, n);
    match src {
        Source::One(m) => {
            let mut c = Consts::<L>::gather(t, |_| m.consts());
            with_known_exponents!(c, {
                for i in (0..full).step_by(L::LANES) {
                    chunk_or_scalar(t, &c, src, variant, inputs, out, offset, Run(i))?;
                }
            });
        }
        Source::Table(..) => {
            for i in (0..full).step_by(L::LANES) {
                let c = Consts::<L>::gather(t, |k| src.muscle(offset + i + k).consts());
                chunk_or_scalar(t, &c, src, variant, inputs, out, offset, Run(i))?;
            }
        }
    }
    scalar(src, variant, inputs, out, offset, full, n)
}

/// Evaluate the chunk at `place`; a chunk the kernel declines runs through the scalar path.
#[cfg_attr(not(debug_assertions), inline(always))]
#[allow(clippy::too_many_arguments)] // the chunk: level, muscle lanes, source, inputs, outputs, place
pub(super) fn chunk_or_scalar<L: Lanes, P: Place>(
    t: L::Token,
    c: &Consts<L>,
    src: Source<'_>,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
    offset: usize,
    place: P,
) -> Result<(), BatchError> {
    if simd::chunk(t, c, variant, inputs, out, place) {
        return Ok(());
    }
    (0..L::LANES).try_for_each(|k| {
        let j = place.state(k);
        scalar(src, variant, inputs, out, offset, j, j + 1)
    })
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
