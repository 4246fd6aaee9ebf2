//! Python bindings of hill-core: the extension module `hill._hill`.
//!
//! Every function here only translates: Python objects and NumPy arrays in, slices to
//! hill-core, new arrays out. The public Python API (broadcasting, result objects) is
//! `python/hill/__init__.py`; the stubs are `python/hill/_hill.pyi`.

use hill_core::{ActivationModel, Flags, ModelVariant};
use pyo3::prelude::*;

mod arm;
mod batch;
mod cosim;
mod energy;
mod errors;
mod evaluate;
mod jacobian;
mod params;
mod scenario;
mod sweep;
mod threads;

/// Return the names of the flags set in `bits` (see hill.Flag and the FLAG_* constants).
#[pyfunction]
fn flag_names(bits: u8) -> Vec<&'static str> {
    let mut names: Vec<&'static str> = Flags::from_bits_truncate(bits).names().collect();
    if bits & evaluate::INVALID_INPUT != 0 {
        names.push("invalid_input");
    }
    names
}

/// Every flag as (name, bit): hill-core's `Flags`, then `INVALID_INPUT` (errors="nan").
fn flags() -> Vec<(&'static str, u8)> {
    let core = (0..8)
        .map(|k| 1u8 << k)
        .filter(|&b| b != evaluate::INVALID_INPUT)
        .filter_map(|bit| Flags::from_bits_truncate(bit).names().next().map(|name| (name, bit)));
    core.chain([("invalid_input", evaluate::INVALID_INPUT)]).collect()
}

/// The extension module: classes, functions, exceptions and constants of `hill`.
#[pymodule]
fn _hill(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("HillError", py.get_type::<errors::HillError>())?;
    m.add("IntegrationError", py.get_type::<errors::IntegrationError>())?;
    m.add_class::<params::Params>()?;
    m.add_class::<scenario::ArmScenario>()?;
    m.add_class::<arm::ArmModel>()?;
    m.add_class::<evaluate::MtcResult>()?;
    m.add_function(wrap_pyfunction!(evaluate::evaluate, m)?)?;
    m.add_class::<cosim::CoupledSet>()?;
    m.add_function(wrap_pyfunction!(batch::equilibrium_l_ce_flat, m)?)?;
    m.add_function(wrap_pyfunction!(batch::_bench_batch, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_arm_flat, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::read_grid, m)?)?;
    m.add_function(wrap_pyfunction!(flag_names, m)?)?;
    jacobian::register(m)?;
    m.add_function(wrap_pyfunction!(energy::simulate_driven_flat, m)?)?;
    m.add_function(wrap_pyfunction!(energy::simulate_plantarflexion_flat, m)?)?;
    let all = pyo3::types::PyDict::new(py);
    for (name, bit) in flags() {
        m.add(format!("FLAG_{}", name.to_uppercase()).as_str(), bit)?;
        all.set_item(name.to_uppercase(), bit)?;
    }
    m.add("FLAGS", all)?;
    m.add("BRANCH_CONCENTRIC", 0u8)?;
    m.add("BRANCH_ECCENTRIC", 1u8)?;
    let models: Vec<&str> = ModelVariant::ALL.iter().map(|v| v.name()).collect();
    m.add("MODELS", pyo3::types::PyTuple::new(py, models)?)?;
    let acts: Vec<&str> = ActivationModel::ALL.iter().map(|a| a.name()).collect();
    m.add("ACTIVATIONS", pyo3::types::PyTuple::new(py, acts)?)?;
    let paper = pyo3::types::PyDict::new(py);
    for (v, t_reach, omega_max) in hill_core::arm::PAPER {
        paper.set_item(v.name(), (t_reach, omega_max))?;
    }
    m.add("PAPER", paper)?;
    let keys: Vec<&str> = std::iter::once("model").chain(hill_core::Summary::KEYS).collect();
    m.add("SUMMARY_KEYS", pyo3::types::PyTuple::new(py, keys)?)?;
    let series: Vec<&str> =
        hill_core::arm::MuscleSample::SERIES.into_iter().chain(["branch", "flags"]).collect();
    m.add("MUSCLE_SERIES", pyo3::types::PyTuple::new(py, series)?)?;
    let energies: Vec<&str> =
        hill_core::energy::EnergyModel::ALL.iter().map(|e| e.name()).collect();
    m.add("ENERGY_MODELS", pyo3::types::PyTuple::new(py, energies)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
