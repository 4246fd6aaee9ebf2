//! `hill._hill.CoupledSet`: hill-core's co-simulation muscles for an engine driven from
//! Python (`hill.mujoco.MuscleSet` builds on it).
//!
//! One call advances every muscle of the set over one engine step (hill-core's
//! `cosim::advance_all`), so a Python coupling does no per-muscle work.

use hill_core::ActivationDynamics;
use hill_core::cosim::{BatchCosimError, CosimError, CoupledMuscle, advance_all, reset_all};
use numpy::{PyArray1, PyReadonlyArray1, PyReadwriteArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::batch::columns;
use crate::errors::{arm_error_with, hill_error};
use crate::names::activation_model;
use crate::params::Params;

/// Muscles whose CE lengths (and activation states) an engine advances step by step.
///
/// The building block of ``hill.mujoco.MuscleSet`` (use that); see hill-core's ``cosim``
/// module for the scheme.
///
/// Parameters
/// ----------
/// params : list of Params
///     One entry per muscle.
/// variant : {"haeufle2014", "previous"}, default "haeufle2014"
///     The model variant.
/// activation : {"none", "first-order", "hatze", "umberger"}, default "none"
///     Activation dynamics (with them, ``u`` is the stimulation).
/// tau_act : float, default 0.01
///     First-order activation time constant (s).
/// rtol, atol : float, default 1e-9, 1e-12
///     Tolerances of the muscle ODE over one engine step.
/// work : bool, default False
///     Keep each muscle's element work (``work()``).
/// names : list of str, optional
///     A name per muscle for error messages (e.g. the MuJoCo actuator's); by default
///     ``muscle 0``, ``muscle 1``, ...
///
/// Raises
/// ------
/// HillError
///     Bad options or an unknown variant or activation name.
#[pyclass(module = "hill._hill")]
#[derive(Debug)]
pub struct CoupledSet {
    muscles: Vec<CoupledMuscle>,
    names: Vec<String>,
}

/// The engine's per-muscle inputs of `reset` and `advance`.
const NAMES: [&str; 3] = ["l_mtc", "dot_l_mtc", "u"];

impl CoupledSet {
    /// Translate a batch failure: bad inputs are `HillError`s, failures during a step
    /// `IntegrationError`s with the time; the message starts with the muscle's name.
    fn error(&self, e: &BatchCosimError) -> PyErr {
        let who = match self.names.get(e.index) {
            Some(name) => format!("muscle '{name}'"),
            None => format!("muscle {}", e.index),
        };
        match &e.error {
            CosimError::Step(s) => arm_error_with(s, format!("{who}: {s}")),
            other => hill_error(format!("{who}: {other}")),
        }
    }
}

#[pymethods]
impl CoupledSet {
    #[new]
    #[pyo3(signature = (params, variant = "haeufle2014", activation = "none", tau_act = 0.01, rtol = 1e-9, atol = 1e-12, work = false, names = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        params: Vec<PyRef<'_, Params>>,
        variant: &str,
        activation: &str,
        tau_act: f64,
        rtol: f64,
        atol: f64,
        work: bool,
        names: Option<Vec<String>>,
    ) -> PyResult<Self> {
        let variant = crate::names::variant(variant)?;
        let model = activation_model(activation)?;
        let names = names.unwrap_or_default();
        if !names.is_empty() && names.len() != params.len() {
            return Err(hill_error(format!(
                "names has {} entries, expected one per muscle ({})",
                names.len(),
                params.len()
            )));
        }
        let mut dynamics = ActivationDynamics::new(model);
        dynamics.first_order.tau = tau_act;
        dynamics.validate().map_err(hill_error)?;
        let muscles = params
            .iter()
            .map(|p| {
                let m = CoupledMuscle::new(*p.muscle(), variant, dynamics);
                let m = if work { m.with_work() } else { m };
                m.with_tolerances(rtol, atol).map_err(hill_error)
            })
            .collect::<PyResult<_>>()?;
        Ok(CoupledSet { muscles, names })
    }

    fn __len__(&self) -> usize {
        self.muscles.len()
    }

    /// Start every muscle at time ``t`` (s): activation at rest, l_CE from the static
    /// equilibrium at ``l_mtc`` (m) under ``u``.
    fn reset(
        &mut self,
        t: f64,
        l_mtc: PyReadonlyArray1<'_, f64>,
        dot_l_mtc: PyReadonlyArray1<'_, f64>,
        u: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<()> {
        let ([l, v, u], _) = columns(NAMES, [&l_mtc, &dot_l_mtc, &u])?;
        reset_all(&mut self.muscles, t, l, v, u).map_err(|e| self.error(&e))
    }

    /// Advance every muscle over an engine step of ``dt`` (s) that ended at ``l_mtc``
    /// (m), ``dot_l_mtc`` (m/s), under ``u`` held over the step; write each new F_MTC (N)
    /// to ``f_mtc``.
    fn advance(
        &mut self,
        dt: f64,
        l_mtc: PyReadonlyArray1<'_, f64>,
        dot_l_mtc: PyReadonlyArray1<'_, f64>,
        u: PyReadonlyArray1<'_, f64>,
        mut f_mtc: PyReadwriteArray1<'_, f64>,
    ) -> PyResult<()> {
        let ([l, v, u], _) = columns(NAMES, [&l_mtc, &dot_l_mtc, &u])?;
        let f = f_mtc
            .as_slice_mut()
            .map_err(|_| hill_error("f_mtc must be a writable C-contiguous 1-D float64 array"))?;
        advance_all(&mut self.muscles, dt, l, v, u, f).map_err(|e| self.error(&e))
    }

    /// Return each muscle's element work since the last reset, one dict of floats (J)
    /// per muscle: w_ce, w_mtc, d_sde, de_see, de_pee, residual (hill-core's
    /// `MechanicalWork::TERMS`). Raises HillError unless the set was built with work=True.
    fn work<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.muscles
            .iter()
            .map(|m| {
                let w = m.work().ok_or_else(|| {
                    hill_error("element work is not tracked: build the set with work=True")
                })?;
                crate::energy::work_dict(py, w)
            })
            .collect()
    }

    /// Return one quantity per muscle: "l_ce", "q", "act", "f_mtc", "f_see", "f_sde",
    /// "dot_l_ce", "t" (float64) or "flags", "branch" (uint8 as float64 codes).
    fn column<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let get: fn(&CoupledMuscle) -> f64 = match name {
            "l_ce" => |m| m.l_ce(),
            "q" => |m| m.q(),
            "act" => |m| m.activation_state(),
            "t" => |m| m.t(),
            "f_mtc" => |m| m.output().f_mtc,
            "f_see" => |m| m.output().f_see,
            "f_sde" => |m| m.output().f_sde,
            "f_ce" => |m| m.output().f_ce,
            "f_pee" => |m| m.output().f_pee,
            "dot_l_ce" => |m| m.output().dot_l_ce,
            "flags" => |m| f64::from(m.output().flags.bits()),
            "branch" => |m| f64::from(m.output().branch as u8),
            "rhs_evals" => |m| m.rhs_evals() as f64,
            _ => return Err(hill_error(format!("unknown column '{name}'"))),
        };
        Ok(PyArray1::from_iter(py, self.muscles.iter().map(get)))
    }
}
