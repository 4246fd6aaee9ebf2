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
mod errors;
mod params;
mod scenario;
mod sweep;

/// Return the names of the flags set in `bits` (see the FLAG_* constants).
#[pyfunction]
fn flag_names(bits: u8) -> Vec<&'static str> {
    Flags::from_bits_truncate(bits).names().collect()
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
    m.add_class::<cosim::CoupledSet>()?;
    m.add_function(wrap_pyfunction!(batch::evaluate_flat, m)?)?;
    m.add_function(wrap_pyfunction!(batch::equilibrium_l_ce_flat, m)?)?;
    m.add_function(wrap_pyfunction!(batch::_bench_batch, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::sweep_arm_flat, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::read_grid, m)?)?;
    m.add_function(wrap_pyfunction!(flag_names, m)?)?;
    for bit in [1u8, 2, 4, 8] {
        if let Some(name) = Flags::from_bits_truncate(bit).names().next() {
            m.add(format!("FLAG_{}", name.to_uppercase()).as_str(), bit)?;
        }
    }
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
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
