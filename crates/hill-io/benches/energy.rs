//! The plantarflexion experiment: 60 s of 4 kHz input, GM muscle, Umberger
//! activation, haeufle2020 energy, DOPRI5 interval by interval at rtol 1e-6.
//!
//! `cargo bench -p hill-io --bench energy -- --warm-up-time 1 --measurement-time 3`

use criterion::{Criterion, criterion_group, criterion_main};
use hill_core::Tolerances;
use hill_core::driven::{Inputs, SampleHandling, plantarflexion};
use hill_core::energy::EnergyModel;
use std::hint::black_box;

fn experiment(c: &mut Criterion) {
    let (t, l, u) = hill_io::signals::plantarflexion_inputs().unwrap();
    let inputs = Inputs { t: &t, l_mtc: &l, u: &u };
    let mut g = c.benchmark_group("plantarflexion");
    g.sample_size(10);
    g.bench_function("load and decompress the 4 kHz signals", |b| {
        b.iter(|| black_box(hill_io::signals::plantarflexion_inputs().unwrap()))
    });
    for model in EnergyModel::ALL {
        let m = plantarflexion::model(model).unwrap();
        g.bench_function(format!("60 s simulation, {}", model.name()), |b| {
            b.iter(|| {
                let s = m.simulate(
                    black_box(&inputs),
                    Tolerances::default(),
                    SampleHandling::Intervals,
                    plantarflexion::OUTPUT_EVERY,
                    &mut |_| {},
                );
                black_box(s.unwrap().last.energy)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, experiment);
criterion_main!(benches);
