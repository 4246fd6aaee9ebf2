//! The constants one evaluation of the model reads (docs/reference/model.md, "Muscle
//! parameters" and "Derived constants"), in the coefficient type of that evaluation
//! ([`Consts`]): `f64` for the scalar path (every [`crate::Muscle`] keeps its own), lanes of
//! `f64` for the batch kernel — one muscle broadcast to every lane, or one muscle per lane
//! ([`Consts::gather`]).
//!
//! Expressions of constants alone (`1 − R_SE`, `1 − F_e`, the reciprocals) are computed
//! here once; they are the same doubles the equations would compute inline.

use crate::numeric::lanes::Lanes;
use crate::numeric::math;
use crate::numeric::power::{LanePower, Power};
use crate::numeric::real::Coef;
use crate::params::MuscleParams;

/// One muscle's (or one lane's muscle's) constants in the coefficient type `C`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Consts<C: Coef> {
    /// `F_max` (N), Eq. 3.
    pub(crate) f_max: C,
    /// `1/F_max` (1/N).
    pub(crate) inv_f_max: C,
    /// `l_CE,opt` (m), Eq. 2.
    pub(crate) l_ce_opt: C,
    /// `1/l_CE,opt` (1/m).
    pub(crate) inv_l_ce_opt: C,
    /// `1/ΔW_des` (1), Eq. 2.
    pub(crate) inv_w_des: C,
    /// `1/ΔW_asc` (1), Eq. 2.
    pub(crate) inv_w_asc: C,
    /// `A_rel,0` (1), Eq. 4–6.
    pub(crate) a_rel0: C,
    /// `B_rel,0` (1/s), Eq. 5, 7.
    pub(crate) b_rel0: C,
    /// `S_e` (1), Eq. 9.
    pub(crate) s_e: C,
    /// `F_e` (1), Eq. 10.
    pub(crate) f_e: C,
    /// `1 − F_e` (1), Eq. 11.
    pub(crate) one_minus_f_e: C,
    /// `l_PEE,0 = 𝓛_PEE,0 l_CE,opt` (m), Eq. 12.
    pub(crate) l_pee0: C,
    /// `K_PEE` (N/m^ν_PEE), Eq. 12.
    pub(crate) k_pee: C,
    /// `l_SEE,0` (m), Eq. 14.
    pub(crate) l_see0: C,
    /// `l_SEE,nll = (1 + ΔU_SEE,nll) l_SEE,0` (m), Eq. 14.
    pub(crate) l_see_nll: C,
    /// `K_SEE,nl` (N/m^ν_SEE), Eq. 14.
    pub(crate) k_see_nl: C,
    /// `K_SEE,l` (N/m), Eq. 14.
    pub(crate) k_see_l: C,
    /// `ΔF_SEE,0` (N), Eq. 14.
    pub(crate) delta_f_see0: C,
    /// `d_SE,max = D_SE F_max A_rel,0 / (l_CE,opt B_rel,0)` (N·s/m), Eq. 13 as coded.
    pub(crate) d_se_max: C,
    /// `R_SE` (1), Eq. 13.
    pub(crate) r_se: C,
    /// `1 − R_SE` (1).
    pub(crate) one_minus_r_se: C,
    /// `q_0` (1): lowest admissible activity.
    pub(crate) q_0: C,
    /// `ν_CE,des` (Eq. 2, descending limb).
    pub(crate) nu_ce_des: C::Exponent,
    /// `ν_CE,asc` (Eq. 2, ascending limb).
    pub(crate) nu_ce_asc: C::Exponent,
    /// `ν_PEE` (Eq. 12).
    pub(crate) nu_pee: C::Exponent,
    /// `ν_SEE = ΔU_SEE,nll/ΔU_SEE,l` (Eq. 14).
    pub(crate) nu_see: C::Exponent,
}

impl Consts<f64> {
    /// The constants of a checked parameter set, derived exactly as the authors' code does.
    pub(crate) fn derive(p: &MuscleParams) -> Self {
        let nu_see = p.delta_u_see_nll / p.delta_u_see_l;
        Consts {
            f_max: p.f_max,
            inv_f_max: 1.0 / p.f_max,
            l_ce_opt: p.l_ce_opt,
            inv_l_ce_opt: 1.0 / p.l_ce_opt,
            inv_w_des: 1.0 / p.delta_w_des,
            inv_w_asc: 1.0 / p.delta_w_asc,
            a_rel0: p.a_rel0,
            b_rel0: p.b_rel0,
            s_e: p.s_e,
            f_e: p.f_e,
            one_minus_f_e: 1.0 - p.f_e,
            l_pee0: p.l_pee0_rel * p.l_ce_opt,
            k_pee: p.f_pee * p.f_max
                / math::powf(p.l_ce_opt * (p.delta_w_des + 1.0 - p.l_pee0_rel), p.nu_pee),
            l_see0: p.l_see0,
            l_see_nll: (1.0 + p.delta_u_see_nll) * p.l_see0,
            k_see_nl: p.delta_f_see0 / math::powf(p.delta_u_see_nll * p.l_see0, nu_see),
            k_see_l: p.delta_f_see0 / (p.delta_u_see_l * p.l_see0),
            delta_f_see0: p.delta_f_see0,
            d_se_max: p.d_se * p.f_max * p.a_rel0 / (p.l_ce_opt * p.b_rel0),
            r_se: p.r_se,
            one_minus_r_se: 1.0 - p.r_se,
            q_0: p.q_0,
            nu_ce_des: Power::new(p.nu_ce_des),
            nu_ce_asc: Power::new(p.nu_ce_asc),
            nu_pee: Power::new(p.nu_pee),
            nu_see: Power::new(nu_see),
        }
    }
}

/// The exponents of both 2014 parameter sets: `ν_CE,des = 1.5`, `ν_CE,asc = 3`,
/// `ν_PEE = ν_SEE = 2.5`.
const EXPONENTS_2014: [LanePower; 4] = [
    LanePower::Uniform(Power::ThreeHalves),
    LanePower::Uniform(Power::Three),
    LanePower::Uniform(Power::FiveHalves),
    LanePower::Uniform(Power::FiveHalves),
];

impl<L: Lanes> Consts<L> {
    /// Return whether every lane has the exponents of the 2014 sets.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn has_2014_exponents(&self) -> bool {
        [self.nu_ce_des, self.nu_ce_asc, self.nu_pee, self.nu_see] == EXPONENTS_2014
    }

    /// Set the exponents to the 2014 ones, as constants the compiler sees (they already are
    /// these values when [`Self::has_2014_exponents`]).
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn restate_2014_exponents(&mut self) {
        [self.nu_ce_des, self.nu_ce_asc, self.nu_pee, self.nu_see] = EXPONENTS_2014;
    }

    /// The constants of `L` lanes, lane `i` those of `muscle(i)` (the same muscle for
    /// every lane broadcasts it).
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn gather<'m>(t: L::Token, muscle: impl Fn(usize) -> &'m Consts<f64>) -> Self {
        let f = |g: fn(&Consts<f64>) -> f64| L::from_fn(t, |i| g(muscle(i)));
        let p = |g: fn(&Consts<f64>) -> Power| LanePower::gather(L::LANES, |i| g(muscle(i)));
        Consts {
            f_max: f(|c| c.f_max),
            inv_f_max: f(|c| c.inv_f_max),
            l_ce_opt: f(|c| c.l_ce_opt),
            inv_l_ce_opt: f(|c| c.inv_l_ce_opt),
            inv_w_des: f(|c| c.inv_w_des),
            inv_w_asc: f(|c| c.inv_w_asc),
            a_rel0: f(|c| c.a_rel0),
            b_rel0: f(|c| c.b_rel0),
            s_e: f(|c| c.s_e),
            f_e: f(|c| c.f_e),
            one_minus_f_e: f(|c| c.one_minus_f_e),
            l_pee0: f(|c| c.l_pee0),
            k_pee: f(|c| c.k_pee),
            l_see0: f(|c| c.l_see0),
            l_see_nll: f(|c| c.l_see_nll),
            k_see_nl: f(|c| c.k_see_nl),
            k_see_l: f(|c| c.k_see_l),
            delta_f_see0: f(|c| c.delta_f_see0),
            d_se_max: f(|c| c.d_se_max),
            r_se: f(|c| c.r_se),
            one_minus_r_se: f(|c| c.one_minus_r_se),
            q_0: f(|c| c.q_0),
            nu_ce_des: p(|c| c.nu_ce_des),
            nu_ce_asc: p(|c| c.nu_ce_asc),
            nu_pee: p(|c| c.nu_pee),
            nu_see: p(|c| c.nu_see),
        }
    }
}
