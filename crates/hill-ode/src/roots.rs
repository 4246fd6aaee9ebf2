//! Brent's bracketed root finder (Brent 1973, as in `zeroin`): inverse quadratic and
//! secant steps safeguarded by bisection. The integrator locates events with it; it is
//! public as an advanced API so that crates built on this one (e.g. a static equilibrium
//! solve) share the same root finder instead of a copy.

use crate::math;

/// A point `(x, f(x))`.
pub type Point = (f64, f64);

/// How a root search ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bracket {
    /// The bracket shrank below its tolerance (or `f(root) = 0`).
    Converged {
        /// Best estimate.
        root: Point,
        /// Contrapoint: `f` has the other sign there (unless `f(root) = 0`).
        other: Point,
    },
    /// The iteration cap was reached first.
    Exhausted {
        /// Best estimate.
        root: Point,
        /// Contrapoint.
        other: Point,
    },
}

/// Find a root of `f` on `[a, b]` (`f(a)`, `f(b)` of opposite sign) by Brent's method.
///
/// Stops when the bracket half-width is below `2 ε max(|x|, scale)` — a few ulps of the
/// root, or of `scale` for roots near zero — or after `max_iter` evaluations.
pub fn brent<E>(
    f: &mut impl FnMut(f64) -> Result<f64, E>,
    (mut a, mut fa): Point,
    (mut b, mut fb): Point,
    scale: f64,
    max_iter: u32,
) -> Result<Bracket, E> {
    let (mut c, mut fc) = (a, fa);
    let (mut d, mut e) = (b - a, b - a);
    for _ in 0..max_iter {
        if (fb > 0.0) == (fc > 0.0) {
            (c, fc) = (a, fa);
            d = b - a;
            e = d;
        }
        if math::abs(fc) < math::abs(fb) {
            (a, b, c) = (b, c, b);
            (fa, fb, fc) = (fb, fc, fb);
        }
        let tol = 2.0 * f64::EPSILON * math::max(math::abs(b), scale);
        let m = 0.5 * (c - b);
        if math::abs(m) <= tol || fb == 0.0 {
            return Ok(Bracket::Converged { root: (b, fb), other: (c, fc) });
        }
        if math::abs(e) >= tol && math::abs(fa) > math::abs(fb) {
            (d, e) = interpolate((a, fa), (b, fb), (c, fc), m, tol, (d, e));
        } else {
            (d, e) = (m, m);
        }
        (a, fa) = (b, fb);
        b += if math::abs(d) > tol {
            d
        } else if m > 0.0 {
            tol
        } else {
            -tol
        };
        fb = f(b)?;
    }
    Ok(Bracket::Exhausted { root: (b, fb), other: (c, fc) })
}

/// Brent's inverse quadratic / secant step, or bisection when it would not shrink enough.
#[inline]
fn interpolate(
    (a, fa): Point,
    (b, fb): Point,
    (c, fc): Point,
    m: f64,
    tol: f64,
    (d, e): (f64, f64),
) -> (f64, f64) {
    let s = fb / fa;
    let (mut p, mut q) = if a == c {
        (2.0 * m * s, 1.0 - s)
    } else {
        let (qa, r) = (fa / fc, fb / fc);
        (s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0)), (qa - 1.0) * (r - 1.0) * (s - 1.0))
    };
    if p > 0.0 {
        q = -q;
    } else {
        p = -p;
    }
    if 2.0 * p < math::min(3.0 * m * q - math::abs(tol * q), math::abs(e * q)) {
        (p / q, d)
    } else {
        (m, m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::convert::Infallible;

    #[test]
    fn converges_to_a_few_ulps_of_sqrt_2() {
        let mut f = |x: f64| Ok::<f64, Infallible>(x * x - 2.0);
        let Ok(Bracket::Converged { root, .. }) = brent(&mut f, (0.0, -2.0), (2.0, 2.0), 0.0, 100)
        else {
            panic!("no convergence")
        };
        assert!((root.0 - core::f64::consts::SQRT_2).abs() <= 4.0 * f64::EPSILON);
    }

    #[test]
    fn reports_an_exhausted_iteration_cap_with_its_bracket() {
        let mut f = |x: f64| Ok::<f64, Infallible>(x * x * x - 2.0);
        let Ok(Bracket::Exhausted { root, other }) = brent(&mut f, (0.0, -2.0), (2.0, 6.0), 0.0, 2)
        else {
            panic!("expected the cap to be hit")
        };
        assert!((root.1 < 0.0) != (other.1 < 0.0));
    }

    #[test]
    fn passes_errors_of_f_through() {
        let mut f = |_: f64| Err::<f64, &str>("boom");
        assert_eq!(brent(&mut f, (0.0, -1.0), (1.0, 1.0), 0.0, 10), Err("boom"));
    }
}
