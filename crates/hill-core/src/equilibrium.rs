//! Initial condition (paper section 2.6 step 1): `l_CE` from the static force balance
//! `q F_isom F_max + F_PEE = F_SEE` (Eq. 1 with all velocities zero; Eq. 2, 12, 14),
//! bracketed on `[0, l_MTC]` and solved by Brent's method (`hill_ode::roots`).

use crate::elements::{force_length, parallel_elastic, serial_elastic};
use crate::error::{Allowed, HillError};
use crate::numeric::math;
use crate::numeric::roots::{self, Bracket};
use crate::params::Muscle;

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
    /// assert!((l_ce - 0.0806196902).abs() < 1e-10);   // docs/reference/model.md#reference-checks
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
            return Err(HillError::NoEquilibrium { l_mtc, q, lo, hi, f_lo, f_hi });
        }
        let mut f = |l_ce| Ok::<f64, core::convert::Infallible>(f(l_ce));
        match roots::brent(&mut f, (lo, f_lo), (hi, f_hi), 0.0, MAX_ITERATIONS) {
            Ok(Bracket::Converged { root, .. }) => Ok(root.0),
            Ok(Bracket::Exhausted { root, other }) => Err(HillError::EquilibriumNotConverged {
                l_mtc,
                q,
                iterations: MAX_ITERATIONS,
                width: math::abs(other.0 - root.0),
            }),
            Err(never) => match never {},
        }
    }
}
