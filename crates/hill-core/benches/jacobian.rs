//! Criterion benches: the cost of the exact Jacobian relative to one evaluation.
//!
//! Headline: a mixed workload of 4096 states over both branches and limbs (the states of
//! `benches/core.rs`'s batches), `evaluate` vs `evaluate_with_jacobian` in the same run;
//! then one repeated state per branch (best case), the residual form, and the arm's
//! right-hand side vs its Jacobian; and on lanes, the batch Jacobian (`l̇_CE`, `F_MTC` and
//! their rows) vs the batch evaluation of the same two outputs. Run with
//! `cargo bench -p hill-core --bench jacobian -- --warm-up-time 1 --measurement-time 3`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use hill_core::batch::{self, Inputs, Partials, Selected};
use hill_core::{ArmScenario, ModelVariant, MtcInput, MuscleParams, ResidualInput};
use std::hint::black_box;

/// `n` states spread over both branches and both limbs (as `benches/core.rs`).
fn mixed(n: usize) -> Vec<MtcInput> {
    let p = MuscleParams::flexor_2014();
    (0..n)
        .map(|i| {
            let x = (i as f64 * 0.618_033_988_749_895).fract();
            let l_ce = (0.8 + 0.4 * x) * p.l_ce_opt;
            MtcInput {
                l_ce,
                l_mtc: l_ce + (1.0 + 0.05 * x) * p.l_see0,
                dot_l_mtc: 2.0 * x - 1.0,
                q: 0.05 + 0.9 * x,
            }
        })
        .collect()
}

fn jacobian(c: &mut Criterion) {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let v = ModelVariant::Haeufle2014;
    let states = mixed(4096);
    let mut group = c.benchmark_group("jacobian/mixed4096");
    group.throughput(Throughput::Elements(states.len() as u64));
    group.bench_function("evaluate", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for x in &states {
                s += m.evaluate(v, black_box(x)).map_or(0.0, |o| o.f_mtc);
            }
            s
        })
    });
    group.bench_function("evaluate_with_jacobian", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for x in &states {
                s += m
                    .evaluate_with_jacobian(v, black_box(x))
                    .map_or(0.0, |(o, j)| o.f_mtc + j.d_f_mtc[0]);
            }
            s
        })
    });
    group.bench_function("residual", |b| {
        b.iter(|| {
            let mut s = 0.0;
            for x in &states {
                let r = ResidualInput {
                    l_ce: x.l_ce,
                    dot_l_ce: 0.1 * x.dot_l_mtc,
                    l_mtc: x.l_mtc,
                    dot_l_mtc: x.dot_l_mtc,
                    q: x.q,
                };
                s += m.residual(v, black_box(&r)).map_or(0.0, |r| r.value + r.gradient[1]);
            }
            s
        })
    });
    group.finish();

    lanes(c);

    let l_ce = m.equilibrium_l_ce(0.264, 0.5).unwrap();
    let mut group = c.benchmark_group("jacobian/one_state");
    for (name, dot_l_mtc) in [("concentric", -0.3), ("eccentric", 0.3)] {
        let x = MtcInput { l_ce, l_mtc: 0.264, dot_l_mtc, q: 0.5 };
        group.bench_function(format!("evaluate/{name}"), |b| {
            b.iter(|| m.evaluate(v, black_box(&x)))
        });
        group.bench_function(format!("evaluate_with_jacobian/{name}"), |b| {
            b.iter(|| m.evaluate_with_jacobian(v, black_box(&x)))
        });
    }
    group.finish();

    let arm = ArmScenario::default().model(v).unwrap();
    let mut y = [0.0; 4];
    arm.initial_state(&mut y).unwrap();
    y[1] = 5.0; // moving: both muscles off the branch switch
    let mut group = c.benchmark_group("jacobian/arm");
    group.bench_function("rhs", |b| {
        let mut dy = [0.0; 4];
        b.iter(|| arm.rhs(0.0, black_box(&y), &mut dy))
    });
    group.bench_function("jacobian", |b| {
        let mut jac = [0.0; 16];
        b.iter(|| arm.jacobian(0.0, black_box(&y), &mut jac))
    });
    group.finish();
}

/// The batch kernel (detected level) over 65 536 mixed states: two outputs, then the same
/// two outputs with their Jacobian rows (eight more columns).
fn lanes(c: &mut Criterion) {
    const N: usize = 65_536;
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let v = ModelVariant::Haeufle2014;
    let states = mixed(N);
    let col = |f: fn(&MtcInput) -> f64| states.iter().map(f).collect::<Vec<_>>();
    let (l_ce, l_mtc) = (col(|x| x.l_ce), col(|x| x.l_mtc));
    let (dot_l_mtc, q) = (col(|x| x.dot_l_mtc), col(|x| x.q));
    let inputs = Inputs { l_ce: &l_ce, l_mtc: &l_mtc, dot_l_mtc: &dot_l_mtc, q: &q };
    let (mut dot, mut f_mtc) = (vec![0.0; N], vec![0.0; N]);
    let mut d = vec![vec![0.0; N]; 8];
    let mut group = c.benchmark_group("jacobian/lanes65536");
    group.throughput(Throughput::Elements(N as u64)).sample_size(20);
    group.bench_function("evaluate/2", |b| {
        b.iter(|| {
            let mut sel = Selected {
                dot_l_ce: Some(&mut dot),
                f_mtc: Some(&mut f_mtc),
                ..Default::default()
            };
            batch::evaluate_selected(&m, v, black_box(&inputs), &mut sel)
        })
    });
    for level in [batch::Level::detect(), batch::Level::Scalar] {
        group.bench_function(format!("evaluate_with_jacobian/{}/2", level.name()), |b| {
            b.iter(|| {
                let mut sel = Selected {
                    dot_l_ce: Some(&mut dot),
                    f_mtc: Some(&mut f_mtc),
                    ..Default::default()
                };
                let [a0, a1, a2, a3, b0, b1, b2, b3] = d.as_mut_slice() else { unreachable!() };
                let mut partials = Partials {
                    d_dot_l_ce: Some([a0, a1, a2, a3]),
                    d_f_mtc: Some([b0, b1, b2, b3]),
                    ..Default::default()
                };
                batch::evaluate_with_jacobian_at(
                    level,
                    &m,
                    v,
                    black_box(&inputs),
                    &mut sel,
                    &mut partials,
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, jacobian);
criterion_main!(benches);
