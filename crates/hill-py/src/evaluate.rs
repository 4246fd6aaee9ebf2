//! `hill.evaluate`'s Rust side: inputs, requested outputs, error mode and the result.
//!
//! The fast path takes the common call of a simulator — 1-D C-contiguous float64 arrays
//! of one length, or Python floats broadcast against them — straight to hill-core's
//! batch without any NumPy-level reshaping, and builds an [`MtcResult`] holding only the
//! requested columns. Every other input (N-d shapes, broadcasting arrays, other dtypes,
//! strided views) returns `None`, and `hill/__init__.py` feeds it here chunk by chunk
//! as 1-D float64 pieces, so no broadcast input is ever materialised in full.
//!
//! Only the outputs asked for are computed into columns and returned: [`run_block`] hands
//! hill-core's selected batch the requested columns alone. With `errors="nan"` an invalid
//! state gets NaN outputs and the [`INVALID_INPUT`] flag; the rest of its block is then
//! evaluated state by state with the scalar `Muscle::evaluate` (no model maths here).

use hill_core::batch::{self, BatchError, Inputs, Selected};
use hill_core::contraction::{Branch, MtcInput, MtcOutput};
use hill_core::{HillError as CoreError, ModelVariant, Muscle};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::exceptions::{PyAttributeError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyInt, PyString, PyTuple};

use crate::batch::variant;
use crate::errors::{hill_error, state_error};
use crate::params::Params;
use crate::threads::thread_count;

/// Flag bit of a state that `errors="nan"` replaced by NaN (a bit hill-core's `Flags` leaves free).
pub const INVALID_INPUT: u8 = 0x80;

/// Output names, in `MtcResult.FIELDS` order: seven real columns, then branch and flags.
pub const NAMES: [&str; 9] =
    ["dot_l_ce", "f_mtc", "f_see", "f_pee", "f_isom", "f_ce", "f_sde", "branch", "flags"];

/// The derivative outputs of `evaluate(..., jacobian=True)`, in `MtcResult.JACOBIAN_FIELDS`
/// order: rows of 4 partials of `l̇_CE`, `F_MTC`, `F_SEE`, `F_CE`, then the kink bits.
pub const JACOBIAN_NAMES: [&str; 5] = ["d_dot_l_ce", "d_f_mtc", "d_f_see", "d_f_ce", "kinks"];

/// States per thread in one block (a broadcast input value is copied this many times).
const BLOCK: usize = 1 << 16;

/// Below this many states the GIL is kept: releasing it costs more than the work.
const DETACH_MIN: usize = 512;

/// The requested outputs, as a bit per entry of [`NAMES`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Selection(u16);

impl Selection {
    /// Every output.
    pub const ALL: Selection = Selection((1 << NAMES.len()) - 1);

    /// Return whether output `k` (index into [`NAMES`]) is requested.
    pub fn has(self, k: usize) -> bool {
        self.0 & (1 << k) != 0
    }

    /// Zeroed output columns for `n` states: the seven real ones and `[branch, flags]`,
    /// each of length `n` if requested, empty otherwise.
    pub fn columns(self, n: usize) -> (Vec<Vec<f64>>, [Vec<u8>; 2]) {
        let size = |k: usize| if self.has(k) { n } else { 0 };
        ((0..7).map(|k| vec![0.0; size(k)]).collect(), [7, 8].map(|k| vec![0u8; size(k)]))
    }

    /// Parse `outputs=`: `None` (all), one name, or an iterable of names (any case).
    pub fn parse(outputs: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let Some(outputs) = outputs.filter(|o| !o.is_none()) else {
            return Ok(Selection::ALL);
        };
        let mut bits = 0u16;
        let mut add = |name: &Bound<'_, PyAny>| -> PyResult<()> {
            let s = name.cast::<PyString>().map_err(|_| {
                PyTypeError::new_err("outputs must be None, an output name or a sequence of names")
            })?;
            let s = s.to_str()?;
            match NAMES.iter().position(|n| n.eq_ignore_ascii_case(s)) {
                Some(k) => {
                    bits |= 1 << k;
                    Ok(())
                }
                None => Err(hill_error(format!(
                    "unknown output '{s}': expected some of {}",
                    NAMES.join(", ")
                ))),
            }
        };
        if outputs.is_instance_of::<PyString>() {
            add(outputs)?;
        } else {
            for name in outputs.try_iter()? {
                add(&name?)?;
            }
        }
        if bits == 0 {
            return Err(hill_error(format!(
                "outputs is empty: name at least one of {}",
                NAMES.join(", ")
            )));
        }
        Ok(Selection(bits))
    }
}

/// Parse `errors=`: `"raise"` (false) or `"nan"` (true).
pub fn nan_mode(errors: &str) -> PyResult<bool> {
    match errors {
        "raise" => Ok(false),
        "nan" => Ok(true),
        other => Err(hill_error(format!("unknown errors = '{other}': expected 'raise' or 'nan'"))),
    }
}

/// One input column: a slice, or one value for every state.
#[derive(Debug, Clone, Copy)]
pub enum Src<'a> {
    /// One value per state.
    Slice(&'a [f64]),
    /// The same value for every state.
    Value(f64),
}

/// Destination columns: hill-core's [`Selected`], `None` where the output was not requested.
#[derive(Debug, Default)]
pub struct Dest<'a>(Selected<'a>);

impl<'a> Dest<'a> {
    /// Borrow the selected columns of owned buffers (seven real, branch, flags).
    pub fn select(
        sel: Selection,
        real: &'a mut [Vec<f64>],
        branch: &'a mut [u8],
        flags: &'a mut [u8],
    ) -> Self {
        let mut it =
            real.iter_mut().enumerate().map(|(k, v)| sel.has(k).then_some(v.as_mut_slice()));
        let mut next = || it.next().flatten();
        Dest(Selected {
            dot_l_ce: next(),
            f_mtc: next(),
            f_see: next(),
            f_pee: next(),
            f_isom: next(),
            f_ce: next(),
            f_sde: next(),
            branch: sel.has(7).then_some(branch),
            flags: sel.has(8).then_some(flags),
        })
    }

    /// Write state `i` (a scalar result, or NaN + [`INVALID_INPUT`] for an error).
    fn set(&mut self, i: usize, o: Result<MtcOutput, CoreError>) {
        let (real, branch, flags) = match o {
            Ok(o) => (
                [o.dot_l_ce, o.f_mtc, o.f_see, o.f_pee, o.f_isom, o.f_ce, o.f_sde],
                u8::from(o.branch == Branch::Eccentric),
                o.flags.bits(),
            ),
            Err(_) => ([f64::NAN; 7], 0, INVALID_INPUT),
        };
        let d = &mut self.0;
        let cols = [&mut d.dot_l_ce, &mut d.f_mtc, &mut d.f_see, &mut d.f_pee, &mut d.f_isom];
        for (col, x) in cols.into_iter().chain([&mut d.f_ce, &mut d.f_sde]).zip(real) {
            if let Some(col) = col {
                col[i] = x;
            }
        }
        for (col, x) in [(&mut d.branch, branch), (&mut d.flags, flags)] {
            if let Some(col) = col {
                col[i] = x;
            }
        }
    }
}

/// Evaluate states `r.0..r.1` into the requested columns of `dest` only (hill-core's
/// selected batch: the unrequested outputs are neither computed into columns nor stored).
fn run_block(
    m: &Muscle,
    variant: ModelVariant,
    inputs: &Inputs<'_>,
    dest: &mut Dest<'_>,
    r: (usize, usize),
    threads: usize,
) -> Result<(), BatchError> {
    let out = dest.0.rows(r.0, r.1 - r.0);
    batch::evaluate_selected_parallel(m, variant, inputs, out, threads)
}

/// Evaluate `n` states of `src` into `dest`, in blocks, on `threads` threads.
///
/// # Errors
/// The lowest failing state (its index in `0..n`) unless `nan`; with `nan` never.
pub fn fill(
    m: &Muscle,
    variant: ModelVariant,
    src: &[Src<'_>; 4],
    n: usize,
    dest: &mut Dest<'_>,
    threads: usize,
    nan: bool,
) -> Result<(), BatchError> {
    let block = (BLOCK * threads).min(n);
    // Broadcast values: one block of copies each (Vec::new() for slices).
    let values: Vec<Vec<f64>> = src
        .iter()
        .map(|s| match *s {
            Src::Value(x) => vec![x; block],
            Src::Slice(_) => Vec::new(),
        })
        .collect();
    let col = |k: usize, a: usize, b: usize| -> &[f64] {
        match src[k] {
            Src::Slice(s) => &s[a..b],
            Src::Value(_) => &values[k][..b - a],
        }
    };
    let mut start = 0;
    while start < n {
        let end = (start + block).min(n);
        let inputs = Inputs {
            l_ce: col(0, start, end),
            l_mtc: col(1, start, end),
            dot_l_mtc: col(2, start, end),
            q: col(3, start, end),
        };
        match run_block(m, variant, &inputs, dest, (start, end), threads) {
            Ok(()) => {}
            Err(BatchError::State { index, .. }) if nan => {
                // States before `index` are written; the rest of the block state by state.
                for i in start + index..end {
                    let j = i - start;
                    let x = MtcInput {
                        l_ce: inputs.l_ce[j],
                        l_mtc: inputs.l_mtc[j],
                        dot_l_mtc: inputs.dot_l_mtc[j],
                        q: inputs.q[j],
                    };
                    dest.set(i, m.evaluate(variant, &x));
                }
            }
            Err(BatchError::State { index, error }) => {
                return Err(BatchError::State { index: start + index, error });
            }
            Err(other) => return Err(other),
        }
        start = end;
    }
    Ok(())
}

/// Return the fast-path form of one input, or `None` if `hill/__init__.py` must prepare it.
fn fast_src<'py>(obj: &Bound<'py, PyAny>) -> Option<Result<PyReadonlyArray1<'py, f64>, f64>> {
    if obj.is_exact_instance_of::<PyUntypedArray>() {
        let a = obj.cast::<PyArray1<f64>>().ok()?;
        if !a.is_c_contiguous() {
            return None;
        }
        return a.try_readonly().ok().map(Ok);
    }
    if let Ok(f) = obj.cast::<PyFloat>() {
        return Some(Err(f.value()));
    }
    if obj.is_exact_instance_of::<PyInt>() {
        return obj.extract::<f64>().ok().map(Err);
    }
    None
}

/// The result of `hill.evaluate`: the requested outputs as arrays of the inputs' shape.
///
/// Attributes (SI units): dot_l_ce (m/s, Eq. 19), f_mtc = f_see + f_sde (N), f_see (N,
/// Eq. 14), f_pee (N, Eq. 12), f_isom (1, Eq. 2), f_ce (N, Eq. 3/8), f_sde (N, Eq. 13)
/// as float64; branch (uint8, hill.Branch) and flags (uint8, hill.Flag bits). An output
/// that was not requested (evaluate(..., outputs=...)) raises AttributeError.
#[pyclass(module = "hill", frozen)]
pub struct MtcResult {
    cols: [Option<Py<PyAny>>; 9],
    /// With `jacobian=True`: `JACOBIAN_NAMES` (rows of 4 partials, then the kink bits).
    jac: [Option<Py<PyAny>>; 5],
    model: &'static str,
    shape: Vec<usize>,
}

impl MtcResult {
    fn col<'py>(&self, py: Python<'py>, k: usize) -> PyResult<Bound<'py, PyAny>> {
        match &self.cols[k] {
            Some(a) => Ok(a.bind(py).clone()),
            None => Err(PyAttributeError::new_err(format!(
                "{} was not computed: this result holds only {} (evaluate(..., outputs=...))",
                NAMES[k],
                self.computed().collect::<Vec<_>>().join(", ")
            ))),
        }
    }

    fn computed(&self) -> impl Iterator<Item = &'static str> + '_ {
        NAMES.into_iter().zip(&self.cols).filter(|(_, c)| c.is_some()).map(|(n, _)| n)
    }
}

#[pymethods]
impl MtcResult {
    /// Build from arrays of one shape (for hill/__init__.py's general path).
    #[new]
    #[pyo3(signature = (model, shape, **columns))]
    fn py_new(
        model: &str,
        shape: Vec<usize>,
        columns: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let mut cols: [Option<Py<PyAny>>; 9] = Default::default();
        let mut jac: [Option<Py<PyAny>>; 5] = Default::default();
        for (name, value) in columns.into_iter().flat_map(|d| d.iter()) {
            let name: String = name.extract()?;
            let slot = match NAMES.iter().position(|n| *n == name) {
                Some(k) => &mut cols[k],
                None => match JACOBIAN_NAMES.iter().position(|n| *n == name) {
                    Some(k) => &mut jac[k],
                    None => {
                        let msg = format!("MtcResult() got an unexpected output '{name}'");
                        return Err(PyTypeError::new_err(msg));
                    }
                },
            };
            *slot = Some(value.unbind());
        }
        Ok(MtcResult { cols, jac, model: variant(model)?.name(), shape })
    }

    /// The output names, in order (the attributes a full result has).
    #[classattr]
    #[allow(non_snake_case)]
    fn FIELDS(py: Python<'_>) -> PyResult<Bound<'_, PyTuple>> {
        PyTuple::new(py, NAMES)
    }

    /// The names of the derivative outputs of `evaluate(..., jacobian=True)`.
    #[classattr]
    #[allow(non_snake_case)]
    fn JACOBIAN_FIELDS(py: Python<'_>) -> PyResult<Bound<'_, PyTuple>> {
        PyTuple::new(py, JACOBIAN_NAMES)
    }

    /// ∂(dl_CE/dt)/∂(l_ce, l_mtc, dot_l_mtc, q), shape (..., 4); None without jacobian=True.
    #[getter]
    fn d_dot_l_ce<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyAny>> {
        self.jac[0].as_ref().map(|a| a.bind(py).clone())
    }
    /// ∂F_MTC/∂(l_ce, l_mtc, dot_l_mtc, q), shape (..., 4); None without jacobian=True.
    #[getter]
    fn d_f_mtc<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyAny>> {
        self.jac[1].as_ref().map(|a| a.bind(py).clone())
    }
    /// ∂F_SEE/∂(l_ce, l_mtc, dot_l_mtc, q), shape (..., 4); None without jacobian=True.
    #[getter]
    fn d_f_see<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyAny>> {
        self.jac[2].as_ref().map(|a| a.bind(py).clone())
    }
    /// ∂F_CE/∂(l_ce, l_mtc, dot_l_mtc, q), shape (..., 4); None without jacobian=True.
    #[getter]
    fn d_f_ce<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyAny>> {
        self.jac[3].as_ref().map(|a| a.bind(py).clone())
    }
    /// KINK_* bits per state (uint8: one-sided partials); None without jacobian=True.
    #[getter]
    fn kinks<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyAny>> {
        self.jac[4].as_ref().map(|a| a.bind(py).clone())
    }

    /// dl_CE/dt (m/s), Eq. 19.
    #[getter]
    fn dot_l_ce<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.col(py, 0)
    }
    /// F_MTC = F_SEE + F_SDE (N).
    #[getter]
    fn f_mtc<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.col(py, 1)
    }
    /// F_SEE (N), Eq. 14.
    #[getter]
    fn f_see<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.col(py, 2)
    }
    /// F_PEE (N), Eq. 12.
    #[getter]
    fn f_pee<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.col(py, 3)
    }
    /// F_isom (1), Eq. 2.
    #[getter]
    fn f_isom<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.col(py, 4)
    }
    /// F_CE (N), Eq. 3 / 8.
    #[getter]
    fn f_ce<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.col(py, 5)
    }
    /// F_SDE (N), Eq. 13.
    #[getter]
    fn f_sde<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.col(py, 6)
    }
    /// Branch per state (uint8): 0 concentric, 1 eccentric (see hill.Branch).
    #[getter]
    fn branch<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.col(py, 7)
    }
    /// Flag bits per state (uint8, see hill.Flag and hill.flag_names).
    #[getter]
    fn flags<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.col(py, 8)
    }

    /// The model name ("haeufle2014" or "previous").
    #[getter]
    fn model(&self) -> &'static str {
        self.model
    }

    /// The broadcast shape of the inputs (() for scalars).
    #[getter]
    fn shape<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, &self.shape)
    }

    /// The names of the outputs this result holds.
    #[getter]
    fn outputs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, self.computed().collect::<Vec<_>>())
    }

    /// Return {name: array} for every output this result holds.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let all =
            NAMES.into_iter().zip(&self.cols).chain(JACOBIAN_NAMES.into_iter().zip(&self.jac));
        for (name, col) in all {
            if let Some(a) = col {
                d.set_item(name, a.bind(py))?;
            }
        }
        Ok(d)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        if self.shape.is_empty() {
            let mut parts = Vec::new();
            for (name, col) in NAMES.into_iter().zip(&self.cols) {
                if let Some(a) = col {
                    parts.push(format!("{name}={}", a.bind(py).call_method0("item")?.repr()?));
                }
            }
            return Ok(format!("MtcResult(model='{}', {})", self.model, parts.join(", ")));
        }
        let outputs = self.computed().collect::<Vec<_>>();
        let shape = self.shape(py)?.repr()?;
        if outputs.len() == NAMES.len() {
            Ok(format!("MtcResult(model='{}', shape={shape})", self.model))
        } else {
            let names: Vec<String> = outputs.iter().map(|n| format!("'{n}'")).collect();
            Ok(format!(
                "MtcResult(model='{}', shape={shape}, outputs=({},))",
                self.model,
                names.join(", ")
            ))
        }
    }
}

/// Above this many states a column is handed to NumPy without a copy (`from_vec`);
/// below it, copying is cheaper than the wrapper object `from_vec` creates.
const COPY_MAX: usize = 1024;

/// Return a NumPy array owning `v`'s values (0-d when `zero_d`).
fn array<T: numpy::Element>(py: Python<'_>, v: Vec<T>, zero_d: bool) -> PyResult<Py<PyAny>> {
    let a = if v.len() > COPY_MAX {
        PyArray1::from_vec(py, v).into_any()
    } else {
        PyArray1::from_slice(py, &v).into_any()
    };
    Ok(if zero_d { a.call_method1("reshape", (PyTuple::empty(py),))?.unbind() } else { a.unbind() })
}

/// Evaluate the MTC (fast path of hill.evaluate; use hill.evaluate instead).
///
/// Returns an MtcResult when every input is a 1-D C-contiguous float64 ndarray (all of
/// one length) or a Python float/int, and None when hill.evaluate must prepare them.
#[pyfunction]
#[pyo3(signature = (params, l_ce, l_mtc, dot_l_mtc, q, model = "haeufle2014", threads = None, outputs = None, errors = "raise"))]
#[allow(clippy::too_many_arguments)]
pub fn evaluate<'py>(
    py: Python<'py>,
    params: &Bound<'py, PyAny>,
    l_ce: &Bound<'py, PyAny>,
    l_mtc: &Bound<'py, PyAny>,
    dot_l_mtc: &Bound<'py, PyAny>,
    q: &Bound<'py, PyAny>,
    model: &str,
    threads: Option<&Bound<'py, PyAny>>,
    outputs: Option<&Bound<'py, PyAny>>,
    errors: &str,
) -> PyResult<Option<MtcResult>> {
    let params = params.cast::<Params>().map_err(|_| {
        PyTypeError::new_err(format!(
            "params must be a hill.Params, got {}",
            params.get_type().name().map_or_else(|_| "?".to_string(), |n| n.to_string())
        ))
    })?;
    let (v, threads, sel, nan) =
        (variant(model)?, thread_count(threads)?, Selection::parse(outputs)?, nan_mode(errors)?);
    let mut held = Vec::with_capacity(4);
    for obj in [l_ce, l_mtc, dot_l_mtc, q] {
        match fast_src(obj) {
            Some(s) => held.push(s),
            None => return Ok(None),
        }
    }
    let mut len = None;
    for a in held.iter().flatten() {
        let n = a.len();
        if len.is_some_and(|l| l != n) {
            return Ok(None); // different lengths: broadcasting rules decide
        }
        len = Some(n);
    }
    let zero_d = len.is_none();
    let n = len.unwrap_or(1);
    let src: Vec<Src<'_>> = held
        .iter()
        .map(|s| match s {
            Ok(a) => a.as_slice().map(Src::Slice),
            Err(x) => Ok(Src::Value(*x)),
        })
        .collect::<Result<_, _>>()
        .map_err(|_| hill_error("input is not contiguous"))?;
    let src: [Src<'_>; 4] = [src[0], src[1], src[2], src[3]];
    let (mut real, [mut branch, mut flags]) = sel.columns(n);
    let m = *params.get().muscle();
    let result = {
        let mut dest = Dest::select(sel, &mut real, &mut branch, &mut flags);
        if n >= DETACH_MIN {
            py.detach(|| fill(&m, v, &src, n, &mut dest, threads, nan))
        } else {
            fill(&m, v, &src, n, &mut dest, threads, nan)
        }
    };
    match result {
        Ok(()) => {}
        Err(BatchError::State { index, error }) => {
            return Err(state_error(py, index, error, zero_d));
        }
        Err(other) => return Err(hill_error(other)),
    }
    let mut cols: [Option<Py<PyAny>>; 9] = Default::default();
    for (k, v) in real.into_iter().enumerate().filter(|&(k, _)| sel.has(k)) {
        cols[k] = Some(array(py, v, zero_d)?);
    }
    for (k, v) in [(7, branch), (8, flags)].into_iter().filter(|&(k, _)| sel.has(k)) {
        cols[k] = Some(array(py, v, zero_d)?);
    }
    let shape = if zero_d { Vec::new() } else { vec![n] };
    Ok(Some(MtcResult { cols, jac: Default::default(), model: v.name(), shape }))
}
