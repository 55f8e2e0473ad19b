//! Boussinesq buoyancy (`crates/pddo/src/physics/buoyancy`): the body force each point feels,
//! the heat its flow carries, its scene section, and the de Vahl Davis (1983) cavity.

use crate::common::{case, repo, scene};
use approx::assert_relative_eq;
use pddo::physics::buoyancy::Buoyancy;
use pddo::physics::flow::{ACCELERATION, DENSITY, VELOCITY};
use pddo::physics::heat::TEMPERATURE;
use pddo::scene::{Scene, WallSide};
use pddo::solver::Simulation;
use pddo::Vec2;
use pddo_compare::Interpolator;

const EXPANSION: f64 = 3.3e-3;
const T0: f64 = 300.0;
const GRADIENT: f64 = 1.0e4;

/// The good buoyancy scene with a linear temperature across x (290 to 310 K) and `expansion`.
fn cavity(expansion: f64) -> Scene {
    let text = std::fs::read_to_string(repo().join("tests/scenes/good/buoyancy.toml")).unwrap();
    let text = text
        .replace("expansion = 3.3e-3", &format!("expansion = {expansion:e}"))
        .replace(
            "temperature = 300.0\n\n[effects",
            &format!("temperature = {{ value = {T0}, at = [5.0e-4, 5.0e-4], gradient = [{GRADIENT}, 0.0] }}\n\n[effects"),
        );
    scene(&text)
}

/// The `buoyancy_heat_transport` diagnostic (H_x, H_y).
fn heat_transport(sim: &Simulation) -> serde_json::Value {
    sim.diagnostics()
        .into_iter()
        .find(|(name, _)| name == "buoyancy_heat_transport")
        .expect("a diagnostic of buoyancy")
        .1
}

fn acceleration(sim: &mut Simulation) -> Vec<Vec2> {
    sim.refresh_outputs();
    sim.fields.get(ACCELERATION).unwrap().to_vec()
}

#[test]
fn each_point_feels_minus_beta_t_minus_t0_times_g_on_top_of_the_rest() {
    let mut with = Simulation::new(cavity(EXPANSION)).unwrap();
    let mut without = Simulation::new(cavity(0.0)).unwrap();
    let (a_with, a_without) = (acceleration(&mut with), acceleration(&mut without));
    let points = &with.points;
    let temperature = with.fields.get(TEMPERATURE).unwrap();
    let g = Vec2::new(0.0, -9.81);
    let mut interior = 0;
    for i in 0..points.n_fluid {
        let inside = WallSide::ALL
            .iter()
            .all(|&side| points.distance_inside(side, points.position[i]) > points.horizon);
        if !inside {
            continue;
        }
        interior += 1;
        let expected = -EXPANSION * (temperature[i] - T0) * g;
        let added = a_with[i] - a_without[i];
        assert!(
            (added - expected).norm() <= 1e-9 * expected.norm().max(1e-3),
            "point {i}: added {added}, expected {expected}"
        );
    }
    assert!(interior >= 16, "{interior} interior points");
    // the hot side rises: T - T0 reaches +5 K
    let hottest = (0..points.n_fluid)
        .max_by(|&a, &b| temperature[a].total_cmp(&temperature[b]))
        .unwrap();
    assert!(a_with[hottest].y > a_without[hottest].y);
}

#[test]
fn heat_transport_is_the_sum_of_rho_cp_v_t_minus_the_mean() {
    let mut sim = Simulation::new(cavity(EXPANSION)).unwrap();
    let n = sim.points.n_fluid;
    let centre = 5.0e-4;
    let velocity = sim.fields.get_mut(VELOCITY).unwrap();
    for (v, x) in velocity.iter_mut().zip(&sim.points.position[..n]) {
        *v = Vec2::new(x.x - centre, 0.0);
    }
    let h = heat_transport(&sim);
    // rho cp G sum_i V_i (x_i - x_mean)^2 over the 10 x 10 lattice of dx = 1e-4 m: with
    // sum_k (x_k - x_mean)^2 = dx^2 N (N^2 - 1) / 12 per row, times N rows of volume dx^2
    let (dx, cells) = (1.0e-4_f64, 10.0_f64);
    let density: f64 = sim.fields.get(DENSITY).unwrap()[..n].iter().sum::<f64>() / n as f64;
    let expected = density * 1000.0 * GRADIENT * dx.powi(4) * cells * cells * (cells * cells - 1.0) / 12.0;
    assert_relative_eq!(h[0].as_f64().unwrap(), expected, max_relative = 0.01);
    assert!(h[1].as_f64().unwrap().abs() < 1e-12 * expected);
}

#[test]
fn the_section_round_trips_and_reads_back_as_written() {
    let cavity = cavity(EXPANSION);
    let section = Buoyancy::of(&cavity).expect("buoyancy on");
    assert_eq!(section.expansion, EXPANSION);
    assert_eq!(section.reference_temperature, T0);
    assert_eq!(cavity.effects.enabled(), ["heat", "flow", "gravity", "buoyancy"]);
    let again = scene(&cavity.to_toml());
    assert_eq!(again, cavity);
    let other = scene(
        &cavity
            .to_toml()
            .replace("expansion = 0.0033", "expansion = 0.0034"),
    );
    assert_ne!(other, cavity);
}

/// The de Vahl Davis cavity (`cases/natural_convection.toml`) at `expansion`, run to `end`:
/// (mean Nu = 1 + H_x / (k dT L), u_max on x = L/2, v_max on y = L/2, both in alpha / L).
fn natural_convection(expansion: f64, end: f64) -> (f64, f64, f64) {
    let set = format!("effects.buoyancy.expansion={expansion:e}");
    let mut sim = Simulation::new(case("natural_convection.toml", &["run.outputs=[]", &set])).unwrap();
    while sim.time < end * (1.0 - 1e-12) {
        let dt = sim.time_step().min(end - sim.time);
        sim.step(dt).unwrap_or_else(|e| panic!("{e}"));
    }
    let (k, dt, l, alpha) = (0.026, 20.0, 0.01, 0.026 / 1000.0);
    let h = heat_transport(&sim);
    let nusselt = 1.0 + h[0].as_f64().unwrap() / (k * dt * l);
    let n = sim.points.n_fluid;
    let interpolator = Interpolator::new(&sim.points.position[..n], None, Some(sim.points.spacing));
    let velocity = &sim.fields.get(VELOCITY).unwrap()[..n];
    let line: Vec<f64> = (0..=200).map(|q| l * q as f64 / 200.0).collect();
    let largest = |points: Vec<Vec2>, component: usize| {
        let values: Vec<f64> = velocity.iter().map(|v| v[component]).collect();
        let stencil = interpolator.stencil(&points, None);
        stencil.apply(&values).into_iter().fold(f64::MIN, f64::max) * l / alpha
    };
    let u_max = largest(line.iter().map(|&y| Vec2::new(0.5 * l, y)).collect(), 0);
    let v_max = largest(line.iter().map(|&x| Vec2::new(x, 0.5 * l)).collect(), 1);
    println!("natural convection, beta {expansion:e}: Nu {nusselt:.4}, u_max {u_max:.3}, v_max {v_max:.3}");
    (nusselt, u_max, v_max)
}

/// Ra = 1e3 at L/20, 1.5 s (0.4 diffusive times L^2 / alpha; Nu is steady from 1 s): de Vahl
/// Davis's Nu 1.118 within 2 %, the mid-plane maxima 3.649 and 3.697 within 3 %.
#[test]
fn cavity_at_rayleigh_1e3_matches_de_vahl_davis() {
    let (nusselt, u_max, v_max) = natural_convection(2.4463e-3, 1.5);
    assert_relative_eq!(nusselt, 1.118, max_relative = 0.02);
    assert_relative_eq!(u_max, 3.649, max_relative = 0.03);
    assert_relative_eq!(v_max, 3.697, max_relative = 0.03);
}

/// Ra = 1e4 at L/20, 3 s: de Vahl Davis's Nu 2.243 within 2 % (scripts/validate.sh). The
/// mid-plane maxima (16.178, 19.617) are printed, not asserted: their layers are 2-3 dx thick
/// here, and the linear MLS interpolant's smoothing takes about 6 % off their peaks.
#[test]
#[ignore = "long validation: scripts/validate.sh"]
fn cavity_at_rayleigh_1e4_matches_de_vahl_davis() {
    let (nusselt, _, _) = natural_convection(2.4463e-2, 3.0);
    assert_relative_eq!(nusselt, 2.243, max_relative = 0.02);
}
