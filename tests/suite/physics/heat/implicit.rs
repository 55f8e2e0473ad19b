//! Conduction on fixed points with the default numerics (quadratic image walls, Crank–Nicolson):
//! second order in the max norm against analytic series, for Dirichlet and insulated walls,
//! their corners, a step and a smooth start; uniformity across an insulated direction; the
//! explicit option at the operator's stability bound; exact energy balance.

use super::series::Bar;
use super::{advance, line_spread};
use crate::common::case;
use pddo::physics::heat::TEMPERATURE;
use pddo::solver::Simulation;

const BAR: f64 = 0.012;
const ALPHA: f64 = 1e-6;

/// Run `cases/NAME` at `cells` cells across `across` (m) with `overrides` to its end time;
/// the simulation at the end.
fn run(name: &str, across: f64, cells: usize, overrides: &[&str]) -> Simulation {
    let spacing = format!("domain.spacing={:e}", across / cells as f64);
    let mut all = vec![spacing.as_str(), "run.outputs=[]"];
    all.extend_from_slice(overrides);
    let mut sim = Simulation::new(case(name, &all)).unwrap();
    let end = sim.scene.run.end_time;
    advance(&mut sim, end);
    sim
}

/// Max |T - exact(x, y)| over the fluid points.
fn max_error(sim: &Simulation, exact: impl Fn(f64, f64) -> f64) -> f64 {
    let t = sim.fields.get(TEMPERATURE).unwrap();
    (0..sim.points.n_fluid)
        .map(|i| {
            let x = sim.points.position[i];
            (t[i] - exact(x.x, x.y)).abs()
        })
        .fold(0.0, f64::max)
}

/// The observed orders between successive halvings of dx.
fn orders(errors: &[f64]) -> Vec<f64> {
    errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect()
}

const BAR_Y: &[&str] = &[
    "domain.size=[0.002,0.012]",
    "walls.left.temperature=\"insulated\"",
    "walls.right.temperature=\"insulated\"",
    "walls.bottom.temperature=300.0",
    "walls.top.temperature=310.0",
];

#[test]
fn the_bar_converges_at_second_order_in_both_orientations_and_stays_uniform() {
    let exact = Bar::dirichlet(BAR, ALPHA, 300.0, 310.0, 300.0, 0.0);
    for (orientation, overrides) in [("x", &[][..]), ("y", BAR_Y)] {
        let mut errors = Vec::new();
        for cells in [30, 60, 120] {
            let sim = run("conduction_bar.toml", BAR, cells, overrides);
            let t = sim.time;
            let error = match orientation {
                "x" => max_error(&sim, |x, _| exact.at(x, t)),
                _ => max_error(&sim, |_, y| exact.at(y, t)),
            };
            let across = match orientation {
                "x" => line_spread(&sim, |x| x.x),
                _ => line_spread(&sim, |x| x.y),
            };
            println!(
                "bar along {orientation}, {cells} cells: max error {error:.3e} K, spread {across:.2e} K"
            );
            // 1e-6 of the 10 K between the walls
            assert!(
                across <= 1e-5,
                "{orientation}, {cells} cells: spread {across:e} K"
            );
            errors.push(error);
        }
        let orders = orders(&errors);
        println!("bar along {orientation}: orders {orders:?}");
        assert!(
            orders.iter().all(|&p| p >= 1.9),
            "{orientation}: {errors:?}, orders {orders:?}"
        );
    }
}

#[test]
fn the_mixed_plate_converges_at_second_order() {
    let (lx, ly) = (0.006, 0.004);
    let (x_factor, y_factor) = (
        Bar::insulated(lx, ALPHA, 0.0, 1.0, 0.0),
        Bar::insulated(ly, ALPHA, 0.0, 1.0, 0.0),
    );
    let mut errors = Vec::new();
    for cells in [15, 30, 60] {
        let sim = run("conduction_plate.toml", lx, cells, &[]);
        let t = sim.time;
        // distances from the Dirichlet right and top walls
        let error = max_error(&sim, |x, y| {
            310.0 - 10.0 * x_factor.at(lx - x, t) * y_factor.at(ly - y, t)
        });
        println!("mixed plate, {cells} cells: max error {error:.3e} K");
        errors.push(error);
    }
    let orders = orders(&errors);
    println!("mixed plate: orders {orders:?}");
    assert!(orders.iter().all(|&p| p >= 1.9), "{errors:?}, orders {orders:?}");
}

#[test]
fn a_smooth_start_converges_at_second_order() {
    // Dirichlet left wall, insulated right: a linear start that meets the wall value
    let overrides = [
        "walls.right.temperature=\"insulated\"",
        "initial.temperature={value=300.0,at=[0.0,0.0],gradient=[1000.0,0.0]}",
    ];
    let exact = Bar::insulated(BAR, ALPHA, 300.0, 300.0, 1000.0);
    let mut errors = Vec::new();
    for cells in [30, 60, 120] {
        let sim = run("conduction_bar.toml", BAR, cells, &overrides);
        let t = sim.time;
        let error = max_error(&sim, |x, _| exact.at(x, t));
        println!("smooth start, {cells} cells: max error {error:.3e} K");
        errors.push(error);
    }
    let orders = orders(&errors);
    println!("smooth start: orders {orders:?}");
    assert!(orders.iter().all(|&p| p >= 1.9), "{errors:?}, orders {orders:?}");
}

#[test]
fn the_explicit_option_runs_at_the_measured_bound_and_agrees_with_the_implicit_step() {
    let implicit = run("conduction_bar.toml", BAR, 30, &[]);
    let explicit = run(
        "conduction_bar.toml",
        BAR,
        30,
        &["numerics.heat_scheme=\"explicit\""],
    );
    let eq126 = 0.125 * (BAR / 30.0_f64).powi(2) / ALPHA;
    let dt = explicit.time_step();
    println!("explicit dt {dt:e} s, Eq. 126 {eq126:e} s ({:.1}x)", dt / eq126);
    assert!(dt > 5.0 * eq126, "{dt:e} against Eq. 126's {eq126:e}");
    let (a, b) = (
        implicit.fields.get(TEMPERATURE).unwrap(),
        explicit.fields.get(TEMPERATURE).unwrap(),
    );
    let difference = (0..implicit.points.n_fluid)
        .map(|i| (a[i] - b[i]).abs())
        .fold(0.0, f64::max);
    println!("explicit - implicit at the end: {difference:.3e} K");
    // forward Euler at the bound: first order in dt, within the spatial error (1.6e-2 K here)
    assert!(difference < 5e-2, "{difference:e}");
    // 20 % above the bound the forward Euler step blows up
    let unstable = format!("numerics.time_step={:e}", 1.2 * dt / 0.9);
    let spacing = format!("domain.spacing={:e}", BAR / 30.0);
    let mut sim = Simulation::new(case(
        "conduction_bar.toml",
        &[
            &spacing,
            "run.outputs=[]",
            "numerics.heat_scheme=\"explicit\"",
            &unstable,
        ],
    ))
    .unwrap();
    let failed = (0..20_000).any(|_| {
        let dt = sim.time_step();
        sim.step(dt).is_err()
    });
    assert!(
        failed,
        "forward Euler 1.2 x beyond the measured bound stayed bounded"
    );
}

#[test]
fn an_insulated_box_keeps_its_energy_to_round_off() {
    let sim = run(
        "conduction_inclusion.toml",
        5.76e-3,
        64,
        &[
            "walls.bottom.temperature=\"insulated\"",
            "walls.top.temperature=\"insulated\"",
        ],
    );
    let d: std::collections::HashMap<_, _> = sim
        .diagnostics()
        .into_iter()
        .map(|(k, v)| (k, v.as_f64().unwrap()))
        .collect();
    println!("insulated inclusion: energy error {:e}", d["energy_error"]);
    assert!(d["energy_error"].abs() < 1e-12, "{}", d["energy_error"]);
}
