//! Float functions that dispatch to `std` or `libm`, as selected by the crate features.
//!
//! `abs`, `min` and `max` come from `core`; `sqrt` (error norm) and `powf` (step-size
//! controller) from `std` or `libm`.

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("hill-ode needs one of the features `std` or `libm` for its float functions");

/// `x^y` for real `y`.
#[inline(always)]
pub(crate) fn powf(x: f64, y: f64) -> f64 {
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
pub(crate) fn sqrt(x: f64) -> f64 {
    #[cfg(feature = "std")]
    {
        x.sqrt()
    }
    #[cfg(all(not(feature = "std"), feature = "libm"))]
    {
        libm::sqrt(x)
    }
}

/// `|x|` (in `core`).
#[inline(always)]
pub(crate) fn abs(x: f64) -> f64 {
    x.abs()
}

/// `min(x, y)`, ignoring a NaN operand (IEEE `minNum`; in `core`).
#[inline(always)]
pub(crate) fn min(x: f64, y: f64) -> f64 {
    x.min(y)
}

/// `max(x, y)`, ignoring a NaN operand (IEEE `maxNum`; in `core`).
#[inline(always)]
pub(crate) fn max(x: f64, y: f64) -> f64 {
    x.max(y)
}
