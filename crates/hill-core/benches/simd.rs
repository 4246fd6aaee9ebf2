//! Criterion benches of the SIMD batch kernel on 10⁶ mixed states (random over both limbs,
//! PEE slack, every SEE region, both branches; flexor, 2014 model): each dispatch level with
//! 2 outputs (`l̇_CE`, `F_MTC`) and with all nine columns (incl. flags), 1 and 2 threads,
//! the per-state scalar reference loop, and `evaluate_each` over 50 interleaved muscles.
//!
//! Run with `cargo bench -p hill-core --features parallel --bench simd -- --warm-up-time 1
//! --measurement-time 3`; CI only builds it.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hill_core::batch::{self, Columns, Inputs, Level, Selected};
use hill_core::{ModelVariant, MuscleParams};
use std::hint::black_box;

#[path = "support/workload.rs"]
mod workload;
use workload::{fifty_muscles, mixed_states, scalar_loop};

const N: usize = 1_000_000;

fn inputs(c: &[Vec<f64>; 4]) -> Inputs<'_> {
    Inputs { l_ce: &c[0], l_mtc: &c[1], dot_l_mtc: &c[2], q: &c[3] }
}

/// `l̇_CE` and `F_MTC` only.
fn two<'a>(dot: &'a mut [f64], f_mtc: &'a mut [f64]) -> Selected<'a> {
    Selected { dot_l_ce: Some(dot), f_mtc: Some(f_mtc), ..Default::default() }
}

fn kernel(c: &mut Criterion) {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let cols = mixed_states(m.params(), N);
    let v = ModelVariant::Haeufle2014;
    let mut all = Columns::new(N);
    let (mut dot, mut f_mtc) = (vec![0.0; N], vec![0.0; N]);
    let mut group = c.benchmark_group("simd");
    group.throughput(Throughput::Elements(N as u64)).sample_size(10);
    // Today's scalar loop: Muscle::evaluate per state, two outputs stored.
    group.bench_function("scalar_loop/2", |b| {
        b.iter(|| {
            scalar_loop(&m, v, &cols, &mut dot, &mut f_mtc);
        })
    });
    for level in Level::ALL.into_iter().filter(|l| l.is_available()) {
        group.bench_function(BenchmarkId::new(level.name(), 2), |b| {
            b.iter(|| {
                batch::evaluate_selected_at(
                    level,
                    &m,
                    v,
                    &inputs(&cols),
                    &mut two(&mut dot, &mut f_mtc),
                )
            })
        });
        group.bench_function(BenchmarkId::new(level.name(), 9), |b| {
            b.iter(|| {
                let mut out = Selected::from(all.outputs());
                batch::evaluate_selected_at(level, &m, v, &inputs(&cols), &mut out)
            })
        });
    }
    println!("detected level: {}", Level::detect().name());
    for threads in [1, 2] {
        group.bench_function(BenchmarkId::new(format!("threads={threads}"), 2), |b| {
            b.iter(|| {
                batch::evaluate_selected_parallel(
                    &m,
                    v,
                    &inputs(&cols),
                    two(&mut dot, &mut f_mtc),
                    threads,
                )
            })
        });
        group.bench_function(BenchmarkId::new(format!("threads={threads}"), 9), |b| {
            b.iter(|| batch::evaluate_parallel(&m, v, &inputs(&cols), all.outputs(), threads))
        });
    }
    group.finish();
    black_box((&dot, &f_mtc, &all));
}

/// 50 muscles (flexor and extensor scaled in F_max and lengths), state `i` uses muscle `i % 50`.
fn each(c: &mut Criterion) {
    let base = MuscleParams::flexor_2014();
    let table = fifty_muscles(base);
    // Valid for every muscle (l_CE < l_MTC, q in [q_0, 1]); the region of each state varies with it.
    let cols = mixed_states(&base, N);
    let which: Vec<u32> = (0..N as u32).map(|i| i % 50).collect();
    let one: Vec<u32> = vec![0; N];
    let v = ModelVariant::Haeufle2014;
    let (mut dot, mut f_mtc) = (vec![0.0; N], vec![0.0; N]);
    let mut group = c.benchmark_group("simd_each");
    group.throughput(Throughput::Elements(N as u64)).sample_size(10);
    for (name, w) in [("interleaved50", &which), ("one_muscle", &one)] {
        group.bench_function(BenchmarkId::new(name, 2), |b| {
            b.iter(|| {
                batch::evaluate_selected_each(
                    &table,
                    w,
                    v,
                    &inputs(&cols),
                    &mut two(&mut dot, &mut f_mtc),
                )
            })
        });
    }
    group.bench_function(BenchmarkId::new("single_muscle_api", 2), |b| {
        b.iter(|| {
            batch::evaluate_selected(&table[0], v, &inputs(&cols), &mut two(&mut dot, &mut f_mtc))
        })
    });
    group.finish();
}

criterion_group!(benches, kernel, each);
criterion_main!(benches);
