//! Batch evaluation of the MTC over structure-of-arrays columns, without allocation:
//! `columns` (inputs, outputs, errors), `serial` (the kernel: Eq. 16–19 per state) and
//! `parallel` (rayon driver over the same kernel, feature `parallel`). A vectorised
//! kernel would be a sibling of `serial` with the same signature.

mod columns;
#[cfg(feature = "parallel")]
mod parallel;
mod serial;

#[cfg(feature = "alloc")]
pub use columns::Columns;
pub use columns::{BatchError, Inputs, Outputs};
#[cfg(feature = "parallel")]
pub use parallel::{evaluate_each_parallel, evaluate_parallel};
pub use serial::{evaluate, evaluate_each};
