//! Fictitious-point values: linear exactness of the distance-weighted rule, the plain mirror,
//! insulated walls, and the truncated Gaussian.

use crate::common::scene;
use pddo::solver::Simulation;
use pddo::wall_bc::truncated_gaussian;

fn linear_scene(rule: &str, top: &str) -> String {
    format!(
        r#"
name = "walls"
[domain]
size = [1.0e-3, 1.0e-3]
spacing = 5.0e-5
[walls.bottom]
temperature = 290.0
[walls.top]
temperature = {top}
[[fluids]]
name = "f"
density = 1000.0
conductivity = 0.6
heat_capacity = 4000.0
[initial]
temperature = {{ value = 290.0, at = [0.0, 0.0], gradient = [0.0, 2000.0] }}
[effects.heat]
[numerics]
wall_extrapolation = "{rule}"
[run]
end_time = 0.0
outputs = []
"#
    )
}

#[test]
fn truncated_gaussian_is_cut_at_three_h() {
    assert_eq!(truncated_gaussian(3.0001, 1.0), 0.0);
    assert!(truncated_gaussian(2.9999, 1.0) > 0.0);
    approx::assert_relative_eq!(truncated_gaussian(0.0, 2.0), 1.0 - (-9.0f64).exp());
}

#[test]
fn linear_rule_is_exact_for_a_linear_profile() {
    let sim = Simulation::new(scene(&linear_scene("linear", "292.0")));
    let t = sim.fields.temperature.as_ref().unwrap();
    let n = sim.points.n_fluid;
    for (r, x) in sim.points.position[n..].iter().enumerate() {
        let exact = 290.0 + 2000.0 * x.y;
        assert!((t[n + r] - exact).abs() < 1e-9, "wall point {r} at {x:?}: {} vs {exact}", t[n + r]);
    }
}

#[test]
fn linear_steady_state_stays_steady() {
    let mut sim = Simulation::new(scene(&linear_scene("linear", "292.0")));
    let before = sim.fields.temperature.clone().unwrap();
    let dt = sim.plan.time_step;
    for _ in 0..50 {
        sim.step(dt).unwrap();
    }
    let after = sim.fields.temperature.as_ref().unwrap();
    let change = before.iter().zip(after).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(change < 1e-9, "steady linear profile drifted by {change:e} K");
}

#[test]
fn mirror_rule_is_not_exact_behind_the_first_layer() {
    let sim = Simulation::new(scene(&linear_scene("mirror", "292.0")));
    let t = sim.fields.temperature.as_ref().unwrap();
    let n = sim.points.n_fluid;
    let worst = sim.points.position[n..]
        .iter()
        .enumerate()
        .map(|(r, x)| (t[n + r] - (290.0 + 2000.0 * x.y)).abs())
        .fold(0.0, f64::max);
    assert!(worst > 1e-3, "the plain mirror should not be linear-exact ({worst:e})");
}

#[test]
fn insulated_walls_take_the_fluid_average() {
    // no Dirichlet wall at all: every fictitious point is the Eq. 115 average of its members
    let text = linear_scene("linear", "292.0").replace("[walls.bottom]\ntemperature = 290.0\n", "");
    let text = text.replace("[walls.top]\ntemperature = 292.0\n", "");
    let sim = Simulation::new(scene(&text));
    let t = sim.fields.temperature.as_ref().unwrap();
    let n = sim.points.n_fluid;
    let (lo, hi) = t[..n].iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    for (r, x) in sim.points.position[n..].iter().enumerate() {
        if sim.wall_neighbours.of(r).is_empty() {
            continue;
        }
        assert!(t[n + r] >= lo - 1e-12 && t[n + r] <= hi + 1e-12, "wall point at {x:?} outside the fluid range");
        if x.y < 0.0 && x.x > 0.2e-3 && x.x < 0.8e-3 {
            // behind the bottom, far from corners: the average of a linear field over the
            // members in front of the wall lies above the wall value
            assert!(t[n + r] > 290.0);
        }
    }
}
