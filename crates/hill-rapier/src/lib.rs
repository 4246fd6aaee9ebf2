//! Haeufle et al. (2014) muscle–tendon complexes attached to [rapier](https://rapier.rs)
//! rigid bodies (`rapier3d-f64`, double precision).
//!
//! Each muscle is a straight line between two attachment points (a body and a point in
//! that body's frame). Its MTC length is their distance, its velocity the rate of that
//! distance from the bodies' point velocities; its tension `F_MTC ≥ 0` pulls both points
//! towards each other — equal and opposite forces along the line, applied with
//! `RigidBody::add_force_at_point` to the dynamic bodies after resetting their user
//! forces. The CE lengths (and activation states) are advanced over each rapier step by
//! hill-core's muscle bank through its co-simulation set ([`hill_core::cosim::CoupledSet`]:
//! a fixed-cost, L-stable second-order scheme over `[t, t + dt]` along the Hermite path of
//! `l_MTC` between the step's ends; the tension is held over the step, like any actuator
//! signal). Vectors at the boundary are glam's
//! `DVec3`, which is what rapier's `math::Vector` is since its 0.3x releases.
//! [`MuscleSet::with_work`] also keeps each muscle's element work ([`MuscleSet::work`]).
//!
//! ```no_run
//! use hill_core::{ActivationDynamics, ModelVariant, MuscleParams};
//! use hill_rapier::{Attachment, MuscleSet};
//! use rapier3d_f64::prelude::*;
//!
//! let mut world = PhysicsWorld::new();
//! world.gravity = Vector::ZERO;
//! let ground = world.insert_body(RigidBodyBuilder::fixed());
//! let arm = world.insert_body(RigidBodyBuilder::dynamic());
//! let mut muscles = MuscleSet::new(ModelVariant::Haeufle2014, ActivationDynamics::default());
//! muscles.add(
//!     "flexor",
//!     MuscleParams::flexor_2014(),
//!     Attachment::new(ground, Vector::new(-0.25, 0.0, 0.0)),
//!     Attachment::new(arm, Vector::new(0.03, 0.0, 0.0)),
//! )?;
//! muscles.reset(&world.bodies, &[0.66])?;
//! for _ in 0..10_000 {
//!     muscles.step(&mut world, &[0.66])?;
//! }
//! # Ok::<(), hill_rapier::Error>(())
//! ```

use hill_core::bank::{BankError, MuscleBank};
use hill_core::cosim::CoupledSet;
use hill_core::energy::MechanicalWork;
use hill_core::{ActivationDynamics, Allowed, HillError, ModelVariant, Muscle, MuscleParams};
use rapier3d_f64::prelude::*;

pub mod elbow;

/// The crate README's example, compiled as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

/// A point fixed in a rigid body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Attachment {
    /// The body.
    pub body: RigidBodyHandle,
    /// The point in the body's local frame (m).
    pub local: Vector,
}

impl Attachment {
    /// The point `local` (m, in the body's frame) of `body`.
    pub fn new(body: RigidBodyHandle, local: Vector) -> Self {
        Attachment { body, local }
    }

    /// Return the point's world position (m) and velocity (m/s).
    fn kinematics(&self, bodies: &RigidBodySet) -> Result<(Vector, Vector), Error> {
        let rb = bodies.get(self.body).ok_or(Error::MissingBody)?;
        let p = rb.position() * self.local;
        Ok((p, rb.velocity_at_point(p)))
    }
}

/// Why a [`MuscleSet`] call failed.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A muscle parameter or an input (stimulation, tolerance) is invalid.
    Invalid(HillError),
    /// A muscle's reset or step failed (index and name in the message).
    Muscle {
        /// The muscle's name.
        name: String,
        /// What went wrong (with the muscle's index in the set).
        error: BankError,
    },
    /// An attachment refers to a body that is not in the set.
    MissingBody,
    /// `u` has the wrong number of entries.
    Stimulation {
        /// Entries given.
        got: usize,
        /// Muscles in the set.
        expected: usize,
    },
    /// [`MuscleSet::step`] or [`MuscleSet::apply_forces`] before [`MuscleSet::reset`].
    NotReset,
}

impl core::fmt::Display for Error {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Error::Invalid(e) => write!(f, "{e}"),
            Error::Muscle { name, error } => write!(f, "muscle {name:?}: {}", error.error),
            Error::MissingBody => write!(f, "a muscle attachment refers to a body not in the set"),
            Error::Stimulation { got, expected } => {
                write!(f, "stimulation has {got} entries, the set has {expected} muscles")
            }
            Error::NotReset => write!(f, "MuscleSet::reset must be called before stepping"),
        }
    }
}

impl std::error::Error for Error {}

impl From<HillError> for Error {
    fn from(e: HillError) -> Self {
        Error::Invalid(e)
    }
}

/// Muscles attached to rapier bodies, advanced together step by step.
#[derive(Debug, Clone)]
pub struct MuscleSet {
    names: Vec<String>,
    ends: Vec<[Attachment; 2]>,
    muscles: Vec<Muscle>,
    variant: ModelVariant,
    activation: ActivationDynamics,
    substeps: u32,
    work: bool,
    set: Option<CoupledSet>,
    l_mtc: Vec<f64>,
    dot_l_mtc: Vec<f64>,
    f_mtc: Vec<f64>,
}

impl MuscleSet {
    /// An empty set of muscles of `variant` with `activation` dynamics (one sub-step of the
    /// bank's scheme per rapier step; see [`Self::with_substeps`]).
    pub fn new(variant: ModelVariant, activation: ActivationDynamics) -> Self {
        MuscleSet {
            names: Vec::new(),
            ends: Vec::new(),
            muscles: Vec::new(),
            variant,
            activation,
            substeps: hill_core::bank::DEFAULT_SUBSTEPS,
            work: false,
            set: None,
            l_mtc: Vec::new(),
            dot_l_mtc: Vec::new(),
            f_mtc: Vec::new(),
        }
    }

    /// Return this set with `n` sub-steps of the bank's scheme per rapier step (1 to 64).
    ///
    /// # Errors
    /// [`Error::Invalid`] naming `substeps` outside `[1, 64]`.
    pub fn with_substeps(mut self, n: u32) -> Result<Self, Error> {
        HillError::check_parameter("substeps", n as f64, Allowed::Closed(1.0, 64.0))?;
        self.substeps = n;
        Ok(self)
    }

    /// Return this set keeping each muscle's element work from the next [`Self::reset`] on
    /// ([`Self::work`]; one more evaluation per muscle and step).
    pub fn with_work(mut self) -> Self {
        self.work = true;
        self
    }

    /// Add a muscle named `name` between `origin` and `insertion`; return its index.
    /// Call [`Self::reset`] after adding muscles.
    ///
    /// # Errors
    /// [`Error::Invalid`] for invalid parameters or activation constants.
    pub fn add(
        &mut self,
        name: &str,
        params: MuscleParams,
        origin: Attachment,
        insertion: Attachment,
    ) -> Result<usize, Error> {
        self.activation.validate()?;
        self.muscles.push(params.validate()?);
        self.names.push(name.to_owned());
        self.ends.push([origin, insertion]);
        self.l_mtc.push(0.0);
        self.dot_l_mtc.push(0.0);
        self.f_mtc.push(0.0);
        self.set = None;
        Ok(self.muscles.len() - 1)
    }

    fn measure(&mut self, bodies: &RigidBodySet) -> Result<(), Error> {
        for (i, [o, ins]) in self.ends.iter().enumerate() {
            let ((po, vo), (pi, vi)) = (o.kinematics(bodies)?, ins.kinematics(bodies)?);
            let d = pi - po;
            let l = d.length();
            self.l_mtc[i] = l;
            self.dot_l_mtc[i] = if l > 0.0 { d.dot(vi - vo) / l } else { 0.0 };
        }
        Ok(())
    }

    fn check_u(&self, u: &[f64]) -> Result<(), Error> {
        if u.len() == self.muscles.len() {
            Ok(())
        } else {
            Err(Error::Stimulation { got: u.len(), expected: self.muscles.len() })
        }
    }

    fn muscle_error(&self, error: BankError) -> Error {
        Error::Muscle { name: self.names[error.index].clone(), error }
    }

    fn take_forces(&mut self) {
        if let Some(set) = &self.set {
            for (i, f) in self.f_mtc.iter_mut().enumerate() {
                *f = set.output(i).f_mtc;
            }
        }
    }

    /// Start from the bodies' current state: each `l_CE` from the static equilibrium at its
    /// MTC length under stimulation `u` (activation at rest), time 0.
    ///
    /// # Errors
    /// [`Error::Stimulation`], [`Error::MissingBody`], [`Error::Muscle`] naming the muscle
    /// whose reset failed.
    pub fn reset(&mut self, bodies: &RigidBodySet, u: &[f64]) -> Result<(), Error> {
        self.check_u(u)?;
        self.measure(bodies)?;
        let dynamics = vec![self.activation; self.muscles.len()];
        let bank = MuscleBank::new(self.variant, &self.muscles, &dynamics)
            .map_err(|e| self.muscle_error(e))?
            .with_substeps(self.substeps)?;
        let set = CoupledSet::new(bank);
        let mut set = if self.work { set.with_work() } else { set };
        set.reset(0.0, &self.l_mtc, &self.dot_l_mtc, u).map_err(|e| self.muscle_error(e))?;
        self.set = Some(set);
        self.take_forces();
        Ok(())
    }

    /// Apply each muscle's current tension to its two bodies (after resetting their user
    /// forces and torques): equal and opposite forces along the line between the points.
    ///
    /// # Errors
    /// [`Error::NotReset`], [`Error::MissingBody`].
    pub fn apply_forces(&self, bodies: &mut RigidBodySet) -> Result<(), Error> {
        if self.set.is_none() {
            return Err(Error::NotReset);
        }
        for [o, i] in &self.ends {
            for a in [o, i] {
                // rapier keeps user forces and torques until cleared, separately.
                let rb = bodies.get_mut(a.body).ok_or(Error::MissingBody)?;
                rb.reset_forces(false);
                rb.reset_torques(false);
            }
        }
        for (&f, [o, i]) in self.f_mtc.iter().zip(&self.ends) {
            let (po, pi) = (o.kinematics(bodies)?.0, i.kinematics(bodies)?.0);
            let e = (pi - po).normalize_or_zero();
            for (a, p, sign) in [(o, po, 1.0), (i, pi, -1.0)] {
                let rb = bodies.get_mut(a.body).ok_or(Error::MissingBody)?;
                if rb.is_dynamic() {
                    rb.add_force_at_point(e * (sign * f), p, true);
                }
            }
        }
        Ok(())
    }

    /// Advance the muscles over the rapier step of `dt` seconds the bodies have just
    /// taken, under stimulation `u` held over it; the new tensions apply from the next step.
    ///
    /// # Errors
    /// [`Error::NotReset`], [`Error::Stimulation`], [`Error::Invalid`] for `dt ≤ 0`,
    /// [`Error::MissingBody`], [`Error::Muscle`] naming the muscle whose step failed.
    pub fn advance(&mut self, bodies: &RigidBodySet, dt: f64, u: &[f64]) -> Result<(), Error> {
        if self.set.is_none() {
            return Err(Error::NotReset);
        }
        self.check_u(u)?;
        HillError::check_input("dt", dt, Allowed::Above(0.0))?;
        self.measure(bodies)?;
        let (l, v) = (&self.l_mtc, &self.dot_l_mtc);
        let result = self.set.as_mut().map(|set| set.advance(dt, l, v, u));
        if let Some(Err(e)) = result {
            return Err(self.muscle_error(e));
        }
        self.take_forces();
        Ok(())
    }

    /// Apply the tensions, step the world, advance the muscles (one rapier step driven by
    /// the muscles).
    ///
    /// # Errors
    /// As [`Self::apply_forces`] and [`Self::advance`].
    pub fn step(&mut self, world: &mut PhysicsWorld, u: &[f64]) -> Result<(), Error> {
        self.apply_forces(&mut world.bodies)?;
        world.step();
        self.advance(&world.bodies, world.integration_parameters.dt, u)
    }

    /// Return the number of muscles.
    pub fn len(&self) -> usize {
        self.muscles.len()
    }

    /// Return whether the set has no muscles.
    pub fn is_empty(&self) -> bool {
        self.muscles.is_empty()
    }

    /// Return the muscle names, in [`Self::add`] order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Return the time since [`Self::reset`] (s).
    pub fn t(&self) -> f64 {
        self.set.as_ref().map_or(0.0, CoupledSet::t)
    }

    /// Return each muscle's tension `F_MTC` (N) applied over the next step.
    pub fn f_mtc(&self) -> &[f64] {
        &self.f_mtc
    }

    /// Return each muscle's MTC length (m) at the last reset or step.
    pub fn l_mtc(&self) -> &[f64] {
        &self.l_mtc
    }

    /// Return each muscle's element work since [`Self::reset`] (J, in [`Self::add`] order),
    /// or `None` unless the set was built [`Self::with_work`] and reset: hill-core's
    /// [`CoupledSet::work`] (the element powers integrated by the trapezoidal rule over
    /// each step, second order in `dt`).
    pub fn work(&self) -> Option<Vec<MechanicalWork>> {
        let set = self.set.as_ref()?;
        (0..set.len()).map(|i| set.work(i).copied()).collect()
    }

    /// Return the coupled muscles (CE lengths, activities, full MTC outputs), or `None`
    /// before [`Self::reset`].
    pub fn muscles(&self) -> Option<&CoupledSet> {
        self.set.as_ref()
    }
}
