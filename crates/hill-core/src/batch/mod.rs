//! Batch evaluation of the MTC over structure-of-arrays columns, without allocation:
//! `columns` (inputs, owned outputs, errors), `selected` (the output columns, generated from
//! the one table of outputs), `simd` (the driver of one chunk of lanes through the model's
//! generic evaluation), `dispatch` (the instruction set chosen at run time and the chunk
//! loop with its scalar tail), `grouped` (many muscles' states sorted per muscle in fixed
//! blocks), `serial` (the single-threaded entry points) and `parallel` (rayon driver over the
//! same kernel, feature `parallel`).

mod columns;
mod dispatch;
mod grouped;
mod jacobian;
#[cfg(feature = "parallel")]
mod parallel;
mod selected;
mod serial;
mod simd;

#[cfg(feature = "alloc")]
pub use columns::Columns;
pub use columns::{BatchError, Inputs};
pub use dispatch::Level;
#[cfg(feature = "alloc")]
pub(crate) use dispatch::{LaneOp, dispatch};
pub use jacobian::{
    Partials, Row, evaluate_with_jacobian, evaluate_with_jacobian_at, evaluate_with_jacobian_each,
};
#[cfg(feature = "parallel")]
pub use parallel::{
    evaluate_each_parallel, evaluate_parallel, evaluate_selected_each_parallel,
    evaluate_selected_parallel,
};
pub use selected::{Column, Outputs, Selected};
pub use serial::{
    evaluate, evaluate_each, evaluate_selected, evaluate_selected_at, evaluate_selected_each,
    evaluate_selected_each_at,
};
