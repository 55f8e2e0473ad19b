//! Marangoni force on the fixed points of spec §6.4: the interface-averaged traction, the
//! per-layer force of the spec's table, the kernel's projection, and heat without flow.

use super::heat::{advance, series, L, T_BOTTOM, T_TOP};
use crate::common::case;
use approx::assert_relative_eq;
use pddo::effects::marangoni::{tangential_force, traction};
use pddo::solver::Simulation;
use pddo::Vec2;

/// |dgamma/dT| |grad T| of the §6.4 layer (N/m^2).
const TRACTION: f64 = 0.002 * 200.0;

/// The layer at L / cells with the steady linear temperature (200 K/m upwards) at t = 0.
fn steady_layer(cells: usize) -> Simulation {
    let spacing = format!("domain.spacing={:e}", L / cells as f64);
    let linear = "initial.temperature={ value = 290.0, at = [0.0, 2.88e-3], gradient = [0.0, 200.0] }";
    let mut sim = Simulation::new(case(
        "marangoni_layer.toml",
        &[&spacing, linear, "run.outputs=[]", "run.end_time=0.0"],
    ))
    .unwrap();
    sim.refresh_outputs();
    sim
}

fn diagnostic(sim: &Simulation, name: &str) -> serde_json::Value {
    sim.diagnostics()
        .into_iter()
        .find(|(n, _)| n == name)
        .unwrap_or_else(|| panic!("no diagnostic {name}"))
        .1
}

#[test]
fn flat_interface_traction_is_dgamma_dt_grad_t_at_every_spacing() {
    for cells in [32, 64, 128] {
        let sim = steady_layer(cells);
        let t = diagnostic(&sim, "marangoni_traction");
        let (tx, ty) = (t[0].as_f64().unwrap(), t[1].as_f64().unwrap());
        println!("dx = L/{cells}: traction ({tx:e}, {ty:e}) N/m^2");
        // dgamma/dT < 0: the force points down the gradient, to the cold bottom
        assert!(ty < 0.0);
        assert!(((-ty) / TRACTION - 1.0).abs() < 0.01, "traction {ty} at L/{cells}");
        assert!(tx.abs() < 1e-9 * TRACTION, "normal component {tx}");
        let magnitude = diagnostic(&sim, "marangoni_traction_magnitude").as_f64().unwrap();
        assert_relative_eq!(magnitude, tx.hypot(ty), max_relative = 1e-12);
    }
}

#[test]
fn per_layer_force_matches_the_spec_table() {
    // spec §6.4: 0.4 x {0.362346, 0.130058, 0.007597} / dx at 0.5, 1.5, 2.5 dx on both sides
    let fractions = [0.362346, 0.130058, 0.007597];
    for cells in [32, 64, 128] {
        let sim = steady_layer(cells);
        let dx = L / cells as f64;
        let force = sim.fields.marangoni_force.as_ref().unwrap();
        let mid = (cells / 2) as f64 + 0.5;
        for i in 0..sim.points.n_fluid {
            let x = sim.points.position[i];
            if ((x.y / dx) - mid).abs() > 1e-6 {
                continue;
            }
            let layer = ((x.x - 0.5 * L).abs() / dx - 0.5).round() as usize;
            let expected = fractions.get(layer).map_or(0.0, |f| TRACTION * f / dx);
            let f = force[i];
            assert!(f.x.abs() < 1e-9 * TRACTION / dx, "tangential only: {f:?}");
            assert!(
                (-f.y - expected).abs() <= 1e-4 * TRACTION / dx,
                "L/{cells}, layer {layer}: {} N/m^3, spec {expected}",
                -f.y
            );
        }
    }
}

#[test]
fn projection_removes_the_normal_part_and_ignores_the_normal_sign() {
    let gradient = [Vec2::new(3.0, 4.0), Vec2::new(3.0, 4.0), Vec2::new(1.0, 0.0)];
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let normals = [Vec2::new(s, s), Vec2::new(-s, -s), Vec2::new(0.0, 1.0)];
    let delta = [2.0, 2.0, 0.0];
    let mut force = [Vec2::new(9.0, 9.0); 3];
    tangential_force(-0.5, &gradient, &normals, &delta, &mut force);
    // tangential part of (3, 4) on the 45° line is (-0.5, 0.5); times dgamma/dT delta = -1
    for f in &force[..2] {
        assert_relative_eq!(f.x, 0.5, max_relative = 1e-12);
        assert_relative_eq!(f.y, -0.5, max_relative = 1e-12);
    }
    assert_eq!(force[2], Vec2::zeros(), "no force off the interface");
    let t = traction(&force, &delta, &[1.0, 3.0, 5.0]);
    // sum F V / sum delta V = (0.5 (1 + 3), -0.5 (1 + 3)) / (2 (1 + 3))
    assert_relative_eq!(t.x, 0.25, max_relative = 1e-12);
    assert_relative_eq!(t.y, -0.25, max_relative = 1e-12);
}

#[test]
fn heat_with_marangoni_and_no_flow_allocates_no_flow_fields() {
    let sim = steady_layer(16);
    assert_eq!(sim.fields.names(), ["temperature", "normal", "marangoni_force"]);
    assert!(sim.plan.effects.iter().all(|e| *e != "flow"));
    assert_eq!(sim.plan.dt_limits.len(), 1, "only the thermal limit: {:?}", sim.plan.dt_limits);
}

#[test]
fn transient_layer_temperature_and_traction_at_a_tenth_of_a_second() {
    let mut sim = Simulation::new(case("marangoni_layer.toml", &["run.outputs=[]"])).unwrap();
    advance(&mut sim, 0.1);
    sim.refresh_outputs();
    let alpha = 1.2e-6 / (250.0 * 0.5e-4);
    let t = sim.fields.temperature.as_ref().unwrap();
    let dx = sim.points.spacing;
    let centre_line = (0..sim.points.n_fluid)
        .filter(|&i| (sim.points.position[i].x - 0.5 * L).abs() < dx)
        .map(|i| (t[i] - series(sim.points.position[i].y, 0.1, alpha)).abs())
        .fold(0.0, f64::max);
    let ty = diagnostic(&sim, "marangoni_traction")[1].as_f64().unwrap();
    println!("t = 0.1 s: centre-line max |T - series| = {centre_line:e} K, traction {ty:e} N/m^2");
    assert!(centre_line < 1e-3, "centre line {centre_line} K");
    // averaged over the interface, dT/dy integrates to (T_top - T_bottom) / L at any time
    let expected = 0.002 * (T_TOP - T_BOTTOM) / L;
    assert!((-ty / expected - 1.0).abs() < 0.01, "traction {ty}, expected -{expected}");
}
