//! Eq. 1, `F_SEE + F_SDE = F_CE + F_PEE`, checked with every term recomputed here.
//!
//! `F_CE` comes from Eq. 3 (concentric, Eq. 4–7) or Eq. 8 (eccentric, Eq. 10–11) written
//! out below from the paper and docs/reference/model.md at the velocity `l̇_CE` the crate returned;
//! `F_PEE` (Eq. 12), `F_SEE` (Eq. 14), `F_isom` (Eq. 2) and `F_SDE` (Eq. 13) likewise.
//! Nothing of the crate's own force computation is reused, so a wrong root, a wrong
//! branch's parameters or a wrong element force breaks the balance.

use hill_core::{Branch, Flags, ModelVariant, MtcInput, MuscleParams};
use proptest::prelude::*;

/// The element forces of docs/reference/model.md at `(l_CE, l_MTC, l̇_MTC, q)` and CE velocity `v`.
struct Terms {
    f_ce: f64,
    f_pee: f64,
    f_see: f64,
    f_sde: f64,
}

fn terms(p: &MuscleParams, input: &MtcInput, v: f64, branch: Branch) -> Terms {
    let MtcInput { l_ce, l_mtc, dot_l_mtc, q } = *input;
    let l_opt = p.l_ce_opt;
    // Eq. 2: descending-limb constants at and above l_CE,opt.
    let (w, nu) =
        if l_ce >= l_opt { (p.delta_w_des, p.nu_ce_des) } else { (p.delta_w_asc, p.nu_ce_asc) };
    let f_isom = (-((l_ce / l_opt - 1.0) / w).abs().powf(nu)).exp();
    // Eq. 12.
    let l_pee0 = p.l_pee0_rel * l_opt;
    let k_pee = p.f_pee * p.f_max / (l_opt * (p.delta_w_des + 1.0 - p.l_pee0_rel)).powf(p.nu_pee);
    let f_pee = if l_ce < l_pee0 { 0.0 } else { k_pee * (l_ce - l_pee0).powf(p.nu_pee) };
    // Eq. 14 on |l_MTC − l_CE|.
    let l_se = (l_mtc - l_ce).abs();
    let l_nll = (1.0 + p.delta_u_see_nll) * p.l_see0;
    let nu_see = p.delta_u_see_nll / p.delta_u_see_l;
    let f_see = if l_se <= p.l_see0 {
        0.0
    } else if l_se < l_nll {
        p.delta_f_see0 / (p.delta_u_see_nll * p.l_see0).powf(nu_see)
            * (l_se - p.l_see0).powf(nu_see)
    } else {
        p.delta_f_see0 + p.delta_f_see0 / (p.delta_u_see_l * p.l_see0) * (l_se - l_nll)
    };
    // Eq. 4–7 (concentric), Eq. 10–11 (eccentric, from the concentric A_rel, B_rel).
    let l_a = if l_ce < l_opt { 1.0 } else { f_isom };
    let a_c = p.a_rel0 * l_a * (1.0 + 3.0 * q) / 4.0;
    let b_c = p.b_rel0 * (3.0 + 4.0 * q) / 7.0;
    let (a, b) = match branch {
        Branch::Concentric => (a_c, b_c),
        Branch::Eccentric => {
            (-p.f_e * q * f_isom, b_c * q * f_isom * (1.0 - p.f_e) / (p.s_e * (q * f_isom + a_c)))
        }
    };
    // Eq. 3 / Eq. 8 at the returned velocity.
    let f_ce = p.f_max * ((q * f_isom + a) / (1.0 - v / (l_opt * b)) - a);
    // Eq. 13 with d_SE,max = D_SE F_max A_rel,0 / (l_CE,opt B_rel,0).
    let d_max = p.d_se * p.f_max * p.a_rel0 / (l_opt * p.b_rel0);
    let f_sde = d_max * ((1.0 - p.r_se) * (f_ce + f_pee) / p.f_max + p.r_se) * (dot_l_mtc - v);
    Terms { f_ce, f_pee, f_see, f_sde }
}

fn params(k: usize) -> MuscleParams {
    [MuscleParams::flexor_2014(), MuscleParams::extensor_2014()][k]
}

/// A state over the domain of tests/data/golden/README.md: both limbs, slack to linear tendon, both signs of `l̇_MTC`.
fn state() -> impl Strategy<Value = (usize, MtcInput)> {
    (0usize..2, 0.5..1.6f64, 0.98..1.10f64, -2.0..2.0f64, -3.0..0.0f64).prop_map(
        |(k, l_rel, see_rel, v, log_q)| {
            let p = params(k);
            let l_ce = l_rel * p.l_ce_opt;
            let input = MtcInput {
                l_ce,
                l_mtc: l_ce + see_rel * p.l_see0,
                dot_l_mtc: v,
                q: 10f64.powf(log_q).max(p.q_0),
            };
            (k, input)
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    #[test]
    fn eq_1_holds_with_the_ce_force_recomputed_from_eq_3_or_8(
        (k, input) in state(),
        eccentric_model in any::<bool>(),
    ) {
        let p = params(k);
        let variant = if eccentric_model { ModelVariant::Haeufle2014 } else { ModelVariant::Previous };
        let out = p.validate().unwrap().evaluate(variant, &input).unwrap();
        let clamped = Flags::CONCENTRIC_DISCRIMINANT_CLAMPED | Flags::ECCENTRIC_DISCRIMINANT_CLAMPED;
        // A clamped discriminant sets l̇_CE = 0 without solving Eq. 1 (the authors' convention).
        prop_assume!(out.flags.bits() & clamped.bits() == 0);
        let t = terms(&p, &input, out.dot_l_ce, out.branch);
        let scale = t.f_ce.abs() + t.f_pee.abs() + t.f_see.abs() + t.f_sde.abs() + p.f_max;
        let residual = t.f_see + t.f_sde - t.f_ce - t.f_pee;
        prop_assert!(residual.abs() <= 1e-9 * scale, "Eq. 1 residual {residual} N at {input:?}, {:?}", out.branch);
        // The outputs are these terms, and F_MTC = F_SEE + F_SDE is the balance's left side.
        for (name, got, want) in [("F_CE", out.f_ce, t.f_ce), ("F_PEE", out.f_pee, t.f_pee),
                                  ("F_SEE", out.f_see, t.f_see), ("F_SDE", out.f_sde, t.f_sde),
                                  ("F_MTC", out.f_mtc, t.f_ce + t.f_pee)] {
            prop_assert!((got - want).abs() <= 1e-9 * scale, "{name}: {got} vs {want} at {input:?}");
        }
        // The branch rule of docs/reference/model.md#evaluation-order step 7.
        if variant == ModelVariant::Previous {
            prop_assert_eq!(out.branch, Branch::Concentric);
        }
    }
}
