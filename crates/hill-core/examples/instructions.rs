//! Evaluate `n` states for instruction counting under `valgrind --tool=callgrind`
//! (`benches/instructions.sh` runs it with n = 0 and n = N and divides the difference).
//!
//! Usage: `instructions <concentric|eccentric|previous> <n>`.

use hill_core::{ModelVariant, MtcInput, MuscleParams};
use std::hint::black_box;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (mode, n) = (
        args.get(1).map_or("concentric", |s| s.as_str()),
        args.get(2).map_or(0, |s| s.parse().unwrap_or(0)),
    );
    let m = MuscleParams::flexor_2014().validate().expect("preset is valid");
    let l_ce = m.equilibrium_l_ce(0.264, 0.5).expect("reference state");
    let (variant, v) = match mode {
        "eccentric" => (ModelVariant::Haeufle2014, 0.3),
        "previous" => (ModelVariant::Previous, 0.3),
        _ => (ModelVariant::Haeufle2014, -0.3),
    };
    let input = MtcInput { l_ce, l_mtc: 0.264, dot_l_mtc: v, q: 0.5 };
    let mut sum = 0.0;
    for _ in 0..n {
        sum += m.evaluate(black_box(variant), black_box(&input)).map_or(0.0, |o| o.f_mtc);
    }
    println!("{sum}");
}
