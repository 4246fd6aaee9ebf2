//! The output columns of a batch, generated from the one table of outputs
//! (`contraction::real_outputs!`): [`Column`] names them, [`Outputs`] borrows all nine,
//! [`Selected`] an optional slice per column (the kernel writes only those present — a
//! simulator needs `l̇_CE` and `F_MTC` per muscle, not nine columns).

use core::fmt;

use super::BatchError;
use crate::contraction::{Branch, MtcOutput, real_outputs};

macro_rules! define_columns {
    ($([$f:ident, $col:ident, $name:literal, $unit:literal, $doc:literal])*) => {
        /// One output column of a batch.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum Column {
            $(
                #[doc = $doc]
                $col,
            )*
            /// Branch: 0 concentric, 1 eccentric.
            Branch,
            /// [`crate::Flags`] bits.
            Flags,
        }

        impl Column {
            /// Every column, in [`Outputs`] order.
            pub const ALL: [Column; 9] = [$(Column::$col,)* Column::Branch, Column::Flags];

            /// The real-valued columns, in [`Outputs`] order.
            pub const REAL: [Column; 7] = [$(Column::$col,)*];

            /// Return the name the CLI prints (`dot_l_CE`, `F_MTC`, …, `branch`, `flags`).
            pub const fn name(self) -> &'static str {
                match self {
                    $(Column::$col => $name,)*
                    Column::Branch => "branch",
                    Column::Flags => "flags",
                }
            }

            /// Return the unit (`m/s`, `N`, `1`; `1` for branch and flags).
            pub const fn unit(self) -> &'static str {
                match self {
                    $(Column::$col => $unit,)*
                    Column::Branch | Column::Flags => "1",
                }
            }

            /// Return whether the column holds `u8` values (branch and flags) rather than `f64`.
            pub const fn is_bits(self) -> bool {
                matches!(self, Column::Branch | Column::Flags)
            }

            /// Return the value of this column in a scalar result (branch and flags as numbers).
            pub fn of(self, o: &MtcOutput) -> f64 {
                match self {
                    $(Column::$col => o.$f,)*
                    Column::Branch => (o.branch == Branch::Eccentric) as u8 as f64,
                    Column::Flags => o.flags.bits() as f64,
                }
            }
        }

        /// Output columns of a batch, each as long as the inputs.
        #[derive(Debug)]
        pub struct Outputs<'a> {
            $(
                #[doc = $doc]
                pub $f: &'a mut [f64],
            )*
            /// Branch: 0 concentric, 1 eccentric.
            pub branch: &'a mut [u8],
            /// [`crate::Flags`] bits.
            pub flags: &'a mut [u8],
        }

        impl Outputs<'_> {
            /// Reborrow every column for a shorter call (e.g. `Selected::from(out.reborrow())`).
            pub fn reborrow(&mut self) -> Outputs<'_> {
                Outputs { $($f: self.$f,)* branch: self.branch, flags: self.flags }
            }
        }

        /// The output columns a batch writes: `None` columns are neither written nor stored.
        ///
        /// Every present column must be as long as the inputs.
        #[derive(Debug, Default)]
        pub struct Selected<'a> {
            $(
                #[doc = $doc]
                pub $f: Option<&'a mut [f64]>,
            )*
            /// Branch: 0 concentric, 1 eccentric.
            pub branch: Option<&'a mut [u8]>,
            /// [`crate::Flags`] bits.
            pub flags: Option<&'a mut [u8]>,
        }

        impl<'a> From<Outputs<'a>> for Selected<'a> {
            /// Select every column of `o`.
            fn from(o: Outputs<'a>) -> Self {
                Selected { $($f: Some(o.$f),)* branch: Some(o.branch), flags: Some(o.flags) }
            }
        }

        impl<'a> Selected<'a> {
            /// Return whether `column` is present.
            pub fn has(&self, column: Column) -> bool {
                match column {
                    $(Column::$col => self.$f.is_some(),)*
                    Column::Branch => self.branch.is_some(),
                    Column::Flags => self.flags.is_some(),
                }
            }

            /// Set the real column `column` (ignored for branch and flags: see
            /// [`Self::set_bits`]).
            pub fn set_real(&mut self, column: Column, c: &'a mut [f64]) {
                match column {
                    $(Column::$col => self.$f = Some(c),)*
                    Column::Branch | Column::Flags => {}
                }
            }

            /// Set the `u8` column `column` (branch or flags; ignored for the others).
            pub fn set_bits(&mut self, column: Column, c: &'a mut [u8]) {
                match column {
                    Column::Branch => self.branch = Some(c),
                    Column::Flags => self.flags = Some(c),
                    _ => {}
                }
            }

            fn lens(&self) -> [(&'static str, Option<usize>); 9] {
                let f = |c: &Option<&mut [f64]>| c.as_ref().map(|c| c.len());
                let b = |c: &Option<&mut [u8]>| c.as_ref().map(|c| c.len());
                [$(($name, f(&self.$f)),)* ("branch", b(&self.branch)), ("flags", b(&self.flags))]
            }

            /// Write state `i` of a scalar evaluation into the present columns.
            #[inline]
            pub(crate) fn set(&mut self, i: usize, o: &MtcOutput) {
                $(if let Some(c) = self.$f.as_deref_mut() { c[i] = o.$f; })*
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
                    $($f: self.$f.as_deref_mut(),)*
                    branch: self.branch.as_deref_mut(),
                    flags: self.flags.as_deref_mut(),
                }
            }

            /// Reborrow the rows `lo..lo + len` of every present column.
            ///
            /// # Panics
            /// If a present column has fewer than `lo + len` rows.
            pub fn rows(&mut self, lo: usize, len: usize) -> Selected<'_> {
                Selected {
                    $($f: self.$f.as_deref_mut().map(|c| &mut c[lo..lo + len]),)*
                    branch: self.branch.as_deref_mut().map(|c| &mut c[lo..lo + len]),
                    flags: self.flags.as_deref_mut().map(|c| &mut c[lo..lo + len]),
                }
            }

            /// Split every present column at `mid`.
            #[cfg(feature = "parallel")]
            pub(crate) fn split_at(self, mid: usize) -> (Self, Self) {
                fn split<T>(c: Option<&mut [T]>, mid: usize) -> (Option<&mut [T]>, Option<&mut [T]>) {
                    match c {
                        Some(c) => {
                            let (a, b) = c.split_at_mut(mid);
                            (Some(a), Some(b))
                        }
                        None => (None, None),
                    }
                }
                $(let $f = split(self.$f, mid);)*
                let branch = split(self.branch, mid);
                let flags = split(self.flags, mid);
                (
                    Selected { $($f: $f.0,)* branch: branch.0, flags: flags.0 },
                    Selected { $($f: $f.1,)* branch: branch.1, flags: flags.1 },
                )
            }
        }
    };
}
real_outputs!(define_columns!());

impl Column {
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

impl Selected<'_> {
    /// Check that every present column has `n` entries.
    pub(crate) fn check_len(&self, n: usize) -> Result<(), BatchError> {
        match self.lens().into_iter().find(|&(_, len)| len.is_some_and(|len| len != n)) {
            Some((name, len)) => {
                Err(BatchError::LengthMismatch { name, len: len.unwrap_or(0), expected: n })
            }
            None => Ok(()),
        }
    }
}
