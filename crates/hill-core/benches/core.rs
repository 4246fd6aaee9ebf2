//! Criterion benches: one MTC evaluation, batches, the equilibrium solve and the arm scenario.
//!
//! Run with `cargo bench -p hill-core --features parallel --bench core`; CI only builds them.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hill_core::arm::SampleTimes;
use hill_core::batch::{self, Columns, Inputs, Outputs};
use hill_core::{ArmScenario, ModelVariant, MtcInput, MuscleParams, Tolerances};
use std::hint::black_box;

/// A shortening flexor state (concentric branch) and a lengthening one (eccentric branch).
fn states() -> [(&'static str, MtcInput); 2] {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let l_ce = m.equilibrium_l_ce(0.264, 0.5).unwrap();
    [
        ("concentric", MtcInput { l_ce, l_mtc: 0.264, dot_l_mtc: -0.3, q: 0.5 }),
        ("eccentric", MtcInput { l_ce, l_mtc: 0.264, dot_l_mtc: 0.3, q: 0.5 }),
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

/// Structure-of-arrays columns for `n` states spread over both branches.
struct Batch {
    input: [Vec<f64>; 4],
    out: Columns,
}

impl Batch {
    fn new(n: usize) -> Self {
        let p = MuscleParams::flexor_2014();
        let mut input = [vec![], vec![], vec![], vec![]];
        for i in 0..n {
            let x = (i as f64 * 0.618_033_988_749_895).fract();
            let l_ce = (0.8 + 0.4 * x) * p.l_ce_opt;
            input[0].push(l_ce);
            input[1].push(l_ce + (1.0 + 0.05 * x) * p.l_see0);
            input[2].push(2.0 * x - 1.0);
            input[3].push(0.05 + 0.9 * x);
        }
        Batch { input, out: Columns::new(n) }
    }

    fn split(&mut self) -> (Inputs<'_>, Outputs<'_>) {
        let [l_ce, l_mtc, dot_l_mtc, q] = &self.input;
        (Inputs { l_ce, l_mtc, dot_l_mtc, q }, self.out.outputs())
    }
}

fn batches(c: &mut Criterion) {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let mut group = c.benchmark_group("batch");
    for n in [1_000usize, 1_000_000] {
        let mut data = Batch::new(n);
        group.throughput(Throughput::Elements(n as u64));
        if n > 1000 {
            group.sample_size(10);
        }
        group.bench_with_input(BenchmarkId::new("threads=1", n), &n, |b, _| {
            b.iter(|| {
                let (input, mut out) = data.split();
                batch::evaluate(&m, ModelVariant::Haeufle2014, &input, &mut out)
            })
        });
        #[cfg(feature = "parallel")]
        group.bench_with_input(BenchmarkId::new("threads=2", n), &n, |b, _| {
            b.iter(|| {
                let (input, out) = data.split();
                batch::evaluate_parallel(&m, ModelVariant::Haeufle2014, &input, out, 2)
            })
        });
    }
    group.finish();
}

fn equilibrium(c: &mut Criterion) {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    c.bench_function("equilibrium_l_ce", |b| {
        b.iter(|| m.equilibrium_l_ce(black_box(0.264), black_box(0.5)))
    });
}

fn arm(c: &mut Criterion) {
    let mut group = c.benchmark_group("arm");
    for variant in ModelVariant::ALL {
        let model = ArmScenario::default().model(variant).unwrap();
        group.bench_function(variant.name(), |b| {
            b.iter(|| {
                model.simulate(black_box(Tolerances::default()), SampleTimes::None, &mut |_| {})
            })
        });
    }
    group.finish();
}

criterion_group!(benches, evaluate, batches, equilibrium, arm);
criterion_main!(benches);
