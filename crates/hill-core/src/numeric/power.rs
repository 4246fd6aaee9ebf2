//! `x^ν` for the exponents of the model (`ν_PEE`, `ν_SEE`, `ν_CE` of Eq. 2, 12, 14),
//! classified once per muscle so that the common values (1, 1.5, 2, 2.5, 3) use products
//! of `x` and `√x` instead of `powf`.

use crate::numeric::math;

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

    /// Return `x^ν` for `x ≥ 0`.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn of(self, x: f64) -> f64 {
        match self {
            Power::One => x,
            Power::ThreeHalves => x * math::sqrt(x),
            Power::Two => x * x,
            Power::FiveHalves => x * x * math::sqrt(x),
            Power::Three => x * x * x,
            // The SIMD kernel's `exp(ν ln x)`, so both paths agree bit for bit.
            Power::General(nu) => crate::numeric::lanes::powf_one(x, nu),
        }
    }
}

impl Power {
    /// Return `d(x^ν)/dx = ν x^(ν−1)` for `x ≥ 0` in closed form (`1.5 √x` for `x √x`), so
    /// that `x = 0` gives `0` for `ν > 1`, `1` for `ν = 1` and `+∞` for `ν < 1` — never `0 · ∞`.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn slope(self, x: f64) -> f64 {
        match self {
            Power::One => 1.0,
            Power::ThreeHalves => 1.5 * math::sqrt(x),
            Power::Two => 2.0 * x,
            Power::FiveHalves => 2.5 * x * math::sqrt(x),
            Power::Three => 3.0 * x * x,
            Power::General(nu) => nu * math::powf(x, nu - 1.0),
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
                // Exact forms: a few ulps; general exponents: lanes::powf's (|ν ln x| + 2) ulp.
                let ulps = if x > 0.0 { 4.0 + nu * math::abs(x.ln()) } else { 4.0 };
                assert!((fast - reference).abs() <= ulps * f64::EPSILON * reference, "{nu} {x}");
            }
        }
        assert_eq!(Power::new(2.7), Power::General(2.7));
    }
}
