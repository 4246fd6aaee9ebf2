//! The SIMD bench's workload as a plain program, for instruction counts (callgrind) and
//! sampling profiles (`perf record`): `reps` passes over `n` mixed states (the states of
//! `benches/simd.rs`: splitmix64 over both limbs, PEE slack, every SEE region, both
//! branches; flexor, 2014 model) at one forced dispatch level.
//!
//! Usage: `simd_profile <scalar|portable|avx2|avx512|loop> <2|9> <n> <reps> [each50]`
//! (`loop`: `Muscle::evaluate` per state, 2 stores; `each50`: `evaluate_selected_each_at`
//! over 50 interleaved muscles).

use hill_core::batch::{self, Columns, Inputs, Level, Selected};
use hill_core::{ModelVariant, MtcInput, Muscle, MuscleParams};

fn mixed_states(p: &MuscleParams, n: usize) -> [Vec<f64>; 4] {
    let mut s = 0x2014_u64;
    let mut next = move || {
        s = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        (z ^ (z >> 31)) as f64 / 2f64.powi(64)
    };
    let mut cols = [vec![], vec![], vec![], vec![]];
    for _ in 0..n {
        let l_ce = (0.5 + 1.1 * next()) * p.l_ce_opt;
        cols[0].push(l_ce);
        cols[1].push(l_ce + (0.98 + 0.12 * next()) * p.l_see0);
        cols[2].push(3.0 * next() - 1.5);
        cols[3].push(p.q_0.powf(next()));
    }
    cols
}

/// 50 muscles scaled in F_max and lengths, as in the bench.
fn table(base: MuscleParams) -> Vec<Muscle> {
    (0..50)
        .map(|k| {
            let s = 0.8 + 0.4 * k as f64 / 49.0;
            let p = MuscleParams {
                f_max: base.f_max * s,
                l_ce_opt: base.l_ce_opt * s,
                l_see0: base.l_see0 * s,
                ..base
            };
            p.validate().expect("scaled preset is valid")
        })
        .collect()
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let arg = |k: usize, d: &str| a.get(k).cloned().unwrap_or_else(|| d.to_owned());
    let level = arg(1, "avx512");
    let outputs: usize = arg(2, "2").parse().expect("2 or 9");
    let n: usize = arg(3, "1000000").parse().expect("n");
    let reps: usize = arg(4, "10").parse().expect("reps");
    let each = arg(5, "") == "each50";
    let base = MuscleParams::flexor_2014();
    let m = base.validate().expect("preset is valid");
    let cols = mixed_states(&base, n);
    let inputs = Inputs { l_ce: &cols[0], l_mtc: &cols[1], dot_l_mtc: &cols[2], q: &cols[3] };
    let v = ModelVariant::Haeufle2014;
    let (mut dot, mut f_mtc) = (vec![0.0; n], vec![0.0; n]);
    let mut all = Columns::new(n);
    let muscles = table(base);
    let which: Vec<u32> = (0..n as u32).map(|i| i % 50).collect();
    let mut sum = 0.0;
    for _ in 0..reps {
        if level == "loop" {
            for i in 0..n {
                let s = MtcInput { l_ce: cols[0][i], l_mtc: cols[1][i], dot_l_mtc: cols[2][i], q: cols[3][i] };
                let o = m.evaluate(v, &s).expect("valid state");
                dot[i] = o.dot_l_ce;
                f_mtc[i] = o.f_mtc;
            }
        } else {
            let lv = Level::ALL.into_iter().find(|l| l.name() == level).expect("level name");
            let mut sel = if outputs == 2 {
                Selected { dot_l_ce: Some(&mut dot), f_mtc: Some(&mut f_mtc), ..Default::default() }
            } else {
                Selected::from(all.outputs())
            };
            if each {
                batch::evaluate_selected_each_at(lv, &muscles, &which, v, &inputs, &mut sel)
            } else {
                batch::evaluate_selected_at(lv, &m, v, &inputs, &mut sel)
            }
            .expect("valid states");
        }
        sum += dot[n / 2] + f_mtc[n / 3];
    }
    println!("{sum}");
}
