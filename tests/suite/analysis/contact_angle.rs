//! The contact-angle measurement: the circle fit against exact circles, and the measured angle,
//! cap height and base width of the lattice-painted caps of spec §6.2 at t = 0.

use crate::common::case;
use approx::assert_relative_eq;
use pddo::analysis::contact_angle::{fit_circle, measure};
use pddo::physics::wetting::TRANSITION_SPACINGS;
use pddo::solver::Simulation;
use pddo::Vec2;

#[test]
fn circle_fit_is_exact_on_a_circle_arc() {
    let (centre, radius) = (Vec2::new(0.3, -0.2), 0.7);
    let arc: Vec<Vec2> = (0..20)
        .map(|k| {
            let t = 0.4 + 0.05 * k as f64;
            centre + radius * Vec2::new(t.cos(), t.sin())
        })
        .collect();
    let (c, r) = fit_circle(&arc).unwrap();
    assert!((c - centre).norm() < 1e-9, "{c}");
    assert_relative_eq!(r, radius, epsilon = 1e-9);
    assert!(fit_circle(&arc[..2]).is_none());
    let line: Vec<Vec2> = (0..5).map(|k| Vec2::new(k as f64, 2.0 * k as f64)).collect();
    assert!(fit_circle(&line).is_none(), "collinear points have no circle");
}

#[test]
fn painted_caps_measure_their_angle() {
    // (case, prescribed angle, exact cap height and base width of the painted circle)
    let caps = [
        ("triple_line_90.toml", 90.0, 0.0125, 0.025),
        ("triple_line_30.toml", 30.0, 0.0069737, 0.0520522),
    ];
    for (name, angle, height, width) in caps {
        let sim = Simulation::new(case(name, &[])).unwrap();
        let wetting = pddo::physics::wetting::Wetting::of(&sim.scene).unwrap();
        let contact = measure(
            &sim.points,
            &sim.neighbours,
            wetting.fluid as u8,
            &wetting.walls,
            TRANSITION_SPACINGS * sim.points.spacing,
        )
        .unwrap();
        let dx = sim.points.spacing;
        println!(
            "{name} at t = 0: angle {:.2} deg (painted {angle}), cap height {:.3} mm ({:.3}), \
             base width {:.2} mm ({:.2})",
            contact.angle_deg,
            contact.cap_height * 1e3,
            height * 1e3,
            contact.base_width * 1e3,
            width * 1e3
        );
        // the lattice staircase of the painted circle, not the fit, limits these
        assert!((contact.angle_deg - angle).abs() < 2.5, "{contact:?}");
        assert!((contact.cap_height - height).abs() < 0.5 * dx, "{contact:?}");
        assert!((contact.base_width - width).abs() < 2.0 * dx, "{contact:?}");
    }
}

/// Largest errors (angle in degrees, relative base width) of the measurement on the exact
/// 150 deg caps of spec §6.3's discrete area (22 x 13 mm: R = 9.682 mm) painted at spacing `dx`
/// with their centres at four sub-lattice heights (0, 1/4, 1/2, 3/4 dx above 8.385 mm), the
/// half base width kept.
fn painted_150_deg_cap_errors(dx: f64) -> (f64, f64) {
    let half_base: f64 = 0.0048409;
    let (mut angle, mut width) = (0.0f64, 0.0f64);
    for k in 0..4 {
        let centre = 0.008385 + 0.25 * k as f64 * dx;
        let radius = half_base.hypot(centre);
        let region = format!(
            "regions.0={{ fluid = \"liquid\", circle = {{ center = [0.05, {centre}], radius = {radius} }} }}"
        );
        let sim = Simulation::new(case(
            "wetting_150.toml",
            &[&format!("domain.spacing={dx}"), &region],
        ))
        .unwrap();
        let wetting = pddo::physics::wetting::Wetting::of(&sim.scene).unwrap();
        let contact = measure(
            &sim.points,
            &sim.neighbours,
            wetting.fluid as u8,
            &wetting.walls,
            TRANSITION_SPACINGS * sim.points.spacing,
        )
        .unwrap();
        let exact = (-centre / radius).acos().to_degrees();
        angle = angle.max((contact.angle_deg - exact).abs());
        width = width.max((contact.base_width / (2.0 * half_base) - 1.0).abs());
    }
    (angle, width)
}

/// What the measurement resolves at 150 deg (issue 4's wetting_150 at dx = 1e-3, R/dx 9.7): on
/// exact caps its error is up to 1.55 deg and 5.5 % in base width (w = 2 R sin theta moves
/// about 3 % per degree there, so issue 4's 3 % on w is tighter than its 3 deg); at dx = 5e-4
/// 0.57 deg and 1.9 %, at 2.5e-4 0.14 deg and 0.5 %.
#[test]
fn the_150_deg_cap_is_measured_to_a_degree_at_r_over_dx_10_and_converges() {
    let errors: Vec<(f64, f64)> = [1e-3, 5e-4, 2.5e-4]
        .iter()
        .map(|&dx| painted_150_deg_cap_errors(dx))
        .collect();
    println!("largest (angle deg, relative width) errors at dx 1e-3, 5e-4, 2.5e-4: {errors:?}");
    assert!(errors[0].0 < 2.0 && errors[0].1 < 0.06, "{errors:?}");
    assert!(errors[1].0 < 0.7 && errors[1].1 < 0.025, "{errors:?}");
    assert!(errors[2].0 < 0.2 && errors[2].1 < 0.007, "{errors:?}");
    assert!(
        errors[0].1 > 0.03,
        "at R/dx 9.7 the width error exceeds 3 %: {errors:?}"
    );
}

#[test]
fn summary_reports_the_contact_of_the_wetting_fluid() {
    let sim = Simulation::new(case("triple_line_90.toml", &[])).unwrap();
    let d: std::collections::HashMap<String, serde_json::Value> = sim.diagnostics().into_iter().collect();
    for key in [
        "contact_angle_deg.liquid",
        "cap_height.liquid",
        "base_width.liquid",
    ] {
        assert!(
            d.get(key).and_then(|v| v.as_f64()).is_some_and(f64::is_finite),
            "{key}: {d:?}"
        );
    }
}

/// `cases/wetting_150_fine.toml` is measured against the 150 deg cap of `wetting_150.toml`'s
/// discrete liquid area (22 x 13 mm): at half the spacing it must paint the same area, and its
/// box must hold that cap (R = 9.682 mm, centre 8.385 mm above the wall) with gas around it.
#[test]
fn wetting_150_fine_paints_the_area_of_wetting_150() {
    let liquid = |name: &str| {
        let sim = Simulation::new(case(name, &[])).unwrap();
        let phase = sim.scene.fluids.iter().position(|f| f.name == "liquid").unwrap() as u8;
        let dx = sim.scene.domain.spacing;
        let points = &sim.points;
        let n = points.phase[..points.n_fluid]
            .iter()
            .filter(|&&p| p == phase)
            .count();
        (n as f64 * dx * dx, sim.scene.domain.size)
    };
    let (coarse, _) = liquid("wetting_150.toml");
    let (fine, size) = liquid("wetting_150_fine.toml");
    assert_relative_eq!(fine, coarse, max_relative = 1e-9);
    assert_relative_eq!(coarse, 0.022 * 0.013, max_relative = 1e-9);
    let (radius, centre) = (0.009682, 0.008385);
    assert!(
        size[0] > 2.0 * radius + 0.02 && size[1] > centre + radius + 0.01,
        "{size:?}"
    );
}
