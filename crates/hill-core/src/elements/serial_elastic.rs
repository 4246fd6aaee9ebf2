//! Serial elastic element, SEE: tendon and aponeurosis (paper section 2.4, Eq. 14): slack
//! below `l_SEE,0`, a non-linear toe zone up to `l_SEE,nll`, then linear.

use crate::constants::Consts;
use crate::numeric::real::{Real, select_lazy};
use crate::params::Muscle;

/// `F_SEE(l_SEE)` (N) of Eq. 14 for any number type (see [`force`]).
#[cfg_attr(not(debug_assertions), inline(always))]
pub(crate) fn see<R: Real>(c: &Consts<R::Coef>, l_see: R) -> R {
    let zero = l_see.constant(0.0);
    let taut = select_lazy!(
        R,
        l_see.lt(R::lift(c.l_see_nll)),
        (l_see - c.l_see0).max(zero).pow(&c.nu_see) * c.k_see_nl,
        (l_see - c.l_see_nll).mul_c_add(c.k_see_l, R::lift(c.delta_f_see0))
    );
    select_lazy!(R, l_see.le(R::lift(c.l_see0)), zero, taut)
}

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
    see(m.consts(), l_see)
}
