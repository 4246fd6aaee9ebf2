//! Numerical building blocks, none of them muscle-specific: the number type the model is
//! written in (`real`: [`real::Real`] for scalars, lanes and duals), its lane types
//! (`lanes`: portable arrays; `native`: AVX2/AVX-512 registers on x86-64), forward-mode
//! dual numbers (`dual`), `e^x` for every coefficient type (`exp`), `x^ν` with exact fast
//! paths for the model's exponents (`power`), the float functions on `std` or `libm`
//! (`math`), and Brent's bracketed root finder (`roots`, shared with the integrator).

pub(crate) mod dual;
pub(crate) mod exp;
pub(crate) mod lanes;
pub(crate) mod math;
#[cfg(target_arch = "x86_64")]
pub(crate) mod native;
pub(crate) mod power;
pub(crate) mod real;
#[cfg(test)]
pub(crate) mod reference;

pub(crate) use hill_ode::roots;
