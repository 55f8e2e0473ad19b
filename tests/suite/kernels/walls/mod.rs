//! Fictitious-point values: linear exactness of the distance-weighted rule, the plain mirror,
//! insulated walls, and the truncated Gaussian.

use crate::common::scene;
use pddo::kernels::walls::{FlowWalls, WallStencil};
use pddo::physics::flow::DENSITY;
use pddo::physics::heat::TEMPERATURE;
use pddo::scene::WallExtrapolation;
use pddo::solver::Simulation;
use pddo::Vec2;

mod contact_line;
mod moving_contact_line;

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

/// Fictitious points that belong to some fluid family (the others are never read).
fn in_families(sim: &Simulation) -> Vec<usize> {
    let mut seen = vec![false; sim.points.len()];
    for &j in sim.neighbours.indices() {
        seen[j as usize] = true;
    }
    (sim.points.n_fluid..sim.points.len())
        .filter(|&i| seen[i])
        .collect()
}

#[test]
fn linear_rule_is_exact_for_a_linear_profile() {
    // Dirichlet bottom/top on the profile, insulated sides along it: every fictitious value is
    // the profile itself, corners included
    let sim = Simulation::new(scene(&linear_scene("linear", "292.0"))).unwrap();
    let t = sim.fields.get(TEMPERATURE).unwrap();
    for i in in_families(&sim) {
        let x = sim.points.position[i];
        let exact = 290.0 + 2000.0 * x.y;
        assert!(
            (t[i] - exact).abs() < 1e-8, // round-off of the 6 x 6 fit: 3e-11 relative
            "wall point {i} at {x:?}: {} vs {exact}",
            t[i]
        );
    }
}

#[test]
fn linear_steady_state_stays_steady() {
    let mut sim = Simulation::new(scene(&linear_scene("linear", "292.0"))).unwrap();
    let before = sim.fields.get(TEMPERATURE).unwrap().to_vec();
    let dt = sim.time_step();
    for _ in 0..50 {
        sim.step(dt).unwrap();
    }
    let after = sim.fields.get(TEMPERATURE).unwrap();
    let change = before
        .iter()
        .zip(after)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(change < 1e-9, "steady linear profile drifted by {change:e} K");
}

#[test]
fn mirror_rule_is_not_exact_behind_the_first_layer() {
    let sim = Simulation::new(scene(&linear_scene("mirror", "292.0"))).unwrap();
    let t = sim.fields.get(TEMPERATURE).unwrap();
    let worst = in_families(&sim)
        .into_iter()
        .map(|i| (t[i] - (290.0 + 2000.0 * sim.points.position[i].y)).abs())
        .fold(0.0, f64::max);
    assert!(
        worst > 1e-3,
        "the plain mirror should not be linear-exact ({worst:e})"
    );
}

fn insulated(rule: &str) -> Simulation {
    let text = linear_scene(rule, "292.0").replace("[walls.bottom]\ntemperature = 290.0\n", "");
    let text = text.replace("[walls.top]\ntemperature = 292.0\n", "");
    Simulation::new(scene(&text)).unwrap()
}

#[test]
fn insulated_walls_take_the_value_at_the_mirror_image() {
    let sim = insulated("linear");
    let t = sim.fields.get(TEMPERATURE).unwrap();
    let [_, ly] = sim.points.size;
    for i in in_families(&sim) {
        let x = sim.points.position[i];
        // mirrored across the bottom/top when behind them (ties in corners go to bottom/top),
        // else across the side wall, which leaves y unchanged
        let placement = sim.points.walls[i - sim.points.n_fluid];
        let behind_y = if x.y < 0.0 { -x.y } else { x.y - ly };
        let behind_x = if x.x < 0.0 { -x.x } else { x.x - sim.points.size[0] };
        let y = if placement.side[1].is_some() && (placement.side[0].is_none() || behind_y >= behind_x) {
            if x.y < 0.0 {
                -x.y
            } else {
                2.0 * ly - x.y
            }
        } else {
            x.y
        };
        let exact = 290.0 + 2000.0 * y;
        assert!(
            (t[i] - exact).abs() < 1e-8, // round-off of the 6 x 6 fit: 3e-11 relative
            "wall point {i} at {x:?}: {} vs {exact}",
            t[i]
        );
    }
}

#[test]
fn insulated_mirror_rule_takes_the_fluid_average() {
    let sim = insulated("mirror");
    let t = sim.fields.get(TEMPERATURE).unwrap();
    let n = sim.points.n_fluid;
    let (lo, hi) = t[..n]
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    for i in in_families(&sim) {
        assert!(
            t[i] >= lo - 1e-12 && t[i] <= hi + 1e-12,
            "wall point {i}: {} outside [{lo}, {hi}]",
            t[i]
        );
    }
}

/// A liquid block on the bottom wall of a gas box, at rest (no steps).
fn two_fluid_scene() -> String {
    r#"
name = "two_fluid_walls"
[domain]
size = [2.0e-3, 1.0e-3]
spacing = 1.0e-4
[[fluids]]
name = "gas"
density = 1.2
viscosity = 1.0e-3
sound_speed = 20.0
[[fluids]]
name = "liquid"
density = 1000.0
viscosity = 1.0e-3
sound_speed = 1.0
[[regions]]
fluid = "liquid"
rectangle = { min = [0.5e-3, 0.0], max = [1.5e-3, 0.5e-3] }
[effects.flow]
[run]
end_time = 0.0
outputs = []
"#
    .to_string()
}

#[test]
fn each_fluid_reads_its_own_pressure_behind_the_wall() {
    // piecewise-constant pressure (liquid 10 Pa, gas 3 Pa): the wall points where the interface
    // meets a wall carry both values, each continued exactly from its own fluid's members
    for rule in ["linear", "mirror"] {
        let text = two_fluid_scene().replace(
            "[run]",
            &format!("[numerics]\nwall_extrapolation = \"{rule}\"\n[run]"),
        );
        let sim = Simulation::new(scene(&text)).unwrap();
        let (p, n) = (&sim.points, sim.points.n_fluid);
        let own = [3.0, 10.0];
        let mut pressure: Vec<f64> = (0..p.len())
            .map(|i| if i < n { own[p.phase[i] as usize] } else { 0.0 })
            .collect();
        let mut walls = FlowWalls::new(
            p,
            &sim.scene.walls,
            &sim.wall_neighbours,
            sim.scene.numerics.wall_extrapolation,
            2,
            None,
        );
        let density = &sim.fields.get(DENSITY).unwrap()[..n];
        walls.apply_pressure(p, &sim.wall_neighbours, density, Vec2::zeros(), &mut pressure);
        let mut mixed = 0;
        for r in 0..p.n_wall() {
            let members = sim.wall_neighbours.of(r);
            let has = |k: u8| members.iter().any(|&j| p.phase[j as usize] == k);
            for k in 0..2u8 {
                if has(k) {
                    let value = walls.phase_pressure()[2 * r + k as usize];
                    assert!(
                        (value - own[k as usize]).abs() < 1e-9,
                        "{rule}: row {r}, fluid {k}: {value}"
                    );
                }
            }
            if has(0) && has(1) {
                mixed += 1;
            }
            if !members.is_empty() {
                assert!(
                    own.iter().any(|v| (pressure[n + r] - v).abs() < 1e-9),
                    "{rule}: row {r}: output {}",
                    pressure[n + r]
                );
            }
        }
        assert!(mixed >= 20, "{rule}: {mixed} rows see both fluids");
    }
}

#[test]
fn stencil_built_from_the_phase_stencils_equals_the_direct_one() {
    // FlowWalls copies the rows fitted from the mirror phase's members out of that phase's
    // stencil; on moved points (no lattice symmetry) every row must read exactly the same value
    for rule in [WallExtrapolation::Linear, WallExtrapolation::Mirror] {
        let mut sim = Simulation::new(scene(&two_fluid_scene())).unwrap();
        let n = sim.points.n_fluid;
        let dx = sim.points.spacing;
        for (i, x) in sim.points.position[..n].iter_mut().enumerate() {
            let t = i as f64;
            *x += Vec2::new((1.3 * t).sin(), (2.1 * t).cos()) * 0.2 * dx;
        }
        let p = &sim.points;
        let sides = FlowWalls::new(p, &sim.scene.walls, &sim.wall_neighbours, rule, 2, None)
            .mirrors()
            .to_vec();
        let phases: Vec<WallStencil> = (0..2u8)
            .map(|k| WallStencil::for_phase(p, &sim.wall_neighbours, &sides, rule, k))
            .collect();
        let direct = WallStencil::build(p, &sim.wall_neighbours, &sides, rule);
        let shared = WallStencil::build_from_phases(p, &sim.wall_neighbours, &sides, rule, &phases);
        let field: Vec<f64> = (0..p.len()).map(|i| (0.37 * i as f64).sin() + 2.0).collect();
        let mut reached = 0;
        for r in 0..p.n_wall() {
            let a = direct.value(&sim.wall_neighbours, &field, r);
            assert_eq!(
                a,
                shared.value(&sim.wall_neighbours, &field, r),
                "{rule:?}: row {r}"
            );
            assert_eq!(
                direct.mirror_phase[r], shared.mirror_phase[r],
                "{rule:?}: row {r}"
            );
            reached += a.is_some() as usize;
        }
        assert!(reached > 100, "{rule:?}: {reached} rows reached");
    }
}

#[test]
fn a_corner_point_takes_both_walls_rules_at_its_diagonal_image() {
    // a Navier-slip bottom (L = 2 dx) meets no-slip sides and a free-slip top; for a linear
    // velocity field the fit at the image across both walls is exact, so every reached corner
    // point must carry R_side(R_other(v(image))), and every point behind one wall R(v(image))
    let text = two_fluid_scene()
        .replace("[[fluids]]\nname = \"gas\"", "[walls.bottom]\nvelocity = { slip_length = 2.0e-4 }\n[walls.top]\nvelocity = \"free-slip\"\n[[fluids]]\nname = \"gas\"");
    let sim = Simulation::new(scene(&text)).unwrap();
    let (p, n) = (&sim.points, sim.points.n_fluid);
    let [lx, ly] = p.size;
    let field = |x: Vec2| Vec2::new(0.3 + 40.0 * x.x - 70.0 * x.y, -0.2 + 90.0 * x.x + 20.0 * x.y);
    let mut velocity: Vec<Vec2> = p.position.iter().map(|&x| field(x)).collect();
    let walls = FlowWalls::new(
        p,
        &sim.scene.walls,
        &sim.wall_neighbours,
        WallExtrapolation::Linear,
        2,
        None,
    );
    walls.apply_velocity(&sim.wall_neighbours, &mut velocity, n);
    let (mut corners, mut single) = (0, 0);
    for r in 0..p.n_wall() {
        // rows whose members span no plane keep the weighted average (not exact)
        let members: Vec<Vec2> = sim
            .wall_neighbours
            .of(r)
            .iter()
            .map(|&j| p.position[j as usize])
            .collect();
        let collinear = members.len() < 3 || {
            let d = |m: &Vec2| m - members[0];
            members
                .iter()
                .all(|m| members.iter().all(|k| d(m).perp(&d(k)).abs() < 1e-15))
        };
        if collinear {
            continue;
        }
        let x = p.position[n + r];
        let (below, above) = (x.y < 0.0, x.y > ly);
        let (left, right) = (x.x < 0.0, x.x > lx);
        // a coordinate reflected across [0, l] where it lies outside
        let reflect = |c: f64, l: f64| {
            (c < 0.0)
                .then_some(-c)
                .or((c > l).then_some(2.0 * l - c))
                .unwrap_or(c)
        };
        let image = Vec2::new(reflect(x.x, lx), reflect(x.y, ly));
        let u = field(image);
        // bottom: tangential times (L - d) / (L + d), normal mirrored; top: normal mirrored
        let bottom = |v: Vec2| Vec2::new(v.x * (2.0e-4 + x.y) / (2.0e-4 - x.y), -v.y);
        let top = |v: Vec2| Vec2::new(v.x, -v.y);
        let across_y = |v: Vec2| {
            if below {
                bottom(v)
            } else if above {
                top(v)
            } else {
                v
            }
        };
        let expected = if left || right { -across_y(u) } else { across_y(u) };
        let got = velocity[n + r];
        assert!(
            (got - expected).norm() < 1e-9 * (1.0 + expected.norm()),
            "row {r} at {x:?}: {got:?} vs {expected:?}"
        );
        if (left || right) && (below || above) {
            corners += 1;
        } else {
            single += 1;
        }
    }
    assert!(
        corners >= 12 && single > 100,
        "{corners} corner rows, {single} others"
    );
}
