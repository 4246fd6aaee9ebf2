//! The string options of the Python API (`variant`, `activation`, `geometry`, `energy`)
//! parsed into hill-core's enums; an unknown name is a `HillError` that lists the names the
//! core knows, so a new core variant shows up in the message without a change here.

use hill_core::arm::Geometry;
use hill_core::energy::EnergyModel;
use hill_core::{ActivationModel, ModelVariant};
use hill_io::alternatives;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;

use crate::errors::hill_error;

/// Return `names` quoted as Python strings: `'a', 'b' or 'c'`.
fn quoted<'a>(names: impl IntoIterator<Item = &'a str>) -> String {
    alternatives(names, "'")
}

/// Parse a model variant (`haeufle2014`, `previous`).
///
/// # Errors
/// `HillError` for an unknown name, listing [`ModelVariant::ALL`].
pub fn variant(name: &str) -> PyResult<ModelVariant> {
    ModelVariant::from_name(name).ok_or_else(|| {
        let known = quoted(ModelVariant::ALL.iter().map(|v| v.name()));
        hill_error(format!("unknown variant '{name}': expected {known}"))
    })
}

/// Parse an activation model (`none`, `first-order`, `hatze`, `umberger`, `millard`).
///
/// # Errors
/// `HillError` for an unknown name, listing [`ActivationModel::ALL`].
pub fn activation_model(name: &str) -> PyResult<ActivationModel> {
    ActivationModel::from_name(name).ok_or_else(|| {
        let known = quoted(ActivationModel::ALL.iter().map(|a| a.name()));
        hill_error(format!("unknown activation '{name}': expected {known}"))
    })
}

/// Parse a Python `activation` value (a str) into an activation model.
///
/// # Errors
/// `TypeError` for a non-string, `HillError` for an unknown name.
pub fn activation(value: &Bound<'_, PyAny>) -> PyResult<ActivationModel> {
    let name: String =
        value.extract().map_err(|_| PyTypeError::new_err("activation must be a str"))?;
    activation_model(&name)
}

/// Parse a Python `geometry` value (`polynomials`, `sites`).
///
/// # Errors
/// `TypeError` for a non-string, `HillError` for an unknown name listing [`Geometry::ALL`].
pub fn geometry(value: &Bound<'_, PyAny>) -> PyResult<Geometry> {
    let name: String =
        value.extract().map_err(|_| PyTypeError::new_err("geometry must be a str"))?;
    Geometry::from_name(&name).ok_or_else(|| {
        let known = quoted(Geometry::ALL.iter().map(|g| g.name()));
        hill_error(format!("unknown geometry '{name}': expected {known}"))
    })
}

/// Parse a metabolic energy model (`haeufle2020`, `umberger2003`).
///
/// # Errors
/// `HillError` for an unknown name, listing [`EnergyModel::ALL`].
pub fn energy_model(name: &str) -> PyResult<EnergyModel> {
    EnergyModel::from_name(name).ok_or_else(|| {
        let known = quoted(EnergyModel::ALL.iter().map(|e| e.name()));
        hill_error(format!("unknown energy model '{name}': expected {known}"))
    })
}
