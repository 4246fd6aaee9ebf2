//! Forward-mode dual numbers `x + Σ dᵢ εᵢ` (`εᵢ εⱼ = 0`) over any coefficient type: the
//! model's own equations, run on [`Dual`], give its exact derivatives with respect to `N`
//! seeded inputs — for scalars (`Dual<f64, N>`) and for lanes (`Dual<V<S>, N>`) alike.
//!
//! The value part performs exactly the operations of the plain evaluation (a quotient is
//! still `a / b`, a square root `√a`), so a dual evaluation's values equal the plain one's
//! bit for bit; the derivative parts follow the chain rule:
//!
//! ```text
//! (a b)' = a' b + a b'      (a/b)' = (a' − (a/b) b')/b      (√a)' = a'/(2√a)
//! (e^a)' = e^a a'           (a^ν)' = ν a^(ν−1) a'  (closed form, finite at a = 0 for ν ≥ 1)
//! ```
//! A select picks the value and the derivatives of the same side, so the derivative at a
//! branch point is the one-sided derivative of the branch the value uses.

use core::ops::{Add, Div, Mul, Neg, Sub};

use super::lanes::Lanes;
use super::real::{Coef, Real};

/// `v + Σ d[i] εᵢ`: a value and its derivatives with respect to `N` inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Dual<R, const N: usize> {
    /// The value.
    pub(crate) v: R,
    /// `∂v/∂xᵢ`.
    pub(crate) d: [R; N],
}

impl<R: Coef, const N: usize> Dual<R, N> {
    /// The input `x_k` with value `v`: derivative 1 with respect to itself, 0 otherwise.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn variable(v: R, k: usize) -> Self {
        let mut d = [v.constant(0.0); N];
        d[k] = v.constant(1.0);
        Dual { v, d }
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn map_d(self, v: R, f: impl Fn(R) -> R) -> Self {
        let mut d = self.d;
        for x in &mut d {
            *x = f(*x);
        }
        Dual { v, d }
    }
}

impl<R: Coef, const N: usize> Add for Dual<R, N> {
    type Output = Self;
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn add(self, o: Self) -> Self {
        let mut d = self.d;
        for (x, y) in d.iter_mut().zip(o.d) {
            *x = *x + y;
        }
        Dual { v: self.v + o.v, d }
    }
}

impl<R: Coef, const N: usize> Sub for Dual<R, N> {
    type Output = Self;
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn sub(self, o: Self) -> Self {
        let mut d = self.d;
        for (x, y) in d.iter_mut().zip(o.d) {
            *x = *x - y;
        }
        Dual { v: self.v - o.v, d }
    }
}

impl<R: Coef, const N: usize> Mul for Dual<R, N> {
    type Output = Self;
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn mul(self, o: Self) -> Self {
        let mut d = self.d;
        for (x, y) in d.iter_mut().zip(o.d) {
            *x = x.mul_add(o.v, self.v * y);
        }
        Dual { v: self.v * o.v, d }
    }
}

impl<R: Coef, const N: usize> Div for Dual<R, N> {
    type Output = Self;
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn div(self, o: Self) -> Self {
        let q = self.v / o.v;
        let inv = o.v.constant(1.0) / o.v;
        let mut d = self.d;
        for (x, y) in d.iter_mut().zip(o.d) {
            *x = (-q).mul_add(y, *x) * inv;
        }
        Dual { v: q, d }
    }
}

impl<R: Coef, const N: usize> Neg for Dual<R, N> {
    type Output = Self;
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn neg(self) -> Self {
        self.map_d(-self.v, |x| -x)
    }
}

impl<R: Coef, const N: usize> Add<R> for Dual<R, N> {
    type Output = Self;
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn add(self, c: R) -> Self {
        Dual { v: self.v + c, d: self.d }
    }
}

impl<R: Coef, const N: usize> Sub<R> for Dual<R, N> {
    type Output = Self;
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn sub(self, c: R) -> Self {
        Dual { v: self.v - c, d: self.d }
    }
}

impl<R: Coef, const N: usize> Mul<R> for Dual<R, N> {
    type Output = Self;
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn mul(self, c: R) -> Self {
        self.map_d(self.v * c, |x| x * c)
    }
}

impl<R: Coef, const N: usize> Div<R> for Dual<R, N> {
    type Output = Self;
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn div(self, c: R) -> Self {
        let inv = c.constant(1.0) / c;
        self.map_d(self.v / c, |x| x * inv)
    }
}

/// `Dual<L, N> op f64` for lanes (for `R = f64` it is `Dual<f64, N> op R`): with these,
/// a dual number over any [`Lanes`] type is a [`Real`] without further bounds.
macro_rules! literal_ops {
    ($($tr:ident $f:ident $op:tt),*) => {$(
        impl<L: Lanes, const N: usize> $tr<f64> for Dual<L, N> {
            type Output = Self;
            #[cfg_attr(not(debug_assertions), inline(always))]
            fn $f(self, c: f64) -> Self { self $op self.v.constant(c) }
        }
    )*};
}
literal_ops!(Add add +, Sub sub -, Mul mul *, Div div /);

impl<R: Coef, const N: usize> Real for Dual<R, N>
where
    Self: Add<f64, Output = Self>
        + Sub<f64, Output = Self>
        + Mul<f64, Output = Self>
        + Div<f64, Output = Self>,
{
    type Coef = R;
    type Mask = R::Mask;
    const SCALAR: bool = R::SCALAR;

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn lift(c: R) -> Self {
        Dual { v: c, d: [c.constant(0.0); N] }
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn constant(self, x: f64) -> Self {
        Self::lift(self.v.constant(x))
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn value(self) -> R {
        self.v
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn is_finite(self) -> R::Mask {
        self.d.iter().fold(self.v.is_finite(), |m, x| m & x.is_finite())
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn select(m: R::Mask, a: Self, b: Self) -> Self {
        let mut d = a.d;
        for (x, y) in d.iter_mut().zip(b.d) {
            *x = R::select(m, *x, y);
        }
        Dual { v: R::select(m, a.v, b.v), d }
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn mul_add(self, b: Self, c: Self) -> Self {
        let mut d = self.d;
        for ((x, y), z) in d.iter_mut().zip(b.d).zip(c.d) {
            *x = x.mul_add(b.v, self.v.mul_add(y, z));
        }
        Dual { v: self.v.mul_add(b.v, c.v), d }
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn mul_c_add(self, b: R, c: Self) -> Self {
        let mut d = self.d;
        for (x, z) in d.iter_mut().zip(c.d) {
            *x = x.mul_add(b, z);
        }
        Dual { v: self.v.mul_add(b, c.v), d }
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn abs(self) -> Self {
        Self::select(self.v.lt_c(self.v.constant(0.0)), -self, self)
    }

    /// A tie takes `self`'s derivative (`x.max(0)` at `x = 0` is the side where it is `x`).
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn max(self, o: Self) -> Self {
        Self::select(self.v.lt_c(o.v), o, self)
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn sqrt(self) -> Self {
        let s = self.v.sqrt();
        let half_inv = s.constant(0.5) / s;
        self.map_d(s, |x| x * half_inv)
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn exp(self) -> Self {
        let e = self.v.exp();
        self.map_d(e, |x| x * e)
    }

    #[cfg_attr(not(debug_assertions), inline(always))]
    fn pow(self, nu: &R::Exponent) -> Self {
        let slope = self.v.pow_slope(nu);
        self.map_d(self.v.pow(nu), |x| x * slope)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::numeric::power::Power;

    type D = Dual<f64, 2>;

    /// f(x, y) = e^(x y) √(x² + y) / (1 + x) − |y − x|^2.5, against its hand derivative.
    #[test]
    fn the_chain_rule_matches_a_hand_derivative() {
        let f = |x: D, y: D| {
            (x * y).exp() * (x * x + y).sqrt() / (x + 1.0) - (y - x).abs().pow(&Power::FiveHalves)
        };
        let (x, y) = (0.7, 0.3);
        let out = f(D::variable(x, 0), D::variable(y, 1));
        let g = (x * y).exp();
        let s = (x * x + y).sqrt();
        let u = g * s / (1.0 + x);
        let a = (y - x).abs(); // y < x: |y − x| = x − y
        let dx = u * y + g * x / s / (1.0 + x) - u / (1.0 + x) - 2.5 * a.powf(1.5);
        let dy = u * x + g * 0.5 / s / (1.0 + x) + 2.5 * a.powf(1.5);
        assert!((out.v - (u - a.powf(2.5))).abs() < 1e-15, "{}", out.v);
        assert!((out.d[0] - dx).abs() < 1e-14 * dx.abs(), "{} vs {dx}", out.d[0]);
        assert!((out.d[1] - dy).abs() < 1e-14 * dy.abs(), "{} vs {dy}", out.d[1]);
    }

    #[test]
    fn a_power_at_zero_has_a_finite_slope() {
        let z = Dual::<f64, 1>::variable(0.0, 0).pow(&Power::ThreeHalves);
        assert_eq!((z.v, z.d[0]), (0.0, 0.0));
        let one = Dual::<f64, 1>::variable(0.0, 0).pow(&Power::One);
        assert_eq!(one.d[0], 1.0);
    }

    #[test]
    fn select_takes_the_derivative_of_the_side_it_takes() {
        let x = D::variable(2.0, 0);
        let y = D::variable(3.0, 1);
        let m = D::select(x.lt(y), x * 5.0, y * 7.0);
        assert_eq!((m.v, m.d), (10.0, [5.0, 0.0]));
        assert_eq!(x.max(y).d, [0.0, 1.0]);
    }
}
