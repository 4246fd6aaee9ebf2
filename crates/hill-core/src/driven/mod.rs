//! Driven simulations: one MTC driven by a sampled length
//! `l_MTC(t)` and stimulation `u(t)`, with activation dynamics, element powers and
//! the metabolic energy model integrated as extra states.
//!
//! Both inputs are linearly interpolated between their samples; `l̇_MTC` is the slope
//! of the interpolant and `u` is saturated to `[q_0, 1]` sample by sample (so the
//! interpolant stays piecewise linear). The state is
//!
//! ```text
//! y = [l_CE, a, H_AM, H_SL, W_CE, W_MTC, D_SDE]
//! l_CE' = l̇_CE (Eq. 19),  a' = activation rate,  H_AM' / H_SL' = heat rates (W/kg),
//! W_CE' = P_CE,  W_MTC' = P_MTC,  D_SDE' = P_SDE (W)
//! ```
//!
//! **Sample handling.** The inputs have a kink at every sample (a jump of `l̇_MTC`
//! and `u̇`). Stepping DOPRI5 across a kink spends rejected steps on an error estimate
//! that only measures the kink; instead [`SampleHandling::Intervals`] (the default)
//! integrates sample interval by sample interval with the step-wise
//! [`crate::dopri5::Stepper`]: inside one interval the right-hand side is
//! smooth (the interval's linear pieces, also at its end points), the step is clipped
//! to land on the next sample, and the controller's step proposal is carried over.
//! [`SampleHandling::Continuous`] hands DOPRI5 the whole piecewise-linear input and lets
//! the error control deal with the kinks; it exists to show that the result does not
//! depend on the choice.

pub mod plantarflexion;
mod system;

use core::cell::Cell;

use nalgebra::SVector;

use crate::activation::{FirstOrder, Umberger};
use crate::arm::Tolerances;
use crate::contraction::{Flags, ModelVariant, MtcInput, MtcOutput};
use crate::dopri5::{Options, Stepper};
use crate::energy::{
    ElementPowers, EnergyParams, EnergyTotals, HeatRates, MechanicalWork, MetabolicState,
};
use crate::error::SimulationError;
use crate::error::{Allowed, HillError};
use crate::params::Muscle;
use system::{Continuous, Segment};

/// Errors of a driven simulation: [`SimulationError`] (kept as a name for existing code).
pub type DrivenError = SimulationError;

/// Number of state components.
pub const DIM: usize = 7;

/// Indices into the state vector.
pub mod state {
    /// CE length `l_CE` (m).
    pub const L_CE: usize = 0;
    /// Activation `a` (1).
    pub const ACT: usize = 1;
    /// Activation–maintenance heat `H_AM` (J/kg).
    pub const HEAT_AM: usize = 2;
    /// Shortening–lengthening heat `H_SL` (J/kg).
    pub const HEAT_SL: usize = 3;
    /// CE work `W_CE` (J).
    pub const WORK_CE: usize = 4;
    /// MTC work `W_MTC` (J).
    pub const WORK_MTC: usize = 5;
    /// SDE dissipation `D_SDE` (J).
    pub const DISS_SDE: usize = 6;
}

/// Activation dynamics of a driven simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DrivenActivation {
    /// No dynamics: `q = u(t)`.
    None,
    /// `ȧ = (u − a)/τ`.
    FirstOrder(FirstOrder),
    /// Umberger/He: `ȧ = (u − a)(c₁u + c₂)`.
    Umberger(Umberger),
}

impl DrivenActivation {
    /// Return the name used by front ends (`none`, `first-order`, `umberger`).
    pub const fn name(&self) -> &'static str {
        match self {
            DrivenActivation::None => "none",
            DrivenActivation::FirstOrder(_) => "first-order",
            DrivenActivation::Umberger(_) => "umberger",
        }
    }

    /// Every name accepted by [`Self::from_name`].
    pub const NAMES: [&'static str; 3] = ["none", "first-order", "umberger"];

    /// Return the model named `name` with time constant `tau` (s, first order) or the
    /// constants `umberger`; `None` for an unknown name.
    pub fn from_name(name: &str, tau: f64, umberger: Umberger) -> Option<Self> {
        match name {
            "none" => Some(DrivenActivation::None),
            "first-order" => Some(DrivenActivation::FirstOrder(FirstOrder { tau })),
            "umberger" => Some(DrivenActivation::Umberger(umberger)),
            _ => None,
        }
    }
}

/// How the piecewise-linear inputs are handed to the integrator (see the module text).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SampleHandling {
    /// Integrate sample interval by sample interval (no kink inside a step).
    #[default]
    Intervals,
    /// One integration over the whole input; the error control meets the kinks.
    Continuous,
}

impl SampleHandling {
    /// Return the name used by front ends (`intervals`, `continuous`).
    pub const fn name(self) -> &'static str {
        match self {
            SampleHandling::Intervals => "intervals",
            SampleHandling::Continuous => "continuous",
        }
    }

    /// Parse a name as returned by [`Self::name`].
    pub fn from_name(name: &str) -> Option<Self> {
        [SampleHandling::Intervals, SampleHandling::Continuous]
            .into_iter()
            .find(|h| h.name() == name)
    }
}

/// Sampled inputs: times (s, strictly increasing), `l_MTC` (m) and raw stimulation `u` (1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inputs<'a> {
    /// Sample times (s).
    pub t: &'a [f64],
    /// MTC length at each sample (m).
    pub l_mtc: &'a [f64],
    /// Stimulation at each sample (1), saturated to `[q_0, 1]` before use.
    pub u: &'a [f64],
}

/// Return `l_MTC = l_ref + r φ` (m) for joint angle `angle` (rad), lever arm `lever_arm`
/// (m; negative when a larger angle shortens the MTC) and reference length `l_ref` (m).
pub fn mtc_length_from_angle(l_ref: f64, lever_arm: f64, angle: f64) -> f64 {
    l_ref + lever_arm * angle
}

impl Inputs<'_> {
    /// Check lengths (equal, ≥ 2), times (finite, strictly increasing), `l_MTC > 0` and finite `u`.
    ///
    /// # Errors
    /// [`HillError::InvalidInput`] naming `samples`, `l_MTC samples`, `u samples`, `t`,
    /// `l_MTC` or `u` with the offending value.
    pub fn validate(&self) -> Result<(), HillError> {
        let n = self.t.len();
        HillError::check_input("samples", n as f64, Allowed::AtLeast(2.0))?;
        let len = Allowed::Closed(n as f64, n as f64);
        HillError::check_input("l_MTC samples", self.l_mtc.len() as f64, len)?;
        HillError::check_input("u samples", self.u.len() as f64, len)?;
        HillError::check_input("t", self.t[0], Allowed::Finite)?;
        for w in self.t.windows(2) {
            HillError::check_input("t", w[1], Allowed::Above(w[0]))?;
        }
        for &l in self.l_mtc {
            HillError::check_input("l_MTC", l, Allowed::Above(0.0))?;
        }
        for &u in self.u {
            HillError::check_input("u", u, Allowed::Finite)?;
        }
        Ok(())
    }
}

/// One muscle with its activation and (optional) energy model, ready to be driven.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrivenModel {
    /// The validated muscle.
    pub muscle: Muscle,
    /// The force–velocity variant.
    pub variant: ModelVariant,
    /// The activation dynamics.
    pub activation: DrivenActivation,
    /// The metabolic model; `None` leaves `H_AM = H_SL = 0` (the work states are always integrated).
    pub energy: Option<EnergyParams>,
}

/// Everything recorded at one output time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrivenSample {
    /// Time (s).
    pub t: f64,
    /// MTC length (m) and velocity (m/s) from the interpolant.
    pub l_mtc: f64,
    /// MTC velocity (m/s).
    pub dot_l_mtc: f64,
    /// Saturated stimulation (1).
    pub u: f64,
    /// Activation `a = q` (1).
    pub a: f64,
    /// CE length (m).
    pub l_ce: f64,
    /// The MTC evaluation at this state.
    pub mtc: MtcOutput,
    /// Element powers (W).
    pub powers: ElementPowers,
    /// Heat rates (W/kg).
    pub heat_rates: HeatRates,
    /// Metabolic totals since `t_0` (J/kg).
    pub totals: EnergyTotals,
    /// Mechanical work since `t_0` (J).
    pub work: MechanicalWork,
    /// Energy `E` (J/kg) of the chosen variant (0 without an energy model).
    pub energy: f64,
}

impl DrivenSample {
    /// Names of the real-valued series, in [`DrivenSample::values`] order.
    pub const SERIES: [&'static str; 28] = [
        "t",
        "l_mtc",
        "dot_l_mtc",
        "u",
        "activation",
        "l_ce",
        "dot_l_ce",
        "f_mtc",
        "f_ce",
        "f_pee",
        "f_see",
        "f_sde",
        "f_isom",
        "heat_am",
        "heat_sl",
        "heat",
        "work",
        "energy",
        "p_ce",
        "p_pee",
        "p_see",
        "p_sde",
        "p_mtc",
        "w_ce",
        "w_mtc",
        "d_sde",
        "e_see",
        "e_pee",
    ];

    /// Units of [`Self::SERIES`] as suffixes of file column names (`t_s`, `energy_J_kg`;
    /// empty for dimensionless series).
    pub const UNITS: [&'static str; 28] = [
        "s", "m", "m_s", "", "", "m", "m_s", "N", "N", "N", "N", "N", "", "J_kg", "J_kg", "J_kg",
        "J_kg", "J_kg", "W", "W", "W", "W", "W", "J", "J", "J", "J", "J",
    ];

    /// Return the real-valued quantities in [`Self::SERIES`] order.
    pub fn values(&self) -> [f64; 28] {
        let (m, p, w, e) = (&self.mtc, &self.powers, &self.work, &self.totals);
        [
            self.t,
            self.l_mtc,
            self.dot_l_mtc,
            self.u,
            self.a,
            self.l_ce,
            m.dot_l_ce,
            m.f_mtc,
            m.f_ce,
            m.f_pee,
            m.f_see,
            m.f_sde,
            m.f_isom,
            e.heat_am,
            e.heat_sl,
            e.heat(),
            e.work,
            self.energy,
            p.ce,
            p.pee,
            p.see,
            p.sde,
            p.mtc,
            w.ce,
            w.mtc,
            w.sde,
            w.e_see_end,
            w.e_pee_end,
        ]
    }
}

/// Extremes, flags and cost of a driven run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrivenSummary {
    /// The final sample.
    pub last: DrivenSample,
    /// Union of the flags of every right-hand-side evaluation.
    pub flags: Flags,
    /// Smallest `l_SEE − l_SEE,0` met in any evaluation (m); `≤ 0` means the tendon went slack.
    pub min_see_stretch: f64,
    /// Smallest and largest `l_CE / l_CE,opt` met in any evaluation.
    pub l_ce_rel_range: (f64, f64),
    /// Right-hand-side calls, accepted and rejected steps.
    pub stats: crate::dopri5::Stats,
}

/// What the right-hand side records across evaluations (interior mutability: `rhs` takes `&self`).
#[derive(Debug, Default)]
pub(crate) struct Monitor {
    flags: Cell<u8>,
    min_see_stretch: Cell<f64>,
    l_rel_min: Cell<f64>,
    l_rel_max: Cell<f64>,
}

impl Monitor {
    fn new() -> Self {
        let m = Monitor::default();
        m.min_see_stretch.set(f64::INFINITY);
        m.l_rel_min.set(f64::INFINITY);
        m.l_rel_max.set(f64::NEG_INFINITY);
        m
    }
}

impl DrivenModel {
    /// Return the stimulation seen by the model: `u` saturated to `[q_0, 1]`.
    pub fn saturate(&self, u: f64) -> f64 {
        u.clamp(self.muscle.params().q_0, 1.0)
    }

    /// Check the activation and energy parameters.
    ///
    /// # Errors
    /// The first bad parameter ([`HillError::InvalidParameter`]).
    pub fn validate(&self) -> Result<(), HillError> {
        match self.activation {
            DrivenActivation::None => {}
            DrivenActivation::FirstOrder(f) => f.validate()?,
            DrivenActivation::Umberger(m) => m.validate()?,
        }
        if let Some(e) = self.energy {
            e.validate()?;
        }
        Ok(())
    }

    /// Return the initial state at the first sample: `a(0) = u(0)` (raw, clamped to `[q_0, 1]`
    /// only if outside), `l_CE(0)` from the static equilibrium, all energies zero.
    ///
    /// # Errors
    /// The equilibrium's errors (e.g. a slack tendon).
    pub fn initial_state(&self, inputs: &Inputs<'_>) -> Result<SVector<f64, DIM>, HillError> {
        let a0 = inputs.u[0].clamp(self.muscle.params().q_0, 1.0);
        let q = match self.activation {
            DrivenActivation::None => self.saturate(inputs.u[0]),
            _ => a0,
        };
        let mut y = SVector::<f64, DIM>::zeros();
        y[state::L_CE] = self.muscle.equilibrium_l_ce(inputs.l_mtc[0], q)?;
        y[state::ACT] = q;
        Ok(y)
    }

    /// Evaluate the model at time `t` with interpolated inputs `(l_mtc, dot_l_mtc, u)`,
    /// write `dy` if given, and return the full sample (totals from the state `y`).
    ///
    /// # Errors
    /// The muscle model's errors.
    pub(crate) fn eval(
        &self,
        t: f64,
        (l_mtc, dot_l_mtc, u): (f64, f64, f64),
        a0: f64,
        y: &SVector<f64, DIM>,
        dy: Option<&mut SVector<f64, DIM>>,
        monitor: Option<&Monitor>,
    ) -> Result<DrivenSample, HillError> {
        let p = self.muscle.params();
        let (l_ce, state_a) = (y[state::L_CE], y[state::ACT]);
        let (a, da) = match self.activation {
            DrivenActivation::None => (u, 0.0),
            DrivenActivation::FirstOrder(f) => (f.activity(state_a, p.q_0), f.rate(u, state_a)),
            DrivenActivation::Umberger(m) => (state_a, m.rate(u, state_a)),
        };
        let input = MtcInput { l_ce, l_mtc, dot_l_mtc, q: a };
        let mtc = self.muscle.evaluate(self.variant, &input)?;
        let powers = ElementPowers::new(&input, &mtc);
        let l_ce_rel = l_ce * self.muscle.inv_l_ce_opt();
        let (heat_rates, mass) = match &self.energy {
            Some(e) => {
                let x = MetabolicState {
                    u,
                    a,
                    a0,
                    l_ce_rel,
                    v: mtc.dot_l_ce * self.muscle.inv_l_ce_opt(),
                    f_isom: mtc.f_isom,
                };
                (e.heat_rates(&x), e.mass)
            }
            None => (HeatRates::default(), f64::NAN),
        };
        if let Some(dy) = dy {
            dy[state::L_CE] = mtc.dot_l_ce;
            dy[state::ACT] = da;
            dy[state::HEAT_AM] = heat_rates.activation_maintenance;
            dy[state::HEAT_SL] = heat_rates.shortening_lengthening;
            dy[state::WORK_CE] = powers.ce;
            dy[state::WORK_MTC] = powers.mtc;
            dy[state::DISS_SDE] = powers.sde;
        }
        if let Some(mon) = monitor {
            mon.flags.set(mon.flags.get() | mtc.flags.bits());
            mon.min_see_stretch.set(mon.min_see_stretch.get().min(l_mtc - l_ce - p.l_see0));
            mon.l_rel_min.set(mon.l_rel_min.get().min(l_ce_rel));
            mon.l_rel_max.set(mon.l_rel_max.get().max(l_ce_rel));
        }
        let totals = match self.energy {
            Some(_) => EnergyTotals {
                heat_am: y[state::HEAT_AM],
                heat_sl: y[state::HEAT_SL],
                work: y[state::WORK_CE] / mass,
            },
            None => EnergyTotals::default(),
        };
        let energy = self.energy.map_or(0.0, |e| totals.energy(e.model));
        let work = MechanicalWork {
            ce: y[state::WORK_CE],
            mtc: y[state::WORK_MTC],
            sde: y[state::DISS_SDE],
            ..MechanicalWork::default()
        };
        Ok(DrivenSample {
            t,
            l_mtc,
            dot_l_mtc,
            u,
            a,
            l_ce,
            mtc,
            powers,
            heat_rates,
            totals,
            work,
            energy,
        })
    }

    /// Integrate from the first to the last sample; `observer` sees the state at every
    /// output time: every `every`-th input sample (1 = all) and the last sample.
    ///
    /// `work` in each sample carries the stored energies at the start and at that time,
    /// so [`MechanicalWork::residual`] is the energy balance so far.
    ///
    /// # Errors
    /// [`SimulationError::Setup`] for bad inputs, parameters or tolerances; the integration's
    /// errors with the time at which they happened.
    pub fn simulate(
        &self,
        inputs: &Inputs<'_>,
        tol: Tolerances,
        handling: SampleHandling,
        every: usize,
        observer: &mut dyn FnMut(&DrivenSample),
    ) -> Result<DrivenSummary, DrivenError> {
        inputs.validate()?;
        self.validate()?;
        tol.validate().map_err(HillError::from)?;
        HillError::check_parameter("output every", every as f64, Allowed::AtLeast(1.0))?;
        let y0 = self.initial_state(inputs)?;
        let a0 = inputs.u[0].clamp(self.muscle.params().q_0, 1.0);
        let start = MechanicalWork::start(&self.muscle, y0[state::L_CE], inputs.l_mtc[0]);
        let monitor = Monitor::new();
        let options = Options::new(tol.rtol, tol.atol);
        let n = inputs.t.len();
        let emit = |t: f64, k: usize, y: &SVector<f64, DIM>| -> Result<DrivenSample, HillError> {
            let seg = Segment::new(self, inputs, k.min(n - 2));
            let mut s = self.eval(t, seg.at(t), a0, y, None, None)?;
            s.work.e_see_start = start.e_see_start;
            s.work.e_pee_start = start.e_pee_start;
            s.work.set_end(&self.muscle, s.l_ce, s.l_mtc);
            Ok(s)
        };
        let model_err = |t: f64| move |error| SimulationError::Model { t, error };
        let mut last = emit(inputs.t[0], 0, &y0).map_err(model_err(inputs.t[0]))?;
        observer(&last);
        let stats = match handling {
            SampleHandling::Intervals => {
                let sys = Segment::new(self, inputs, 0).system(self, a0, &monitor);
                let mut st = Stepper::new(sys, inputs.t[0], y0, &options)
                    .map_err(SimulationError::from_solve)?;
                for k in 0..n - 1 {
                    if k > 0 {
                        st.system_mut().segment = Segment::new(self, inputs, k);
                    }
                    st.advance_to(inputs.t[k + 1]).map_err(SimulationError::from_solve)?;
                    if (k + 1) % every == 0 || k + 1 == n - 1 {
                        last = emit(inputs.t[k + 1], k, st.y()).map_err(model_err(st.t()))?;
                        observer(&last);
                    }
                }
                st.stats()
            }
            SampleHandling::Continuous => {
                let sys =
                    Continuous { model: self, inputs, a0, monitor: &monitor, hint: Cell::new(0) };
                let mut st = Stepper::new(sys, inputs.t[0], y0, &options)
                    .map_err(SimulationError::from_solve)?;
                let mut k = 0;
                while k < n - 1 {
                    let next = (k + every).min(n - 1);
                    st.advance_to(inputs.t[next]).map_err(SimulationError::from_solve)?;
                    last = emit(inputs.t[next], next - 1, st.y()).map_err(model_err(st.t()))?;
                    observer(&last);
                    k = next;
                }
                st.stats()
            }
        };
        Ok(DrivenSummary {
            last,
            flags: Flags::from_bits_truncate(monitor.flags.get()),
            min_see_stretch: monitor.min_see_stretch.get(),
            l_ce_rel_range: (monitor.l_rel_min.get(), monitor.l_rel_max.get()),
            stats,
        })
    }
}

/// A driven run with its samples (needs the `alloc` feature).
#[cfg(feature = "alloc")]
#[derive(Debug, Clone, PartialEq)]
pub struct DrivenRun {
    /// Extremes, flags and cost.
    pub summary: DrivenSummary,
    /// The samples at the output times, in time order.
    pub samples: alloc::vec::Vec<DrivenSample>,
}

#[cfg(feature = "alloc")]
impl DrivenModel {
    /// Simulate and collect the samples at every `every`-th input sample (and the last).
    ///
    /// # Errors
    /// As [`DrivenModel::simulate`].
    pub fn run(
        &self,
        inputs: &Inputs<'_>,
        tol: Tolerances,
        handling: SampleHandling,
        every: usize,
    ) -> Result<DrivenRun, DrivenError> {
        let mut samples = alloc::vec::Vec::with_capacity(inputs.t.len() / every.max(1) + 2);
        let summary = self.simulate(inputs, tol, handling, every, &mut |s| samples.push(*s))?;
        Ok(DrivenRun { summary, samples })
    }
}
