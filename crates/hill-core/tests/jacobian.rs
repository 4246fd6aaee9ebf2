//! The analytic Jacobian of one evaluation and the residual form against independent references: a
//! forward-mode dual number (4 tangent directions) run through a separate, textbook copy of the
//! evaluation written from docs/reference/model.md; one-sided differences at the non-smooth points;
//! central differences for the residual.

use hill_core::{Branch, HillError, ModelVariant, MtcInput, MuscleParams};
use hill_core::{KINK_TOLERANCE, Kinks, ResidualInput};

mod dual {
    //! A 30-line forward-mode dual number with 4 tangent directions.
    // The product and quotient rules mix operators inside `Mul` / `Div` by definition.
    #![allow(clippy::suspicious_arithmetic_impl)]
    use core::ops::{Add, Div, Mul, Neg, Sub};

    #[derive(Debug, Clone, Copy)]
    pub struct D {
        pub v: f64,
        pub d: [f64; 4],
    }

    impl D {
        pub fn c(v: f64) -> D {
            D { v, d: [0.0; 4] }
        }
        pub fn var(v: f64, i: usize) -> D {
            let mut d = [0.0; 4];
            d[i] = 1.0;
            D { v, d }
        }
        fn chain(self, v: f64, dv: f64) -> D {
            D { v, d: self.d.map(|x| x * dv) }
        }
        pub fn sqrt(self) -> D {
            let s = self.v.sqrt();
            self.chain(s, 0.5 / s)
        }
        pub fn exp(self) -> D {
            let e = self.v.exp();
            self.chain(e, e)
        }
        /// `x^ν` for `x ≥ 0`: `ν x^(ν−1)` as the derivative (0 at x = 0 for ν > 1).
        pub fn powf(self, nu: f64) -> D {
            self.chain(self.v.powf(nu), nu * self.v.powf(nu - 1.0))
        }
        pub fn abs(self) -> D {
            if self.v < 0.0 { -self } else { self }
        }
    }

    macro_rules! op {
        ($tr:ident, $f:ident, |$a:ident, $b:ident| $v:expr, $d:expr) => {
            impl $tr for D {
                type Output = D;
                fn $f(self, $b: D) -> D {
                    let $a = self;
                    D { v: $v, d: core::array::from_fn(|i| $d(i)) }
                }
            }
            impl $tr<f64> for D {
                type Output = D;
                fn $f(self, b: f64) -> D {
                    self.$f(D::c(b))
                }
            }
            impl $tr<D> for f64 {
                type Output = D;
                fn $f(self, b: D) -> D {
                    D::c(self).$f(b)
                }
            }
        };
    }
    op!(Add, add, |a, b| a.v + b.v, |i| a.d[i] + b.d[i]);
    op!(Sub, sub, |a, b| a.v - b.v, |i| a.d[i] - b.d[i]);
    op!(Mul, mul, |a, b| a.v * b.v, |i| a.d[i] * b.v + a.v * b.d[i]);
    op!(Div, div, |a, b| a.v / b.v, |i| (a.d[i] * b.v - a.v * b.d[i]) / (b.v * b.v));

    impl Neg for D {
        type Output = D;
        fn neg(self) -> D {
            D { v: -self.v, d: self.d.map(|x| -x) }
        }
    }
}

use dual::D;

/// The outputs of the reference evaluation.
struct Reference {
    dot_l_ce: D,
    f_mtc: D,
    f_see: D,
    f_ce: D,
    branch: Branch,
}

/// docs/reference/model.md#evaluation-order, steps 1–10, in dual numbers, from the primary
/// parameters.
fn reference(p: &MuscleParams, variant: ModelVariant, x: [f64; 4]) -> Reference {
    let [l_ce, l_mtc, dl_mtc, q] = [0, 1, 2, 3].map(|i| D::var(x[i], i));
    // Derived constants (docs/reference/model.md#derived-constants).
    let l_pee0 = p.l_pee0_rel * p.l_ce_opt;
    let k_pee =
        p.f_pee * p.f_max / (p.l_ce_opt * (p.delta_w_des + 1.0 - p.l_pee0_rel)).powf(p.nu_pee);
    let d_se = p.d_se * p.f_max * p.a_rel0 / (p.l_ce_opt * p.b_rel0);
    let l_see_nll = (1.0 + p.delta_u_see_nll) * p.l_see0;
    let nu_see = p.delta_u_see_nll / p.delta_u_see_l;
    let k_see_nl = p.delta_f_see0 / (p.delta_u_see_nll * p.l_see0).powf(nu_see);
    let k_see_l = p.delta_f_see0 / (p.delta_u_see_l * p.l_see0);
    let r = p.r_se;
    // 1. F_isom.
    let descending = l_ce.v >= p.l_ce_opt;
    let (w, nu) =
        if descending { (p.delta_w_des, p.nu_ce_des) } else { (p.delta_w_asc, p.nu_ce_asc) };
    let f_isom = (-((l_ce / p.l_ce_opt - 1.0) / w).abs().powf(nu)).exp();
    // 2. F_PEE.
    let f_pee = if l_ce.v < l_pee0 { D::c(0.0) } else { k_pee * (l_ce - l_pee0).powf(p.nu_pee) };
    // 3. F_SEE.
    let l_see = (l_mtc - l_ce).abs();
    let f_see = if l_see.v <= p.l_see0 {
        D::c(0.0)
    } else if l_see.v < l_see_nll {
        k_see_nl * (l_see - p.l_see0).powf(nu_see)
    } else {
        p.delta_f_see0 + k_see_l * (l_see - l_see_nll)
    };
    // 4. Concentric Hill parameters.
    let l_a = if descending { f_isom } else { D::c(1.0) };
    let a_c = p.a_rel0 * l_a * (1.0 + 3.0 * q) / 4.0;
    let b_c = p.b_rel0 * (3.0 + 4.0 * q) / 7.0;
    // 5.–7. Quadratic and its roots (Eq. 17–19), the stable form where −C_1, ±√D cancel.
    let root = |a: D, b: D, sign: f64| {
        let d0 = p.l_ce_opt * b * d_se * (r + (1.0 - r) * (q * f_isom + f_pee / p.f_max));
        let c2 = d_se * (r - (a - f_pee / p.f_max) * (1.0 - r));
        let c1 = -(c2 * dl_mtc + d0 + f_see - f_pee + p.f_max * a);
        let c0 = d0 * dl_mtc + p.l_ce_opt * b * (f_see - f_pee - p.f_max * q * f_isom);
        let disc = c1 * c1 - 4.0 * c2 * c0;
        if disc.v < 0.0 {
            return D::c(0.0);
        }
        let s = sign * disc.sqrt();
        if (-c1.v) * s.v < 0.0 { 2.0 * c0 / (-c1 - s) } else { (-c1 + s) / (2.0 * c2) }
    };
    let mut v = root(a_c, b_c, -1.0);
    let (mut a, mut b, mut branch) = (a_c, b_c, Branch::Concentric);
    if variant == ModelVariant::Haeufle2014 && v.v > 0.0 {
        let qf = q * f_isom;
        a = -p.f_e * qf;
        b = b_c * qf * (1.0 - p.f_e) / (p.s_e * (qf + a_c));
        branch = Branch::Eccentric;
        v = root(a, b, 1.0);
    }
    // 8.–10.
    let f_ce = p.f_max * ((q * f_isom + a) / (1.0 - v / (p.l_ce_opt * b)) - a);
    let f_sde = d_se * ((1.0 - r) * (f_ce + f_pee) / p.f_max + r) * (dl_mtc - v);
    Reference { dot_l_ce: v, f_mtc: f_see + f_sde, f_see, f_ce, branch }
}

/// splitmix64: a small deterministic generator for the random states.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// Input scales: partials are compared as `∂y/∂x_j · scale_j` (same unit across a row).
fn scales(p: &MuscleParams) -> [f64; 4] {
    [p.l_ce_opt, p.l_see0, p.l_ce_opt * p.b_rel0, 1.0]
}

/// Relative error floor: a partial is compared relative to `max(|exact|, FLOOR · S)`, where
/// `S` is the largest scaled partial of its kind — of the `l̇_CE` row for `l̇_CE`, of all three
/// force rows (`F_MTC`, `F_SEE`, `F_CE`) for a force. A partial that cancels to ≪ `S` (e.g.
/// `∂F_MTC/∂l_MTC = F_SEE' (1 − ∂_v F_SDE/∂_v R)` at low `q`, where the CE yields) carries the
/// rounding of terms of size `S` in the reference's own arithmetic, ~`1e-16 S`.
const FLOOR: f64 = 1e-6;

/// Scale `row` by the input scales `s`.
fn scaled(row: [f64; 4], s: [f64; 4]) -> [f64; 4] {
    core::array::from_fn(|j| row[j] * s[j])
}

/// Largest absolute scaled partial of the rows.
fn largest(rows: &[[f64; 4]]) -> f64 {
    rows.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// Largest relative deviation of `row` from `exact` (both scaled), with the floor `FLOOR · big`.
fn deviation(row: [f64; 4], exact: [f64; 4], big: f64) -> f64 {
    (0..4).map(|j| (row[j] - exact[j]).abs() / exact[j].abs().max(FLOOR * big)).fold(0.0, f64::max)
}

#[test]
fn jacobian_matches_dual_numbers_on_random_states() {
    let mut rng = Rng(14);
    let mut worst = [0.0f64; 4];
    let mut accepted = 0usize;
    let mut branches = [0usize; 2];
    for params in [MuscleParams::flexor_2014(), MuscleParams::extensor_2014()] {
        let m = params.validate().unwrap();
        let s = scales(&params);
        for variant in ModelVariant::ALL {
            let mut n = 0;
            while n < 26_000 {
                let l_ce = params.l_ce_opt * rng.uniform(0.55, 1.6);
                let l_see = params.l_see0 * rng.uniform(0.985, 1.08);
                let x = [l_ce, l_ce + l_see, rng.uniform(-1.5, 1.5), rng.uniform(params.q_0, 1.0)];
                let input = MtcInput { l_ce: x[0], l_mtc: x[1], dot_l_mtc: x[2], q: x[3] };
                let Ok((out, jac)) = m.evaluate_with_jacobian(variant, &input) else { continue };
                if !jac.kinks.is_empty() {
                    continue;
                }
                let r = reference(&params, variant, x);
                assert_eq!(r.branch, out.branch, "{input:?}");
                assert!((r.dot_l_ce.v - out.dot_l_ce).abs() <= 1e-12, "{input:?}");
                let exact = [r.dot_l_ce.d, r.f_mtc.d, r.f_see.d, r.f_ce.d].map(|e| scaled(e, s));
                let got =
                    [jac.d_dot_l_ce, jac.d_f_mtc, jac.d_f_see, jac.d_f_ce].map(|e| scaled(e, s));
                let big = [largest(&exact[..1]), largest(&exact[1..])];
                for k in 0..4 {
                    let dev = deviation(got[k], exact[k], big[(k > 0) as usize]);
                    assert!(
                        dev <= 1e-9,
                        "row {k} deviates by {dev:e} at {input:?}: {:?} vs {:?}",
                        got[k],
                        exact[k]
                    );
                    worst[k] = worst[k].max(dev);
                }
                branches[(out.branch == Branch::Eccentric) as usize] += 1;
                n += 1;
            }
            accepted += n;
        }
    }
    assert!(accepted >= 100_000);
    // Both branches are exercised in bulk.
    assert!(branches[0] > 10_000 && branches[1] > 10_000, "{branches:?}");
    println!("states: {accepted} ({} concentric, {} eccentric)", branches[0], branches[1]);
    println!("worst relative deviation per row (dot_l_ce, f_mtc, f_see, f_ce): {worst:?}");
}

/// Second-order one-sided difference of `f` at `x` with step `h` (`h < 0`: left side).
fn one_sided(f: impl Fn(f64) -> f64, x: f64, h: f64) -> f64 {
    (-3.0 * f(x) + 4.0 * f(x + h) - f(x + 2.0 * h)) / (2.0 * h)
}

fn close(a: f64, b: f64, rel: f64, abs: f64) -> bool {
    (a - b).abs() <= rel * b.abs() + abs
}

#[test]
fn branch_switch_is_one_sided_on_the_side_the_value_uses() {
    let p = MuscleParams::flexor_2014();
    let m = p.validate().unwrap();
    let (l_mtc, q) = (0.264, 0.5);
    let l_ce = m.equilibrium_l_ce(l_mtc, q).unwrap();
    let v = ModelVariant::Haeufle2014;
    let input = MtcInput { l_ce, l_mtc, dot_l_mtc: 0.0, q };
    let (out, jac) = m.evaluate_with_jacobian(v, &input).unwrap();
    assert!(jac.kinks.contains(Kinks::BRANCH_SWITCH));
    let f = |dl: f64| m.evaluate(v, &MtcInput { dot_l_mtc: dl, ..input }).unwrap().dot_l_ce;
    let h = 1e-5;
    let (left, right) = (one_sided(f, 0.0, -h), one_sided(f, 0.0, h));
    let used = if out.branch == Branch::Concentric { left } else { right };
    let other = if out.branch == Branch::Concentric { right } else { left };
    assert!(close(jac.d_dot_l_ce[2], used, 1e-6, 1e-9), "{} vs {used}", jac.d_dot_l_ce[2]);
    // The two sides differ (the eccentric slope of the hyperbola is S_e times steeper).
    assert!(!close(jac.d_dot_l_ce[2], other, 1e-2, 0.0), "{} vs {other}", jac.d_dot_l_ce[2]);
    // Just inside each branch the flag is off and the sides are those of the branch.
    for dl in [-1e-3, 1e-3] {
        let (o, j) = m.evaluate_with_jacobian(v, &MtcInput { dot_l_mtc: dl, ..input }).unwrap();
        assert!(j.kinks.is_empty());
        assert_eq!(o.branch, if dl < 0.0 { Branch::Concentric } else { Branch::Eccentric });
    }
}

/// Check the `l_CE` (index 0) or `l_MTC` (index 1) column of every row against one-sided
/// differences on side `h` at a state built to lie exactly on a non-smooth point.
fn check_one_sided(p: MuscleParams, input: MtcInput, wrt: usize, h: f64, kink: Kinks) {
    let m = p.validate().unwrap();
    let v = ModelVariant::Haeufle2014;
    let (_, jac) = m.evaluate_with_jacobian(v, &input).unwrap();
    assert!(jac.kinks.contains(kink), "{:?}", jac.kinks);
    let at = |x: f64| {
        let mut i = input;
        if wrt == 0 {
            i.l_ce = x
        } else {
            i.l_mtc = x
        }
        m.evaluate(v, &i).unwrap()
    };
    let x0 = if wrt == 0 { input.l_ce } else { input.l_mtc };
    type Output = (&'static str, fn(&hill_core::MtcOutput) -> f64, [f64; 4]);
    let outputs: [Output; 4] = [
        ("dot_l_ce", |o| o.dot_l_ce, jac.d_dot_l_ce),
        ("f_mtc", |o| o.f_mtc, jac.d_f_mtc),
        ("f_see", |o| o.f_see, jac.d_f_see),
        ("f_ce", |o| o.f_ce, jac.d_f_ce),
    ];
    for (name, get, row) in outputs {
        let fd = one_sided(|x| get(&at(x)), x0, h);
        let scale = row.iter().map(|d| d.abs()).fold(0.0, f64::max);
        assert!(close(row[wrt], fd, 1e-5, 1e-6 * scale), "{name}: {} vs {fd}", row[wrt]);
    }
}

#[test]
fn limb_and_element_switches_are_one_sided() {
    // Exponents of 1 make every switch a true kink (different slopes on the two sides).
    let kinked = MuscleParams {
        nu_ce_des: 1.0,
        nu_pee: 1.0,
        delta_u_see_l: MuscleParams::flexor_2014().delta_u_see_nll,
        ..MuscleParams::flexor_2014()
    };
    let m = kinked.validate().unwrap();
    let (lo, l0) = (kinked.l_ce_opt, kinked.l_see0);
    let h = 1e-7;
    // l_CE = l_CE,opt: the value uses the descending limb, so does the slope (right side).
    let at_opt = MtcInput { l_ce: lo, l_mtc: lo + 1.02 * l0, dot_l_mtc: 0.1, q: 0.7 };
    check_one_sided(kinked, at_opt, 0, h * lo, Kinks::LIMB_SWITCH);
    // l_CE = l_PEE,0: the PEE's power branch (right side).
    let at_pee = MtcInput { l_ce: m.l_pee0(), l_mtc: m.l_pee0() + 1.02 * l0, ..at_opt };
    check_one_sided(kinked, at_pee, 0, h * lo, Kinks::PEE_SLACK);
    // l_SEE = l_SEE,0 (to round-off): the slack piece where l_SEE ≤ l_SEE,0 (left side in
    // l_MTC), the power law otherwise.
    let at_slack = MtcInput { l_ce: 0.08, l_mtc: 0.08 + l0, ..at_opt };
    let side = if at_slack.l_mtc - at_slack.l_ce <= l0 { -1.0 } else { 1.0 };
    check_one_sided(kinked, at_slack, 1, side * h * l0, Kinks::SEE_SLACK);
    // l_SEE = l_SEE,nll: the linear piece where l_SEE ≥ l_SEE,nll (right side).
    let at_nll = MtcInput { l_ce: 0.08, l_mtc: 0.08 + m.l_see_nll(), ..at_opt };
    let side = if at_nll.l_mtc - at_nll.l_ce >= m.l_see_nll() { 1.0 } else { -1.0 };
    check_one_sided(kinked, at_nll, 1, side * h * l0, Kinks::SEE_LINEAR);
    // The other sides really differ: the PEE slope jumps from 0 to K_PEE.
    let (_, jac) = m.evaluate_with_jacobian(ModelVariant::Haeufle2014, &at_pee).unwrap();
    let left = one_sided(
        |x| m.evaluate(ModelVariant::Haeufle2014, &MtcInput { l_ce: x, ..at_pee }).unwrap().f_ce,
        at_pee.l_ce,
        -h * lo,
    );
    assert!(!close(jac.d_f_ce[0], left, 1e-3, 0.0), "{} vs {left}", jac.d_f_ce[0]);
}

#[test]
fn zero_stretch_gives_finite_slopes_not_zero_times_infinity() {
    // The 2014 exponents (1.5 on the descending limb, 2.5 for PEE and SEE) at zero stretch.
    let p = MuscleParams::flexor_2014();
    let m = p.validate().unwrap();
    for (l_ce, l_see) in [(m.l_pee0(), 1.01 * p.l_see0), (p.l_ce_opt, p.l_see0), (0.08, p.l_see0)] {
        let input = MtcInput { l_ce, l_mtc: l_ce + l_see, dot_l_mtc: 0.05, q: 0.3 };
        let (_, jac) = m.evaluate_with_jacobian(ModelVariant::Haeufle2014, &input).unwrap();
        let rows = [jac.d_dot_l_ce, jac.d_f_mtc, jac.d_f_see, jac.d_f_ce];
        assert!(rows.iter().flatten().all(|d| d.is_finite()), "{rows:?}");
        assert!(!jac.kinks.is_empty());
    }
    // ν < 1 at zero stretch: the slope is infinite, an error naming it (not a NaN).
    let soft = MuscleParams { nu_pee: 0.5, ..p }.validate().unwrap();
    let input =
        MtcInput { l_ce: soft.l_pee0(), l_mtc: soft.l_pee0() + 0.18, dot_l_mtc: 0.0, q: 0.3 };
    let err = soft.evaluate_with_jacobian(ModelVariant::Haeufle2014, &input).unwrap_err();
    assert!(matches!(err, HillError::NonFiniteOutput { name: "d_dot_l_CE", .. }), "{err:?}");
}

#[test]
fn kink_flags_respect_the_documented_tolerance() {
    let p = MuscleParams::flexor_2014();
    let m = p.validate().unwrap();
    let v = ModelVariant::Haeufle2014;
    let l_see = 1.02 * p.l_see0;
    let near = Kinks::near(&m, v, p.l_ce_opt * (1.0 + 0.5 * KINK_TOLERANCE), l_see, 0.1);
    let far = Kinks::near(&m, v, p.l_ce_opt * (1.0 + 2.0 * KINK_TOLERANCE), l_see, 0.1);
    assert_eq!(near, Kinks::LIMB_SWITCH);
    assert_eq!(far, Kinks::NONE);
    // The previous model has no branch switch.
    assert_eq!(Kinks::near(&m, ModelVariant::Previous, 0.08, l_see, 0.0), Kinks::NONE);
    assert_eq!(Kinks::near(&m, v, 0.08, l_see, 0.0).to_string(), "branch_switch");
}

#[test]
fn residual_vanishes_at_the_evaluated_velocity_and_its_gradient_matches_differences() {
    let mut rng = Rng(7);
    let mut checked = 0;
    for params in [MuscleParams::flexor_2014(), MuscleParams::extensor_2014()] {
        let m = params.validate().unwrap();
        let sc = [params.l_ce_opt, params.l_ce_opt * params.b_rel0, params.l_see0, 1.0, 1.0];
        for variant in ModelVariant::ALL {
            for _ in 0..2000 {
                let l_ce = params.l_ce_opt * rng.uniform(0.6, 1.5);
                let l_mtc = l_ce + params.l_see0 * rng.uniform(1.001, 1.07);
                let dl = rng.uniform(-1.2, 1.2);
                let q = rng.uniform(params.q_0, 1.0);
                let input = MtcInput { l_ce, l_mtc, dot_l_mtc: dl, q };
                let Ok(out) = m.evaluate(variant, &input) else { continue };
                if !out.flags.is_empty() {
                    continue;
                }
                let x = ResidualInput { l_ce, dot_l_ce: out.dot_l_ce, l_mtc, dot_l_mtc: dl, q };
                let r = m.residual(variant, &x).unwrap();
                if !r.kinks.is_empty() {
                    continue;
                }
                let force = out.f_see.abs() + out.f_ce.abs() + out.f_pee.abs() + out.f_sde.abs();
                assert!(r.value.abs() <= 1e-12 * (force + params.f_max), "{} at {x:?}", r.value);
                assert_eq!(r.branch, out.branch);
                // Central differences, step 1e-6 of each input's scale.
                let at = |k: usize, h: f64| {
                    let mut a = [x.l_ce, x.dot_l_ce, x.l_mtc, x.dot_l_mtc, x.q];
                    a[k] += h;
                    let [l_ce, dot_l_ce, l_mtc, dot_l_mtc, q] = a;
                    m.residual(variant, &ResidualInput { l_ce, dot_l_ce, l_mtc, dot_l_mtc, q })
                        .unwrap()
                        .value
                };
                let row_max = (0..5).map(|k| (r.gradient[k] * sc[k]).abs()).fold(0.0, f64::max);
                for (k, &scale) in sc.iter().enumerate() {
                    let h = 1e-6 * scale;
                    let fd = (at(k, h) - at(k, -h)) / (2.0 * h);
                    let err = (fd - r.gradient[k]).abs() * scale;
                    assert!(
                        err <= 1e-6 * row_max,
                        "∂R/∂{} {} vs {fd} at {x:?}",
                        hill_core::Residual::WRT[k],
                        r.gradient[k]
                    );
                }
                checked += 1;
            }
        }
    }
    assert!(checked > 4000, "{checked}");
}

#[test]
fn residual_rejects_bad_input_with_named_errors() {
    let m = MuscleParams::flexor_2014().validate().unwrap();
    let ok = ResidualInput { l_ce: 0.09, dot_l_ce: 0.0, l_mtc: 0.27, dot_l_mtc: 0.0, q: 0.5 };
    let v = ModelVariant::Haeufle2014;
    let e = m.residual(v, &ResidualInput { dot_l_ce: f64::NAN, ..ok }).unwrap_err();
    assert!(matches!(e, HillError::InvalidInput { name: "dot_l_CE", .. }), "{e:?}");
    let e = m.residual(v, &ResidualInput { q: 2.0, ..ok }).unwrap_err();
    assert!(matches!(e, HillError::InvalidInput { name: "q", .. }), "{e:?}");
    // The concentric pole l̇_CE = l_CE,opt B_rel (previous model, shortening side excluded).
    let b = m.params().b_rel0 * (3.0 + 4.0 * 0.5) * (1.0 / 7.0); // as force_velocity.rs
    let pole = ResidualInput { dot_l_ce: m.params().l_ce_opt * b, ..ok };
    let e = m.residual(ModelVariant::Previous, &pole).unwrap_err();
    assert!(matches!(e, HillError::NonFiniteOutput { name: "R", .. }), "{e:?}");
}
