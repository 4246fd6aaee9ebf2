//! Float functions that dispatch to `std` or `libm`, as selected by the crate features:
//! `sqrt` (error norm), `exp` and `ln` (step-size controller), `powf` (initial step) from
//! `std` or `libm`;
//! `abs`, `min` and `max` from `core`. Public so that crates built on this one (the muscle
//! model of `hill-core`) use the same float backend instead of a copy of this shim.

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("hill-ode needs one of the features `std` or `libm` for its float functions");

/// `e^x`.
#[inline(always)]
pub fn exp(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.exp()
    }
    #[cfg(all(not(feature = "std"), feature = "libm"))]
    {
        libm::exp(x)
    }
}

/// Natural logarithm `ln x`.
#[inline(always)]
pub fn ln(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.ln()
    }
    #[cfg(all(not(feature = "std"), feature = "libm"))]
    {
        libm::log(x)
    }
}

/// `x^y` for real `y`.
#[inline(always)]
pub fn powf(x: f64, y: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.powf(y)
    }
    #[cfg(all(not(feature = "std"), feature = "libm"))]
    {
        libm::pow(x, y)
    }
}

/// `√x`.
#[inline(always)]
pub fn sqrt(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.sqrt()
    }
    #[cfg(all(not(feature = "std"), feature = "libm"))]
    {
        libm::sqrt(x)
    }
}

/// `sin x` (x in rad).
#[inline(always)]
pub fn sin(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.sin()
    }
    #[cfg(all(not(feature = "std"), feature = "libm"))]
    {
        libm::sin(x)
    }
}

/// `cos x` (x in rad).
#[inline(always)]
pub fn cos(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.cos()
    }
    #[cfg(all(not(feature = "std"), feature = "libm"))]
    {
        libm::cos(x)
    }
}

/// `|x|` (in `core`).
#[inline(always)]
pub fn abs(x: f64) -> f64 {
    x.abs()
}

/// `min(x, y)`, ignoring a NaN operand (IEEE `minNum`; in `core`).
#[inline(always)]
pub fn min(x: f64, y: f64) -> f64 {
    x.min(y)
}

/// `max(x, y)`, ignoring a NaN operand (IEEE `maxNum`; in `core`).
#[inline(always)]
pub fn max(x: f64, y: f64) -> f64 {
    x.max(y)
}
