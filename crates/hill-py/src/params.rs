//! `hill.Params`: one muscle's validated parameter set.

use std::path::PathBuf;

use hill_core::{Muscle, MuscleParams};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::errors::{deprecated, file_error, hill_error};

/// Muscle parameters of the Haeufle et al. (2014) model, validated on construction.
///
/// One muscle-tendon complex by the code names of docs/reference/model.md#muscle-parameters
/// (``F_max``, ``l_CEopt``, ..., ``R_SE``, ``q_0``; see ``Params.NAMES``). Every name left out
/// keeps the 2014 flexor value, so ``Params() == Params.flexor_2014()``; start from the extensor
/// with ``Params.extensor_2014().replace(...)``. Instances are immutable, hashable, picklable and
/// compare equal when every parameter is equal.
///
/// Parameters
/// ----------
/// **kwargs : float
///     Parameter values by code name (SI units, see the attributes). The exponents are
///     ``nu_CElimb_des``, ``nu_CElimb_asc`` and ``nu_PEE`` (the paper's ν); the old
///     spellings ``v_CElimb_des``, ``v_CElimb_asc``, ``v_PEE`` still work for one release
///     and emit a ``DeprecationWarning``.
///
/// Raises
/// ------
/// HillError
///     A value the model rejects (non-finite, or outside its physical range); the
///     message names the parameter, its value and the allowed range.
/// TypeError
///     An unknown name (with the closest valid one) or a value that is not a real number.
///
/// See Also
/// --------
/// ArmScenario : Both muscles and the arm of the paper's scenario.
///
/// Examples
/// --------
/// >>> import hill
/// >>> p = hill.Params.flexor_2014()
/// >>> p.F_max, p.l_CEopt, p.nu_PEE        # the 2014 flexor
/// (1420.0, 0.092, 2.5)
/// >>> stronger = p.replace(F_max=1600.0)
/// >>> stronger == hill.Params(F_max=1600.0), stronger.l_SEE0 == p.l_SEE0
/// (True, True)
/// >>> hill.Params(F_max=-1.0)
/// Traceback (most recent call last):
///     ...
/// hill.HillError: invalid parameter F_max = -1: must be finite and > 0
#[pyclass(module = "hill", frozen)]
#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    muscle: Muscle,
}

impl Params {
    /// Validate `p` into a `Params`.
    pub fn new_checked(p: MuscleParams) -> PyResult<Self> {
        Ok(Params { muscle: p.validate().map_err(hill_error)? })
    }

    /// Return the validated muscle.
    pub fn muscle(&self) -> &Muscle {
        &self.muscle
    }

    /// Return the primary parameters.
    pub fn params(&self) -> &MuscleParams {
        self.muscle.params()
    }

    fn field(&self, name: &str) -> f64 {
        self.params().get(name).unwrap_or(f64::NAN)
    }

    fn preset_diff(&self) -> (&'static str, Vec<(&'static str, f64)>) {
        let p = self.params();
        let diff = |base: MuscleParams| -> Vec<(&'static str, f64)> {
            MuscleParams::NAMES
                .into_iter()
                .filter(|n| base.get(n) != p.get(n))
                .map(|n| (n, p.get(n).unwrap_or(f64::NAN)))
                .collect()
        };
        let flex = diff(MuscleParams::flexor_2014());
        let ext = diff(MuscleParams::extensor_2014());
        if ext.len() < flex.len() { ("extensor_2014", ext) } else { ("flexor_2014", flex) }
    }
}

/// Apply keyword `changes` (code names → numbers) to `p`; a deprecated name
/// (`MuscleParams::DEPRECATED_NAMES`) sets its field and emits a `DeprecationWarning`.
///
/// # Errors
/// `TypeError` for an unknown name or a value that is not a real number.
pub fn apply_muscle_changes(
    py: Python<'_>,
    what: &str,
    p: &mut MuscleParams,
    changes: Option<&Bound<'_, PyDict>>,
) -> PyResult<()> {
    let Some(changes) = changes else {
        return Ok(());
    };
    for (key, value) in changes.iter() {
        let name: String = key.extract()?;
        let Some(slot) = p.get_mut(&name) else {
            return Err(unknown_keyword(py, what, &name, &MuscleParams::NAMES));
        };
        *slot = extract_number(&name, &value)?;
        if let Some((old, new)) = MuscleParams::DEPRECATED_NAMES.iter().find(|(o, _)| *o == name) {
            deprecated(py, what, old, new)?;
        }
    }
    Ok(())
}

/// Extract a real number for parameter `name`, with a `TypeError` naming it otherwise.
pub fn extract_number(name: &str, value: &Bound<'_, PyAny>) -> PyResult<f64> {
    if value.is_instance_of::<pyo3::types::PyBool>() {
        return Err(PyTypeError::new_err(format!("{name} must be a real number, got bool")));
    }
    value.extract::<f64>().map_err(|_| {
        let ty = value.get_type().name().map_or_else(|_| "?".to_owned(), |n| n.to_string());
        PyTypeError::new_err(format!("{name} must be a real number, got {ty}"))
    })
}

/// Return the `TypeError` for an unexpected keyword, with the closest valid name if any.
pub fn unknown_keyword(py: Python<'_>, what: &str, name: &str, valid: &[&str]) -> PyErr {
    let close = py
        .import("difflib")
        .and_then(|m| m.call_method1("get_close_matches", (name, valid.to_vec(), 1)))
        .and_then(|l| l.extract::<Vec<String>>())
        .unwrap_or_default();
    let hint = match close.first() {
        Some(c) => format!("; did you mean '{c}'?"),
        None => format!("; valid names: {}", valid.join(", ")),
    };
    PyTypeError::new_err(format!("{what} got an unexpected keyword argument '{name}'{hint}"))
}

/// Format `x` the way Python's `repr(float)` does for round-trip values.
pub fn py_float(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains('e') && !s.contains("e-") { s.replace('e', "e+") } else { s }
}

#[pymethods]
impl Params {
    #[new]
    #[pyo3(signature = (**kwargs))]
    fn py_new(py: Python<'_>, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut p = MuscleParams::flexor_2014();
        apply_muscle_changes(py, "Params()", &mut p, kwargs)?;
        Params::new_checked(p)
    }

    /// Return the elbow flexor set of the 2014 publication
    /// (docs/reference/model.md#muscle-parameters).
    ///
    /// Returns
    /// -------
    /// Params
    ///     ``F_max = 1420 N``, ``l_CEopt = 0.092 m``, ``l_SEE0 = 0.172 m``,
    ///     ``DeltaF_SEE0 = 568 N`` and the shared dimensionless values.
    ///
    /// Examples
    /// --------
    /// >>> import hill
    /// >>> hill.Params.flexor_2014() == hill.Params()
    /// True
    #[staticmethod]
    fn flexor_2014() -> PyResult<Self> {
        Params::new_checked(MuscleParams::flexor_2014())
    }

    /// Return the Kistemaker et al. (2006) elbow extensor set
    /// (docs/reference/model.md#muscle-parameters).
    ///
    /// Returns
    /// -------
    /// Params
    ///     The flexor's set with ``F_max = 1550 N``, ``l_CEopt = 0.093 m``,
    ///     ``l_SEE0 = 0.187 m`` and ``DeltaF_SEE0 = 620 N``.
    ///
    /// Examples
    /// --------
    /// >>> import hill
    /// >>> e = hill.Params.extensor_2014()
    /// >>> e.F_max, e.l_SEE0, e.nu_CElimb_asc
    /// (1550.0, 0.187, 3.0)
    #[staticmethod]
    fn extensor_2014() -> PyResult<Self> {
        Params::new_checked(MuscleParams::extensor_2014())
    }

    /// Parse one muscle's section of parameter-file text (the CLI's TOML format).
    ///
    /// The ``[flexor]`` or ``[extensor]`` section is read onto that muscle's 2014
    /// defaults (keys left out keep them). The whole text is checked, so an error in any
    /// section raises. The deprecated keys ``v_CElimb_des``, ``v_CElimb_asc`` and
    /// ``v_PEE`` are read as the ``nu_*`` parameters they name.
    ///
    /// Parameters
    /// ----------
    /// text : str
    ///     TOML text; a str is always text. An ``os.PathLike`` is still read as a file,
    ///     as before; prefer ``Params.load(path)`` for files.
    /// muscle : {"flexor", "extensor"}, default "flexor"
    ///     The section to read.
    ///
    /// Returns
    /// -------
    /// Params
    ///
    /// Raises
    /// ------
    /// HillError
    ///     Invalid TOML, an unknown section or key (with the closest valid one), a wrong
    ///     type or a rejected value; the message has the line.
    /// TypeError
    ///     ``text`` is neither a str nor a path.
    ///
    /// Examples
    /// --------
    /// >>> import hill
    /// >>> hill.Params.from_toml("[extensor]\nF_max = 1600\n", muscle="extensor").F_max
    /// 1600.0
    #[staticmethod]
    #[pyo3(signature = (text, muscle = "flexor"))]
    fn from_toml(text: &Bound<'_, PyAny>, muscle: &str) -> PyResult<Self> {
        let which = muscle_section(muscle)?;
        let s = crate::scenario::scenario_from_toml(text)?;
        Params::new_checked(if which { s.flexor } else { s.extensor })
    }

    /// Read one muscle's section of the parameter file at ``path``.
    ///
    /// Parameters
    /// ----------
    /// path : str or os.PathLike
    ///     The TOML parameter file (as ``hill params`` writes it).
    /// muscle : {"flexor", "extensor"}, default "flexor"
    ///     The section to read.
    ///
    /// Returns
    /// -------
    /// Params
    ///
    /// Raises
    /// ------
    /// OSError
    ///     The file cannot be read (``FileNotFoundError`` if it does not exist).
    /// HillError
    ///     As ``from_toml``, with the file name and line.
    ///
    /// Examples
    /// --------
    /// >>> import pathlib, tempfile, hill
    /// >>> path = pathlib.Path(tempfile.mkdtemp()) / "muscle.toml"
    /// >>> _ = path.write_text(hill.Params(F_max=1500.0).to_toml())
    /// >>> hill.Params.load(path).F_max
    /// 1500.0
    #[staticmethod]
    #[pyo3(signature = (path, muscle = "flexor"))]
    fn load(path: PathBuf, muscle: &str) -> PyResult<Self> {
        let which = muscle_section(muscle)?;
        let s = hill_io::load_params(&path).map_err(|e| file_error(&e))?;
        Params::new_checked(if which { s.flexor } else { s.extensor })
    }

    /// Return these parameters as one section of a parameter file.
    ///
    /// Parameters
    /// ----------
    /// muscle : {"flexor", "extensor"}, default "flexor"
    ///     The section header, ``[flexor]`` or ``[extensor]``.
    ///
    /// Returns
    /// -------
    /// str
    ///     Every parameter with a comment (symbol, unit), numbers that read back exactly.
    ///
    /// Examples
    /// --------
    /// >>> import hill
    /// >>> p = hill.Params.extensor_2014().replace(D_SE=0.4)
    /// >>> text = p.to_toml("extensor")
    /// >>> text.splitlines()[0], hill.Params.from_toml(text, "extensor") == p
    /// ('[extensor]', True)
    #[pyo3(signature = (muscle = "flexor"))]
    fn to_toml(&self, muscle: &str) -> PyResult<String> {
        muscle_section(muscle)?;
        Ok(hill_io::render_muscle(muscle, self.params()))
    }

    /// Return a copy with the given parameters changed.
    ///
    /// Parameters
    /// ----------
    /// **changes : float
    ///     New values by code name, as for the constructor.
    ///
    /// Returns
    /// -------
    /// Params
    ///     A new, validated instance; this one is unchanged.
    ///
    /// Raises
    /// ------
    /// HillError
    ///     A value the model rejects.
    /// TypeError
    ///     An unknown name or a value that is not a real number.
    ///
    /// Examples
    /// --------
    /// >>> import hill
    /// >>> base = hill.Params.extensor_2014()
    /// >>> base.replace(q_0=0.01).q_0, base.q_0
    /// (0.01, 0.001)
    #[pyo3(signature = (**changes))]
    fn replace(&self, py: Python<'_>, changes: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut p = *self.params();
        apply_muscle_changes(py, "replace()", &mut p, changes)?;
        Params::new_checked(p)
    }

    /// Return every parameter by code name.
    ///
    /// Returns
    /// -------
    /// dict of str to float
    ///     ``{code name: value}`` in ``Params.NAMES`` order; ``Params(**p.to_dict()) == p``.
    ///
    /// Examples
    /// --------
    /// >>> import hill
    /// >>> d = hill.Params.flexor_2014().to_dict()
    /// >>> list(d)[:3], hill.Params(**d) == hill.Params.flexor_2014()
    /// (['F_max', 'l_CEopt', 'DeltaW_limb_des'], True)
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for name in MuscleParams::NAMES {
            d.set_item(name, self.field(name))?;
        }
        Ok(d)
    }

    /// The derived constants of docs/reference/model.md#derived-constants (SI units), as a dict.
    ///
    /// Keys: ``l_PEE0`` (m), ``K_PEE`` (N/m^nu_PEE), ``d_SEmax`` (N s/m), ``l_SEEnll``
    /// (m), ``nu_SEE`` (1), ``KSEEnl`` (N/m^nu_SEE), ``KSEEl`` (N/m); ``v_SEE`` is the old
    /// name of ``nu_SEE``, kept for one release.
    ///
    /// Examples
    /// --------
    /// >>> import hill
    /// >>> p = hill.Params.flexor_2014()
    /// >>> d = p.derived
    /// >>> d["l_PEE0"] == p.L_PEE0 * p.l_CEopt, d["nu_SEE"] == p.nu_SEE
    /// (True, True)
    #[getter]
    fn derived<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let m = &self.muscle;
        let d = PyDict::new(py);
        d.set_item("l_PEE0", m.l_pee0())?;
        d.set_item("K_PEE", m.k_pee())?;
        d.set_item("d_SEmax", m.d_se_max())?;
        d.set_item("l_SEEnll", m.l_see_nll())?;
        d.set_item("nu_SEE", m.nu_see())?;
        d.set_item("KSEEnl", m.k_see_nl())?;
        d.set_item("KSEEl", m.k_see_l())?;
        d.set_item("v_SEE", m.nu_see())?;
        Ok(d)
    }

    /// nu_SEE (1): exponent of the SEE's non-linear part, DeltaU_SEEnll / DeltaU_SEEl
    /// (Eq. 14; derived, read-only).
    #[getter(nu_SEE)]
    fn nu_see(&self) -> f64 {
        self.muscle.nu_see()
    }

    /// The code names of every parameter (docs/reference/model.md#muscle-parameters), in
    /// declaration order.
    #[classattr]
    #[allow(non_snake_case)]
    fn NAMES<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, MuscleParams::NAMES)
    }

    fn __repr__(&self) -> String {
        let (preset, diff) = self.preset_diff();
        if diff.is_empty() {
            return format!("Params.{preset}()");
        }
        let changes: Vec<String> =
            diff.iter().map(|(n, v)| format!("{n}={}", py_float(*v))).collect();
        format!("Params.{preset}().replace({})", changes.join(", "))
    }

    fn __eq__(&self, other: &Self) -> bool {
        self == other
    }

    fn __hash__(&self) -> u64 {
        use std::hash::{DefaultHasher, Hash, Hasher};
        let mut h = DefaultHasher::new();
        for name in MuscleParams::NAMES {
            // + 0.0 maps -0.0 to 0.0 so that equal values hash equally.
            (self.field(name) + 0.0).to_bits().hash(&mut h);
        }
        h.finish()
    }

    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
        Ok((PyTuple::empty(py), self.to_dict(py)?))
    }

    /// F_max (N): maximum isometric force (Eq. 3).
    #[getter(F_max)]
    fn f_max(&self) -> f64 {
        self.params().f_max
    }
    /// l_CEopt (m): optimal CE length (Eq. 2).
    #[getter(l_CEopt)]
    fn l_ce_opt(&self) -> f64 {
        self.params().l_ce_opt
    }
    /// DeltaW_limb_des (1): width of the descending limb of the force-length relation (Eq. 2).
    #[getter(DeltaW_limb_des)]
    fn delta_w_des(&self) -> f64 {
        self.params().delta_w_des
    }
    /// DeltaW_limb_asc (1): width of the ascending limb (Eq. 2).
    #[getter(DeltaW_limb_asc)]
    fn delta_w_asc(&self) -> f64 {
        self.params().delta_w_asc
    }
    /// nu_CElimb_des (1): exponent ν_CE,des of the descending limb (Eq. 2).
    #[getter(nu_CElimb_des)]
    fn nu_ce_des(&self) -> f64 {
        self.params().nu_ce_des
    }
    /// nu_CElimb_asc (1): exponent ν_CE,asc of the ascending limb (Eq. 2).
    #[getter(nu_CElimb_asc)]
    fn nu_ce_asc(&self) -> f64 {
        self.params().nu_ce_asc
    }
    /// Deprecated name of nu_CElimb_des (emits a DeprecationWarning).
    #[getter(v_CElimb_des)]
    fn v_ce_des(&self, py: Python<'_>) -> PyResult<f64> {
        deprecated(py, "Params", "v_CElimb_des", "nu_CElimb_des")?;
        Ok(self.params().nu_ce_des)
    }
    /// Deprecated name of nu_CElimb_asc (emits a DeprecationWarning).
    #[getter(v_CElimb_asc)]
    fn v_ce_asc(&self, py: Python<'_>) -> PyResult<f64> {
        deprecated(py, "Params", "v_CElimb_asc", "nu_CElimb_asc")?;
        Ok(self.params().nu_ce_asc)
    }
    /// A_rel0 (1): normalised Hill parameter A (Eq. 4-6).
    #[getter(A_rel0)]
    fn a_rel0(&self) -> f64 {
        self.params().a_rel0
    }
    /// B_rel0 (1/s): normalised Hill parameter B (Eq. 5, 7).
    #[getter(B_rel0)]
    fn b_rel0(&self) -> f64 {
        self.params().b_rel0
    }
    /// S_eccentric (1): eccentric/concentric slope ratio at dot_l_CE = 0 (Eq. 9).
    #[getter(S_eccentric)]
    fn s_e(&self) -> f64 {
        self.params().s_e
    }
    /// F_eccentric (1): eccentric force asymptote relative to q F_isom F_max (Eq. 10).
    #[getter(F_eccentric)]
    fn f_e(&self) -> f64 {
        self.params().f_e
    }
    /// L_PEE0 (1): PEE rest length relative to l_CEopt (Eq. 12).
    #[getter(L_PEE0)]
    fn l_pee0_rel(&self) -> f64 {
        self.params().l_pee0_rel
    }
    /// nu_PEE (1): PEE exponent ν_PEE (Eq. 12).
    #[getter(nu_PEE)]
    fn nu_pee(&self) -> f64 {
        self.params().nu_pee
    }
    /// Deprecated name of nu_PEE (emits a DeprecationWarning).
    #[getter(v_PEE)]
    fn v_pee(&self, py: Python<'_>) -> PyResult<f64> {
        deprecated(py, "Params", "v_PEE", "nu_PEE")?;
        Ok(self.params().nu_pee)
    }
    /// F_PEE (1): PEE force at l_CE = (1 + DeltaW_limb_des) l_CEopt relative to F_max (Eq. 12).
    #[getter(F_PEE)]
    fn f_pee(&self) -> f64 {
        self.params().f_pee
    }
    /// l_SEE0 (m): SEE rest length (Eq. 14).
    #[getter(l_SEE0)]
    fn l_see0(&self) -> f64 {
        self.params().l_see0
    }
    /// DeltaU_SEEnll (1): relative SEE stretch at the non-linear/linear transition (Eq. 14).
    #[getter(DeltaU_SEEnll)]
    fn delta_u_see_nll(&self) -> f64 {
        self.params().delta_u_see_nll
    }
    /// DeltaU_SEEl (1): relative additional stretch of the linear part per DeltaF_SEE0 (Eq. 14).
    #[getter(DeltaU_SEEl)]
    fn delta_u_see_l(&self) -> f64 {
        self.params().delta_u_see_l
    }
    /// DeltaF_SEE0 (N): SEE force at the transition (Eq. 14).
    #[getter(DeltaF_SEE0)]
    fn delta_f_see0(&self) -> f64 {
        self.params().delta_f_see0
    }
    /// D_SE (1): SDE damping factor, d_SEmax = D_SE F_max A_rel0 / (l_CEopt B_rel0) (Eq. 13).
    #[getter(D_SE)]
    fn d_se(&self) -> f64 {
        self.params().d_se
    }
    /// R_SE (1): SDE damping at zero force relative to d_SEmax (Eq. 13).
    #[getter(R_SE)]
    fn r_se(&self) -> f64 {
        self.params().r_se
    }
    /// q_0 (1): lowest admissible activity (paper, section 2).
    #[getter(q_0)]
    fn q_0(&self) -> f64 {
        self.params().q_0
    }
}

/// Return `true` for "flexor", `false` for "extensor".
fn muscle_section(muscle: &str) -> PyResult<bool> {
    match muscle {
        "flexor" => Ok(true),
        "extensor" => Ok(false),
        other => {
            Err(hill_error(format!("unknown muscle '{other}': expected 'flexor' or 'extensor'")))
        }
    }
}
