//! Batch Jacobians: [`Muscle::evaluate_with_jacobian`] over columns, on lanes.
//!
//! Each chunk of lanes runs the model's generic evaluation on dual numbers with four
//! derivative components (`∂/∂(l_CE, l_MTC, l̇_MTC, q)`), the same code as the scalar
//! Jacobian and as the plain batch kernel; a chunk the kernel declines (an invalid input,
//! an error state, a partial that is not finite) runs through the scalar path, which names
//! the first bad state.

use crate::constants::Consts;
use crate::contraction::ModelVariant;
use crate::contraction::evaluation::{evaluate, valid};
use crate::contraction::jacobian::seeded;
use crate::numeric::lanes::Lanes;
use crate::numeric::real::{Mask, Real};
use crate::params::Muscle;

use super::dispatch::{self, LaneOp, Level, Source, with_known_exponents};
use super::simd::{self, Place, Run};
use super::{BatchError, Inputs, Selected};

/// Four columns, one per input `l_CE, l_MTC, l̇_MTC, q` ([`crate::MtcJacobian::WRT`]).
pub type Row<'a> = [&'a mut [f64]; 4];

/// The partial-derivative columns a batch Jacobian fills: for each output, an optional
/// [`Row`] of four columns, entry `i` of column `k` being `∂output/∂x_k` at state `i`
/// (the rows of [`crate::MtcJacobian`]).
#[derive(Debug, Default)]
pub struct Partials<'a> {
    /// `∂l̇_CE/∂(l_CE, l_MTC, l̇_MTC, q)` (1/s, 1/s, 1, m/s).
    pub d_dot_l_ce: Option<Row<'a>>,
    /// `∂F_MTC/∂(…)` (N/m, N/m, N·s/m, N).
    pub d_f_mtc: Option<Row<'a>>,
    /// `∂F_SEE/∂(…)` (N/m, N/m, N·s/m, N).
    pub d_f_see: Option<Row<'a>>,
    /// `∂F_CE/∂(…)` (N/m, N/m, N·s/m, N).
    pub d_f_ce: Option<Row<'a>>,
}

/// The column names, for length errors: `[row][input]`.
const NAMES: [[&str; 4]; 4] = [
    ["d_dot_l_ce/d_l_ce", "d_dot_l_ce/d_l_mtc", "d_dot_l_ce/d_dot_l_mtc", "d_dot_l_ce/d_q"],
    ["d_f_mtc/d_l_ce", "d_f_mtc/d_l_mtc", "d_f_mtc/d_dot_l_mtc", "d_f_mtc/d_q"],
    ["d_f_see/d_l_ce", "d_f_see/d_l_mtc", "d_f_see/d_dot_l_mtc", "d_f_see/d_q"],
    ["d_f_ce/d_l_ce", "d_f_ce/d_l_mtc", "d_f_ce/d_dot_l_mtc", "d_f_ce/d_q"],
];

impl<'a> Partials<'a> {
    /// The rows in the order of [`NAMES`].
    fn rows(&mut self) -> [Option<&mut Row<'a>>; 4] {
        [
            self.d_dot_l_ce.as_mut(),
            self.d_f_mtc.as_mut(),
            self.d_f_see.as_mut(),
            self.d_f_ce.as_mut(),
        ]
    }

    /// Check that every present column has `n` rows.
    fn check_len(&mut self, n: usize) -> Result<(), BatchError> {
        for (row, names) in self.rows().into_iter().zip(NAMES) {
            for (c, name) in row.into_iter().flatten().zip(names) {
                if c.len() != n {
                    return Err(BatchError::LengthMismatch { name, len: c.len(), expected: n });
                }
            }
        }
        Ok(())
    }
}

/// Evaluate one muscle over many states with the partial derivatives of `l̇_CE`, `F_MTC`,
/// `F_SEE` and `F_CE`: state `i` is [`Muscle::evaluate_with_jacobian`] of input `i`
/// (outputs and partials to ≤ 1e-12 relative on the lane levels). Only the columns present
/// in `out` and `partials` are written.
///
/// At a non-smooth point of the model the partials are one-sided, as in the scalar call;
/// [`Muscle::evaluate_with_jacobian`] reports which kinks are near (`MtcJacobian::kinks`).
///
/// # Errors
/// [`BatchError::LengthMismatch`] naming the column, or [`BatchError::State`] for the lowest
/// failing index, with the scalar call's error (outputs before it are written, the rest are
/// unspecified).
///
/// # Examples
/// ```
/// use hill_core::batch::{self, Inputs, Partials, Selected};
/// use hill_core::{ModelVariant, MtcInput, MuscleParams};
/// let m = MuscleParams::flexor_2014().validate().expect("valid preset");
/// let (l_ce, l_mtc, dot_l_mtc, q) = ([0.09; 6], [0.27; 6], [0.1; 6], [0.5; 6]);
/// let inputs = Inputs { l_ce: &l_ce, l_mtc: &l_mtc, dot_l_mtc: &dot_l_mtc, q: &q };
/// let mut dot_l_ce = [0.0; 6];
/// let mut d = [[0.0; 6]; 4];
/// let [a, b, c, e] = &mut d;
/// let mut out = Selected { dot_l_ce: Some(&mut dot_l_ce), ..Default::default() };
/// let mut partials = Partials { d_dot_l_ce: Some([a, b, c, e]), ..Default::default() };
/// batch::evaluate_with_jacobian(&m, ModelVariant::Haeufle2014, &inputs, &mut out, &mut partials)?;
/// let input = MtcInput { l_ce: 0.09, l_mtc: 0.27, dot_l_mtc: 0.1, q: 0.5 };
/// let (_, jac) = m.evaluate_with_jacobian(ModelVariant::Haeufle2014, &input)?;
/// assert!((d[0][5] - jac.d_dot_l_ce[0]).abs() <= 1e-12 * jac.d_dot_l_ce[0].abs());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn evaluate_with_jacobian(
    m: &Muscle,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
    partials: &mut Partials<'_>,
) -> Result<(), BatchError> {
    evaluate_with_jacobian_at(Level::detect(), m, variant, inputs, out, partials)
}

/// [`evaluate_with_jacobian`] on a forced instruction set (for tests and benches).
///
/// # Errors
/// As [`evaluate_with_jacobian`].
#[doc(hidden)]
pub fn evaluate_with_jacobian_at(
    level: Level,
    m: &Muscle,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
    partials: &mut Partials<'_>,
) -> Result<(), BatchError> {
    run(level, Source::One(m), variant, inputs, out, partials)
}

/// [`evaluate_with_jacobian`] of many muscles: state `i` uses `table[which[i]]`.
///
/// # Errors
/// As [`evaluate_with_jacobian`]; an out-of-range `which[i]` is a [`BatchError::State`]
/// naming `muscle index`.
pub fn evaluate_with_jacobian_each(
    table: &[Muscle],
    which: &[u32],
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
    partials: &mut Partials<'_>,
) -> Result<(), BatchError> {
    super::serial::check_table(table, which, inputs)?;
    run(Level::detect(), Source::Table(table, which), variant, inputs, out, partials)
}

/// Check the lengths and run at `level`.
fn run(
    level: Level,
    src: Source<'_>,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
    partials: &mut Partials<'_>,
) -> Result<(), BatchError> {
    let n = inputs.checked_len()?;
    out.check_len(n)?;
    partials.check_len(n)?;
    dispatch::dispatch(level, Jacobian { src, variant, inputs, out, partials })
}

/// One batch Jacobian call as a [`LaneOp`].
struct Jacobian<'s, 'i, 'o, 'p, 'q, 'r> {
    src: Source<'s>,
    variant: ModelVariant,
    inputs: &'i Inputs<'i>,
    out: &'o mut Selected<'p>,
    partials: &'q mut Partials<'r>,
}

impl LaneOp for Jacobian<'_, '_, '_, '_, '_, '_> {
    type Output = Result<(), BatchError>;

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn run<L: Lanes>(self, t: L::Token) -> Self::Output {
        let Jacobian { src, variant, inputs, out, partials } = self;
        let n = inputs.l_ce.len();
        let full = n - n % L::LANES;
        match src {
            Source::One(m) => {
                let mut c = Consts::<L>::gather(t, |_| m.consts());
                with_known_exponents!(c, {
                    for i in (0..full).step_by(L::LANES) {
                        chunk_or_scalar(t, &c, src, variant, inputs, out, partials, i)?;
                    }
                });
            }
            Source::Table(..) => {
                for i in (0..full).step_by(L::LANES) {
                    let c = Consts::<L>::gather(t, |k| src.muscle(i + k).consts());
                    chunk_or_scalar(t, &c, src, variant, inputs, out, partials, i)?;
                }
            }
        }
        scalar(src, variant, inputs, out, partials, full, n)
    }

    fn scalar(self) -> Self::Output {
        let n = self.inputs.l_ce.len();
        scalar(self.src, self.variant, self.inputs, self.out, self.partials, 0, n)
    }
}

/// The chunk of states `i..i + L` on lanes, or through the scalar path if declined.
#[cfg_attr(not(debug_assertions), inline(always))]
#[allow(clippy::too_many_arguments)] // the chunk: level, muscle lanes, source, columns, place
fn chunk_or_scalar<L: Lanes>(
    t: L::Token,
    c: &Consts<L>,
    src: Source<'_>,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
    partials: &mut Partials<'_>,
    i: usize,
) -> Result<(), BatchError> {
    if chunk(t, c, variant, inputs, out, partials, Run(i)) {
        return Ok(());
    }
    scalar(src, variant, inputs, out, partials, i, i + L::LANES)
}

/// Evaluate the chunk at `place` on dual lanes and write its columns; `false` (nothing
/// written) when a lane is invalid, an error, or has a partial that is not finite.
#[cfg_attr(not(debug_assertions), inline(always))]
fn chunk<L: Lanes, P: Place>(
    t: L::Token,
    c: &Consts<L>,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
    partials: &mut Partials<'_>,
    place: P,
) -> bool {
    let x = place.inputs::<L>(t, inputs);
    if !valid::<L>(c, &x).all() {
        return false;
    }
    let e = evaluate(c, variant, &seeded(x));
    let rows = [e.dot_l_ce, e.f_mtc, e.f_see, e.f_ce];
    if e.error.any() || !rows.iter().all(|r| r.is_finite().all()) {
        return false;
    }
    simd::store(out, place, &e);
    for (row, dual) in partials.rows().into_iter().zip(rows) {
        for (column, d) in row.into_iter().flatten().zip(dual.d) {
            place.store(d, column);
        }
    }
    true
}

/// The reference path for states `lo..hi`: [`Muscle::evaluate_with_jacobian`] per state.
fn scalar(
    src: Source<'_>,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
    partials: &mut Partials<'_>,
    lo: usize,
    hi: usize,
) -> Result<(), BatchError> {
    for j in lo..hi {
        let (o, jac) = src
            .muscle(j)
            .evaluate_with_jacobian(variant, &inputs.get(j))
            .map_err(|error| BatchError::State { index: j, error })?;
        out.set(j, &o);
        let rows = [jac.d_dot_l_ce, jac.d_f_mtc, jac.d_f_see, jac.d_f_ce];
        for (row, d) in partials.rows().into_iter().zip(rows) {
            for (column, d) in row.into_iter().flatten().zip(d) {
                column[j] = d;
            }
        }
    }
    Ok(())
}
