//! Heat conduction against the analytic series of spec §6.4, the wall stencils compared, and
//! the modules of `effects::heat`.

mod bond_conductivity;
mod implicit;
pub(crate) mod series;

use crate::common::case;
use pddo::physics::heat::TEMPERATURE;
use pddo::solver::Simulation;

pub(crate) const T_BOTTOM: f64 = 289.424;
pub(crate) const T_TOP: f64 = 290.576;
pub(crate) const L: f64 = 5.76e-3;

/// The largest spread of T over the fluid points of one lattice line, the lines told apart by
/// `coordinate(x) / dx` rounded down (the coordinate the solution depends on).
pub(crate) fn line_spread(sim: &Simulation, coordinate: impl Fn(pddo::Vec2) -> f64) -> f64 {
    let t = sim.fields.get(TEMPERATURE).unwrap();
    let n = sim.points.n_fluid;
    let mut lines: std::collections::BTreeMap<i64, (f64, f64)> = Default::default();
    for (x, &ti) in sim.points.position[..n].iter().zip(&t[..n]) {
        let line = lines
            .entry((coordinate(*x) / sim.points.spacing).floor() as i64)
            .or_insert((f64::INFINITY, f64::NEG_INFINITY));
        *line = (line.0.min(ti), line.1.max(ti));
    }
    lines.values().map(|(lo, hi)| hi - lo).fold(0.0, f64::max)
}

/// Advance to `end` with the plan's dt, shortening the last step.
pub(crate) fn advance(sim: &mut Simulation, end: f64) {
    while sim.time < end * (1.0 - 1e-12) {
        let dt = sim.time_step().min(end - sim.time);
        sim.step(dt).unwrap_or_else(|e| panic!("{e}"));
    }
}

/// Spec §6.4: T(y, t) for a uniform initial T_bottom, Dirichlet bottom/top.
pub(crate) fn series(y: f64, t: f64, alpha: f64) -> f64 {
    let dt = T_TOP - T_BOTTOM;
    let mut sum = T_BOTTOM + dt * y / L;
    for n in 1..400 {
        let nf = n as f64;
        let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
        sum += 2.0 * dt * sign / (nf * std::f64::consts::PI)
            * (nf * std::f64::consts::PI * y / L).sin()
            * (-nf * nf * std::f64::consts::PI.powi(2) * alpha * t / (L * L)).exp();
    }
    sum
}

/// Max |T - analytic| / (T_top - T_bottom) over the fluid points at t = 0.1 s.
fn conduction_error(cells: usize, extrapolation: &str) -> f64 {
    let spacing = format!("domain.spacing={:e}", L / cells as f64);
    let rule = format!("numerics.temperature_extrapolation=\"{extrapolation}\"");
    let mut sim =
        Simulation::new(case("marangoni_layer.toml", &[&spacing, &rule, "run.outputs=[]"])).unwrap();
    advance(&mut sim, 0.1);
    let alpha = 1.2e-6 / (250.0 * 0.5e-4);
    let t = sim.fields.get(TEMPERATURE).unwrap();
    (0..sim.points.n_fluid)
        .map(|i| (t[i] - series(sim.points.position[i].y, 0.1, alpha)).abs())
        .fold(0.0, f64::max)
        / (T_TOP - T_BOTTOM)
}

#[test]
fn series_solution_is_consistent() {
    let alpha = 9.6e-5;
    assert!((series(0.3 * L, 0.0, alpha) - T_BOTTOM).abs() < 2e-3);
    // first-mode factor at t = 0.1 s is 0.0575 (spec §6.4)
    let factor = (-std::f64::consts::PI.powi(2) * alpha * 0.1 / (L * L)).exp();
    assert!((factor - 0.0575).abs() < 5e-4, "{factor}");
}

#[test]
fn conduction_matches_analytic_series_at_second_order() {
    let errors: Vec<f64> = [16, 32, 64]
        .iter()
        .map(|&n| conduction_error(n, "quadratic"))
        .collect();
    let order = (errors[0] / errors[2]).log2() / 2.0;
    println!("spec 6.4 max error / dT at L/16, L/32, L/64: {errors:?}, order {order:.2}");
    // spec 6.4: within 1e-3 K of the series at L/64
    assert!(
        errors[2] * (T_TOP - T_BOTTOM) < 1e-3,
        "error at L/64 = {:e} K",
        errors[2] * (T_TOP - T_BOTTOM)
    );
    assert!(order >= 1.9, "{errors:?}");
}

#[test]
fn quadratic_walls_are_more_accurate_than_linear_and_mirror() {
    let errors = ["quadratic", "linear", "mirror"].map(|rule| conduction_error(32, rule));
    println!("conduction max error / dT at L/32, quadratic, linear, mirror: {errors:?}");
    assert!(errors[0] < errors[1] && errors[1] < errors[2], "{errors:?}");
}
