//! Initial condition: `l_CE` from the static force balance (paper, section 2.6 step 1).

use crate::error::{Allowed, HillError};
use crate::params::Muscle;
use crate::{force_length, math, parallel_elastic, serial_elastic};

/// Iteration cap of the bracketed solver; Brent's method needs far fewer here.
pub const MAX_ITERATIONS: u32 = 200;

impl Muscle {
    /// Return the static force imbalance `q F_isom F_max + F_PEE − F_SEE(l_MTC − l_CE)` (N).
    ///
    /// Its root in `0 < l_CE < l_MTC` is the isometric equilibrium with all velocities zero.
    pub fn static_imbalance(&self, l_ce: f64, l_mtc: f64, q: f64) -> f64 {
        q * force_length::f_isom(self, l_ce) * self.params().f_max
            + parallel_elastic::force(self, l_ce)
            - serial_elastic::force(self, math::abs(l_mtc - l_ce))
    }

    /// Solve the static equilibrium for `l_CE` (m) at MTC length `l_mtc` (m) and activity `q`.
    ///
    /// Brent's method on the bracket `[0, l_MTC]` (as the authors' code brackets it),
    /// converged until the bracket is a few ulps wide.
    ///
    /// # Errors
    /// [`HillError::InvalidInput`] for a non-finite or non-positive `l_mtc` or `q ∉ [q_0, 1]`;
    /// [`HillError::NoEquilibrium`] with the bracket values when the imbalance has the same
    /// sign at both ends (slack tendon, `l_MTC ≤ l_SEE,0`);
    /// [`HillError::EquilibriumNotConverged`] if [`MAX_ITERATIONS`] is reached.
    ///
    /// # Examples
    /// ```
    /// use hill_core::MuscleParams;
    /// let m = MuscleParams::flexor_2014().validate()?;
    /// let l_ce = m.equilibrium_l_ce(0.264, 1.0)?;
    /// assert!((l_ce - 0.0806196902).abs() < 1e-10);   // model.md reference value
    /// assert!(m.equilibrium_l_ce(0.17, 0.5).is_err());  // slack tendon
    /// # Ok::<(), hill_core::HillError>(())
    /// ```
    pub fn equilibrium_l_ce(&self, l_mtc: f64, q: f64) -> Result<f64, HillError> {
        HillError::check_input("l_MTC", l_mtc, Allowed::Above(0.0))?;
        HillError::check_input("q", q, Allowed::Closed(self.params().q_0, 1.0))?;
        let f = |l_ce| self.static_imbalance(l_ce, l_mtc, q);
        let (lo, hi) = (0.0, l_mtc);
        let (f_lo, f_hi) = (f(lo), f(hi));
        if f_lo == 0.0 {
            return Ok(lo);
        }
        if f_hi == 0.0 {
            return Ok(hi);
        }
        if (f_lo < 0.0) == (f_hi < 0.0) {
            return Err(HillError::NoEquilibrium {
                l_mtc,
                q,
                lo,
                hi,
                f_lo,
                f_hi,
            });
        }
        brent(f, lo, hi, f_lo, f_hi).map_err(|(iterations, width)| {
            HillError::EquilibriumNotConverged {
                l_mtc,
                q,
                iterations,
                width,
            }
        })
    }
}

/// Find a root of `f` in `[a, b]` (`f(a)`, `f(b)` of opposite sign) by Brent's method.
///
/// Converges until the bracket half-width is below `2 ε |b|` (a few ulps) or `f(b) = 0`.
/// Returns `Err((iterations, bracket width))` when [`MAX_ITERATIONS`] is exhausted.
fn brent(f: impl Fn(f64) -> f64, a: f64, b: f64, fa: f64, fb: f64) -> Result<f64, (u32, f64)> {
    let (mut a, mut b, mut fa, mut fb) = (a, b, fa, fb);
    let (mut c, mut fc) = (a, fa);
    let (mut d, mut e) = (b - a, b - a);
    for _ in 0..MAX_ITERATIONS {
        if (fb > 0.0) == (fc > 0.0) {
            (c, fc) = (a, fa);
            d = b - a;
            e = d;
        }
        if math::abs(fc) < math::abs(fb) {
            (a, b, c) = (b, c, b);
            (fa, fb, fc) = (fb, fc, fb);
        }
        let tol = 2.0 * f64::EPSILON * math::abs(b);
        let m = 0.5 * (c - b);
        if math::abs(m) <= tol || fb == 0.0 {
            return Ok(b);
        }
        if math::abs(e) < tol || math::abs(fa) <= math::abs(fb) {
            d = m;
            e = m;
        } else {
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (2.0 * m * s, 1.0 - s)
            } else {
                let (qa, r) = (fa / fc, fb / fc);
                (
                    s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0)),
                    (qa - 1.0) * (r - 1.0) * (s - 1.0),
                )
            };
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - math::abs(tol * q)).min(math::abs(e * q)) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        }
        (a, fa) = (b, fb);
        b += if math::abs(d) > tol {
            d
        } else if m > 0.0 {
            tol
        } else {
            -tol
        };
        fb = f(b);
    }
    Err((MAX_ITERATIONS, math::abs(c - b)))
}
