//! Float functions on `std` or `libm` (the crate features `std` / `libm`, passed on to
//! `hill-ode`): the integrator's shim `hill_ode::math`, shared so that the model and the
//! integrator use one float backend.

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("hill-core needs one of the features `std` or `libm` for its float functions");

pub(crate) use hill_ode::math::{abs, cos, exp, powf, sin, sqrt};
