//! Metabolic energy expenditure: heat rates, work rate and totals
//! (docs/reference/energy.md#metabolic-energy-expenditure).
//!
//! The heat model of Umberger, Gerritsen & Martin (2003) as the authors wired it in
//! their Simulink library for Haeufle et al. (2020) (`haeufle2020`, the default), and
//! the same heat terms with the units of Umberger's paper (`umberger2003`). Per kg of
//! muscle, with `V = l̇_CE / l_CE,opt` (1/s, < 0 shortening), `A = u` if `u > a_ref`
//! else `(u + a)/2`, `A_AM = A^0.6`, `A_S = A²`:
//!
//! ```text
//! l_CE <  l_CE,opt, V <  0:  ḣ = h_AM A_AM S + (−α_ST V (1 − f_FT) − α_FT V f_FT) A_S S
//! l_CE <  l_CE,opt, V ≥ 0:  ḣ = h_AM A_AM S + α_L V A S
//! l_CE ≥ l_CE,opt, V <  0:  ḣ = ḣ_AM + (−α_ST V (1 − f_FT) − α_FT V f_FT) F_isom A_S S
//! l_CE ≥ l_CE,opt, V ≥ 0:  ḣ = ḣ_AM + α_L V F_isom A (· S in umberger2003 only)
//!   with ḣ_AM = (0.4 h_AM + 0.6 h_AM F_isom) A_AM S
//! ẇ = −F_CE l̇_CE / m       (W/kg),   m = ρ · volume · cos(pennation)
//! H = ∫ḣ, W = ∫ẇ,  E = H + |W| (haeufle2020) or H + W (umberger2003), efficiency |W|/(H + |W|)
//! ```
//!
//! The first two terms of each case are the activation–maintenance heat, the rest the
//! shortening–lengthening heat. Where `haeufle2020` departs from Umberger's paper (fast-twitch
//! fraction used as a fraction in `h_AM`, `f_FT = FT/100`, the whole muscle's `V_max` in `α_ST`,
//! `a_ref = a(0)`, `|W|`) is kept as the authors ran it; `umberger2003` takes Umberger's `h_AM`,
//! `f_FT = FT`, `α_ST = 100/v_max,ST`, `a_ref = a(t)` and signed `W`. Neither variant has
//! Umberger's 1 W/kg floor on the activation–maintenance heat or the cap on the slow-twitch
//! shortening heat (docs/reference/energy.md#how-haeufle2020-differs-from-umberger-2003 keeps "the
//! same heat terms" in both variants).

use crate::error::{Allowed, HillError};
use crate::numeric::math;

/// Which variant of the heat model to use
/// (docs/reference/energy.md#how-haeufle2020-differs-from-umberger-2003).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum EnergyModel {
    /// The authors' Simulink model of Haeufle et al. (2020), unit conventions included.
    #[default]
    Haeufle2020,
    /// The same heat terms with the units of Umberger et al. (2003).
    Umberger2003,
}

impl EnergyModel {
    /// Both variants, default first.
    pub const ALL: [EnergyModel; 2] = [EnergyModel::Haeufle2020, EnergyModel::Umberger2003];

    /// Return the name used by files and front ends (`haeufle2020`, `umberger2003`).
    pub const fn name(self) -> &'static str {
        match self {
            EnergyModel::Haeufle2020 => "haeufle2020",
            EnergyModel::Umberger2003 => "umberger2003",
        }
    }

    /// Parse a name as returned by [`Self::name`].
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// Return the muscle mass `m = ρ · PCSA · l_CE,opt = ρ · volume · cos(pennation)` (kg).
///
/// `rho` in kg/m³, `volume` in m³, `pennation` in rad.
pub fn muscle_mass(rho: f64, volume: f64, pennation: f64) -> f64 {
    rho * volume * math::cos(pennation)
}

/// Parameters of the heat model of one muscle (docs/reference/energy.md#heat-rate-and-work-rate).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyParams {
    /// Which variant (decides `a_ref`, the `S` of the lengthening term for `l_CE ≥ l_CE,opt`, and `E`).
    pub model: EnergyModel,
    /// `h_AM` (W/kg): activation–maintenance heat rate at full activation.
    pub h_am: f64,
    /// `S` (1): scaling of the heat rates (1.0 anaerobic, 1.5 aerobic in Umberger 2003).
    pub s: f64,
    /// `α_ST` (W/kg per `l_CE,opt`/s): slow-twitch shortening heat coefficient.
    pub alpha_st: f64,
    /// `α_FT` (W/kg per `l_CE,opt`/s): fast-twitch shortening heat coefficient.
    pub alpha_ft: f64,
    /// `α_L` (W/kg per `l_CE,opt`/s): lengthening heat coefficient.
    pub alpha_l: f64,
    /// `f_FT` (1): fast-twitch weight of the shortening heat.
    pub f_ft: f64,
    /// Muscle mass `m` (kg), dividing the CE's mechanical power into the work rate.
    pub mass: f64,
}

impl EnergyParams {
    /// Code names of the fields (TOML `[energy]` keys, Python keywords), in declaration order
    /// after `model`.
    pub const NAMES: [&'static str; 7] =
        ["h_AM", "S", "alpha_ST", "alpha_FT", "alpha_L", "f_FT", "mass"];

    /// Return the `haeufle2020` parameters for fast-twitch fraction `ft` ∈ [0, 1] and mass `mass` (kg).
    ///
    /// ```text
    /// h_AM = 1.28 FT + 25,  f_FT = FT/100,  S = 1,  α_ST = 100/12,  α_FT = 153/12,  α_L = 4 α_ST
    /// ```
    pub fn haeufle2020(ft: f64, mass: f64) -> Self {
        let alpha_st = 100.0 / 12.0;
        EnergyParams {
            model: EnergyModel::Haeufle2020,
            h_am: 1.28 * ft + 25.0,
            s: 1.0,
            alpha_st,
            alpha_ft: 153.0 / 12.0,
            alpha_l: 4.0 * alpha_st,
            f_ft: ft / 100.0,
            mass,
        }
    }

    /// Return the `umberger2003` parameters for fast-twitch fraction `ft` ∈ [0, 1], the
    /// slow-twitch maximal velocity `v_max_st` (`l_CE,opt`/s; Umberger ≈ 4.8), scaling `s`
    /// (1.0 anaerobic, 1.5 aerobic) and mass `mass` (kg).
    ///
    /// ```text
    /// h_AM = 1.28 (100 FT) + 25,  f_FT = FT,  α_ST = 4·25 / v_max,ST,  α_FT = 153/12,  α_L = 4 α_ST
    /// ```
    pub fn umberger2003(ft: f64, v_max_st: f64, s: f64, mass: f64) -> Self {
        let alpha_st = 4.0 * 25.0 / v_max_st;
        EnergyParams {
            model: EnergyModel::Umberger2003,
            h_am: 1.28 * (100.0 * ft) + 25.0,
            s,
            alpha_st,
            alpha_ft: 153.0 / 12.0,
            alpha_l: 4.0 * alpha_st,
            f_ft: ft,
            mass,
        }
    }

    /// Return a mutable reference to the field with code name `name` (see [`Self::NAMES`]).
    pub fn get_mut(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "h_AM" => &mut self.h_am,
            "S" => &mut self.s,
            "alpha_ST" => &mut self.alpha_st,
            "alpha_FT" => &mut self.alpha_ft,
            "alpha_L" => &mut self.alpha_l,
            "f_FT" => &mut self.f_ft,
            "mass" => &mut self.mass,
            _ => return None,
        })
    }

    /// Return the value of the field with code name `name`, if there is one.
    pub fn get(&self, name: &str) -> Option<f64> {
        let mut copy = *self;
        copy.get_mut(name).map(|v| *v)
    }

    /// Check every parameter.
    ///
    /// # Errors
    /// [`HillError::InvalidParameter`] naming the first bad one: `h_AM`, `S`, `mass` must be
    /// `> 0`, the `α` coefficients `≥ 0`, `f_FT` in `[0, 1]`.
    pub fn validate(&self) -> Result<(), HillError> {
        use Allowed::{Above, AtLeast, Closed};
        let check = HillError::check_parameter;
        check("h_AM", self.h_am, Above(0.0))?;
        check("S", self.s, Above(0.0))?;
        check("alpha_ST", self.alpha_st, AtLeast(0.0))?;
        check("alpha_FT", self.alpha_ft, AtLeast(0.0))?;
        check("alpha_L", self.alpha_l, AtLeast(0.0))?;
        check("f_FT", self.f_ft, Closed(0.0, 1.0))?;
        check("mass", self.mass, Above(0.0))?;
        Ok(())
    }

    /// Return the reference activation of the `A` switch: `a(0)` in `haeufle2020`, `a(t)` in
    /// `umberger2003`.
    pub fn a_ref(&self, a: f64, a0: f64) -> f64 {
        match self.model {
            EnergyModel::Haeufle2020 => a0,
            EnergyModel::Umberger2003 => a,
        }
    }

    /// Return the heat rates (W/kg) at state `x`.
    pub fn heat_rates(&self, x: &MetabolicState) -> HeatRates {
        let a_ref = self.a_ref(x.a, x.a0);
        let big_a = if x.u > a_ref { x.u } else { 0.5 * (x.u + x.a) };
        let a_am = math::powf(big_a, 0.6);
        let a_s = big_a * big_a;
        let s = self.s;
        let v = x.v;
        let shortening = -self.alpha_st * v * (1.0 - self.f_ft) - self.alpha_ft * v * self.f_ft;
        let (am, sl) = if x.l_ce_rel < 1.0 {
            let am = self.h_am * a_am * s;
            let sl = if v < 0.0 { shortening * a_s * s } else { self.alpha_l * v * big_a * s };
            (am, sl)
        } else {
            let f = x.f_isom;
            let am = (0.4 * self.h_am + 0.6 * self.h_am * f) * a_am * s;
            let sl = if v < 0.0 {
                shortening * f * a_s * s
            } else {
                let s_l = match self.model {
                    EnergyModel::Haeufle2020 => 1.0,
                    EnergyModel::Umberger2003 => s,
                };
                self.alpha_l * v * f * big_a * s_l
            };
            (am, sl)
        };
        HeatRates { activation_maintenance: am, shortening_lengthening: sl }
    }

    /// Return the work rate `ẇ = −F_CE l̇_CE / m` (W/kg) for CE force `f_ce` (N) and velocity
    /// `dot_l_ce` (m/s).
    pub fn work_rate(&self, f_ce: f64, dot_l_ce: f64) -> f64 {
        -f_ce * dot_l_ce / self.mass
    }
}

/// How to build [`EnergyParams`] for a muscle: the variant, its fibre composition and the constants
/// that give the mass (docs/reference/energy.md#metabolic-quantities, #energy-parameters).
///
/// The mass is `m = ρ · PCSA · l_CE,opt` with `PCSA = F_max / tension`, the relation the
/// authors' parameter files use in reverse (`F_max = tension · PCSA`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergySpec {
    /// The variant.
    pub model: EnergyModel,
    /// Fast-twitch fibre fraction `FT` (1), in `[0, 1]`.
    pub ft: f64,
    /// Muscle density `ρ` (kg/m³).
    pub rho: f64,
    /// Muscle tension `F_max / PCSA` (N/m²).
    pub tension: f64,
    /// Slow-twitch maximal velocity (`l_CE,opt`/s), used by `umberger2003` only.
    pub v_max_st: f64,
}

impl Default for EnergySpec {
    /// `haeufle2020` with the GM's values: FT = 0.45, ρ = 1059.7 kg/m³, 0.25 MN/m², `v_max,ST` = 4.8.
    fn default() -> Self {
        EnergySpec {
            model: EnergyModel::Haeufle2020,
            ft: 0.45,
            rho: 1059.7,
            tension: 0.25e6,
            v_max_st: 12.0 / 2.5,
        }
    }
}

impl EnergySpec {
    /// Code names of the numeric fields (TOML `[energy]` keys, Python keywords).
    pub const NAMES: [&'static str; 4] = ["FT", "rho", "tension", "v_max_ST"];

    /// Return a mutable reference to the numeric field `name` (see [`Self::NAMES`]).
    pub fn get_mut(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "FT" => &mut self.ft,
            "rho" => &mut self.rho,
            "tension" => &mut self.tension,
            "v_max_ST" => &mut self.v_max_st,
            _ => return None,
        })
    }

    /// Return the heat-model parameters for a muscle of maximum force `f_max` (N) and
    /// optimal length `l_ce_opt` (m); `S` = 1 in both variants (set the field for 1.5).
    ///
    /// # Errors
    /// [`HillError::InvalidParameter`] naming `FT`, `rho`, `tension` or `v_max_ST`.
    pub fn params(&self, f_max: f64, l_ce_opt: f64) -> Result<EnergyParams, HillError> {
        let check = HillError::check_parameter;
        check("FT", self.ft, Allowed::Closed(0.0, 1.0))?;
        check("rho", self.rho, Allowed::Above(0.0))?;
        check("tension", self.tension, Allowed::Above(0.0))?;
        check("v_max_ST", self.v_max_st, Allowed::Above(0.0))?;
        let mass = self.rho * f_max / self.tension * l_ce_opt;
        Ok(match self.model {
            EnergyModel::Haeufle2020 => EnergyParams::haeufle2020(self.ft, mass),
            EnergyModel::Umberger2003 => {
                EnergyParams::umberger2003(self.ft, self.v_max_st, 1.0, mass)
            }
        })
    }
}

/// The state the heat rates depend on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetabolicState {
    /// Stimulation `u` (1), saturated to `[0.001, 1]` by the caller.
    pub u: f64,
    /// Activation `a` (1), the MTC's `q`.
    pub a: f64,
    /// Initial activation `a(0)` (1), the `haeufle2020` reference of the `A` switch.
    pub a0: f64,
    /// `l_CE / l_CE,opt` (1).
    pub l_ce_rel: f64,
    /// `V = l̇_CE / l_CE,opt` (1/s, negative while shortening).
    pub v: f64,
    /// `F_isom` (1), Eq. 2, not multiplied by activation.
    pub f_isom: f64,
}

/// Heat rates split by origin (W/kg).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HeatRates {
    /// Activation–maintenance heat rate (W/kg).
    pub activation_maintenance: f64,
    /// Shortening–lengthening heat rate (W/kg).
    pub shortening_lengthening: f64,
}

impl HeatRates {
    /// Return the total heat rate `ḣ` (W/kg).
    pub fn total(&self) -> f64 {
        self.activation_maintenance + self.shortening_lengthening
    }
}

/// Metabolic totals since the start of a simulation (J/kg).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EnergyTotals {
    /// Activation–maintenance heat `H_AM` (J/kg).
    pub heat_am: f64,
    /// Shortening–lengthening heat `H_SL` (J/kg).
    pub heat_sl: f64,
    /// Work `W = ∫ẇ` (J/kg, signed).
    pub work: f64,
}

impl EnergyTotals {
    /// Return the heat `H = H_AM + H_SL` (J/kg).
    pub fn heat(&self) -> f64 {
        self.heat_am + self.heat_sl
    }

    /// Return the energy `E` (J/kg): `H + |W|` for `haeufle2020`, `H + W` for `umberger2003`.
    pub fn energy(&self, model: EnergyModel) -> f64 {
        match model {
            EnergyModel::Haeufle2020 => self.heat() + math::abs(self.work),
            EnergyModel::Umberger2003 => self.heat() + self.work,
        }
    }

    /// Return the efficiency `|W| / (H + |W|)` (1); 0 when nothing was spent.
    pub fn efficiency(&self) -> f64 {
        let w = math::abs(self.work);
        let total = self.heat() + w;
        if total > 0.0 { w / total } else { 0.0 }
    }
}
