//! The outputs of one evaluation, named once: [`real_outputs!`] is the table of the seven
//! real-valued outputs (field, batch column, name, unit, meaning); [`MtcOutput`], the
//! evaluation's generic result, the batch columns (`crate::batch::Column`, `Selected`,
//! `Outputs`, `Columns`) and the front ends' column lists are all generated from it, so a new
//! output is one line here (and its equation in the evaluation).

/// Call `$callback!($($args)* [field, Column, "name", "unit", "doc"] …)` with the table of
/// real-valued outputs, in output order (the `branch` and `flags` columns follow them).
macro_rules! real_outputs {
    ($callback:ident!($($args:tt)*)) => {
        $callback!($($args)*
            [dot_l_ce, DotLCe, "dot_l_CE", "m/s", "CE velocity `l̇_CE` (m/s), Eq. 19."]
            [f_mtc, FMtc, "F_MTC", "N", "MTC force `F_MTC = F_SEE + F_SDE` (N)."]
            [f_see, FSee, "F_SEE", "N", "SEE force (N), Eq. 14."]
            [f_pee, FPee, "F_PEE", "N", "PEE force (N), Eq. 12."]
            [f_isom, FIsom, "F_isom", "1", "Normalised isometric force (1), Eq. 2."]
            [f_ce, FCe, "F_CE", "N", "CE force (N), Eq. 3 / 8."]
            [f_sde, FSde, "F_SDE", "N", "SDE force (N), Eq. 13."]
        );
    };
}
pub(crate) use real_outputs;

use super::{Branch, Flags};

macro_rules! define_mtc_output {
    ($([$f:ident, $col:ident, $name:literal, $unit:literal, $doc:literal])*) => {
        /// Everything one MTC evaluation computes.
        ///
        /// With the `serde` feature it serializes with the CLI's column names (`F_MTC`,
        /// `dot_l_CE`, …, `branch`, `flags` as a list of names), in the order of `hill eval`.
        #[derive(Debug, Clone, Copy, PartialEq)]
        #[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
        #[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
        pub struct MtcOutput {
            $(
                #[doc = $doc]
                #[cfg_attr(feature = "serde", serde(rename = $name))]
                pub $f: f64,
            )*
            /// The force–velocity branch taken.
            pub branch: Branch,
            /// Numerical corner cases met.
            pub flags: Flags,
        }
    };
}
real_outputs!(define_mtc_output!());
