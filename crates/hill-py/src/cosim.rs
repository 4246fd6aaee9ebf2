//! `hill._hill.CoupledSet`: hill-core's co-simulation set (the muscle bank with its states)
//! for an engine driven from Python (`hill.mujoco.MuscleSet` builds on it).
//!
//! One call advances every muscle of the set over one engine step (hill-core's
//! `cosim::CoupledSet::advance`), so a Python coupling does no per-muscle work.

use hill_core::ActivationDynamics;
use hill_core::bank::{BankError, MuscleBank};
use hill_core::cosim;
use numpy::{PyArray1, PyReadonlyArray1, PyReadwriteArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::batch::columns;
use crate::errors::hill_error;
use crate::names::activation_model;
use crate::params::Params;

/// Muscles whose CE lengths (and activation states) an engine advances step by step.
///
/// The building block of ``hill.mujoco.MuscleSet`` (use that); see hill-core's ``bank``
/// and ``cosim`` modules for the scheme (a fixed-cost, L-stable second-order step that
/// never leaves the model's domain).
///
/// Parameters
/// ----------
/// params : list of Params
///     One entry per muscle.
/// variant : {"haeufle2014", "previous"}, default "haeufle2014"
///     The model variant.
/// activation : {"none", "first-order", "hatze", "umberger", "millard"}, default "none"
///     Activation dynamics (with them, ``u`` is the stimulation).
/// tau_act : float, default 0.01
///     First-order activation time constant (s).
/// substeps : int, default 1
///     Sub-steps of the scheme per engine step (1 to 64).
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
    set: cosim::CoupledSet,
    names: Vec<String>,
}

/// The engine's per-muscle inputs of `reset` and `advance`.
const NAMES: [&str; 3] = ["l_mtc", "dot_l_mtc", "u"];

impl CoupledSet {
    /// Translate a failure into a `HillError` whose message starts with the muscle's name.
    fn error(&self, e: &BankError) -> PyErr {
        let who = match self.names.get(e.index) {
            Some(name) => format!("muscle '{name}'"),
            None => format!("muscle {}", e.index),
        };
        hill_error(format!("{who}: {}", e.error))
    }
}

#[pymethods]
impl CoupledSet {
    #[new]
    #[pyo3(signature = (params, variant = "haeufle2014", activation = "none", tau_act = 0.01, substeps = 1, work = false, names = None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        params: Vec<PyRef<'_, Params>>,
        variant: &str,
        activation: &str,
        tau_act: f64,
        substeps: u32,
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
        dynamics.millard.tau_act = tau_act;
        dynamics.validate().map_err(hill_error)?;
        let muscles: Vec<_> = params.iter().map(|p| *p.muscle()).collect();
        let bank = MuscleBank::new(variant, &muscles, &vec![dynamics; muscles.len()])
            .map_err(|e| hill_error(e.to_string()))?
            .with_substeps(substeps)
            .map_err(hill_error)?;
        let set = cosim::CoupledSet::new(bank);
        Ok(CoupledSet { set: if work { set.with_work() } else { set }, names })
    }

    fn __len__(&self) -> usize {
        self.set.len()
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
        self.set.reset(t, l, v, u).map_err(|e| self.error(&e))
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
        if f.len() != self.set.len() {
            return Err(hill_error(format!(
                "f_mtc has {} entries, expected one per muscle ({})",
                f.len(),
                self.set.len()
            )));
        }
        self.set.advance(dt, l, v, u).map_err(|e| self.error(&e))?;
        for (i, f) in f.iter_mut().enumerate() {
            *f = self.set.output(i).f_mtc;
        }
        Ok(())
    }

    /// Return each muscle's element work since the last reset, one dict of floats (J)
    /// per muscle: w_ce, w_mtc, d_sde, de_see, de_pee, residual (hill-core's
    /// `MechanicalWork::TERMS`). Raises HillError unless the set was built with work=True.
    fn work<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        (0..self.set.len())
            .map(|i| {
                let w = self.set.work(i).ok_or_else(|| {
                    hill_error("element work is not tracked: build the set with work=True")
                })?;
                crate::energy::work_dict(py, w)
            })
            .collect()
    }

    /// Return one quantity per muscle: "l_ce", "q", "act", "f_mtc", "f_see", "f_pee",
    /// "f_ce", "f_sde", "dot_l_ce", "t" (float64) or "flags", "branch", "limits" (uint8
    /// codes as float64).
    fn column<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let s = &self.set;
        let get = |i: usize| -> Option<f64> {
            let o = s.output(i);
            Some(match name {
                "l_ce" => s.l_ce()[i],
                "q" => s.q()[i],
                "act" => s.activation_state()[i],
                "t" => s.t(),
                "f_mtc" => o.f_mtc,
                "f_see" => o.f_see,
                "f_sde" => o.f_sde,
                "f_ce" => o.f_ce,
                "f_pee" => o.f_pee,
                "dot_l_ce" => o.dot_l_ce,
                "flags" => f64::from(s.flags(i)),
                "branch" => f64::from(o.branch as u8),
                "limits" => f64::from(s.limits()[i]),
                _ => return None,
            })
        };
        let values: Option<Vec<f64>> = (0..s.len()).map(get).collect();
        match values {
            Some(v) => Ok(PyArray1::from_vec(py, v)),
            None if s.is_empty() => Ok(PyArray1::from_vec(py, vec![])),
            None => Err(hill_error(format!("unknown column '{name}'"))),
        }
    }
}
