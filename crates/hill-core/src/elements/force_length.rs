//! CE force–length relation (paper section 2.1, Eq. 2): the isometric force `F_isom(l_CE)`
//! of the contractile element, a bell curve `exp(−|(l_CE/l_CE,opt − 1)/ΔW|^ν)` with
//! separate width and exponent on the ascending and descending limb.

use crate::constants::Consts;
use crate::numeric::real::{Real, select_lazy};
use crate::params::Muscle;

/// `F_isom(l_CE)` (1) of Eq. 2 for any number type (see [`f_isom`]).
#[cfg_attr(not(debug_assertions), inline(always))]
pub(crate) fn isometric<R: Real>(c: &Consts<R::Coef>, l_ce: R) -> R {
    // l_CE/l_CE,opt − 1 as (l_CE − l_CE,opt)/l_CE,opt: its sign is exact, so each limb's
    // |stretch| is the stretch (descending) or its negative (ascending) without an abs, and
    // the derivative at l_CE = l_CE,opt is that of the limb the value uses.
    let stretch = (l_ce - c.l_ce_opt) * c.inv_l_ce_opt;
    let descending = l_ce.ge(R::lift(c.l_ce_opt));
    let power = select_lazy!(
        R,
        descending,
        (stretch * c.inv_w_des).pow(&c.nu_ce_des),
        (-stretch * c.inv_w_asc).pow(&c.nu_ce_asc)
    );
    (-power).exp()
}

/// Return the normalised isometric force `F_isom(l_CE)` (1), Eq. 2.
///
/// ```text
/// F_isom = exp(−|(l_CE/l_CE,opt − 1)/ΔW_limb|^ν_CE,limb)
/// ```
/// with the descending-limb constants where `l_CE ≥ l_CE,opt` and the ascending
/// ones otherwise (docs/reference/model.md, step 1). `l_CE` in m.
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
    isometric(m.consts(), l_ce)
}
