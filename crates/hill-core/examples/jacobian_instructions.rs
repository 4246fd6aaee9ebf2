//! Evaluate `n` states with or without the Jacobian for instruction counting under
//! `valgrind --tool=callgrind` (`benches/instructions.sh jacobian` runs it with n = 0 and
//! n = N and divides the difference): the cost of `evaluate_with_jacobian` relative to
//! `evaluate` on the same states, independent of the machine's load.
//!
//! Usage: `jacobian_instructions <evaluate|jacobian> <concentric|eccentric|mixed> <n>`.

use hill_core::{ModelVariant, MtcInput, MuscleParams};
use std::hint::black_box;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let what = args.get(1).map_or("evaluate", |s| s.as_str()).to_owned();
    let mode = args.get(2).map_or("mixed", |s| s.as_str()).to_owned();
    let n: usize = args.get(3).map_or(0, |s| s.parse().unwrap_or(0));
    let p = MuscleParams::flexor_2014();
    let m = p.validate().expect("preset is valid");
    let l_ce = m.equilibrium_l_ce(0.264, 0.5).expect("reference state");
    // The mixed states of benches/core.rs (both branches, both limbs, all SEE regions).
    let states: Vec<MtcInput> = match mode.as_str() {
        "concentric" => vec![MtcInput { l_ce, l_mtc: 0.264, dot_l_mtc: -0.3, q: 0.5 }],
        "eccentric" => vec![MtcInput { l_ce, l_mtc: 0.264, dot_l_mtc: 0.3, q: 0.5 }],
        _ => (0..4096)
            .map(|i| {
                let x = (i as f64 * 0.618_033_988_749_895).fract();
                let l_ce = (0.8 + 0.4 * x) * p.l_ce_opt;
                let l_mtc = l_ce + (1.0 + 0.05 * x) * p.l_see0;
                MtcInput { l_ce, l_mtc, dot_l_mtc: 2.0 * x - 1.0, q: 0.05 + 0.9 * x }
            })
            .collect(),
    };
    let v = ModelVariant::Haeufle2014;
    let mut sum = 0.0;
    for i in 0..n {
        let x = black_box(&states[i % states.len()]);
        sum += if what == "jacobian" {
            m.evaluate_with_jacobian(v, x).map_or(0.0, |(o, j)| o.f_mtc + j.d_f_mtc[0])
        } else {
            m.evaluate(v, x).map_or(0.0, |o| o.f_mtc)
        };
    }
    println!("{sum}");
}
