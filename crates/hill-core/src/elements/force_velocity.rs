//! CE force–velocity relation (paper section 2.1): the Hill parameters `A_rel`, `B_rel`
//! of the concentric hyperbola (Eq. 3–7, depending on `l_CE` and `q`) and of the eccentric
//! one (Eq. 8–11, with the slope factor `S_e` and the force factor `F_e`), and the CE force
//! on either branch for a given `l̇_CE`.

use crate::constants::Consts;
use crate::numeric::real::Real;
use crate::params::Muscle;

/// The normalised Hill parameters of one hyperbola branch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HillParameters<R = f64> {
    /// `A_rel` (1): force asymptote is `−A_rel F_max`.
    pub a_rel: R,
    /// `B_rel` (1/s): velocity asymptote is `B_rel l_CE,opt`.
    pub b_rel: R,
}

/// Per lane the Hill parameters `a` where `m`, `b` elsewhere.
#[cfg_attr(not(debug_assertions), inline(always))]
pub(crate) fn select_hill<R: Real>(
    m: R::Mask,
    a: HillParameters<R>,
    b: HillParameters<R>,
) -> HillParameters<R> {
    HillParameters { a_rel: R::select(m, a.a_rel, b.a_rel), b_rel: R::select(m, a.b_rel, b.b_rel) }
}

/// Eq. 4–7 for any number type (see [`concentric`]).
#[cfg_attr(not(debug_assertions), inline(always))]
pub(crate) fn concentric_hill<R: Real>(
    c: &Consts<R::Coef>,
    l_ce: R,
    f_isom: R,
    q: R,
) -> HillParameters<R> {
    let l_a = R::select(l_ce.lt(R::lift(c.l_ce_opt)), f_isom.constant(1.0), f_isom);
    HillParameters {
        a_rel: l_a * c.a_rel0 * q.mul_add(q.constant(3.0), q.constant(1.0)) / 4.0,
        b_rel: q.mul_add(q.constant(4.0), q.constant(3.0)) * c.b_rel0 * (1.0 / 7.0),
    }
}

/// Eq. 10–11 for any number type (see [`eccentric`]).
#[cfg_attr(not(debug_assertions), inline(always))]
pub(crate) fn eccentric_hill<R: Real>(
    c: &Consts<R::Coef>,
    conc: HillParameters<R>,
    f_isom: R,
    q: R,
) -> HillParameters<R> {
    let qf = q * f_isom;
    HillParameters {
        a_rel: -(qf * c.f_e),
        b_rel: conc.b_rel * qf * c.one_minus_f_e / ((qf + conc.a_rel) * c.s_e),
    }
}

/// Eq. 3 / 8 for any number type (see [`force`]).
#[cfg_attr(not(debug_assertions), inline(always))]
pub(crate) fn ce_force<R: Real>(
    c: &Consts<R::Coef>,
    hill: HillParameters<R>,
    f_isom: R,
    q: R,
    dot_l_ce: R,
) -> R {
    // (q F_isom + A)/(1 − l̇/(l_opt B)) as one division: (q F_isom + A) l_opt B/(l_opt B − l̇).
    let lb = hill.b_rel * c.l_ce_opt;
    (q.mul_add(f_isom, hill.a_rel) * lb / (lb - dot_l_ce) - hill.a_rel) * c.f_max
}

/// Return the concentric Hill parameters `A_rel(l_CE, q)`, `B_rel(q)`, Eq. 4–7.
///
/// ```text
/// A_rel = A_rel,0 · L_A · (1 + 3q)/4,  L_A = 1 for l_CE < l_CE,opt, F_isom otherwise
/// B_rel = B_rel,0 · (3 + 4q)/7
/// ```
#[inline]
pub fn concentric(m: &Muscle, l_ce: f64, f_isom: f64, q: f64) -> HillParameters {
    concentric_hill(m.consts(), l_ce, f_isom, q)
}

/// Return the eccentric Hill parameters `A_rel,e`, `B_rel,e`, Eq. 10–11.
///
/// ```text
/// A_rel,e = −F_e q F_isom
/// B_rel,e = B_rel q F_isom (1 − F_e) / (S_e (q F_isom + A_rel))
/// ```
/// with the concentric `A_rel`, `B_rel` of [`concentric`] (docs/reference/model.md, step 7).
#[inline]
pub fn eccentric(m: &Muscle, concentric: HillParameters, f_isom: f64, q: f64) -> HillParameters {
    eccentric_hill(m.consts(), concentric, f_isom, q)
}

/// Return the CE force `F_CE` (N) on the hyperbola `hill`, Eq. 3 / Eq. 8.
///
/// ```text
/// F_CE = F_max ((q F_isom + A)/(1 − l̇_CE/(l_CE,opt B)) − A)
/// ```
/// `dot_l_ce` in m/s (negative = shortening).
#[inline]
pub fn force(m: &Muscle, hill: HillParameters, f_isom: f64, q: f64, dot_l_ce: f64) -> f64 {
    ce_force(m.consts(), hill, f_isom, q, dot_l_ce)
}
