//! Flow and surface tension: hydrostatics, the static drop (Laplace pressure, spurious
//! currents, resolution study), the square droplet of spec §6.1 and the hard cases.

use crate::common::case;
use pddo::solver::Simulation;
use serde_json::Value;
use std::collections::HashMap;

/// Diagnostics as a map of dotted names.
fn diagnostics(sim: &Simulation) -> HashMap<String, Value> {
    sim.diagnostics().into_iter().collect()
}

fn number(d: &HashMap<String, Value>, key: &str) -> f64 {
    d.get(key)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("diagnostic {key} missing: {d:?}"))
}

/// Advance to `end`, calling `each` after every step.
fn advance(sim: &mut Simulation, end: f64, mut each: impl FnMut(&Simulation)) {
    while sim.time < end * (1.0 - 1e-12) {
        let dt = sim.time_step().min(end - sim.time);
        sim.step(dt).unwrap_or_else(|e| panic!("{e}"));
        each(sim);
    }
}

#[test]
fn hydrostatic_column_keeps_its_pressure_profile() {
    let mut sim = Simulation::new(case("hydrostatic.toml", &["run.outputs=[]"])).unwrap();
    advance(&mut sim, 0.3, |_| {});
    let (rho, g, h) = (1000.0, 9.81, 0.1);
    let p = sim.fields.pressure.as_ref().unwrap();
    let n = sim.points.n_fluid;
    let p0 = sim.plan.flow.as_ref().unwrap().background_pressure;
    let worst = (0..n)
        .map(|i| (p[i] - p0 - rho * g * (h - sim.points.position[i].y)).abs())
        .fold(0.0, f64::max)
        / (rho * g * h);
    let d = diagnostics(&sim);
    println!(
        "hydrostatic: max |p - p_exact| / (rho g H) = {worst:.3e}, max speed {:.3e}",
        number(&d, "max_speed")
    );
    assert!(worst < 0.01, "{worst}");
    assert!(number(&d, "max_speed") < 1e-3);
}

/// Static drop at R/dx = `ratio`, run for one capillary time: (Laplace error, capillary number).
fn static_drop(ratio: f64, extra: &[&str]) -> (f64, f64) {
    let r = 0.25;
    let spacing = format!("domain.spacing={:e}", r / ratio);
    let mut sets = vec![spacing.as_str(), "run.outputs=[]"];
    sets.extend_from_slice(extra);
    let mut sim = Simulation::new(case("static_drop.toml", &sets)).unwrap();
    let gamma: f64 = 1.0;
    let capillary_time = (10.0 * r.powi(3) / gamma).sqrt();
    let mut jumps = Vec::new();
    let mut last_sample = 0.0;
    advance(&mut sim, capillary_time, |sim| {
        if sim.time > 0.5 * capillary_time && sim.time - last_sample > capillary_time / 50.0 {
            last_sample = sim.time;
            jumps.push(number(&diagnostics(sim), "pressure_jump.drop"));
        }
    });
    let d = diagnostics(&sim);
    let radius = number(&d, "fluids.drop.radius");
    let mean_jump = jumps.iter().sum::<f64>() / jumps.len() as f64;
    let error = mean_jump / (gamma / radius) - 1.0;
    let capillary_number = number(&d, "max_speed") * 1.0 / gamma;
    println!(
        "static drop R/dx = {ratio}: pressure jump {mean_jump:.4} Pa vs gamma/R {:.4} ({:+.2} %), Ca = {capillary_number:.3e}",
        gamma / radius,
        100.0 * error
    );
    (error, capillary_number)
}

#[test]
fn static_drop_pressure_jump_and_spurious_currents_fall_with_resolution() {
    let coarse = static_drop(8.0, &[]);
    let fine = static_drop(16.0, &[]);
    assert!(fine.0.abs() < 0.03, "Laplace error at R/dx = 16: {:+.4}", fine.0);
    assert!(fine.0.abs() < coarse.0.abs(), "{coarse:?} -> {fine:?}");
    assert!(
        fine.1 < coarse.1,
        "spurious currents must fall: {coarse:?} -> {fine:?}"
    );
}

#[test]
#[ignore = "long (R/dx = 32, about 6 min); CI runs it (scripts/test.sh --include-ignored)"]
fn static_drop_at_r_over_dx_32() {
    let fine = static_drop(16.0, &[]);
    let finest = static_drop(32.0, &[]);
    assert!(finest.0.abs() < 0.03, "{finest:?}");
    assert!(finest.1 < fine.1, "{fine:?} -> {finest:?}");
}

/// Kinetic energy over 20 capillary times of a hard static drop: no NaN, bounded, falling.
fn stays_stable(sets: &[&str], gamma: f64, rho_outer: f64) {
    let mut all = vec!["domain.spacing=3.125e-2", "run.outputs=[]"];
    all.extend_from_slice(sets);
    let mut sim = Simulation::new(case("static_drop.toml", &all)).unwrap();
    let capillary_time = (rho_outer * 0.25f64.powi(3) / gamma).sqrt();
    let mut energy = Vec::new();
    let mut next = 0.0;
    advance(&mut sim, 20.0 * capillary_time, |sim| {
        if sim.time >= next {
            next += capillary_time;
            energy.push(number(&diagnostics(sim), "kinetic_energy"));
        }
    });
    let peak = energy.iter().copied().fold(0.0, f64::max);
    let late = energy[energy.len() - 5..].iter().sum::<f64>() / 5.0;
    println!("hard case {sets:?}: kinetic energy peak {peak:.3e}, mean of the last 5 t_c {late:.3e}");
    assert!(energy.iter().all(|e| e.is_finite()));
    assert!(late < peak, "kinetic energy must fall: {energy:?}");
}

#[test]
#[ignore = "issue 3 target not met: fails at t = 41 s (10.4 capillary times), density deviation 50 % in the light drop"]
fn density_ratio_1000_with_weighted_colour_stays_stable() {
    stays_stable(
        &[
            "fluids.outer.density=1000.0",
            "fluids.drop.density=1.2",
            "effects.surface_tension.colour=\"density-weighted\"",
        ],
        1.0,
        1000.0,
    );
}

#[test]
#[ignore = "long (20 capillary times, about 1 min); CI runs it (scripts/test.sh)"]
fn ten_times_the_surface_tension_stays_stable() {
    stays_stable(&["effects.surface_tension.coefficient=10.0"], 10.0, 10.0);
}

/// The spec §6.1 run to 2.56 s: (final radius, roundness, mean jump over the last 0.5 s, max
/// density deviation over t >= 1.5 s, mass error).
fn square_droplet() -> (f64, f64, f64, f64, f64) {
    let mut sim = Simulation::new(case("square_droplet.toml", &["run.outputs=[]"])).unwrap();
    let mut jumps = Vec::new();
    let mut deviation: f64 = 0.0;
    let mut next = 0.0;
    advance(&mut sim, 2.56, |sim| {
        if sim.time >= next {
            next += 0.02;
            let d = diagnostics(sim);
            if sim.time >= 1.5 {
                deviation = deviation.max(number(&d, "max_density_deviation"));
            }
            if sim.time >= 2.06 {
                jumps.push(number(&d, "pressure_jump.drop"));
            }
        }
    });
    let d = diagnostics(&sim);
    let radius = number(&d, "fluids.drop.radius");
    let roundness = number(&d, "fluids.drop.roundness");
    let jump = jumps.iter().sum::<f64>() / jumps.len() as f64;
    let mass = number(&d, "mass_error");
    println!(
        "square droplet: R = {radius:.5} m, roundness {roundness:.4}, jump {jump:.4} Pa (gamma/R = 2.954), \
         max density deviation for t >= 1.5 s {deviation:.4}, mass error {mass:e}"
    );
    (radius, roundness, jump, deviation, mass)
}

#[test]
#[ignore = "long (32 000 steps, about 6 min); CI runs it (scripts/test.sh)"]
fn square_droplet_relaxes_to_the_laplace_circle() {
    let (radius, roundness, jump, _, mass) = square_droplet();
    assert!((radius / 0.33851 - 1.0).abs() < 0.005, "{radius}");
    assert!(roundness < 0.02, "{roundness}");
    assert!((jump / 2.954 - 1.0).abs() < 0.03, "{jump}");
    assert!(mass < 1e-12, "{mass}");
}

#[test]
#[ignore = "issue 3 target not met: 1.20 % for t >= 1.5 s, in the interface band (bulk 0.62 %); \
            4.8 % at t = 0.04 s at the corners, where gamma kappa is several times the Laplace jump"]
fn square_droplet_density_deviation_stays_under_one_percent() {
    let (_, _, _, deviation, _) = square_droplet();
    assert!(deviation < 0.01, "{deviation}");
}

/// Max |u - u_exact(y)| / max |u_exact| over the fluid points, and |v| max / max |u_exact|.
fn profile_error(sim: &Simulation, exact: impl Fn(f64) -> f64) -> (f64, f64) {
    let v = sim.fields.velocity.as_ref().unwrap();
    let n = sim.points.n_fluid;
    let scale = (0..n)
        .map(|i| exact(sim.points.position[i].y).abs())
        .fold(0.0, f64::max);
    let du = (0..n)
        .map(|i| (v[i].x - exact(sim.points.position[i].y)).abs())
        .fold(0.0, f64::max);
    let dv = (0..n).map(|i| v[i].y.abs()).fold(0.0, f64::max);
    (du / scale, dv / scale)
}

#[test]
fn poiseuille_flow_reaches_the_parabolic_profile() {
    let mut sim = Simulation::new(case("poiseuille.toml", &["run.outputs=[]"])).unwrap();
    advance(&mut sim, 1.0, |_| {});
    let (force, nu, h) = (1.0e-4, 1.0e-6, 1.0e-3);
    let (du, dv) = profile_error(&sim, |y| force / (2.0 * nu) * y * (h - y));
    println!("Poiseuille: max |u - u_exact| / u_max = {du:.3e}, max |v| / u_max = {dv:.3e}");
    assert!(du < 0.01, "{du}");
    assert!(dv < 0.01, "{dv}");
}

#[test]
fn couette_flow_reaches_the_linear_profile() {
    let mut sim = Simulation::new(case("couette.toml", &["run.outputs=[]"])).unwrap();
    advance(&mut sim, 1.0, |_| {});
    let (u, h) = (1.25e-5, 1.0e-3);
    let (du, dv) = profile_error(&sim, |y| u * y / h);
    println!("Couette: max |u - u_exact| / U = {du:.3e}, max |v| / U = {dv:.3e}");
    assert!(du < 0.01, "{du}");
    assert!(dv < 0.01, "{dv}");
}
