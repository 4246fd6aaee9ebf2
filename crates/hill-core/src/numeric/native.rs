//! Native lanes on x86-64: one AVX2 register of 4 `f64` ([`pulp::x86::V3`]) or one AVX-512
//! register of 8 ([`pulp::x86::V4`]), as [`V`], with fused multiply-adds.
//!
//! A value carries its instruction-set token (zero-sized, obtainable only where `pulp`
//! has detected the CPU), so every operation is a safe call of `pulp`'s intrinsics and no
//! lane value exists outside the function `pulp` compiled for that level. Masks are the
//! level's own compare results: all-ones lanes for AVX2, a mask register for AVX-512.

use core::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

use pulp::Simd;
use pulp::x86::{V3, V4};

use super::lanes::{self, Lanes};
use super::power::LanePower;
use super::real::{Coef, Mask, Real};

/// An instruction set with native `f64` lanes: what `pulp`'s generic [`Simd`] lacks.
pub(crate) trait Level: Simd + core::fmt::Debug {
    /// `f64` lanes per register.
    const LANES: usize;
    /// Shift every 64-bit lane left by 52 bits.
    fn shl52(self, a: Self::u64s) -> Self::u64s;
    /// Bit `i` set where lane `i` of the mask is.
    fn bits(self, m: Self::m64s) -> u64;
}

impl Level for V3 {
    const LANES: usize = 4;

    #[inline(always)]
    fn shl52(self, a: Self::u64s) -> Self::u64s {
        self.shl_const_u64x4::<52>(a)
    }

    #[inline(always)]
    fn bits(self, m: Self::m64s) -> u64 {
        self.avx._mm256_movemask_pd(pulp::cast(m)) as u64
    }
}

impl Level for V4 {
    const LANES: usize = 8;

    #[inline(always)]
    fn shl52(self, a: Self::u64s) -> Self::u64s {
        self.shl_const_u64x8::<52>(a)
    }

    #[inline(always)]
    fn bits(self, m: Self::m64s) -> u64 {
        m.0 as u64
    }
}

/// One register of `f64` lanes of level `S`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct V<S: Level> {
    s: S,
    v: S::f64s,
}

/// One mask of level `S`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct VMask<S: Level> {
    s: S,
    m: S::m64s,
}

impl<S: Level> V<S> {
    #[inline(always)]
    fn with(self, v: S::f64s) -> Self {
        V { s: self.s, v }
    }

    #[inline(always)]
    fn mask(self, m: S::m64s) -> VMask<S> {
        VMask { s: self.s, m }
    }
}

macro_rules! native_op {
    ($tr:ident, $f:ident, $op:ident) => {
        impl<S: Level> $tr for V<S> {
            type Output = V<S>;
            #[inline(always)]
            fn $f(self, o: V<S>) -> V<S> {
                self.with(self.s.$op(self.v, o.v))
            }
        }
        impl<S: Level> $tr<f64> for V<S> {
            type Output = V<S>;
            #[inline(always)]
            fn $f(self, o: f64) -> V<S> {
                self.with(self.s.$op(self.v, self.s.splat_f64s(o)))
            }
        }
    };
}
native_op!(Add, add, add_f64s);
native_op!(Sub, sub, sub_f64s);
native_op!(Mul, mul, mul_f64s);
native_op!(Div, div, div_f64s);

impl<S: Level> Neg for V<S> {
    type Output = V<S>;
    #[inline(always)]
    fn neg(self) -> V<S> {
        self.with(self.s.neg_f64s(self.v))
    }
}

impl<S: Level> BitAnd for VMask<S> {
    type Output = VMask<S>;
    #[inline(always)]
    fn bitand(self, o: VMask<S>) -> VMask<S> {
        VMask { s: self.s, m: self.s.and_m64s(self.m, o.m) }
    }
}

impl<S: Level> BitOr for VMask<S> {
    type Output = VMask<S>;
    #[inline(always)]
    fn bitor(self, o: VMask<S>) -> VMask<S> {
        VMask { s: self.s, m: self.s.or_m64s(self.m, o.m) }
    }
}

impl<S: Level> Not for VMask<S> {
    type Output = VMask<S>;
    #[inline(always)]
    fn not(self) -> VMask<S> {
        VMask { s: self.s, m: self.s.not_m64s(self.m) }
    }
}

impl<S: Level> Mask for VMask<S> {
    #[inline(always)]
    fn any(self) -> bool {
        self.s.bits(self.m) != 0
    }

    #[inline(always)]
    fn all(self) -> bool {
        self.s.bits(self.m) == (1 << S::LANES) - 1
    }

    #[inline(always)]
    fn lanes(self) -> u64 {
        self.s.bits(self.m)
    }
}

impl<S: Level> Real for V<S> {
    type Coef = V<S>;
    type Mask = VMask<S>;

    #[inline(always)]
    fn lift(c: V<S>) -> V<S> {
        c
    }

    #[inline(always)]
    fn constant(self, x: f64) -> V<S> {
        self.with(self.s.splat_f64s(x))
    }

    #[inline(always)]
    fn value(self) -> V<S> {
        self
    }

    #[inline(always)]
    fn is_finite(self) -> VMask<S> {
        let s = self.s;
        self.mask(s.less_than_f64s(s.abs_f64s(self.v), s.splat_f64s(f64::INFINITY)))
    }

    #[inline(always)]
    fn select(m: VMask<S>, a: V<S>, b: V<S>) -> V<S> {
        a.with(m.s.select_f64s(m.m, a.v, b.v))
    }

    /// Fused (one rounding).
    #[inline(always)]
    fn mul_add(self, b: V<S>, c: V<S>) -> V<S> {
        self.with(self.s.mul_add_e_f64s(self.v, b.v, c.v))
    }

    #[inline(always)]
    fn abs(self) -> V<S> {
        self.with(self.s.abs_f64s(self.v))
    }

    #[inline(always)]
    fn max(self, o: V<S>) -> V<S> {
        self.with(self.s.max_f64s(self.v, o.v))
    }

    #[inline(always)]
    fn sqrt(self) -> V<S> {
        self.with(self.s.sqrt_f64s(self.v))
    }

    #[inline(always)]
    fn exp(self) -> V<S> {
        super::exp::exp(self)
    }

    #[inline(always)]
    fn pow(self, nu: &LanePower) -> V<S> {
        lanes::pow(self, nu)
    }
}

impl<S: Level> Coef for V<S> {
    type Exponent = LanePower;

    #[inline(always)]
    fn lt_c(self, o: V<S>) -> VMask<S> {
        self.mask(self.s.less_than_f64s(self.v, o.v))
    }

    #[inline(always)]
    fn le_c(self, o: V<S>) -> VMask<S> {
        self.mask(self.s.less_than_or_equal_f64s(self.v, o.v))
    }

    #[inline(always)]
    fn is_nan(self) -> VMask<S> {
        let s = self.s;
        self.mask(s.not_m64s(s.equal_f64s(self.v, self.v)))
    }

    #[inline(always)]
    fn min(self, o: V<S>) -> V<S> {
        self.with(self.s.min_f64s(self.v, o.v))
    }

    #[inline(always)]
    fn pow2(self) -> V<S> {
        let s = self.s;
        let biased = s.add_f64s(self.v, s.splat_f64s(super::exp::POW2_BIAS));
        self.with(s.transmute_f64s_u64s(s.shl52(s.transmute_u64s_f64s(biased))))
    }

    #[inline(always)]
    fn pow_slope(self, nu: &LanePower) -> V<S> {
        lanes::pow_slope(self, nu)
    }
}

impl<S: Level> Lanes for V<S> {
    const LANES: usize = S::LANES;
    type Token = S;

    #[inline(always)]
    fn load(s: S, column: &[f64], i: usize) -> Self {
        let v = pulp::bytemuck::pod_read_unaligned(pulp::bytemuck::cast_slice(
            &column[i..i + S::LANES],
        ));
        V { s, v }
    }

    #[inline(always)]
    fn store(self, column: &mut [f64], i: usize) {
        let lanes: &[f64] = pulp::bytemuck::cast_slice(core::slice::from_ref(&self.v));
        column[i..i + S::LANES].copy_from_slice(lanes);
    }

    #[inline(always)]
    fn from_fn(s: S, f: impl Fn(usize) -> f64) -> Self {
        let mut lanes = [0.0; 8];
        let mut i = 0;
        while i < S::LANES {
            lanes[i] = f(i);
            i += 1;
        }
        Self::load(s, &lanes, 0)
    }

    #[inline(always)]
    fn token(self) -> S {
        self.s
    }

    #[inline(always)]
    fn lane(self, k: usize) -> f64 {
        pulp::bytemuck::cast_slice::<S::f64s, f64>(core::slice::from_ref(&self.v))[k]
    }
}
