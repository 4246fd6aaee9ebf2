//! Heat-rate cases of docs/reference/energy.md#heat-rate-and-work-rate against hand-derived values,
//! and the model's invariants.
//!
//! The expected numbers below are worked out by hand from the formulas of docs/reference/energy.md
//! with the GM's constants (FT = 0.45), written as the arithmetic that produced them.

use hill_core::energy::metabolic::{EnergyModel, EnergyParams, EnergyTotals, MetabolicState};
use proptest::prelude::*;

/// `haeufle2020`: h_AM = 25.576, f_FT = 0.0045, α_ST = 100/12, α_FT = 12.75, α_L = 400/12, S = 1.
fn haeufle() -> EnergyParams {
    EnergyParams::haeufle2020(0.45, 0.35869)
}

/// `umberger2003`: h_AM = 82.6, f_FT = 0.45, α_ST = 100/4.8, α_FT = 12.75, α_L = 400/4.8, S = 1.5.
fn umberger() -> EnergyParams {
    EnergyParams::umberger2003(0.45, 4.8, 1.5, 0.35869)
}

fn state(u: f64, a: f64, l_ce_rel: f64, v: f64, f_isom: f64) -> MetabolicState {
    MetabolicState { u, a, a0: 0.005, l_ce_rel, v, f_isom }
}

fn close(got: f64, want: f64) {
    assert!((got - want).abs() <= 1e-12 * want.abs().max(1.0), "got {got}, want {want}");
}

#[test]
fn parameter_values_of_energy_md() {
    let h = haeufle();
    close(h.h_am, 25.576);
    close(h.f_ft, 0.0045);
    close(h.alpha_l, 4.0 * 100.0 / 12.0);
    let u = umberger();
    close(u.h_am, 82.6);
    close(u.alpha_st, 100.0 / 4.8); // ≈ 20.8
    assert_eq!(EnergyModel::default(), EnergyModel::Haeufle2020);
}

#[test]
fn full_stimulation_every_case_both_variants() {
    // u = 1 > a_ref in both variants → A = A_AM = A_S = 1.
    // Shortening factor −α_ST V (1 − f_FT) − α_FT V f_FT at V = −0.5:
    //   haeufle2020: 0.5 (100/12 · 0.9955 + 12.75 · 0.0045) = 0.5 · 8.353208333… = 4.176604166…
    //   umberger2003: 0.5 (100/4.8 · 0.55 + 12.75 · 0.45) = 0.5 · 17.1958333… = 8.59791666…
    let sh_h = 0.5 * (100.0 / 12.0 * 0.9955 + 12.75 * 0.0045);
    let sh_u = 0.5 * (100.0 / 4.8 * 0.55 + 12.75 * 0.45);
    let (h, u) = (haeufle(), umberger());
    // l_CE < l_CE,opt, shortening: h_AM S + sh S.
    let r = h.heat_rates(&state(1.0, 0.3, 0.8, -0.5, 0.9));
    close(r.activation_maintenance, 25.576);
    close(r.shortening_lengthening, sh_h);
    let r = u.heat_rates(&state(1.0, 0.3, 0.8, -0.5, 0.9));
    close(r.activation_maintenance, 82.6 * 1.5); // 123.9
    close(r.shortening_lengthening, sh_u * 1.5); // 12.896875
    // l_CE < l_CE,opt, lengthening V = 0.5: α_L V A S.
    close(h.heat_rates(&state(1.0, 0.3, 0.8, 0.5, 0.9)).shortening_lengthening, 400.0 / 12.0 * 0.5);
    close(u.heat_rates(&state(1.0, 0.3, 0.8, 0.5, 0.9)).shortening_lengthening, 62.5); // 83.33·0.5·1.5
    // l_CE ≥ l_CE,opt (1.1), F_isom = 0.8: AM = (0.4 + 0.6·0.8) h_AM S = 0.88 h_AM S.
    let r = h.heat_rates(&state(1.0, 0.3, 1.1, -0.5, 0.8));
    close(r.activation_maintenance, 0.88 * 25.576); // 22.50688
    close(r.shortening_lengthening, 0.8 * sh_h); // 3.341283…
    let r = u.heat_rates(&state(1.0, 0.3, 1.1, -0.5, 0.8));
    close(r.activation_maintenance, 0.88 * 82.6 * 1.5); // 109.032
    close(r.shortening_lengthening, 0.8 * sh_u * 1.5); // 10.3175
    // l_CE ≥ l_CE,opt, lengthening: α_L V F_isom A, with S only in umberger2003.
    let r = h.heat_rates(&state(1.0, 0.3, 1.1, 0.5, 0.8));
    close(r.shortening_lengthening, 400.0 / 12.0 * 0.5 * 0.8); // 13.333…
    let r = u.heat_rates(&state(1.0, 0.3, 1.1, 0.5, 0.8));
    close(r.shortening_lengthening, 400.0 / 4.8 * 0.5 * 0.8 * 1.5); // 50
    // The boundaries belong to the second case: V = 0 is "lengthening" (zero SL heat),
    // l_CE = l_CE,opt uses the F_isom form.
    let r = h.heat_rates(&state(1.0, 0.3, 1.0, 0.0, 0.5));
    close(r.shortening_lengthening, 0.0);
    close(r.activation_maintenance, (0.4 + 0.6 * 0.5) * 25.576);
}

#[test]
fn the_a_switch_differs_between_the_variants() {
    // u = 0.2, a = 0.4, a(0) = 0.005. haeufle2020 compares u with a(0): 0.2 > 0.005 → A = 0.2.
    // umberger2003 compares u with a(t): 0.2 ≤ 0.4 → A = (0.2 + 0.4)/2 = 0.3.
    // l_CE < l_CE,opt, V = −1: ḣ = h_AM A^0.6 S + (α_ST (1 − f_FT) + α_FT f_FT) A² S.
    let x = state(0.2, 0.4, 0.9, -1.0, 0.95);
    let r = haeufle().heat_rates(&x);
    close(r.activation_maintenance, 25.576 * 0.2f64.powf(0.6));
    close(r.shortening_lengthening, (100.0 / 12.0 * 0.9955 + 12.75 * 0.0045) * 0.04);
    let r = umberger().heat_rates(&x);
    close(r.activation_maintenance, 82.6 * 0.3f64.powf(0.6) * 1.5);
    close(r.shortening_lengthening, (100.0 / 4.8 * 0.55 + 12.75 * 0.45) * 0.09 * 1.5);
    // Lengthening uses A itself (not A²): α_L V A S with V = 2, l_CE < l_CE,opt.
    let x = state(0.2, 0.4, 0.9, 2.0, 0.95);
    close(haeufle().heat_rates(&x).shortening_lengthening, 400.0 / 12.0 * 2.0 * 0.2);
    close(umberger().heat_rates(&x).shortening_lengthening, 400.0 / 4.8 * 2.0 * 0.3 * 1.5);
    // u below the reference: haeufle2020 with u = 0.004 < a(0) → A = (0.004 + 0.4)/2 = 0.202.
    let r = haeufle().heat_rates(&state(0.004, 0.4, 0.9, 0.0, 0.95));
    close(r.activation_maintenance, 25.576 * 0.202f64.powf(0.6));
}

#[test]
fn work_rate_totals_and_efficiency() {
    let h = haeufle();
    // ẇ = −F_CE l̇_CE / m: 100 N shortening at 0.01 m/s → 1 W / 0.35869 kg.
    close(h.work_rate(100.0, -0.01), 1.0 / 0.35869);
    let t = EnergyTotals { heat_am: 30.0, heat_sl: 10.0, work: -10.0 };
    close(t.energy(EnergyModel::Haeufle2020), 50.0); // 40 + |−10|
    close(t.energy(EnergyModel::Umberger2003), 30.0); // 40 − 10
    close(t.efficiency(), 10.0 / 50.0);
    assert_eq!(EnergyTotals::default().efficiency(), 0.0);
}

#[test]
fn bad_parameters_are_named() {
    let bad = EnergyParams { f_ft: 1.5, ..haeufle() };
    assert_eq!(
        bad.validate().unwrap_err().to_string(),
        "invalid parameter f_FT = 1.5: must be in [0, 1]"
    );
    let bad = EnergyParams { mass: 0.0, ..haeufle() };
    assert!(bad.validate().unwrap_err().to_string().contains("mass = 0"));
    for m in EnergyModel::ALL {
        assert_eq!(EnergyModel::from_name(m.name()), Some(m));
    }
}

proptest! {
    /// ḣ ≥ 0 whenever A ≥ 0 (haeufle2020: no negative terms, no floors needed).
    #[test]
    fn heat_rate_is_non_negative(u in 0.0f64..1.0, a in 0.0f64..1.0, l in 0.3f64..1.8,
                                 v in -10.0f64..10.0, f in 0.0f64..1.0) {
        let r = haeufle().heat_rates(&state(u, a, l, v, f));
        prop_assert!(r.activation_maintenance >= 0.0 && r.shortening_lengthening >= 0.0);
    }

    /// The heat rate is continuous in V at 0 on both sides of l_CE,opt, in both variants,
    /// and continuous in l_CE at l_CE,opt (where F_isom = 1) when S = 1 (haeufle2020).
    #[test]
    fn heat_rate_is_continuous_where_energy_md_says(u in 0.0f64..1.0, a in 0.0f64..1.0,
                                                    l in 0.3f64..1.8, f in 0.0f64..1.0) {
        for p in [haeufle(), umberger()] {
            let lo = p.heat_rates(&state(u, a, l, -1e-12, f)).total();
            let hi = p.heat_rates(&state(u, a, l, 1e-12, f)).total();
            prop_assert!((lo - hi).abs() < 1e-9);
        }
        for v in [-0.7, 0.0, 0.7] {
            let below = haeufle().heat_rates(&state(u, a, 1.0 - 1e-15, v, 1.0)).total();
            let at = haeufle().heat_rates(&state(u, a, 1.0, v, 1.0)).total();
            prop_assert!((below - at).abs() < 1e-9 * at.max(1.0));
        }
    }
}

#[test]
fn spec_mass_from_f_max_matches_the_gm_volume() {
    // docs/reference/plantarflexion.md#gm-muscle: m = ρ · volume · cos(27°) = 0.35869 kg for the
    // GM; F_max = 0.25e6 · PCSA, so ρ · (F_max / tension) · l_CE,opt is the same mass.
    let gm = hill_core::driven::plantarflexion::gm_params();
    let p = hill_core::energy::EnergySpec::default().params(gm.f_max, gm.l_ce_opt).unwrap();
    assert!((p.mass - 0.35869).abs() < 5e-6, "{}", p.mass);
    assert!((gm.f_max - 1474.0).abs() < 0.5, "{}", gm.f_max);
    assert!((hill_core::driven::plantarflexion::gm_mass() - p.mass).abs() < 1e-12);
}
