//! Run the arm scenario `n` times (for profiling with callgrind or perf).
//!
//! Usage: `arm_profile <haeufle2014|previous> <n>`.

use hill_core::arm::SampleTimes;
use hill_core::{ArmScenario, ModelVariant, Tolerances};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let variant = args.get(1).and_then(|s| ModelVariant::from_name(s)).unwrap_or_default();
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let model = ArmScenario::default().model(variant).expect("default scenario is valid");
    let mut evals = 0;
    for _ in 0..n {
        let s =
            model.simulate(Tolerances::default(), SampleTimes::None, &mut |_| {}).expect("runs");
        evals += s.rhs_evals;
    }
    println!("{evals}");
}
