//! The SIMD bench's workload as a plain program, for instruction counts (callgrind) and
//! sampling profiles (`perf record`): `reps` passes over `n` mixed states (the states of
//! `benches/simd.rs`: splitmix64 over both limbs, PEE slack, every SEE region, both
//! branches; flexor, 2014 model) at one forced dispatch level.
//!
//! Usage: `simd_profile <scalar|portable|avx2|avx512|loop> <2|9> <n> <reps> [each50]`
//! (`loop`: `Muscle::evaluate` per state, 2 stores; `each50`: `evaluate_selected_each_at`
//! over 50 interleaved muscles, each state drawn over its own muscle's domain). Prints the median and minimum time per state on stderr.

use hill_core::batch::{self, Columns, Inputs, Level, Selected};
use hill_core::{ModelVariant, MuscleParams};

#[path = "../benches/support/workload.rs"]
mod workload;
use workload::{fifty_muscles, interleaved_states, mixed_states, scalar_loop};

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
    let muscles = fifty_muscles(base);
    let (cols, which) =
        if each { interleaved_states(&muscles, n) } else { (mixed_states(&base, n), vec![]) };
    let inputs = Inputs { l_ce: &cols[0], l_mtc: &cols[1], dot_l_mtc: &cols[2], q: &cols[3] };
    let v = ModelVariant::Haeufle2014;
    let (mut dot, mut f_mtc) = (vec![0.0; n], vec![0.0; n]);
    let mut all = Columns::new(n);
    let mut sum = 0.0;
    let mut times = Vec::with_capacity(reps);
    for _ in 0..reps {
        let start = std::time::Instant::now();
        if level == "loop" {
            scalar_loop(&m, v, &cols, &mut dot, &mut f_mtc);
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
        times.push(start.elapsed().as_secs_f64());
        sum += dot[n / 2] + f_mtc[n / 3];
    }
    times.sort_by(f64::total_cmp);
    if let (Some(min), Some(median)) = (times.first(), times.get(reps / 2)) {
        let ns = |t: f64| t * 1e9 / n as f64;
        eprintln!("{level} {outputs}: median {:.1} ns/state, min {:.1}", ns(*median), ns(*min));
    }
    println!("{sum}");
}
