//! The branch-free batch kernel: one MTC evaluation (model.md steps 1–10) on `L` states
//! at once, every branch of the model a lane select.
//!
//! The equations are those of the scalar reference, [`Muscle::evaluate`], in the same order
//! and with the same floating-point operations (and the same `exp`, [`lanes::exp`]), so that
//! every lane agrees with it bit for bit: force–length (Eq. 2, both limbs computed,
//! selected), PEE (Eq. 12, slack selected), SEE (Eq. 14, three regions selected), the force
//! balance (Eq. 16–18), the concentric root (Eq. 19, the cancellation-free form chosen per
//! lane), the eccentric pass (Eq. 8–11, computed only when some lane lengthens), CE, SDE and
//! MTC forces (Eq. 3/8, 13). A chunk that holds an invalid input, or whose result would be an
//! error (unbounded root, overflow), returns `None`: the caller re-runs it through the scalar
//! path, which names the first bad state.

use crate::contraction::{C2_RELATIVE_FLOOR, Flags, ModelVariant};
use crate::numeric::lanes::{self, F, Mask, each_lane};
use crate::numeric::power::Power;
use crate::params::Muscle;

/// The inputs of `L` states.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LaneInput<const L: usize> {
    /// `l_CE` (m).
    pub(crate) l_ce: F<L>,
    /// `l_MTC` (m).
    pub(crate) l_mtc: F<L>,
    /// `l̇_MTC` (m/s).
    pub(crate) dot_l_mtc: F<L>,
    /// `q` (1).
    pub(crate) q: F<L>,
}

/// The outputs of `L` states, as [`crate::MtcOutput`] per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LaneOutput<const L: usize> {
    pub(crate) dot_l_ce: F<L>,
    pub(crate) f_mtc: F<L>,
    pub(crate) f_see: F<L>,
    pub(crate) f_pee: F<L>,
    pub(crate) f_isom: F<L>,
    pub(crate) f_ce: F<L>,
    pub(crate) f_sde: F<L>,
    /// Lanes on the eccentric branch.
    pub(crate) eccentric: Mask<L>,
    /// [`Flags`] bits per lane (zero unless asked for).
    pub(crate) flags: [u8; L],
}

/// An exponent `ν` for `L` lanes: one [`Power`] for all of them, or one per lane.
#[derive(Debug, Clone, Copy)]
pub(crate) enum LanePower<const L: usize> {
    /// Every lane uses this exponent.
    Uniform(Power),
    /// Lanes of a gathered chunk with different exponents.
    Mixed([Power; L]),
}

impl<const L: usize> LanePower<L> {
    fn gather(p: [Power; L]) -> Self {
        if p.iter().all(|&x| x == p[0]) { LanePower::Uniform(p[0]) } else { LanePower::Mixed(p) }
    }

    /// `x^ν` per lane for `x ≥ 0`: the products of `x` and `√x` of [`Power::of`], the
    /// vector [`lanes::powf`] for a uniform general exponent, `powf` per lane when mixed.
    #[cfg_attr(not(debug_assertions), inline(always))]
    fn of(&self, x: F<L>) -> F<L> {
        match *self {
            LanePower::Uniform(Power::One) => x,
            LanePower::Uniform(Power::ThreeHalves) => x * x.sqrt(),
            LanePower::Uniform(Power::Two) => x * x,
            LanePower::Uniform(Power::FiveHalves) => x * x * x.sqrt(),
            LanePower::Uniform(Power::Three) => x * x * x,
            LanePower::Uniform(Power::General(nu)) => lanes::powf::<L>(x, F::splat(nu)),
            LanePower::Mixed(p) => F(each_lane!(L, 0.0, |i| p[i].of(x.0[i]))),
        }
    }
}

/// The parameters and derived constants of the muscles of `L` lanes (one muscle
/// broadcast, or gathered per lane for [`crate::batch::evaluate_each`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct LaneMuscle<const L: usize> {
    f_max: F<L>,
    inv_f_max: F<L>,
    l_ce_opt: F<L>,
    inv_l_ce_opt: F<L>,
    inv_w_des: F<L>,
    inv_w_asc: F<L>,
    a_rel0: F<L>,
    b_rel0: F<L>,
    s_e: F<L>,
    f_e: F<L>,
    l_pee0: F<L>,
    k_pee: F<L>,
    l_see0: F<L>,
    l_see_nll: F<L>,
    k_see_nl: F<L>,
    k_see_l: F<L>,
    delta_f_see0: F<L>,
    d_se_max: F<L>,
    r_se: F<L>,
    q_0: F<L>,
    pow_ce_des: LanePower<L>,
    pow_ce_asc: LanePower<L>,
    pow_pee: LanePower<L>,
    pow_see: LanePower<L>,
}

impl<const L: usize> LaneMuscle<L> {
    /// Lane `i` uses `muscle(i)`.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn gather<'m>(muscle: impl Fn(usize) -> &'m Muscle) -> Self {
        let mut m: [&Muscle; L] = [muscle(0); L];
        for (i, m) in m.iter_mut().enumerate().skip(1) {
            *m = muscle(i);
        }
        macro_rules! f {
            ($g:expr) => {
                F(each_lane!(L, 0.0, |i| $g(m[i])))
            };
        }
        macro_rules! pow {
            ($k:expr) => {
                LanePower::gather(each_lane!(L, Power::One, |i| m[i].powers()[$k]))
            };
        }
        LaneMuscle {
            f_max: f!(|m: &Muscle| m.params().f_max),
            inv_f_max: f!(Muscle::inv_f_max),
            l_ce_opt: f!(|m: &Muscle| m.params().l_ce_opt),
            inv_l_ce_opt: f!(Muscle::inv_l_ce_opt),
            inv_w_des: f!(|m: &Muscle| m.inv_widths().0),
            inv_w_asc: f!(|m: &Muscle| m.inv_widths().1),
            a_rel0: f!(|m: &Muscle| m.params().a_rel0),
            b_rel0: f!(|m: &Muscle| m.params().b_rel0),
            s_e: f!(|m: &Muscle| m.params().s_e),
            f_e: f!(|m: &Muscle| m.params().f_e),
            l_pee0: f!(Muscle::l_pee0),
            k_pee: f!(Muscle::k_pee),
            l_see0: f!(|m: &Muscle| m.params().l_see0),
            l_see_nll: f!(Muscle::l_see_nll),
            k_see_nl: f!(Muscle::k_see_nl),
            k_see_l: f!(Muscle::k_see_l),
            delta_f_see0: f!(|m: &Muscle| m.params().delta_f_see0),
            d_se_max: f!(Muscle::d_se_max),
            r_se: f!(|m: &Muscle| m.params().r_se),
            q_0: f!(|m: &Muscle| m.params().q_0),
            pow_ce_des: pow!(0),
            pow_ce_asc: pow!(1),
            pow_pee: pow!(2),
            pow_see: pow!(3),
        }
    }
}

/// The velocity-independent terms of Eq. 17–18 per lane ([`crate::ForceBalance`]).
struct Balance<const L: usize> {
    f_isom: F<L>,
    f_pee: F<L>,
    f_see: F<L>,
    pee_rel: F<L>,
    damping: F<L>,
    see_minus_pee: F<L>,
    isometric_excess: F<L>,
}

/// `A_rel`, `B_rel` per lane ([`crate::force_velocity::HillParameters`]).
#[derive(Clone, Copy)]
struct Hill<const L: usize> {
    a_rel: F<L>,
    b_rel: F<L>,
}

/// One root of Eq. 16 per lane with its corner cases.
struct Root<const L: usize> {
    value: F<L>,
    /// Negative discriminant: value 0 (the authors' convention).
    clamped: Mask<L>,
    /// `|C_2|` is round-off ([`Flags::C2_NEAR_ZERO`]).
    c2_small: Mask<L>,
    /// Non-finite discriminant or unbounded root: the scalar path reports the error.
    error: Mask<L>,
}

/// Validation as a mask: the conditions of [`Muscle::check_input`], lane by lane.
#[cfg_attr(not(debug_assertions), inline(always))]
fn valid<const L: usize>(m: &LaneMuscle<L>, x: &LaneInput<L>) -> Mask<L> {
    let zero = F::splat(0.0);
    x.l_ce.gt(zero)
        & x.l_ce.lt(x.l_mtc)
        & x.l_mtc.is_finite()
        & x.dot_l_mtc.is_finite()
        & x.q.ge(m.q_0)
        & x.q.le(F::splat(1.0))
}

/// Element forces and the shared terms of the force balance (model.md steps 1–4).
#[cfg_attr(not(debug_assertions), inline(always))]
fn balance<const L: usize>(m: &LaneMuscle<L>, x: &LaneInput<L>) -> Balance<L> {
    let zero = F::splat(0.0);
    // Eq. 2: F_isom = exp(−|(l_CE/l_CE,opt − 1)/ΔW_limb|^ν_CE,limb), limb selected.
    let stretch = x.l_ce * m.inv_l_ce_opt - 1.0;
    let descending = x.l_ce.ge(m.l_ce_opt);
    let power = descending.select(
        m.pow_ce_des.of((stretch * m.inv_w_des).abs()),
        m.pow_ce_asc.of((stretch * m.inv_w_asc).abs()),
    );
    let f_isom = lanes::exp::<L>(-power);
    // Eq. 12: F_PEE = K_PEE (l_CE − l_PEE,0)^ν_PEE, zero while slack.
    let pee_stretch = x.l_ce - m.l_pee0;
    let f_pee = pee_stretch.lt(zero).select(zero, m.k_pee * m.pow_pee.of(pee_stretch.max(zero)));
    // Eq. 14: F_SEE over its three regions.
    let l_see = (x.l_mtc - x.l_ce).abs();
    let nonlinear = m.k_see_nl * m.pow_see.of((l_see - m.l_see0).max(zero));
    let linear = m.delta_f_see0 + m.k_see_l * (l_see - m.l_see_nll);
    let f_see = l_see.le(m.l_see0).select(zero, l_see.lt(m.l_see_nll).select(nonlinear, linear));
    // ForceBalance::new.
    let pee_rel = f_pee * m.inv_f_max;
    let see_minus_pee = f_see - f_pee;
    Balance {
        f_isom,
        f_pee,
        f_see,
        pee_rel,
        damping: m.d_se_max * (m.r_se + (1.0 - m.r_se) * (x.q * f_isom + pee_rel)),
        see_minus_pee,
        isometric_excess: see_minus_pee - m.f_max * x.q * f_isom,
    }
}

/// Concentric Hill parameters, Eq. 4–7 (`L_A = 1` on the ascending limb).
#[cfg_attr(not(debug_assertions), inline(always))]
fn concentric<const L: usize>(m: &LaneMuscle<L>, x: &LaneInput<L>, f_isom: F<L>) -> Hill<L> {
    let l_a = x.l_ce.lt(m.l_ce_opt).select(F::splat(1.0), f_isom);
    Hill {
        a_rel: m.a_rel0 * l_a * (1.0 + 3.0 * x.q) / 4.0,
        b_rel: m.b_rel0 * (3.0 + 4.0 * x.q) * (1.0 / 7.0),
    }
}

/// Eccentric Hill parameters, Eq. 10–11, from the concentric ones.
#[cfg_attr(not(debug_assertions), inline(always))]
fn eccentric<const L: usize>(m: &LaneMuscle<L>, c: Hill<L>, f_isom: F<L>, q: F<L>) -> Hill<L> {
    let qf = q * f_isom;
    Hill { a_rel: -m.f_e * qf, b_rel: c.b_rel * qf * (1.0 - m.f_e) / (m.s_e * (qf + c.a_rel)) }
}

/// The root `(−C_1 + sign √(C_1² − 4 C_2 C_0)) / (2 C_2)` of Eq. 16–19 on hyperbola `h`,
/// in the form [`crate::Quadratic`] picks: the cancellation-free `2 C_0 / (−C_1 − sign √D)`
/// where `−C_1` and `sign √D` have opposite signs, one division per lane either way.
#[cfg_attr(not(debug_assertions), inline(always))]
fn root<const L: usize>(
    m: &LaneMuscle<L>,
    h: Hill<L>,
    b: &Balance<L>,
    dot_l_mtc: F<L>,
    sign: f64,
) -> Root<L> {
    let (a, d, r) = (h.a_rel, m.d_se_max, m.r_se);
    // Eq. 17–18.
    let lb = m.l_ce_opt * h.b_rel;
    let d0 = lb * b.damping;
    let c2 = d * (r - (a - b.pee_rel) * (1.0 - r));
    let c1 = -(c2 * dot_l_mtc + d0 + b.see_minus_pee + m.f_max * a);
    let c0 = d0 * dot_l_mtc + lb * b.isometric_excess;
    let c2_scale = d * (r + (a.abs() + b.pee_rel) * (1.0 - r));
    // Eq. 19.
    let disc = c1 * c1 - 4.0 * c2 * c0;
    let clamped = disc.lt(F::splat(0.0));
    let s = sign * disc.max(F::splat(0.0)).sqrt();
    let stable = (-c1 * s).lt(F::splat(0.0));
    let value = stable.select(2.0 * c0, -c1 + s) / stable.select(-c1 - s, 2.0 * c2);
    let value = clamped.select(F::splat(0.0), value);
    Root {
        value,
        clamped,
        c2_small: c2.abs().le(C2_RELATIVE_FLOOR * c2_scale),
        error: !disc.is_finite() | !(clamped | value.is_finite()),
    }
}

/// Evaluate `L` states; `None` when a lane is invalid or would be an error.
///
/// `flags` says whether the flag bits are wanted (they cost a few mask operations).
#[cfg_attr(not(debug_assertions), inline(always))]
pub(crate) fn evaluate<const L: usize>(
    m: &LaneMuscle<L>,
    variant: ModelVariant,
    x: &LaneInput<L>,
    flags: bool,
) -> Option<LaneOutput<L>> {
    if !valid(m, x).all() {
        return None;
    }
    let zero = F::splat(0.0);
    let b = balance::<L>(m, x);
    let conc = concentric(m, x, b.f_isom);
    let rc = root(m, conc, &b, x.dot_l_mtc, -1.0);
    let mut error = rc.error;
    let mut hill = conc;
    let mut dot_l_ce = rc.value;
    let mut bits = [0; L];
    if flags {
        bits = or(
            rc.clamped.bits(Flags::CONCENTRIC_DISCRIMINANT_CLAMPED.bits()),
            rc.c2_small.bits(Flags::C2_NEAR_ZERO.bits()),
        );
    }
    // The eccentric pass, Eq. 8–11, where l̇_CE > 0 in the 2014 model.
    let ecc = dot_l_ce.gt(zero) & Mask::splat(variant == ModelVariant::Haeufle2014);
    if ecc.any() {
        let he = eccentric(m, conc, b.f_isom, x.q);
        let re = root(m, he, &b, x.dot_l_mtc, 1.0);
        error = error | (ecc & re.error);
        hill = Hill {
            a_rel: ecc.select(he.a_rel, conc.a_rel),
            b_rel: ecc.select(he.b_rel, conc.b_rel),
        };
        dot_l_ce = ecc.select(re.value, dot_l_ce);
        if flags {
            let negative = ecc & re.value.lt(zero);
            bits = or(bits, (ecc & re.clamped).bits(Flags::ECCENTRIC_DISCRIMINANT_CLAMPED.bits()));
            bits = or(bits, (ecc & re.c2_small).bits(Flags::C2_NEAR_ZERO.bits()));
            bits = or(bits, negative.bits(Flags::ECCENTRIC_ROOT_NEGATIVE.bits()));
        }
    }
    // Eq. 3 / 8: F_CE on the selected hyperbola; Eq. 13: F_SDE; F_MTC = F_SEE + F_SDE.
    let lb = m.l_ce_opt * hill.b_rel;
    let f_ce = m.f_max * ((x.q * b.f_isom + hill.a_rel) * lb / (lb - dot_l_ce) - hill.a_rel);
    let f_sde = m.d_se_max
        * ((1.0 - m.r_se) * (f_ce + b.f_pee) * m.inv_f_max + m.r_se)
        * (x.dot_l_mtc - dot_l_ce);
    let f_mtc = b.f_see + f_sde;
    let finite = f_mtc.is_finite() & f_ce.is_finite() & b.f_pee.is_finite();
    if error.any() || !finite.all() {
        return None;
    }
    if flags {
        // Physical corner cases, as the scalar path flags them (contraction/evaluation.rs).
        let negative = f_ce.lt(zero) | f_mtc.lt(zero);
        let slack = (x.l_mtc - x.l_ce).abs().le(m.l_see0);
        bits = or(bits, negative.bits(Flags::NEGATIVE_FORCE.bits()));
        bits = or(bits, slack.bits(Flags::SEE_SLACK.bits()));
    }
    Some(LaneOutput {
        dot_l_ce,
        f_mtc,
        f_see: b.f_see,
        f_pee: b.f_pee,
        f_isom: b.f_isom,
        f_ce,
        f_sde,
        eccentric: ecc,
        flags: bits,
    })
}

#[cfg_attr(not(debug_assertions), inline(always))]
fn or<const L: usize>(a: [u8; L], b: [u8; L]) -> [u8; L] {
    each_lane!(L, 0, |i| a[i] | b[i])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contraction::{Branch, MtcInput};
    use crate::params::MuscleParams;

    /// The kernel itself (not the scalar fallback of the chunk loop) accepts valid states
    /// and agrees with the scalar path, on both branches and limbs.
    #[test]
    fn kernel_evaluates_valid_chunks_without_falling_back() {
        let m = MuscleParams::flexor_2014().validate().unwrap();
        let lm = LaneMuscle::<4>::gather(|_| &m);
        let l_ce = [0.07, 0.085, 0.1, 0.11];
        let x = LaneInput {
            l_ce: F(l_ce),
            l_mtc: F(l_ce.map(|l| l + 0.175)),
            dot_l_mtc: F([-0.5, 0.4, -0.1, 0.8]),
            q: F([0.3, 0.9, 0.05, 1.0]),
        };
        for variant in ModelVariant::ALL {
            let fused = evaluate::<4>(&lm, variant, &x, true).expect("valid chunk");
            let plain = fused;
            for (i, o) in [fused, plain].iter().flat_map(|o| (0..4).map(move |i| (i, o))) {
                let input = MtcInput {
                    l_ce: l_ce[i],
                    l_mtc: x.l_mtc.0[i],
                    dot_l_mtc: x.dot_l_mtc.0[i],
                    q: x.q.0[i],
                };
                let s = m.evaluate(variant, &input).unwrap();
                let close = |a: f64, b: f64| (a - b).abs() <= 1e-13 * b.abs().max(1e-1);
                assert!(close(o.f_mtc.0[i], s.f_mtc) && close(o.dot_l_ce.0[i], s.dot_l_ce), "{i}");
                assert!(close(o.f_isom.0[i], s.f_isom) && close(o.f_ce.0[i], s.f_ce), "{i}");
                assert_eq!(o.eccentric.get(i), s.branch == Branch::Eccentric);
                assert_eq!(o.flags[i], s.flags.bits());
            }
        }
        // An invalid lane makes the kernel decline the chunk.
        let bad = LaneInput { q: F([0.3, 2.0, 0.05, 1.0]), ..x };
        assert!(evaluate::<4>(&lm, ModelVariant::Haeufle2014, &bad, false).is_none());
    }
}
