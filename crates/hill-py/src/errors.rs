//! The exception tree (`python/hill/_errors.py`, imported here) and the translation of
//! core errors into it; deprecation warnings of renamed keywords and attributes.
//!
//! The classes are defined in Python so that their attributes (`InvalidStateError.index`,
//! `.multi_index`, `.reason`; `IntegrationError.t`) are set by their constructors and
//! survive pickling; this file only builds instances of them.

use core::fmt::Display;
use std::ffi::CString;

use hill_core::arm::SimulationError;
use hill_io::{GridFileError, ParamsFileError};
use pyo3::exceptions::{PyDeprecationWarning, PyFileNotFoundError, PyOSError};
use pyo3::prelude::*;

pyo3::import_exception!(hill._errors, HillError);
pyo3::import_exception!(hill._errors, InvalidStateError);
pyo3::import_exception!(hill._errors, IntegrationError);

/// Return a `HillError` carrying `message`.
pub fn hill_error(message: impl Display) -> PyErr {
    HillError::new_err(message.to_string())
}

/// Return an `IntegrationError(message, t)`: a simulation that failed at time `t` (s).
pub fn integration_error(message: impl Display, t: f64) -> PyErr {
    IntegrationError::new_err((message.to_string(), t))
}

/// Run `state(i)` for every `i` in `0..n` with the GIL released; the first failure ends
/// the loop and is raised as that state's [`state_error`].
pub fn each_state(
    py: Python<'_>,
    n: usize,
    mut state: impl FnMut(usize) -> Result<(), hill_core::HillError> + Send,
) -> PyResult<()> {
    py.detach(|| (0..n).try_for_each(|i| state(i).map_err(|e| (i, e))))
        .map_err(|(i, e)| state_error(i, e, false))
}

/// Return the `InvalidStateError` of a batch that failed at flat state `index`.
///
/// Its `multi_index` is `(index,)`, or `()` for a scalar call, whose message is then the
/// reason alone; `python/hill/__init__.py` re-raises it with the N-d index of its shape.
pub fn state_error(index: usize, reason: impl Display, scalar: bool) -> PyErr {
    let reason = reason.to_string();
    let (message, multi) = if scalar {
        (reason.clone(), Vec::new())
    } else {
        (format!("state {index}: {reason}"), vec![index])
    };
    InvalidStateError::new_err((message, index, multi, reason))
}

/// Translate an arm-simulation error: set-up problems are `HillError`s, everything that
/// happened while integrating is an `IntegrationError` with the time as attribute `t`.
pub fn arm_error(e: &SimulationError) -> PyErr {
    arm_error_with(e, e)
}

/// As [`arm_error`], with `message` instead of the error's own text.
pub fn arm_error_with(e: &SimulationError, message: impl Display) -> PyErr {
    match *e {
        SimulationError::Model { t, .. } | SimulationError::Integration { t, .. } => {
            integration_error(message, t)
        }
        _ => hill_error(message),
    }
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

/// Warn that `old` is deprecated in favour of `new` (a `DeprecationWarning` pointing at the
/// Python caller); `what` names where, e.g. `"ArmModel()"` or `"Params.v_PEE"`.
///
/// # Errors
/// When warnings are turned into errors (`-W error`), the warning itself.
pub fn deprecated(py: Python<'_>, what: &str, old: &str, new: &str) -> PyResult<()> {
    let message = format!(
        "{what}: '{old}' is deprecated and will be removed in the next release; use '{new}'"
    );
    let message = CString::new(message).map_err(hill_error)?;
    PyErr::warn(py, &py.get_type::<PyDeprecationWarning>(), &message, 1)
}
