//! Criterion benches of one MTC evaluation and of the equilibrium solve.
//!
//! Run with `cargo bench -p hill-core --bench core`; CI only builds them.

use criterion::{Criterion, criterion_group, criterion_main};
use hill_core::{ModelVariant, MtcInput, MuscleParams};
use std::hint::black_box;

/// A shortening flexor state (concentric branch) and a lengthening one (eccentric branch).
fn states() -> [(&'static str, MtcInput); 2] {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let l_ce = m.equilibrium_l_ce(0.264, 0.5).unwrap();
    [
        (
            "concentric",
            MtcInput {
                l_ce,
                l_mtc: 0.264,
                dot_l_mtc: -0.3,
                q: 0.5,
            },
        ),
        (
            "eccentric",
            MtcInput {
                l_ce,
                l_mtc: 0.264,
                dot_l_mtc: 0.3,
                q: 0.5,
            },
        ),
    ]
}

fn evaluate(c: &mut Criterion) {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let mut group = c.benchmark_group("evaluate");
    for variant in ModelVariant::ALL {
        for (name, input) in states() {
            group.bench_function(format!("{}/{name}", variant.name()), |b| {
                b.iter(|| m.evaluate(black_box(variant), black_box(&input)))
            });
        }
    }
    group.finish();
}

fn equilibrium(c: &mut Criterion) {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    c.bench_function("equilibrium_l_ce", |b| {
        b.iter(|| m.equilibrium_l_ce(black_box(0.264), black_box(0.5)))
    });
}

criterion_group!(benches, evaluate, equilibrium);
criterion_main!(benches);
