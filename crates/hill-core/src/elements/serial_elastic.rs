//! Serial elastic element, SEE: tendon and aponeurosis (paper section 2.4, Eq. 14): slack
//! below `l_SEE,0`, a non-linear toe zone up to `l_SEE,nll`, then linear.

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
    let l_see0 = m.params().l_see0;
    if l_see <= l_see0 {
        0.0
    } else if l_see < m.l_see_nll() {
        m.k_see_nl() * m.pow_see(l_see - l_see0)
    } else {
        m.params().delta_f_see0 + m.k_see_l() * (l_see - m.l_see_nll())
    }
}

/// Return the SEE stiffness `dF_SEE/dl_SEE` (N/m) of Eq. 14.
///
/// ```text
/// dF_SEE/dl_SEE = 0                                  for l_SEE ≤ l_SEE,0
///               = K_SEE,nl ν_SEE (l_SEE − l_SEE,0)^(ν_SEE−1) for l_SEE,0 < l_SEE < l_SEE,nll
///               = K_SEE,l                           for l_SEE ≥ l_SEE,nll
/// ```
/// One-sided at `l_SEE,0` (left: 0) and `l_SEE,nll` (right: `K_SEE,l`), as the value's pieces;
/// the slope is continuous at `l_SEE,nll` by construction of the constants.
#[inline]
pub fn stiffness(m: &Muscle, l_see: f64) -> f64 {
    let l_see0 = m.params().l_see0;
    if l_see <= l_see0 {
        0.0
    } else if l_see < m.l_see_nll() {
        m.k_see_nl() * m.d_pow_see(l_see - l_see0)
    } else {
        m.k_see_l()
    }
}
