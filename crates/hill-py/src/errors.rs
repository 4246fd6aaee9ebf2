//! The exception tree and the translation of core errors into it.

use core::fmt::Display;

use hill_core::arm::ArmError;
use hill_io::{GridFileError, ParamsFileError};
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    hill,
    HillError,
    PyValueError,
    "An invalid parameter, input or scenario; the message names the quantity, its value and the allowed range."
);

pyo3::create_exception!(
    hill,
    IntegrationError,
    HillError,
    "An arm simulation failed during the integration; the attribute `t` holds the time (s)."
);

/// Return a `HillError` carrying `message`.
pub fn hill_error(message: impl Display) -> PyErr {
    HillError::new_err(message.to_string())
}

/// Run `state(i)` for every `i` in `0..n` with the GIL released; the first failure ends
/// the loop and is raised as that state's [`state_error`].
pub fn each_state(
    py: Python<'_>,
    n: usize,
    mut state: impl FnMut(usize) -> Result<(), hill_core::HillError> + Send,
) -> PyResult<()> {
    py.detach(|| (0..n).try_for_each(|i| state(i).map_err(|e| (i, e))))
        .map_err(|(i, e)| state_error(py, i, e, false))
}

/// Return the `HillError` of a batch that failed at state `index`.
///
/// The exception has the attributes `index` (flat index), `multi_index` (`(index,)`, or
/// `()` for a scalar call) and `reason` (the core's message). A scalar call's message is
/// the reason alone.
pub fn state_error(py: Python<'_>, index: usize, reason: impl Display, scalar: bool) -> PyErr {
    let reason = reason.to_string();
    let err = HillError::new_err(if scalar {
        reason.clone()
    } else {
        format!("state {index}: {reason}")
    });
    let value = err.value(py);
    // Setting attributes on a fresh exception instance cannot fail in practice; if it
    // did, the message still carries the index.
    let _ = value.setattr("index", index);
    let multi: Vec<usize> = if scalar { Vec::new() } else { vec![index] };
    let _ = pyo3::types::PyTuple::new(py, multi).map(|t| value.setattr("multi_index", t));
    let _ = value.setattr("reason", reason);
    err
}

/// Translate an arm-simulation error: set-up problems are `HillError`s, everything that
/// happened while integrating is an `IntegrationError` with the time as attribute `t`.
pub fn arm_error(py: Python<'_>, e: &ArmError) -> PyErr {
    let t = match *e {
        ArmError::Model { t, .. } | ArmError::Integration { t, .. } => t,
        _ => return hill_error(e),
    };
    let err = IntegrationError::new_err(e.to_string());
    let _ = err.value(py).setattr("t", t);
    err
}

/// Translate a parameter-file error: unreadable files are `OSError`s, the rest `HillError`s.
pub fn file_error(e: &ParamsFileError) -> PyErr {
    match e.cause() {
        ParamsFileError::Read { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(e.to_string())
        }
        ParamsFileError::Read { .. } => PyOSError::new_err(e.to_string()),
        _ => hill_error(e),
    }
}

/// Translate a grid-file error: unreadable files are `OSError`s, the rest `HillError`s.
pub fn grid_error(e: &GridFileError) -> PyErr {
    match e {
        GridFileError::Read { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(e.to_string())
        }
        GridFileError::Read { .. } => PyOSError::new_err(e.to_string()),
        _ => hill_error(e),
    }
}
