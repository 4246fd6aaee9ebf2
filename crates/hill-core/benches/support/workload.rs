//! The SIMD bench's workload, shared by `benches/simd.rs` and `examples/simd_profile.rs`
//! (included with `#[path]`): random mixed states, a table of 50 muscles and the scalar
//! reference loop.

use hill_core::{ModelVariant, MtcInput, Muscle, MuscleParams};

/// `n` states drawn uniformly (splitmix64) over the physiological domain: `l_CE` in
/// [0.5, 1.6] `l_CE,opt` (both limbs, PEE slack), `l_SEE` in [0.98, 1.10] `l_SEE,0` (every
/// SEE region), `l̇_MTC` in [−1.5, 1.5] m/s (both branches), `q` log-uniform in [`q_0`, 1].
pub fn mixed_states(p: &MuscleParams, n: usize) -> [Vec<f64>; 4] {
    seeded_states(p, n, 0x2014)
}

/// [`mixed_states`] from the stream `seed`.
fn seeded_states(p: &MuscleParams, n: usize, seed: u64) -> [Vec<f64>; 4] {
    let mut s = seed;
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

/// 50 muscles: `base` scaled by 0.8 … 1.2 in `F_max`, `l_CE,opt` and `l_SEE,0`.
pub fn fifty_muscles(base: MuscleParams) -> Vec<Muscle> {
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

/// `n` states of the muscles of `table` interleaved (state `i` is muscle `i % table.len()`'s),
/// each drawn like [`mixed_states`] over its own muscle's domain (its own stream), and the
/// muscle index per state.
pub fn interleaved_states(table: &[Muscle], n: usize) -> ([Vec<f64>; 4], Vec<u32>) {
    let k = table.len();
    let own: Vec<_> =
        table.iter().zip(0..).map(|(m, s)| seeded_states(m.params(), n.div_ceil(k), s)).collect();
    let cols = core::array::from_fn(|c| (0..n).map(|i| own[i % k][c][i / k]).collect());
    (cols, (0..n).map(|i| (i % k) as u32).collect())
}

/// The scalar reference: `Muscle::evaluate` per state of `cols`, `l̇_CE` and `F_MTC` stored.
pub fn scalar_loop(
    m: &Muscle,
    v: ModelVariant,
    cols: &[Vec<f64>; 4],
    dot: &mut [f64],
    f_mtc: &mut [f64],
) {
    for i in 0..dot.len() {
        let x =
            MtcInput { l_ce: cols[0][i], l_mtc: cols[1][i], dot_l_mtc: cols[2][i], q: cols[3][i] };
        let o = m.evaluate(v, &x).expect("valid state");
        dot[i] = o.dot_l_ce;
        f_mtc[i] = o.f_mtc;
    }
}
