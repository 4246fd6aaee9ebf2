//! The site elbow (docs/reference/site-elbow.md, `geometry = "sites"`): lengths and lever arms from
//! the attachment points, and the run it drives.

use approx::assert_relative_eq;
use hill_core::arm::{Geometry, SampleTimes, Tolerances, sites};
use hill_core::{ArmScenario, ModelVariant};

fn scenario(a_e: f64) -> ArmScenario {
    let mut s = ArmScenario::default();
    s.arm.geometry = Geometry::Sites;
    s.arm.a_e = a_e;
    s
}

/// Distance between the upper-arm point (−a, 0) and the forearm point (c, 0) rotated by φ.
fn distance(a: f64, c: f64, phi: f64) -> f64 {
    let (x, y) = (c * phi.cos(), c * phi.sin());
    ((x + a).powi(2) + y * y).sqrt()
}

#[test]
fn lengths_and_lever_arms_follow_the_attachment_points() {
    let model = scenario(0.2655).model(ModelVariant::Haeufle2014).unwrap();
    for deg in [0.0, 30.0, 45.0, 90.0, 135.0, 170.0] {
        let phi = f64::to_radians(deg);
        let y = [phi, 0.0, 0.05, 0.05];
        let [f, e] = model.muscle_samples(&y).unwrap();
        // The closed forms of docs/reference/site-elbow.md#path-lengths-and-lever-arms, and the
        // points' distance computed independently.
        let l_flex = (0.25f64.powi(2) + 0.03f64.powi(2) + 2.0 * 0.25 * 0.03 * phi.cos()).sqrt();
        let l_ext =
            (0.2655f64.powi(2) + 0.025f64.powi(2) - 2.0 * 0.2655 * 0.025 * phi.cos()).sqrt();
        assert_relative_eq!(f.l_mtc, l_flex, max_relative = 1e-15);
        assert_relative_eq!(e.l_mtc, l_ext, max_relative = 1e-15);
        assert_relative_eq!(f.l_mtc, distance(0.25, 0.03, phi), max_relative = 1e-14);
        assert_relative_eq!(e.l_mtc, distance(0.2655, -0.025, phi), max_relative = 1e-14);
        // r = −dl/dφ by central differences.
        let h = 1e-6;
        let fd = |a, c| -(distance(a, c, phi + h) - distance(a, c, phi - h)) / (2.0 * h);
        assert_relative_eq!(f.lever_arm, fd(0.25, 0.03), epsilon = 1e-9);
        assert_relative_eq!(e.lever_arm, fd(0.2655, -0.025), epsilon = 1e-9);
        // Both pull: the flexor flexes (r > 0) and the extensor extends (r < 0) for 0 < φ < π.
        if deg > 0.0 {
            assert!(f.lever_arm > 0.0 && e.lever_arm < 0.0);
        }
    }
    assert_eq!(sites::A_E, ArmScenario::default().arm.a_e);
}

#[test]
fn polynomials_stay_the_default_and_a_e_is_checked() {
    assert_eq!(ArmScenario::default().arm.geometry, Geometry::Polynomials);
    assert_eq!(Geometry::from_name("sites"), Some(Geometry::Sites));
    assert_eq!(Geometry::from_name("polynomials"), Some(Geometry::Polynomials));
    let err = scenario(0.02).model(ModelVariant::Haeufle2014).unwrap_err();
    assert!(err.to_string().contains("a_e = 0.02"), "{err}");
    assert!(scenario(f64::NAN).model(ModelVariant::Haeufle2014).is_err());
}

#[test]
fn the_site_elbow_swings_up_and_settles_near_135_degrees() {
    // docs/reference/site-elbow.md#forearm-and-muscles: a_e = 0.2655 m puts the static equilibrium
    // near 135°.
    for variant in ModelVariant::ALL {
        let model = scenario(0.2655).model(variant).unwrap();
        let mut last = None;
        let summary = model
            .simulate(
                Tolerances { rtol: 1e-9, atol: 1e-12 },
                SampleTimes::At(&[0.9, 1.0]),
                &mut |s| last = Some(*s),
            )
            .unwrap();
        let end = last.unwrap();
        println!("{variant:?}: {summary:?}");
        assert!(summary.t_reach_s.is_some());
        assert!((end.phi_deg - 135.0).abs() < 5.0, "{}", end.phi_deg);
        assert!(summary.phi_max_deg < 180.0);
    }
}
