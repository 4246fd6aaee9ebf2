//! Fixed-width lanes of `f64` for the branch-free batch kernel: arithmetic, masks and
//! selects, a vectorised `e^x` (Cody–Waite reduction + degree-13 polynomial) and `x^ν`
//! (`exp(ν ln x)` with fdlibm's `ln`) for the non-default exponents.
//!
//! A lane vector is a plain `[f64; L]` whose element-wise operations are written so that
//! LLVM turns them into SIMD instructions of whatever target features the surrounding
//! function is compiled with (the batch kernel runs inside `pulp`'s dispatch, which enables
//! AVX2 or AVX-512; without it, the baseline features of the target). Nothing here is
//! `unsafe`. Every operation is the IEEE operation of the scalar code, lane by lane, and the
//! scalar path evaluates `F_isom` and general powers with [`exp_one`] and [`powf_one`], the
//! same functions on one value: every dispatch level agrees with [`Muscle::evaluate`] bit
//! for bit. That is why no step is fused (an FMA would differ from the scalar code on CPUs
//! and targets without one); `exp` stays within 1 ulp of the correctly rounded result.
//!
//! Lane operations are `#[inline(always)]` in builds without debug assertions (release):
//! that puts all of the kernel into the dispatched function. An unoptimised build does not
//! share stack slots between inlined calls, and the fully inlined kernel would need a
//! frame of more than 2 MiB (a spawned thread's whole stack), so debug builds leave the
//! inlining to the compiler. The results are the same bit for bit either way.
//!
//! [`Muscle::evaluate`]: crate::Muscle::evaluate

use core::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

use crate::numeric::math;

/// `[e(0), …, e(L − 1)]`, written as a loop with `e` in its body (no closure, no
/// `core::array::from_fn`): the batch kernel runs inside a function compiled for AVX2 or
/// AVX-512, and only code inlined into it gets those instructions, while a closure or
/// `from_fn` that LLVM keeps out of line is compiled for the baseline target.
macro_rules! each_lane {
    ($len:expr, $zero:expr, |$i:ident| $e:expr) => {{
        let mut out = [$zero; $len];
        let mut $i = 0;
        while $i < $len {
            out[$i] = $e;
            $i += 1;
        }
        out
    }};
}
pub(crate) use each_lane;

/// `L` values of `f64`, one per state of a chunk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct F<const L: usize>(pub(crate) [f64; L]);

/// `L` booleans, one per state of a chunk (the result of a lane comparison), each stored as
/// a 64-bit lane of all ones (true) or all zeros (false), the shape of a vector compare's
/// result, so that selects compile to blends without converting byte masks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Mask<const L: usize>(pub(crate) [u64; L]);

impl<const L: usize> F<L> {
    /// Every lane `x`.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn splat(x: f64) -> Self {
        F([x; L])
    }

    /// Apply `f` to every lane.
    #[cfg(test)]
    pub(crate) fn map(self, f: impl Fn(f64) -> f64) -> Self {
        F(each_lane!(L, 0.0, |i| f(self.0[i])))
    }

    /// Compare lane by lane.
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn cmp(self, o: Self, f: impl Fn(f64, f64) -> bool) -> Mask<L> {
        Mask(each_lane!(L, 0, |i| lane(f(self.0[i], o.0[i]))))
    }

    /// `self < o` per lane.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn lt(self, o: Self) -> Mask<L> {
        self.cmp(o, |a, b| a < b)
    }

    /// `self ≤ o` per lane.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn le(self, o: Self) -> Mask<L> {
        self.cmp(o, |a, b| a <= b)
    }

    /// `self > o` per lane.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn gt(self, o: Self) -> Mask<L> {
        self.cmp(o, |a, b| a > b)
    }

    /// `self ≥ o` per lane.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn ge(self, o: Self) -> Mask<L> {
        self.cmp(o, |a, b| a >= b)
    }

    /// Finite (neither ±∞ nor NaN) per lane.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn is_finite(self) -> Mask<L> {
        Mask(each_lane!(L, 0, |i| lane(math::abs(self.0[i]) < f64::INFINITY)))
    }

    /// `|x|` per lane.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn abs(self) -> Self {
        F(each_lane!(L, 0.0, |i| math::abs(self.0[i])))
    }

    /// `√x` per lane (IEEE, as the scalar `sqrt`).
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn sqrt(self) -> Self {
        F(each_lane!(L, 0.0, |i| math::sqrt(self.0[i])))
    }

    /// `max(x, o)` per lane (the `maxNum` of the scalar code).
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn max(self, o: Self) -> Self {
        F(each_lane!(L, 0.0, |i| self.0[i].max(o.0[i])))
    }
}

/// A mask lane: all ones for `true`, zero for `false`.
#[cfg_attr(not(debug_assertions), inline(always))]
fn lane(b: bool) -> u64 {
    (b as u64).wrapping_neg()
}

impl<const L: usize> Mask<L> {
    /// Every lane `b`.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn splat(b: bool) -> Self {
        Mask([lane(b); L])
    }

    /// Whether lane `i` is set.
    #[cfg(test)]
    pub(crate) fn get(self, i: usize) -> bool {
        self.0[i] != 0
    }

    /// Whether some lane is set.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn any(self) -> bool {
        self.0.iter().fold(0, |a, &b| a | b) != 0
    }

    /// Whether every lane is set.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn all(self) -> bool {
        self.0.iter().fold(!0, |a, &b| a & b) != 0
    }

    /// Per lane `if self { t } else { f }` (a bitwise blend).
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn select(self, t: F<L>, f: F<L>) -> F<L> {
        F(each_lane!(L, 0.0, |i| f64::from_bits(
            (t.0[i].to_bits() & self.0[i]) | (f.0[i].to_bits() & !self.0[i])
        )))
    }

    /// Per lane `if self { bit } else { 0 }`, as flag bytes.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn bits(self, bit: u8) -> [u8; L] {
        each_lane!(L, 0, |i| bit & self.0[i] as u8)
    }
}

macro_rules! lane_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const L: usize> $tr for F<L> {
            type Output = F<L>;
            #[cfg_attr(not(debug_assertions), inline(always))]
            fn $f(self, o: F<L>) -> F<L> {
                F(each_lane!(L, 0.0, |i| self.0[i] $op o.0[i]))
            }
        }
        impl<const L: usize> $tr<f64> for F<L> {
            type Output = F<L>;
            #[cfg_attr(not(debug_assertions), inline(always))]
            fn $f(self, o: f64) -> F<L> {
                F(each_lane!(L, 0.0, |i| self.0[i] $op o))
            }
        }
        impl<const L: usize> $tr<F<L>> for f64 {
            type Output = F<L>;
            #[cfg_attr(not(debug_assertions), inline(always))]
            fn $f(self, o: F<L>) -> F<L> {
                F(each_lane!(L, 0.0, |i| self $op o.0[i]))
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl<const L: usize> Neg for F<L> {
    type Output = F<L>;
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn neg(self) -> F<L> {
        F(each_lane!(L, 0.0, |i| -self.0[i]))
    }
}

macro_rules! mask_op {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const L: usize> $tr for Mask<L> {
            type Output = Mask<L>;
            #[cfg_attr(not(debug_assertions), inline(always))]
            fn $f(self, o: Mask<L>) -> Mask<L> {
                Mask(each_lane!(L, 0, |i| self.0[i] $op o.0[i]))
            }
        }
    };
}
mask_op!(BitAnd, bitand, &);
mask_op!(BitOr, bitor, |);

impl<const L: usize> Not for Mask<L> {
    type Output = Mask<L>;
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn not(self) -> Mask<L> {
        Mask(each_lane!(L, 0, |i| !self.0[i]))
    }
}

/// `a b + c`, two roundings on every platform (no FMA): the scalar path calls the same
/// functions, so that every dispatch level and the scalar reference agree bit for bit.
#[cfg_attr(not(debug_assertions), inline(always))]
fn mul_add(a: f64, b: f64, c: f64) -> f64 {
    a * b + c
}

/// `1.5 · 2⁵²`: adding and subtracting it rounds a double of magnitude < 2⁵¹ to an integer.
const ROUND: f64 = 6_755_399_441_055_744.0;
/// `2⁵² + 1023`: adding it to an integer `k ∈ [−1022, 1023]` puts `k + 1023` in the low bits.
const BIAS: f64 = TWO52 + 1023.0;
/// `ln 2` split so that `k · LN2_HI` is exact for `|k| < 2²¹` (fdlibm's constants, digits as published).
#[allow(clippy::excessive_precision)]
const LN2_HI: f64 = 6.931_471_803_691_238_164_90e-1;
/// `ln 2 − LN2_HI`.
#[allow(clippy::excessive_precision)]
const LN2_LO: f64 = 1.908_214_929_270_587_700_02e-10;

/// `1/k!` for `k = 13, 12, …, 2`: the Taylor coefficients of `(eʳ − 1 − r)/r²`.
///
/// On the reduced interval `|r| ≤ ln 2 / 2` the first omitted term, `r¹⁴/14!`, is below
/// `4.1e-18`, i.e. 0.02 ulp of a result in `[0.7, 1.42]`.
const EXP_TAIL: [f64; 12] = [
    1.0 / 6_227_020_800.0,
    1.0 / 479_001_600.0,
    1.0 / 39_916_800.0,
    1.0 / 3_628_800.0,
    1.0 / 362_880.0,
    1.0 / 40_320.0,
    1.0 / 5_040.0,
    1.0 / 720.0,
    1.0 / 120.0,
    1.0 / 24.0,
    1.0 / 6.0,
    1.0 / 2.0,
];

/// `2ᵏ` for an integer-valued `k ∈ [−1022, 1023]`, built from its exponent bits.
#[cfg_attr(not(debug_assertions), inline(always))]
fn pow2(k: f64) -> f64 {
    f64::from_bits((k + BIAS).to_bits() << 52)
}

/// `e^x` for one lane; see [`exp`].
#[cfg_attr(not(debug_assertions), inline(always))]
fn exp1(x: f64) -> f64 {
    // Clamp so that every step stays finite; e^710 overflows and e^−746 underflows anyway.
    let xc = x.clamp(-746.0, 710.0);
    // Cody–Waite: x = k ln 2 + r, |r| ≤ ln 2 / 2 (+ round-off), k = round(x / ln 2).
    let k = (xc * core::f64::consts::LOG2_E + ROUND) - ROUND;
    let r = mul_add(k, -LN2_LO, mul_add(k, -LN2_HI, xc));
    // e^r = 1 + r + r² p(r), p by Horner with the Taylor coefficients.
    let mut p = EXP_TAIL[0];
    for &c in &EXP_TAIL[1..] {
        p = mul_add(p, r, c);
    }
    let e_r = 1.0 + mul_add(r * r, p, r);
    // e^x = e^r 2^k, in two exactly representable factors so that subnormal results
    // round once and k = 1024 overflows to +∞.
    let k1 = (k * 0.5 + ROUND) - ROUND;
    let y = e_r * pow2(k1) * pow2(k - k1);
    if x.is_nan() { x } else { y }
}

/// `e^x` per lane, within 1 ulp of the correctly rounded result over the whole domain.
///
/// ```text
/// k = round(x / ln 2),  r = x − k ln2_hi − k ln2_lo          (Cody–Waite, |r| ≤ 0.3466)
/// e^x = 2^k (1 + r + r² Σ_{j=2}^{13} r^{j−2}/j!)
/// ```
/// `+∞` above 709.78, `0` (through the subnormals) below −745.13, NaN stays NaN.
/// [`exp_one`] is the same function on one value (the scalar path's `F_isom`).
#[cfg_attr(not(debug_assertions), inline(always))]
pub(crate) fn exp<const L: usize>(x: F<L>) -> F<L> {
    F(each_lane!(L, 0.0, |i| exp1(x.0[i])))
}

/// [`exp`] of one value (used by the scalar path, so that both paths agree bit for bit).
#[inline]
pub(crate) fn exp_one(x: f64) -> f64 {
    exp1(x)
}

/// fdlibm's `e_log.c` minimax coefficients of `(log(1+f) − 2s + s·(f − s))/s` in `s²`,
/// `s = f/(2 + f)`, on `√½ ≤ 1 + f < √2` (error below 2⁻⁵⁸·⁴⁵).
#[allow(clippy::excessive_precision)] // digits as published in fdlibm
const LG: [f64; 7] = [
    6.666_666_666_666_735_130e-01,
    3.999_999_999_940_941_908e-01,
    2.857_142_874_366_239_149e-01,
    2.222_219_843_214_978_396e-01,
    1.818_357_216_161_805_012e-01,
    1.531_383_769_920_937_332e-01,
    1.479_819_860_511_658_591e-01,
];
/// `2⁵²`, for reading a biased exponent as a double.
const TWO52: f64 = 4_503_599_627_370_496.0;

/// `ln x` for one lane, `x > 0` finite (fdlibm's reduction, ≤ 1 ulp); see [`powf`].
#[cfg_attr(not(debug_assertions), inline(always))]
fn ln1(x: f64) -> f64 {
    // Subnormals: scale by 2⁵⁴ first.
    let tiny = x < f64::MIN_POSITIVE;
    let (x, bias) = if tiny { (x * 18_014_398_509_481_984.0, 1077.0) } else { (x, 1023.0) };
    let bits = x.to_bits();
    // x = 2^e · m with m ∈ [√½, √2): move the mantissa's high bits past 0x6a09e (√2).
    let hi = (bits >> 32) + (0x3ff0_0000 - 0x3fe6_a09e);
    let k = f64::from_bits(0x4330_0000_0000_0000 | (hi >> 20)) - TWO52 - bias;
    let m = f64::from_bits((((hi & 0x000f_ffff) + 0x3fe6_a09e) << 32) | (bits & 0xffff_ffff));
    let f = m - 1.0;
    let s = f / (2.0 + f);
    let z = s * s;
    let w = z * z;
    let t1 = w * mul_add(w, mul_add(w, LG[5], LG[3]), LG[1]);
    let t2 = z * mul_add(w, mul_add(w, mul_add(w, LG[6], LG[4]), LG[2]), LG[0]);
    let r = t2 + t1;
    let hfsq = 0.5 * f * f;
    k * LN2_HI - ((hfsq - (s * (hfsq + r) + k * LN2_LO)) - f)
}

/// `x^ν` per lane for `x ≥ 0` and a finite `ν > 0` (the model's non-default exponents):
/// `exp(ν ln x)`, `0` at `x = 0`.
///
/// The relative error is at most `(|ν ln x| + 2)` ulp: `ln` and `exp` are within 1 ulp each
/// and the product `ν ln x` is rounded once (e.g. ≤ 3 × 10⁻¹⁵ for `x ≥ 10⁻⁴`, `ν ≤ 3`).
#[cfg_attr(not(debug_assertions), inline(always))]
pub(crate) fn powf<const L: usize>(x: F<L>, nu: F<L>) -> F<L> {
    F(each_lane!(L, 0.0, |i| powf_one(x.0[i], nu.0[i])))
}

/// [`powf`] of one value (the scalar path's general exponents).
#[cfg_attr(not(debug_assertions), inline(always))]
pub(crate) fn powf_one(x: f64, nu: f64) -> f64 {
    let y = exp1(nu * ln1(x));
    if x == 0.0 { 0.0 } else { y }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::println;

    /// Distance in units in the last place between two finite doubles of the same sign.
    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    fn worst_ulps(lo: f64, hi: f64, n: usize) -> (u64, f64) {
        let mut worst = (0, lo);
        let mut batch = [0.0; 8];
        for i in 0..n {
            let x = lo + (hi - lo) * (i as f64 + 0.5) / n as f64;
            batch[i % 8] = x;
            if i % 8 == 7 {
                let got = exp::<8>(F(batch));
                for (g, x) in got.0.iter().zip(batch) {
                    let e = ulps(*g, hill_ode::math::exp(x));
                    if e > worst.0 {
                        worst = (e, x);
                    }
                }
            }
        }
        worst
    }

    #[test]
    fn exp_is_within_one_ulp_over_the_whole_domain() {
        // The finite domain, the model's range (x ∈ [−40, 0]) densely, and the subnormal end.
        for (lo, hi, n) in
            [(-745.2, 709.8, 2_000_000), (-40.0, 0.0, 2_000_000), (-745.2, -708.0, 200_000)]
        {
            let worst = worst_ulps(lo, hi, n);
            println!("[{lo}, {hi}]: worst {} ulp at {}", worst.0, worst.1);
            assert!(worst.0 <= 1, "{worst:?}");
        }
    }

    #[test]
    fn constants_are_what_their_names_say() {
        assert_eq!(TWO52, 2f64.powi(52));
        assert_eq!(ROUND, 1.5 * 2f64.powi(52));
        for k in [-1022.0, -1.0, 0.0, 1.0, 1023.0] {
            assert_eq!(pow2(k), 2f64.powi(k as i32));
        }
    }

    #[test]
    fn exp_special_lanes_match_libm() {
        let x = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            709.8,
            -745.2,
            0.0,
            -0.0,
            709.782_712_893_383_9,
        ];
        for vector in [false, true] {
            let got = if vector { exp::<8>(F(x)) } else { F(x).map(exp_one) };
            for (g, x) in got.0.iter().zip(x) {
                let want = hill_ode::math::exp(x);
                assert!(
                    g.to_bits() == want.to_bits() || ulps(*g, want) <= 1,
                    "exp({x}) = {g}, libm {want}"
                );
            }
        }
        let nan_mixed = exp::<4>(F([f64::NAN, 1.0, f64::NAN, -1.0]));
        assert!(nan_mixed.0[0].is_nan() && nan_mixed.0[2].is_nan());
        assert!(ulps(nan_mixed.0[1], core::f64::consts::E) <= 1);
    }

    #[test]
    fn powf_is_within_its_bound_against_libm() {
        let mut worst = 0.0_f64;
        for nu in [0.7, 1.3, 2.2, 2.7, 3.4] {
            for j in 0..20_000 {
                let x = [1e-300, 1e-12, 1e-4, 0.01, 0.3, 1.0, 1.7, 3.9]
                    .map(|b| b * (1.0 + j as f64 / 20_000.0));
                let got = powf::<8>(F(x), F::splat(nu));
                for (g, x) in got.0.iter().zip(x) {
                    let want = math::powf(x, nu);
                    let bound = (nu * math::abs(x.ln()) + 2.0) * f64::EPSILON * want;
                    let e = math::abs(g - want);
                    assert!(e <= bound || want < 1e-300, "{x}^{nu}: {g:e} vs {want:e}");
                    if want > 1e-300 {
                        worst = worst.max(e / want);
                    }
                }
            }
        }
        assert_eq!(powf::<2>(F([0.0, 5e-324]), F::splat(2.7)).0, [0.0, 0.0]);
        println!("powf: worst relative error {worst:e}");
    }
}
