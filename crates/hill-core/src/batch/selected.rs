//! Output selection of a batch: which of the nine columns a caller wants, by name.
//!
//! A simulator needs `l̇_CE` and `F_MTC` per muscle, not nine columns; [`Selected`] holds
//! an optional slice per column and the kernel writes only those that are present.

use core::fmt;

use super::{BatchError, Outputs};
use crate::contraction::{Branch, MtcOutput};

/// One output column of a batch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Column {
    /// `l̇_CE` (m/s), Eq. 19.
    DotLCe,
    /// `F_MTC` (N).
    FMtc,
    /// `F_SEE` (N), Eq. 14.
    FSee,
    /// `F_PEE` (N), Eq. 12.
    FPee,
    /// `F_isom` (1), Eq. 2.
    FIsom,
    /// `F_CE` (N), Eq. 3 / 8.
    FCe,
    /// `F_SDE` (N), Eq. 13.
    FSde,
    /// Branch: 0 concentric, 1 eccentric.
    Branch,
    /// [`crate::Flags`] bits.
    Flags,
}

impl Column {
    /// Every column, in [`Outputs`] order.
    pub const ALL: [Column; 9] = [
        Column::DotLCe,
        Column::FMtc,
        Column::FSee,
        Column::FPee,
        Column::FIsom,
        Column::FCe,
        Column::FSde,
        Column::Branch,
        Column::Flags,
    ];

    /// Return the name the CLI prints (`dot_l_CE`, `F_MTC`, …, `branch`, `flags`).
    pub const fn name(self) -> &'static str {
        match self {
            Column::DotLCe => "dot_l_CE",
            Column::FMtc => "F_MTC",
            Column::FSee => "F_SEE",
            Column::FPee => "F_PEE",
            Column::FIsom => "F_isom",
            Column::FCe => "F_CE",
            Column::FSde => "F_SDE",
            Column::Branch => "branch",
            Column::Flags => "flags",
        }
    }

    /// Parse a name as returned by [`Self::name`], ignoring ASCII case (`dot_l_ce`, `f_mtc`).
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name().eq_ignore_ascii_case(name))
    }
}

impl fmt::Display for Column {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// The output columns a batch writes: `None` columns are neither written nor stored.
///
/// Every present column must be as long as the inputs.
#[derive(Debug, Default)]
pub struct Selected<'a> {
    /// `l̇_CE` (m/s).
    pub dot_l_ce: Option<&'a mut [f64]>,
    /// `F_MTC` (N).
    pub f_mtc: Option<&'a mut [f64]>,
    /// `F_SEE` (N).
    pub f_see: Option<&'a mut [f64]>,
    /// `F_PEE` (N).
    pub f_pee: Option<&'a mut [f64]>,
    /// `F_isom` (1).
    pub f_isom: Option<&'a mut [f64]>,
    /// `F_CE` (N).
    pub f_ce: Option<&'a mut [f64]>,
    /// `F_SDE` (N).
    pub f_sde: Option<&'a mut [f64]>,
    /// Branch: 0 concentric, 1 eccentric.
    pub branch: Option<&'a mut [u8]>,
    /// [`crate::Flags`] bits.
    pub flags: Option<&'a mut [u8]>,
}

impl<'a> From<Outputs<'a>> for Selected<'a> {
    /// Select every column of `o`.
    fn from(o: Outputs<'a>) -> Self {
        Selected {
            dot_l_ce: Some(o.dot_l_ce),
            f_mtc: Some(o.f_mtc),
            f_see: Some(o.f_see),
            f_pee: Some(o.f_pee),
            f_isom: Some(o.f_isom),
            f_ce: Some(o.f_ce),
            f_sde: Some(o.f_sde),
            branch: Some(o.branch),
            flags: Some(o.flags),
        }
    }
}

impl Selected<'_> {
    /// Return whether `column` is present.
    pub fn has(&self, column: Column) -> bool {
        match column {
            Column::DotLCe => self.dot_l_ce.is_some(),
            Column::FMtc => self.f_mtc.is_some(),
            Column::FSee => self.f_see.is_some(),
            Column::FPee => self.f_pee.is_some(),
            Column::FIsom => self.f_isom.is_some(),
            Column::FCe => self.f_ce.is_some(),
            Column::FSde => self.f_sde.is_some(),
            Column::Branch => self.branch.is_some(),
            Column::Flags => self.flags.is_some(),
        }
    }

    fn lens(&self) -> [(&'static str, Option<usize>); 9] {
        let f = |c: &Option<&mut [f64]>| c.as_ref().map(|c| c.len());
        let b = |c: &Option<&mut [u8]>| c.as_ref().map(|c| c.len());
        [
            ("dot_l_CE", f(&self.dot_l_ce)),
            ("F_MTC", f(&self.f_mtc)),
            ("F_SEE", f(&self.f_see)),
            ("F_PEE", f(&self.f_pee)),
            ("F_isom", f(&self.f_isom)),
            ("F_CE", f(&self.f_ce)),
            ("F_SDE", f(&self.f_sde)),
            ("branch", b(&self.branch)),
            ("flags", b(&self.flags)),
        ]
    }

    /// Check that every present column has `n` entries.
    pub(crate) fn check_len(&self, n: usize) -> Result<(), BatchError> {
        match self.lens().into_iter().find(|&(_, len)| len.is_some_and(|len| len != n)) {
            Some((name, len)) => {
                Err(BatchError::LengthMismatch { name, len: len.unwrap_or(0), expected: n })
            }
            None => Ok(()),
        }
    }

    /// Write state `i` of a scalar evaluation into the present columns.
    #[inline]
    pub(crate) fn set(&mut self, i: usize, o: &MtcOutput) {
        macro_rules! put {
            ($($f:ident),*) => {$(if let Some(c) = self.$f.as_deref_mut() { c[i] = o.$f; })*};
        }
        put!(dot_l_ce, f_mtc, f_see, f_pee, f_isom, f_ce, f_sde);
        if let Some(c) = self.branch.as_deref_mut() {
            c[i] = (o.branch == Branch::Eccentric) as u8;
        }
        if let Some(c) = self.flags.as_deref_mut() {
            c[i] = o.flags.bits();
        }
    }

    /// Reborrow for a shorter call.
    pub fn reborrow(&mut self) -> Selected<'_> {
        Selected {
            dot_l_ce: self.dot_l_ce.as_deref_mut(),
            f_mtc: self.f_mtc.as_deref_mut(),
            f_see: self.f_see.as_deref_mut(),
            f_pee: self.f_pee.as_deref_mut(),
            f_isom: self.f_isom.as_deref_mut(),
            f_ce: self.f_ce.as_deref_mut(),
            f_sde: self.f_sde.as_deref_mut(),
            branch: self.branch.as_deref_mut(),
            flags: self.flags.as_deref_mut(),
        }
    }

    /// Reborrow the rows `lo..lo + len` of every present column.
    ///
    /// # Panics
    /// If a present column has fewer than `lo + len` rows.
    pub fn rows(&mut self, lo: usize, len: usize) -> Selected<'_> {
        macro_rules! rows {
            ($($f:ident),*) => {
                Selected { $($f: self.$f.as_deref_mut().map(|c| &mut c[lo..lo + len])),* }
            };
        }
        rows!(dot_l_ce, f_mtc, f_see, f_pee, f_isom, f_ce, f_sde, branch, flags)
    }

    /// Split every present column at `mid`.
    #[cfg(feature = "parallel")]
    pub(crate) fn split_at(self, mid: usize) -> (Self, Self) {
        macro_rules! split {
            ($($f:ident),*) => {{
                $(let $f = match self.$f {
                    Some(c) => { let (a, b) = c.split_at_mut(mid); (Some(a), Some(b)) }
                    None => (None, None),
                };)*
                (Selected { $($f: $f.0),* }, Selected { $($f: $f.1),* })
            }};
        }
        split!(dot_l_ce, f_mtc, f_see, f_pee, f_isom, f_ce, f_sde, branch, flags)
    }
}
