//! The `threads` argument of every `hill` function that can run in parallel.
//!
//! One rule everywhere (`evaluate`, `sweep_arm`, `hill.dask`): `None` means every core
//! the process may use (`std::thread::available_parallelism`); an integer must lie in
//! `1..=1024`, the range the CLI's `--threads` accepts, and is then clamped to that core
//! count. Results never depend on the thread count, so clamping changes only speed, and
//! it bounds the core's thread pools (one per distinct count) by the number of cores.

use crate::errors::hill_error;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::PyInt;
use std::sync::OnceLock;

/// Most threads a caller may ask for (as the CLI's `--threads`).
pub const MAX_THREADS: i64 = 1024;

/// Return the number of cores this process may use (at least 1), read once per process
/// (`available_parallelism` reads cgroup files: ~100 µs, too slow for every call).
pub fn available() -> usize {
    static CORES: OnceLock<usize> = OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, usize::from))
}

/// Check the Python `threads` argument and return the thread count to run on (see the
/// module docs). Integers of any size outside the range are a `HillError`, not an
/// `OverflowError`; non-integers a `TypeError`.
pub fn thread_count(threads: Option<&Bound<'_, PyAny>>) -> PyResult<usize> {
    let Some(obj) = threads.filter(|t| !t.is_none()) else {
        return Ok(available());
    };
    if !obj.is_instance_of::<PyInt>() {
        return Err(PyTypeError::new_err(format!(
            "threads must be None or an integer, got {}",
            obj.get_type().name()?
        )));
    }
    match obj.extract::<i64>() {
        Ok(n @ 1..=MAX_THREADS) => Ok(usize::try_from(n).map_or(1, |n| n.min(available()))),
        _ => Err(hill_error(format!(
            "invalid threads = {}: must be None (every core) or an integer in 1..={MAX_THREADS}",
            obj.repr()?
        ))),
    }
}
