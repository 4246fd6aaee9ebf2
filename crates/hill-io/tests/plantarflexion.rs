//! The plantarflexion experiment of Haeufle et al. (2020) on the shipped data
//! (docs/reference/plantarflexion.md): insensitive to the solver tolerance and to the sample
//! handling, no flags, a taut tendon, only the `l_CE < l_CE,opt` heat branch, and the mechanical
//! energy balance.
//!
//! `cargo test` builds without optimisation, where the full 60 s take minutes per run, so
//! these tests use the first 6 s (two contraction cycles beyond the first measurement).
//! The same checks over the full 60 s run on the release build in
//! `python/tests/test_plantarflexion.py`.

use hill_core::Tolerances;
use hill_core::driven::{DrivenRun, Inputs, SampleHandling, plantarflexion};
use hill_core::energy::EnergyModel;

/// Samples in the first 6 s at 4 kHz.
const N: usize = 6 * 4000 + 1;

fn run(model: EnergyModel, rtol: f64, handling: SampleHandling) -> DrivenRun {
    let (t, l_mtc, u) = hill_io::signals::plantarflexion_inputs().unwrap();
    let inputs = Inputs { t: &t[..N], l_mtc: &l_mtc[..N], u: &u[..N] };
    let m = plantarflexion::model(model).unwrap();
    let tol = Tolerances { rtol, atol: 1e-3 * rtol };
    m.run(&inputs, tol, handling, plantarflexion::OUTPUT_EVERY).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn haeufle2020_run_is_insensitive_to_tolerance_and_sample_handling() {
    let base = run(EnergyModel::Haeufle2020, 1e-6, SampleHandling::Intervals);
    let fine = run(EnergyModel::Haeufle2020, 1e-8, SampleHandling::Intervals);
    let kinks = run(EnergyModel::Haeufle2020, 1e-6, SampleHandling::Continuous);
    let e = base.summary.last.energy;
    assert!(base.summary.last.t == 6.0 && e > 0.0);
    assert!(rel(e, fine.summary.last.energy) < 1e-3, "{e} vs {}", fine.summary.last.energy);
    assert!(rel(e, kinks.summary.last.energy) < 1e-3, "{e} vs {}", kinks.summary.last.energy);
    // Stepping across the kinks costs rejected steps that the interval-wise stepping avoids.
    assert!(kinks.summary.stats.rejected > base.summary.stats.rejected);
}

#[test]
fn experiment_stays_where_energy_md_says() {
    {
        let model = EnergyModel::Haeufle2020;
        let r = run(model, 1e-6, SampleHandling::Intervals);
        let s = &r.summary;
        assert!(s.flags.is_empty(), "{model:?}: {:?}", s.flags);
        // The tendon never goes slack.
        assert!(s.min_see_stretch > 0.0, "{}", s.min_see_stretch);
        // 0.58 ≤ l_CE/l_CE,opt < 1: only the short-CE heat branch is used.
        let (lo, hi) = s.l_ce_rel_range;
        assert!(lo >= 0.58 && hi < 1.0, "{lo} {hi}");
        // Forces and activations of a submaximal task (docs/reference/plantarflexion.md: peaks ≈
        // 150 N, ≈ 0.3 over 60 s).
        let f_max = r.samples.iter().map(|x| x.mtc.f_mtc).fold(0.0, f64::max);
        let a_max = r.samples.iter().map(|x| x.a).fold(0.0, f64::max);
        assert!(f_max < 160.0 && a_max < 0.32 && f_max > 50.0, "{f_max} {a_max}");
        // Mechanical energy balance along the run.
        let w = s.last.work;
        let scale = w.ce.abs() + w.mtc.abs() + w.sde;
        assert!(w.residual().abs() <= 1e-6 * scale, "{model:?}: {w:?}");
        // Heat and work start at 0, heat only grows (ḣ ≥ 0), E = H + |W|.
        assert_eq!(r.samples[0].energy, 0.0);
        assert!(r.samples.windows(2).all(|p| p[1].totals.heat() >= p[0].totals.heat()));
        let last = s.last.totals;
        let expect = match model {
            EnergyModel::Haeufle2020 => last.heat() + last.work.abs(),
            EnergyModel::Umberger2003 => last.heat() + last.work,
        };
        assert_eq!(s.last.energy, expect);
    }
}

#[test]
fn umberger_units_raise_the_energy_about_threefold() {
    // docs/reference/energy.md#how-haeufle2020-differs-from-umberger-2003: items 1–2 (h_AM, f_FT)
    // together change the energy by a factor of about 3; the umberger2003 variant also has the
    // larger α_ST, so the factor is at least that.
    let h = run(EnergyModel::Haeufle2020, 1e-6, SampleHandling::Intervals).summary.last;
    let u = run(EnergyModel::Umberger2003, 1e-6, SampleHandling::Intervals).summary.last;
    assert!(u.energy > h.energy);
    let ratio = u.totals.heat() / h.totals.heat();
    assert!(ratio > 2.5 && ratio < 5.0, "{ratio}");
    // The work does not depend on the heat model.
    assert!(rel(u.totals.work, h.totals.work) < 1e-9);
}
