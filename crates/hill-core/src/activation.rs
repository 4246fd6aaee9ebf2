//! Activation dynamics: stimulation `u` → activity `q`
//! (docs/reference/model.md#activation-dynamics): none (`q = u`), first order (`q̇ = (u − q)/τ`) or
//! Hatze's (1977) `γ̇ = m (u − γ)` with a length-dependent `q(γ, l_CE)`; the activity enters Eq.
//! 3–11 and 13.

use crate::error::{Allowed, HillError};
use crate::numeric::math;

/// Which activation dynamics turns the stimulation into the activity `q`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ActivationModel {
    /// No dynamics: the given value is the activity `q` itself.
    #[default]
    None,
    /// First order: `q̇ = (u − q)/τ`.
    FirstOrder,
    /// Hatze (1977): `γ̇ = m (u − γ)` and a length-dependent `q(γ, l_CE)`.
    Hatze,
    /// Umberger et al. (2003) after He et al. (1991): `ȧ = (u − a)(c₁ u + c₂)`, `q = a`.
    Umberger,
    /// MuJoCo's muscle activation (after Millard et al. 2013): first order with separate,
    /// activation-dependent time constants for activation and deactivation, `q = a`.
    Millard,
}

impl ActivationModel {
    /// Every model, in declaration order.
    pub const ALL: [ActivationModel; 5] = [
        ActivationModel::None,
        ActivationModel::FirstOrder,
        ActivationModel::Hatze,
        ActivationModel::Umberger,
        ActivationModel::Millard,
    ];

    /// Return the name used by files and front ends (`none`, `first-order`, `hatze`,
    /// `umberger`, `millard`).
    pub const fn name(self) -> &'static str {
        match self {
            ActivationModel::None => "none",
            ActivationModel::FirstOrder => "first-order",
            ActivationModel::Hatze => "hatze",
            ActivationModel::Umberger => "umberger",
            ActivationModel::Millard => "millard",
        }
    }

    /// Parse a name as returned by [`Self::name`].
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }
}

/// First-order activation `q̇ = (u − q)/τ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstOrder {
    /// Time constant `τ` (s).
    pub tau: f64,
}

impl FirstOrder {
    /// Check `τ > 0`.
    ///
    /// # Errors
    /// [`HillError::InvalidParameter`] naming `tau_act`.
    pub fn validate(&self) -> Result<(), HillError> {
        HillError::check_parameter("tau_act", self.tau, Allowed::Above(0.0)).map(|_| ())
    }

    /// Return `q̇` (1/s) for stimulation `u` and activity state `q`.
    pub fn rate(&self, u: f64, q: f64) -> f64 {
        (u - q) / self.tau
    }

    /// Return the activity seen by the muscle: the state clamped to `[q_0, 1]`.
    pub fn activity(&self, q: f64, q_0: f64) -> f64 {
        q.clamp(q_0, 1.0)
    }

    /// Return `d(activity)/dq` (1): 1 inside `[q_0, 1]` (the closed interval, one-sided at
    /// its ends like the clamp's value there), 0 outside.
    pub fn activity_slope(&self, q: f64, q_0: f64) -> f64 {
        if (q_0..=1.0).contains(&q) { 1.0 } else { 0.0 }
    }

    /// Return `∂q̇/∂q = −1/τ` and `∂q̇/∂u = 1/τ` (1/s).
    pub fn rate_slopes(&self) -> (f64, f64) {
        (-1.0 / self.tau, 1.0 / self.tau)
    }
}

/// Hatze (1977) activation as used by Kistemaker et al. (2006).
///
/// ```text
/// γ̇ = m (u − γ)
/// ρ = c η (k − 1)/(k − l_CE/l_CE,opt) · l_CE/l_CE,opt
/// q = (q_0 + (ρ γ)^ν)/(1 + (ρ γ)^ν)
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hatze {
    /// `m` (1/s): rate constant of the free-calcium dynamics.
    pub m: f64,
    /// `c` (mol/l).
    pub c: f64,
    /// `η` (l/mol).
    pub eta: f64,
    /// `k` (1): length-dependence constant, `> 1`.
    pub k: f64,
    /// `q_0` (1): activity at zero calcium.
    pub q0: f64,
    /// `ν` (1): exponent.
    pub nu: f64,
}

impl Hatze {
    /// The constants of docs/reference/arm-scenario.md#arm-field-names.
    pub const KISTEMAKER_2006: Hatze =
        Hatze { m: 11.25, c: 1.373e-4, eta: 5.27e4, k: 2.9, q0: 0.005, nu: 3.0 };

    /// Check the constants.
    ///
    /// # Errors
    /// [`HillError::InvalidParameter`] naming the first bad constant (`hatze_m`, …).
    pub fn validate(&self) -> Result<(), HillError> {
        use Allowed::{Above, Closed};
        let check = HillError::check_parameter;
        check("hatze_m", self.m, Above(0.0))?;
        check("hatze_c", self.c, Above(0.0))?;
        check("hatze_eta", self.eta, Above(0.0))?;
        check("hatze_k", self.k, Above(1.0))?;
        check("hatze_q0", self.q0, Closed(f64::MIN_POSITIVE, 1.0))?;
        check("hatze_nu", self.nu, Above(0.0))?;
        Ok(())
    }

    /// Return `γ̇` (1/s) for stimulation `u` and normalised calcium `γ`.
    pub fn rate(&self, u: f64, gamma: f64) -> f64 {
        self.m * (u - gamma)
    }

    /// Return the activity `q` for calcium `γ` at relative CE length `l_rel = l_CE/l_CE,opt`.
    ///
    /// # Errors
    /// [`HillError::InvalidInput`] when `l_rel` is not in `(0, k)` (ρ would be ≤ 0 or infinite).
    pub fn activity(&self, gamma: f64, l_rel: f64) -> Result<f64, HillError> {
        HillError::check_input("l_CE/l_CEopt", l_rel, Allowed::Above(0.0))?;
        HillError::check_input("l_CE/l_CEopt", l_rel, Allowed::Below(self.k))?;
        let rho = self.c * self.eta * (self.k - 1.0) / (self.k - l_rel) * l_rel;
        let x = math::powf(math::abs(rho * gamma), self.nu);
        Ok((self.q0 + x) / (1.0 + x))
    }

    /// Return `(∂q/∂γ, ∂q/∂l_rel)` (1) of [`Hatze::activity`].
    ///
    /// ```text
    /// ∂q/∂x = (1 − q_0)/(1 + x)²,  x = |ργ|^ν,  ∂x/∂(ργ) = ν |ργ|^(ν−1) sgn(ργ)
    /// ∂ρ/∂l_rel = c η (k − 1) k/(k − l_rel)²
    /// ```
    ///
    /// # Errors
    /// As [`Hatze::activity`].
    pub fn activity_slopes(&self, gamma: f64, l_rel: f64) -> Result<(f64, f64), HillError> {
        HillError::check_input("l_CE/l_CEopt", l_rel, Allowed::Above(0.0))?;
        HillError::check_input("l_CE/l_CEopt", l_rel, Allowed::Below(self.k))?;
        let cek = self.c * self.eta * (self.k - 1.0);
        let rho = cek / (self.k - l_rel) * l_rel;
        let d_rho = cek * self.k / ((self.k - l_rel) * (self.k - l_rel));
        let w = rho * gamma;
        let x = math::powf(math::abs(w), self.nu);
        // ν|w|^(ν−1) in closed form at w = 0: 0 for ν > 1 (no 0·∞).
        let dx_dw =
            self.nu * math::powf(math::abs(w), self.nu - 1.0) * if w < 0.0 { -1.0 } else { 1.0 };
        let dq_dw = (1.0 - self.q0) / ((1.0 + x) * (1.0 + x)) * dx_dw;
        Ok((dq_dw * rho, dq_dw * gamma * d_rho))
    }

    /// Return `∂γ̇/∂γ = −m` and `∂γ̇/∂u = m` (1/s).
    pub fn rate_slopes(&self) -> (f64, f64) {
        (-self.m, self.m)
    }
}

/// First-order activation of Umberger et al. (2003) after He et al. (1991)
/// (docs/reference/energy.md#umberger-activation):
///
/// ```text
/// ȧ = (u − a)(c₁ u + c₂)
/// ```
/// faster rising than falling; `a` drives the MTC as `q` directly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Umberger {
    /// `c₁` (1/s): stimulation-dependent part of the rate constant.
    pub c1: f64,
    /// `c₂` (1/s): rate constant at zero stimulation (deactivation).
    pub c2: f64,
}

impl Umberger {
    /// Return the constants for fast-twitch fraction `ft` ∈ [0, 1]:
    /// `c₂ = 1/(0.090 − 0.056 FT)`, `c₁ = 1/(0.080 − 0.047 FT) − c₂` (1/s).
    pub fn from_fast_twitch(ft: f64) -> Self {
        let c2 = 1.0 / (0.090 - 0.056 * ft);
        Umberger { c1: 1.0 / (0.080 - 0.047 * ft) - c2, c2 }
    }

    /// Check `c₂ > 0` and `c₁ + c₂ > 0` (the rate constant is positive for every `u` ∈ [0, 1]).
    ///
    /// # Errors
    /// [`HillError::InvalidParameter`] naming `umberger_c2` or `umberger_c1`.
    pub fn validate(&self) -> Result<(), HillError> {
        HillError::check_parameter("umberger_c2", self.c2, Allowed::Above(0.0))?;
        HillError::check_parameter("umberger_c1", self.c1, Allowed::Above(-self.c2))?;
        Ok(())
    }

    /// Return `ȧ` (1/s) for stimulation `u` and activation `a`.
    pub fn rate(&self, u: f64, a: f64) -> f64 {
        (u - a) * (self.c1 * u + self.c2)
    }

    /// Return `∂ȧ/∂a = −(c₁ u + c₂)` and `∂ȧ/∂u = c₁ u + c₂ + c₁ (u − a)` (1/s).
    pub fn rate_slopes(&self, u: f64, a: f64) -> (f64, f64) {
        let k = self.c1 * u + self.c2;
        (-k, k + self.c1 * (u - a))
    }
}

/// MuJoCo's muscle activation dynamics, after Millard et al. (2013):
///
/// ```text
/// ȧ = (ũ − a)/τ,    ũ = clamp(u, 0, 1),  â = clamp(a, 0, 1)
/// τ = τ_act (0.5 + 1.5 â)        where ũ > a   (activation)
///   = τ_deact / (0.5 + 1.5 â)    otherwise     (deactivation)
/// ```
///
/// With a smoothing width `w > 0` the two blend, `τ = τ_d + (τ_a − τ_d) S((ũ − a)/w + ½)`
/// with the quintic smoothstep `S(x) = x³(10 − 15x + 6x²)` on `[0, 1]` (MuJoCo's
/// `tausmooth`). MuJoCo's defaults (`timeconst="0.01 0.04"`) are [`Millard::MUJOCO`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Millard {
    /// `τ_act` (s): activation time constant at `a = 0` (`timeconst[0]`).
    pub tau_act: f64,
    /// `τ_deact` (s): deactivation time constant at `a = 0` (`timeconst[1]`).
    pub tau_deact: f64,
    /// `w` (1): width of the blend between the two (0: a hard switch).
    pub smoothing: f64,
}

impl Millard {
    /// MuJoCo's default muscle time constants: `τ_act = 0.01 s`, `τ_deact = 0.04 s`, no smoothing.
    pub const MUJOCO: Millard = Millard { tau_act: 0.01, tau_deact: 0.04, smoothing: 0.0 };

    /// Check `τ_act > 0`, `τ_deact > 0`, `w ≥ 0`.
    ///
    /// # Errors
    /// [`HillError::InvalidParameter`] naming `tau_act`, `tau_deact` or `tau_smooth`.
    pub fn validate(&self) -> Result<(), HillError> {
        HillError::check_parameter("tau_act", self.tau_act, Allowed::Above(0.0))?;
        HillError::check_parameter("tau_deact", self.tau_deact, Allowed::Above(0.0))?;
        HillError::check_parameter("tau_smooth", self.smoothing, Allowed::AtLeast(0.0))?;
        Ok(())
    }

    /// Return the time constant `τ` (s) for stimulation `u` and activation `a`.
    pub fn time_constant(&self, u: f64, a: f64) -> f64 {
        self.time_constant_slopes(u, a).0
    }

    /// Return `(τ, ∂τ/∂u, ∂τ/∂a)` (s, s, s) for stimulation `u` and activation `a`.
    fn time_constant_slopes(&self, u: f64, a: f64) -> (f64, f64, f64) {
        let (u_c, du_c) = clamp_slope(u);
        let (a_c, da_c) = clamp_slope(a);
        let scale = 0.5 + 1.5 * a_c;
        let (ta, dta) = (self.tau_act * scale, self.tau_act * 1.5 * da_c);
        let (td, dtd) = (self.tau_deact / scale, -self.tau_deact * 1.5 * da_c / (scale * scale));
        let d = u_c - a;
        if self.smoothing <= 0.0 {
            return if d > 0.0 { (ta, 0.0, dta) } else { (td, 0.0, dtd) };
        }
        let x = d / self.smoothing + 0.5;
        let (s, ds) = if x <= 0.0 {
            (0.0, 0.0)
        } else if x >= 1.0 {
            (1.0, 0.0)
        } else {
            (x * x * x * (10.0 + x * (6.0 * x - 15.0)), 30.0 * x * x * (x - 1.0) * (x - 1.0))
        };
        let tau = td + (ta - td) * s;
        // ∂x/∂u = ũ'/w, ∂x/∂a = −1/w.
        let dtau_dx = (ta - td) * ds;
        let dtau_du = dtau_dx * du_c / self.smoothing;
        let dtau_da = dtd + (dta - dtd) * s - dtau_dx / self.smoothing;
        (tau, dtau_du, dtau_da)
    }

    /// Return `ȧ` (1/s) for stimulation `u` and activation `a`.
    pub fn rate(&self, u: f64, a: f64) -> f64 {
        (u.clamp(0.0, 1.0) - a) / self.time_constant(u, a)
    }

    /// Return `∂ȧ/∂a` and `∂ȧ/∂u` (1/s), one-sided at the hard switch `ũ = a` (the side
    /// the value uses).
    pub fn rate_slopes(&self, u: f64, a: f64) -> (f64, f64) {
        let (tau, dtau_du, dtau_da) = self.time_constant_slopes(u, a);
        let (u_c, du_c) = clamp_slope(u);
        let d = u_c - a;
        let rate = d / tau;
        ((-1.0 - rate * dtau_da) / tau, (du_c - rate * dtau_du) / tau)
    }
}

/// `clamp(x, 0, 1)` and its slope (1 inside, 0 outside).
fn clamp_slope(x: f64) -> (f64, f64) {
    if x < 0.0 {
        (0.0, 0.0)
    } else if x > 1.0 {
        (1.0, 0.0)
    } else {
        (x, 1.0)
    }
}

/// Activation dynamics with its constants: the one place that turns a stimulation `u`
/// and an activation state into the activity `q` a muscle sees, for the arm scenario
/// and for co-simulation ([`crate::cosim`]) alike.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActivationDynamics {
    /// Which dynamics.
    pub model: ActivationModel,
    /// First-order constants (used with [`ActivationModel::FirstOrder`]).
    pub first_order: FirstOrder,
    /// Hatze constants (used with [`ActivationModel::Hatze`]).
    pub hatze: Hatze,
    /// Umberger/He constants (used with [`ActivationModel::Umberger`]).
    pub umberger: Umberger,
    /// MuJoCo's muscle-activation constants (used with [`ActivationModel::Millard`]).
    pub millard: Millard,
}

impl Default for ActivationDynamics {
    /// No dynamics; `τ = 0.01 s`, [`Hatze::KISTEMAKER_2006`], Umberger's constants for
    /// 45 % fast-twitch fibres and [`Millard::MUJOCO`] when switched on.
    fn default() -> Self {
        ActivationDynamics {
            model: ActivationModel::None,
            first_order: FirstOrder { tau: 0.01 },
            hatze: Hatze::KISTEMAKER_2006,
            umberger: Umberger::from_fast_twitch(0.45),
            millard: Millard::MUJOCO,
        }
    }
}

impl ActivationDynamics {
    /// Return the dynamics `model` with the default constants.
    pub fn new(model: ActivationModel) -> Self {
        ActivationDynamics { model, ..Self::default() }
    }

    /// Check the constants of the selected model.
    ///
    /// # Errors
    /// [`HillError::InvalidParameter`] naming `tau_act`, a `hatze_*` or `umberger_*` constant.
    pub fn validate(&self) -> Result<(), HillError> {
        match self.model {
            ActivationModel::None => Ok(()),
            ActivationModel::FirstOrder => self.first_order.validate(),
            ActivationModel::Hatze => self.hatze.validate(),
            ActivationModel::Umberger => self.umberger.validate(),
            ActivationModel::Millard => self.millard.validate(),
        }
    }

    /// Return the resting activation state: `q_0`, or `γ = 0` for Hatze.
    pub fn resting(&self, q_0: f64) -> f64 {
        match self.model {
            ActivationModel::Hatze => 0.0,
            _ => q_0,
        }
    }

    /// Return the activity `q` (1) for stimulation `u`, activation state `act` and CE
    /// length `l_ce` (m) of a muscle with `q_0` and `l_CE,opt` (m): `u` itself without
    /// dynamics, the clamped state for first order and Umberger (`q = a` in `[q_0, 1]`),
    /// Hatze's `q(γ, l_CE/l_CE,opt)`.
    ///
    /// # Errors
    /// Hatze's [`HillError::InvalidInput`] for `l_CE/l_CE,opt` outside `(0, k)`.
    #[inline]
    pub fn activity(
        &self,
        u: f64,
        act: f64,
        l_ce: f64,
        q_0: f64,
        l_ce_opt: f64,
    ) -> Result<f64, HillError> {
        match self.model {
            ActivationModel::None => Ok(u),
            ActivationModel::FirstOrder => Ok(self.first_order.activity(act, q_0)),
            ActivationModel::Hatze => self.hatze.activity(act, l_ce / l_ce_opt),
            // q = a, kept in the model's domain [q_0, 1] as the first-order model does.
            ActivationModel::Umberger | ActivationModel::Millard => Ok(act.clamp(q_0, 1.0)),
        }
    }

    /// Return the activation state's rate (1/s) for stimulation `u` and state `act`
    /// (0 without dynamics).
    #[inline]
    pub fn rate(&self, u: f64, act: f64) -> f64 {
        match self.model {
            ActivationModel::None => 0.0,
            ActivationModel::FirstOrder => self.first_order.rate(u, act),
            ActivationModel::Hatze => self.hatze.rate(u, act),
            ActivationModel::Umberger => self.umberger.rate(u, act),
            ActivationModel::Millard => self.millard.rate(u, act),
        }
    }

    /// Return the relaxation rate `k` (1/s) and target `ũ` of the activation state under
    /// stimulation `u`: every model here has the form `act' = k (ũ − act)` (first order
    /// `k = 1/τ`, Hatze `k = m`, Umberger/He `k = c₁u + c₂`, all with `ũ = u`; MuJoCo's
    /// muscle `k = 1/τ(u, act)` with `ũ = clamp(u, 0, 1)`; 0 without dynamics).
    #[inline]
    pub fn relaxation(&self, u: f64, act: f64) -> (f64, f64) {
        match self.model {
            ActivationModel::None => (0.0, u),
            ActivationModel::FirstOrder => (1.0 / self.first_order.tau, u),
            ActivationModel::Hatze => (self.hatze.m, u),
            ActivationModel::Umberger => (self.umberger.c1 * u + self.umberger.c2, u),
            ActivationModel::Millard => {
                (1.0 / self.millard.time_constant(u, act), u.clamp(0.0, 1.0))
            }
        }
    }

    /// Return the activation state `h` s later under stimulation `u` held constant:
    /// `ũ + (act − ũ) e^{−k h}`, the exact solution of `act' = k (ũ − act)` for the rate
    /// and target of [`Self::relaxation`] at the start (exact for every model whose rate
    /// does not depend on `act`; MuJoCo's muscle rate is held at its start value; the
    /// state itself without dynamics).
    #[inline]
    pub fn relax(&self, u: f64, act: f64, h: f64) -> f64 {
        match self.model {
            ActivationModel::None => act,
            _ => {
                let (k, target) = self.relaxation(u, act);
                target + (act - target) * math::exp(-k * h)
            }
        }
    }

    /// Return `(∂q/∂act, ∂q/∂l_CE)` (1, 1/m) of [`Self::activity`]: zero without dynamics
    /// (`q = u`), the clamp's slope for first order and Umberger/He, Hatze's slopes.
    ///
    /// # Errors
    /// As [`Self::activity`].
    #[inline]
    pub fn activity_slopes(
        &self,
        act: f64,
        l_ce: f64,
        q_0: f64,
        l_ce_opt: f64,
    ) -> Result<(f64, f64), HillError> {
        match self.model {
            ActivationModel::None => Ok((0.0, 0.0)),
            ActivationModel::FirstOrder | ActivationModel::Umberger | ActivationModel::Millard => {
                Ok((self.first_order.activity_slope(act, q_0), 0.0))
            }
            ActivationModel::Hatze => {
                let (d_gamma, d_rel) = self.hatze.activity_slopes(act, l_ce / l_ce_opt)?;
                Ok((d_gamma, d_rel / l_ce_opt))
            }
        }
    }

    /// Return the static-equilibrium CE length (m) at MTC length `l_mtc` (m) for
    /// stimulation `u` and activation state `act`: with Hatze's length-dependent `q`,
    /// the fixed point `q(l_CE) ↔ l_CE(q)` iterated to round-off.
    ///
    /// # Errors
    /// The equilibrium's errors ([`HillError::NoEquilibrium`], …), Hatze's input errors,
    /// [`HillError::ActivationNotConverged`] if Hatze's fixed point does not converge.
    pub fn equilibrium_l_ce(
        &self,
        muscle: &crate::params::Muscle,
        l_mtc: f64,
        u: f64,
        act: f64,
    ) -> Result<f64, HillError> {
        let (q_0, l_opt) = (muscle.params().q_0, muscle.params().l_ce_opt);
        let mut l_ce = muscle.equilibrium_l_ce(l_mtc, self.activity(u, act, l_opt, q_0, l_opt)?)?;
        if self.model == ActivationModel::Hatze {
            let map =
                |l: f64| muscle.equilibrium_l_ce(l_mtc, self.activity(u, act, l, q_0, l_opt)?);
            l_ce = fixed_point(map, l_ce, l_mtc)?;
        }
        Ok(l_ce)
    }
}

/// Iterations of the Hatze initial fixed point (it converges in a few where it converges).
const FIXED_POINT_ITERATIONS: u32 = 50;

/// Iterate `l ↦ map(l)` from `l` until two iterates agree to 4 ulps.
///
/// # Errors
/// The map's errors; [`HillError::ActivationNotConverged`] after
/// [`FIXED_POINT_ITERATIONS`] iterations without convergence.
fn fixed_point(
    mut map: impl FnMut(f64) -> Result<f64, HillError>,
    mut l: f64,
    l_mtc: f64,
) -> Result<f64, HillError> {
    let mut change = f64::INFINITY;
    for _ in 0..FIXED_POINT_ITERATIONS {
        let next = map(l)?;
        change = math::abs(next - l);
        l = next;
        if change <= 4.0 * f64::EPSILON * math::abs(l) {
            return Ok(l);
        }
    }
    Err(HillError::ActivationNotConverged { l_mtc, iterations: FIXED_POINT_ITERATIONS, change })
}

#[cfg(test)]
mod tests {
    extern crate std;
    use std::string::ToString;

    use super::*;

    #[test]
    fn hatze_steady_state_matches_the_scenario_text() {
        // docs/reference/model.md#activation-dynamics: at l_CE = l_CE,opt, u = 0.66 → q ≈ 0.991, u
        // = 0.12 → q ≈ 0.398.
        let h = Hatze::KISTEMAKER_2006;
        // The text quotes three digits (0.3987 is written 0.398), hence a bound of 1e-3.
        assert!((h.activity(0.66, 1.0).unwrap() - 0.991).abs() < 1e-3);
        assert!((h.activity(0.12, 1.0).unwrap() - 0.398).abs() < 1e-3);
        assert_eq!(h.activity(0.0, 1.0).unwrap(), h.q0);
        assert!(h.activity(0.5, 2.9).is_err());
    }

    #[test]
    fn first_order_relaxes_towards_the_stimulation() {
        let f = FirstOrder { tau: 0.01 };
        assert_eq!(f.rate(0.66, 0.66), 0.0);
        assert!((f.rate(1.0, 0.0) - 100.0).abs() < 1e-12);
        assert_eq!(f.activity(-0.1, 0.001), 0.001);
        assert!(FirstOrder { tau: 0.0 }.validate().is_err());
    }

    #[test]
    fn millard_rates_at_the_ends_follow_the_time_constants() {
        let m = Millard::MUJOCO;
        // u = 1, a = 0: τ = τ_act · 0.5; u = 0, a = 1: τ = τ_deact / 2.
        assert!((m.rate(1.0, 0.0) - 1.0 / 0.005).abs() < 1e-9);
        assert!((m.rate(0.0, 1.0) + 1.0 / 0.02).abs() < 1e-9);
        // The stimulation is clamped to [0, 1].
        assert_eq!(m.rate(1.7, 0.3), m.rate(1.0, 0.3));
        assert!(Millard { tau_deact: 0.0, ..m }.validate().is_err());
    }

    #[test]
    fn millard_slopes_match_central_differences_off_the_switch() {
        for smoothing in [0.0, 0.3] {
            let m = Millard { smoothing, ..Millard::MUJOCO };
            for (u, a) in [(0.8, 0.2), (0.1, 0.7), (0.5, 0.45), (0.3, 0.5), (0.9, 0.05)] {
                let (da, du) = m.rate_slopes(u, a);
                let h = 1e-6;
                let fd_a = (m.rate(u, a + h) - m.rate(u, a - h)) / (2.0 * h);
                let fd_u = (m.rate(u + h, a) - m.rate(u - h, a)) / (2.0 * h);
                assert!((da - fd_a).abs() <= 1e-6 * fd_a.abs().max(1.0), "{u} {a}: {da} {fd_a}");
                assert!((du - fd_u).abs() <= 1e-6 * fd_u.abs().max(1.0), "{u} {a}: {du} {fd_u}");
            }
        }
    }

    #[test]
    fn names_round_trip() {
        for m in ActivationModel::ALL {
            assert_eq!(ActivationModel::from_name(m.name()), Some(m));
        }
    }
    #[test]
    fn umberger_constants_of_energy_md() {
        // docs/reference/energy.md#umberger-activation: FT = 0.45 gives c₂ = 1/0.0648 = 15.432 1/s,
        // c₁ = 1/0.05885 − c₂ = 1.5603 1/s.
        let m = Umberger::from_fast_twitch(0.45);
        assert!((m.c2 - 15.432).abs() < 1e-3);
        assert!((m.c1 - 1.5603).abs() < 1e-4);
        // At u = 1, a = 0: rate c₁ + c₂ = 1/0.05885; at u = 0, a = 1: −c₂.
        assert!((m.rate(1.0, 0.0) - 1.0 / 0.05885).abs() < 1e-9);
        assert!((m.rate(0.0, 1.0) + 1.0 / 0.0648).abs() < 1e-9);
        assert!(m.validate().is_ok());
        assert!(Umberger { c1: 0.0, c2: -1.0 }.validate().is_err());
    }

    #[test]
    fn a_converging_fixed_point_is_found() {
        // l ↦ (l + 2/l)/2 (Newton for √2) converges from 1.
        let l = fixed_point(|l| Ok(0.5 * (l + 2.0 / l)), 1.0, 0.3).unwrap();
        assert!((l - core::f64::consts::SQRT_2).abs() <= 4.0 * f64::EPSILON);
    }

    #[test]
    fn a_fixed_point_that_does_not_converge_is_an_error() {
        // l ↦ 0.2 − l oscillates between two values forever.
        let err = fixed_point(|l| Ok(0.2 - l), 0.05, 0.3).unwrap_err();
        let HillError::ActivationNotConverged { l_mtc, iterations, change } = err else {
            panic!("{err:?}")
        };
        assert_eq!((l_mtc, iterations), (0.3, FIXED_POINT_ITERATIONS));
        assert!((change - 0.1).abs() < 1e-12, "{change}");
        assert!(err.to_string().contains("did not converge in 50 iterations"), "{err}");
    }
}
