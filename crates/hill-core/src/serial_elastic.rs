//! Serial elastic element, SEE: tendon and aponeurosis (Eq. 14).

use crate::math;
use crate::params::Muscle;

/// Return the SEE force `F_SEE(l_SEE)` (N), Eq. 14.
///
/// ```text
/// F_SEE = 0                                    for l_SEE ≤ l_SEE,0
///       = K_SEE,nl (l_SEE − l_SEE,0)^ν_SEE     for l_SEE,0 < l_SEE < l_SEE,nll
///       = ΔF_SEE,0 + K_SEE,l (l_SEE − l_SEE,nll) for l_SEE ≥ l_SEE,nll
/// ```
/// `l_SEE` in m. Force and slope are continuous at `l_SEE,nll` by construction
/// of the derived constants.
#[inline]
pub fn force(m: &Muscle, l_see: f64) -> f64 {
    // Both regions are computed and one selected (branch-free); max(·, 0) makes the
    // power law 0 for a slack tendon.
    let toe = m.k_see_nl() * m.pow_see((l_see - m.params().l_see0).max(0.0));
    let linear = m.params().delta_f_see0 + m.k_see_l() * (l_see - m.l_see_nll());
    math::select(l_see < m.l_see_nll(), toe, linear)
}
