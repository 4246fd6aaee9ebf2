//! `e^x` for every coefficient type (scalars and lanes), one generic body: Cody–Waite
//! reduction and a minimax polynomial evaluated in Estrin's scheme, within 1 ulp of the
//! correctly rounded result over the whole `f64` domain.
//!
//! ```text
//! k = round(x / ln 2),  r = x − k ln2_hi − k ln2_lo              (|r| ≤ ln 2 / 2 + round-off)
//! e^x = 2^k (1 + r + r² Q(r)),   Q of degree 10, minimax for (e^r − 1 − r)/r²
//! ```
//!
//! `Q`'s coefficients minimise the largest error of `1 + r + r² Q(r)` relative to `e^r` on
//! `|r| ≤ 0.3467` (a Remez exchange at 60 digits): it is `1.1e-19`, 0.001 ulp, so the result's
//! error is the evaluation's round-off, below 0.6 ulp. Estrin's scheme evaluates `Q` in four
//! dependent steps instead of Horner's ten (the lanes evaluate it with fused multiply-adds).
//! `2^k` is applied in two exactly representable factors so that subnormal results round
//! once and `k = 1024` overflows to `+∞`; `+∞` above 709.78, `0` below −745.13, NaN stays NaN.

use super::real::Coef;

/// `1.5 · 2⁵²`: adding and subtracting it rounds a double of magnitude < 2⁵¹ to an integer.
pub(crate) const ROUND: f64 = 6_755_399_441_055_744.0;
/// `2⁵² + 1023`: adding it to an integer `k ∈ [−1022, 1023]` puts `k + 1023` in the low
/// mantissa bits, which a shift by 52 moves into the exponent field of `2ᵏ`.
pub(crate) const POW2_BIAS: f64 = 4_503_599_627_370_496.0 + 1023.0;
/// `ln 2` split so that `k · LN2_HI` is exact for `|k| < 2²¹` (fdlibm's constants, digits as published).
#[allow(clippy::excessive_precision)]
const LN2_HI: f64 = 6.931_471_803_691_238_164_90e-1;
/// `ln 2 − LN2_HI`.
#[allow(clippy::excessive_precision)]
const LN2_LO: f64 = 1.908_214_929_270_587_700_02e-10;

/// `Q(r) = Σ Q[j] rʲ`, minimax for `(e^r − 1 − r)/r²` on `|r| ≤ ln 2 / 2` (see the module docs).
#[allow(clippy::excessive_precision)]
const Q: [f64; 11] = [
    0.5,
    0.16666666666666682,
    0.0416666666666666,
    0.008333333333316746,
    0.0013888888888911111,
    0.00019841269898267623,
    2.480158727740793e-05,
    2.7557232267707965e-06,
    2.755731117293642e-07,
    2.5113094531090146e-08,
    2.0903943319356435e-09,
];

/// `e^x` (see the module docs).
#[cfg_attr(not(debug_assertions), inline(always))]
pub(crate) fn exp<C: Coef>(x: C) -> C {
    let c = |v: f64| x.constant(v);
    // Clamp so that every step stays finite; e^710 overflows and e^−746 underflows anyway.
    let xc = x.max(c(-746.0)).min(c(710.0));
    // Cody–Waite: x = k ln 2 + r.
    let k = xc.mul_add(c(core::f64::consts::LOG2_E), c(ROUND)) - c(ROUND);
    let r = k.mul_add(c(-LN2_HI), xc);
    let r = k.mul_add(c(-LN2_LO), r);
    let e_r = r2_q(r).mul_add(r * r, r) + c(1.0);
    // 2^k in two factors, k₁ = round(k/2).
    let k1 = (k * c(0.5) + c(ROUND)) - c(ROUND);
    let y = e_r * k1.pow2() * (k - k1).pow2();
    C::select(x.is_nan(), x, y)
}

/// `Q(r)` in Estrin's scheme.
#[cfg_attr(not(debug_assertions), inline(always))]
fn r2_q<C: Coef>(r: C) -> C {
    let c = |v: f64| r.constant(v);
    let r2 = r * r;
    let r4 = r2 * r2;
    let r8 = r4 * r4;
    let p = |j: usize| c(Q[j + 1]).mul_add(r, c(Q[j]));
    let low = p(2).mul_add(r2, p(0));
    let mid = p(6).mul_add(r2, p(4));
    let high = c(Q[10]).mul_add(r2, p(8));
    high.mul_add(r8, mid.mul_add(r4, low))
}

#[cfg(test)]
mod tests {
    extern crate std;
    use std::vec::Vec;

    use super::*;
    use crate::numeric::reference::{exp_correctly_rounded, ulps};

    /// Largest error in ulp over `n` points of `[lo, hi]` (and the point where it occurs).
    fn worst(f: impl Fn(f64) -> f64, lo: f64, hi: f64, n: usize) -> (u64, f64) {
        let mut worst = (0, lo);
        for i in 0..=n {
            let x = lo + (hi - lo) * i as f64 / n as f64;
            let e = ulps(f(x), exp_correctly_rounded(x));
            if e > worst.0 {
                worst = (e, x);
            }
        }
        worst
    }

    #[test]
    fn scalar_exp_is_within_one_ulp_of_the_correctly_rounded_value() {
        // The finite domain, the model's range (x ∈ [−40, 0]) densely, and the subnormal end.
        for (lo, hi, n) in
            [(-745.1, 709.7, 400_000), (-40.0, 0.0, 400_000), (-745.1, -708.0, 40_000)]
        {
            let w = worst(exp::<f64>, lo, hi, n);
            std::println!("[{lo}, {hi}]: worst {} ulp at {}", w.0, w.1);
            assert!(w.0 <= 1, "{w:?}");
        }
    }

    #[test]
    fn special_values() {
        assert!(exp::<f64>(f64::NAN).is_nan());
        assert_eq!(exp::<f64>(f64::INFINITY), f64::INFINITY);
        assert_eq!(exp::<f64>(f64::NEG_INFINITY), 0.0);
        assert_eq!(exp::<f64>(0.0), 1.0);
        assert_eq!(exp::<f64>(-0.0), 1.0);
        assert_eq!(exp::<f64>(709.8), f64::INFINITY);
        assert_eq!(exp::<f64>(-745.2), 0.0);
        // The largest finite result and the smallest subnormal one.
        let big: Vec<f64> = [709.782_712_893_383_9, -745.133_219_101_941_1].to_vec();
        for x in big {
            assert!(ulps(exp::<f64>(x), exp_correctly_rounded(x)) <= 1, "{x}");
        }
    }

    #[test]
    fn the_polynomial_is_what_the_module_docs_say() {
        // A minimax fit of (e^r − 1 − r)/r² = Σ r^j/(j + 2)!: close to the Taylor coefficients,
        // the low ones to many digits, the high ones (which matter less on |r| ≤ 0.35) to 1 %.
        let mut fact = 2.0;
        for (j, q) in Q.iter().enumerate() {
            let tolerance = if j < 5 { 1e-9 } else { 1e-2 };
            assert!((q * fact - 1.0).abs() < tolerance, "Q[{j}] = {q}");
            fact *= (j + 3) as f64;
        }
        assert_eq!(ROUND, 1.5 * 2f64.powi(52));
    }
}
