//! `hill._hill.sweep_arm_flat`: many arm runs in parallel, one summary row per run;
//! `hill._hill.read_grid`: the runs of a sweep grid file (as `hill sweep --grid` reads it).

use hill_core::arm::Metric;
use hill_core::{ArmScenario, Tolerances, sweep};
use std::path::PathBuf;

use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pyo3::types::PyList;

use crate::errors::{grid_error, hill_error};
use crate::scenario::resolve;

/// Build one scenario per run from `base` and the named columns.
fn scenarios(
    base: &ArmScenario,
    names: &[String],
    columns: &[&[f64]],
) -> PyResult<Vec<ArmScenario>> {
    let n = columns.first().map_or(0, |c| c.len());
    if n == 0 {
        return Err(hill_error(
            "empty sweep: no runs (give at least one parameter with at least one value)",
        ));
    }
    for (name, col) in names.iter().zip(columns) {
        if col.len() != n {
            return Err(hill_error(format!(
                "ragged sweep: column {name} has {} values, the first column {n}",
                col.len()
            )));
        }
        let mut probe = *base;
        if probe.set(name, 0.0).is_err() {
            let valid: Vec<String> = ArmScenario::names().map(|v| v.to_string()).collect();
            let hint = hill_io::closest(name, valid.iter().map(String::as_str))
                .map_or(String::new(), |c| format!("; did you mean '{c}'?"));
            return Err(hill_error(format!("unknown sweep parameter '{name}'{hint}")));
        }
    }
    Ok((0..n)
        .map(|i| {
            let mut s = *base;
            for (name, col) in names.iter().zip(columns) {
                // Every name was checked above.
                let _ = s.set(name, col[i]);
            }
            s
        })
        .collect())
}

/// Run the arm scenario once per row of ``columns`` (use ``hill.sweep_arm`` instead).
///
/// The columns are named by ``names``; ``threads`` as for ``hill.sweep_arm``. The
/// tolerances are checked before any run. Returns a dict: ``model`` and ``error`` as lists
/// of str (``""`` for a successful run), the summary metrics as float64 (NaN where a run
/// failed or never reached the target), int64 (-1 where a run failed) and, for the
/// ``*_flags`` columns, uint8 bit sets (0 where a run failed).
#[pyfunction]
#[pyo3(signature = (names, columns, variant, threads, rtol, atol, scenario = None))]
#[allow(clippy::too_many_arguments)]
pub fn sweep_arm_flat<'py>(
    py: Python<'py>,
    names: Vec<String>,
    columns: Vec<PyReadonlyArray1<'py, f64>>,
    variant: &str,
    threads: Option<&Bound<'py, PyAny>>,
    rtol: f64,
    atol: f64,
    scenario: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let v = crate::names::variant(variant)?;
    let threads = crate::threads::thread_count(threads)?;
    let tol = Tolerances { rtol, atol };
    tol.validate().map_err(hill_error)?;
    let base = resolve(py, scenario)?;
    let cols: Vec<Vec<f64>> =
        columns.iter().map(|c| c.as_array().iter().copied().collect()).collect();
    let slices: Vec<&[f64]> = cols.iter().map(Vec::as_slice).collect();
    let runs = scenarios(&base, &names, &slices)?;
    let rows = py.detach(|| sweep::sweep_parallel(&runs, v, tol, threads));
    summary_columns(py, v.name(), &rows)
}

/// One NumPy array per parameter.
type Columns<'py> = Vec<Bound<'py, PyArray1<f64>>>;

/// Read a sweep grid file (``.toml`` axes or ``.csv`` rows) as ``hill sweep --grid`` does.
///
/// Parameters
/// ----------
/// path : str or os.PathLike
///     The grid file: a TOML file of axes (their cartesian product, the last axis
///     varying fastest) or a CSV file with one run per row.
///
/// Returns
/// -------
/// names : list of str
///     The parameter names, as ``hill.sweep_arm`` takes them.
/// columns : list of numpy.ndarray
///     One float64 array of values per name, in run order.
///
/// Raises
/// ------
/// OSError
///     The file cannot be read (``FileNotFoundError`` if it does not exist).
/// HillError
///     A bad grid (unknown names, wrong types, ragged rows), with the file and line.
///
/// Examples
/// --------
/// >>> import pathlib, tempfile, hill
/// >>> path = pathlib.Path(tempfile.mkdtemp()) / "grid.toml"
/// >>> _ = path.write_text("q_flex = [0.5, 0.7]\nI = [0.04, 0.05, 0.06]\n")
/// >>> names, columns = hill._hill.read_grid(path)
/// >>> names, [c.tolist() for c in columns][0]
/// (['q_flex', 'I'], [0.5, 0.5, 0.5, 0.7, 0.7, 0.7])
#[pyfunction]
pub fn read_grid(py: Python<'_>, path: PathBuf) -> PyResult<(Vec<String>, Columns<'_>)> {
    let grid = hill_io::load_grid(&path).map_err(|e| grid_error(&e))?;
    let columns = grid.columns().into_iter().map(|c| c.into_pyarray(py)).collect();
    Ok((grid.names().to_vec(), columns))
}

/// Transpose the rows into the dict of arrays described on [`sweep_arm_flat`].
fn summary_columns<'py>(
    py: Python<'py>,
    model: &str,
    rows: &[Result<hill_core::Summary, hill_core::arm::SimulationError>],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("model", PyList::new(py, vec![model; rows.len()])?)?;
    for (k, key) in hill_core::Summary::KEYS.into_iter().enumerate() {
        let metric = |r: &Result<hill_core::Summary, _>| r.as_ref().ok().map(|s| s.metrics()[k].1);
        if hill_core::Summary::is_flags(k) {
            // The flag bits per run, as MtcResult.flags (0 for a failed run).
            let col: Vec<u8> = rows
                .iter()
                .map(|r| match metric(r) {
                    Some(Metric::Flags(f)) => f.bits(),
                    _ => 0,
                })
                .collect();
            d.set_item(key, col.into_pyarray(py))?;
        } else if !hill_core::Summary::is_count(k) {
            let col: Vec<f64> = rows
                .iter()
                .map(|r| match metric(r) {
                    Some(Metric::Real(x)) => x,
                    _ => f64::NAN,
                })
                .collect();
            d.set_item(key, col.into_pyarray(py))?;
        } else {
            let col: Vec<i64> = rows
                .iter()
                .map(|r| match metric(r) {
                    Some(Metric::Count(n)) => n as i64,
                    _ => -1,
                })
                .collect();
            d.set_item(key, col.into_pyarray(py))?;
        }
    }
    let errors: Vec<String> =
        rows.iter().map(|r| r.as_ref().err().map_or(String::new(), |e| e.to_string())).collect();
    d.set_item("error", errors)?;
    Ok(d)
}
