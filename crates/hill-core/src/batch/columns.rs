//! The columns of a batch: borrowed structure-of-arrays inputs ([`Inputs`]: `l_CE`,
//! `l_MTC`, `l̇_MTC`, `q`) and outputs ([`Outputs`]: `l̇_CE`, the element forces, branch
//! and flags; [`Selected`](super::Selected) when only some are wanted), owned output columns ([`Columns`], with `alloc`), and [`BatchError`] naming
//! the column or the state that failed.

use core::fmt;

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

/// Output columns of a batch, each as long as the inputs.
#[derive(Debug)]
pub struct Outputs<'a> {
    /// `l̇_CE` (m/s).
    pub dot_l_ce: &'a mut [f64],
    /// `F_MTC` (N).
    pub f_mtc: &'a mut [f64],
    /// `F_SEE` (N).
    pub f_see: &'a mut [f64],
    /// `F_PEE` (N).
    pub f_pee: &'a mut [f64],
    /// `F_isom` (1).
    pub f_isom: &'a mut [f64],
    /// `F_CE` (N).
    pub f_ce: &'a mut [f64],
    /// `F_SDE` (N).
    pub f_sde: &'a mut [f64],
    /// Branch: 0 concentric, 1 eccentric.
    pub branch: &'a mut [u8],
    /// [`crate::Flags`] bits.
    pub flags: &'a mut [u8],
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
impl Columns {
    /// Names of the real columns, in [`Columns::real`] order.
    pub const REAL_NAMES: [&'static str; 7] =
        ["dot_l_CE", "F_MTC", "F_SEE", "F_PEE", "F_isom", "F_CE", "F_SDE"];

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
        let [dot_l_ce, f_mtc, f_see, f_pee, f_isom, f_ce, f_sde] = &self.real;
        MtcOutput {
            dot_l_ce: dot_l_ce[i],
            f_mtc: f_mtc[i],
            f_see: f_see[i],
            f_pee: f_pee[i],
            f_isom: f_isom[i],
            f_ce: f_ce[i],
            f_sde: f_sde[i],
            branch: if self.branch[i] == 1 { Branch::Eccentric } else { Branch::Concentric },
            flags: crate::Flags::from_bits_truncate(self.flags[i]),
        }
    }

    /// Borrow the columns as the [`Outputs`] of a batch call.
    pub fn outputs(&mut self) -> Outputs<'_> {
        let [dot_l_ce, f_mtc, f_see, f_pee, f_isom, f_ce, f_sde] = &mut self.real;
        Outputs {
            dot_l_ce,
            f_mtc,
            f_see,
            f_pee,
            f_isom,
            f_ce,
            f_sde,
            branch: &mut self.branch,
            flags: &mut self.flags,
        }
    }
}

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
    #[cfg(feature = "alloc")]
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

impl Outputs<'_> {
    /// Reborrow every column for a shorter call (e.g. `Selected::from(out.reborrow())`).
    pub fn reborrow(&mut self) -> Outputs<'_> {
        Outputs {
            dot_l_ce: self.dot_l_ce,
            f_mtc: self.f_mtc,
            f_see: self.f_see,
            f_pee: self.f_pee,
            f_isom: self.f_isom,
            f_ce: self.f_ce,
            f_sde: self.f_sde,
            branch: self.branch,
            flags: self.flags,
        }
    }
}
