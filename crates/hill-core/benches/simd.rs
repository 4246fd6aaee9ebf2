//! Criterion benches of the SIMD batch kernel on 10⁶ mixed states (random over both limbs,
//! PEE slack, every SEE region, both branches; flexor, 2014 model): each dispatch level with
//! 2 outputs (`l̇_CE`, `F_MTC`) and with all nine columns (incl. flags), 1 and 2 threads,
//! the per-state scalar reference loop, and `evaluate_each` over 50 interleaved muscles
//! (against the same states muscle by muscle, and against one muscle).
//!
//! Run with `cargo bench -p hill-core --features parallel --bench simd -- --warm-up-time 1
//! --measurement-time 3`; CI only builds it.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hill_core::batch::{self, Columns, Inputs, Level, Selected};
use hill_core::{ModelVariant, MuscleParams};
use std::hint::black_box;

#[path = "support/workload.rs"]
mod workload;
use workload::{fifty_muscles, interleaved_states, mixed_states, scalar_loop};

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

/// 50 muscles (the flexor scaled in F_max and lengths), state `i` is muscle `i % 50`'s, drawn
/// over that muscle's own domain: interleaved through `evaluate_selected_each`, against the
/// same states muscle by muscle through the single-muscle batch (50 calls on contiguous
/// states: the same work), and against one muscle's batch on its own states.
fn each(c: &mut Criterion) {
    let table = fifty_muscles(MuscleParams::flexor_2014());
    let (cols, which) = interleaved_states(&table, N);
    let v = ModelVariant::Haeufle2014;
    let (mut dot, mut f_mtc) = (vec![0.0; N], vec![0.0; N]);
    // The same states, contiguous per muscle: `ranges[k]` are muscle k's.
    let mut order: Vec<usize> = (0..N).collect();
    order.sort_by_key(|&i| which[i]);
    let sorted: [Vec<f64>; 4] =
        core::array::from_fn(|k| order.iter().map(|&i| cols[k][i]).collect());
    let ranges: Vec<_> = (0..table.len())
        .map(|k| {
            order.partition_point(|&i| which[i] < k as u32)
                ..order.partition_point(|&i| which[i] <= k as u32)
        })
        .collect();
    let own = mixed_states(table[0].params(), N);
    let mut group = c.benchmark_group("simd_each");
    group.throughput(Throughput::Elements(N as u64)).sample_size(10);
    group.bench_function(BenchmarkId::new("interleaved50", 2), |b| {
        b.iter(|| {
            let out = &mut two(&mut dot, &mut f_mtc);
            batch::evaluate_selected_each(&table, &which, v, &inputs(&cols), out)
        })
    });
    group.bench_function(BenchmarkId::new("muscle_by_muscle50", 2), |b| {
        b.iter(|| {
            for (m, r) in table.iter().zip(&ranges) {
                let [l_ce, l_mtc, dot_l_mtc, q] = sorted.each_ref().map(|c| &c[r.clone()]);
                let x = Inputs { l_ce, l_mtc, dot_l_mtc, q };
                let out = &mut two(&mut dot[r.clone()], &mut f_mtc[r.clone()]);
                batch::evaluate_selected(m, v, &x, out).unwrap();
            }
        })
    });
    group.bench_function(BenchmarkId::new("single_muscle_api", 2), |b| {
        b.iter(|| {
            batch::evaluate_selected(&table[0], v, &inputs(&own), &mut two(&mut dot, &mut f_mtc))
        })
    });
    group.finish();
}

criterion_group!(benches, kernel, each);
criterion_main!(benches);
