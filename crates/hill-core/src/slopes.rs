//! TEMPORARY (until the layout refactor lands): the element slopes, to be moved beside
//! each element's equation in `elements/*.rs` and `numeric/power.rs`.

use crate::force_velocity::HillParameters;
use crate::math;
use crate::params::Muscle;
use crate::power::Power;

// ---- numeric/power.rs -------------------------------------------------------------

impl Power {
    /// Return `d(x^ν)/dx = ν x^(ν−1)` for `x ≥ 0` in closed form (`1.5 √x` for `x √x`), so
    /// that `x = 0` gives `0` for `ν > 1`, `1` for `ν = 1` and `+∞` for `ν < 1` — never `0 · ∞`.
    #[inline(always)]
    pub(crate) fn slope(self, x: f64) -> f64 {
        match self {
            Power::One => 1.0,
            Power::ThreeHalves => 1.5 * math::sqrt(x),
            Power::Two => 2.0 * x,
            Power::FiveHalves => 2.5 * x * math::sqrt(x),
            Power::Three => 3.0 * x * x,
            Power::General(nu) => nu * math::powf(x, nu - 1.0),
        }
    }
}

// ---- elements/force_length.rs -----------------------------------------------------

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

// ---- elements/parallel_elastic.rs -------------------------------------------------

/// Return the PEE stiffness `dF_PEE/dl_CE` (N/m) of Eq. 12.
///
/// ```text
/// dF_PEE/dl_CE = 0                                 for l_CE < l_PEE,0
///              = K_PEE ν_PEE (l_CE − l_PEE,0)^(ν_PEE−1) otherwise
/// ```
/// At `l_CE = l_PEE,0` this is the right-hand slope (the piece the value uses), 0 for `ν_PEE > 1`.
#[inline]
pub fn pee_stiffness(m: &Muscle, l_ce: f64) -> f64 {
    let stretch = l_ce - m.l_pee0();
    if stretch < 0.0 { 0.0 } else { m.k_pee() * m.d_pow_pee(stretch) }
}

// ---- elements/serial_elastic.rs ---------------------------------------------------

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
pub fn see_stiffness(m: &Muscle, l_see: f64) -> f64 {
    let l_see0 = m.params().l_see0;
    if l_see <= l_see0 {
        0.0
    } else if l_see < m.l_see_nll() {
        m.k_see_nl() * m.d_pow_see(l_see - l_see0)
    } else {
        m.k_see_l()
    }
}

// ---- elements/force_velocity.rs ---------------------------------------------------

/// The partials of one hyperbola's Hill parameters with respect to `(l_CE, q)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HillSlopes {
    /// `[∂A_rel/∂l_CE (1/m), ∂A_rel/∂q (1)]`.
    pub a_rel: [f64; 2],
    /// `[∂B_rel/∂l_CE (1/(s·m)), ∂B_rel/∂q (1/s)]`.
    pub b_rel: [f64; 2],
}

/// Return the partials of the concentric `A_rel`, `B_rel` (Eq. 4–7) given
/// `d_f_isom = dF_isom/dl_CE` (1/m).
///
/// ```text
/// ∂A_rel/∂l_CE = A_rel,0 (1 + 3q)/4 · dF_isom/dl_CE for l_CE ≥ l_CE,opt (L_A = F_isom), else 0
/// ∂A_rel/∂q    = A_rel,0 L_A · 3/4,   ∂B_rel/∂q = B_rel,0 · 4/7
/// ```
#[inline]
pub fn concentric_slopes(m: &Muscle, l_ce: f64, f_isom: f64, d_f_isom: f64, q: f64) -> HillSlopes {
    let p = m.params();
    let (l_a, d_l_a) = if l_ce < p.l_ce_opt { (1.0, 0.0) } else { (f_isom, d_f_isom) };
    HillSlopes {
        a_rel: [p.a_rel0 * d_l_a * (1.0 + 3.0 * q) / 4.0, p.a_rel0 * l_a * 0.75],
        b_rel: [0.0, p.b_rel0 * 4.0 * (1.0 / 7.0)],
    }
}

/// Return the partials of the eccentric `A_rel,e`, `B_rel,e` (Eq. 10–11), given the
/// concentric parameters and their slopes.
///
/// ```text
/// ∂A_rel,e = −F_e ∂(q F_isom)
/// ∂B_rel,e = k/s (∂B_rel qF + B_rel ∂(qF) − B_rel qF (∂(qF) + ∂A_rel)/s),
///            qF = q F_isom, s = qF + A_rel, k = (1 − F_e)/S_e
/// ```
#[inline]
pub fn eccentric_slopes(
    m: &Muscle,
    conc: HillParameters,
    conc_slopes: HillSlopes,
    f_isom: f64,
    d_f_isom: f64,
    q: f64,
) -> HillSlopes {
    let p = m.params();
    let qf = q * f_isom;
    let d_qf = [q * d_f_isom, f_isom];
    let s = qf + conc.a_rel;
    let k = (1.0 - p.f_e) / (p.s_e * s);
    let b = conc.b_rel;
    let d_b = |i: usize| {
        let (db, dqf, da) = (conc_slopes.b_rel[i], d_qf[i], conc_slopes.a_rel[i]);
        k * (db * qf + b * dqf - b * qf * (dqf + da) / s)
    };
    HillSlopes { a_rel: [-p.f_e * d_qf[0], -p.f_e * d_qf[1]], b_rel: [d_b(0), d_b(1)] }
}

/// Return `[∂F_CE/∂l_CE (N/m), ∂F_CE/∂q (N), ∂F_CE/∂l̇_CE (N·s/m)]` of Eq. 3 / 8 on the
/// hyperbola `hill` with parameter slopes `slopes`, at `l̇_CE = dot_l_ce`.
///
/// ```text
/// F_CE = F_max ((qF + A) g − A),  g = L/(L − l̇_CE),  L = l_CE,opt B,  g − 1 = l̇_CE/(L − l̇_CE)
/// ∂F_CE = F_max (∂(qF) g + ∂A (g − 1) + (qF + A) ∂g),  ∂g/∂B = −l_CE,opt l̇_CE/(L − l̇_CE)²
/// ∂F_CE/∂l̇_CE = F_max (qF + A) L/(L − l̇_CE)²
/// ```
#[inline]
pub fn force_slopes(
    m: &Muscle,
    hill: HillParameters,
    slopes: HillSlopes,
    f_isom: f64,
    d_f_isom: f64,
    q: f64,
    dot_l_ce: f64,
) -> [f64; 3] {
    let p = m.params();
    let lb = p.l_ce_opt * hill.b_rel;
    let inv_gap = 1.0 / (lb - dot_l_ce);
    let g = lb * inv_gap;
    let g_minus_1 = dot_l_ce * inv_gap;
    let num = q * f_isom + hill.a_rel;
    let dg_db = -p.l_ce_opt * dot_l_ce * inv_gap * inv_gap;
    let d_qf = [q * d_f_isom, f_isom];
    let d = |i: usize| {
        p.f_max * (d_qf[i] * g + slopes.a_rel[i] * g_minus_1 + num * dg_db * slopes.b_rel[i])
    };
    [d(0), d(1), p.f_max * num * g * inv_gap]
}

// ---- elements/serial_damping.rs ---------------------------------------------------

/// Return `[∂F_SDE/∂(F_CE + F_PEE) (1), ∂F_SDE/∂l̇_MTC (N·s/m), ∂F_SDE/∂l̇_CE (N·s/m)]` of Eq. 13.
///
/// ```text
/// ∂F_SDE/∂(F_CE + F_PEE) = d_SE,max (1 − R_SE)(l̇_MTC − l̇_CE)/F_max
/// ∂F_SDE/∂l̇_MTC = −∂F_SDE/∂l̇_CE = d_SE,max ((1 − R_SE)(F_CE + F_PEE)/F_max + R_SE)
/// ```
#[inline]
pub fn sde_slopes(m: &Muscle, f_ce: f64, f_pee: f64, dot_l_mtc: f64, dot_l_ce: f64) -> [f64; 3] {
    let p = m.params();
    let d = m.d_se_max();
    let h = d * ((1.0 - p.r_se) * (f_ce + f_pee) * m.inv_f_max() + p.r_se);
    [d * (1.0 - p.r_se) * (dot_l_mtc - dot_l_ce) * m.inv_f_max(), h, -h]
}
