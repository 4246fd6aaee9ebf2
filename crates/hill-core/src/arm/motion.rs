//! The arm's equations of motion (paper section 3, Eq. 20): the elbow angle driven by the
//! torques `r(φ) F_MTC` of a flexor and an extensor, each MTC's `l̇_CE` from the
//! contraction dynamics (Eq. 16–19) and, optionally, activation dynamics (first order,
//! Hatze or Umberger/He). [`ArmScenario::model`] validates a scenario into an [`ArmModel`], whose
//! [`ArmModel::rhs`] is the ODE right-hand side and [`ArmModel::initial_state`] the
//! static equilibrium start.

use crate::activation::{ActivationModel, FirstOrder};
use crate::contraction::{Flags, ModelVariant, MtcInput, MtcOutput};
use crate::error::{Allowed, HillError};
use crate::params::Muscle;

use super::DEG;
use super::params::{ArmParams, ArmScenario, state};

/// One muscle of the arm: validated parameters, path polynomial and stimulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct ArmMuscle {
    pub(super) muscle: Muscle,
    pub(super) lmtc: [f64; 3],
    pub(super) u: f64,
}

impl ArmMuscle {
    /// `l_MTC(φ)` (m) and `dl_MTC/dφ` (m/rad); the lever arm is `r = −dl_MTC/dφ`.
    fn path(&self, phi: f64) -> (f64, f64) {
        let [c0, c1, c2] = self.lmtc;
        (c0 + c1 * phi + c2 * phi * phi, c1 + 2.0 * c2 * phi)
    }
}

/// What one muscle does at one instant of the arm simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuscleSample {
    /// Activity `q` seen by the muscle (1).
    pub q: f64,
    /// MTC length (m).
    pub l_mtc: f64,
    /// Lever arm `r = −dl_MTC/dφ` (m).
    pub lever_arm: f64,
    /// CE length (m).
    pub l_ce: f64,
    /// The MTC evaluation (forces, `l̇_CE`, branch, flags).
    pub mtc: MtcOutput,
}

impl MuscleSample {
    /// Names of the real-valued series of one muscle, in [`MuscleSample::values`] order
    /// (front ends prefix them `flexor_` / `extensor_`).
    pub const SERIES: [&'static str; 11] = [
        "q",
        "l_mtc",
        "lever_arm",
        "l_ce",
        "dot_l_ce",
        "f_mtc",
        "f_see",
        "f_pee",
        "f_isom",
        "f_ce",
        "f_sde",
    ];

    /// Return the real-valued quantities in [`MuscleSample::SERIES`] order.
    pub fn values(&self) -> [f64; 11] {
        let m = &self.mtc;
        [
            self.q,
            self.l_mtc,
            self.lever_arm,
            self.l_ce,
            m.dot_l_ce,
            m.f_mtc,
            m.f_see,
            m.f_pee,
            m.f_isom,
            m.f_ce,
            m.f_sde,
        ]
    }
}

/// The arm's equations of motion for one model variant, ready for an integrator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmModel {
    flexor: ArmMuscle,
    extensor: ArmMuscle,
    pub(super) arm: ArmParams,
    pub(super) variant: ModelVariant,
}

impl ArmScenario {
    /// Validate every parameter and build the equations of motion for `variant`.
    ///
    /// # Errors
    /// [`HillError::InvalidParameter`] naming the first bad muscle or arm parameter.
    pub fn model(&self, variant: ModelVariant) -> Result<ArmModel, HillError> {
        let a = &self.arm;
        let flexor = self.flexor.validate()?;
        let extensor = self.extensor.validate()?;
        let check = HillError::check_parameter;
        check("I", a.inertia, Allowed::Above(0.0))?;
        check("q_flex", a.q_flex, Allowed::Closed(flexor.params().q_0, 1.0))?;
        check("q_ext", a.q_ext, Allowed::Closed(extensor.params().q_0, 1.0))?;
        check("phi0_deg", a.phi0_deg, Allowed::Finite)?;
        check("phi_des_deg", a.phi_des_deg, Allowed::Finite)?;
        check("reach_tol_deg", a.reach_tol_deg, Allowed::AtLeast(0.0))?;
        check("t_end", a.t_end, Allowed::Above(0.0))?;
        for (name, c) in [("flex_lmtc", a.flex_lmtc), ("ext_lmtc", a.ext_lmtc)] {
            for v in c {
                check(name, v, Allowed::Finite)?;
            }
        }
        match a.activation {
            ActivationModel::None => {}
            ActivationModel::FirstOrder => FirstOrder { tau: a.tau_act }.validate()?,
            ActivationModel::Hatze => {
                a.hatze.validate()?;
                // At rest (γ = 0) Hatze's q is hatze_q0: below a muscle's q_0 the very first
                // evaluation would fail, so reject it here.
                let q0 = flexor.params().q_0.max(extensor.params().q_0);
                check("hatze_q0", a.hatze.q0, Allowed::Closed(q0, 1.0))?;
            }
            ActivationModel::Umberger => a.umberger.validate()?,
        }
        Ok(ArmModel {
            flexor: ArmMuscle { muscle: flexor, lmtc: a.flex_lmtc, u: a.q_flex },
            extensor: ArmMuscle { muscle: extensor, lmtc: a.ext_lmtc, u: a.q_ext },
            arm: *a,
            variant,
        })
    }
}

impl ArmModel {
    /// Return the number of state components: 4, or 6 with activation dynamics.
    pub fn dim(&self) -> usize {
        match self.arm.activation {
            ActivationModel::None => 4,
            _ => 6,
        }
    }

    /// Return the validated muscle `index` (0 flexor, 1 extensor).
    pub(super) fn muscle(&self, index: usize) -> Muscle {
        if index == 0 { self.flexor.muscle } else { self.extensor.muscle }
    }

    /// Return the model variant.
    pub fn variant(&self) -> ModelVariant {
        self.variant
    }

    /// Return the arm parameters.
    pub fn arm(&self) -> &ArmParams {
        &self.arm
    }

    /// Return the initial activation state: the resting value (`q_0`, or `γ = 0` for Hatze).
    fn resting_activation(&self, m: &ArmMuscle) -> f64 {
        match self.arm.activation {
            ActivationModel::Hatze => 0.0,
            _ => m.muscle.params().q_0,
        }
    }

    /// Return the activity seen by muscle `m` for activation state `act` at CE length `l_ce`.
    pub(super) fn activity(&self, m: &ArmMuscle, act: f64, l_ce: f64) -> Result<f64, HillError> {
        match self.arm.activation {
            ActivationModel::None => Ok(m.u),
            ActivationModel::FirstOrder => {
                Ok(FirstOrder { tau: self.arm.tau_act }.activity(act, m.muscle.params().q_0))
            }
            ActivationModel::Hatze => {
                self.arm.hatze.activity(act, l_ce / m.muscle.params().l_ce_opt)
            }
            // q = a, kept in the model's domain [q_0, 1] as the first-order model does.
            ActivationModel::Umberger => Ok(act.clamp(m.muscle.params().q_0, 1.0)),
        }
    }

    /// Return the activation state's rate for muscle `m`.
    fn activation_rate(&self, m: &ArmMuscle, act: f64) -> f64 {
        match self.arm.activation {
            ActivationModel::None => 0.0,
            ActivationModel::FirstOrder => FirstOrder { tau: self.arm.tau_act }.rate(m.u, act),
            ActivationModel::Hatze => self.arm.hatze.rate(m.u, act),
            ActivationModel::Umberger => self.arm.umberger.rate(m.u, act),
        }
    }

    /// Write the initial state into `y` (length [`Self::dim`]): `φ(0) = phi0_deg`, `φ̇(0) = 0`,
    /// each `l_CE(0)` from the static equilibrium at `l_MTC(φ(0))` and that muscle's initial q.
    ///
    /// With Hatze activation `q` depends on `l_CE`, so `l_CE(0)` is the fixed point of
    /// `l_CE ↦ l_CE,eq(q(γ₀, l_CE))`, iterated to 4 ulps of `l_CE`.
    ///
    /// # Errors
    /// [`HillError::InvalidInput`] if `y` has the wrong length; the equilibrium's errors;
    /// [`HillError::ActivationNotConverged`] if the Hatze fixed point does not converge.
    pub fn initial_state(&self, y: &mut [f64]) -> Result<(), HillError> {
        self.check_len(y.len())?;
        let phi = self.arm.phi0_deg / DEG;
        y[state::PHI] = phi;
        y[state::OMEGA] = 0.0;
        for (m, l_idx, a_idx) in self.muscles() {
            let act = self.resting_activation(m);
            let l_mtc = m.path(phi).0;
            let q_guess = self.activity(m, act, m.muscle.params().l_ce_opt)?;
            let mut l_ce = m.muscle.equilibrium_l_ce(l_mtc, q_guess)?;
            if self.arm.activation == ActivationModel::Hatze {
                let map = |l: f64| m.muscle.equilibrium_l_ce(l_mtc, self.activity(m, act, l)?);
                l_ce = fixed_point(map, l_ce, l_mtc)?;
            }
            y[l_idx] = l_ce;
            if self.dim() == 6 {
                y[a_idx] = act;
            }
        }
        Ok(())
    }

    pub(super) fn muscles(&self) -> [(&ArmMuscle, usize, usize); 2] {
        [
            (&self.flexor, state::L_CE_FLEX, state::ACT_FLEX),
            (&self.extensor, state::L_CE_EXT, state::ACT_EXT),
        ]
    }

    pub(super) fn check_len(&self, len: usize) -> Result<(), HillError> {
        let dim = self.dim() as f64;
        HillError::check_input("state length", len as f64, Allowed::Closed(dim, dim))?;
        Ok(())
    }

    /// Return muscle `m`'s MTC input at state `y` (of length [`Self::dim`], not checked
    /// here), its activation state and `dl_MTC/dφ` (m/rad).
    #[inline]
    pub(super) fn muscle_input(
        &self,
        (m, l_idx, a_idx): (&ArmMuscle, usize, usize),
        y: &[f64],
    ) -> Result<(MtcInput, f64, f64), HillError> {
        let l_ce = y[l_idx];
        let act = if y.len() == 6 { y[a_idx] } else { m.u };
        let q = self.activity(m, act, l_ce)?;
        let (l_mtc, dl_dphi) = m.path(y[state::PHI]);
        Ok((MtcInput { l_ce, l_mtc, dot_l_mtc: dl_dphi * y[state::OMEGA], q }, act, dl_dphi))
    }

    /// Evaluate one muscle at state `y` (of length [`Self::dim`], not checked here).
    #[inline]
    fn muscle_at(
        &self,
        muscle: (&ArmMuscle, usize, usize),
        y: &[f64],
    ) -> Result<MuscleSample, HillError> {
        let (input, _, dl_dphi) = self.muscle_input(muscle, y)?;
        let mtc = muscle.0.muscle.evaluate(self.variant, &input)?;
        let MtcInput { l_ce, l_mtc, q, .. } = input;
        Ok(MuscleSample { q, l_mtc, lever_arm: -dl_dphi, l_ce, mtc })
    }

    /// Evaluate both muscles at state `y` (length [`Self::dim`]): flexor first.
    ///
    /// # Errors
    /// The muscle model's input errors (e.g. `l_CE ≥ l_MTC`), a wrong state length.
    pub fn muscle_samples(&self, y: &[f64]) -> Result<[MuscleSample; 2], HillError> {
        self.check_len(y.len())?;
        let [f, e] = self.muscles();
        Ok([self.muscle_at(f, y)?, self.muscle_at(e, y)?])
    }

    /// Write `dy/dt` at `(t, y)` into `dy` (Eq. 20 plus each muscle's `l̇_CE` and activation rate).
    ///
    /// ```text
    /// φ̇' = (r_flex F_flex + r_ext F_ext)/I,  l_CE' = l̇_CE (Eq. 19)
    /// ```
    ///
    /// # Errors
    /// As [`Self::muscle_samples`]; a `dy` of the wrong length.
    pub fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), HillError> {
        self.check_len(y.len())?;
        self.check_len(dy.len())?;
        self.derivatives(y, dy).map(|_| ())
    }

    /// [`Self::rhs`] without the length checks (`y` and `dy` have length [`Self::dim`]);
    /// return both muscles' [`Flags`] (flexor first).
    #[inline]
    pub(super) fn derivatives(&self, y: &[f64], dy: &mut [f64]) -> Result<[Flags; 2], HillError> {
        let [fm, em] = self.muscles();
        let (f, e) = (self.muscle_at(fm, y)?, self.muscle_at(em, y)?);
        dy[state::PHI] = y[state::OMEGA];
        dy[state::OMEGA] =
            (f.lever_arm * f.mtc.f_mtc + e.lever_arm * e.mtc.f_mtc) / self.arm.inertia;
        dy[state::L_CE_FLEX] = f.mtc.dot_l_ce;
        dy[state::L_CE_EXT] = e.mtc.dot_l_ce;
        if y.len() == 6 {
            dy[state::ACT_FLEX] = self.activation_rate(&self.flexor, y[state::ACT_FLEX]);
            dy[state::ACT_EXT] = self.activation_rate(&self.extensor, y[state::ACT_EXT]);
        }
        Ok([f.mtc.flags, e.mtc.flags])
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
        change = crate::numeric::math::abs(next - l);
        l = next;
        if change <= 4.0 * f64::EPSILON * crate::numeric::math::abs(l) {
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
