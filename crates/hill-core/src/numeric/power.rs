//! Powers `x^ν` of the model (`ν_PEE`, `ν_SEE`, `ν_CE` of Eq. 2, 12, 14), classified once
//! per muscle so that the common values (1, 1.5, 2, 2.5, 3) use products of `x` and `√x`
//! instead of `powf`, with their closed-form slopes `ν x^(ν−1)` for the dual numbers.

use super::math;
use super::real::Real;

/// An exponent `ν`, classified once so that the common values avoid `powf`.
///
/// The 2014 set uses ν = 1.5, 2.5 (PEE and SEE) and 3.0; their products of `x` and
/// `√x` agree with `powf` to a few ulps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Power {
    /// `x^1`.
    One,
    /// `x^1.5 = x √x`.
    ThreeHalves,
    /// `x^2`.
    Two,
    /// `x^2.5 = x² √x`.
    FiveHalves,
    /// `x^3`.
    Three,
    /// Any other exponent, through `powf`.
    General(f64),
}

impl Power {
    /// Classify the exponent `nu`.
    pub(crate) fn new(nu: f64) -> Self {
        match nu {
            1.0 => Power::One,
            1.5 => Power::ThreeHalves,
            2.0 => Power::Two,
            2.5 => Power::FiveHalves,
            3.0 => Power::Three,
            _ => Power::General(nu),
        }
    }

    /// Return `x^ν` for `x ≥ 0` (NaN stays NaN).
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn of(self, x: f64) -> f64 {
        match self {
            Power::General(nu) => math::powf(x, nu),
            p => p.of_exact(x),
        }
    }

    /// Return `d(x^ν)/dx = ν x^(ν−1)` for `x ≥ 0` in closed form (`1.5 √x` for `x √x`), so
    /// that `x = 0` gives `0` for `ν > 1`, `1` for `ν = 1` and `+∞` for `ν < 1` — never `0 · ∞`.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn slope(self, x: f64) -> f64 {
        match self {
            Power::General(nu) => nu * math::powf(x, nu - 1.0),
            p => p.slope_exact(x),
        }
    }

    /// [`Self::of`] for the exact forms, on any [`Real`] (`General` is the caller's case).
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn of_exact<R: Real>(self, x: R) -> R {
        match self {
            Power::One | Power::General(_) => x,
            Power::ThreeHalves => x * x.sqrt(),
            Power::Two => x * x,
            Power::FiveHalves => x * x * x.sqrt(),
            Power::Three => x * x * x,
        }
    }

    /// [`Self::slope`] for the exact forms, on any [`Real`].
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn slope_exact<R: Real>(self, x: R) -> R {
        match self {
            Power::One | Power::General(_) => x.constant(1.0),
            Power::ThreeHalves => x.sqrt() * 1.5,
            Power::Two => x * 2.0,
            Power::FiveHalves => x * x.sqrt() * 2.5,
            Power::Three => x * x * 3.0,
        }
    }
}

/// The exponent of the muscles of one chunk of lanes: one for all of them, or one per lane
/// (a gathered chunk of muscles with different exponents; up to 8 lanes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum LanePower {
    /// Every lane uses this exponent.
    Uniform(Power),
    /// Lane `i` uses exponent `i`.
    Mixed([Power; 8]),
}

impl LanePower {
    /// The exponent of `L ≤ 8` lanes, lane `i` from `p(i)`.
    pub(crate) fn gather(lanes: usize, p: impl Fn(usize) -> Power) -> Self {
        let first = p(0);
        if (1..lanes).all(|i| p(i) == first) {
            LanePower::Uniform(first)
        } else {
            let mut all = [first; 8];
            for (i, q) in all.iter_mut().enumerate().take(lanes) {
                *q = p(i);
            }
            LanePower::Mixed(all)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_paths_agree_with_powf_to_a_few_ulps() {
        for nu in [1.0, 1.5, 2.0, 2.5, 3.0, 2.7] {
            let p = Power::new(nu);
            for i in 0..=1000 {
                let x = i as f64 * 1e-3 * 3.7;
                let (fast, reference) = (p.of(x), math::powf(x, nu));
                assert!((fast - reference).abs() <= 4.0 * f64::EPSILON * reference, "{nu} {x}");
            }
        }
        assert_eq!(Power::new(2.7), Power::General(2.7));
    }

    #[test]
    fn slopes_match_central_differences() {
        for nu in [1.0, 1.5, 2.0, 2.5, 3.0, 2.7] {
            let p = Power::new(nu);
            for x in [0.01, 0.3, 1.0, 2.2] {
                let h = 1e-6 * x;
                let fd = (p.of(x + h) - p.of(x - h)) / (2.0 * h);
                assert!((p.slope(x) - fd).abs() <= 1e-8 * fd.abs(), "{nu} {x}");
            }
            // Finite at zero for ν ≥ 1.
            assert!(p.slope(0.0).is_finite(), "{nu}");
        }
    }

    #[test]
    fn nan_and_negative_bases_are_not_turned_into_numbers() {
        for nu in [1.5, 2.5, 2.7] {
            assert!(Power::new(nu).of(f64::NAN).is_nan());
        }
        // x ≥ 0 is a precondition; a negative base gives NaN for non-integer exponents.
        assert!(Power::new(2.7).of(-1.0).is_nan());
        assert!(Power::new(1.5).of(-1.0).is_nan());
    }
}
