//! `hill._hill.CoupledSet`: hill-core's co-simulation muscles for an engine driven from
//! Python (`hill.mujoco.MuscleSet` builds on it).
//!
//! One call advances every muscle of the set over one engine step (hill-core's
//! `cosim::advance_all`), so a Python coupling does no per-muscle work.

use hill_core::cosim::{BatchCosimError, CosimError, CoupledMuscle, advance_all, reset_all};
use hill_core::{ActivationDynamics, ActivationModel};
use numpy::{PyArray1, PyReadonlyArray1, PyReadwriteArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::batch::{columns, variant};
use crate::errors::{arm_error, hill_error};
use crate::params::Params;

/// CoupledSet(params, model="haeufle2014", activation="none", tau_act=0.01, rtol=1e-9,
/// atol=1e-12, work=False): muscles whose CE lengths (and activation states) an engine
/// advances step by step; see hill-core's `cosim` module for the scheme. With work=True
/// each muscle keeps a ledger of its element work (`work()`).
#[pyclass(module = "hill._hill")]
#[derive(Debug)]
pub struct CoupledSet {
    muscles: Vec<CoupledMuscle>,
}

/// The engine's per-muscle inputs of `reset` and `advance`.
const NAMES: [&str; 3] = ["l_mtc", "dot_l_mtc", "u"];

/// Translate a batch failure: bad inputs are `HillError`s, failures during a step
/// `IntegrationError`s with the time; the message starts with the muscle index.
fn batch_error(py: Python<'_>, e: &BatchCosimError) -> PyErr {
    let err = match &e.error {
        CosimError::Step(s) => arm_error(py, s),
        other => hill_error(other),
    };
    let msg = format!("muscle {}: {}", e.index, err.value(py));
    let new = if matches!(e.error, CosimError::Step(_)) {
        let n = crate::errors::IntegrationError::new_err(msg);
        if let Ok(t) = err.value(py).getattr("t") {
            let _ = n.value(py).setattr("t", t);
        }
        n
    } else {
        hill_error(msg)
    };
    let _ = new.value(py).setattr("index", e.index);
    new
}

#[pymethods]
impl CoupledSet {
    #[new]
    #[pyo3(signature = (params, model = "haeufle2014", activation = "none", tau_act = 0.01, rtol = 1e-9, atol = 1e-12, work = false))]
    fn new(
        params: Vec<PyRef<'_, Params>>,
        model: &str,
        activation: &str,
        tau_act: f64,
        rtol: f64,
        atol: f64,
        work: bool,
    ) -> PyResult<Self> {
        let variant = variant(model)?;
        let model = ActivationModel::from_name(activation).ok_or_else(|| {
            hill_error(format!(
                "unknown activation '{activation}': expected 'none', 'first-order' or 'hatze'"
            ))
        })?;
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
        Ok(CoupledSet { muscles })
    }

    fn __len__(&self) -> usize {
        self.muscles.len()
    }

    /// Start every muscle at time `t` (s): activation at rest, l_CE from the static
    /// equilibrium at l_mtc (m) under u.
    fn reset(
        &mut self,
        py: Python<'_>,
        t: f64,
        l_mtc: PyReadonlyArray1<'_, f64>,
        dot_l_mtc: PyReadonlyArray1<'_, f64>,
        u: PyReadonlyArray1<'_, f64>,
    ) -> PyResult<()> {
        let ([l, v, u], _) = columns(NAMES, [&l_mtc, &dot_l_mtc, &u])?;
        reset_all(&mut self.muscles, t, l, v, u).map_err(|e| batch_error(py, &e))
    }

    /// Advance every muscle over an engine step of dt (s) that ended at l_mtc (m),
    /// dot_l_mtc (m/s), under u held over the step; write each new F_MTC (N) to f_mtc.
    fn advance(
        &mut self,
        py: Python<'_>,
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
        advance_all(&mut self.muscles, dt, l, v, u, f).map_err(|e| batch_error(py, &e))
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
