//! `hill.ArmModel`: the arm's equations of motion, and the simulation behind `simulate_arm`.

use hill_core::arm::{Metric, MuscleSample, Run, Sample};
use hill_core::contraction::Branch;
use hill_core::{ArmModel as CoreModel, ArmScenario as CoreScenario, Tolerances};
use numpy::ndarray::Array2;
use numpy::{
    AllowTypeChange, IntoPyArray, PyArray1, PyArray2, PyArrayLike1, PyArrayMethods,
    PyReadonlyArray1, PyUntypedArray,
};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{arm_error, deprecated, hill_error};
use crate::names::variant;
use crate::scenario::{ArmScenario, apply_changes, resolve};

/// The elbow arm's equations of motion for one model variant
/// (docs/reference/arm-scenario.md#arm-mechanics, Eq. 20).
///
/// The state is ``y = [phi (rad), dphi/dt (rad/s), l_CE_flex (m), l_CE_ext (m)]``, plus
/// both activation states with activation dynamics on. ``rhs(t, y)`` is usable as
/// ``scipy.integrate.solve_ivp``'s ``fun``, ``jac(t, y)`` as its ``jac``; ``y0`` is the
/// initial state (section 2.6: each CE at its static equilibrium).
///
/// Parameters
/// ----------
/// variant : {"haeufle2014", "previous"}, default "haeufle2014"
///     The model variant: concentric and eccentric hyperbolas (2014), or the concentric
///     one for every velocity (Guenther et al. 2007).
/// scenario : ArmScenario, dict, str or os.PathLike, optional
///     The scenario: ``None`` (the defaults of docs/reference/arm-scenario.md#arm-field-names), an
///     ``ArmScenario``, a dict of ``ArmScenario`` keywords or the path of a TOML parameter file.
/// activation : {"none", "first-order", "hatze", "umberger", "millard"}, optional
///     Activation dynamics; ``None`` keeps the scenario's.
/// **overrides
///     ``ArmScenario`` keywords applied on top (``I``, ``q_flex``, ..., ``flexor``).
///     ``model=`` and ``params=`` are the deprecated names of ``variant`` and
///     ``scenario`` (``DeprecationWarning``).
///
/// Raises
/// ------
/// HillError
///     An invalid scenario or an unknown variant or activation name.
/// TypeError
///     An unknown keyword.
///
/// See Also
/// --------
/// simulate_arm : Integrate the arm with hill-core's Dormand-Prince 5(4).
///
/// Examples
/// --------
/// >>> import numpy as np, hill
/// >>> arm = hill.ArmModel("previous", q_flex=0.5)
/// >>> y0 = arm.y0
/// >>> y0.shape, bool(y0[0] == np.radians(45.0)), float(y0[1])   # phi0 = 45 deg, at rest
/// ((4,), True, 0.0)
/// >>> dy = arm.rhs(0.0, y0)
/// >>> bool(dy[0] == y0[1])                                 # dphi/dt is the state's omega
/// True
#[pyclass(module = "hill", frozen)]
#[derive(Debug, Clone, Copy)]
pub struct ArmModel {
    model: CoreModel,
    scenario: CoreScenario,
}

impl ArmModel {
    fn build(
        py: Python<'_>,
        variant_name: &str,
        scenario: Option<&Bound<'_, PyAny>>,
        activation: Option<&Bound<'_, PyAny>>,
        overrides: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let v = variant(variant_name)?;
        let mut s = resolve(py, scenario)?;
        if let Some(a) = activation.filter(|a| !a.is_none()) {
            s.arm.activation = crate::names::activation(a)?;
        }
        apply_changes(py, "ArmModel()", &mut s, overrides)?;
        let model = s.model(v).map_err(hill_error)?;
        Ok(ArmModel { model, scenario: s })
    }

    /// Check `t` and `y` (naming the component) and write dy/dt into `dy`.
    fn rhs_into(&self, t: f64, y: &[f64], dy: &mut [f64]) -> PyResult<()> {
        if !t.is_finite() {
            return Err(hill_error(format!("invalid t = {t} s: must be finite")));
        }
        let dim = self.model.dim();
        if y.len() != dim {
            return Err(hill_error(format!(
                "y has {} components, expected {dim} ({})",
                y.len(),
                STATE_NAMES[..dim].iter().map(|(n, _)| *n).collect::<Vec<_>>().join(", ")
            )));
        }
        if let Some((i, &x)) = y.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            let (name, unit) = STATE_NAMES[i];
            return Err(hill_error(format!(
                "invalid y[{i}] = {name} = {x} {unit}: must be finite"
            )));
        }
        self.model.rhs(t, y, dy).map_err(|e| {
            let state: Vec<String> = STATE_NAMES
                .iter()
                .zip(y)
                .map(|((name, unit), x)| format!("{name} = {x} {unit}"))
                .collect();
            hill_error(format!("rhs at t = {t} s ({}): {e}", state.join(", ")))
        })
    }

    fn y0_vec(&self) -> PyResult<Vec<f64>> {
        let mut y = vec![0.0; self.model.dim()];
        self.model.initial_state(&mut y).map_err(hill_error)?;
        Ok(y)
    }
}

/// Names and units of the state components, in the order of y (hill_core::arm::state).
const STATE_NAMES: [(&str, &str); 6] = [
    ("phi", "rad"),
    ("dphi_dt", "rad/s"),
    ("l_CE_flex", "m"),
    ("l_CE_ext", "m"),
    ("act_flex", "(1)"),
    ("act_ext", "(1)"),
];

/// Copy a state vector, whatever its dtype or layout.
fn state(y: &PyArrayLike1<'_, f64, AllowTypeChange>) -> Vec<f64> {
    y.as_array().iter().copied().collect()
}

#[pymethods]
impl ArmModel {
    #[new]
    #[pyo3(signature = (variant = None, *, scenario = None, activation = None, **overrides))]
    fn py_new<'py>(
        py: Python<'py>,
        variant: Option<Bound<'py, PyAny>>,
        scenario: Option<Bound<'py, PyAny>>,
        activation: Option<&Bound<'py, PyAny>>,
        overrides: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Self> {
        let mut variant = variant;
        let mut scenario = scenario;
        if let Some(o) = overrides {
            for (old, new, slot) in
                [("model", "variant", &mut variant), ("params", "scenario", &mut scenario)]
            {
                let Some(value) = o.get_item(old)? else { continue };
                if slot.is_some() {
                    let msg = format!("ArmModel() got both '{old}' (deprecated) and '{new}'");
                    return Err(pyo3::exceptions::PyTypeError::new_err(msg));
                }
                deprecated(py, "ArmModel()", old, new)?;
                o.del_item(old)?;
                *slot = Some(value);
            }
        }
        let name: String = match &variant {
            Some(v) => v
                .extract()
                .map_err(|_| pyo3::exceptions::PyTypeError::new_err("variant must be a str"))?,
            None => hill_core::ModelVariant::default().name().to_owned(),
        };
        ArmModel::build(py, &name, scenario.as_ref(), activation, overrides)
    }

    /// The number of state components: 4, or 6 with activation dynamics.
    #[getter]
    fn dim(&self) -> usize {
        self.model.dim()
    }

    /// The model variant ("haeufle2014" or "previous").
    #[getter]
    fn variant(&self) -> &'static str {
        self.model.variant().name()
    }

    /// Deprecated name of ``variant`` (emits a DeprecationWarning).
    #[getter]
    fn model(&self, py: Python<'_>) -> PyResult<&'static str> {
        deprecated(py, "ArmModel", "model", "variant")?;
        Ok(self.variant())
    }

    /// The scenario this model was built from.
    #[getter]
    fn scenario(&self) -> PyResult<ArmScenario> {
        ArmScenario::new_checked(self.scenario)
    }

    /// The initial state (a new array each time): phi(0), 0 and each muscle's static equilibrium l_CE.
    #[getter]
    fn y0<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        Ok(PyArray1::from_vec(py, self.y0_vec()?))
    }

    /// Return the initial state, as ``y0``.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///     float64, shape ``(dim,)``: ``phi0`` (rad), 0 and each CE at its static
    ///     equilibrium (m), plus the resting activation states with activation dynamics.
    ///
    /// Raises
    /// ------
    /// HillError
    ///     A muscle without a static equilibrium at the initial angle (slack tendon).
    ///
    /// Examples
    /// --------
    /// >>> import numpy as np, hill
    /// >>> arm = hill.ArmModel()
    /// >>> bool(np.array_equal(arm.initial_state(), arm.y0))
    /// True
    fn initial_state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.y0(py)
    }

    /// Return dy/dt at (t, y): the arm's equation of motion (Eq. 20) and both muscles' CE
    /// velocities (Eq. 19).
    ///
    /// Parameters
    /// ----------
    /// t : float
    ///     Time (s).
    /// y : array_like
    ///     State of length ``dim`` (see the class docstring); a 1-D C-contiguous float64
    ///     array (what ``solve_ivp`` passes) is read in place.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///     float64, shape ``(dim,)``.
    ///
    /// Raises
    /// ------
    /// HillError
    ///     A non-finite ``t``; a ``y`` of the wrong length or with a non-finite component
    ///     (named: phi, dphi_dt, l_CE_flex, l_CE_ext, act_flex, act_ext); a state a muscle
    ///     rejects, e.g. ``l_CE >= l_MTC`` (the message lists the state by name).
    ///
    /// Examples
    /// --------
    /// >>> import hill
    /// >>> from scipy.integrate import solve_ivp
    /// >>> arm = hill.ArmModel()
    /// >>> sol = solve_ivp(arm.rhs, (0.0, 0.1), arm.y0, rtol=1e-6, atol=1e-9)
    /// >>> bool(sol.success), bool(sol.y[0, -1] > sol.y[0, 0])   # the elbow flexes
    /// (True, True)
    fn rhs<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        y: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let mut dy = [0.0; 6];
        let dy = &mut dy[..self.model.dim()];
        // 1-D C-contiguous float64 ndarrays (what solve_ivp passes) are read in place.
        let fast = y
            .is_exact_instance_of::<PyUntypedArray>()
            .then(|| y.cast::<PyArray1<f64>>().ok().and_then(|a| a.try_readonly().ok()))
            .flatten();
        match fast.as_ref().and_then(|a| a.as_slice().ok()) {
            Some(ys) => self.rhs_into(t, ys, dy)?,
            None => {
                let ys: PyArrayLike1<'py, f64, AllowTypeChange> = y.extract()?;
                self.rhs_into(t, &state(&ys), dy)?;
            }
        }
        Ok(PyArray1::from_slice(py, dy))
    }

    /// Return the exact Jacobian d(rhs)/dy at (t, y).
    ///
    /// Through both muscles (implicit differentiation of Eq. 16), the path geometry and
    /// the activation dynamics; usable as ``solve_ivp``'s ``jac`` (Radau, BDF, LSODA).
    ///
    /// Parameters
    /// ----------
    /// t : float
    ///     Time (s).
    /// y : array_like
    ///     State of length ``dim``.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///     float64, shape ``(dim, dim)``: ``jac[i, j] = d rhs_i / d y_j``.
    ///
    /// Raises
    /// ------
    /// HillError
    ///     As ``rhs``.
    ///
    /// Examples
    /// --------
    /// >>> import hill
    /// >>> arm = hill.ArmModel()
    /// >>> J = arm.jac(0.0, arm.y0)
    /// >>> J.shape, float(J[0, 1])           # d(dphi/dt)/d(omega) = 1
    /// ((4, 4), 1.0)
    fn jac<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        y: PyArrayLike1<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        crate::jacobian::arm_jacobian(py, &self.model, t, &state(&y))
    }

    /// Return d(rhs)/du at (t, y): the sensitivities to the stimulations.
    ///
    /// For gradients of a run by forward sensitivities (``S' = jac S + jac_u``).
    ///
    /// Parameters
    /// ----------
    /// t : float
    ///     Time (s).
    /// y : array_like
    ///     State of length ``dim``.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///     float64, shape ``(dim, 2)``: columns for ``q_flex`` and ``q_ext``.
    ///
    /// Raises
    /// ------
    /// HillError
    ///     As ``rhs``.
    ///
    /// Examples
    /// --------
    /// >>> import hill
    /// >>> arm = hill.ArmModel()
    /// >>> S = arm.jac_u(0.0, arm.y0)
    /// >>> S.shape, float(S[0, 0]), float(S[0, 1])   # q does not enter dphi/dt directly
    /// ((4, 2), 0.0, 0.0)
    fn jac_u<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        y: PyArrayLike1<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        crate::jacobian::arm_stimulation_jacobian(py, &self.model, t, &state(&y))
    }

    /// Return both muscles' quantities at the state y.
    ///
    /// Parameters
    /// ----------
    /// y : array_like
    ///     State of length ``dim``.
    ///
    /// Returns
    /// -------
    /// dict of str to float
    ///     ``flexor_<name>`` and ``extensor_<name>`` for the names q, l_mtc (m), lever_arm
    ///     (m), l_ce (m), dot_l_ce (m/s), f_mtc, f_see, f_pee, f_isom (1), f_ce, f_sde (N),
    ///     branch (0 concentric, 1 eccentric) and flags (``hill.Flag`` bits).
    ///
    /// Raises
    /// ------
    /// HillError
    ///     A state a muscle rejects.
    ///
    /// Examples
    /// --------
    /// >>> import hill
    /// >>> arm = hill.ArmModel()
    /// >>> m = arm.muscle_samples(arm.y0)
    /// >>> bool(m["flexor_l_ce"] == arm.y0[2]), m["flexor_f_mtc"] == m["flexor_f_see"] + m["flexor_f_sde"]
    /// (True, True)
    fn muscle_samples<'py>(
        &self,
        py: Python<'py>,
        y: PyArrayLike1<'py, f64, AllowTypeChange>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let y = state(&y);
        let samples = self.model.muscle_samples(&y).map_err(hill_error)?;
        let d = PyDict::new(py);
        for (prefix, s) in ["flexor", "extensor"].into_iter().zip(samples) {
            for (name, value) in MuscleSample::SERIES.into_iter().zip(s.values()) {
                d.set_item(format!("{prefix}_{name}"), value)?;
            }
            d.set_item(format!("{prefix}_branch"), branch(&s))?;
            d.set_item(format!("{prefix}_flags"), s.mtc.flags.bits())?;
        }
        Ok(d)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let scenario = self.scenario()?.into_pyobject(py)?.repr()?.to_string();
        Ok(format!("ArmModel('{}', scenario={scenario})", self.variant()))
    }

    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<((&'static str,), Bound<'py, PyDict>)> {
        let kwargs = PyDict::new(py);
        kwargs.set_item("scenario", self.scenario()?)?;
        Ok(((self.variant(),), kwargs))
    }

    /// Integrate with hill-core's Dormand-Prince 5(4) (use hill.simulate_arm instead).
    ///
    /// Returns a dict of arrays: t, y (dim, n), phi, phi_deg, omega, omega_deg_s and the
    /// per-muscle series flexor_<name> / extensor_<name> of muscle_samples, plus
    /// "summary" (a dict) and, with work=True, "work": per muscle ("flexor", "extensor")
    /// a dict of w_ce, w_mtc, d_sde, de_see, de_pee, residual (J; see work_dict).
    /// Raises IntegrationError (attribute t) if the integration fails.
    #[pyo3(signature = (rtol = 1e-6, atol = 1e-9, t_eval = None, work = false))]
    fn _run<'py>(
        &self,
        py: Python<'py>,
        rtol: f64,
        atol: f64,
        t_eval: Option<PyReadonlyArray1<'py, f64>>,
        work: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let times: Option<Vec<f64>> = t_eval.map(|a| a.as_array().iter().copied().collect());
        let tol = Tolerances { rtol, atol };
        let model = self.model;
        if !work {
            let run = py.detach(|| model.run(tol, times.as_deref())).map_err(|e| arm_error(&e))?;
            return run_dict(py, &run, model.dim());
        }
        let (run, work) =
            py.detach(|| model.run_with_work(tol, times.as_deref())).map_err(|e| arm_error(&e))?;
        let d = run_dict(py, &run, model.dim())?;
        let per_muscle = PyDict::new(py);
        for (name, w) in ["flexor", "extensor"].into_iter().zip(&work) {
            per_muscle.set_item(name, crate::energy::work_dict(py, w)?)?;
        }
        d.set_item("work", per_muscle)?;
        Ok(d)
    }
}

fn branch(s: &MuscleSample) -> u8 {
    u8::from(s.mtc.branch == Branch::Eccentric)
}

fn column<'py>(
    py: Python<'py>,
    samples: &[Sample],
    f: impl Fn(&Sample) -> f64,
) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, samples.iter().map(f).collect())
}

fn run_dict<'py>(py: Python<'py>, run: &Run, dim: usize) -> PyResult<Bound<'py, PyDict>> {
    let samples = &run.samples;
    let n = samples.len();
    let d = PyDict::new(py);
    d.set_item("t", column(py, samples, |s| s.t))?;
    let y =
        Array2::from_shape_fn((dim, n), |(i, j)| samples[j].y.get(i).copied().unwrap_or(f64::NAN));
    let y: Bound<'py, PyArray2<f64>> = y.into_pyarray(py);
    d.set_item("y", y)?;
    d.set_item("phi", column(py, samples, |s| s.y[0]))?;
    d.set_item("phi_deg", column(py, samples, |s| s.phi_deg))?;
    d.set_item("omega", column(py, samples, |s| s.y[1]))?;
    d.set_item("omega_deg_s", column(py, samples, |s| s.omega_deg_s))?;
    for (k, prefix) in ["flexor", "extensor"].into_iter().enumerate() {
        for (idx, name) in MuscleSample::SERIES.into_iter().enumerate() {
            let col = column(py, samples, |s| s.muscles[k].values()[idx]);
            d.set_item(format!("{prefix}_{name}"), col)?;
        }
        let br: Vec<u8> = samples.iter().map(|s| branch(&s.muscles[k])).collect();
        d.set_item(format!("{prefix}_branch"), PyArray1::from_vec(py, br))?;
        let fl: Vec<u8> = samples.iter().map(|s| s.muscles[k].mtc.flags.bits()).collect();
        d.set_item(format!("{prefix}_flags"), PyArray1::from_vec(py, fl))?;
    }
    let s = &run.summary;
    let summary = PyDict::new(py);
    summary.set_item("model", s.model.name())?;
    for (key, metric) in s.metrics() {
        match metric {
            Metric::Real(x) => summary.set_item(key, x)?,
            Metric::Missing => summary.set_item(key, py.None())?,
            Metric::Count(n) => summary.set_item(key, n)?,
            Metric::Flags(f) => summary.set_item(key, f.names().collect::<Vec<_>>())?,
        }
    }
    d.set_item("summary", summary)?;
    Ok(d)
}
