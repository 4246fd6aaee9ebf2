//! CE force–velocity relation (paper section 2.1): the Hill parameters `A_rel`, `B_rel`
//! of the concentric hyperbola (Eq. 3–7, depending on `l_CE` and `q`) and of the eccentric
//! one (Eq. 8–11, with the slope factor `S_e` and the force factor `F_e`), and the CE force
//! on either branch for a given `l̇_CE`.

use crate::params::Muscle;

/// The normalised Hill parameters of one hyperbola branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HillParameters {
    /// `A_rel` (1): force asymptote is `−A_rel F_max`.
    pub a_rel: f64,
    /// `B_rel` (1/s): velocity asymptote is `B_rel l_CE,opt`.
    pub b_rel: f64,
}

/// Return the concentric Hill parameters `A_rel(l_CE, q)`, `B_rel(q)`, Eq. 4–7.
///
/// ```text
/// A_rel = A_rel,0 · L_A · (1 + 3q)/4,  L_A = 1 for l_CE < l_CE,opt, F_isom otherwise
/// B_rel = B_rel,0 · (3 + 4q)/7
/// ```
#[inline]
pub fn concentric(m: &Muscle, l_ce: f64, f_isom: f64, q: f64) -> HillParameters {
    let p = m.params();
    let l_a = if l_ce < p.l_ce_opt { 1.0 } else { f_isom };
    HillParameters {
        a_rel: p.a_rel0 * l_a * (1.0 + 3.0 * q) / 4.0,
        b_rel: p.b_rel0 * (3.0 + 4.0 * q) * (1.0 / 7.0),
    }
}

/// Return the eccentric Hill parameters `A_rel,e`, `B_rel,e`, Eq. 10–11.
///
/// ```text
/// A_rel,e = −F_e q F_isom
/// B_rel,e = B_rel q F_isom (1 − F_e) / (S_e (q F_isom + A_rel))
/// ```
/// with the concentric `A_rel`, `B_rel` of [`concentric`] (model.md step 7).
#[inline]
pub fn eccentric(m: &Muscle, concentric: HillParameters, f_isom: f64, q: f64) -> HillParameters {
    let p = m.params();
    let qf = q * f_isom;
    HillParameters {
        a_rel: -p.f_e * qf,
        b_rel: concentric.b_rel * qf * (1.0 - p.f_e) / (p.s_e * (qf + concentric.a_rel)),
    }
}

/// Return the CE force `F_CE` (N) on the hyperbola `hill`, Eq. 3 / Eq. 8.
///
/// ```text
/// F_CE = F_max ((q F_isom + A)/(1 − l̇_CE/(l_CE,opt B)) − A)
/// ```
/// `dot_l_ce` in m/s (negative = shortening).
#[inline]
pub fn force(m: &Muscle, hill: HillParameters, f_isom: f64, q: f64, dot_l_ce: f64) -> f64 {
    let p = m.params();
    // (q F_isom + A)/(1 − l̇/(l_opt B)) as one division: (q F_isom + A) l_opt B/(l_opt B − l̇).
    let lb = p.l_ce_opt * hill.b_rel;
    p.f_max * ((q * f_isom + hill.a_rel) * lb / (lb - dot_l_ce) - hill.a_rel)
}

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
