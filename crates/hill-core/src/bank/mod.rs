//! A bank of muscles advanced together over the fixed steps of a multibody engine.
//!
//! The engine (MuJoCo, rapier, …) owns the skeleton and steps it with its own `dt`; the
//! bank owns nothing but the muscles' parameters and advances their internal states —
//! the CE length `l_CE` and, with activation dynamics, the activation state — over each
//! engine step, at a fixed cost per muscle and step. The states live in columns the
//! caller owns ([`State`]), so an engine can keep them in its own state vector (MuJoCo's
//! `act` / plugin state) and save, restore and copy them with the rest of its state.
//!
//! # The scheme
//!
//! Over one engine step `[t₀, t₀ + dt]` the MTC follows a [`Path`]: the cubic Hermite
//! interpolant of the lengths and velocities at both ends when the caller knows the end
//! ([`Path::Hermite`], a coupling that measures after the engine stepped), or the line
//! `l_MTC(t₀ + s) = l₀ + s v₀` from the start ([`Path::Linear`], an engine that asks for
//! the muscle's rate before it steps, as MuJoCo does). The step is cut into `n` equal
//! sub-steps `h = dt/n` (default [`DEFAULT_SUBSTEPS`]). On each sub-step:
//!
//! * the activation state relaxes exactly, `act(t + h) = u + (act − u) e^{−k h}`, with
//!   the relaxation rate `k` of its model held over the sub-step (first order `k = 1/τ`,
//!   Hatze `k = m`, Umberger/He `k = c₁u + c₂`, MuJoCo's muscle `k = 1/τ(u, act)`; `u`
//!   is held over the step);
//! * `l_CE` takes one step of the two-stage, L-stable, stiffly accurate SDIRK method of
//!   Alexander (1977), second order, `γ = 1 − 1/√2`, on `l̇_CE = f(t, l_CE)` of Eq. 19,
//!   each stage equation solved by one Newton step with the exact derivative
//!   `J = ∂f/∂l_CE` of [`Muscle::evaluate_with_jacobian`] at the stage's starting point:
//!
//! ```text
//! stage 1:  Y₁ = y + γ h (f + γ h f_t)/(1 − γ h J)           f, J, f_t at (t, y)
//! stage 2:  Y₂ = Y₁ − g(Y₁)/(1 − γ h J₁),
//!           g(Y) = Y − y − (1 − γ) h (Y₁ − y)/(γ h) − γ h f(t + h, Y)      f, J₁ at (t + h, Y₁)
//! y(t + h) = Y₂
//! ```
//!
//! `f_t = ∂f/∂t` (through `l_MTC(t)`, `l̇_MTC(t)` and `q(t)`) moves stage 1's function to
//! its time `t + γh` to first order. One Newton step from a predictor that is off by
//! `O(h)` leaves an error of `O(h³)` (the stage equation's nonlinearity is scaled by `h`),
//! so the step keeps second order, at a fixed cost: two evaluations with their
//! Jacobian per sub-step, the first of which also gives the outputs at the start
//! ([`Report::f_mtc`], the tension an engine applies over the step). Stiff accuracy and
//! L-stability are what make the engine's own steps (0.5–5 ms) work where explicit
//! schemes fail: when a loaded muscle relaxes, its CE lengthens with time constants of
//! 0.1–1 ms (`J` down to −10⁴ /s), and the step must land on the slow motion that
//! follows, not oscillate around it.
//!
//! # Never outside the domain
//!
//! The model is defined for `0 < l_CE < l_MTC`. The continuous solution never leaves that
//! set: while the tendon is slack (`l_SEE ≤ l_SEE,0`) the force balance makes the CE
//! lengthen more slowly than the MTC, so `l_SEE = l_MTC − l_CE` grows again. A discrete
//! step can still overshoot. The bank keeps every stage and every result inside
//!
//! ```text
//! l_MTC − l_CE ≥ ½ min(l_SEE(t), l_SEE,0)        and        l_CE ≥ ½ l_CE(t)
//! ```
//!
//! (bounds the exact solution does not reach in one step) and, where it had to clamp a
//! value or to floor a Newton denominator `1 − γ h J` at ½ (a locally unstable `J > 0`),
//! sets a bit of [`Limits`] for that muscle. States the continuous model can reach
//! therefore never produce an error; errors are reserved for invalid inputs and
//! parameters.

use alloc::vec::Vec;

use crate::activation::{ActivationDynamics, ActivationModel};
use crate::contraction::{ModelVariant, MtcInput, MtcOutput};
use crate::error::{Allowed, HillError};
use crate::params::Muscle;

mod path;
mod scheme;
mod step;

pub use path::PathSegment;

/// Sub-steps per engine step unless set with [`MuscleBank::with_substeps`].
pub const DEFAULT_SUBSTEPS: u32 = 1;

/// Which safeguard of the scheme acted on a muscle during a step (a bit set).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Limits(u8);

impl Limits {
    /// No safeguard acted.
    pub const NONE: Limits = Limits(0);
    /// A stage or result would have stretched the CE to within half the tendon's slack
    /// length of `l_MTC` and was clamped there.
    pub const TENDON_GAP: Limits = Limits(1);
    /// A stage or result would have shortened the CE to less than half its length at the
    /// start of the sub-step and was clamped there.
    pub const CE_HALVED: Limits = Limits(2);
    /// A Newton denominator `1 − γ h J` was below ½ (a locally unstable state) and was
    /// floored.
    pub const UNSTABLE: Limits = Limits(4);
    /// The static equilibrium of [`MuscleBank::equilibrium`] does not exist (the MTC is
    /// shorter than the slack tendon): `l_CE` was set to `min(l_CE,opt, l_MTC/2)`.
    pub const NO_EQUILIBRIUM: Limits = Limits(8);

    const NAMED: [(Limits, &'static str); 4] = [
        (Limits::TENDON_GAP, "tendon_gap"),
        (Limits::CE_HALVED, "ce_halved"),
        (Limits::UNSTABLE, "unstable"),
        (Limits::NO_EQUILIBRIUM, "no_equilibrium"),
    ];
}

crate::contraction::named_bits!(Limits, 0x0f, "limit");

/// The states of the bank's muscles, one entry per muscle, owned by the caller.
#[derive(Debug)]
pub struct State<'a> {
    /// CE lengths `l_CE` (m).
    pub l_ce: &'a mut [f64],
    /// Activation states (the activity `q` for first order, Umberger/He and MuJoCo's
    /// muscle dynamics, Hatze's `γ`; ignored without activation dynamics).
    pub act: &'a mut [f64],
}

/// The MTC kinematics of every muscle at one instant, one entry per muscle.
#[derive(Debug, Clone, Copy)]
pub struct Kinematics<'a> {
    /// `l_MTC` (m).
    pub l_mtc: &'a [f64],
    /// `l̇_MTC` (m/s).
    pub dot_l_mtc: &'a [f64],
}

/// The MTC paths of one engine step of length `dt` (see the module docs).
#[derive(Debug, Clone, Copy)]
pub enum Path<'a> {
    /// Only the start is known: `l_MTC(t₀ + s) = l₀ + s v₀`, `l̇_MTC = v₀`.
    Linear {
        /// The kinematics at the start of the step.
        start: Kinematics<'a>,
    },
    /// Both ends are known: the cubic Hermite interpolant ([`PathSegment`]).
    Hermite {
        /// The kinematics at the start of the step.
        start: Kinematics<'a>,
        /// The kinematics at the end of the step.
        end: Kinematics<'a>,
    },
}

impl Path<'_> {
    /// The path of muscle `i` over `[0, dt]`.
    fn segment(&self, i: usize, dt: f64) -> PathSegment {
        match self {
            Path::Linear { start } => {
                let (l, v) = (start.l_mtc[i], start.dot_l_mtc[i]);
                PathSegment { t0: 0.0, dt, l_mtc: [l, l + dt * v], dot_l_mtc: [v, v] }
            }
            Path::Hermite { start, end } => PathSegment {
                t0: 0.0,
                dt,
                l_mtc: [start.l_mtc[i], end.l_mtc[i]],
                dot_l_mtc: [start.dot_l_mtc[i], end.dot_l_mtc[i]],
            },
        }
    }

    fn columns(&self) -> [(&'static str, usize); 4] {
        let (s, e) = match self {
            Path::Linear { start } => (start, start),
            Path::Hermite { start, end } => (start, end),
        };
        [
            ("l_MTC", s.l_mtc.len()),
            ("dot_l_MTC", s.dot_l_mtc.len()),
            ("l_MTC at the end", e.l_mtc.len()),
            ("dot_l_MTC at the end", e.dot_l_mtc.len()),
        ]
    }
}

/// What one step reports per muscle (each column optional, one entry per muscle).
#[derive(Debug, Default)]
pub struct Report<'a> {
    /// `F_MTC` (N) at the start of the step: the tension an engine applies over it.
    pub f_mtc: Option<&'a mut [f64]>,
    /// The union of the model [`Flags`](crate::contraction::Flags) of every evaluation in the step.
    pub flags: Option<&'a mut [u8]>,
    /// The [`Limits`] bits of the safeguards that acted.
    pub limits: Option<&'a mut [u8]>,
}

/// A bank call failed for muscle `index`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BankError {
    /// The muscle's position in the bank.
    pub index: usize,
    /// What went wrong.
    pub error: HillError,
}

impl core::fmt::Display for BankError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "muscle {}: {}", self.index, self.error)
    }
}

impl core::error::Error for BankError {}

/// Muscles with their activation dynamics, advanced together (see the module docs).
///
/// ```
/// use hill_core::bank::{Kinematics, MuscleBank, Path, Report, State};
/// use hill_core::{ActivationDynamics, ModelVariant, MuscleParams};
/// let m = MuscleParams::flexor_2014().validate()?;
/// let bank = MuscleBank::new(ModelVariant::Haeufle2014, &[m], &[ActivationDynamics::default()])?;
/// let (mut l_ce, mut act) = ([0.0], [0.0]);
/// let u = [0.5];
/// let kin = Kinematics { l_mtc: &[0.264], dot_l_mtc: &[0.0] };
/// bank.equilibrium(&kin, &u, State { l_ce: &mut l_ce, act: &mut act }, None)?;
/// // Hold the MTC for 2 ms: the muscle stays at its equilibrium.
/// let mut f_mtc = [0.0];
/// let report = Report { f_mtc: Some(&mut f_mtc), ..Report::default() };
/// bank.step(2e-3, &Path::Linear { start: kin }, &u, State { l_ce: &mut l_ce, act: &mut act }, report)?;
/// assert!((l_ce[0] - m.equilibrium_l_ce(0.264, 0.5)?).abs() < 1e-12);
/// assert!((f_mtc[0] - 699.66).abs() < 0.01);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct MuscleBank {
    variant: ModelVariant,
    muscles: Vec<Muscle>,
    activation: Vec<ActivationDynamics>,
    substeps: u32,
}

impl MuscleBank {
    /// Build a bank of `muscles[i]` with activation dynamics `activation[i]`.
    ///
    /// # Errors
    /// [`BankError`] naming the first muscle whose activation constants are invalid, or
    /// muscle 0 with `activation` of the wrong length.
    pub fn new(
        variant: ModelVariant,
        muscles: &[Muscle],
        activation: &[ActivationDynamics],
    ) -> Result<Self, BankError> {
        check_len("activation dynamics per muscle", activation.len(), muscles.len())?;
        for (index, a) in activation.iter().enumerate() {
            a.validate().map_err(|error| BankError { index, error })?;
        }
        Ok(MuscleBank {
            variant,
            muscles: muscles.to_vec(),
            activation: activation.to_vec(),
            substeps: DEFAULT_SUBSTEPS,
        })
    }

    /// Return the bank with `n` sub-steps per engine step (1 to 64).
    ///
    /// # Errors
    /// [`HillError::InvalidParameter`] naming `substeps` outside `[1, 64]`.
    pub fn with_substeps(mut self, n: u32) -> Result<Self, HillError> {
        HillError::check_parameter("substeps", n as f64, Allowed::Closed(1.0, 64.0))?;
        self.substeps = n;
        Ok(self)
    }

    /// Return the number of muscles.
    pub fn len(&self) -> usize {
        self.muscles.len()
    }

    /// Return whether the bank has no muscle.
    pub fn is_empty(&self) -> bool {
        self.muscles.is_empty()
    }

    /// Return the model variant.
    pub fn variant(&self) -> ModelVariant {
        self.variant
    }

    /// Return the sub-steps per engine step.
    pub fn substeps(&self) -> u32 {
        self.substeps
    }

    /// Return muscle `i` and its activation dynamics.
    ///
    /// # Panics
    /// If `i` is out of range.
    pub fn muscle(&self, i: usize) -> (&Muscle, &ActivationDynamics) {
        (&self.muscles[i], &self.activation[i])
    }

    /// Set every `l_CE` to the static equilibrium (paper section 2.6) at the MTC length
    /// `kin.l_mtc` for the activity the muscle sees now: `u` itself without activation
    /// dynamics, the activity of the current activation state `state.act` with them.
    ///
    /// Where no equilibrium exists (the MTC is shorter than the slack tendon), `l_CE` is
    /// set to `min(l_CE,opt, l_MTC/2)` and [`Limits::NO_EQUILIBRIUM`] is reported.
    ///
    /// # Errors
    /// [`BankError`] naming the first muscle with an invalid input (non-finite or
    /// non-positive `l_MTC`, `u` or `act` out of range, …).
    pub fn equilibrium(
        &self,
        kin: &Kinematics<'_>,
        u: &[f64],
        state: State<'_>,
        limits: Option<&mut [u8]>,
    ) -> Result<(), BankError> {
        let n = self.len();
        check_lens(&[("l_MTC", kin.l_mtc.len()), ("dot_l_MTC", kin.dot_l_mtc.len())], n)?;
        self.check_state(u, &state)?;
        let mut limits = limits;
        if let Some(l) = limits.as_deref() {
            check_len("limits", l.len(), n)?;
        }
        for i in 0..n {
            let at = |error| BankError { index: i, error };
            let (m, a) = (&self.muscles[i], &self.activation[i]);
            let l_mtc =
                HillError::check_input("l_MTC", kin.l_mtc[i], Allowed::Above(0.0)).map_err(at)?;
            self.check_drive(i, u[i], state.act[i]).map_err(at)?;
            let (l_ce, lim) = match a.equilibrium_l_ce(m, l_mtc, u[i], state.act[i]) {
                Ok(l_ce) => (l_ce, Limits::NONE),
                Err(HillError::NoEquilibrium { .. }) if l_mtc <= m.params().l_see0 => {
                    (m.params().l_ce_opt.min(0.5 * l_mtc), Limits::NO_EQUILIBRIUM)
                }
                Err(error) => return Err(at(error)),
            };
            state.l_ce[i] = l_ce;
            if let Some(l) = limits.as_deref_mut() {
                l[i] = lim.bits();
            }
        }
        Ok(())
    }

    /// Evaluate every muscle at its current state and kinematics: `out[i].f_mtc` (N) is
    /// the tension the engine applies.
    ///
    /// # Errors
    /// [`BankError`] naming the first muscle whose state or input is invalid.
    pub fn evaluate(
        &self,
        kin: &Kinematics<'_>,
        u: &[f64],
        l_ce: &[f64],
        act: &[f64],
        out: &mut [MtcOutput],
    ) -> Result<(), BankError> {
        let lens = [
            ("l_MTC", kin.l_mtc.len()),
            ("dot_l_MTC", kin.dot_l_mtc.len()),
            ("u", u.len()),
            ("l_CE", l_ce.len()),
            ("act", act.len()),
            ("outputs", out.len()),
        ];
        check_lens(&lens, self.len())?;
        for i in 0..self.len() {
            let at = |error| BankError { index: i, error };
            self.check_drive(i, u[i], act[i]).map_err(at)?;
            let input =
                self.input(i, l_ce[i], kin.l_mtc[i], kin.dot_l_mtc[i], u[i], act[i]).map_err(at)?;
            out[i] = self.muscles[i].evaluate(self.variant, &input).map_err(at)?;
        }
        Ok(())
    }

    /// Advance every muscle over one engine step of `dt` seconds along `path` under
    /// stimulation `u[i]` (held over the step; the activity itself without activation
    /// dynamics).
    ///
    /// # Errors
    /// [`BankError`] naming the first muscle with an invalid input (`dt ≤ 0`,
    /// non-finite path, `u` out of range, a state outside the domain at the start);
    /// the muscles before it have advanced.
    pub fn step(
        &self,
        dt: f64,
        path: &Path<'_>,
        u: &[f64],
        state: State<'_>,
        report: Report<'_>,
    ) -> Result<(), BankError> {
        self.step_at(crate::batch::Level::detect(), dt, path, u, state, report)
    }

    /// [`Self::step`] on a forced instruction set (for tests and benches; an unavailable
    /// level runs the best available one below it).
    ///
    /// # Errors
    /// As [`Self::step`].
    #[doc(hidden)]
    pub fn step_at(
        &self,
        level: crate::batch::Level,
        dt: f64,
        path: &Path<'_>,
        u: &[f64],
        state: State<'_>,
        report: Report<'_>,
    ) -> Result<(), BankError> {
        let n = self.len();
        HillError::check_input("dt", dt, Allowed::Above(0.0))
            .map_err(|error| BankError { index: 0, error })?;
        check_lens(&path.columns(), n)?;
        self.check_state(u, &state)?;
        let Report { f_mtc, flags, limits } = report;
        let lens = [
            ("f_mtc", f_mtc.as_deref().map_or(n, <[f64]>::len)),
            ("flags", flags.as_deref().map_or(n, <[u8]>::len)),
            ("limits", limits.as_deref().map_or(n, <[u8]>::len)),
        ];
        check_lens(&lens, n)?;
        for (i, (&u, &act)) in u.iter().zip(state.act.iter()).enumerate() {
            let at = |error| BankError { index: i, error };
            check_path(&path.segment(i, dt)).map_err(at)?;
            self.check_drive(i, u, act).map_err(at)?;
        }
        let report = Report { f_mtc, flags, limits };
        let op = step::Step { bank: self, dt, path, u, state, report };
        crate::batch::dispatch(level, op)
    }

    /// Check the lengths of the stimulation and state columns.
    fn check_state(&self, u: &[f64], state: &State<'_>) -> Result<(), BankError> {
        let lens = [("u", u.len()), ("l_CE", state.l_ce.len()), ("act", state.act.len())];
        check_lens(&lens, self.len())
    }

    /// Check the stimulation `u` and the activation state `act` of muscle `i`.
    fn check_drive(&self, i: usize, u: f64, act: f64) -> Result<(), HillError> {
        let q_0 = self.muscles[i].params().q_0;
        match self.activation[i].model {
            ActivationModel::None => HillError::check_input("q", u, Allowed::Closed(q_0, 1.0))?,
            _ => {
                HillError::check_input("u", u, Allowed::Closed(0.0, 1.0))?;
                HillError::check_input("act", act, Allowed::Finite)?
            }
        };
        Ok(())
    }

    /// The MTC input of muscle `i`: its activity from `u`, `act` and `l_CE`.
    pub(super) fn input(
        &self,
        i: usize,
        l_ce: f64,
        l_mtc: f64,
        dot_l_mtc: f64,
        u: f64,
        act: f64,
    ) -> Result<MtcInput, HillError> {
        let (m, a) = (&self.muscles[i], &self.activation[i]);
        let q = a.activity(u, act, l_ce, m.params().q_0, m.params().l_ce_opt)?;
        Ok(MtcInput { l_ce, l_mtc, dot_l_mtc, q })
    }
}

/// Check that a path is finite with positive lengths.
fn check_path(p: &PathSegment) -> Result<(), HillError> {
    for l in p.l_mtc {
        HillError::check_input("l_MTC", l, Allowed::Above(0.0))?;
    }
    for v in p.dot_l_mtc {
        HillError::check_input("dot_l_MTC", v, Allowed::Finite)?;
    }
    Ok(())
}

/// Check that every named column has `n` entries.
fn check_lens(columns: &[(&'static str, usize)], n: usize) -> Result<(), BankError> {
    columns.iter().try_for_each(|&(name, len)| check_len(name, len, n))
}

/// Check that a column has `n` entries (a [`BankError`] for muscle 0 otherwise).
fn check_len(name: &'static str, len: usize, n: usize) -> Result<(), BankError> {
    if len == n {
        return Ok(());
    }
    let allowed = Allowed::Closed(n as f64, n as f64);
    let error = HillError::InvalidInput { name, value: len as f64, allowed };
    Err(BankError { index: 0, error })
}
