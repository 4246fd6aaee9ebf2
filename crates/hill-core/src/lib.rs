//! The Haeufle et al. (2014) Hill-type muscle–tendon complex (MTC) model.
//!
//! Four elements — contractile element (CE) with concentric and eccentric
//! force–velocity hyperbolas, parallel elastic (PEE), serial elastic (SEE) and
//! serial damping (SDE) element — evaluated exactly as the authors' published
//! Matlab code does (`mtc_model_matlab`, revision 1.23), with every numerical
//! corner case reported as a flag or a typed error instead of a silent NaN.
//!
//! The crate is `#![no_std]` and allocation-free; enable `std` (default) or
//! `libm` for the float functions.
//!
//! ```
//! use hill_core::{ModelVariant, MtcInput, MuscleParams};
//! let flexor = MuscleParams::flexor_2014().validate()?;
//! let l_ce = flexor.equilibrium_l_ce(0.264, 0.5)?;
//! let out = flexor.evaluate(
//!     ModelVariant::Haeufle2014,
//!     &MtcInput { l_ce, l_mtc: 0.264, dot_l_mtc: 0.1, q: 0.5 },
//! )?;
//! assert!(out.f_mtc > 699.0);
//! # Ok::<(), hill_core::HillError>(())
//! ```
//!
//! # Layout
//!
//! One module per part of the model, named after what it models:
//!
//! * [`elements`] — the four elements, one file each: [`force_length`] (Eq. 2),
//!   [`force_velocity`] (Eq. 3–11), [`parallel_elastic`] (Eq. 12), [`serial_damping`]
//!   (Eq. 13), [`serial_elastic`] (Eq. 14); re-exported at the crate root;
//! * [`contraction`] — the force balance (Eq. 1) solved for `l̇_CE` (Eq. 15–19):
//!   [`Muscle::evaluate`], [`MtcInput`], [`MtcOutput`], [`Flags`];
//! * [`params`] (parameters and derived constants), [`equilibrium`] (section 2.6),
//!   [`activation`] (first order, Hatze), [`error`];
//! * [`arm`] — the elbow-arm scenario of section 3 (Eq. 20), integrated by [`dopri5`]
//!   (the `hill-ode` crate) with [`Tolerances`]; [`sweep`] runs many scenarios;
//! * [`batch`] — many states at once (structure of arrays, optionally in parallel);
//! * `numeric` (private) — the float shim and `x^ν` fast paths.
//!
//! Reference: D.F.B. Haeufle, M. Günther, A. Bayer, S. Schmitt (2014),
//! *Hill-type muscle model with serial damping and eccentric force–velocity
//! relation*, J. Biomech. 47(6), 1531–1536, doi:10.1016/j.jbiomech.2014.02.009.
#![no_std]
#![deny(missing_docs)]
#![warn(clippy::std_instead_of_core, clippy::alloc_instead_of_core)]

#[cfg(feature = "std")]
extern crate std;

#[cfg(feature = "alloc")]
extern crate alloc;

mod constants;
mod numeric;

pub mod activation;
pub mod arm;
#[cfg(feature = "alloc")]
pub mod bank;
pub mod batch;
pub mod contraction;
#[cfg(feature = "alloc")]
pub mod cosim;
pub mod driven;
pub mod elements;
pub mod energy;
pub mod equilibrium;
pub mod error;
#[cfg(feature = "parallel")]
mod parallel;
pub mod params;
#[cfg(feature = "serde")]
mod serialization;
#[cfg(feature = "alloc")]
pub mod sweep;

/// The Dormand–Prince 5(4) integrator: the `hill-ode` crate, re-exported.
pub use hill_ode as dopri5;

pub use activation::{ActivationDynamics, ActivationModel};
pub use arm::{ArmModel, ArmParams, ArmScenario, Summary, Tolerances};
pub use contraction::jacobian::{KINK_TOLERANCE, Kinks, MtcJacobian};
pub use contraction::residual::{Residual, ResidualInput};
pub use contraction::{Branch, Flags, ModelVariant, MtcInput, MtcOutput};
pub use elements::{
    force_length, force_velocity, parallel_elastic, serial_damping, serial_elastic,
};
pub use error::{Allowed, HillError, Num, SimulationError};
pub use params::{Muscle, MuscleParams};

/// The README's Rust example, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
