//! What the effects can resolve, refused before a run starts: a drop under 6 points across
//! (`physics/surface_tension/resolution.rs`) and a wetting body that settles under 5 points
//! high (`physics/wetting/resolution.rs`), by `Simulation::new` and by `pddo check`.

use crate::common::{case, pddo_bin, repo};
use pddo::kernels::points::MaterialPoints;
use pddo::physics::surface_tension::resolution::MIN_POINTS_ACROSS;
use pddo::solver::Simulation;
use std::process::Command;

#[test]
fn a_drop_under_six_points_across_is_refused_naming_the_spacing() {
    // 13 mm high at dx = 2.5 mm: 5 points; at 2 mm: 6
    let coarse = case("wetting_90.toml", &["domain.spacing=2.5e-3"]);
    let e = Simulation::new(coarse).err().expect("refused");
    assert_eq!(e.key, "domain.spacing");
    assert!(e.message.contains("regions[0] (liquid"), "{}", e.message);
    assert!(e.message.contains("5 points across"), "{}", e.message);
    assert!(
        e.message.contains(&format!("from {MIN_POINTS_ACROSS} points")),
        "{}",
        e.message
    );
    assert!(
        e.message.contains("domain.spacing <= 2.083e-3 m"),
        "{}",
        e.message
    );
    Simulation::new(case("wetting_90.toml", &["domain.spacing=2e-3"])).expect("6 points across run");
}

#[test]
fn check_refuses_an_unresolved_drop_with_exit_2() {
    let o = Command::new(pddo_bin())
        .arg("check")
        .arg(repo().join("cases/wetting_90.toml"))
        .args(["--set", "domain.spacing=2.5e-3"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("wetting_90.toml: domain.spacing: regions[0]"),
        "{stderr}"
    );
}

#[test]
fn without_surface_tension_a_thin_body_is_not_refused() {
    let mut thin = case("wetting_90.toml", &["domain.spacing=2.5e-3"]);
    thin.effects.sections.remove("wetting");
    thin.effects.sections.remove("surface_tension");
    let points = MaterialPoints::from_scene(&thin);
    assert!(points.phase.contains(&1));
    pddo::physics::surface_tension::resolution::require_resolved_bodies(&thin, &points)
        .expect("no curvature to resolve");
}

#[test]
fn a_wetting_body_that_settles_under_five_points_high_is_refused_with_its_cap_height() {
    // the liquid of wetting_90 at dx = 2 mm goes to a 30° cap of its painted area A:
    // r = sqrt(A / (theta - sin theta cos theta)), height r (1 - cos theta)
    let scene = case(
        "wetting_90.toml",
        &["domain.spacing=2e-3", "effects.wetting.contact_angle=30.0"],
    );
    let points = MaterialPoints::from_scene(&scene);
    let dx = scene.domain.spacing;
    let area = points.phase[..points.n_fluid].iter().filter(|&&p| p == 1).count() as f64 * dx * dx;
    let theta = 30f64.to_radians();
    let height = (area / (theta - theta.sin() * theta.cos())).sqrt() * (1.0 - theta.cos());
    let e = Simulation::new(scene).err().expect("refused");
    assert_eq!(e.key, "domain.spacing");
    let expected = format!(
        "settles at the contact angle 30° {} points high ({height:.3e} m)",
        (height / dx * 10.0).round() / 10.0
    );
    assert!(e.message.contains(&expected), "{} / {expected}", e.message);
    assert!(
        e.message
            .contains(&format!("set domain.spacing <= {:.3e} m", height / 5.0)),
        "{}",
        e.message
    );
    Simulation::new(case(
        "wetting_90.toml",
        &["domain.spacing=1e-3", "effects.wetting.contact_angle=30.0"],
    ))
    .expect("the same cap at 1 mm is resolved");
}

#[test]
fn a_wetting_body_flattened_by_gravity_below_five_points_is_refused() {
    // the puddle height 2 l_c sin(theta / 2), l_c = sqrt(gamma / (Delta rho g))
    let scene = case("wetting_90.toml", &["effects.gravity.acceleration=[0.0, -500.0]"]);
    let gamma = pddo::physics::surface_tension::SurfaceTension::of(&scene)
        .unwrap()
        .coefficient;
    let delta_rho = scene.fluids[1].density - scene.fluids[0].density;
    let puddle = 2.0 * (gamma / (delta_rho * 500.0)).sqrt() * 45f64.to_radians().sin();
    let e = Simulation::new(scene).err().expect("refused");
    assert!(e.message.contains("flattened by gravity"), "{}", e.message);
    assert!(
        e.message.contains(&format!("({puddle:.3e} m")),
        "{} / {puddle:.3e}",
        e.message
    );
}
