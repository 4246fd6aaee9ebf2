//! Vectorised evaluation: flat float64 columns → hill-core's batch → new arrays.
//!
//! Broadcasting and reshaping happen in `hill/__init__.py`; these functions take
//! 1-D contiguous float64 arrays of equal length and release the GIL while computing.

use std::time::Instant;

use hill_core::batch::{self, BatchError, Columns, Inputs};
use hill_core::{ModelVariant, Muscle};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::errors::{hill_error, state_error};
use crate::params::Params;

/// Parse a model name (`haeufle2014`, `previous`).
pub fn variant(name: &str) -> PyResult<ModelVariant> {
    ModelVariant::from_name(name).ok_or_else(|| {
        hill_error(format!("unknown model '{name}': expected 'haeufle2014' or 'previous'"))
    })
}

/// Borrow a 1-D array as a contiguous slice.
fn slice<'a>(name: &str, a: &'a PyReadonlyArray1<'_, f64>) -> PyResult<&'a [f64]> {
    a.as_slice().map_err(|_| hill_error(format!("{name} must be a C-contiguous 1-D float64 array")))
}

/// Check `threads` (None → 1, serial).
fn thread_count(threads: Option<i64>) -> PyResult<usize> {
    match threads {
        None => Ok(1),
        Some(n) if n >= 1 => Ok(usize::try_from(n).unwrap_or(usize::MAX)),
        Some(n) => Err(hill_error(format!("invalid threads = {n}: must be >= 1"))),
    }
}

/// Borrow the four input arrays as batch columns.
fn inputs<'a>(
    l_ce: &'a PyReadonlyArray1<'_, f64>,
    l_mtc: &'a PyReadonlyArray1<'_, f64>,
    dot_l_mtc: &'a PyReadonlyArray1<'_, f64>,
    q: &'a PyReadonlyArray1<'_, f64>,
) -> PyResult<Inputs<'a>> {
    Ok(Inputs {
        l_ce: slice("l_ce", l_ce)?,
        l_mtc: slice("l_mtc", l_mtc)?,
        dot_l_mtc: slice("dot_l_mtc", dot_l_mtc)?,
        q: slice("q", q)?,
    })
}

/// Run the batch on `threads` threads (the core stays serial for 1 thread or small batches).
fn run(
    m: &Muscle,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    cols: &mut Columns,
    threads: usize,
) -> Result<(), BatchError> {
    batch::evaluate_parallel(m, variant, inputs, cols.outputs(), threads)
}

fn batch_error(py: Python<'_>, e: BatchError) -> PyErr {
    match e {
        BatchError::State { index, error } => state_error(py, index, error),
        other => hill_error(other),
    }
}

/// Evaluate the MTC at flat, equally long float64 arrays (use hill.evaluate instead).
///
/// Returns (dot_l_ce, f_mtc, f_see, f_pee, f_isom, f_ce, f_sde, branch, flags) as new
/// 1-D arrays (float64; branch and flags uint8). An invalid state raises HillError with
/// attributes index (flat index) and reason (the core's message).
#[pyfunction]
#[pyo3(signature = (params, l_ce, l_mtc, dot_l_mtc, q, model = "haeufle2014", threads = None))]
#[allow(clippy::too_many_arguments)]
pub fn evaluate_flat<'py>(
    py: Python<'py>,
    params: PyRef<'py, Params>,
    l_ce: PyReadonlyArray1<'py, f64>,
    l_mtc: PyReadonlyArray1<'py, f64>,
    dot_l_mtc: PyReadonlyArray1<'py, f64>,
    q: PyReadonlyArray1<'py, f64>,
    model: &str,
    threads: Option<i64>,
) -> PyResult<Bound<'py, PyTuple>> {
    let (variant, threads) = (variant(model)?, thread_count(threads)?);
    let inputs = inputs(&l_ce, &l_mtc, &dot_l_mtc, &q)?;
    let m: Muscle = *params.muscle();
    let mut cols = Columns::new(inputs.checked_len().map_err(hill_error)?);
    py.detach(|| run(&m, variant, &inputs, &mut cols, threads)).map_err(|e| batch_error(py, e))?;
    let Columns { real: f, branch, flags } = cols;
    let mut items: Vec<Bound<'py, PyAny>> =
        f.into_iter().map(|c| PyArray1::from_vec(py, c).into_any()).collect();
    items.push(PyArray1::from_vec(py, branch).into_any());
    items.push(PyArray1::from_vec(py, flags).into_any());
    PyTuple::new(py, items)
}

/// Solve the static equilibrium l_CE at flat, equally long float64 arrays (use
/// hill.equilibrium_l_ce instead). Returns a new 1-D float64 array.
#[pyfunction]
pub fn equilibrium_l_ce_flat<'py>(
    py: Python<'py>,
    params: PyRef<'py, Params>,
    l_mtc: PyReadonlyArray1<'py, f64>,
    q: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let (l_mtc, q) = (slice("l_mtc", &l_mtc)?, slice("q", &q)?);
    if l_mtc.len() != q.len() {
        return Err(hill_error(format!(
            "column q has {} entries, expected {} (as l_MTC)",
            q.len(),
            l_mtc.len()
        )));
    }
    let m = *params.muscle();
    let mut out = vec![0.0; l_mtc.len()];
    py.detach(|| {
        for (i, (slot, (&l, &q))) in out.iter_mut().zip(l_mtc.iter().zip(q)).enumerate() {
            *slot = m.equilibrium_l_ce(l, q).map_err(|e| (i, e))?;
        }
        Ok(())
    })
    .map_err(|(i, e)| state_error(py, i, e))?;
    Ok(PyArray1::from_vec(py, out))
}

/// Time hill-core's batch alone (no Python, no allocation in the loop): seconds per run.
///
/// For benches/python_bench.py; runs `repeat` times over the given flat arrays.
#[pyfunction]
#[pyo3(signature = (params, l_ce, l_mtc, dot_l_mtc, q, model = "haeufle2014", threads = None, repeat = 5))]
#[allow(clippy::too_many_arguments)]
pub fn _bench_batch<'py>(
    py: Python<'py>,
    params: PyRef<'py, Params>,
    l_ce: PyReadonlyArray1<'py, f64>,
    l_mtc: PyReadonlyArray1<'py, f64>,
    dot_l_mtc: PyReadonlyArray1<'py, f64>,
    q: PyReadonlyArray1<'py, f64>,
    model: &str,
    threads: Option<i64>,
    repeat: usize,
) -> PyResult<Vec<f64>> {
    let (variant, threads) = (variant(model)?, thread_count(threads)?);
    let inputs = inputs(&l_ce, &l_mtc, &dot_l_mtc, &q)?;
    let m: Muscle = *params.muscle();
    let mut cols = Columns::new(inputs.checked_len().map_err(hill_error)?);
    py.detach(|| {
        (0..repeat)
            .map(|_| {
                let start = Instant::now();
                run(&m, variant, &inputs, &mut cols, threads)?;
                Ok(start.elapsed().as_secs_f64())
            })
            .collect::<Result<Vec<f64>, BatchError>>()
    })
    .map_err(|e| batch_error(py, e))
}
