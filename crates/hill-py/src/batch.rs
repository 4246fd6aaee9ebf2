//! Equilibrium solve, flat-column helpers and the bench hook of the batch.
//!
//! `hill.evaluate` itself lives in `evaluate.rs`; these functions take 1-D contiguous
//! float64 arrays of equal length and release the GIL while computing.

use std::time::Instant;

use hill_core::Muscle;
use hill_core::batch::BatchError;
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;

use crate::errors::{each_state, hill_error, state_error};
use crate::evaluate::{Dest, Selection, Src, fill};
use crate::params::Params;
use crate::threads::thread_count;

/// Borrow a 1-D array as a contiguous slice; `name` labels it in the error.
pub(crate) fn slice<'a>(name: &str, a: &'a PyReadonlyArray1<'_, f64>) -> PyResult<&'a [f64]> {
    a.as_slice().map_err(|_| hill_error(format!("{name} must be a C-contiguous 1-D float64 array")))
}

/// Borrow equally long 1-D contiguous columns; `names` label them in errors.
pub(crate) fn columns<'a, const N: usize>(
    names: [&str; N],
    arrays: [&'a PyReadonlyArray1<'_, f64>; N],
) -> PyResult<([&'a [f64]; N], usize)> {
    let mut out = [&[][..]; N];
    for (k, (name, a)) in names.into_iter().zip(arrays).enumerate() {
        out[k] = slice(name, a)?;
        if out[k].len() != out[0].len() {
            let (len, n, first) = (out[k].len(), out[0].len(), names[0]);
            return Err(hill_error(format!(
                "column {name} has {len} entries, expected {n} (as {first})"
            )));
        }
    }
    Ok((out, out[0].len()))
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
    let ([l_mtc, q], n) = columns(["l_mtc", "q"], [&l_mtc, &q])?;
    let m = *params.muscle();
    let mut out = vec![0.0; n];
    each_state(py, n, |i| {
        out[i] = m.equilibrium_l_ce(l_mtc[i], q[i])?;
        Ok(())
    })?;
    Ok(PyArray1::from_vec(py, out))
}

/// Time the Rust side of hill.evaluate alone (no Python): seconds per run, `repeat` runs
/// over the given flat arrays, only `outputs` kept. The output columns are allocated once
/// (`fresh = False`) or, as hill.evaluate does, anew in every run (`fresh = True`: the
/// first writes then pay the page faults of fresh memory).
///
/// For benches/python_bench.py: the work hill.evaluate does, without its conversions.
#[pyfunction]
#[pyo3(signature = (params, l_ce, l_mtc, dot_l_mtc, q, variant = "haeufle2014", threads = None, repeat = 5, outputs = None, fresh = false))]
#[allow(clippy::too_many_arguments)]
pub fn _bench_batch<'py>(
    py: Python<'py>,
    params: PyRef<'py, Params>,
    l_ce: PyReadonlyArray1<'py, f64>,
    l_mtc: PyReadonlyArray1<'py, f64>,
    dot_l_mtc: PyReadonlyArray1<'py, f64>,
    q: PyReadonlyArray1<'py, f64>,
    variant: &str,
    threads: Option<&Bound<'py, PyAny>>,
    repeat: usize,
    outputs: Option<&Bound<'py, PyAny>>,
    fresh: bool,
) -> PyResult<Vec<f64>> {
    let (variant, threads, sel) =
        (crate::names::variant(variant)?, thread_count(threads)?, Selection::parse(outputs)?);
    let src = [
        Src::Slice(slice("l_ce", &l_ce)?),
        Src::Slice(slice("l_mtc", &l_mtc)?),
        Src::Slice(slice("dot_l_mtc", &dot_l_mtc)?),
        Src::Slice(slice("q", &q)?),
    ];
    let n = l_ce.len()?;
    let m: Muscle = *params.muscle();
    let (mut real, [mut branch, mut flags]) = sel.columns(n);
    py.detach(|| {
        (0..repeat)
            .map(|_| {
                let start = Instant::now();
                if fresh {
                    (real, [branch, flags]) = sel.columns(n);
                }
                let mut dest = Dest::select(sel, &mut real, &mut branch, &mut flags);
                fill(&m, variant, &src, n, &mut dest, threads, false)?;
                Ok(start.elapsed().as_secs_f64())
            })
            .collect::<Result<Vec<f64>, BatchError>>()
    })
    .map_err(|e| match e {
        BatchError::State { index, error } => state_error(index, error, false),
        other => hill_error(other),
    })
}
