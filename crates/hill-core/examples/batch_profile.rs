//! Evaluate a batch of `n` states spread over the physiological domain `reps` times
//! (for profiling the batch path with callgrind or perf).
//!
//! Usage: `batch_profile <n> <reps>`.

use hill_core::batch::{self, Inputs, Outputs};
use hill_core::{ModelVariant, MuscleParams};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let reps: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let m = MuscleParams::flexor_2014().validate().expect("preset is valid");
    let p = *m.params();
    let (mut l_ce, mut l_mtc, mut v, mut q) = (vec![], vec![], vec![], vec![]);
    for i in 0..n {
        let x = (i as f64 * 0.618_033_988_749_895).fract();
        let y = (i as f64 * 0.414_213_562_373_095).fract();
        l_ce.push((0.7 + 0.6 * x) * p.l_ce_opt);
        l_mtc.push(l_ce[i] + (0.99 + 0.08 * y) * p.l_see0);
        v.push(2.0 * y - 1.0);
        q.push(0.01 + 0.99 * x * y);
    }
    let mut f = vec![vec![0.0; n]; 7];
    let mut b = vec![vec![0u8; n]; 2];
    let mut sum = 0.0;
    for _ in 0..reps {
        let [dot_l_ce, f_mtc, f_see, f_pee, f_isom, f_ce, f_sde] = &mut f[..] else {
            unreachable!()
        };
        let [branch, flags] = &mut b[..] else { unreachable!() };
        let inputs = Inputs { l_ce: &l_ce, l_mtc: &l_mtc, dot_l_mtc: &v, q: &q };
        let mut out = Outputs { dot_l_ce, f_mtc, f_see, f_pee, f_isom, f_ce, f_sde, branch, flags };
        batch::evaluate(&m, ModelVariant::Haeufle2014, &inputs, &mut out).expect("valid states");
        sum += out.f_mtc[n / 2];
    }
    println!("{sum}");
}
