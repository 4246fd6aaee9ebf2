//! Numerical building blocks, none of them muscle-specific: `math` (float functions on
//! `std` or `libm`), `lanes` (fixed-width `f64` lanes and a vectorised `exp` for the batch kernel), `power` (`x^ν` with exact fast paths for the model's exponents) and
//! `roots` (Brent's bracketed root finder, shared with the integrator: re-exported from
//! `hill_ode::roots`).

pub(crate) mod lanes;
pub(crate) mod math;
pub(crate) mod power;

pub(crate) use hill_ode::roots;
