//! Parallel elastic element, PEE (paper section 2.2, Eq. 12): zero below the rest length
//! `l_PEE,0`, then the power law `K_PEE (l_CE − l_PEE,0)^ν_PEE`.

use crate::constants::Consts;
use crate::numeric::real::{Real, select_lazy};
use crate::params::Muscle;

/// `F_PEE(l_CE)` (N) of Eq. 12 for any number type (see [`force`]).
#[cfg_attr(not(debug_assertions), inline(always))]
pub(crate) fn pee<R: Real>(c: &Consts<R::Coef>, l_ce: R) -> R {
    let stretch = l_ce - c.l_pee0;
    let zero = stretch.constant(0.0);
    select_lazy!(R, stretch.lt(zero), zero, stretch.max(zero).pow(&c.nu_pee) * c.k_pee)
}

/// Return the PEE force `F_PEE(l_CE)` (N), Eq. 12.
///
/// ```text
/// F_PEE = 0                              for l_CE < l_PEE,0
///       = K_PEE (l_CE − l_PEE,0)^ν_PEE   otherwise
/// ```
/// `l_CE` in m.
#[inline]
pub fn force(m: &Muscle, l_ce: f64) -> f64 {
    pee(m.consts(), l_ce)
}
