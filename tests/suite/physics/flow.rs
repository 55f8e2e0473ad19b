//! Flow and surface tension: hydrostatics, the static drop (Laplace pressure, spurious
//! currents, resolution study) and the square droplet of spec §6.1 (the hard cases are in
//! `tests/stability`).

use crate::common::case;
use crate::diagnostics::{diagnostics, number};
use approx::assert_relative_eq;
use pddo::physics::flow::{DENSITY, PRESSURE, VELOCITY};
use pddo::solver::Simulation;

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
    let p = sim.fields.get(PRESSURE).unwrap();
    let n = sim.points.n_fluid;
    let p0 = sim.plan.shared.flow.as_ref().unwrap().background_pressure;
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

/// Delta p R / gamma of a drop of water in air (1000 : 1.2, the density-weighted colour of
/// Eq. 62) at R/dx = 8 over 3 t_c = 3 sqrt(rho_drop R^3 / gamma): the equilibrium of the
/// jump (`equilibrium::equilibrium`, a damped-sinusoid fit; the drop breathes acoustically for several t_c), times the
/// final area-equivalent radius.
fn heavy_drop_jump(force_curvature: &str) -> f64 {
    let (r, gamma): (f64, f64) = (0.25, 1.0);
    let curvature = format!("effects.surface_tension.force_curvature=\"{force_curvature}\"");
    let sets = [
        "domain.spacing=0.03125",
        "run.outputs=[]",
        "fluids.outer.density=1.2",
        "fluids.drop.density=1000.0",
        "effects.surface_tension.colour=\"density-weighted\"",
        "numerics.density_diffusion=0.1",
        curvature.as_str(),
    ];
    let mut sim = Simulation::new(case("static_drop.toml", &sets)).unwrap();
    let capillary_time = (1000.0 * r.powi(3) / gamma).sqrt();
    let (mut times, mut jumps) = (Vec::new(), Vec::new());
    let mut next = 0.0;
    advance(&mut sim, 3.0 * capillary_time, |sim| {
        if sim.time >= next {
            next += capillary_time / 50.0;
            times.push(sim.time);
            jumps.push(number(&diagnostics(sim), "pressure_jump.drop"));
        }
    });
    let radius = number(&diagnostics(&sim), "fluids.drop.radius");
    let jump = pddo::analysis::equilibrium::equilibrium(&times, &jumps)
        .expect("finite jumps")
        .value;
    println!(
        "heavy drop R/dx = 8, {force_curvature} curvature: jump {jump:.4} Pa, gamma/R {:.4}, \
         Delta p R / gamma {:.4}",
        gamma / radius,
        jump * radius / gamma
    );
    jump * radius / gamma
}

/// The density-weighted colour puts the whole delta on the heavy side, 0.79 dx inside the
/// interface on average: the force carries the curvature of that level set unless it is
/// carried to the interface (`physics/surface_tension/mod.rs`). Measured at R/dx = 16 after 4 s:
/// Delta p R / gamma 1.170 with N decided on the weighted delta and the point curvature, 1.050
/// with N on the plain gradient, 1.006 with the interface curvature. At R/dx = 8 over 3
/// capillary times this test and `heavy_drop_point_curvature_overshoots_the_jump` (two tests,
/// so that the CI's long group runs them side by side) hold the two ends.
#[test]
#[ignore = "long (3 capillary times, 536 s at 1 thread); scripts/validate.sh runs it"]
fn heavy_drop_pressure_jump_with_the_density_weighted_colour() {
    let interface = heavy_drop_jump("interface");
    assert!((interface - 1.0).abs() < 0.03, "Delta p R / gamma {interface:.4}");
}

/// The point curvature (Eq. 79 as printed) of the same heavy drop: the jump more than 5 % above
/// gamma / R (see `heavy_drop_pressure_jump_with_the_density_weighted_colour`).
#[test]
#[ignore = "long (3 capillary times, 536 s at 1 thread); scripts/validate.sh runs it"]
fn heavy_drop_point_curvature_overshoots_the_jump() {
    let point = heavy_drop_jump("point");
    assert!(point - 1.0 > 0.05, "point curvature: {point:.4}");
}

#[test]
#[ignore = "long (R/dx = 32, about 6 min); scripts/validate.sh runs it"]
fn static_drop_at_r_over_dx_32() {
    let fine = static_drop(16.0, &[]);
    let finest = static_drop(32.0, &[]);
    assert!(finest.0.abs() < 0.03, "{finest:?}");
    assert!(finest.1 < fine.1, "{fine:?} -> {finest:?}");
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
#[ignore = "long (32 000 steps, about 6 min); scripts/validate.sh runs it"]
fn square_droplet_relaxes_to_the_laplace_circle() {
    let (radius, roundness, jump, deviation, mass) = square_droplet();
    assert!((radius / 0.33851 - 1.0).abs() < 0.005, "{radius}");
    assert!(roundness < 0.02, "{roundness}");
    assert!((jump / 2.954 - 1.0).abs() < 0.03, "{jump}");
    assert!(deviation < 0.01, "{deviation}");
    assert!(mass < 1e-12, "{mass}");
}

/// Max |u - u_exact(y)| / max |u_exact| over the fluid points, and |v| max / max |u_exact|.
fn profile_error(sim: &Simulation, exact: impl Fn(f64) -> f64) -> (f64, f64) {
    let v = sim.fields.get(VELOCITY).unwrap();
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

/// The same channel with a Navier slip length L = H / 4 on both walls (`{ slip_length = L }`):
/// u(y) = F / (2 nu) (y (H - y) + L H), the slip velocity half the no-slip centre-line speed.
/// The slowest mode decays as exp(-4.64 nu t / H^2) (cot(k H / 2) = k L), so the run is 2 s.
#[test]
fn poiseuille_flow_with_navier_slip_reaches_the_slip_profile() {
    let sets = [
        "run.outputs=[]",
        "walls.bottom.velocity={ slip_length = 2.5e-4 }",
        "walls.top.velocity={ slip_length = 2.5e-4 }",
    ];
    let mut sim = Simulation::new(case("poiseuille.toml", &sets)).unwrap();
    advance(&mut sim, 2.0, |_| {});
    let (force, nu, h, slip) = (1.0e-4, 1.0e-6, 1.0e-3, 2.5e-4);
    let (du, dv) = profile_error(&sim, |y| force / (2.0 * nu) * (y * (h - y) + slip * h));
    println!("Poiseuille with slip: max |u - u_exact| / u_max = {du:.3e}, max |v| / u_max = {dv:.3e}");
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

/// The hydrostatic column at rest (cases/hydrostatic.toml, 40 x 40 points) with the pressure
/// `pressure(x)` on the fluid points: the accelerations of the flow terms (physics/flow/mod.rs).
fn column_accelerations(
    positions: impl Fn(&mut pddo::kernels::points::MaterialPoints),
    pressure: impl Fn(pddo::Vec2) -> f64,
    gravity: bool,
) -> (Simulation, Vec<pddo::Vec2>) {
    let sets: &[&str] = if gravity {
        &["run.outputs=[]"]
    } else {
        &[
            "run.outputs=[]",
            "effects.gravity.acceleration=[0.0, 0.0]",
            "fluids.0.sound_speed=10.0",
        ]
    };
    let mut sim = Simulation::new(case("hydrostatic.toml", sets)).unwrap();
    positions(&mut sim.points);
    sim.rebuild_geometry();
    let n = sim.points.n_fluid;
    let model = sim.plan.shared.flow.clone().unwrap();
    let walls = pddo::kernels::walls::FlowWalls::new(
        &sim.points,
        &sim.scene.walls,
        &sim.wall_neighbours,
        sim.scene.numerics.wall_extrapolation,
        1,
        None,
    );
    let p: Vec<f64> = sim.points.position.iter().map(|&x| pressure(x)).collect();
    let density = vec![1000.0; n];
    let velocity = vec![pddo::Vec2::zeros(); sim.points.len()];
    let mut acceleration = vec![pddo::Vec2::zeros(); n];
    let input = pddo::physics::flow::AccelerationInput {
        points: &sim.points,
        neighbours: &sim.neighbours,
        operators: &sim.operators,
        velocity: &velocity,
        pressure: &p,
        wall_sides: walls.sides(),
        density: &density,
        body: sim.plan.shared.body,
        body_acceleration: None,
        interface_force: None,
        wall_jump: None,
    };
    model.acceleration(&input, &mut acceleration);
    (sim, acceleration)
}

#[test]
fn wall_ghost_pressure_is_exact_for_the_hydrostatic_and_tangential_gradients() {
    // p = p0 + rho g (H - y) + G x: hydrostatic everywhere (side walls and corners included);
    // with a tangential gradient G the points near the bottom wall away from the side walls
    let (rho, g, h, grad) = (1000.0, 9.81, 0.1, 50.0);
    for tangential in [0.0, grad] {
        let (sim, a) = column_accelerations(|_| {}, |x| 10.0 + rho * g * (h - x.y) + tangential * x.x, true);
        let p = &sim.points;
        let mut worst = 0.0f64;
        for (&x, &a_i) in p.position[..p.n_fluid].iter().zip(&a) {
            if tangential != 0.0 && !(x.x > 0.02 && x.x < 0.08 && x.y < 0.02) {
                continue;
            }
            let exact = pddo::Vec2::new(-tangential / rho, 0.0);
            worst = worst.max((a_i - exact).norm());
        }
        println!("linear pressure, G = {tangential}: max |a - a_exact| = {worst:.3e} m/s^2");
        assert!(worst < 1e-9 * g, "G = {tangential}: {worst}");
    }
}

#[test]
fn a_point_closer_to_the_wall_than_its_layer_is_pushed_away() {
    // the first-layer point in the middle of the bottom wall moved to dx/4 from the wall, its
    // pressure 1 Pa above the uniform rest, or at the rest pressure (then the wall-gap term
    // alone acts): the wall must push it back into the fluid; at its layer, dx/2, a uniform
    // pressure gives no force
    let dx = 2.5e-3;
    let target = pddo::Vec2::new(0.05 + 0.5 * dx, 0.5 * dx);
    for (gap, excess) in [(0.25 * dx, 1.0), (0.25 * dx, 0.0), (0.5 * dx, 0.0)] {
        let moved = pddo::Vec2::new(target.x, gap);
        let (sim, a) = column_accelerations(
            |p| {
                let i = (0..p.n_fluid)
                    .find(|&i| (p.position[i] - target).norm() < 1e-9)
                    .unwrap();
                p.position[i] = moved;
            },
            |x| {
                if (x - moved).norm() < 1e-12 {
                    10.0 + excess
                } else {
                    10.0
                }
            },
            false,
        );
        let i = (0..sim.points.n_fluid)
            .find(|&i| (sim.points.position[i] - moved).norm() < 1e-12)
            .unwrap();
        println!(
            "point at {:.2} dx from the wall, {excess} Pa above the rest: a = {}",
            gap / dx,
            a[i]
        );
        if gap < 0.5 * dx {
            assert!(a[i].y > 0.0 && a[i].x.abs() < 1e-3 * a[i].y, "{}", a[i]);
        } else {
            assert!(a[i].norm() < 1e-9, "{}", a[i]);
        }
    }
}

/// A point with no member of its own phase (a droplet below the resolution) relaxes towards
/// the density at which its pressure is its members' mean, at the rate c0 / delta; without that
/// the other phase's divergence around it would compress it at its own sound speed.
#[test]
fn a_point_alone_in_its_phase_relaxes_to_its_members_pressure() {
    let mut sim = Simulation::new(case("static_drop.toml", &["run.outputs=[]"])).unwrap();
    let model = sim.plan.shared.flow.clone().unwrap();
    let n = sim.points.n_fluid;
    let outer = 0;
    let alone = (0..n)
        .find(|&i| {
            let members = sim.neighbours.of(i);
            !members.is_empty()
                && members
                    .iter()
                    .all(|&j| (j as usize) < n && sim.points.phase[j as usize] == outer)
        })
        .expect("a point inside the outer fluid");
    sim.points.phase[alone] = 1;
    let members = sim.neighbours.of(alone);
    let mut pressure = sim.fields.get(PRESSURE).unwrap().to_vec();
    let stiffness = model.rest_density[1] * model.sound_speed[1].powi(2);
    for (k, &j) in members.iter().enumerate() {
        pressure[j as usize] = model.background_pressure + 1e-3 * stiffness * k as f64 / members.len() as f64;
    }
    let mean = members.iter().map(|&j| pressure[j as usize]).sum::<f64>() / members.len() as f64;
    let mut density = sim.fields.get(DENSITY).unwrap().to_vec();
    density[alone] = 1.2 * model.rest_density[1];
    let velocity: Vec<pddo::Vec2> = sim
        .points
        .position
        .iter()
        .map(|x| pddo::Vec2::new(x.x, -x.y))
        .collect();
    let mut rate = vec![0.0; n];
    model.continuity(
        &sim.points,
        &sim.neighbours,
        &sim.operators,
        &velocity,
        &density,
        &pressure,
        &mut Vec::new(),
        &mut rate,
    );
    let c0 = model.sound_speed[1];
    let equilibrium = model.rest_density[1] + (mean - model.background_pressure) / (c0 * c0);
    let expected = (equilibrium - density[alone]) * c0 / sim.points.horizon;
    assert!(expected < 0.0, "the compressed point expands");
    assert_relative_eq!(rate[alone], expected, max_relative = 1e-12);
}

#[test]
fn density_diffusion_keeps_a_linear_density_and_spreads_a_spike() {
    let sim = Simulation::new(case(
        "hydrostatic.toml",
        &["run.outputs=[]", "numerics.density_diffusion=0.1"],
    ))
    .unwrap();
    let n = sim.points.n_fluid;
    let model = sim.plan.shared.flow.clone().unwrap();
    let velocity = vec![pddo::Vec2::zeros(); sim.points.len()];
    let pressure = sim.fields.get(PRESSURE).unwrap().to_vec();
    let linear: Vec<f64> = sim
        .points
        .position
        .iter()
        .map(|x| 1000.0 + 20.0 * x.y + 5.0 * x.x)
        .collect();
    let (mut scratch, mut rate) = (Vec::new(), vec![0.0; n]);
    let rates = |density: &[f64], scratch: &mut Vec<pddo::Vec2>, rate: &mut [f64]| {
        model.continuity(
            &sim.points,
            &sim.neighbours,
            &sim.operators,
            &velocity,
            density,
            &pressure,
            scratch,
            rate,
        );
    };
    rates(&linear, &mut scratch, &mut rate);
    let worst = rate.iter().fold(0.0f64, |m, r| m.max(r.abs()));
    println!("density diffusion of a linear density: max |drho/dt| = {worst:.3e}");
    assert!(worst < 1e-8, "{worst}");
    let centre = (0..n)
        .min_by(|&a, &b| {
            let d = |i: usize| (sim.points.position[i] - pddo::Vec2::new(0.05, 0.05)).norm();
            d(a).total_cmp(&d(b))
        })
        .unwrap();
    let mut spike = vec![1000.0; sim.points.len()];
    spike[centre] = 1001.0;
    rates(&spike, &mut scratch, &mut rate);
    let c0 = model.sound_speed[0];
    let mass_rate: f64 = (0..n).map(|i| rate[i] * sim.points.volume[i]).sum();
    println!(
        "spike of 1 kg/m^3: drho/dt = {:.3e} at it, sum V drho/dt = {mass_rate:.3e}",
        rate[centre]
    );
    assert!(rate[centre] < -0.1 * c0 / sim.points.spacing, "{}", rate[centre]);
    assert!(mass_rate.abs() < 1e-3 * rate[centre].abs() * sim.points.volume[centre]);
}

/// Eq. 34: c0 = sqrt(Delta p / (eta rho0)), so a quarter of eta doubles every estimated sound
/// speed (both fluids of the static drop: B stays common, Eq. 38), while the background
/// pressure p0 = eta B (Eq. 97) stays Delta p = gamma / R (R of the painted area, 0.25 m
/// nominal: 4 Pa).
#[test]
fn density_variation_sets_the_estimated_sound_speeds() {
    let model = |eta: &str| {
        let sim = Simulation::new(case(
            "static_drop.toml",
            &["run.outputs=[]", "domain.spacing=6.25e-2", eta],
        ))
        .unwrap();
        sim.plan.shared.flow.clone().unwrap()
    };
    let spec = model("numerics.density_variation=0.01");
    let stiff = model("numerics.density_variation=0.0025");
    for k in 0..2 {
        approx::assert_relative_eq!(
            stiff.sound_speed[k],
            2.0 * spec.sound_speed[k],
            max_relative = 1e-12
        );
    }
    let b = 10.0 * spec.sound_speed[0].powi(2);
    approx::assert_relative_eq!(spec.background_pressure, 0.01 * b, max_relative = 1e-12);
    approx::assert_relative_eq!(
        stiff.background_pressure,
        spec.background_pressure,
        max_relative = 1e-12
    );
    approx::assert_relative_eq!(spec.background_pressure, 4.0, max_relative = 0.03);
}

/// A vertical interface between water and air (1000 : 1.2, density-weighted colour, 32 x 16
/// points at dx = 0.01) meets the bottom and top walls at 90°. The band carries a uniform
/// curvature K (negative in the water, which the normals leave) and the water the Laplace
/// pressure gamma K above the air, and every normal is horizontal, as a 90° wetting correction
/// makes it (Eq. 70). Pressure sum plus normal force must vanish at every point, the wall rows
/// included: there the colour gradient is one-sided (the fictitious members carry no colour)
/// and turned off the normal, while the pressure sum runs over the same cross-phase members.
#[test]
fn a_laplace_jump_meeting_a_wall_is_balanced_by_the_surface_force() {
    use pddo::physics::surface_tension::{Colour, Interface, InterfaceInput};
    use pddo::physics::surface_tension::{CurvatureCorrection, ForceCurvature, NormalEstimate};
    let sim = Simulation::new(crate::common::scene(
        r#"
name = "wall_jump"
[domain]
size = [0.32, 0.16]
spacing = 0.01
[[fluids]]
name = "water"
density = 1000.0
viscosity = 1.0e-3
[[fluids]]
name = "air"
density = 1.2
viscosity = 1.8e-5
[[regions]]
fluid = "air"
rectangle = { min = [0.16, 0.0], max = [0.32, 0.16] }
[effects.flow]
[effects.surface_tension]
coefficient = 0.07
colour = "density-weighted"
[run]
end_time = 0.0
outputs = []
"#,
    ))
    .unwrap();
    let (points, n) = (&sim.points, sim.points.n_fluid);
    let density: Vec<f64> = points.phase[..n]
        .iter()
        .map(|&p| sim.scene.fluids[p as usize].density)
        .collect();
    let input = InterfaceInput {
        points,
        density: &density,
        neighbours: &sim.neighbours,
        operators: &sim.operators,
        colour: Colour::DensityWeighted,
        normals: NormalEstimate::Smoothed,
        correction: CurvatureCorrection::ReliableFamily,
        force_curvature: ForceCurvature::Point,
        wall_colour: None,
    };
    let mut interface = Interface::default();
    interface.detect(&input);
    let (gamma, curvature) = (0.07, 50.0);
    let own_sign = |i: usize| if points.phase[i] == 0 { 1.0 } else { -1.0 };
    let normals: Vec<pddo::Vec2> = (0..n).map(|i| pddo::Vec2::new(own_sign(i), 0.0)).collect();
    interface.curvature_from(&input, &normals);
    interface.force_curvature = (0..n)
        .map(|i| {
            if interface.delta[i] > 0.0 {
                -own_sign(i) * curvature
            } else {
                0.0
            }
        })
        .collect();
    let mut force = vec![pddo::Vec2::zeros(); n];
    interface.add_normal_force(
        &vec![gamma; n],
        &normals,
        &mut force,
        &mut vec![pddo::Vec2::zeros(); n],
    );
    let walls = pddo::kernels::walls::FlowWalls::new(
        points,
        &sim.scene.walls,
        &sim.wall_neighbours,
        sim.scene.numerics.wall_extrapolation,
        2,
        None,
    );
    let pressure: Vec<f64> = (0..points.len())
        .map(|i| {
            if i < n && points.phase[i] == 0 {
                10.0 + gamma * curvature
            } else {
                10.0
            }
        })
        .collect();
    let velocity = vec![pddo::Vec2::zeros(); points.len()];
    let mut acceleration = vec![pddo::Vec2::zeros(); n];
    let flow = sim.plan.shared.flow.as_ref().unwrap();
    flow.acceleration(
        &pddo::physics::flow::AccelerationInput {
            points,
            neighbours: &sim.neighbours,
            operators: &sim.operators,
            velocity: &velocity,
            pressure: &pressure,
            wall_sides: walls.sides(),
            density: &density,
            body: sim.plan.shared.body,
            body_acceleration: None,
            interface_force: None,
            wall_jump: None,
        },
        &mut acceleration,
    );
    let (mut worst, mut scale) = (0.0f64, 0.0f64);
    for i in (0..n).filter(|&i| force[i] != pddo::Vec2::zeros()) {
        let surface = force[i] / density[i];
        scale = scale.max(surface.norm());
        worst = worst.max((acceleration[i] + surface).norm());
    }
    println!("wall jump: max |a_pressure + F / rho| = {worst:.3e} against max |F / rho| = {scale:.3e} m/s^2");
    assert!(scale > 0.0);
    assert!(worst < 1e-9 * scale, "{worst:e} against {scale:e}");
}
