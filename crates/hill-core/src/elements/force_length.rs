//! CE force–length relation (paper section 2.1, Eq. 2): the isometric force `F_isom(l_CE)`
//! of the contractile element, a bell curve `exp(−|(l_CE/l_CE,opt − 1)/ΔW|^ν)` with
//! separate width and exponent on the ascending and descending limb.

use crate::numeric::{lanes, math};
use crate::params::Muscle;

/// Return the normalised isometric force `F_isom(l_CE)` (1), Eq. 2.
///
/// ```text
/// F_isom = exp(−|(l_CE/l_CE,opt − 1)/ΔW_limb|^ν_CE,limb)
/// ```
/// with the descending-limb constants where `l_CE ≥ l_CE,opt` and the ascending
/// ones otherwise (model.md step 1). `l_CE` in m.
///
/// # Examples
/// ```
/// use hill_core::{force_length, MuscleParams};
/// let m = MuscleParams::flexor_2014().validate()?;
/// assert_eq!(force_length::f_isom(&m, 0.092), 1.0);
/// # Ok::<(), hill_core::HillError>(())
/// ```
#[inline]
pub fn f_isom(m: &Muscle, l_ce: f64) -> f64 {
    let p = m.params();
    let stretch = l_ce * m.inv_l_ce_opt() - 1.0;
    let (inv_des, inv_asc) = m.inv_widths();
    let power = if l_ce >= p.l_ce_opt {
        m.pow_ce_des(math::abs(stretch * inv_des))
    } else {
        m.pow_ce_asc(math::abs(stretch * inv_asc))
    };
    // The crate's exp (≤ 1 ulp), shared with the SIMD kernel so both agree bit for bit.
    lanes::exp_one(-power)
}

/// Return the slope `dF_isom/dl_CE` (1/m) of Eq. 2, given `f_isom = F_isom(l_CE)`.
///
/// ```text
/// dF_isom/dl_CE = −F_isom · ν z^(ν−1) · dz/dl_CE,   z = |l_CE/l_CE,opt − 1|/ΔW_limb
/// dz/dl_CE = +1/(ΔW_des l_CE,opt) on the descending limb (l_CE ≥ l_CE,opt),
///            −1/(ΔW_asc l_CE,opt) on the ascending limb
/// ```
/// At `l_CE = l_CE,opt` the value uses the descending limb, and so does the slope (one-sided;
/// both sides are 0 for `ν > 1`).
#[inline]
pub fn slope(m: &Muscle, l_ce: f64, f_isom: f64) -> f64 {
    let p = m.params();
    let stretch = l_ce * m.inv_l_ce_opt() - 1.0;
    let (inv_des, inv_asc) = m.inv_widths();
    let dz = if l_ce >= p.l_ce_opt {
        m.d_pow_ce_des(math::abs(stretch * inv_des)) * inv_des
    } else {
        -m.d_pow_ce_asc(math::abs(stretch * inv_asc)) * inv_asc
    };
    -f_isom * dz * m.inv_l_ce_opt()
}
