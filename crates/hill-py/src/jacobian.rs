//! Exact derivatives for Python: `hill.evaluate(..., jacobian=True)`, `hill.residual` and
//! the `KINK_*` constants. Translation only: flat float64 columns → hill-core's
//! `Muscle::evaluate_with_jacobian` / `Muscle::residual` → new arrays (rows of 4 or 5
//! partials, C order), with the GIL released while computing.

use hill_core::contraction::{Branch, MtcOutput};
use hill_core::{Kinks, MtcJacobian, ResidualInput};
use hill_core::{MtcInput, Muscle};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

use crate::batch::columns;
use crate::errors::{each_state, hill_error};
use crate::params::Params;

/// Values and Jacobian rows of `n` states, filled by the core.
struct Filled {
    real: [Vec<f64>; 7],
    branch: Vec<u8>,
    flags: Vec<u8>,
    rows: [Vec<f64>; 4],
    kinks: Vec<u8>,
}

impl Filled {
    fn new(n: usize) -> Self {
        Filled {
            real: core::array::from_fn(|_| vec![0.0; n]),
            branch: vec![0; n],
            flags: vec![0; n],
            rows: core::array::from_fn(|_| vec![0.0; 4 * n]),
            kinks: vec![0; n],
        }
    }

    fn set(&mut self, i: usize, o: &MtcOutput, j: &MtcJacobian) {
        let values = [o.dot_l_ce, o.f_mtc, o.f_see, o.f_pee, o.f_isom, o.f_ce, o.f_sde];
        for (col, v) in self.real.iter_mut().zip(values) {
            col[i] = v;
        }
        self.branch[i] = u8::from(o.branch == Branch::Eccentric);
        self.flags[i] = o.flags.bits();
        for (col, row) in self.rows.iter_mut().zip([j.d_dot_l_ce, j.d_f_mtc, j.d_f_see, j.d_f_ce]) {
            col[4 * i..4 * i + 4].copy_from_slice(&row);
        }
        self.kinks[i] = j.kinks.bits();
    }
}

fn matrix(py: Python<'_>, data: Vec<f64>, width: usize) -> PyResult<Bound<'_, PyAny>> {
    let n = data.len() / width;
    let a = Array2::from_shape_vec((n, width), data).map_err(hill_error)?;
    Ok(a.into_pyarray(py).into_any())
}

/// Evaluate and differentiate the MTC at flat, equally long float64 arrays (use
/// hill.evaluate(..., jacobian=True) instead).
///
/// Returns (dot_l_ce, f_mtc, f_see, f_pee, f_isom, f_ce, f_sde, branch, flags, d_dot_l_ce,
/// d_f_mtc, d_f_see, d_f_ce, kinks): the values as evaluate_flat, then four (n, 4) float64
/// arrays of partials with respect to (l_ce, l_mtc, dot_l_mtc, q) and the uint8 KINK_* bits.
#[pyfunction]
#[pyo3(signature = (params, l_ce, l_mtc, dot_l_mtc, q, variant = "haeufle2014"))]
pub fn evaluate_jacobian_flat<'py>(
    py: Python<'py>,
    params: PyRef<'py, Params>,
    l_ce: PyReadonlyArray1<'py, f64>,
    l_mtc: PyReadonlyArray1<'py, f64>,
    dot_l_mtc: PyReadonlyArray1<'py, f64>,
    q: PyReadonlyArray1<'py, f64>,
    variant: &str,
) -> PyResult<Bound<'py, PyTuple>> {
    let variant = crate::names::variant(variant)?;
    let names = ["l_ce", "l_mtc", "dot_l_mtc", "q"];
    let ([l_ce, l_mtc, dot_l_mtc, q], n) = columns(names, [&l_ce, &l_mtc, &dot_l_mtc, &q])?;
    let m: Muscle = *params.muscle();
    let mut f = Filled::new(n);
    each_state(py, n, |i| {
        let input = MtcInput { l_ce: l_ce[i], l_mtc: l_mtc[i], dot_l_mtc: dot_l_mtc[i], q: q[i] };
        let (o, j) = m.evaluate_with_jacobian(variant, &input)?;
        f.set(i, &o, &j);
        Ok(())
    })?;
    let Filled { real, branch, flags, rows, kinks } = f;
    let mut items: Vec<Bound<'py, PyAny>> =
        real.into_iter().map(|c| PyArray1::from_vec(py, c).into_any()).collect();
    items.push(PyArray1::from_vec(py, branch).into_any());
    items.push(PyArray1::from_vec(py, flags).into_any());
    for row in rows {
        items.push(matrix(py, row, 4)?);
    }
    items.push(PyArray1::from_vec(py, kinks).into_any());
    PyTuple::new(py, items)
}

/// Evaluate the force-balance residual R = F_SEE + F_SDE - F_CE - F_PEE (N) at flat,
/// equally long float64 arrays (use hill.residual instead).
///
/// Returns (value (n,), gradient (n, 5) with respect to (l_ce, dot_l_ce, l_mtc,
/// dot_l_mtc, q), branch (uint8), kinks (uint8)).
#[pyfunction]
#[pyo3(signature = (params, l_ce, dot_l_ce, l_mtc, dot_l_mtc, q, variant = "haeufle2014"))]
#[allow(clippy::too_many_arguments)]
pub fn residual_flat<'py>(
    py: Python<'py>,
    params: PyRef<'py, Params>,
    l_ce: PyReadonlyArray1<'py, f64>,
    dot_l_ce: PyReadonlyArray1<'py, f64>,
    l_mtc: PyReadonlyArray1<'py, f64>,
    dot_l_mtc: PyReadonlyArray1<'py, f64>,
    q: PyReadonlyArray1<'py, f64>,
    variant: &str,
) -> PyResult<Bound<'py, PyTuple>> {
    let variant = crate::names::variant(variant)?;
    let names = ["l_ce", "dot_l_ce", "l_mtc", "dot_l_mtc", "q"];
    let ([l_ce, v, l_mtc, dot_l_mtc, q], n) =
        columns(names, [&l_ce, &dot_l_ce, &l_mtc, &dot_l_mtc, &q])?;
    let m: Muscle = *params.muscle();
    let (mut value, mut grad) = (vec![0.0; n], vec![0.0; 5 * n]);
    let (mut branch, mut kinks) = (vec![0u8; n], vec![0u8; n]);
    each_state(py, n, |i| {
        let input = ResidualInput {
            l_ce: l_ce[i],
            dot_l_ce: v[i],
            l_mtc: l_mtc[i],
            dot_l_mtc: dot_l_mtc[i],
            q: q[i],
        };
        let r = m.residual(variant, &input)?;
        value[i] = r.value;
        grad[5 * i..5 * i + 5].copy_from_slice(&r.gradient);
        branch[i] = u8::from(r.branch == Branch::Eccentric);
        kinks[i] = r.kinks.bits();
        Ok(())
    })?;
    let items = [
        PyArray1::from_vec(py, value).into_any(),
        matrix(py, grad, 5)?,
        PyArray1::from_vec(py, branch).into_any(),
        PyArray1::from_vec(py, kinks).into_any(),
    ];
    PyTuple::new(py, items)
}

/// `ArmModel.jac`: the (dim, dim) Jacobian of the arm's right-hand side.
pub fn arm_jacobian<'py>(
    py: Python<'py>,
    model: &hill_core::ArmModel,
    t: f64,
    y: &[f64],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let dim = model.dim();
    let mut jac = vec![0.0; dim * dim];
    model.jacobian(t, y, &mut jac).map_err(|e| hill_error(format!("jac at t = {t} s: {e}")))?;
    Ok(Array2::from_shape_vec((dim, dim), jac).map_err(hill_error)?.into_pyarray(py))
}

/// `ArmModel.jac_u`: the (dim, 2) sensitivities of the right-hand side to the stimulations.
pub fn arm_stimulation_jacobian<'py>(
    py: Python<'py>,
    model: &hill_core::ArmModel,
    t: f64,
    y: &[f64],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let dim = model.dim();
    let mut out = vec![0.0; 2 * dim];
    model
        .stimulation_jacobian(t, y, &mut out)
        .map_err(|e| hill_error(format!("jac_u at t = {t} s: {e}")))?;
    Ok(Array2::from_shape_vec((dim, 2), out).map_err(hill_error)?.into_pyarray(py))
}

/// Return the names of the kinks set in a ``kinks`` value.
///
/// Parameters
/// ----------
/// bits : int
///     A value of ``MtcResult.kinks`` (``KINK_*`` bits), in 0..255.
///
/// Returns
/// -------
/// list of str
///     The lower-case names of the set bits, lowest bit first.
///
/// Raises
/// ------
/// HillError
///     ``bits`` outside 0..255.
/// TypeError
///     ``bits`` is not an integer.
///
/// Examples
/// --------
/// >>> import hill
/// >>> hill.kink_names(0)
/// []
/// >>> hill.kink_names(hill.KINK_PEE_SLACK | hill.KINK_SEE_SLACK)
/// ['pee_slack', 'see_slack']
#[pyfunction]
pub fn kink_names(bits: &Bound<'_, PyAny>) -> PyResult<Vec<&'static str>> {
    let bits = crate::flag_bits(bits)?;
    Ok(Kinks::from_bits_truncate(bits).names().collect())
}

/// Add this file's functions and the `KINK_*` constants (and `KINK_TOLERANCE`) to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(evaluate_jacobian_flat, m)?)?;
    m.add_function(wrap_pyfunction!(residual_flat, m)?)?;
    m.add_function(wrap_pyfunction!(kink_names, m)?)?;
    for bit in [1u8, 2, 4, 8, 16] {
        if let Some(name) = Kinks::from_bits_truncate(bit).names().next() {
            m.add(format!("KINK_{}", name.to_uppercase()).as_str(), bit)?;
        }
    }
    m.add("KINK_TOLERANCE", hill_core::KINK_TOLERANCE)?;
    m.add("JACOBIAN_WRT", PyTuple::new(m.py(), MtcJacobian::WRT)?)?;
    m.add("RESIDUAL_WRT", PyTuple::new(m.py(), hill_core::Residual::WRT)?)?;
    Ok(())
}
