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
