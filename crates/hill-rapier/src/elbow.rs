//! The site elbow of `docs/reference/site-elbow.md` built in rapier: a fixed upper arm along −x, a
//! forearm on a revolute joint about +z at the origin (mass 1 kg with its centre at the
//! hinge, `I = 0.05 kg·m²` about it, gravity off, no damping or limits), a flexor from
//! (−0.25, 0, 0) to the forearm's (0.03, 0, 0) and an extensor from (−a_e, 0, 0) to the
//! forearm's (−0.025, 0, 0), each driven with a constant activity.

use hill_core::{ActivationDynamics, ModelVariant, MuscleParams};
use rapier3d_f64::prelude::*;

use crate::{Attachment, Error, MuscleSet};

/// The elbow's settings (defaults from `docs/reference/site-elbow.md#forearm-and-muscles`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElbowConfig {
    /// Extensor origin distance `a_e` (m) behind the hinge on the upper arm.
    pub a_e: f64,
    /// Model variant of both muscles.
    pub variant: ModelVariant,
    /// Flexor activity (1).
    pub q_flex: f64,
    /// Extensor activity (1).
    pub q_ext: f64,
    /// Initial elbow angle (°).
    pub phi0_deg: f64,
    /// Forearm moment of inertia about the hinge (kg·m²).
    pub inertia: f64,
    /// rapier time step (s).
    pub dt: f64,
    /// Keep each muscle's element work ([`MuscleSet::with_work`]).
    pub work: bool,
}

impl Default for ElbowConfig {
    fn default() -> Self {
        ElbowConfig {
            a_e: 0.2655,
            variant: ModelVariant::Haeufle2014,
            q_flex: 0.66,
            q_ext: 0.12,
            phi0_deg: 45.0,
            inertia: 0.05,
            dt: 1e-4,
            work: false,
        }
    }
}

/// One sample of the elbow run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElbowSample {
    /// Time (s).
    pub t: f64,
    /// Elbow angle φ (°).
    pub phi_deg: f64,
    /// Angular velocity φ̇ (°/s).
    pub omega_deg_s: f64,
    /// Flexor tension `F_MTC` (N).
    pub flexor_f_mtc: f64,
    /// Extensor tension `F_MTC` (N).
    pub extensor_f_mtc: f64,
}

/// The elbow world, its forearm and the two muscles.
#[allow(missing_debug_implementations)]
pub struct Elbow {
    /// The rapier world.
    pub world: PhysicsWorld,
    /// The forearm body.
    pub forearm: RigidBodyHandle,
    /// Flexor (index 0) and extensor (index 1).
    pub muscles: MuscleSet,
    /// The activities `[q_flex, q_ext]`.
    pub q: [f64; 2],
}

impl Elbow {
    /// Build the world at `φ(0) = phi0_deg`, `φ̇(0) = 0` and reset the muscles.
    ///
    /// # Errors
    /// Invalid settings (named), a failing muscle reset.
    pub fn new(c: &ElbowConfig) -> Result<Self, Error> {
        use hill_core::{Allowed, HillError};
        HillError::check_parameter("a_e", c.a_e, Allowed::Above(0.025))?;
        HillError::check_parameter("dt", c.dt, Allowed::Above(0.0))?;
        HillError::check_parameter("I", c.inertia, Allowed::Above(0.0))?;
        HillError::check_parameter("phi0_deg", c.phi0_deg, Allowed::Finite)?;
        let mut world = PhysicsWorld::new();
        world.gravity = Vector::ZERO;
        world.integration_parameters.dt = c.dt;
        let upper = world.insert_body(RigidBodyBuilder::fixed());
        let phi0 = c.phi0_deg.to_radians();
        // Mass 1 kg at the hinge; the inertia about x and y is irrelevant (the joint locks
        // those rotations) but must be positive.
        let props =
            MassProperties::new(Vector::ZERO, 1.0, Vector::new(c.inertia, c.inertia, c.inertia));
        let forearm = world.insert_body(
            RigidBodyBuilder::dynamic()
                .rotation(Vector::new(0.0, 0.0, phi0))
                .additional_mass_properties(props)
                .linear_damping(0.0)
                .angular_damping(0.0)
                .can_sleep(false),
        );
        let hinge = RevoluteJointBuilder::new(Vector::Z)
            .local_anchor1(Vector::ZERO)
            .local_anchor2(Vector::ZERO);
        world.insert_impulse_joint(upper, forearm, hinge);
        let mut muscles = MuscleSet::new(c.variant, ActivationDynamics::default());
        if c.work {
            muscles = muscles.with_work();
        }
        let pt = |b, x| Attachment::new(b, Vector::new(x, 0.0, 0.0));
        muscles.add("flexor", MuscleParams::flexor_2014(), pt(upper, -0.25), pt(forearm, 0.03))?;
        let extensor = MuscleParams::extensor_2014();
        muscles.add("extensor", extensor, pt(upper, -c.a_e), pt(forearm, -0.025))?;
        let q = [c.q_flex, c.q_ext];
        muscles.reset(&world.bodies, &q)?;
        Ok(Elbow { world, forearm, muscles, q })
    }

    /// Return the current sample.
    pub fn sample(&self) -> ElbowSample {
        let rb = &self.world.bodies[self.forearm];
        let rot = rb.rotation();
        let phi = 2.0 * rot.z.atan2(rot.w);
        let f = self.muscles.f_mtc();
        ElbowSample {
            t: self.muscles.t(),
            phi_deg: phi.to_degrees(),
            omega_deg_s: rb.angvel().z.to_degrees(),
            flexor_f_mtc: f[0],
            extensor_f_mtc: f[1],
        }
    }

    /// Take one rapier step driven by the muscles.
    ///
    /// # Errors
    /// The muscle set's errors.
    pub fn step(&mut self) -> Result<(), Error> {
        self.muscles.step(&mut self.world, &self.q)
    }
}

/// Run the elbow from 0 to `t_end` (s), calling `observer` at `t = 0` and after every step.
///
/// # Errors
/// As [`Elbow::new`] and [`Elbow::step`].
pub fn run(
    c: &ElbowConfig,
    t_end: f64,
    mut observer: impl FnMut(&ElbowSample),
) -> Result<(), Error> {
    let mut elbow = Elbow::new(c)?;
    observer(&elbow.sample());
    let n = (t_end / c.dt).round() as u64;
    for _ in 0..n {
        elbow.step()?;
        observer(&elbow.sample());
    }
    Ok(())
}
