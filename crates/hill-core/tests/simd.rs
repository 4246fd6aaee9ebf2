//! The SIMD batch kernel against the scalar reference, at every dispatch level this CPU
//! runs (each forced): ≥ 10⁶ random valid states per variant, errors, output selection,
//! per-lane muscles and non-default exponents.

use hill_core::batch::{self, BatchError, Column, Columns, Inputs, Level, Selected};
use hill_core::{
    Branch, Flags, HillError, ModelVariant, MtcInput, MtcOutput, Muscle, MuscleParams,
    force_length, force_velocity, parallel_elastic, serial_elastic,
};

/// The SIMD levels this CPU runs (the scalar level is the reference itself).
fn simd_levels() -> Vec<Level> {
    let levels: Vec<Level> =
        Level::ALL.into_iter().filter(|&l| l != Level::Scalar && l.is_available()).collect();
    assert!(levels.contains(&Level::Portable));
    println!("levels tested: {:?}", levels.iter().map(|l| l.name()).collect::<Vec<_>>());
    levels
}

/// splitmix64: a reproducible uniform stream in [0, 1).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        (z ^ (z >> 31)) as f64 / 2f64.powi(64)
    }
}

/// `n` random states over the physiological domain: both limbs and PEE slack
/// (`l_CE ∈ [0.5, 1.6] l_CE,opt`), every SEE region (`l_SEE ∈ [0.98, 1.1] l_SEE,0`),
/// shortening and lengthening (`|l̇_MTC| ≤ 1.5 m/s`), `q` log-uniform in `[q_0, 1]`.
fn random_states(n: usize, p: &MuscleParams, seed: u64) -> [Vec<f64>; 4] {
    let mut rng = Rng(seed);
    let mut cols = [vec![], vec![], vec![], vec![]];
    for _ in 0..n {
        let l_ce = (0.5 + 1.1 * rng.next()) * p.l_ce_opt;
        cols[0].push(l_ce);
        cols[1].push(l_ce + (0.98 + 0.12 * rng.next()) * p.l_see0);
        cols[2].push(3.0 * rng.next() - 1.5);
        cols[3].push(p.q_0.powf(rng.next()));
    }
    cols
}

/// `random_states` with state `i` drawn over the domain of muscle `which[i]` of `table`.
fn random_states_each(which: &[u32], table: &[Muscle], seed: u64) -> [Vec<f64>; 4] {
    let mut cols = [vec![], vec![], vec![], vec![]];
    for (i, &w) in which.iter().enumerate() {
        let one = random_states(1, table[w as usize].params(), seed ^ (i as u64) << 20);
        for (c, v) in cols.iter_mut().zip(one) {
            c.push(v[0]);
        }
    }
    cols
}

fn inputs(c: &[Vec<f64>; 4]) -> Inputs<'_> {
    Inputs { l_ce: &c[0], l_mtc: &c[1], dot_l_mtc: &c[2], q: &c[3] }
}

fn state(c: &[Vec<f64>; 4], i: usize) -> MtcInput {
    MtcInput { l_ce: c[0][i], l_mtc: c[1][i], dot_l_mtc: c[2][i], q: c[3][i] }
}

/// The concentric root of Eq. 16–19 in textbook form, written out from the paper's
/// equations (Eq. 17–19 with `D_0` of Eq. 18) and the public element functions.
fn concentric_root(m: &Muscle, x: &MtcInput) -> f64 {
    let p = m.params();
    let f_isom = force_length::f_isom(m, x.l_ce);
    let f_pee = parallel_elastic::force(m, x.l_ce);
    let f_see = serial_elastic::force(m, x.l_mtc - x.l_ce);
    let h = force_velocity::concentric(m, x.l_ce, f_isom, x.q);
    let (d, r, lb) = (m.d_se_max(), p.r_se, p.l_ce_opt * h.b_rel);
    let d0 = lb * d * (r + (1.0 - r) * (x.q * f_isom + f_pee / p.f_max));
    let c2 = d * (r - (h.a_rel - f_pee / p.f_max) * (1.0 - r));
    let c1 = -(c2 * x.dot_l_mtc + d0 + f_see - f_pee + p.f_max * h.a_rel);
    let c0 = d0 * x.dot_l_mtc + lb * (f_see - f_pee - p.f_max * x.q * f_isom);
    (-c1 - (c1 * c1 - 4.0 * c2 * c0).max(0.0).sqrt()) / (2.0 * c2)
}

/// Compare a batch row with the scalar output; return whether they differ in more than
/// round-off.
///
/// Every output must agree to 1e-12 relative (to the output, or to its natural scale —
/// `F_max` for forces, `l_CE,opt B_rel,0` for `l̇_CE`, 1 for `F_isom` — where it cancels to
/// near zero): the lane levels fuse multiply-adds and evaluate `e^x` in vector registers, so
/// they are not bit-equal. The forces that go through the hyperbola (`F_CE` and with it
/// `F_SDE`, `F_MTC`) are compared at 1e-12 times their condition number `|L/(L − l̇_CE)|`,
/// `L = l_CE,opt B`: near the pole (the previous model lengthening fast) a round-off in
/// `l̇_CE` is amplified that much in any arithmetic. Branch and flags may differ only where
/// the quantity that decides them is within round-off of its threshold: a concentric root
/// within 1e-12 of zero (both roots valid), a force within round-off of zero, `F_isom` at
/// the out-of-range threshold.
fn check_row(got: &MtcOutput, want: &MtcOutput, m: &Muscle, x: &MtcInput, what: &str) -> bool {
    let p = m.params();
    let v_scale = p.l_ce_opt * p.b_rel0;
    let conc = force_velocity::concentric(m, x.l_ce, want.f_isom, x.q);
    let hill = match want.branch {
        Branch::Concentric => conc,
        Branch::Eccentric => force_velocity::eccentric(m, conc, want.f_isom, x.q),
    };
    let pole = p.l_ce_opt * hill.b_rel;
    let kappa = (pole / (pole - want.dot_l_ce)).abs().max(1.0);
    let rows = [
        (got.dot_l_ce, want.dot_l_ce, v_scale),
        (got.f_mtc, want.f_mtc, kappa * p.f_max),
        (got.f_see, want.f_see, p.f_max),
        (got.f_pee, want.f_pee, p.f_max),
        (got.f_isom, want.f_isom, 1.0),
        (got.f_ce, want.f_ce, kappa * p.f_max),
        (got.f_sde, want.f_sde, kappa * p.f_max),
    ];
    if got.branch != want.branch {
        let root = concentric_root(m, x);
        assert!(root.abs() <= 1e-12, "{what} {x:?}: {got:?} vs {want:?} (root {root:e})");
        return true;
    }
    for (k, (g, w, scale)) in rows.into_iter().enumerate() {
        let tol = 1e-12 * w.abs().max(scale);
        assert!((g - w).abs() <= tol, "{what} {x:?} output {k}: {g:e} vs scalar {w:e}");
    }
    let differ = Flags::from_bits_truncate(got.flags.bits() ^ want.flags.bits());
    if differ.is_empty() {
        return false;
    }
    let near_zero_force = want.f_ce.abs().min(want.f_mtc.abs()) <= 1e-12 * p.f_max;
    let near_threshold = (want.f_isom / Flags::OUT_OF_RANGE_F_ISOM - 1.0).abs() <= 1e-12;
    let allowed = (Flags::NEGATIVE_FORCE, near_zero_force) == (differ, true)
        || (Flags::CE_OUT_OF_RANGE, near_threshold) == (differ, true)
        || concentric_root(m, x).abs() <= 1e-12;
    assert!(allowed, "{what} {x:?}: flags {} vs {}", got.flags, want.flags);
    true
}

#[test]
fn simd_kernel_equals_the_scalar_path_on_a_million_random_states_per_variant() {
    const N: usize = 1_000_003; // not a multiple of 8: the scalar tail runs too
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let cols = random_states(N, m.params(), 11);
    for variant in ModelVariant::ALL {
        let want: Vec<MtcOutput> =
            (0..N).map(|i| m.evaluate(variant, &state(&cols, i)).unwrap()).collect();
        let eccentric = want.iter().filter(|o| o.branch == Branch::Eccentric).count();
        let flagged = want.iter().filter(|o| !o.flags.is_empty()).count();
        for level in simd_levels() {
            let mut out = Columns::new(N);
            let mut sel = Selected::from(out.outputs());
            batch::evaluate_selected_at(level, &m, variant, &inputs(&cols), &mut sel).unwrap();
            let what = format!("{} {}", level.name(), variant.name());
            let near_zero = (0..N)
                .filter(|&i| check_row(&out.row(i), &want[i], &m, &state(&cols, i), &what))
                .count();
            let bit_equal = (0..N).filter(|&i| out.row(i) == want[i]).count();
            println!(
                "{what}: {N} states ({eccentric} eccentric, {flagged} flagged): \
                 {near_zero} branch/flag differences at a threshold, {bit_equal} rows bit-equal"
            );
        }
    }
}

#[test]
fn scalar_level_is_the_reference_bit_for_bit() {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let cols = random_states(10_000, m.params(), 5);
    let mut out = Columns::new(10_000);
    let v = ModelVariant::Haeufle2014;
    let mut sel = Selected::from(out.outputs());
    batch::evaluate_selected_at(Level::Scalar, &m, v, &inputs(&cols), &mut sel).unwrap();
    for i in 0..10_000 {
        assert_eq!(out.row(i), m.evaluate(v, &state(&cols, i)).unwrap());
    }
}

/// `err` is an invalid input `name` at batch state `index`.
fn assert_invalid_input_at(err: &BatchError, index: usize, name: &str, level: Level) {
    let got = match err {
        BatchError::State { index, error: HillError::InvalidInput { name, .. } } => {
            Some((*index, *name))
        }
        _ => None,
    };
    assert_eq!(got, Some((index, name)), "{}: {err}", level.name());
}

#[test]
fn every_level_reports_the_first_bad_state_with_its_value() {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let mut cols = random_states(1000, m.params(), 7);
    // Two bad states in one chunk of 8, a third later: the lowest index is reported.
    cols[3][413] = 1.5;
    cols[0][410] = f64::NAN;
    cols[1][900] = -1.0;
    for level in Level::ALL.into_iter().filter(|l| l.is_available()) {
        let mut out = Columns::new(1000);
        let err = batch::evaluate_selected_at(
            level,
            &m,
            ModelVariant::Haeufle2014,
            &inputs(&cols),
            &mut Selected::from(out.outputs()),
        )
        .unwrap_err();
        assert_invalid_input_at(&err, 410, "l_CE", level);
        assert_eq!(err.to_string(), "state 410: invalid input l_CE = NaN: must be finite and > 0");
        // States before the failing chunk are written.
        let (v, x) = (ModelVariant::Haeufle2014, state(&cols, 3));
        assert!(!check_row(&out.row(3), &m.evaluate(v, &x).unwrap(), &m, &x, level.name()));
    }
}

#[test]
fn only_the_selected_columns_are_written() {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let cols = random_states(1001, m.params(), 3);
    let v = ModelVariant::Haeufle2014;
    for level in simd_levels() {
        let mut full = Columns::new(1001);
        batch::evaluate_selected_at(
            level,
            &m,
            v,
            &inputs(&cols),
            &mut Selected::from(full.outputs()),
        )
        .unwrap();
        let (mut dot, mut f_mtc, mut f_see) =
            (vec![-7.0; 1001], vec![-7.0; 1001], vec![-7.0; 1001]);
        let mut sel =
            Selected { dot_l_ce: Some(&mut dot), f_mtc: Some(&mut f_mtc), ..Default::default() };
        assert!(sel.has(Column::FMtc) && !sel.has(Column::FSee) && !sel.has(Column::Flags));
        batch::evaluate_selected_at(level, &m, v, &inputs(&cols), &mut sel).unwrap();
        assert_eq!(dot, full.real[0], "{}", level.name());
        assert_eq!(f_mtc, full.real[1], "{}", level.name());
        assert!(f_see.iter().all(|&x| x == -7.0));
        // A present column of the wrong length is named.
        let mut short = vec![0u8; 1000];
        let mut sel =
            Selected { f_see: Some(&mut f_see), branch: Some(&mut short), ..Default::default() };
        let err = batch::evaluate_selected_at(level, &m, v, &inputs(&cols), &mut sel).unwrap_err();
        assert_eq!(err, BatchError::LengthMismatch { name: "branch", len: 1000, expected: 1001 });
    }
}

#[test]
fn column_names_round_trip_in_any_case() {
    for c in Column::ALL {
        assert_eq!(Column::from_name(c.name()), Some(c));
        assert_eq!(Column::from_name(&c.name().to_lowercase()), Some(c));
    }
    assert_eq!(Column::from_name("F_mtc"), Some(Column::FMtc));
    assert_eq!(Column::from_name("force"), None);
}

/// Interleaved muscles, some with non-default exponents (`powf` lanes, uniform and mixed
/// within a chunk), through the gathered-parameter kernel.
#[test]
fn per_lane_muscles_and_general_exponents_equal_the_scalar_path() {
    let base = MuscleParams::flexor_2014();
    let table: Vec<Muscle> = [
        base,
        MuscleParams::extensor_2014(),
        MuscleParams { nu_ce_des: 1.7, nu_pee: 2.2, ..base },
        MuscleParams { nu_ce_asc: 2.6, delta_u_see_l: 0.02, ..base },
        MuscleParams { f_max: 900.0, l_ce_opt: 0.05, l_see0: 0.1, delta_f_see0: 360.0, ..base },
    ]
    .iter()
    .map(|p| p.validate().unwrap())
    .collect();
    const N: usize = 40_005;
    // Interleaved (every lane a different muscle), uniform runs of general exponents, and
    // two whole blocks (8192 states each) of one muscle before interleaved states.
    let interleaved: Vec<u32> = (0..N).map(|i| (i % table.len()) as u32).collect();
    let runs: Vec<u32> = (0..N).map(|i| ((i / 64) % table.len()) as u32).collect();
    let blocks: Vec<u32> =
        (0..N).map(|i| if i < 16_384 { 2 } else { (i % table.len()) as u32 }).collect();
    for variant in ModelVariant::ALL {
        for which in [&interleaved, &runs, &blocks] {
            // Each state over its own muscle's domain.
            let cols = random_states_each(which, &table, 9);
            for level in simd_levels() {
                let mut out = Columns::new(N);
                let mut sel = Selected::from(out.outputs());
                batch::evaluate_selected_each_at(
                    level,
                    &table,
                    which,
                    variant,
                    &inputs(&cols),
                    &mut sel,
                )
                .unwrap();
                let what = format!("each {} {}", level.name(), variant.name());
                let near_zero = (0..N)
                    .filter(|&i| {
                        let m = &table[which[i] as usize];
                        let want = m.evaluate(variant, &state(&cols, i)).unwrap();
                        check_row(&out.row(i), &want, m, &state(&cols, i), &what)
                    })
                    .count();
                println!("{what}: {near_zero} branch/flag differences near a zero root");
            }
        }
    }
}

/// Many muscles: the states are grouped per muscle inside a block, so a bad state of a
/// muscle processed late can come first in the batch. The error names the first bad
/// state in batch order, and the states before it are written.
#[test]
fn each_reports_the_first_bad_state_in_batch_order() {
    let base = MuscleParams::flexor_2014();
    let table: Vec<Muscle> = [base, MuscleParams::extensor_2014(), base, base]
        .iter()
        .map(|p| p.validate().unwrap())
        .collect();
    const N: usize = 20_000;
    let mut cols = random_states(N, &base, 17);
    let which: Vec<u32> = (0..N).map(|i| (i % 4) as u32).collect();
    // State 101 is muscle 1's, state 400 muscle 0's (its group is evaluated first), 19_999 in a later block.
    cols[3][400] = -0.5;
    cols[1][101] = f64::INFINITY;
    cols[0][19_999] = 0.0;
    for level in Level::ALL.into_iter().filter(|l| l.is_available()) {
        let mut out = Columns::new(N);
        let err = batch::evaluate_selected_each_at(
            level,
            &table,
            &which,
            ModelVariant::Haeufle2014,
            &inputs(&cols),
            &mut Selected::from(out.outputs()),
        )
        .unwrap_err();
        assert_invalid_input_at(&err, 101, "l_MTC", level);
        let (v, x) = (ModelVariant::Haeufle2014, state(&cols, 42));
        let (m, what) = (&table[which[42] as usize], level.name());
        assert!(!check_row(&out.row(42), &m.evaluate(v, &x).unwrap(), m, &x, what));
    }
}

/// One state per muscle (a simulator's step), a muscle with exactly one chunk, and groups
/// padded to whole chunks: every row equals the scalar path.
#[test]
fn each_with_few_states_per_muscle_equals_the_scalar_path() {
    let base = MuscleParams::flexor_2014();
    let table: Vec<Muscle> = (0..60)
        .map(|k| MuscleParams { f_max: base.f_max * (1.0 + k as f64 / 60.0), ..base })
        .map(|p| p.validate().unwrap())
        .collect();
    let v = ModelVariant::Haeufle2014;
    // 60 states of 60 muscles; then muscle 7 × 8, muscle 3 × 13, the rest once each.
    let step: Vec<u32> = (0..60).collect();
    let mixed: Vec<u32> = (0..60).chain([7; 8]).chain([3; 13]).rev().collect();
    for which in [step, mixed] {
        let cols = random_states(which.len(), &base, which.len() as u64);
        for level in simd_levels() {
            let mut out = Columns::new(which.len());
            let mut sel = Selected::from(out.outputs());
            batch::evaluate_selected_each_at(level, &table, &which, v, &inputs(&cols), &mut sel)
                .unwrap();
            for (i, &w) in which.iter().enumerate() {
                let m = &table[w as usize];
                let want = m.evaluate(v, &state(&cols, i)).unwrap();
                assert!(!check_row(&out.row(i), &want, m, &state(&cols, i), level.name()));
            }
        }
    }
}

/// Far outside the physiological domain (fast stretch, low activity, long CE): outputs,
/// branch and flag bits must match the scalar path lane for lane.
#[test]
fn flags_of_extreme_states_equal_the_scalar_path() {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let p = *m.params();
    let mut rng = Rng(17);
    let mut cols = [vec![], vec![], vec![], vec![]];
    while cols[0].len() < 100_000 {
        let l_ce = (0.2 + 2.3 * rng.next()) * p.l_ce_opt;
        let x = MtcInput {
            l_ce,
            l_mtc: l_ce + (0.9 + 0.4 * rng.next()) * p.l_see0,
            dot_l_mtc: 40.0 * rng.next() - 20.0,
            q: p.q_0.powf(rng.next()),
        };
        // Keep the states the scalar path accepts (the others are error cases).
        if m.evaluate(ModelVariant::Haeufle2014, &x).is_ok() {
            for (c, v) in cols.iter_mut().zip([x.l_ce, x.l_mtc, x.dot_l_mtc, x.q]) {
                c.push(v);
            }
        }
    }
    let v = ModelVariant::Haeufle2014;
    let want: Vec<MtcOutput> =
        (0..100_000).map(|i| m.evaluate(v, &state(&cols, i)).unwrap()).collect();
    let flagged = want.iter().filter(|o| !o.flags.is_empty()).count();
    // The corner cases are measure-zero sets (|C_2| ≤ 1000 ulp of its scale, D < 0): random
    // states rarely hit them; the count is printed, the comparison covers whatever occurs.
    println!("extreme states: {flagged} of 100000 flagged");
    for level in simd_levels() {
        let mut out = Columns::new(100_000);
        let mut sel = Selected::from(out.outputs());
        batch::evaluate_selected_at(level, &m, v, &inputs(&cols), &mut sel).unwrap();
        let near_zero = (0..100_000)
            .filter(|&i| check_row(&out.row(i), &want[i], &m, &state(&cols, i), level.name()))
            .count();
        println!("{}: {near_zero} branch/flag differences near a zero root", level.name());
    }
}

/// Partial columns for `n` states, filled with a sentinel: `[row][input][state]`.
fn partial_columns(n: usize) -> Vec<Vec<Vec<f64>>> {
    vec![vec![vec![-7.0; n]; 4]; 4]
}

/// All four rows of `cols` as [`batch::Partials`].
fn all_partials(cols: &mut [Vec<Vec<f64>>]) -> batch::Partials<'_> {
    let [r0, r1, r2, r3] = cols else { unreachable!("four rows") };
    fn row(r: &mut [Vec<f64>]) -> batch::Row<'_> {
        let [a, b, c, d] = r else { unreachable!("four inputs") };
        [a, b, c, d]
    }
    batch::Partials {
        d_dot_l_ce: Some(row(r0)),
        d_f_mtc: Some(row(r1)),
        d_f_see: Some(row(r2)),
        d_f_ce: Some(row(r3)),
    }
}

/// The batch Jacobian's partials equal the scalar Jacobian's to round-off: each entry to
/// `1e-11` of the largest term of its row scaled to the same units (`|∂y/∂x_k| · x_k`, with
/// `x_k` the input's natural scale). Derivatives of the hyperbola amplify round-off by
/// `κ²` near its pole (see `check_row`), hence a looser bound than for the values.
fn check_partials(got: &[Vec<Vec<f64>>], want: &[[f64; 4]; 4], i: usize, p: &MuscleParams) {
    let x_scale = [p.l_ce_opt, p.l_ce_opt, p.l_ce_opt * p.b_rel0, 1.0];
    for (r, w) in want.iter().enumerate() {
        let size = (0..4).map(|k| (w[k] * x_scale[k]).abs()).fold(0.0, f64::max);
        for k in 0..4 {
            let tol = 1e-11 * size / x_scale[k];
            let g = got[r][k][i];
            assert!((g - w[k]).abs() <= tol, "state {i} row {r} input {k}: {g:e} vs {:e}", w[k]);
        }
    }
}

#[test]
fn batch_jacobian_equals_the_scalar_jacobian_at_every_level() {
    const N: usize = 200_003;
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let p = *m.params();
    let cols = random_states(N, &p, 23);
    for variant in ModelVariant::ALL {
        let want: Vec<_> =
            (0..N).map(|i| m.evaluate_with_jacobian(variant, &state(&cols, i)).unwrap()).collect();
        for level in Level::ALL.into_iter().filter(|l| l.is_available()) {
            let mut out = Columns::new(N);
            let mut d = partial_columns(N);
            batch::evaluate_with_jacobian_at(
                level,
                &m,
                variant,
                &inputs(&cols),
                &mut Selected::from(out.outputs()),
                &mut all_partials(&mut d),
            )
            .unwrap();
            let what = format!("{} {}", level.name(), variant.name());
            let mut at_threshold = 0;
            for (i, (o, jac)) in want.iter().enumerate() {
                if check_row(&out.row(i), o, &m, &state(&cols, i), &what) {
                    at_threshold += 1;
                    continue; // the other branch's slopes
                }
                let rows = [jac.d_dot_l_ce, jac.d_f_mtc, jac.d_f_see, jac.d_f_ce];
                check_partials(&d, &rows, i, &p);
            }
            println!("{what}: {N} states, {at_threshold} at a branch threshold");
        }
    }
}

#[test]
fn batch_jacobian_writes_only_present_columns_and_names_errors() {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let mut cols = random_states(1001, m.params(), 29);
    let v = ModelVariant::Haeufle2014;
    for level in Level::ALL.into_iter().filter(|l| l.is_available()) {
        let (mut dot, mut f_see) = (vec![-7.0; 1001], vec![-7.0; 1001]);
        let mut d = partial_columns(1001);
        let [_, row_mtc, _, _] = d.as_mut_slice() else { unreachable!() };
        let [a, b, c, e] = row_mtc.as_mut_slice() else { unreachable!() };
        let mut partials = batch::Partials { d_f_mtc: Some([a, b, c, e]), ..Default::default() };
        let mut sel = Selected { dot_l_ce: Some(&mut dot), ..Default::default() };
        batch::evaluate_with_jacobian_at(level, &m, v, &inputs(&cols), &mut sel, &mut partials)
            .unwrap();
        for i in [0, 500, 1000] {
            let (o, jac) = m.evaluate_with_jacobian(v, &state(&cols, i)).unwrap();
            assert!((dot[i] - o.dot_l_ce).abs() <= 1e-12 * o.dot_l_ce.abs().max(0.1));
            for (column, w) in d[1].iter().zip(jac.d_f_mtc) {
                assert!((column[i] - w).abs() <= 1e-9 * w.abs().max(1.0), "{}", level.name());
            }
        }
        assert!(f_see.iter().all(|&x| x == -7.0));
        for r in [0, 2, 3] {
            assert!(d[r].iter().flatten().all(|&x| x == -7.0), "row {r} untouched");
        }
        // A short partial column is named.
        let mut short = vec![0.0; 1000];
        let [a, b, c, _] = d[2].as_mut_slice() else { unreachable!() };
        let mut partials =
            batch::Partials { d_f_see: Some([a, b, c, &mut short]), ..Default::default() };
        let mut sel = Selected { f_see: Some(&mut f_see), ..Default::default() };
        let err =
            batch::evaluate_with_jacobian_at(level, &m, v, &inputs(&cols), &mut sel, &mut partials)
                .unwrap_err();
        let want = BatchError::LengthMismatch { name: "d_f_see/d_q", len: 1000, expected: 1001 };
        assert_eq!(err, want, "{}", level.name());
    }
    // The first bad state is named, as by the plain kernel.
    cols[0][410] = f64::NAN;
    cols[3][413] = 1.5;
    for level in Level::ALL.into_iter().filter(|l| l.is_available()) {
        let mut out = Columns::new(1001);
        let mut d = partial_columns(1001);
        let err = batch::evaluate_with_jacobian_at(
            level,
            &m,
            v,
            &inputs(&cols),
            &mut Selected::from(out.outputs()),
            &mut all_partials(&mut d),
        )
        .unwrap_err();
        assert_invalid_input_at(&err, 410, "l_CE", level);
    }
}

#[test]
fn batch_jacobian_each_uses_each_states_muscle() {
    let table = [
        MuscleParams::flexor_2014().validate().unwrap(),
        MuscleParams::extensor_2014().validate().unwrap(),
    ];
    let which: Vec<u32> = (0..777).map(|i| (i * 7 % 3 == 0) as u32).collect();
    let cols = random_states_each(&which, &table, 31);
    let v = ModelVariant::Haeufle2014;
    let mut out = Columns::new(777);
    let mut d = partial_columns(777);
    batch::evaluate_with_jacobian_each(
        &table,
        &which,
        v,
        &inputs(&cols),
        &mut Selected::from(out.outputs()),
        &mut all_partials(&mut d),
    )
    .unwrap();
    for (i, &w) in which.iter().enumerate() {
        let m = &table[w as usize];
        let (o, jac) = m.evaluate_with_jacobian(v, &state(&cols, i)).unwrap();
        if check_row(&out.row(i), &o, m, &state(&cols, i), "each") {
            continue;
        }
        check_partials(&d, &[jac.d_dot_l_ce, jac.d_f_mtc, jac.d_f_see, jac.d_f_ce], i, m.params());
    }
    let bad: Vec<u32> = which.iter().map(|&w| if w == 1 { 2 } else { 0 }).collect();
    let err = batch::evaluate_with_jacobian_each(
        &table,
        &bad,
        v,
        &inputs(&cols),
        &mut Selected::from(out.outputs()),
        &mut all_partials(&mut d),
    );
    assert!(err.is_err());
}
