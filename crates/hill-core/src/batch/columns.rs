//! The columns of a batch: borrowed structure-of-arrays inputs ([`Inputs`]: `l_CE`,
//! `l_MTC`, `l̇_MTC`, `q`), owned output columns ([`Columns`], with `alloc`; the borrowed
//! ones are [`Outputs`](super::Outputs) and [`Selected`](super::Selected)), and
//! [`BatchError`] naming the column or the state that failed.

use core::fmt;

#[cfg(feature = "alloc")]
use super::Outputs;
use crate::contraction::MtcInput;
#[cfg(feature = "alloc")]
use crate::contraction::{Branch, MtcOutput};
use crate::error::HillError;

/// Input columns of a batch: one entry per state, all of equal length.
#[derive(Debug, Clone, Copy)]
pub struct Inputs<'a> {
    /// CE lengths (m).
    pub l_ce: &'a [f64],
    /// MTC lengths (m).
    pub l_mtc: &'a [f64],
    /// MTC velocities (m/s).
    pub dot_l_mtc: &'a [f64],
    /// Activities (1).
    pub q: &'a [f64],
}

/// Owned output columns for `n` states (needs the `alloc` feature): the buffers a
/// front end hands out as arrays after [`evaluate`](super::evaluate) filled them through [`Self::outputs`].
#[cfg(feature = "alloc")]
#[derive(Debug, Clone, PartialEq)]
pub struct Columns {
    /// `l̇_CE`, `F_MTC`, `F_SEE`, `F_PEE`, `F_isom`, `F_CE`, `F_SDE`, in [`Outputs`] order.
    pub real: [alloc::vec::Vec<f64>; 7],
    /// Branch per state (0 concentric, 1 eccentric).
    pub branch: alloc::vec::Vec<u8>,
    /// [`crate::Flags`] bits per state.
    pub flags: alloc::vec::Vec<u8>,
}

#[cfg(feature = "alloc")]
macro_rules! columns_impl {
    ($([$f:ident, $col:ident, $name:literal, $unit:literal, $doc:literal])*) => {
        impl Columns {
            /// Names of the real columns, in [`Columns::real`] order.
            pub const REAL_NAMES: [&'static str; 7] = [$($name,)*];

            /// Allocate zeroed columns for `n` states.
            pub fn new(n: usize) -> Self {
                Columns {
                    real: core::array::from_fn(|_| alloc::vec![0.0; n]),
                    branch: alloc::vec![0; n],
                    flags: alloc::vec![0; n],
                }
            }

            /// Return state `i` as the [`MtcOutput`] the scalar call gives.
            ///
            /// # Panics
            /// If `i` is out of range.
            pub fn row(&self, i: usize) -> MtcOutput {
                let [$($f,)*] = &self.real;
                MtcOutput {
                    $($f: $f[i],)*
                    branch: if self.branch[i] == 1 { Branch::Eccentric } else { Branch::Concentric },
                    flags: crate::Flags::from_bits_truncate(self.flags[i]),
                }
            }

            /// Borrow the columns as the [`Outputs`] of a batch call.
            pub fn outputs(&mut self) -> Outputs<'_> {
                let [$($f,)*] = &mut self.real;
                Outputs { $($f,)* branch: &mut self.branch, flags: &mut self.flags }
            }
        }
    };
}
#[cfg(feature = "alloc")]
crate::contraction::real_outputs!(columns_impl!());

/// A batch failed at `index` (the lowest failing index).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum BatchError {
    /// The columns have different lengths.
    LengthMismatch {
        /// Column name.
        name: &'static str,
        /// Its length.
        len: usize,
        /// The length of `l_CE`.
        expected: usize,
    },
    /// State `index` was rejected by the model.
    State {
        /// Position in the batch.
        index: usize,
        /// The model's error.
        error: HillError,
    },
}

impl fmt::Display for BatchError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BatchError::LengthMismatch { name, len, expected } => {
                write!(f, "column {name} has {len} entries, expected {expected} (as l_CE)")
            }
            BatchError::State { index, error } => write!(f, "state {index}: {error}"),
        }
    }
}

impl core::error::Error for BatchError {}

impl Inputs<'_> {
    /// Return the common length.
    ///
    /// # Errors
    /// [`BatchError::LengthMismatch`] naming the first column of another length.
    pub fn checked_len(&self) -> Result<usize, BatchError> {
        let n = self.l_ce.len();
        for (name, len) in
            [("l_MTC", self.l_mtc.len()), ("dot_l_MTC", self.dot_l_mtc.len()), ("q", self.q.len())]
        {
            if len != n {
                return Err(BatchError::LengthMismatch { name, len, expected: n });
            }
        }
        Ok(n)
    }

    /// Split every column at `mid`.
    #[cfg(feature = "parallel")]
    pub(super) fn split_at(&self, mid: usize) -> (Self, Self) {
        let (l_ce, l_ce2) = self.l_ce.split_at(mid);
        let (l_mtc, l_mtc2) = self.l_mtc.split_at(mid);
        let (dot_l_mtc, dot_l_mtc2) = self.dot_l_mtc.split_at(mid);
        let (q, q2) = self.q.split_at(mid);
        (
            Inputs { l_ce, l_mtc, dot_l_mtc, q },
            Inputs { l_ce: l_ce2, l_mtc: l_mtc2, dot_l_mtc: dot_l_mtc2, q: q2 },
        )
    }

    /// The rows `lo..lo + len` of every column.
    pub(super) fn rows(&self, lo: usize, len: usize) -> Self {
        let [l_ce, l_mtc, dot_l_mtc, q] =
            [self.l_ce, self.l_mtc, self.dot_l_mtc, self.q].map(|c| &c[lo..lo + len]);
        Inputs { l_ce, l_mtc, dot_l_mtc, q }
    }

    pub(super) fn get(&self, i: usize) -> MtcInput {
        MtcInput {
            l_ce: self.l_ce[i],
            l_mtc: self.l_mtc[i],
            dot_l_mtc: self.dot_l_mtc[i],
            q: self.q[i],
        }
    }
}
