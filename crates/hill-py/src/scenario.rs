//! `hill.ArmScenario`: the elbow-arm scenario's parameters (docs/reference/arm-scenario.md).

use std::path::PathBuf;

use hill_core::{ArmParams, ArmScenario as CoreScenario, ModelVariant};
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyMapping, PyString, PyTuple};

use crate::errors::{file_error, hill_error};
use crate::names::{activation, geometry};
use crate::params::{Params, apply_muscle_changes, extract_number, py_float, unknown_keyword};

/// Keyword names accepted by `ArmScenario(...)`, `replace`, `ArmModel` and `simulate_arm`:
/// the two muscles and the field names of docs/reference/arm-scenario.md#arm-field-names.
fn keys() -> Vec<&'static str> {
    ["flexor", "extensor"].into_iter().chain(ArmParams::KEYS).collect()
}

/// The elbow-arm scenario of the paper (section 3): both muscles and the arm.
///
/// Starts from the defaults of docs/reference/arm-scenario.md#arm-field-names (2014 flexor and
/// extensor sets, ``I = 0.05 kg m^2``, ``q_flex = 0.66``, ``q_ext = 0.12``, ``phi0_deg = 45``, ...)
/// and applies the keywords. Everything is validated. Instances are immutable, hashable and
/// picklable; ``ArmScenario.KEYS`` lists the keywords.
///
/// Parameters
/// ----------
/// flexor, extensor : Params or dict of str to float, optional
///     A muscle's parameters, or changes (by code name) to its 2014 set.
/// **arm
///     The fields of docs/reference/arm-scenario.md#arm-field-names: ``I`` (kg m^2), ``q_flex``,
///     ``q_ext`` (1), ``phi0_deg``, ``phi_des_deg``, ``reach_tol_deg`` (deg), ``t_end`` (s),
///     ``flex_lmtc``, ``ext_lmtc`` (1 to 3 polynomial coefficients of l_MTC(phi) in m, phi in rad,
///     missing ones 0), ``activation`` ({"none", "first-order", "hatze", "umberger", "millard"}),
///     ``tau_act`` (s, the activation time constant of "first-order" and "millard"),
///     ``tau_deact`` (s, the deactivation time constant of "millard"), ``hatze_m``, ``hatze_c``,
///     ``hatze_eta``, ``hatze_k``, ``hatze_q0``, ``hatze_nu``, ``umberger_c1``, ``umberger_c2``,
///     ``geometry`` ({"polynomials", "sites"}, docs/reference/site-elbow.md) and ``a_e`` (m, the
///     site elbow's extensor origin).
///
/// Raises
/// ------
/// HillError
///     A value the model rejects, an unknown activation or geometry name.
/// TypeError
///     An unknown keyword (with the closest valid one) or a value of the wrong type.
///
/// See Also
/// --------
/// simulate_arm : Simulate a scenario.
/// ArmModel : Its equations of motion for ``scipy.integrate.solve_ivp``.
///
/// Examples
/// --------
/// >>> import hill
/// >>> s = hill.ArmScenario(q_flex=0.8, extensor={"F_max": 1600.0})
/// >>> s.q_flex, s.extensor.F_max, s.I          # I of the arm-scenario reference
/// (0.8, 1600.0, 0.05)
/// >>> s == hill.ArmScenario.from_toml(s.to_toml())
/// True
#[pyclass(module = "hill", frozen)]
#[derive(Debug, Clone, PartialEq)]
pub struct ArmScenario {
    s: CoreScenario,
}

impl ArmScenario {
    /// Validate `s` into an `ArmScenario`.
    pub fn new_checked(s: CoreScenario) -> PyResult<Self> {
        s.model(ModelVariant::Haeufle2014).map_err(hill_error)?;
        Ok(ArmScenario { s })
    }

    /// Return the core scenario.
    pub fn core(&self) -> &CoreScenario {
        &self.s
    }
}

/// Apply scenario keywords (`KEYS`) to `s`; `what` names the caller in error messages.
///
/// # Errors
/// `TypeError` for an unknown keyword or a value of the wrong type, `HillError` for an
/// unknown activation name or an invalid muscle parameter.
pub fn apply_changes(
    py: Python<'_>,
    what: &str,
    s: &mut CoreScenario,
    changes: Option<&Bound<'_, PyDict>>,
) -> PyResult<()> {
    let Some(changes) = changes else {
        return Ok(());
    };
    for (key, value) in changes.iter() {
        let name: String = key.extract()?;
        match name.as_str() {
            "flexor" => s.flexor = muscle_value(py, "flexor", &value, s.flexor)?,
            "extensor" => s.extensor = muscle_value(py, "extensor", &value, s.extensor)?,
            "flex_lmtc" => s.arm.flex_lmtc = coefficients("flex_lmtc", &value)?,
            "ext_lmtc" => s.arm.ext_lmtc = coefficients("ext_lmtc", &value)?,
            "activation" => s.arm.activation = activation(&value)?,
            "geometry" => s.arm.geometry = geometry(&value)?,
            _ => {
                let slot = if name.contains('[') { None } else { s.arm.get_mut(&name) };
                let Some(slot) = slot else {
                    return Err(unknown_keyword(py, what, &name, &keys()));
                };
                *slot = extract_number(&name, &value)?;
            }
        }
    }
    Ok(())
}

/// A muscle keyword: a `Params`, or a dict of changes applied to `base`.
fn muscle_value(
    py: Python<'_>,
    name: &str,
    value: &Bound<'_, PyAny>,
    base: hill_core::MuscleParams,
) -> PyResult<hill_core::MuscleParams> {
    if let Ok(p) = value.cast::<Params>() {
        return Ok(*p.get().params());
    }
    if let Some(d) = as_dict(value)? {
        let mut p = base;
        apply_muscle_changes(py, name, &mut p, Some(&d))?;
        p.validate().map_err(hill_error)?;
        return Ok(p);
    }
    Err(PyTypeError::new_err(format!(
        "{name} must be a hill.Params or a dict of parameter changes"
    )))
}

/// Return `value` as a dict if it is a mapping (a dict or any `collections.abc.Mapping`).
fn as_dict<'py>(value: &Bound<'py, PyAny>) -> PyResult<Option<Bound<'py, PyDict>>> {
    if let Ok(d) = value.cast::<PyDict>() {
        return Ok(Some(d.clone()));
    }
    if let Ok(m) = value.cast::<PyMapping>() {
        let d = PyDict::new(value.py());
        d.update(m)?;
        return Ok(Some(d));
    }
    Ok(None)
}

/// 1 to 3 polynomial coefficients; missing higher ones are 0.
fn coefficients(name: &str, value: &Bound<'_, PyAny>) -> PyResult<[f64; 3]> {
    let err = || PyTypeError::new_err(format!("{name} must be a sequence of 1 to 3 real numbers"));
    if value.is_instance_of::<PyString>() {
        return Err(err());
    }
    let items: Vec<Bound<'_, PyAny>> =
        value.try_iter().map_err(|_| err())?.collect::<PyResult<_>>()?;
    if items.is_empty() || items.len() > 3 {
        return Err(hill_error(format!(
            "{name} has {} coefficients: expected 1 to 3 (c0 + c1 phi + c2 phi^2)",
            items.len()
        )));
    }
    let mut c = [0.0; 3];
    for (slot, item) in c.iter_mut().zip(&items) {
        *slot = extract_number(name, item)?;
    }
    Ok(c)
}

/// Parse `from_toml`'s argument: a str is TOML text, an `os.PathLike` a file (old form).
pub fn scenario_from_toml(text: &Bound<'_, PyAny>) -> PyResult<CoreScenario> {
    if let Ok(text) = text.cast::<pyo3::types::PyString>() {
        return hill_io::parse_params(text.to_str()?, &CoreScenario::default())
            .map_err(|e| file_error(&e));
    }
    if text.hasattr("__fspath__")? {
        let path: PathBuf = text.extract()?;
        return hill_io::load_params(&path).map_err(|e| file_error(&e));
    }
    Err(PyTypeError::new_err(format!(
        "from_toml takes TOML text (str), got {}; use load(path) to read a file",
        text.get_type().name()?
    )))
}

/// Resolve the `scenario` argument of `ArmModel` / `simulate_arm` / `sweep_arm`: `None`
/// (defaults), an `ArmScenario`, a dict of scenario keywords, or the path of a parameter file.
pub fn resolve(py: Python<'_>, scenario: Option<&Bound<'_, PyAny>>) -> PyResult<CoreScenario> {
    let Some(scenario) = scenario.filter(|p| !p.is_none()) else {
        return Ok(CoreScenario::default());
    };
    if let Ok(s) = scenario.cast::<ArmScenario>() {
        return Ok(s.get().s);
    }
    if let Some(d) = as_dict(scenario)? {
        let mut s = CoreScenario::default();
        apply_changes(py, "scenario", &mut s, Some(&d))?;
        return Ok(s);
    }
    if let Ok(path) = scenario.extract::<PathBuf>() {
        return hill_io::load_params(&path).map_err(|e| file_error(&e));
    }
    Err(PyTypeError::new_err(
        "scenario must be None, a hill.ArmScenario, a dict of scenario keywords or a path",
    ))
}

#[pymethods]
impl ArmScenario {
    #[new]
    #[pyo3(signature = (*, flexor = None, extensor = None, **arm))]
    fn py_new(
        py: Python<'_>,
        flexor: Option<&Bound<'_, PyAny>>,
        extensor: Option<&Bound<'_, PyAny>>,
        arm: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let mut s = CoreScenario::default();
        let muscles = PyDict::new(py);
        for (name, value) in [("flexor", flexor), ("extensor", extensor)] {
            if let Some(v) = value.filter(|v| !v.is_none()) {
                muscles.set_item(name, v)?;
            }
        }
        apply_changes(py, "ArmScenario()", &mut s, Some(&muscles))?;
        apply_changes(py, "ArmScenario()", &mut s, arm)?;
        ArmScenario::new_checked(s)
    }

    /// Parse parameter-file text (the CLI's TOML format: ``[flexor]``, ``[extensor]``,
    /// ``[arm]``).
    ///
    /// Parameters
    /// ----------
    /// text : str
    ///     TOML text; keys left out keep the defaults. A str is always text; an
    ///     ``os.PathLike`` is still read as a file, as before; prefer ``load(path)``.
    ///
    /// Returns
    /// -------
    /// ArmScenario
    ///
    /// Raises
    /// ------
    /// HillError
    ///     Invalid TOML, an unknown section or key, a wrong type or a rejected value,
    ///     with the line.
    /// TypeError
    ///     ``text`` is neither a str nor a path.
    ///
    /// Examples
    /// --------
    /// >>> import hill
    /// >>> s = hill.ArmScenario.from_toml("[arm]\nq_flex = 0.7\n[flexor]\nF_max = 1500\n")
    /// >>> s.q_flex, s.flexor.F_max, s.q_ext
    /// (0.7, 1500.0, 0.12)
    #[staticmethod]
    fn from_toml(text: &Bound<'_, PyAny>) -> PyResult<Self> {
        ArmScenario::new_checked(scenario_from_toml(text)?)
    }

    /// Read the parameter file at ``path``, as ``from_toml`` on its text.
    ///
    /// Parameters
    /// ----------
    /// path : str or os.PathLike
    ///     The TOML parameter file (``hill params`` writes a complete one).
    ///
    /// Returns
    /// -------
    /// ArmScenario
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
    /// >>> path = pathlib.Path(tempfile.mkdtemp()) / "scenario.toml"
    /// >>> _ = path.write_text(hill.ArmScenario(I=0.06).to_toml())
    /// >>> hill.ArmScenario.load(path).I
    /// 0.06
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        let s = hill_io::load_params(&path).map_err(|e| file_error(&e))?;
        ArmScenario::new_checked(s)
    }

    /// Return the complete parameter file of this scenario.
    ///
    /// Returns
    /// -------
    /// str
    ///     ``[flexor]``, ``[extensor]`` and ``[arm]`` with every key and a comment per key;
    ///     numbers read back exactly.
    ///
    /// Examples
    /// --------
    /// >>> import hill
    /// >>> text = hill.ArmScenario(activation="hatze").to_toml()
    /// >>> [line for line in text.splitlines() if line.startswith("[")]
    /// ['[flexor]', '[extensor]', '[arm]']
    fn to_toml(&self) -> String {
        hill_io::render_params(&self.s)
    }

    /// Return a copy with the given keywords changed.
    ///
    /// Parameters
    /// ----------
    /// **changes
    ///     The constructor's keywords; ``flexor`` / ``extensor`` as a ``Params`` or a dict
    ///     of changes to the current muscle.
    ///
    /// Returns
    /// -------
    /// ArmScenario
    ///     A new, validated instance; this one is unchanged.
    ///
    /// Raises
    /// ------
    /// HillError
    ///     A value the model rejects.
    /// TypeError
    ///     An unknown keyword or a value of the wrong type.
    ///
    /// Examples
    /// --------
    /// >>> import hill
    /// >>> s = hill.ArmScenario().replace(flex_lmtc=[0.29], flexor={"F_max": 1500.0})
    /// >>> s.flex_lmtc, s.flexor.F_max, s.flexor.l_CEopt
    /// ((0.29, 0.0, 0.0), 1500.0, 0.092)
    #[pyo3(signature = (**changes))]
    fn replace(&self, py: Python<'_>, changes: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut s = self.s;
        apply_changes(py, "replace()", &mut s, changes)?;
        ArmScenario::new_checked(s)
    }

    /// Return the scenario in the parameter file's layout.
    ///
    /// Returns
    /// -------
    /// dict
    ///     ``{"flexor": {...}, "extensor": {...}, "arm": {...}}``: each muscle's
    ///     ``Params.to_dict()`` and the arm fields by name.
    ///
    /// Examples
    /// --------
    /// >>> import hill
    /// >>> d = hill.ArmScenario().to_dict()
    /// >>> sorted(d), d["arm"]["q_flex"]
    /// (['arm', 'extensor', 'flexor'], 0.66)
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("flexor", self.flexor()?.into_pyobject(py)?.call_method0("to_dict")?)?;
        d.set_item("extensor", self.extensor()?.into_pyobject(py)?.call_method0("to_dict")?)?;
        d.set_item("arm", self.arm_dict(py)?)?;
        Ok(d)
    }

    /// The flexor's parameters.
    #[getter]
    fn flexor(&self) -> PyResult<Params> {
        Params::new_checked(self.s.flexor)
    }

    /// The extensor's parameters.
    #[getter]
    fn extensor(&self) -> PyResult<Params> {
        Params::new_checked(self.s.extensor)
    }

    /// I (kg m^2): forearm and hand inertia about the elbow.
    #[getter(I)]
    fn inertia(&self) -> f64 {
        self.s.arm.inertia
    }
    /// q_flex (1): flexor activity (the stimulation u with activation dynamics on).
    #[getter]
    fn q_flex(&self) -> f64 {
        self.s.arm.q_flex
    }
    /// q_ext (1): extensor activity (the stimulation u with activation dynamics on).
    #[getter]
    fn q_ext(&self) -> f64 {
        self.s.arm.q_ext
    }
    /// phi0_deg (deg): initial elbow angle.
    #[getter]
    fn phi0_deg(&self) -> f64 {
        self.s.arm.phi0_deg
    }
    /// phi_des_deg (deg): desired elbow angle.
    #[getter]
    fn phi_des_deg(&self) -> f64 {
        self.s.arm.phi_des_deg
    }
    /// reach_tol_deg (deg): the target counts as reached at phi >= phi_des - reach_tol.
    #[getter]
    fn reach_tol_deg(&self) -> f64 {
        self.s.arm.reach_tol_deg
    }
    /// t_end (s): simulated time.
    #[getter]
    fn t_end(&self) -> f64 {
        self.s.arm.t_end
    }
    /// flex_lmtc (m): flexor l_MTC(phi) = c0 + c1 phi + c2 phi^2 coefficients (phi in rad).
    #[getter]
    fn flex_lmtc(&self) -> (f64, f64, f64) {
        let [a, b, c] = self.s.arm.flex_lmtc;
        (a, b, c)
    }
    /// ext_lmtc (m): extensor l_MTC(phi) = c0 + c1 phi + c2 phi^2 coefficients (phi in rad).
    #[getter]
    fn ext_lmtc(&self) -> (f64, f64, f64) {
        let [a, b, c] = self.s.arm.ext_lmtc;
        (a, b, c)
    }
    /// activation: activation dynamics, "none", "first-order", "hatze", "umberger" or "millard".
    #[getter]
    fn activation(&self) -> &'static str {
        self.s.arm.activation.name()
    }
    /// geometry: how l_MTC(phi) is defined, "polynomials" or "sites"
    /// (docs/reference/site-elbow.md).
    #[getter]
    fn geometry(&self) -> &'static str {
        self.s.arm.geometry.name()
    }
    /// a_e (m): extensor origin behind the hinge (geometry = "sites").
    #[getter]
    fn a_e(&self) -> f64 {
        self.s.arm.a_e
    }
    /// tau_act (s): first-order activation time constant.
    #[getter]
    fn tau_act(&self) -> f64 {
        self.s.arm.tau_act
    }
    /// hatze_m (1/s): Hatze rate constant m.
    #[getter]
    fn hatze_m(&self) -> f64 {
        self.s.arm.hatze.m
    }
    /// hatze_c (mol/l): Hatze constant c.
    #[getter]
    fn hatze_c(&self) -> f64 {
        self.s.arm.hatze.c
    }
    /// hatze_eta (l/mol): Hatze constant eta.
    #[getter]
    fn hatze_eta(&self) -> f64 {
        self.s.arm.hatze.eta
    }
    /// hatze_k (1): Hatze length-dependence constant k.
    #[getter]
    fn hatze_k(&self) -> f64 {
        self.s.arm.hatze.k
    }
    /// hatze_q0 (1): Hatze activity at zero calcium.
    #[getter]
    fn hatze_q0(&self) -> f64 {
        self.s.arm.hatze.q0
    }
    /// hatze_nu (1): Hatze exponent nu.
    #[getter]
    fn hatze_nu(&self) -> f64 {
        self.s.arm.hatze.nu
    }

    /// The keyword names the constructor accepts.
    #[classattr]
    #[allow(non_snake_case)]
    fn KEYS<'py>(py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(py, keys())
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let default = CoreScenario::default();
        let mut parts = Vec::new();
        for (name, p, base) in [
            ("flexor", &self.s.flexor, &default.flexor),
            ("extensor", &self.s.extensor, &default.extensor),
        ] {
            if p != base {
                let obj = Params::new_checked(*p)?.into_pyobject(py)?;
                parts.push(format!("{name}={}", obj.repr()?));
            }
        }
        let (a, b) = (&self.s.arm, &default.arm);
        for name in ArmParams::KEYS.into_iter().filter(|k| a.get(k).is_some()) {
            if a.get(name) != b.get(name) {
                parts.push(format!("{name}={}", py_float(a.get(name).unwrap_or(f64::NAN))));
            }
        }
        for (name, c, d) in
            [("flex_lmtc", a.flex_lmtc, b.flex_lmtc), ("ext_lmtc", a.ext_lmtc, b.ext_lmtc)]
        {
            if c != d {
                let c: Vec<String> = c.iter().map(|x| py_float(*x)).collect();
                parts.push(format!("{name}=({})", c.join(", ")));
            }
        }
        if a.activation != b.activation {
            parts.push(format!("activation='{}'", a.activation.name()));
        }
        if a.geometry != b.geometry {
            parts.push(format!("geometry='{}'", a.geometry.name()));
        }
        Ok(format!("ArmScenario({})", parts.join(", ")))
    }

    fn __eq__(&self, other: &Self) -> bool {
        self == other
    }

    fn __hash__(&self) -> u64 {
        use std::hash::{DefaultHasher, Hash, Hasher};
        let mut h = DefaultHasher::new();
        let mut put = |x: f64| (x + 0.0).to_bits().hash(&mut h);
        for name in hill_core::MuscleParams::NAMES {
            put(self.s.flexor.get(name).unwrap_or(0.0));
            put(self.s.extensor.get(name).unwrap_or(0.0));
        }
        for name in ArmParams::NAMES {
            put(self.s.arm.get(name).unwrap_or(0.0));
        }
        self.s.arm.activation.name().hash(&mut h);
        self.s.arm.geometry.name().hash(&mut h);
        h.finish()
    }

    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
        let d = self.arm_dict(py)?;
        d.set_item("flexor", self.flexor()?)?;
        d.set_item("extensor", self.extensor()?)?;
        Ok((PyTuple::empty(py), d))
    }
}

impl ArmScenario {
    fn arm_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let a = &self.s.arm;
        let d = PyDict::new(py);
        for name in ArmParams::KEYS {
            match name {
                "flex_lmtc" => d.set_item(name, self.flex_lmtc())?,
                "ext_lmtc" => d.set_item(name, self.ext_lmtc())?,
                "activation" => d.set_item(name, a.activation.name())?,
                "geometry" => d.set_item(name, a.geometry.name())?,
                _ => d.set_item(name, a.get(name).unwrap_or(f64::NAN))?,
            }
        }
        Ok(d)
    }
}
