//! The contact-angle measurement: the circle fit against exact circles, and the measured angle,
//! cap height and base width of the lattice-painted caps of spec §6.2 at t = 0.

use crate::common::case;
use approx::assert_relative_eq;
use pddo::contact_angle::{fit_circle, measure};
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
        let wetting = sim.scene.effects.wetting.as_ref().unwrap();
        let contact = measure(&sim.points, &sim.neighbours, wetting).unwrap();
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
