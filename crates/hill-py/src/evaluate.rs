//! `hill.evaluate`'s Rust side: inputs, requested outputs, output buffers, error mode
//! and the result.
//!
//! The fast path takes the common call of a simulator — 1-D C-contiguous float64 arrays
//! of one length, or Python floats broadcast against them — straight to hill-core's
//! batch without any NumPy-level reshaping, and builds an [`MtcResult`] holding only the
//! requested columns. Every other input (N-d shapes, broadcasting arrays, other dtypes,
//! strided views) returns `None`, and `hill/__init__.py` feeds it here chunk by chunk
//! as 1-D float64 pieces, so no broadcast input is ever materialised in full.
//!
//! Only the outputs asked for are computed into columns and returned: [`run_block`] hands
//! hill-core's selected batch the requested columns alone. They are new arrays, or the
//! caller's `out=` arrays, which the batch writes into directly (borrowed mutably for the
//! call: an `out` array that overlaps an input or another output is refused by NumPy's
//! borrow checker, and `hill/__init__.py` checks that first with a clearer message). With
//! `errors="nan"` an invalid state gets NaN outputs and the [`INVALID_INPUT`] flag; the
//! rest of its block is then evaluated state by state with the scalar `Muscle::evaluate`
//! (no model maths here).

use hill_core::batch::{self, BatchError, Inputs, Selected};
use hill_core::contraction::{Branch, MtcInput, MtcOutput};
use hill_core::{HillError as CoreError, ModelVariant, Muscle};
use numpy::{
    PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadwriteArray1, PyUntypedArray,
    PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyAttributeError, PyTypeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyInt, PyString, PyTuple};

use crate::errors::{deprecated, hill_error, state_error};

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
        let real = core::array::from_fn(|_| it.next().flatten());
        Dest::from_slices(real, sel.has(7).then_some(branch), sel.has(8).then_some(flags))
    }

    /// Borrow output columns: the seven real ones in [`NAMES`] order, branch and flags;
    /// `None` for an output that is not computed.
    pub fn from_slices(
        real: [Option<&'a mut [f64]>; 7],
        branch: Option<&'a mut [u8]>,
        flags: Option<&'a mut [u8]>,
    ) -> Self {
        let [dot_l_ce, f_mtc, f_see, f_pee, f_isom, f_ce, f_sde] = real;
        Dest(Selected { dot_l_ce, f_mtc, f_see, f_pee, f_isom, f_ce, f_sde, branch, flags })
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

/// The result of ``hill.evaluate``: the requested outputs with the inputs' broadcast shape.
///
/// Each output is a NumPy array of the broadcast shape, or, when every input was a
/// scalar, a NumPy scalar (``np.float64``, ``np.uint8``), as a ufunc returns. An output
/// that was not requested (``evaluate(..., outputs=...)``) raises ``AttributeError``.
/// Built by ``hill.evaluate``; the constructor is for that function.
///
/// Parameters
/// ----------
/// variant : {"haeufle2014", "previous"}
///     The model variant the outputs come from.
/// shape : tuple of int
///     The broadcast shape of the inputs.
/// **columns : numpy.ndarray or numpy scalar
///     Outputs by name (``MtcResult.FIELDS``, ``MtcResult.JACOBIAN_FIELDS``).
///
/// Attributes
/// ----------
/// dot_l_ce : numpy.ndarray
///     dl_CE/dt (m/s), Eq. 19.
/// f_mtc : numpy.ndarray
///     F_MTC = F_SEE + F_SDE (N), Eq. 1.
/// f_see, f_pee, f_sde : numpy.ndarray
///     Serial elastic (Eq. 14), parallel elastic (Eq. 12) and serial damping (Eq. 13)
///     element forces (N).
/// f_isom : numpy.ndarray
///     Force-length relation F_isom (1), Eq. 2.
/// f_ce : numpy.ndarray
///     Contractile element force (N), Eq. 3 or 8.
/// branch : numpy.ndarray
///     uint8, ``hill.Branch``: 0 concentric, 1 eccentric.
/// flags : numpy.ndarray
///     uint8 bit set of ``hill.Flag`` (``hill.flag_names`` decodes one value).
/// variant : str
///     The model variant.
/// shape : tuple of int
///     The broadcast shape (``()`` for scalar inputs).
/// outputs : tuple of str
///     The names of the outputs this result holds, in ``FIELDS`` order.
///
/// Examples
/// --------
/// >>> import hill
/// >>> out = hill.evaluate(hill.Params.flexor_2014(), [0.09, 0.095], 0.27, 0.1, 0.5)
/// >>> out.shape, out.f_mtc.dtype, out.branch.dtype
/// ((2,), dtype('float64'), dtype('uint8'))
/// >>> bool(((out.f_see + out.f_sde) == out.f_mtc).all())    # Eq. 1
/// True
#[pyclass(module = "hill", frozen)]
pub struct MtcResult {
    cols: [Option<Py<PyAny>>; 9],
    /// With `jacobian=True`: `JACOBIAN_NAMES` (rows of 4 partials, then the kink bits).
    jac: [Option<Py<PyAny>>; 5],
    variant: &'static str,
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
    #[new]
    #[pyo3(signature = (variant, shape, **columns))]
    fn py_new(
        variant: &str,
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
        Ok(MtcResult { cols, jac, variant: crate::names::variant(variant)?.name(), shape })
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

    /// The model variant ("haeufle2014" or "previous").
    #[getter]
    fn variant(&self) -> &'static str {
        self.variant
    }

    /// Deprecated name of ``variant`` (emits a DeprecationWarning).
    #[getter]
    fn model(&self, py: Python<'_>) -> PyResult<&'static str> {
        deprecated(py, "MtcResult", "model", "variant")?;
        Ok(self.variant)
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

    /// Return every output this result holds, by name.
    ///
    /// Returns
    /// -------
    /// dict of str to numpy.ndarray
    ///     ``{name: array}`` for the outputs in ``outputs`` (and the derivatives with
    ///     ``jacobian=True``); the arrays are the result's own, not copies.
    ///
    /// Examples
    /// --------
    /// >>> import hill
    /// >>> out = hill.evaluate(hill.Params.flexor_2014(), 0.09, 0.27, 0.0, 0.5, outputs=("f_mtc", "flags"))
    /// >>> sorted(out.to_dict())
    /// ['f_mtc', 'flags']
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
            return Ok(format!("MtcResult(variant='{}', {})", self.variant, parts.join(", ")));
        }
        let outputs = self.computed().collect::<Vec<_>>();
        let shape = self.shape(py)?.repr()?;
        if outputs.len() == NAMES.len() {
            Ok(format!("MtcResult(variant='{}', shape={shape})", self.variant))
        } else {
            let names: Vec<String> = outputs.iter().map(|n| format!("'{n}'")).collect();
            Ok(format!(
                "MtcResult(variant='{}', shape={shape}, outputs=({},))",
                self.variant,
                names.join(", ")
            ))
        }
    }
}

/// Above this many states a column is handed to NumPy without a copy (`from_vec`);
/// below it, copying is cheaper than the wrapper object `from_vec` creates.
const COPY_MAX: usize = 1024;

/// Return a NumPy array owning `v`'s values, or its one value as a NumPy scalar when
/// `scalar` (the result of scalar inputs, as a ufunc gives).
fn array<T: numpy::Element>(py: Python<'_>, v: Vec<T>, scalar: bool) -> PyResult<Py<PyAny>> {
    let a = if v.len() > COPY_MAX {
        PyArray1::from_vec(py, v).into_any()
    } else {
        PyArray1::from_slice(py, &v).into_any()
    };
    Ok(if scalar { a.get_item(0)?.unbind() } else { a.unbind() })
}

/// The caller's output arrays (`out=`), borrowed mutably for one call.
struct OutArrays<'py> {
    real: [Option<PyReadwriteArray1<'py, f64>>; 7],
    ints: [Option<PyReadwriteArray1<'py, u8>>; 2],
    objects: [Option<Py<PyAny>>; 9],
}

impl<'py> OutArrays<'py> {
    /// Borrow `out[name]` for every selected output: a writeable 1-D C-contiguous array of
    /// `n` entries of the output's dtype (float64, uint8 for branch and flags).
    fn borrow(out: &Bound<'py, PyDict>, sel: Selection, n: usize) -> PyResult<Self> {
        let mut arrays = OutArrays {
            real: Default::default(),
            ints: Default::default(),
            objects: Default::default(),
        };
        for (k, name) in NAMES.iter().enumerate().filter(|&(k, _)| sel.has(k)) {
            let obj = out.get_item(name)?.ok_or_else(|| {
                hill_error(format!("out has no array for the requested output '{name}'"))
            })?;
            let bad = |what: &str| hill_error(format!("out['{name}'] {what}"));
            let len = if k < 7 {
                let a = obj.cast::<PyArray1<f64>>().map_err(|_| bad("must be 1-D float64"))?;
                let rw = a.try_readwrite().map_err(|e| bad(&format!("cannot be written: {e}")))?;
                let len = rw.len();
                arrays.real[k] = Some(rw);
                len
            } else {
                let a = obj.cast::<PyArray1<u8>>().map_err(|_| bad("must be 1-D uint8"))?;
                let rw = a.try_readwrite().map_err(|e| bad(&format!("cannot be written: {e}")))?;
                let len = rw.len();
                arrays.ints[k - 7] = Some(rw);
                len
            };
            if len != n {
                return Err(bad(&format!("has {len} entries, expected {n}")));
            }
            arrays.objects[k] = Some(obj.unbind());
        }
        Ok(arrays)
    }

    /// The borrowed columns as batch destinations.
    fn dest(&mut self) -> PyResult<Dest<'_>> {
        let contiguous = |_| hill_error("out arrays must be C-contiguous");
        let mut real: [Option<&mut [f64]>; 7] = Default::default();
        for (slot, a) in real.iter_mut().zip(self.real.iter_mut()) {
            *slot = a.as_mut().map(|a| a.as_slice_mut().map_err(contiguous)).transpose()?;
        }
        let [branch, flags] = &mut self.ints;
        let branch = branch.as_mut().map(|a| a.as_slice_mut().map_err(contiguous)).transpose()?;
        let flags = flags.as_mut().map(|a| a.as_slice_mut().map_err(contiguous)).transpose()?;
        Ok(Dest::from_slices(real, branch, flags))
    }
}

/// Evaluate the MTC (fast path of ``hill.evaluate``; use ``hill.evaluate`` instead).
///
/// Returns an ``MtcResult`` when every input is a 1-D C-contiguous float64 ndarray (all of
/// one length) or a Python float/int, and ``None`` when ``hill.evaluate`` must prepare
/// them. ``out`` is a dict of 1-D arrays, one per requested output, written in place.
#[pyfunction]
#[pyo3(signature = (params, l_ce, l_mtc, dot_l_mtc, q, variant = "haeufle2014", threads = None, outputs = None, errors = "raise", out = None))]
#[allow(clippy::too_many_arguments)]
pub fn evaluate<'py>(
    py: Python<'py>,
    params: &Bound<'py, PyAny>,
    l_ce: &Bound<'py, PyAny>,
    l_mtc: &Bound<'py, PyAny>,
    dot_l_mtc: &Bound<'py, PyAny>,
    q: &Bound<'py, PyAny>,
    variant: &str,
    threads: Option<&Bound<'py, PyAny>>,
    outputs: Option<&Bound<'py, PyAny>>,
    errors: &str,
    out: Option<&Bound<'py, PyDict>>,
) -> PyResult<Option<MtcResult>> {
    let params = params.cast::<Params>().map_err(|_| {
        PyTypeError::new_err(format!(
            "params must be a hill.Params, got {}",
            params.get_type().name().map_or_else(|_| "?".to_string(), |n| n.to_string())
        ))
    })?;
    let (v, threads, sel, nan) = (
        crate::names::variant(variant)?,
        thread_count(threads)?,
        Selection::parse(outputs)?,
        nan_mode(errors)?,
    );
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
    let m = *params.get().muscle();
    let run = |dest: &mut Dest<'_>| -> PyResult<()> {
        let result = if n >= DETACH_MIN {
            py.detach(|| fill(&m, v, &src, n, dest, threads, nan))
        } else {
            fill(&m, v, &src, n, dest, threads, nan)
        };
        result.map_err(|e| match e {
            BatchError::State { index, error } => state_error(index, error, zero_d),
            other => hill_error(other),
        })
    };
    let shape = if zero_d { Vec::new() } else { vec![n] };
    if let Some(out) = out {
        let mut arrays = OutArrays::borrow(out, sel, n)?;
        run(&mut arrays.dest()?)?;
        let cols = arrays.objects;
        return Ok(Some(MtcResult { cols, jac: Default::default(), variant: v.name(), shape }));
    }
    let (mut real, [mut branch, mut flags]) = sel.columns(n);
    run(&mut Dest::select(sel, &mut real, &mut branch, &mut flags))?;
    let mut cols: [Option<Py<PyAny>>; 9] = Default::default();
    for (k, v) in real.into_iter().enumerate().filter(|&(k, _)| sel.has(k)) {
        cols[k] = Some(array(py, v, zero_d)?);
    }
    for (k, v) in [(7, branch), (8, flags)].into_iter().filter(|&(k, _)| sel.has(k)) {
        cols[k] = Some(array(py, v, zero_d)?);
    }
    Ok(Some(MtcResult { cols, jac: Default::default(), variant: v.name(), shape }))
}
