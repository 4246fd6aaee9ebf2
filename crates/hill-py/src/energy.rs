//! Driven simulations and the plantarflexion experiment for Python: the functions behind `hill.simulate_driven` and `hill.simulate_plantarflexion`
//! (`python/hill/energy.py`). Everything is computed by hill-core; this file only
//! translates arguments and turns the samples into NumPy arrays.

use hill_core::activation::Umberger;
use hill_core::driven::{
    DrivenActivation, DrivenModel, DrivenRun, DrivenSample, Inputs, SampleHandling, plantarflexion,
};
use hill_core::energy::{EnergyModel, EnergyParams, EnergySpec, MechanicalWork};
use hill_core::{ModelVariant, Tolerances};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{arm_error, hill_error};
use crate::names::energy_model;
use crate::params::{Params, extract_number, unknown_keyword};

/// Return one muscle's element work as a dict of floats (J) keyed by `MechanicalWork::TERMS`:
/// `W_CE`, `W_MTC`, `D_SDE`, `ΔE_SEE`, `ΔE_PEE` and the balance residual
/// `W_CE − (W_MTC + ΔE_SEE + ΔE_PEE + D_SDE)`.
pub(crate) fn work_dict<'py>(py: Python<'py>, w: &MechanicalWork) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (key, x) in MechanicalWork::TERMS.into_iter().zip(w.terms()) {
        d.set_item(key, x)?;
    }
    Ok(d)
}

/// Return the sample handling named `name`.
fn handling(name: &str) -> PyResult<SampleHandling> {
    SampleHandling::from_name(name).ok_or_else(|| {
        hill_error(format!(
            "unknown sample_handling '{name}': expected 'intervals' or 'continuous'"
        ))
    })
}

/// Build the heat-model parameters: `spec` defaults for the muscle, then `changes` by name
/// (`FT`, `rho`, `tension`, `v_max_ST` shape the defaults; `h_AM`, `S`, …, `mass` override).
fn build_energy(
    py: Python<'_>,
    model: EnergyModel,
    f_max: f64,
    l_ce_opt: f64,
    changes: Option<&Bound<'_, PyDict>>,
) -> PyResult<(EnergyParams, f64)> {
    let mut spec = EnergySpec { model, ..EnergySpec::default() };
    let mut overrides = Vec::new();
    let valid: Vec<&str> = EnergySpec::NAMES.into_iter().chain(EnergyParams::NAMES).collect();
    for (key, value) in changes.into_iter().flat_map(|d| d.iter()) {
        let name: String = key.extract()?;
        let x = extract_number(&name, &value)?;
        if let Some(slot) = spec.get_mut(&name) {
            *slot = x;
        } else if EnergyParams::NAMES.contains(&name.as_str()) {
            overrides.push((name, x));
        } else {
            return Err(unknown_keyword(py, "energy_params", &name, &valid));
        }
    }
    let mut p = spec.params(f_max, l_ce_opt).map_err(hill_error)?;
    for (name, x) in overrides {
        if let Some(slot) = p.get_mut(&name) {
            *slot = x;
        }
    }
    p.validate().map_err(hill_error)?;
    Ok((p, spec.ft))
}

fn column<'py>(py: Python<'py>, samples: &[DrivenSample], i: usize) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, samples.iter().map(|s| s.values()[i]).collect())
}

/// Turn a run into a dict of arrays (DrivenSample::SERIES names) plus a summary dict.
fn run_dict<'py>(
    py: Python<'py>,
    run: &DrivenRun,
    model: &DrivenModel,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (i, name) in DrivenSample::SERIES.into_iter().enumerate() {
        d.set_item(name, column(py, &run.samples, i))?;
    }
    let flags: Vec<u8> = run.samples.iter().map(|s| s.mtc.flags.bits()).collect();
    d.set_item("flags", PyArray1::from_vec(py, flags))?;
    let s = &run.summary;
    let summary = PyDict::new(py);
    summary.set_item("energy_model", model.energy.map(|e| e.model.name()))?;
    summary.set_item("activation", model.activation.name())?;
    summary.set_item("model", model.variant.name())?;
    summary.set_item("mass", model.energy.map(|e| e.mass))?;
    summary.set_item("flags", s.flags.bits())?;
    summary.set_item("min_see_stretch", s.min_see_stretch)?;
    summary.set_item("l_ce_rel_min", s.l_ce_rel_range.0)?;
    summary.set_item("l_ce_rel_max", s.l_ce_rel_range.1)?;
    summary.set_item("efficiency", s.last.totals.efficiency())?;
    summary.set_item("rhs_evals", s.stats.nfev)?;
    summary.set_item("steps_accepted", s.stats.accepted)?;
    summary.set_item("steps_rejected", s.stats.rejected)?;
    summary.set_item("energy_balance_residual", s.last.work.residual())?;
    d.set_item("summary", summary)?;
    Ok(d)
}

/// Simulate one muscle driven by sampled l_MTC and u (use hill.simulate_driven instead).
#[pyfunction]
#[pyo3(signature = (params, t, l_mtc, u, *, variant, activation, tau_act, umberger_c1, umberger_c2,
                    energy, energy_params = None, rtol, atol, every, sample_handling))]
#[allow(clippy::too_many_arguments)]
pub fn simulate_driven_flat<'py>(
    py: Python<'py>,
    params: &Params,
    t: PyReadonlyArray1<'py, f64>,
    l_mtc: PyReadonlyArray1<'py, f64>,
    u: PyReadonlyArray1<'py, f64>,
    variant: &str,
    activation: &str,
    tau_act: f64,
    umberger_c1: Option<f64>,
    umberger_c2: Option<f64>,
    energy: Option<&str>,
    energy_params: Option<&Bound<'py, PyDict>>,
    rtol: f64,
    atol: f64,
    every: usize,
    sample_handling: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let muscle = *params.muscle();
    let p = muscle.params();
    let variant: ModelVariant = crate::names::variant(variant)?;
    let em = energy.map(energy_model).transpose()?.unwrap_or_default();
    let (ep, ft) = build_energy(py, em, p.f_max, p.l_ce_opt, energy_params)?;
    let mut umberger = Umberger::from_fast_twitch(ft);
    umberger.c1 = umberger_c1.unwrap_or(umberger.c1);
    umberger.c2 = umberger_c2.unwrap_or(umberger.c2);
    let act = DrivenActivation::from_name(activation, tau_act, umberger).ok_or_else(|| {
        hill_error(format!(
            "unknown activation '{activation}': expected 'none', 'first-order' or 'umberger'"
        ))
    })?;
    let driven = DrivenModel { muscle, variant, activation: act, energy: energy.map(|_| ep) };
    let handling = handling(sample_handling)?;
    let (t, l, u) = (t.as_array(), l_mtc.as_array(), u.as_array());
    let (t, l, u): (Vec<f64>, Vec<f64>, Vec<f64>) =
        (t.iter().copied().collect(), l.iter().copied().collect(), u.iter().copied().collect());
    let tol = Tolerances { rtol, atol };
    let run = py
        .detach(|| driven.run(&Inputs { t: &t, l_mtc: &l, u: &u }, tol, handling, every))
        .map_err(|e| arm_error(&e))?;
    run_dict(py, &run, &driven)
}

/// Run the plantarflexion experiment (use hill.simulate_plantarflexion instead).
///
/// Returns the run's dict (every 10 ms) plus "comparison": a dict of arrays t, measured,
/// predicted, measured_rel, predicted_rel at the ³¹P-MRS times.
#[pyfunction]
#[pyo3(signature = (energy, *, rtol, atol, sample_handling))]
pub fn simulate_plantarflexion_flat<'py>(
    py: Python<'py>,
    energy: &str,
    rtol: f64,
    atol: f64,
    sample_handling: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let em = energy_model(energy)?;
    let handling = handling(sample_handling)?;
    let model = plantarflexion::model(em).map_err(hill_error)?;
    let tol = Tolerances { rtol, atol };
    let (run, measured) = py
        .detach(|| -> Result<_, String> {
            let (t, l, u) = hill_io::signals::plantarflexion_inputs().map_err(|e| e.to_string())?;
            let measured =
                hill_io::signals::plantarflexion::measured().map_err(|e| e.to_string())?;
            let inputs = Inputs { t: &t, l_mtc: &l, u: &u };
            let run = model.run(&inputs, tol, handling, plantarflexion::OUTPUT_EVERY);
            Ok((run, measured))
        })
        .map_err(hill_error)?;
    let run = run.map_err(|e| arm_error(&e))?;
    let d = run_dict(py, &run, &model)?;
    let rows = plantarflexion::compare(&run.samples, &measured);
    let cmp = PyDict::new(py);
    let col = |f: fn(&plantarflexion::ComparisonRow) -> f64| {
        PyArray1::from_vec(py, rows.iter().map(f).collect())
    };
    cmp.set_item("t", col(|r| r.t))?;
    cmp.set_item("measured", col(|r| r.measured))?;
    cmp.set_item("predicted", col(|r| r.predicted))?;
    cmp.set_item("measured_rel", col(|r| r.measured_rel))?;
    cmp.set_item("predicted_rel", col(|r| r.predicted_rel))?;
    d.set_item("comparison", cmp)?;
    Ok(d)
}
