//! Co-simulation: Haeufle muscles inside a multibody engine that owns the skeleton and
//! measures the muscles after each of its steps (rapier, MuJoCo driven from Python).
//!
//! [`CoupledSet`] keeps the muscles' states and their last evaluation on top of a
//! [`MuscleBank`], the one scheme that advances muscles over engine steps. One engine step
//! is coupled explicitly (a zero-order hold of the force, like any actuator signal):
//!
//! ```text
//! t:      the engine reads l_MTC(t), l̇_MTC(t);  F_MTC(t) = F(l_CE(t), l_MTC(t), l̇_MTC(t), q(t))
//!         is applied as a constant tension over [t, t + dt]
//! engine: bodies t → t + dt
//! t + dt: the engine reads l_MTC(t+dt), l̇_MTC(t+dt); the bank advances l_CE (and the
//!         activation state) over [t, t + dt] along the cubic Hermite path of both ends
//!         ([`Path::Hermite`]), then F_MTC(t + dt) is evaluated for the next engine step.
//! ```
//!
//! The bank's scheme is second order in the step and never leaves the model's domain (see
//! [`crate::bank`]). The MuJoCo actuator plugin uses the same bank from inside the engine's
//! step ([`Path::Linear`]).
//!
//! On request ([`CoupledSet::with_work`]) each muscle also keeps a ledger of its elements'
//! mechanical work ([`work`]).

use alloc::vec;
use alloc::vec::Vec;

use crate::bank::{BankError, Kinematics, MuscleBank, Path, Report, State};
use crate::contraction::{Branch, Flags, MtcOutput};
use crate::energy::MechanicalWork;
use crate::error::{Allowed, HillError};

pub mod work;

pub use crate::bank::PathSegment;

/// The output reported before the first [`CoupledSet::reset`]: no force.
const NOT_RESET: MtcOutput = MtcOutput {
    dot_l_ce: 0.0,
    f_mtc: 0.0,
    f_see: 0.0,
    f_pee: 0.0,
    f_isom: 0.0,
    f_ce: 0.0,
    f_sde: 0.0,
    branch: Branch::Concentric,
    flags: Flags::NONE,
};

/// Muscles driven by an engine: their states, their last evaluation and the bank that
/// advances them.
///
/// ```
/// use hill_core::bank::MuscleBank;
/// use hill_core::cosim::CoupledSet;
/// use hill_core::{ActivationDynamics, ModelVariant, MuscleParams};
/// let m = MuscleParams::flexor_2014().validate()?;
/// let bank = MuscleBank::new(ModelVariant::Haeufle2014, &[m], &[ActivationDynamics::default()])?;
/// let mut c = CoupledSet::new(bank);
/// c.reset(0.0, &[0.264], &[0.0], &[0.5])?; // isometric start: static equilibrium
/// assert!(c.output(0).dot_l_ce.abs() < 1e-9);
/// c.advance(1e-4, &[0.264], &[0.0], &[0.5])?; // the engine kept l_MTC fixed
/// assert!((c.l_ce()[0] - m.equilibrium_l_ce(0.264, 0.5)?).abs() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct CoupledSet {
    bank: MuscleBank,
    t: f64,
    l_ce: Vec<f64>,
    act: Vec<f64>,
    u: Vec<f64>,
    l_mtc: Vec<f64>,
    dot_l_mtc: Vec<f64>,
    q: Vec<f64>,
    out: Vec<MtcOutput>,
    step_flags: Vec<u8>,
    limits: Vec<u8>,
    work: Option<Vec<MechanicalWork>>,
    started: bool,
}

impl CoupledSet {
    /// The muscles of `bank`; call [`Self::reset`] before [`Self::advance`].
    pub fn new(bank: MuscleBank) -> Self {
        let n = bank.len();
        CoupledSet {
            bank,
            t: 0.0,
            l_ce: vec![0.0; n],
            act: vec![0.0; n],
            u: vec![0.0; n],
            l_mtc: vec![0.0; n],
            dot_l_mtc: vec![0.0; n],
            q: vec![0.0; n],
            out: vec![NOT_RESET; n],
            step_flags: vec![0; n],
            limits: vec![0; n],
            work: None,
            started: false,
        }
    }

    /// Return this set keeping a ledger of every muscle's element work from the next
    /// [`Self::reset`] on (see [`work`]; costs one more evaluation per muscle and step).
    pub fn with_work(mut self) -> Self {
        self.work = Some(vec![MechanicalWork::default(); self.bank.len()]);
        self
    }

    /// Start at time `t` (s) with MTC lengths `l_mtc` (m) and velocities `dot_l_mtc` (m/s),
    /// stimulations `u`: every activation state at rest (`q_0`, Hatze `γ = 0`; without
    /// dynamics `u` is the activity) and `l_CE` from the static equilibrium.
    ///
    /// # Errors
    /// [`BankError`] naming the first muscle with an invalid input (non-finite values,
    /// `u` outside `[q_0, 1]` without dynamics or `[0, 1]` with them, a column of the wrong
    /// length) or a failed evaluation.
    pub fn reset(
        &mut self,
        t: f64,
        l_mtc: &[f64],
        dot_l_mtc: &[f64],
        u: &[f64],
    ) -> Result<(), BankError> {
        HillError::check_input("t", t, Allowed::Finite)
            .map_err(|error| BankError { index: 0, error })?;
        for (i, a) in self.act.iter_mut().enumerate() {
            let (m, dynamics) = self.bank.muscle(i);
            *a = dynamics.resting(m.params().q_0);
        }
        let kin = Kinematics { l_mtc, dot_l_mtc };
        let state = State { l_ce: &mut self.l_ce, act: &mut self.act };
        self.bank.equilibrium(&kin, u, state, Some(&mut self.limits))?;
        self.t = t;
        self.started = true;
        self.take_end(l_mtc, dot_l_mtc, u)?;
        self.step_flags.fill(0);
        if let Some(ledgers) = self.work.as_mut() {
            for (i, w) in ledgers.iter_mut().enumerate() {
                *w = MechanicalWork::start(self.bank.muscle(i).0, self.l_ce[i], l_mtc[i]);
            }
        }
        Ok(())
    }

    /// Advance every muscle over the engine step `[t, t + dt]` that ended with MTC lengths
    /// `l_mtc` (m) and velocities `dot_l_mtc` (m/s), under stimulations `u` held over the
    /// step (the module docs give the scheme); then evaluate the muscles at `t + dt`.
    ///
    /// # Errors
    /// [`BankError`] naming the first muscle with an invalid input, or muscle 0 with
    /// `dt ≤ 0` or a set not [`Self::reset`]; the states are unchanged then.
    pub fn advance(
        &mut self,
        dt: f64,
        l_mtc: &[f64],
        dot_l_mtc: &[f64],
        u: &[f64],
    ) -> Result<(), BankError> {
        if !self.started {
            let error = HillError::InvalidInput {
                name: "reset before advance: l_MTC",
                value: 0.0,
                allowed: Allowed::Above(0.0),
            };
            return Err(BankError { index: 0, error });
        }
        let start = Kinematics { l_mtc: &self.l_mtc, dot_l_mtc: &self.dot_l_mtc };
        let end = Kinematics { l_mtc, dot_l_mtc };
        let (mut l_ce, mut act) = (self.l_ce.clone(), self.act.clone());
        let report = Report {
            f_mtc: None,
            flags: Some(&mut self.step_flags),
            limits: Some(&mut self.limits),
        };
        let state = State { l_ce: &mut l_ce, act: &mut act };
        self.bank.step(dt, &Path::Hermite { start, end }, u, state, report)?;
        // The ledger's start of the step: the state at t under the step's stimulation.
        let before = match self.work {
            Some(_) => Some(self.powers_under(u)?),
            None => None,
        };
        (self.l_ce, self.act) = (l_ce, act);
        self.take_end(l_mtc, dot_l_mtc, u)?;
        self.t += dt;
        if let Some(before) = before {
            let after = self.powers();
            if let Some(ledgers) = self.work.as_mut() {
                for (i, w) in ledgers.iter_mut().enumerate() {
                    work::add_step(w, dt, &before[i], &after[i]);
                    w.set_end(self.bank.muscle(i).0, self.l_ce[i], l_mtc[i]);
                }
            }
        }
        Ok(())
    }

    /// Store the kinematics and stimulations of the current instant and evaluate there.
    fn take_end(&mut self, l_mtc: &[f64], dot_l_mtc: &[f64], u: &[f64]) -> Result<(), BankError> {
        let kin = Kinematics { l_mtc, dot_l_mtc };
        self.bank.evaluate(&kin, u, &self.l_ce, &self.act, &mut self.out)?;
        self.l_mtc.copy_from_slice(l_mtc);
        self.dot_l_mtc.copy_from_slice(dot_l_mtc);
        self.u.copy_from_slice(u);
        for (i, q) in self.q.iter_mut().enumerate() {
            *q = self
                .bank
                .input(i, self.l_ce[i], l_mtc[i], dot_l_mtc[i], u[i], self.act[i])
                .map_or(f64::NAN, |x| x.q);
        }
        Ok(())
    }

    /// The element powers of every muscle at the current state under stimulations `u`.
    fn powers_under(&self, u: &[f64]) -> Result<Vec<crate::energy::ElementPowers>, BankError> {
        let kin = Kinematics { l_mtc: &self.l_mtc, dot_l_mtc: &self.dot_l_mtc };
        let mut out = self.out.clone();
        self.bank.evaluate(&kin, u, &self.l_ce, &self.act, &mut out)?;
        (0..self.len())
            .map(|i| {
                let x = self.bank.input(
                    i,
                    self.l_ce[i],
                    self.l_mtc[i],
                    self.dot_l_mtc[i],
                    u[i],
                    self.act[i],
                );
                let x = x.map_err(|error| BankError { index: i, error })?;
                Ok(crate::energy::ElementPowers::new(&x, &out[i]))
            })
            .collect()
    }

    /// The element powers of every muscle at the current instant.
    fn powers(&self) -> Vec<crate::energy::ElementPowers> {
        (0..self.len())
            .map(|i| {
                let input = crate::MtcInput {
                    l_ce: self.l_ce[i],
                    l_mtc: self.l_mtc[i],
                    dot_l_mtc: self.dot_l_mtc[i],
                    q: self.q[i],
                };
                crate::energy::ElementPowers::new(&input, &self.out[i])
            })
            .collect()
    }

    /// Return the number of muscles.
    pub fn len(&self) -> usize {
        self.bank.len()
    }

    /// Return whether the set has no muscle.
    pub fn is_empty(&self) -> bool {
        self.bank.is_empty()
    }

    /// Return the bank.
    pub fn bank(&self) -> &MuscleBank {
        &self.bank
    }

    /// Return the time of the state (s).
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Return the CE lengths (m).
    pub fn l_ce(&self) -> &[f64] {
        &self.l_ce
    }

    /// Return the activation states (the activity `q` itself without dynamics, Hatze's `γ`).
    pub fn activation_state(&self) -> &[f64] {
        &self.act
    }

    /// Return the activities `q` the muscles see now (1).
    pub fn q(&self) -> &[f64] {
        &self.q
    }

    /// Return muscle `i`'s MTC evaluation at the current state: `F_MTC` (N) is the tension
    /// to apply over the next engine step.
    ///
    /// # Panics
    /// If `i` is out of range.
    pub fn output(&self, i: usize) -> &MtcOutput {
        &self.out[i]
    }

    /// Return the [`Flags`] bits met during the last step and at the current state.
    ///
    /// # Panics
    /// If `i` is out of range.
    pub fn flags(&self, i: usize) -> u8 {
        self.step_flags[i] | self.out[i].flags.bits()
    }

    /// Return the [`crate::bank::Limits`] bits of the last step (or reset).
    pub fn limits(&self) -> &[u8] {
        &self.limits
    }

    /// Return muscle `i`'s mechanical work since the last [`Self::reset`] (J, see
    /// [`MechanicalWork`]), or `None` unless built [`Self::with_work`].
    ///
    /// # Panics
    /// If `i` is out of range.
    pub fn work(&self, i: usize) -> Option<&MechanicalWork> {
        self.work.as_ref().map(|w| &w[i])
    }
}
