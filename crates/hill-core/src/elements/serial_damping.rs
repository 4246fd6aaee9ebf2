//! Serial damping element, SDE (paper section 2.3, Eq. 13): a viscous force on the
//! velocity difference `l̇_MTC − l̇_CE` whose coefficient grows linearly with the muscle
//! force `F_CE + F_PEE` from `R_SE d_SE,max` to `d_SE,max`.

use crate::constants::Consts;
use crate::numeric::real::Real;
use crate::params::Muscle;

/// `F_SDE` (N) of Eq. 13 for any number type (see [`force`]).
#[cfg_attr(not(debug_assertions), inline(always))]
pub(crate) fn sde<R: Real>(c: &Consts<R::Coef>, f_ce: R, f_pee: R, dot_l_mtc: R, dot_l_ce: R) -> R {
    let share = ((f_ce + f_pee) * c.one_minus_r_se).mul_c_add(c.inv_f_max, R::lift(c.r_se));
    share * c.d_se_max * (dot_l_mtc - dot_l_ce)
}

/// Return the SDE force `F_SDE` (N), Eq. 13.
///
/// ```text
/// F_SDE = d_SE,max ((1 − R_SE)(F_CE + F_PEE)/F_max + R_SE)(l̇_MTC − l̇_CE)
/// ```
/// Forces in N, velocities in m/s.
#[inline]
pub fn force(m: &Muscle, f_ce: f64, f_pee: f64, dot_l_mtc: f64, dot_l_ce: f64) -> f64 {
    sde(m.consts(), f_ce, f_pee, dot_l_mtc, dot_l_ce)
}
