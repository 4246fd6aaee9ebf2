//! Co-simulation: Haeufle muscles inside a multibody engine that owns the skeleton.
//!
//! The engine (MuJoCo, rapier, …) integrates the bodies with its own fixed step `dt`; the
//! muscles' internal states — the CE length `l_CE` (Eq. 19's `l̇_CE`) and, with activation
//! dynamics, the activation state — are advanced here. One engine step is coupled
//! explicitly (a zero-order hold of the force, like any actuator signal):
//!
//! ```text
//! t:      the engine reads l_MTC(t), l̇_MTC(t);  F_MTC(t) = F(l_CE(t), l_MTC(t), l̇_MTC(t), q(t))
//!         is applied as a constant tension over [t, t + dt]
//! engine: bodies t → t + dt
//! t + dt: the engine reads l_MTC(t+dt), l̇_MTC(t+dt); the muscle ODE
//!             l̇_CE = f(l_CE, l_MTC(s), l̇_MTC(s), q),  act' = rate(u, act)
//!         is integrated over [t, t + dt] by Dormand–Prince 5(4) with the path
//!         l_MTC(s) the cubic Hermite interpolant of the two ends (values and velocities,
//!         so l̇_MTC(s) is its derivative and both ends are matched exactly),
//!         then F_MTC(t + dt) is evaluated for the next engine step.
//! ```
//!
//! The muscle ODE is solved to the stepper's tolerances (default `rtol = 1e-9`,
//! `atol = 1e-12`), so the coupling error is the force hold (first order in `dt`, the
//! same as for any engine actuator whose control is set once per step) plus the path's
//! interpolation error (fourth order in `dt`). Each muscle keeps its own
//! [`Stepper`], whose step-size proposal survives across engine steps.
//!
//! On request ([`CoupledMuscle::with_work`]) each muscle also keeps a ledger of its
//! elements' mechanical work over the steps it advances ([`work`]: 3-point
//! Gauss–Legendre quadrature of the element powers on the dense output of every
//! accepted step of the muscle ODE).

use nalgebra::SVector;

use crate::activation::ActivationDynamics;
use crate::arm::ArmError;
use crate::contraction::{Branch, Flags, ModelVariant, MtcInput, MtcOutput};
use crate::dopri5::{Options, Stepper, System};
use crate::energy::MechanicalWork;
use crate::error::{Allowed, HillError};
use crate::params::Muscle;

pub mod work;

/// Default relative tolerance of the muscle ODE over one engine step.
pub const RTOL: f64 = 1e-9;
/// Default absolute tolerance of the muscle ODE (m for `l_CE`, 1 for the activation state).
pub const ATOL: f64 = 1e-12;

/// The MTC path over one engine step `[t0, t0 + dt]`: cubic Hermite in time through
/// `(l_MTC, l̇_MTC)` at both ends.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathSegment {
    /// Start time `t0` (s).
    pub t0: f64,
    /// Step length `dt` (s, > 0).
    pub dt: f64,
    /// `l_MTC` at the start and the end (m).
    pub l_mtc: [f64; 2],
    /// `l̇_MTC` at the start and the end (m/s).
    pub dot_l_mtc: [f64; 2],
}

impl PathSegment {
    /// A segment that holds `l_mtc` (m) with velocity `dot_l_mtc` (m/s) at `t0` (length 0).
    pub fn point(t0: f64, l_mtc: f64, dot_l_mtc: f64) -> Self {
        PathSegment { t0, dt: 0.0, l_mtc: [l_mtc; 2], dot_l_mtc: [dot_l_mtc; 2] }
    }

    /// Return `(l_MTC, l̇_MTC)` (m, m/s) at time `t`: the Hermite cubic and its derivative.
    ///
    /// ```text
    /// s = (t − t0)/dt,  l(s) = h00 l0 + h10 dt v0 + h01 l1 + h11 dt v1
    /// ```
    #[inline]
    pub fn at(&self, t: f64) -> (f64, f64) {
        let [l0, l1] = self.l_mtc;
        let [v0, v1] = self.dot_l_mtc;
        if self.dt <= 0.0 {
            return (l0 + v0 * (t - self.t0), v0);
        }
        let h = self.dt;
        let s = (t - self.t0) / h;
        let (s2, s3) = (s * s, s * s * s);
        let l = (2.0 * s3 - 3.0 * s2 + 1.0) * l0
            + (s3 - 2.0 * s2 + s) * h * v0
            + (-2.0 * s3 + 3.0 * s2) * l1
            + (s3 - s2) * h * v1;
        let dl = ((6.0 * s2 - 6.0 * s) * (l0 - l1)) / h
            + (3.0 * s2 - 4.0 * s + 1.0) * v0
            + (3.0 * s2 - 2.0 * s) * v1;
        (l, dl)
    }
}

/// The output reported before the first [`CoupledMuscle::reset`]: no force.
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

/// One muscle's ODE over a [`PathSegment`]: state `y = [l_CE (m), activation state (1)]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuscleOde {
    muscle: Muscle,
    variant: ModelVariant,
    activation: ActivationDynamics,
    /// Stimulation `u` (the activity `q` itself without activation dynamics).
    u: f64,
    path: PathSegment,
}

impl MuscleOde {
    /// Evaluate the MTC at time `t` for state `y`: its input (on the path) and output.
    #[inline]
    fn evaluate(&self, t: f64, y: &SVector<f64, 2>) -> Result<(MtcInput, MtcOutput), HillError> {
        let p = self.muscle.params();
        let q = self.activation.activity(self.u, y[1], y[0], p.q_0, p.l_ce_opt)?;
        let (l_mtc, dot_l_mtc) = self.path.at(t);
        let input = MtcInput { l_ce: y[0], l_mtc, dot_l_mtc, q };
        let out = self.muscle.evaluate(self.variant, &input)?;
        Ok((input, out))
    }
}

impl System<2> for MuscleOde {
    type Error = HillError;
    #[inline]
    fn rhs(&self, t: f64, y: &SVector<f64, 2>, dy: &mut SVector<f64, 2>) -> Result<(), HillError> {
        let (_, out) = self.evaluate(t, y)?;
        dy[0] = out.dot_l_ce;
        dy[1] = self.activation.rate(self.u, y[1]);
        Ok(())
    }
}

/// A muscle driven by an engine: its state, the last MTC evaluation and the integrator.
///
/// ```
/// use hill_core::cosim::CoupledMuscle;
/// use hill_core::{ActivationDynamics, ModelVariant, MuscleParams};
/// let m = MuscleParams::flexor_2014().validate()?;
/// let mut c = CoupledMuscle::new(m, ModelVariant::Haeufle2014, ActivationDynamics::default());
/// c.reset(0.0, 0.264, 0.0, 0.5)?; // isometric start: static equilibrium, l̇_CE = 0
/// assert!(c.output().dot_l_ce.abs() < 1e-9);
/// c.advance(1e-4, 0.264, 0.0, 0.5)?; // the engine kept l_MTC fixed
/// assert!((c.l_ce() - m.equilibrium_l_ce(0.264, 0.5)?).abs() < 1e-12);
/// # Ok::<(), hill_core::cosim::CosimError>(())
/// ```
#[derive(Debug, Clone)]
pub struct CoupledMuscle {
    stepper: Option<Stepper<MuscleOde, 2>>,
    ode: MuscleOde,
    options: Options<2>,
    t: f64,
    y: SVector<f64, 2>,
    q: f64,
    out: MtcOutput,
    /// The element-work ledger since the last reset, when tracked.
    work: Option<MechanicalWork>,
}

/// Why a coupled muscle could not be reset or advanced.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum CosimError {
    /// An input (length, velocity, stimulation, `dt`) or a parameter was invalid.
    Setup(HillError),
    /// The muscle model or its integration failed at time `t` (see [`ArmError`]).
    Step(ArmError),
}

impl core::fmt::Display for CosimError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            CosimError::Setup(e) => write!(f, "{e}"),
            CosimError::Step(e) => write!(f, "{e}"),
        }
    }
}

impl core::error::Error for CosimError {}

impl From<HillError> for CosimError {
    fn from(e: HillError) -> Self {
        CosimError::Setup(e)
    }
}

impl CoupledMuscle {
    /// Wrap a validated muscle; call [`Self::reset`] before [`Self::advance`].
    pub fn new(muscle: Muscle, variant: ModelVariant, activation: ActivationDynamics) -> Self {
        let ode = MuscleOde {
            muscle,
            variant,
            activation,
            u: muscle.params().q_0,
            path: PathSegment::point(0.0, 0.0, 0.0),
        };
        CoupledMuscle {
            stepper: None,
            ode,
            options: Options::new(RTOL, ATOL),
            t: 0.0,
            y: SVector::zeros(),
            q: 0.0,
            out: NOT_RESET,
            work: None,
        }
    }

    /// Return this muscle keeping a ledger of its elements' mechanical work from the
    /// next [`Self::reset`] on (see [`Self::work`]; costs three MTC evaluations per
    /// accepted step of the muscle ODE).
    pub fn with_work(mut self) -> Self {
        self.work = Some(MechanicalWork::default());
        self
    }

    /// Return this muscle with the muscle ODE's tolerances set (default [`RTOL`], [`ATOL`]).
    ///
    /// # Errors
    /// [`HillError::InvalidParameter`] naming `rtol`, `atol` or `rtol + atol`.
    pub fn with_tolerances(mut self, rtol: f64, atol: f64) -> Result<Self, HillError> {
        let options = Options::new(rtol, atol);
        if let Err(crate::dopri5::SolveError::InvalidOption { name, value, allowed }) =
            options.validate::<HillError>()
        {
            return Err(HillError::InvalidParameter { name, value, allowed });
        }
        self.options = options;
        Ok(self)
    }

    /// Start at time `t` (s) with MTC length `l_mtc` (m) and velocity `dot_l_mtc` (m/s),
    /// stimulation `u`: the activation state at rest (`q_0`, Hatze `γ = 0`; without
    /// dynamics `u` is the activity) and `l_CE` from the static equilibrium at `l_mtc`.
    ///
    /// # Errors
    /// [`CosimError::Setup`] for non-finite inputs, `u` outside `[q_0, 1]` (without
    /// dynamics) or `[0, 1]`, no static equilibrium, or an MTC evaluation error.
    pub fn reset(&mut self, t: f64, l_mtc: f64, dot_l_mtc: f64, u: f64) -> Result<(), CosimError> {
        self.check_inputs(l_mtc, dot_l_mtc, u)?;
        HillError::check_input("t", t, Allowed::Finite)?;
        let q_0 = self.ode.muscle.params().q_0;
        let act = self.ode.activation.resting(q_0);
        let l_ce = self.ode.activation.equilibrium_l_ce(&self.ode.muscle, l_mtc, u, act)?;
        self.ode.u = u;
        self.ode.path = PathSegment::point(t, l_mtc, dot_l_mtc);
        self.t = t;
        self.y = SVector::<f64, 2>::new(l_ce, act);
        self.stepper = None;
        self.refresh()?;
        if self.work.is_some() {
            self.work = Some(MechanicalWork::start(&self.ode.muscle, l_ce, l_mtc));
        }
        Ok(())
    }

    /// Advance the muscle over the engine step `[t, t + dt]` that ended with MTC length
    /// `l_mtc` (m) and velocity `dot_l_mtc` (m/s), under stimulation `u` held over the
    /// step (the module docs give the scheme); then evaluate the MTC at `t + dt`.
    ///
    /// # Errors
    /// [`CosimError::Setup`] for a bad input or a muscle not [`Self::reset`];
    /// [`CosimError::Step`] when the muscle model rejects a state (e.g. `l_CE ≥ l_MTC`)
    /// or the integration fails, with the time.
    pub fn advance(
        &mut self,
        dt: f64,
        l_mtc: f64,
        dot_l_mtc: f64,
        u: f64,
    ) -> Result<(), CosimError> {
        self.check_inputs(l_mtc, dot_l_mtc, u)?;
        HillError::check_input("dt", dt, Allowed::Above(0.0))?;
        if self.ode.path.l_mtc[1] <= 0.0 {
            return Err(HillError::InvalidInput {
                name: "reset before advance: l_MTC",
                value: self.ode.path.l_mtc[1],
                allowed: Allowed::Above(0.0),
            }
            .into());
        }
        let (l0, v0) = (self.ode.path.l_mtc[1], self.ode.path.dot_l_mtc[1]);
        let path = PathSegment { t0: self.t, dt, l_mtc: [l0, l_mtc], dot_l_mtc: [v0, dot_l_mtc] };
        let t_end = self.t + dt;
        let step = |e| CosimError::Step(ArmError::from_solve(e));
        let mut stepper = match self.stepper.take() {
            Some(mut s) => {
                let ode = s.system_mut();
                ode.path = path;
                ode.u = u;
                s
            }
            None => {
                let ode = MuscleOde { path, u, ..self.ode };
                let options = self.options.with_first_step(dt);
                Stepper::new(ode, self.t, self.y, &options).map_err(step)?
            }
        };
        // The ledger is updated only when the whole engine step succeeds.
        let mut ledger = self.work;
        match ledger.as_mut() {
            Some(ledger) => work::advance_with_work(&mut stepper, t_end, ledger)?,
            None => stepper.advance_to(t_end).map_err(step)?,
        }
        self.work = ledger;
        self.ode = *stepper.system();
        self.t = t_end;
        self.y = *stepper.y();
        self.stepper = Some(stepper);
        if let Some(ledger) = self.work.as_mut() {
            ledger.set_end(&self.ode.muscle, self.y[0], l_mtc);
        }
        self.refresh().map_err(|error| CosimError::Step(ArmError::Model { t: t_end, error }))
    }

    /// Evaluate the MTC at the current time and state.
    fn refresh(&mut self) -> Result<(), HillError> {
        let (input, out) = self.ode.evaluate(self.t, &self.y)?;
        self.q = input.q;
        self.out = out;
        Ok(())
    }

    fn check_inputs(&self, l_mtc: f64, dot_l_mtc: f64, u: f64) -> Result<(), HillError> {
        HillError::check_input("l_MTC", l_mtc, Allowed::Above(0.0))?;
        HillError::check_input("dot_l_MTC", dot_l_mtc, Allowed::Finite)?;
        let lo = match self.ode.activation.model {
            crate::ActivationModel::None => self.ode.muscle.params().q_0,
            _ => 0.0,
        };
        let name = match self.ode.activation.model {
            crate::ActivationModel::None => "q",
            _ => "u",
        };
        HillError::check_input(name, u, Allowed::Closed(lo, 1.0))?;
        Ok(())
    }

    /// Return the time of the state (s).
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Return the CE length (m).
    pub fn l_ce(&self) -> f64 {
        self.y[0]
    }

    /// Return the activation state (the activity `q` itself without dynamics, Hatze's `γ`).
    pub fn activation_state(&self) -> f64 {
        self.y[1]
    }

    /// Return the activity `q` the muscle sees now (1).
    pub fn q(&self) -> f64 {
        self.q
    }

    /// Return the MTC evaluation at the current state: `F_MTC` (N) is the tension to apply
    /// over the next engine step.
    pub fn output(&self) -> &MtcOutput {
        &self.out
    }

    /// Return the muscle.
    pub fn muscle(&self) -> &Muscle {
        &self.ode.muscle
    }

    /// Return the model variant.
    pub fn variant(&self) -> ModelVariant {
        self.ode.variant
    }

    /// Return the mechanical work of the muscle's elements since the last [`Self::reset`]
    /// (J; `W_CE`, `W_MTC`, `D_SDE` and the stored energies, see [`MechanicalWork`]), or
    /// `None` unless built [`Self::with_work`].
    ///
    /// [`MechanicalWork::residual`] is the energy balance
    /// `W_CE − (W_MTC + ΔE_SEE + ΔE_PEE + D_SDE)`: zero up to the muscle ODE's
    /// integration error (the quadrature is exact to degree 5 on each step).
    pub fn work(&self) -> Option<&MechanicalWork> {
        self.work.as_ref()
    }

    /// Return the right-hand-side evaluations spent so far by the muscle ODE.
    pub fn rhs_evals(&self) -> u64 {
        self.stepper.as_ref().map_or(0, |s| s.stats().nfev)
    }
}

/// A failure of muscle `index` in a batch call of [`reset_all`] or [`advance_all`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatchCosimError {
    /// Index of the failing muscle in the batch.
    pub index: usize,
    /// What went wrong.
    pub error: CosimError,
}

impl core::fmt::Display for BatchCosimError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "muscle {}: {}", self.index, self.error)
    }
}

impl core::error::Error for BatchCosimError {}

/// Check that every column has one entry per muscle.
fn check_columns(n: usize, columns: &[&[f64]]) -> Result<(), BatchCosimError> {
    for c in columns {
        if c.len() != n {
            let allowed = Allowed::Closed(n as f64, n as f64);
            let error =
                HillError::InvalidInput { name: "column length", value: c.len() as f64, allowed };
            return Err(BatchCosimError { index: 0, error: error.into() });
        }
    }
    Ok(())
}

/// [`CoupledMuscle::reset`] every muscle `i` with `l_mtc[i]`, `dot_l_mtc[i]`, `u[i]` at `t`.
///
/// # Errors
/// Columns of the wrong length; the first failing muscle's error with its index.
pub fn reset_all(
    muscles: &mut [CoupledMuscle],
    t: f64,
    l_mtc: &[f64],
    dot_l_mtc: &[f64],
    u: &[f64],
) -> Result<(), BatchCosimError> {
    check_columns(muscles.len(), &[l_mtc, dot_l_mtc, u])?;
    for (index, m) in muscles.iter_mut().enumerate() {
        m.reset(t, l_mtc[index], dot_l_mtc[index], u[index])
            .map_err(|error| BatchCosimError { index, error })?;
    }
    Ok(())
}

/// [`CoupledMuscle::advance`] every muscle `i` over `dt` to `l_mtc[i]`, `dot_l_mtc[i]`
/// under `u[i]`, and write its new `F_MTC` (N) to `f_mtc[i]`.
///
/// # Errors
/// Columns of the wrong length; the first failing muscle's error with its index (the
/// muscles before it have advanced).
pub fn advance_all(
    muscles: &mut [CoupledMuscle],
    dt: f64,
    l_mtc: &[f64],
    dot_l_mtc: &[f64],
    u: &[f64],
    f_mtc: &mut [f64],
) -> Result<(), BatchCosimError> {
    check_columns(muscles.len(), &[l_mtc, dot_l_mtc, u, f_mtc])?;
    for (index, m) in muscles.iter_mut().enumerate() {
        m.advance(dt, l_mtc[index], dot_l_mtc[index], u[index])
            .map_err(|error| BatchCosimError { index, error })?;
        f_mtc[index] = m.output().f_mtc;
    }
    Ok(())
}
