//! Portable lanes: `L` values of `f64` as a plain array ([`F`]) whose element-wise
//! operations LLVM vectorises for whatever target features the surrounding function has
//! (the baseline of the target when no native level is available), and the [`Lanes`]
//! trait every lane type of the batch kernel implements (loads, stores, gathers).
//!
//! Lane operations are `#[inline(always)]` in builds without debug assertions (release):
//! that puts all of the kernel into the dispatched function. An unoptimised build does not
//! share stack slots between inlined calls, and the fully inlined kernel would need a
//! frame of more than 2 MiB (a spawned thread's whole stack), so debug builds leave the
//! inlining to the compiler. The results are the same either way.

use core::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

use super::power::{LanePower, Power};
use super::real::{Coef, Mask, Real};

/// `[e(0), …, e(L − 1)]`, written as a loop with `e` in its body (no closure, no
/// `core::array::from_fn`): only code inlined into a function compiled for AVX2 or AVX-512
/// gets those instructions, and a closure LLVM keeps out of line is compiled for the
/// baseline target.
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

/// A lane type of the batch kernel: a [`Coef`] of `LANES` values with loads and stores.
///
/// `Token` is the instruction set the lanes run on (`()` for portable lanes); values are
/// made from it, so no lane value exists outside a function compiled for its level.
pub(crate) trait Lanes: Coef<Exponent = LanePower> {
    /// The number of lanes.
    const LANES: usize;
    /// The instruction set (a zero-sized proof that the CPU has it).
    type Token: Copy;

    /// Lanes `column[i..i + LANES]`.
    fn load(t: Self::Token, column: &[f64], i: usize) -> Self;

    /// Write the lanes to `column[i..i + LANES]`.
    fn store(self, column: &mut [f64], i: usize);

    /// Lane `k` is `f(k)`.
    fn from_fn(t: Self::Token, f: impl Fn(usize) -> f64) -> Self;

    /// The instruction set of `self`.
    fn token(self) -> Self::Token;

    /// Lane `k`.
    fn lane(self, k: usize) -> f64;

    /// Lane `k` becomes `f(k, lane k)` (a scalar fallback).
    fn map(self, f: impl Fn(usize, f64) -> f64) -> Self {
        Self::from_fn(self.token(), |k| f(k, self.lane(k)))
    }
}

/// `x^ν` on lanes: the exact products of `x` and `√x` in the vector unit, `powf` lane by
/// lane for other exponents.
#[cfg_attr(not(debug_assertions), inline(always))]
pub(crate) fn pow<C: Lanes>(x: C, nu: &LanePower) -> C {
    match *nu {
        LanePower::Uniform(Power::General(_)) => x.map(|_, v| uniform(nu).of(v)),
        LanePower::Uniform(p) => p.of_exact(x),
        LanePower::Mixed(p) => x.map(|k, v| p[k].of(v)),
    }
}

/// `d(x^ν)/dx` on lanes, as [`pow`].
#[cfg_attr(not(debug_assertions), inline(always))]
pub(crate) fn pow_slope<C: Lanes>(x: C, nu: &LanePower) -> C {
    match *nu {
        LanePower::Uniform(Power::General(_)) => x.map(|_, v| uniform(nu).slope(v)),
        LanePower::Uniform(p) => p.slope_exact(x),
        LanePower::Mixed(p) => x.map(|k, v| p[k].slope(v)),
    }
}

fn uniform(nu: &LanePower) -> Power {
    match *nu {
        LanePower::Uniform(p) => p,
        LanePower::Mixed(p) => p[0],
    }
}

/// `L` values of `f64`, one per state of a chunk.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct F<const L: usize>(pub(crate) [f64; L]);

/// `L` booleans, each a 64-bit lane of all ones (true) or zeros (false): the shape of a
/// vector compare's result, so that selects compile to blends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct M<const L: usize>(pub(crate) [u64; L]);

/// A mask lane: all ones for `true`, zero for `false`.
#[cfg_attr(not(debug_assertions), inline(always))]
fn lane(b: bool) -> u64 {
    (b as u64).wrapping_neg()
}

impl<const L: usize> F<L> {
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn cmp(self, o: Self, f: impl Fn(f64, f64) -> bool) -> M<L> {
        M(each_lane!(L, 0, |i| lane(f(self.0[i], o.0[i]))))
    }
}

impl<const L: usize> Mask for M<L> {
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn any(self) -> bool {
        self.0.iter().fold(0, |a, &b| a | b) != 0
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn all(self) -> bool {
        self.0.iter().fold(!0, |a, &b| a & b) != 0
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn lanes(self) -> u64 {
        self.0.iter().enumerate().fold(0, |a, (i, &b)| a | ((b & 1) << i))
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
        impl<const L: usize> $tr for M<L> {
            type Output = M<L>;
            #[cfg_attr(not(debug_assertions), inline(always))]
            fn $f(self, o: M<L>) -> M<L> {
                M(each_lane!(L, 0, |i| self.0[i] $op o.0[i]))
            }
        }
    };
}
mask_op!(BitAnd, bitand, &);
mask_op!(BitOr, bitor, |);

impl<const L: usize> Not for M<L> {
    type Output = M<L>;
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn not(self) -> M<L> {
        M(each_lane!(L, 0, |i| !self.0[i]))
    }
}

impl<const L: usize> Real for F<L> {
    type Coef = F<L>;
    type Mask = M<L>;

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn lift(c: F<L>) -> F<L> {
        c
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn constant(self, x: f64) -> F<L> {
        F([x; L])
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn value(self) -> F<L> {
        self
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn is_finite(self) -> M<L> {
        M(each_lane!(L, 0, |i| lane(super::math::abs(self.0[i]) < f64::INFINITY)))
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn select(m: M<L>, a: F<L>, b: F<L>) -> F<L> {
        F(each_lane!(L, 0.0, |i| f64::from_bits(
            (a.0[i].to_bits() & m.0[i]) | (b.0[i].to_bits() & !m.0[i])
        )))
    }

    /// Two roundings (the portable level has no FMA).
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn mul_add(self, b: F<L>, c: F<L>) -> F<L> {
        F(each_lane!(L, 0.0, |i| self.0[i] * b.0[i] + c.0[i]))
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn abs(self) -> F<L> {
        F(each_lane!(L, 0.0, |i| super::math::abs(self.0[i])))
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn max(self, o: F<L>) -> F<L> {
        F(each_lane!(L, 0.0, |i| if self.0[i] > o.0[i] { self.0[i] } else { o.0[i] }))
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn sqrt(self) -> F<L> {
        F(each_lane!(L, 0.0, |i| super::math::sqrt(self.0[i])))
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn exp(self) -> F<L> {
        super::exp::exp(self)
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn pow(self, nu: &LanePower) -> F<L> {
        pow(self, nu)
    }
}

impl<const L: usize> Coef for F<L> {
    type Exponent = LanePower;

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn lt_c(self, o: F<L>) -> M<L> {
        self.cmp(o, |a, b| a < b)
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn le_c(self, o: F<L>) -> M<L> {
        self.cmp(o, |a, b| a <= b)
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn is_nan(self) -> M<L> {
        self.cmp(self, |a, b| a != b)
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn min(self, o: F<L>) -> F<L> {
        F(each_lane!(L, 0.0, |i| if self.0[i] < o.0[i] { self.0[i] } else { o.0[i] }))
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn pow2(self) -> F<L> {
        F(each_lane!(L, 0.0, |i| f64::from_bits(
            (self.0[i] + super::exp::POW2_BIAS).to_bits() << 52
        )))
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn pow_slope(self, nu: &LanePower) -> F<L> {
        pow_slope(self, nu)
    }
}

impl<const L: usize> Lanes for F<L> {
    const LANES: usize = L;
    type Token = ();

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn load(_: (), column: &[f64], i: usize) -> Self {
        let mut lanes = [0.0; L];
        lanes.copy_from_slice(&column[i..i + L]);
        F(lanes)
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn store(self, column: &mut [f64], i: usize) {
        column[i..i + L].copy_from_slice(&self.0);
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn from_fn(_: (), f: impl Fn(usize) -> f64) -> Self {
        F(each_lane!(L, 0.0, |i| f(i)))
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn token(self) {}

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn lane(self, k: usize) -> f64 {
        self.0[k]
    }
}
