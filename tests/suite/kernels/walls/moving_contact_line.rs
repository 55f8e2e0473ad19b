//! Moving contact lines on a no-slip wall through the slip band (`crates/pddo/src/kernels/walls/contact_line.rs`):
//! a spreading drop (semicircle, 45° prescribed) and a retracting one (the 45° cap of the same
//! area, 120° prescribed) on the defaults with the slip length and the band fixed in metres.
//!
//! Drop: R = 4 mm half disc, gamma = 0.05 N/m, liquid 1000 kg/m^3 at Oh = 0.3
//! (mu = 0.134 Pa s), gas 100 kg/m^3 and mu / 100, in a 32 x 12 mm box. The contact-line speed
//! is the mean speed while the base covers the first half of its way to the equilibrium cap
//! of its area: U = |w_eq - w_0| / 4 / t_half (w the base width of the fitted circle).

use crate::common::scene;
use crate::diagnostics::{diagnostics, number};
use pddo::analysis::equilibrium::equilibrium;
use pddo::solver::Simulation;
use std::f64::consts::PI;

const R: f64 = 4e-3;
const GAMMA: f64 = 0.05;

/// Base width of the cap of the half disc's area at contact angle `theta_deg`.
fn cap_base(theta_deg: f64) -> f64 {
    let theta = theta_deg.to_radians();
    let radius = (0.5 * PI * R * R / (theta - theta.sin() * theta.cos())).sqrt();
    2.0 * radius * theta.sin()
}

/// The drop painted as the cap of angle `painted` (90: the half disc), `prescribed` on the wall.
fn drop(points_per_radius: f64, painted: f64, prescribed: f64, slip_length: f64, band: f64) -> Simulation {
    let dx = R / points_per_radius;
    let whole = |x: f64| (x / dx).ceil() * dx;
    let (w, h) = (whole(32e-3), whole(12e-3));
    let theta = painted.to_radians();
    let radius = (0.5 * PI * R * R / (theta - theta.sin() * theta.cos())).sqrt();
    let mu = 0.3 * (1000.0 * GAMMA * R).sqrt();
    Simulation::new(scene(&format!(
        r#"
name = "contact_line"
[domain]
size = [{w:e}, {h:e}]
spacing = {dx:e}
[[fluids]]
name = "gas"
density = 100.0
viscosity = {:e}
[[fluids]]
name = "liquid"
density = 1000.0
viscosity = {mu:e}
[[regions]]
fluid = "liquid"
circle = {{ center = [{:e}, {:e}], radius = {radius:e} }}
[effects.flow]
[effects.surface_tension]
coefficient = {GAMMA:e}
[effects.wetting]
contact_angle = {prescribed:?}
fluid = "liquid"
walls = ["bottom"]
slip_length = {slip_length:e}
slip_band = {band:e}
[run]
end_time = 1.0
outputs = []
"#,
        mu / 100.0,
        0.5 * w,
        -radius * theta.cos()
    )))
    .unwrap_or_else(|e| panic!("{e}"))
}

/// (time, base width, angle) every `sample` s until `until` says stop or `end` is reached.
fn run(sim: &mut Simulation, sample: f64, end: f64, until: impl Fn(f64) -> bool) -> Vec<(f64, f64, f64)> {
    let mut out = Vec::new();
    let mut next = 0.0;
    while sim.time < end {
        if sim.time >= next {
            next += sample;
            sim.refresh_outputs();
            let d = diagnostics(sim);
            let w = number(&d, "base_width.liquid");
            out.push((sim.time, w, number(&d, "contact_angle_deg.liquid")));
            if until(w) {
                break;
            }
        }
        let dt = sim.time_step();
        sim.step(dt).unwrap_or_else(|e| panic!("{e}"));
    }
    out
}

/// The contact-line speed (m/s) of a drop painted at `painted`, prescribed `prescribed`.
fn speed(points_per_radius: f64, painted: f64, prescribed: f64) -> f64 {
    let (w0, weq) = (cap_base(painted), cap_base(prescribed));
    let half = 0.5 * (w0 + weq);
    let passed = |w: f64| (w - half) * (weq - w0).signum() >= 0.0;
    let mut sim = drop(points_per_radius, painted, prescribed, 0.2 * R, 0.5 * R);
    let samples = run(&mut sim, 5e-4, 0.1, passed);
    let k = samples
        .iter()
        .position(|s| passed(s.1))
        .expect("the base passes half way by 0.1 s");
    let ((t0, a, _), (t1, b, _)) = (samples[k - 1], samples[k]);
    let t_half = t0 + (half - a) * (t1 - t0) / (b - a);
    0.25 * (weq - w0).abs() / t_half
}

/// Spreading 36.87, 38.38, 38.32 mm/s and retracting 76.20, 79.64, 80.72 mm/s at R/dx 10, 15,
/// 20 (L = R/5, band R/2; the derived eta = 0.25 %); with L = R/20, about dx, the speed
/// scattered by 3-10 % over the same spacings at eta = 1 %, as the first layer's own slip is
/// then of the order of L.
#[test]
#[ignore = "long (6 runs, about 4 min on one core); scripts/validate.sh runs it"]
fn the_contact_line_speed_converges_as_dx_falls() {
    for (painted, prescribed) in [(90.0, 45.0), (45.0, 120.0)] {
        let u: Vec<f64> = [10.0, 15.0, 20.0].map(|n| speed(n, painted, prescribed)).to_vec();
        eprintln!("{painted}° -> {prescribed}°: U = {u:?} m/s at R/dx 10, 15, 20");
        let (coarse, fine) = ((u[1] - u[0]).abs(), (u[2] - u[1]).abs());
        assert!(fine < coarse, "{painted} -> {prescribed}: {u:?}");
        assert!(fine <= 0.02 * u[2], "{painted} -> {prescribed}: {u:?}");
    }
}

/// The retracting drop at R/dx 12 (L = dx) settles at 119.08°, 119.43° and 119.63° with bands
/// of 1.5, 3 and 6 dx: a spread of 0.55°, within the 3° of the prescribed angle.
#[test]
#[ignore = "long (3 runs of 0.3 s, about 5 min on one core); scripts/validate.sh runs it"]
fn the_equilibrium_does_not_depend_on_the_band_width() {
    let dx = R / 12.0;
    let angles: Vec<f64> = [1.5, 3.0, 6.0]
        .map(|band| {
            let mut sim = drop(12.0, 45.0, 120.0, dx, band * dx);
            let samples = run(&mut sim, 2e-3, 0.3, |_| false);
            let (t, a): (Vec<f64>, Vec<f64>) = samples.iter().map(|s| (s.0, s.2)).unzip();
            equilibrium(&t, &a).expect("an equilibrium").value
        })
        .to_vec();
    eprintln!("equilibrium angles {angles:?} at bands 1.5, 3, 6 dx");
    let spread =
        angles.iter().copied().fold(f64::MIN, f64::max) - angles.iter().copied().fold(f64::MAX, f64::min);
    assert!(spread <= 1.5, "{angles:?}");
    assert!(angles.iter().all(|a| (a - 120.0).abs() <= 3.0), "{angles:?}");
}
