//! Serial damping element, SDE (paper section 2.3, Eq. 13): a viscous force on the
//! velocity difference `l̇_MTC − l̇_CE` whose coefficient grows linearly with the muscle
//! force `F_CE + F_PEE` from `R_SE d_SE,max` to `d_SE,max`.

use crate::params::Muscle;

/// Return the SDE force `F_SDE` (N), Eq. 13.
///
/// ```text
/// F_SDE = d_SE,max ((1 − R_SE)(F_CE + F_PEE)/F_max + R_SE)(l̇_MTC − l̇_CE)
/// ```
/// Forces in N, velocities in m/s.
#[inline]
pub fn force(m: &Muscle, f_ce: f64, f_pee: f64, dot_l_mtc: f64, dot_l_ce: f64) -> f64 {
    let p = m.params();
    m.d_se_max()
        * ((1.0 - p.r_se) * (f_ce + f_pee) * m.inv_f_max() + p.r_se)
        * (dot_l_mtc - dot_l_ce)
}

/// Return `[∂F_SDE/∂(F_CE + F_PEE) (1), ∂F_SDE/∂l̇_MTC (N·s/m), ∂F_SDE/∂l̇_CE (N·s/m)]` of Eq. 13.
///
/// ```text
/// ∂F_SDE/∂(F_CE + F_PEE) = d_SE,max (1 − R_SE)(l̇_MTC − l̇_CE)/F_max
/// ∂F_SDE/∂l̇_MTC = −∂F_SDE/∂l̇_CE = d_SE,max ((1 − R_SE)(F_CE + F_PEE)/F_max + R_SE)
/// ```
#[inline]
pub fn slopes(m: &Muscle, f_ce: f64, f_pee: f64, dot_l_mtc: f64, dot_l_ce: f64) -> [f64; 3] {
    let p = m.params();
    let d = m.d_se_max();
    let h = d * ((1.0 - p.r_se) * (f_ce + f_pee) * m.inv_f_max() + p.r_se);
    [d * (1.0 - p.r_se) * (dot_l_mtc - dot_l_ce) * m.inv_f_max(), h, -h]
}
