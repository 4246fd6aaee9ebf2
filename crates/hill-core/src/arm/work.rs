//! Mechanical work of both arm muscles along a simulation: the element
//! powers of `energy::mechanical` integrated by 3-point Gauss–Legendre quadrature on the
//! dense output of every accepted step, and the stored energies in closed form at the
//! start and the end. The integration itself is untouched (the step sequence, and so
//! every other result, is the same as without the ledger).

use crate::dopri5::{DenseStep, Tolerances};
use crate::energy::mechanical::GAUSS3;
use crate::energy::{ElementPowers, MechanicalWork};
use crate::error::HillError;

use super::Sample;
use super::driver::SampleTimes;
use super::motion::{ArmModel, MuscleSample};
use super::params::state;
use super::summary::Summary;
use crate::error::SimulationError;

/// The work ledger of both muscles, filled step by step.
pub(super) struct WorkQuadrature<'a> {
    model: &'a ArmModel,
    pub(super) work: [MechanicalWork; 2],
    pub(super) error: Option<(f64, HillError)>,
}

/// Return the element powers of one muscle sample with MTC velocity `−r ω`.
fn powers(s: &MuscleSample, omega: f64) -> ElementPowers {
    let input = crate::contraction::MtcInput {
        l_ce: s.l_ce,
        l_mtc: s.l_mtc,
        dot_l_mtc: -s.lever_arm * omega,
        q: s.q,
    };
    ElementPowers::new(&input, &s.mtc)
}

impl<'a> WorkQuadrature<'a> {
    /// Start the ledger at the initial state `y0`.
    pub(super) fn new(model: &'a ArmModel, y0: &[f64]) -> Result<Self, HillError> {
        let samples = model.muscle_samples(y0)?;
        let mut work = [MechanicalWork::default(); 2];
        for (i, s) in samples.iter().enumerate() {
            work[i] = MechanicalWork::start(&model.muscle(i), s.l_ce, s.l_mtc);
        }
        Ok(WorkQuadrature { model, work, error: None })
    }

    /// Add the quadrature of one accepted step and move the stored energies to its end.
    pub(super) fn step<const N: usize>(&mut self, step: &DenseStep<N>) {
        if self.error.is_some() {
            return;
        }
        let (t0, t1) = (step.t_start(), step.t_end());
        let h = t1 - t0;
        for (x, w) in GAUSS3 {
            let t = t0 + x * h;
            let y = step.eval(t);
            match self.model.muscle_samples(y.as_slice()) {
                Ok(samples) => {
                    for (ledger, s) in self.work.iter_mut().zip(samples.iter()) {
                        ledger.add(w * h, &powers(s, y[state::OMEGA]));
                    }
                }
                Err(e) => {
                    self.error = Some((t, e));
                    return;
                }
            }
        }
        match self.model.muscle_samples(step.y_end().as_slice()) {
            Ok(samples) => {
                for (i, s) in samples.iter().enumerate() {
                    self.work[i].set_end(&self.model.muscle(i), s.l_ce, s.l_mtc);
                }
            }
            Err(e) => self.error = Some((t1, e)),
        }
    }
}

impl ArmModel {
    /// Simulate like [`ArmModel::simulate`] and also return each muscle's mechanical work
    /// (flexor, extensor): `W_CE`, `W_MTC`, `D_SDE` and the stored energies at start and end.
    ///
    /// [`MechanicalWork::residual`] is the energy balance
    /// `W_CE − (W_MTC + ΔE_SEE + ΔE_PEE + D_SDE)`, zero up to the integration error.
    ///
    /// # Errors
    /// As [`ArmModel::simulate`].
    pub fn simulate_with_work(
        &self,
        tol: Tolerances,
        times: SampleTimes<'_>,
        observer: &mut dyn FnMut(&Sample),
    ) -> Result<(Summary, [MechanicalWork; 2]), SimulationError> {
        let mut y0 = [0.0; 6];
        let y0 = &mut y0[..self.dim()];
        self.initial_state(y0)?;
        let mut ledger = WorkQuadrature::new(self, y0)?;
        let summary = self.simulate_observed(tol, times, observer, Some(&mut ledger))?;
        if let Some((t, error)) = ledger.error {
            return Err(SimulationError::Model { t, error });
        }
        Ok((summary, ledger.work))
    }
}

#[cfg(feature = "alloc")]
impl ArmModel {
    /// Simulate like [`ArmModel::run`] (samples at every accepted step, or at `t_eval`) and
    /// also return each muscle's mechanical work, as [`ArmModel::simulate_with_work`].
    ///
    /// # Errors
    /// As [`ArmModel::simulate`].
    pub fn run_with_work(
        &self,
        tol: Tolerances,
        t_eval: Option<&[f64]>,
    ) -> Result<(super::Run, [MechanicalWork; 2]), SimulationError> {
        let mut samples = alloc::vec::Vec::new();
        let times = t_eval.map_or(SampleTimes::Steps, SampleTimes::At);
        let (summary, work) = self.simulate_with_work(tol, times, &mut |s| samples.push(*s))?;
        Ok((super::Run { summary, samples }, work))
    }
}
