//! The arm's equations of motion (paper section 3, Eq. 20): the elbow angle driven by the
//! torques `r(φ) F_MTC` of a flexor and an extensor, each MTC's `l̇_CE` from the
//! contraction dynamics (Eq. 16–19) and, optionally, activation dynamics (first order,
//! Hatze or Umberger/He). [`ArmScenario::model`] validates a scenario into an [`ArmModel`], whose
//! [`ArmModel::rhs`] is the ODE right-hand side and [`ArmModel::initial_state`] the
//! static equilibrium start.

use crate::activation::{ActivationDynamics, ActivationModel};
use crate::contraction::{Flags, ModelVariant, MtcInput, MtcOutput};
use crate::error::{Allowed, HillError};
use crate::numeric::math;
use crate::params::Muscle;

use super::DEG;
use super::params::{ArmParams, ArmScenario, Geometry, sites, state};

/// A muscle's path: `l_MTC` as a function of the elbow angle φ.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Path {
    /// docs/reference/arm-scenario.md#arm-mechanics: `l_MTC = c0 + c1 φ + c2 φ²` (m, φ in rad).
    Polynomial([f64; 3]),
    /// docs/reference/site-elbow.md#path-lengths-and-lever-arms: a straight line from the upper-arm
    /// point `(−a, 0, 0)` to the forearm point `(c, 0, 0)` rotated by φ about z: `l² = a² + c² +
    /// 2ac cos φ` (m).
    Line { a: f64, c: f64 },
}

/// One muscle of the arm: validated parameters, path and stimulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct ArmMuscle {
    pub(super) muscle: Muscle,
    path: Path,
    pub(super) u: f64,
}

impl ArmMuscle {
    /// `l_MTC(φ)` (m) and `dl_MTC/dφ` (m/rad); the lever arm is `r = −dl_MTC/dφ`.
    ///
    /// ```text
    /// line: l = √(a² + c² + 2ac cos φ),  dl/dφ = −a c sin φ / l
    /// ```
    pub(super) fn path(&self, phi: f64) -> (f64, f64) {
        match self.path {
            Path::Polynomial([c0, c1, c2]) => (c0 + c1 * phi + c2 * phi * phi, c1 + 2.0 * c2 * phi),
            Path::Line { a, c } => {
                let l = math::sqrt(a * a + c * c + 2.0 * a * c * math::cos(phi));
                (l, -a * c * math::sin(phi) / l)
            }
        }
    }

    /// `d²l_MTC/dφ²` (m/rad²) at `phi`, given `l = l_MTC(φ)` and `dl = dl_MTC/dφ` from
    /// [`Self::path`] (for the Jacobian's `∂r/∂φ` and `∂l̇_MTC/∂φ`).
    ///
    /// ```text
    /// polynomial: 2 c₂;   line: from l l' = −a c sin φ,  l'' = (−a c cos φ − l'²)/l
    /// ```
    pub(super) fn path_curvature(&self, phi: f64, l: f64, dl: f64) -> f64 {
        match self.path {
            Path::Polynomial([_, _, c2]) => 2.0 * c2,
            Path::Line { a, c } => (-a * c * math::cos(phi) - dl * dl) / l,
        }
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
    dynamics: ActivationDynamics,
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
        // The extensor's origin must lie beyond its insertion's reach (l_MTC > 0 at every φ).
        check("a_e", a.a_e, Allowed::Above(-sites::EXTENSOR_INSERTION))?;
        let (flex_path, ext_path) = match a.geometry {
            Geometry::Polynomials => (Path::Polynomial(a.flex_lmtc), Path::Polynomial(a.ext_lmtc)),
            Geometry::Sites => (
                Path::Line { a: sites::FLEXOR_ORIGIN, c: sites::FLEXOR_INSERTION },
                Path::Line { a: a.a_e, c: sites::EXTENSOR_INSERTION },
            ),
        };
        let dynamics = a.activation_dynamics();
        dynamics.validate()?;
        if a.activation == ActivationModel::Hatze {
            // At rest (γ = 0) Hatze's q is hatze_q0: below a muscle's q_0 the very first
            // evaluation would fail, so reject it here.
            let q0 = flexor.params().q_0.max(extensor.params().q_0);
            check("hatze_q0", a.hatze.q0, Allowed::Closed(q0, 1.0))?;
        }
        Ok(ArmModel {
            flexor: ArmMuscle { muscle: flexor, path: flex_path, u: a.q_flex },
            extensor: ArmMuscle { muscle: extensor, path: ext_path, u: a.q_ext },
            arm: *a,
            dynamics,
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

    /// Return the activity seen by muscle `m` for activation state `act` at CE length `l_ce`.
    #[inline]
    pub(super) fn activity(&self, m: &ArmMuscle, act: f64, l_ce: f64) -> Result<f64, HillError> {
        let p = m.muscle.params();
        self.dynamics.activity(m.u, act, l_ce, p.q_0, p.l_ce_opt)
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
            let act = self.dynamics.resting(m.muscle.params().q_0);
            let l_mtc = m.path(phi).0;
            let l_ce = self.dynamics.equilibrium_l_ce(&m.muscle, l_mtc, m.u, act)?;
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
            dy[state::ACT_FLEX] = self.dynamics.rate(self.flexor.u, y[state::ACT_FLEX]);
            dy[state::ACT_EXT] = self.dynamics.rate(self.extensor.u, y[state::ACT_EXT]);
        }
        Ok([f.mtc.flags, e.mtc.flags])
    }
}
