//! Batch evaluation of the MTC over structure-of-arrays columns, without allocation (except
//! `evaluate_each`'s sorted state indices with `alloc`):
//! `columns` (inputs, outputs, errors), `selected` (only the columns asked for), `simd`
//! (the branch-free kernel: model.md steps 1–10 on a chunk of lanes), `dispatch` (the
//! instruction set chosen at run time and the chunk loop with its scalar tail), `grouped`
//! (many muscles' states sorted per muscle, feature `alloc`), `serial`
//! (the single-threaded entry points) and `parallel` (rayon driver over the same kernel,
//! feature `parallel`).

mod columns;
mod dispatch;
#[cfg(feature = "alloc")]
mod grouped;
#[cfg(feature = "parallel")]
mod parallel;
mod selected;
mod serial;
mod simd;

#[cfg(feature = "alloc")]
pub use columns::Columns;
pub use columns::{BatchError, Inputs, Outputs};
pub use dispatch::Level;
#[cfg(feature = "parallel")]
pub use parallel::{
    evaluate_each_parallel, evaluate_parallel, evaluate_selected_each_parallel,
    evaluate_selected_parallel,
};
pub use selected::{Column, Selected};
pub use serial::{
    evaluate, evaluate_each, evaluate_selected, evaluate_selected_at, evaluate_selected_each,
    evaluate_selected_each_at,
};
