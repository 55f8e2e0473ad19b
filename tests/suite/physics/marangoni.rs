//! Marangoni force on the fixed points of spec §6.4: the interface-averaged traction, the
//! per-layer force of the spec's table, the kernel's projection, and heat without flow.

use super::heat::{advance, series, L, T_BOTTOM, T_TOP};
use crate::common::case;
use approx::assert_relative_eq;
use pddo::physics::heat::TEMPERATURE;
use pddo::physics::marangoni::MARANGONI_FORCE;
use pddo::physics::marangoni::{tangential_force, traction};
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
        assert!(
            ((-ty) / TRACTION - 1.0).abs() < 0.01,
            "traction {ty} at L/{cells}"
        );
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
        let force = sim.fields.get(MARANGONI_FORCE).unwrap();
        let mid = (cells / 2) as f64 + 0.5;
        for (&x, &f) in sim.points.position[..sim.points.n_fluid].iter().zip(force) {
            if ((x.y / dx) - mid).abs() > 1e-6 {
                continue;
            }
            let layer = ((x.x - 0.5 * L).abs() / dx - 0.5).round() as usize;
            let expected = fractions.get(layer).map_or(0.0, |f| TRACTION * f / dx);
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
    let limits = sim.dt_limits();
    assert_eq!(limits.len(), 1, "only the heat step: {limits:?}");
    assert_eq!(limits[0].effect, "heat");
}

#[test]
fn transient_layer_temperature_and_traction_at_a_tenth_of_a_second() {
    let mut sim = Simulation::new(case("marangoni_layer.toml", &["run.outputs=[]"])).unwrap();
    advance(&mut sim, 0.1);
    sim.refresh_outputs();
    let alpha = 1.2e-6 / (250.0 * 0.5e-4);
    let t = sim.fields.get(TEMPERATURE).unwrap();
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
    assert!(
        (-ty / expected - 1.0).abs() < 0.01,
        "traction {ty}, expected -{expected}"
    );
}

/// A thermo-capillary migration run, sampled every `every` seconds.
struct Migration {
    t_star: Vec<f64>,
    u_star: Vec<f64>,
    jump: Vec<f64>,
    rise: f64,
    mass_error: f64,
    max_density_deviation: f64,
    max_kinetic_energy: f64,
}

impl Migration {
    fn run(case_name: &str, sets: &[&str], end: f64, every: f64) -> Migration {
        let mut sets = sets.to_vec();
        sets.push("run.outputs=[]");
        let mut sim = Simulation::new(case(case_name, &sets)).unwrap();
        let centroid = |sim: &Simulation| diagnostic(sim, "fluids.drop.centroid")[1].as_f64().unwrap();
        let start = centroid(&sim);
        let mut run = Migration {
            t_star: Vec::new(),
            u_star: Vec::new(),
            jump: Vec::new(),
            rise: 0.0,
            mass_error: 0.0,
            max_density_deviation: 0.0,
            max_kinetic_energy: 0.0,
        };
        let mut next = 0.0;
        while sim.time < end * (1.0 - 1e-12) {
            let target = (next + every).min(end);
            let dt = sim.time_step().min(target - sim.time);
            sim.step(dt).unwrap_or_else(|e| panic!("{e}"));
            if sim.time >= target * (1.0 - 1e-12) {
                next = target;
                let number = |name: &str| diagnostic(&sim, name).as_f64().unwrap();
                run.t_star.push(number("t_star"));
                run.u_star.push(number("U_star"));
                run.jump.push(number("pressure_jump.drop"));
                run.max_density_deviation = run.max_density_deviation.max(number("max_density_deviation"));
                run.mass_error = run.mass_error.max(number("mass_error"));
                let energy = number("kinetic_energy");
                assert!(energy.is_finite());
                run.max_kinetic_energy = run.max_kinetic_energy.max(energy);
            }
        }
        run.rise = centroid(&sim) - start;
        run
    }

    /// Mean of a series over t* >= from.
    fn mean_after(&self, values: &[f64], from: f64) -> f64 {
        let kept: Vec<f64> = self
            .t_star
            .iter()
            .zip(values)
            .filter(|(t, _)| **t >= from - 1e-9)
            .map(|(_, v)| *v)
            .collect();
        kept.iter().sum::<f64>() / kept.len() as f64
    }
}

#[test]
fn coarse_migration_rises_towards_the_hot_side() {
    // R/dx = 8, one reference time
    let run = Migration::run(
        "thermocapillary_migration.toml",
        &["domain.spacing=1.8e-4"],
        0.06,
        0.004,
    );
    println!("R/dx = 8: U* {:?}, rise {:e} m", run.u_star, run.rise);
    assert!(run.u_star.iter().skip(1).all(|u| *u > 0.0), "{:?}", run.u_star);
    assert!(run.rise > 0.0);
    assert!(run.mass_error < 1e-12);
}

#[test]
#[ignore = "long (spec 6.5 at R/dx = 16, 12 000 steps, about 2 min); scripts/validate.sh runs it"]
fn thermocapillary_migration_reaches_the_confined_plateau() {
    let run = Migration::run("thermocapillary_migration.toml", &[], 0.12, 0.004);
    let plateau = run.mean_after(&run.u_star, 1.0);
    let jump = run.mean_after(&run.jump, 1.0);
    println!(
        "spec 6.5, R/dx = 16: plateau U* (t* 1-2) {plateau:.4}, jump {jump:.4} Pa (gamma0/R = 6.944), \
         rise {:.3e} m, max density deviation {:.4}, U*(t*) {:?}",
        run.rise, run.max_density_deviation, run.u_star
    );
    assert!((0.14..=0.16).contains(&plateau), "plateau {plateau}");
    assert!((jump / (0.01 / 1.44e-3) - 1.0).abs() < 0.03, "jump {jump}");
    assert!(run.rise > 0.0, "the drop moves towards the hot top");
    assert!(run.mass_error < 1e-12);
}

/// Hard case: stable until `end`, density deviation under 3 %, kinetic energy below that of the
/// whole box moving at U_r, the drop still rising.
fn stays_stable(sets: &[&str], end: f64, reference_velocity: f64) {
    let run = Migration::run("thermocapillary_migration.toml", sets, end, end / 30.0);
    let sim = Simulation::new(case("thermocapillary_migration.toml", sets)).unwrap();
    let box_mass: f64 = sim.points.mass[..sim.points.n_fluid].iter().sum();
    let bound = 0.5 * box_mass * reference_velocity.powi(2);
    println!(
        "hard case {sets:?}: U* {:?}, max density deviation {:.4}, max kinetic energy {:.3e} (bound {bound:.3e})",
        run.u_star, run.max_density_deviation, run.max_kinetic_energy
    );
    assert!(run.max_density_deviation < 0.03, "{}", run.max_density_deviation);
    assert!(run.max_kinetic_energy < bound);
    assert!(*run.u_star.last().unwrap() > 0.0 && run.rise > 0.0);
    assert!(run.mass_error < 1e-12);
}

#[test]
fn ten_times_the_marangoni_and_reynolds_numbers_stay_stable() {
    // |dgamma/dT| 10x: U_r = 0.24 m/s, Re = Ma = 7.2; gamma0 3x keeps gamma(T) > 0 in the box,
    // sound speeds from Eqs. 34/38 with gamma0 / R = 20.8 Pa
    stays_stable(
        &[
            "effects.surface_tension.temperature_coefficient=-0.02",
            "effects.surface_tension.coefficient=0.03",
            "fluids.matrix.sound_speed=2.041",
            "fluids.drop.sound_speed=2.887",
        ],
        2.0 * 0.006,
        0.24,
    );
}

#[test]
#[ignore = "long (R/dx = 8, 50 000 steps at the light drop's acoustic limit, about 3 min); scripts/validate.sh runs it"]
fn density_ratio_1000_migration_stays_stable() {
    // one t_r; drop 1000x lighter than the matrix, rho cp kept (so the thermal limit stays), lambda =
    // 0.005 (a gas bubble), the density-weighted colour (Eq. 62), c from Eq. 38
    stays_stable(
        &[
            "domain.spacing=1.8e-4",
            "fluids.drop.density=0.5",
            "fluids.drop.sound_speed=37.25",
            "fluids.drop.heat_capacity=0.025",
            "fluids.drop.viscosity=1.2e-4",
            "effects.surface_tension.colour=\"density-weighted\"",
        ],
        0.06,
        0.024,
    );
}
