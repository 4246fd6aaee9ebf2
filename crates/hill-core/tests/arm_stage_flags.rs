//! Flags met only at Runge–Kutta stages reach the summary.
//!
//! An independent record: the arm's right-hand side (`ArmModel::rhs`) driven by our own
//! `hill_ode::solve` call with the driver's options, recording the flags of both muscles
//! (`ArmModel::muscle_samples`) at every stage state, and separately at every accepted
//! step end. The summary must equal the union over all stages (same step sequence: the
//! same number of rhs calls), and a scenario is chosen where that union holds a flag that
//! no step end has, so collecting flags only at step ends would fail this test.

use core::cell::Cell;

use hill_core::arm::SampleTimes;
use hill_core::dopri5::{Observation, Options, System, solve};
use hill_core::{ArmModel, ArmScenario, Flags, HillError, ModelVariant, Tolerances};
use nalgebra::SVector;

struct Recorder<'a> {
    model: &'a ArmModel,
    flags: Cell<[Flags; 2]>,
    calls: Cell<u64>,
}

impl System<4> for Recorder<'_> {
    type Error = HillError;
    fn rhs(&self, t: f64, y: &SVector<f64, 4>, dy: &mut SVector<f64, 4>) -> Result<(), HillError> {
        self.calls.set(self.calls.get() + 1);
        self.model.rhs(t, y.as_slice(), dy.as_mut_slice())?;
        let [f, e] = self.model.muscle_samples(y.as_slice())?.map(|s| s.mtc.flags);
        let [uf, ue] = self.flags.get();
        self.flags.set([uf | f, ue | e]);
        Ok(())
    }
    fn is_recoverable(&self, error: &HillError) -> bool {
        error.is_recoverable()
    }
}

/// (all stages, accepted step ends, rhs calls) of one run recorded independently.
fn record(model: &ArmModel, tol: Tolerances) -> ([Flags; 2], [Flags; 2], u64) {
    let mut y0 = SVector::<f64, 4>::zeros();
    model.initial_state(y0.as_mut_slice()).unwrap();
    let rec = Recorder { model, flags: Cell::new([Flags::NONE; 2]), calls: Cell::new(0) };
    let mut ends = model.muscle_samples(y0.as_slice()).unwrap().map(|s| s.mtc.flags);
    let options = Options::new(tol.rtol, tol.atol);
    solve(&rec, 0.0, y0, model.arm().t_end, &options, &mut (), |obs| {
        if let Observation::Step(step) = obs {
            let s = model.muscle_samples(step.y_end().as_slice()).unwrap();
            ends = [ends[0] | s[0].mtc.flags, ends[1] | s[1].mtc.flags];
        }
    })
    .unwrap();
    (rec.flags.get(), ends, rec.calls.get())
}

fn scenario(q_ext: f64, v: ModelVariant) -> ArmModel {
    let mut s = ArmScenario::default();
    s.arm.q_ext = q_ext;
    s.model(v).unwrap()
}

#[test]
fn the_summary_holds_the_flags_of_every_stage_and_only_those() {
    // Relaxed extensors (q_ext near q_0): the extensor's tendon goes slack and its CE
    // pushes at some trial stages. In the default scenario no flag is met at all.
    let default = Tolerances::default();
    let coarse = Tolerances { rtol: 1e-3, atol: 1e-6 };
    let cases = [
        (ModelVariant::Haeufle2014, 0.12, default),
        (ModelVariant::Previous, 0.12, default),
        (ModelVariant::Haeufle2014, 0.01, default),
        (ModelVariant::Haeufle2014, 0.002, coarse),
        (ModelVariant::Previous, 0.002, coarse),
    ];
    let mut stage_only = 0;
    for (v, q_ext, tol) in cases {
        let model = scenario(q_ext, v);
        let (stages, ends, calls) = record(&model, tol);
        let sum = model.simulate(tol, SampleTimes::None, &mut |_| {}).unwrap();
        assert_eq!(calls, sum.rhs_evals, "{v:?} q_ext = {q_ext}: the same step sequence");
        assert_eq!([sum.flexor_flags, sum.extensor_flags], stages, "{v:?} q_ext = {q_ext}");
        println!("{v:?} q_ext = {q_ext}: stages {stages:?}, step ends {ends:?}");
        for k in 0..2 {
            assert!(stages[k].contains(ends[k]));
            if stages[k] != ends[k] {
                stage_only += 1;
            }
        }
    }
    // The relaxed-extensor cases meet flags no step end shows (e.g. the previous model at
    // rtol 1e-3: none at any step end, both at trial stages; which trial stages meet them
    // depends on the step sequence to round-off, so the count is a lower bound).
    assert!(stage_only >= 2, "{stage_only}");
}
