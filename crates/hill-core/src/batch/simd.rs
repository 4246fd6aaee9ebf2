//! The batch kernel's driver: one chunk of `L` states through the model's generic
//! evaluation (`contraction::evaluation`, the same code as the scalar path) on a lane type
//! — load the inputs, check them, evaluate, store the columns asked for. A chunk that holds
//! an invalid input, or whose result would be an error (unbounded root, overflow), is
//! declined: the caller re-runs it through the scalar path, which names the first bad state.

use crate::constants::Consts;
use crate::contraction::evaluation::{Evaluation, Input, evaluate, valid};
use crate::contraction::{FlagMasks, ModelVariant, real_outputs};
use crate::numeric::lanes::Lanes;
use crate::numeric::real::{Mask, Real};

use super::{Inputs, Selected};

/// Where the `L` states of a chunk are in the batch's columns.
pub(super) trait Place: Copy {
    /// The state of lane `k`.
    fn state(self, k: usize) -> usize;
    /// The lanes of `column` at the chunk's states.
    fn load<L: Lanes>(self, t: L::Token, column: &[f64]) -> L;
    /// Write `v` to `column` at the chunk's states.
    fn store<L: Lanes>(self, v: L, column: &mut [f64]);

    /// The four model inputs at the chunk's states.
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn inputs<L: Lanes>(self, t: L::Token, inputs: &Inputs<'_>) -> Input<L> {
        Input {
            l_ce: self.load(t, inputs.l_ce),
            l_mtc: self.load(t, inputs.l_mtc),
            dot_l_mtc: self.load(t, inputs.dot_l_mtc),
            q: self.load(t, inputs.q),
        }
    }
}

/// The contiguous states `i..i + L`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Run(pub(super) usize);

/// The states `lo + idx[k]`.
#[derive(Debug, Clone, Copy)]
pub(super) struct At<'a>(pub(super) usize, pub(super) &'a [u16]);

impl Place for Run {
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn state(self, k: usize) -> usize {
        self.0 + k
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn load<L: Lanes>(self, t: L::Token, column: &[f64]) -> L {
        L::load(t, column, self.0)
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn store<L: Lanes>(self, v: L, column: &mut [f64]) {
        v.store(column, self.0)
    }
}

impl Place for At<'_> {
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn state(self, k: usize) -> usize {
        self.0 + self.1[k] as usize
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn load<L: Lanes>(self, t: L::Token, column: &[f64]) -> L {
        L::from_fn(t, |k| column[self.state(k)])
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn store<L: Lanes>(self, v: L, column: &mut [f64]) {
        for k in 0..L::LANES {
            column[self.state(k)] = v.lane(k);
        }
    }
}

/// Evaluate the chunk at `place` with the muscle lanes `m` into the present columns of
/// `out`; `false` (nothing written) when the kernel declines it.
#[cfg_attr(not(debug_assertions), inline(always))]
pub(super) fn chunk<L: Lanes, P: Place>(
    t: L::Token,
    m: &Consts<L>,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    out: &mut Selected<'_>,
    place: P,
) -> bool {
    let x = place.inputs::<L>(t, inputs);
    if !valid::<L>(m, &x).all() {
        return false;
    }
    let e = evaluate(m, variant, &x);
    if e.error.any() {
        return false;
    }
    store(out, place, &e);
    true
}

macro_rules! store_outputs {
    ($([$f:ident, $col:ident, $name:literal, $unit:literal, $doc:literal])*) => {
        /// Write the present columns of an evaluated chunk (the values, for dual numbers).
        #[cfg_attr(not(debug_assertions), inline(always))]
        pub(super) fn store<R, L, P>(out: &mut Selected<'_>, place: P, e: &Evaluation<R>)
        where
            R: Real<Coef = L, Mask = L::Mask>,
            L: Lanes,
            P: Place,
        {
            $(if let Some(c) = out.$f.as_deref_mut() { place.store(e.$f.value(), c); })*
            if let Some(c) = out.branch.as_deref_mut() {
                let eccentric = e.eccentric.lanes();
                for k in 0..L::LANES {
                    c[place.state(k)] = ((eccentric >> k) & 1) as u8;
                }
            }
            if let Some(c) = out.flags.as_deref_mut() {
                let lanes = e.flags.lanes();
                for k in 0..L::LANES {
                    c[place.state(k)] = FlagMasks::<L::Mask>::lane(&lanes, k);
                }
            }
        }
    };
}
real_outputs!(store_outputs!());
