//! Invariants of docs/reference/model.md over the physiological domain, for both variants.

use approx::assert_relative_eq;
use hill_core::{
    Branch, Flags, ModelVariant, MtcInput, Muscle, MuscleParams, force_length, force_velocity,
    serial_elastic,
};
use proptest::prelude::*;

fn muscles() -> [Muscle; 2] {
    [
        MuscleParams::flexor_2014().validate().unwrap(),
        MuscleParams::extensor_2014().validate().unwrap(),
    ]
}

/// A state in the physiological domain: `l_CE ∈ [0.6, 1.4] l_CE,opt`, tendon from slack to
/// the linear region, `|l̇_MTC| ≤ 1.5 m/s`, `q` log-uniform in `[q_0, 1]`.
fn state() -> impl Strategy<Value = (usize, MtcInput)> {
    (0usize..2, 0.6..1.4f64, 0.99..1.08f64, -1.5..1.5f64, -3.0..0.0f64).prop_map(
        |(k, l_rel, see_rel, v, log_q)| {
            let p = muscles()[k];
            let p = p.params();
            let l_ce = l_rel * p.l_ce_opt;
            (
                k,
                MtcInput {
                    l_ce,
                    l_mtc: l_ce + see_rel * p.l_see0,
                    dot_l_mtc: v,
                    q: 10f64.powf(log_q),
                },
            )
        },
    )
}

fn variant() -> impl Strategy<Value = ModelVariant> {
    prop_oneof![Just(ModelVariant::Haeufle2014), Just(ModelVariant::Previous)]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn force_balance_of_eq_1_holds((k, input) in state(), variant in variant()) {
        let out = muscles()[k].evaluate(variant, &input).unwrap();
        let clamped = Flags::CONCENTRIC_DISCRIMINANT_CLAMPED | Flags::ECCENTRIC_DISCRIMINANT_CLAMPED;
        prop_assume!(out.flags.bits() & clamped.bits() == 0);
        let scale = out.f_ce.abs() + out.f_pee.abs() + out.f_see.abs() + out.f_sde.abs();
        let residual = out.f_ce + out.f_pee - out.f_see - out.f_sde;
        prop_assert!(residual.abs() <= 1e-9 * scale.max(1.0), "residual {residual} N of {scale} N");
        // (F_MTC = F_SEE + F_SDE holds by construction; tests/force_balance.rs checks Eq. 1
        // with every term recomputed from the paper.)
    }

    #[test]
    fn outputs_are_finite_for_every_valid_input((k, input) in state(), variant in variant()) {
        let out = muscles()[k].evaluate(variant, &input).unwrap();
        for x in [out.dot_l_ce, out.f_mtc, out.f_see, out.f_pee, out.f_isom, out.f_ce, out.f_sde] {
            prop_assert!(x.is_finite());
        }
    }

    #[test]
    fn branch_follows_the_sign_switch((k, input) in state()) {
        let m = &muscles()[k];
        let new = m.evaluate(ModelVariant::Haeufle2014, &input).unwrap();
        let old = m.evaluate(ModelVariant::Previous, &input).unwrap();
        prop_assert_eq!(old.branch, Branch::Concentric);
        if old.dot_l_ce <= 0.0 {
            // Previous equals Haeufle2014 whenever the concentric root is <= 0.
            prop_assert_eq!(new, old);
        } else {
            prop_assert_eq!(new.branch, Branch::Eccentric);
        }
    }

    #[test]
    fn force_velocity_is_continuous_with_slope_ratio_s_e((k, input) in state()) {
        let m = &muscles()[k];
        let f_isom = force_length::f_isom(m, input.l_ce);
        let conc = force_velocity::concentric(m, input.l_ce, f_isom, input.q);
        let ecc = force_velocity::eccentric(m, conc, f_isom, input.q);
        let iso = input.q * f_isom * m.params().f_max;
        let fc = |v| force_velocity::force(m, conc, f_isom, input.q, v);
        let fe = |v| force_velocity::force(m, ecc, f_isom, input.q, v);
        assert_relative_eq!(fc(0.0), iso, max_relative = 1e-12);
        assert_relative_eq!(fe(0.0), iso, max_relative = 1e-12);
        // One-sided slopes by Richardson-extrapolated differences.
        // Step relative to the narrower hyperbola's velocity scale l_CE,opt B.
        let h = 1e-4 * m.params().l_ce_opt * conc.b_rel.min(ecc.b_rel);
        let slope = |f: &dyn Fn(f64) -> f64, s: f64| {
            let d1 = (f(s * h) - f(0.0)) / (s * h);
            let d2 = (f(s * h / 2.0) - f(0.0)) / (s * h / 2.0);
            2.0 * d2 - d1
        };
        let ratio = slope(&fe, 1.0) / slope(&fc, -1.0);
        prop_assert!((ratio - m.params().s_e).abs() < 1e-5 * m.params().s_e, "ratio {ratio}");
    }

    #[test]
    fn eccentric_force_approaches_f_e_q_f_isom_f_max((k, input) in state()) {
        let m = &muscles()[k];
        let f_isom = force_length::f_isom(m, input.l_ce);
        let conc = force_velocity::concentric(m, input.l_ce, f_isom, input.q);
        let ecc = force_velocity::eccentric(m, conc, f_isom, input.q);
        let asymptote = m.params().f_e * input.q * f_isom * m.params().f_max;
        let far = force_velocity::force(m, ecc, f_isom, input.q, 1e9);
        assert_relative_eq!(far, asymptote, max_relative = 1e-8);
        // and the force rises monotonically towards it
        let near = force_velocity::force(m, ecc, f_isom, input.q, 0.1);
        prop_assert!(near < far);
    }

    #[test]
    fn isometric_force_is_at_most_one(k in 0usize..2, l_rel in 0.01..3.0f64) {
        let m = &muscles()[k];
        let f = force_length::f_isom(m, l_rel * m.params().l_ce_opt);
        prop_assert!((0.0..=1.0).contains(&f));
    }

    #[test]
    fn equilibrium_has_zero_ce_velocity(k in 0usize..2, l_rel in 0.97..1.15f64, log_q in -3.0..0.0f64,
                                        variant in variant()) {
        let m = &muscles()[k];
        let p = m.params();
        let (l_mtc, q) = (l_rel * (p.l_ce_opt + p.l_see0), 10f64.powf(log_q));
        let l_ce = m.equilibrium_l_ce(l_mtc, q).unwrap();
        prop_assert!(l_ce > 0.0 && l_ce < l_mtc);
        let out = m.evaluate(variant, &MtcInput { l_ce, l_mtc, dot_l_mtc: 0.0, q }).unwrap();
        prop_assert!(out.dot_l_ce.abs() < 1e-10, "dot_l_CE = {}", out.dot_l_ce);
        prop_assert!(out.flags.is_empty());
    }
}

#[test]
fn isometric_force_is_one_at_optimal_length() {
    for m in muscles() {
        assert_eq!(force_length::f_isom(&m, m.params().l_ce_opt), 1.0);
    }
}

#[test]
fn see_force_and_slope_are_continuous_at_l_see_nll() {
    for m in muscles() {
        let nll = m.l_see_nll();
        let h = 1e-9 * nll;
        let f = |l| serial_elastic::force(&m, l);
        assert_relative_eq!(f(nll - h), f(nll), max_relative = 1e-6);
        assert_eq!(f(nll), m.params().delta_f_see0);
        let left = (f(nll - h) - f(nll - 2.0 * h)) / h;
        let right = (f(nll + 2.0 * h) - f(nll + h)) / h;
        assert_relative_eq!(left, m.k_see_l(), max_relative = 1e-4);
        assert_relative_eq!(right, m.k_see_l(), max_relative = 1e-6);
        assert_eq!(f(m.params().l_see0), 0.0);
    }
}

#[test]
fn variant_and_flag_names_round_trip() {
    for v in ModelVariant::ALL {
        assert_eq!(ModelVariant::from_name(v.name()), Some(v));
    }
    assert_eq!(ModelVariant::from_name("hill"), None);
    let f = Flags::C2_NEAR_ZERO | Flags::ECCENTRIC_ROOT_NEGATIVE;
    assert_eq!(f.to_string(), "c2_near_zero|eccentric_root_negative");
    assert_eq!(Flags::from_bits_truncate(f.bits()), f);
}

/// A state where the concentric `C_2` of Eq. 17 vanishes: `F_PEE/F_max = A_rel − R_SE/(1 − R_SE)`.
#[test]
fn vanishing_c2_is_flagged_and_still_balances_forces() {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let p = *m.params();
    let q = 1.0;
    let bracket = |l_ce: f64| {
        let f_isom = force_length::f_isom(&m, l_ce);
        let a = force_velocity::concentric(&m, l_ce, f_isom, q).a_rel;
        hill_core::parallel_elastic::force(&m, l_ce) / p.f_max - a + p.r_se / (1.0 - p.r_se)
    };
    let (mut lo, mut hi) = (p.l_ce_opt, 1.5 * p.l_ce_opt);
    assert!(bracket(lo) < 0.0 && bracket(hi) > 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if bracket(mid) < 0.0 { lo = mid } else { hi = mid }
    }
    let input = MtcInput { l_ce: lo, l_mtc: lo + 1.03 * p.l_see0, dot_l_mtc: -0.2, q };
    let out = m.evaluate(ModelVariant::Haeufle2014, &input).unwrap();
    assert!(out.flags.contains(Flags::C2_NEAR_ZERO), "flags {}", out.flags);
    assert!(out.dot_l_ce.is_finite());
    let residual = out.f_ce + out.f_pee - out.f_see - out.f_sde;
    assert!(residual.abs() < 1e-9 * out.f_see, "residual {residual}");
}
