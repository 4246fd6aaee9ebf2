//! Parallel elastic element, PEE (paper section 2.2, Eq. 12): zero below the rest length
//! `l_PEE,0`, then the power law `K_PEE (l_CE − l_PEE,0)^ν_PEE`.

use crate::params::Muscle;

/// Return the PEE force `F_PEE(l_CE)` (N), Eq. 12.
///
/// ```text
/// F_PEE = 0                              for l_CE < l_PEE,0
///       = K_PEE (l_CE − l_PEE,0)^ν_PEE   otherwise
/// ```
/// `l_CE` in m.
#[inline]
pub fn force(m: &Muscle, l_ce: f64) -> f64 {
    let stretch = l_ce - m.l_pee0();
    if stretch < 0.0 { 0.0 } else { m.k_pee() * m.pow_pee(stretch) }
}

/// Return the PEE stiffness `dF_PEE/dl_CE` (N/m) of Eq. 12.
///
/// ```text
/// dF_PEE/dl_CE = 0                                 for l_CE < l_PEE,0
///              = K_PEE ν_PEE (l_CE − l_PEE,0)^(ν_PEE−1) otherwise
/// ```
/// At `l_CE = l_PEE,0` this is the right-hand slope (the piece the value uses), 0 for `ν_PEE > 1`.
#[inline]
pub fn stiffness(m: &Muscle, l_ce: f64) -> f64 {
    let stretch = l_ce - m.l_pee0();
    if stretch < 0.0 { 0.0 } else { m.k_pee() * m.d_pow_pee(stretch) }
}
