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
mod names;
mod params;
mod scenario;
mod sweep;
mod threads;

/// Return the names of the flags set in a ``flags`` value.
///
/// Parameters
/// ----------
/// bits : int
///     A value of ``MtcResult.flags`` or a ``*_flags`` series (``hill.Flag`` bits), in
///     0..255.
///
/// Returns
/// -------
/// list of str
///     The lower-case names of the set bits, lowest bit first (``hill.Flag`` member
///     names in lower case).
///
/// Raises
/// ------
/// HillError
///     ``bits`` outside 0..255 (flags are uint8).
/// TypeError
///     ``bits`` is not an integer.
///
/// See Also
/// --------
/// Flag : The same bits as an ``enum.IntFlag``.
///
/// Examples
/// --------
/// >>> import hill
/// >>> hill.flag_names(0)
/// []
/// >>> hill.flag_names(hill.FLAG_NEGATIVE_FORCE | hill.FLAG_SEE_SLACK)
/// ['negative_force', 'see_slack']
/// >>> hill.flag_names(-1)
/// Traceback (most recent call last):
///     ...
/// hill.HillError: invalid bits = -1: must be an integer in 0..=255
#[pyfunction]
fn flag_names(bits: &Bound<'_, PyAny>) -> PyResult<Vec<&'static str>> {
    let bits = flag_bits(bits)?;
    let mut names: Vec<&'static str> = Flags::from_bits_truncate(bits).names().collect();
    if bits & evaluate::INVALID_INPUT != 0 {
        names.push("invalid_input");
    }
    Ok(names)
}

/// Check a Python bit-set argument: an integer in `0..=255` (a NumPy integer too).
///
/// # Errors
/// `TypeError` for a non-integer (a bool included), `HillError` naming the value outside
/// the range (instead of Python's `OverflowError`).
pub(crate) fn flag_bits(bits: &Bound<'_, PyAny>) -> PyResult<u8> {
    let is_int = !bits.is_instance_of::<pyo3::types::PyBool>()
        && (bits.is_instance_of::<pyo3::types::PyInt>() || bits.hasattr("__index__")?);
    if !is_int {
        let ty = bits.get_type().name()?;
        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "bits must be an integer, got {ty}"
        )));
    }
    let value = bits.call_method0("__index__")?;
    value.extract::<u8>().map_err(|_| {
        let shown = value.repr().map_or_else(|_| "?".to_owned(), |r| r.to_string());
        errors::hill_error(format!("invalid bits = {shown}: must be an integer in 0..=255"))
    })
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
    m.add("InvalidStateError", py.get_type::<errors::InvalidStateError>())?;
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
    let variants: Vec<&str> = ModelVariant::ALL.iter().map(|v| v.name()).collect();
    m.add("VARIANTS", pyo3::types::PyTuple::new(py, &variants)?)?;
    m.add("MODELS", pyo3::types::PyTuple::new(py, variants)?)?;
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
