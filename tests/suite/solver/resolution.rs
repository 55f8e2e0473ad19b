//! What the method can resolve (`crates/pddo/src/solver/resolution.rs`): the bodies of the painted lattice against
//! their shapes, and the refusal of a drop under 6 points across.

use crate::common::{case, pddo_bin, repo};
use pddo::kernels::points::MaterialPoints;
use pddo::solver::resolution::{bodies, MIN_POINTS_ACROSS};
use pddo::solver::Simulation;
use std::process::Command;

fn lattice(rows: &[&str]) -> (Vec<u8>, [usize; 2]) {
    // rows top to bottom, as drawn; storage is y outer from the bottom
    let phase = rows
        .iter()
        .rev()
        .flat_map(|r| r.bytes().map(|b| b - b'0'))
        .collect();
    (phase, [rows[0].len(), rows.len()])
}

#[test]
fn a_body_is_as_many_points_across_as_its_narrower_longest_run() {
    let (phase, counts) = lattice(&[
        "0000000000",
        "0011100000",
        "0111110000",
        "0111110011",
        "0011100011",
    ]);
    let found = bodies(&phase, counts, [false, false]);
    let of = |p: u8| -> Vec<usize> {
        let mut v: Vec<usize> = found
            .iter()
            .filter(|b| b.phase == p)
            .map(|b| b.points_across)
            .collect();
        v.sort();
        v
    };
    // the disc is 5 wide and 4 high, the square 2 by 2; the gas around both is one body
    assert_eq!(of(1), vec![2, 4]);
    assert_eq!(of(0), vec![5]);
}

#[test]
fn a_body_across_a_period_is_one_body() {
    let (phase, counts) = lattice(&["110000011", "110000011"]);
    let closed = bodies(&phase, counts, [false, false]);
    assert_eq!(closed.iter().filter(|b| b.phase == 1).count(), 2);
    let periodic = bodies(&phase, counts, [true, false]);
    let liquid: Vec<_> = periodic.iter().filter(|b| b.phase == 1).collect();
    assert_eq!(liquid.len(), 1);
    // the rows wrap: 4 points in a row across the period, 2 in a column
    assert_eq!(liquid[0].points_across, 2);
}

#[test]
fn the_painted_cap_of_a_shipped_case_has_its_height_in_points() {
    // wetting_90 paints 22 x 13 mm at dx = 1 mm: 22 points along the wall, 13 high
    let scene = case("wetting_90.toml", &[]);
    let points = MaterialPoints::from_scene(&scene);
    let found = bodies(
        &points.phase[..points.n_fluid],
        scene.lattice_counts(),
        [false, false],
    );
    let liquid: Vec<_> = found.iter().filter(|b| b.phase == 1).collect();
    assert_eq!(liquid.len(), 1);
    assert_eq!(liquid[0].points_across, 13);
}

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
    pddo::solver::resolution::require_resolved_bodies(&thin, &points).expect("no curvature to resolve");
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
