//! The number type the model is written in: [`Real`], with its masks ([`Mask`]) and the
//! coefficient type its parameters come in ([`Coef`]).
//!
//! Every equation of the model is one generic function over `R: Real`, instantiated for
//!
//! * `f64` — the scalar reference path ([`crate::Muscle::evaluate`]), mask `bool`;
//! * lanes of `f64` — the batch kernel: portable arrays ([`super::lanes::F`]) and native
//!   AVX2/AVX-512 registers ([`super::native`]), masks one bit per lane;
//! * forward-mode dual numbers over either ([`super::dual::Dual`]) — exact derivatives
//!   from the same code.
//!
//! Parameters (a muscle's constants) are of the coefficient type `R::Coef`: `f64` for
//! scalars and their duals, a lane vector for lanes (one muscle broadcast, or one per lane),
//! so that `x * coef` on a dual number scales its derivatives instead of multiplying by a
//! constant dual. A branch of the model is a [`Real::select`] of both sides (cheap sides),
//! or a [`Real::select_with`] that evaluates only the sides some lane needs.

use core::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// `if m { a } else { b }` per lane, evaluating only the side taken for scalars (a branch)
/// and both sides with a blend for lanes. A macro rather than a function of closures: a
/// closure LLVM compiles out of line would lose the instruction set of the batch kernel.
macro_rules! select_lazy {
    ($r:ty, $m:expr, $a:expr, $b:expr) => {
        if <$r as $crate::numeric::real::Real>::SCALAR {
            if $crate::numeric::real::Mask::all($m) { $a } else { $b }
        } else {
            <$r as $crate::numeric::real::Real>::select($m, $a, $b)
        }
    };
}
pub(crate) use select_lazy;

/// A set of booleans, one per lane: the result of a comparison.
pub(crate) trait Mask:
    Copy + BitAnd<Output = Self> + BitOr<Output = Self> + Not<Output = Self>
{
    /// Whether some lane is set.
    fn any(self) -> bool;
    /// Whether every lane is set.
    fn all(self) -> bool;
    /// Bit `i` set where lane `i` is set.
    fn lanes(self) -> u64;
}

/// A number the model's equations are written in (see the module docs).
pub(crate) trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<<Self as Real>::Coef, Output = Self>
    + Sub<<Self as Real>::Coef, Output = Self>
    + Mul<<Self as Real>::Coef, Output = Self>
    + Div<<Self as Real>::Coef, Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// The type the parameters come in.
    type Coef: Coef<Mask = Self::Mask>;
    /// One boolean per lane.
    type Mask: Mask;

    /// A constant (no derivative).
    fn lift(c: Self::Coef) -> Self;

    /// The constant `x` in every lane, of the same kind as `self` (lane types carry the
    /// instruction set they run on, so constants are made from a value).
    fn constant(self, x: f64) -> Self;

    /// The value without its derivatives (itself for scalars and lanes).
    fn value(self) -> Self::Coef;

    /// `self < o` per lane (of the values).
    #[inline(always)]
    fn lt(self, o: Self) -> Self::Mask {
        self.value().lt_c(o.value())
    }

    /// `self ≤ o` per lane.
    #[inline(always)]
    fn le(self, o: Self) -> Self::Mask {
        self.value().le_c(o.value())
    }

    /// `self > o` per lane.
    #[inline(always)]
    fn gt(self, o: Self) -> Self::Mask {
        o.value().lt_c(self.value())
    }

    /// `self ≥ o` per lane.
    #[inline(always)]
    fn ge(self, o: Self) -> Self::Mask {
        o.value().le_c(self.value())
    }

    /// Finite (neither ±∞ nor NaN) per lane, derivatives included.
    fn is_finite(self) -> Self::Mask;

    /// Per lane `if m { a } else { b }`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;

    /// Whether values are single numbers (`f64` and its duals): a branch of the model is
    /// then taken, not blended ([`select_lazy!`](crate::numeric::real::select_lazy)).
    const SCALAR: bool = false;

    /// `a b + c`, fused on the levels that have FMA (AVX2, AVX-512), two roundings elsewhere.
    fn mul_add(self, b: Self, c: Self) -> Self;

    /// `a b + c` with a coefficient `b` (fused as [`Self::mul_add`]; a dual number scales its
    /// derivatives instead of multiplying by a constant dual).
    #[inline(always)]
    fn mul_c_add(self, b: Self::Coef, c: Self) -> Self {
        self.mul_add(Self::lift(b), c)
    }

    /// `|x|`.
    fn abs(self) -> Self;

    /// `max(x, o)` (for non-NaN inputs).
    fn max(self, o: Self) -> Self;

    /// `√x` (IEEE).
    fn sqrt(self) -> Self;

    /// `e^x`, within 1 ulp ([`super::exp`]).
    fn exp(self) -> Self;

    /// `x^ν` for `x ≥ 0`, the exponent classified once per muscle ([`super::power`]).
    fn pow(self, nu: &<Self::Coef as Coef>::Exponent) -> Self;
}

/// A coefficient: a real number without derivatives (`f64` or lanes of `f64`), the base
/// the numeric primitives (`exp`, powers) are written for.
pub(crate) trait Coef: Real<Coef = Self> {
    /// An exponent `ν`, classified for [`Real::pow`] (one, or one per lane).
    type Exponent: Copy;

    /// `self < o` per lane.
    fn lt_c(self, o: Self) -> Self::Mask;

    /// `self ≤ o` per lane.
    fn le_c(self, o: Self) -> Self::Mask;

    /// NaN per lane.
    fn is_nan(self) -> Self::Mask;

    /// `min(x, o)` (for non-NaN inputs).
    fn min(self, o: Self) -> Self;

    /// `2ᵏ` for integer-valued `k ∈ [−1022, 1023]` (built from the exponent bits).
    fn pow2(self) -> Self;

    /// `d(x^ν)/dx = ν x^(ν−1)` for `x ≥ 0` in closed form (see [`super::power`]).
    fn pow_slope(self, nu: &Self::Exponent) -> Self;
}

impl Mask for bool {
    #[inline(always)]
    fn any(self) -> bool {
        self
    }

    #[inline(always)]
    fn all(self) -> bool {
        self
    }

    #[inline(always)]
    fn lanes(self) -> u64 {
        self as u64
    }
}

impl Real for f64 {
    type Coef = f64;
    type Mask = bool;
    const SCALAR: bool = true;

    #[inline(always)]
    fn lift(c: f64) -> f64 {
        c
    }

    #[inline(always)]
    fn constant(self, x: f64) -> f64 {
        x
    }

    #[inline(always)]
    fn value(self) -> f64 {
        self
    }

    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }

    #[inline(always)]
    fn select(m: bool, a: f64, b: f64) -> f64 {
        if m { a } else { b }
    }

    /// Two roundings: the scalar path runs on targets without FMA (a library `fma` would
    /// cost a call per operation).
    #[inline(always)]
    fn mul_add(self, b: f64, c: f64) -> f64 {
        self * b + c
    }

    #[inline(always)]
    fn abs(self) -> f64 {
        super::math::abs(self)
    }

    #[inline(always)]
    fn max(self, o: f64) -> f64 {
        if self > o { self } else { o }
    }

    #[inline(always)]
    fn sqrt(self) -> f64 {
        super::math::sqrt(self)
    }

    #[inline(always)]
    fn exp(self) -> f64 {
        super::exp::exp(self)
    }

    #[inline(always)]
    fn pow(self, nu: &super::power::Power) -> f64 {
        nu.of(self)
    }
}

impl Coef for f64 {
    type Exponent = super::power::Power;

    #[inline(always)]
    fn lt_c(self, o: f64) -> bool {
        self < o
    }

    #[inline(always)]
    fn le_c(self, o: f64) -> bool {
        self <= o
    }

    #[inline(always)]
    fn is_nan(self) -> bool {
        f64::is_nan(self)
    }

    #[inline(always)]
    fn min(self, o: f64) -> f64 {
        if self < o { self } else { o }
    }

    #[inline(always)]
    fn pow2(self) -> f64 {
        f64::from_bits((self + super::exp::POW2_BIAS).to_bits() << 52)
    }

    #[inline(always)]
    fn pow_slope(self, nu: &super::power::Power) -> f64 {
        nu.slope(self)
    }
}
