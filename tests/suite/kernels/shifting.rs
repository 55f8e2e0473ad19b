//! Point shifting (Eqs. 128–132): the global and the per-family speed scale.

use crate::common::scene;
use pddo::kernels::shifting::{shift, ShiftScale};
use pddo::solver::Simulation;
use pddo::Vec2;

/// One fluid in a closed box, flow on, nothing run.
fn box_at_rest() -> Simulation {
    let text = r#"
name = "shift_box"
[domain]
size = [1.0, 0.5]
spacing = 0.05
[[fluids]]
name = "water"
density = 1000.0
viscosity = 1.0e-3
sound_speed = 10.0
[effects.flow]
[run]
end_time = 0.0
outputs = []
"#;
    Simulation::new(scene(text)).unwrap()
}

#[test]
fn family_speed_leaves_still_regions_alone_and_matches_the_global_shift_where_the_flow_is() {
    // a disordered lattice; only the points left of x = 0.25 move (at 1 m/s, the box's |v|max)
    let mut sim = box_at_rest();
    let n = sim.points.n_fluid;
    let dx = sim.points.spacing;
    for (i, x) in sim.points.position[..n].iter_mut().enumerate() {
        let t = i as f64;
        *x += Vec2::new((1.7 * t).sin(), (2.3 * t).cos()) * 0.1 * dx;
    }
    let velocity: Vec<Vec2> = sim
        .points
        .position
        .iter()
        .enumerate()
        .map(|(i, x)| {
            if i < n && x.x < 0.25 {
                Vec2::new(1.0, 0.0)
            } else {
                Vec2::zeros()
            }
        })
        .collect();
    let dt = 1e-3;
    let before = sim.points.position.clone();
    let moved = |scale: ShiftScale| {
        let mut points = sim.points.clone();
        let mut scratch = Vec::new();
        shift(&mut points, &sim.neighbours, 0.1, scale, &mut scratch);
        points.position
    };
    let global = moved(ShiftScale::Global(dt));
    let family = moved(ShiftScale::Family {
        velocity: &velocity,
        dt,
    });
    let horizon = sim.points.horizon;
    let (mut still, mut flowing) = (0, 0);
    for i in 0..n {
        let x = before[i].x;
        let global_shift = (global[i] - before[i]).norm();
        assert!(
            global_shift > 0.0,
            "point {i}: the global shift moves every disordered point"
        );
        if x > 0.25 + horizon + 0.2 * dx {
            // no moving member: no shift
            assert_eq!(family[i], before[i], "point {i} at x = {x}");
            still += 1;
        } else if x < 0.25 - 0.2 * dx {
            // its own speed is |v|max: the same shift as the global scale
            assert_eq!(family[i], global[i], "point {i} at x = {x}");
            flowing += 1;
        }
    }
    assert!(
        still > 100 && flowing > 20,
        "{still} still, {flowing} flowing points"
    );
}

/// The shift never moves a point into the half cell between the first lattice layer and a
/// wall (d0 = dx / 2), nor deeper into it: the second row pressed down to 1.3 dx pushes the
/// bottom row towards the wall, which then stays at d0 exactly, and a point already at 0.3 dx
/// does not come closer.
#[test]
fn the_shift_keeps_points_out_of_the_wall_gap() {
    let mut sim = box_at_rest();
    let n = sim.points.n_fluid;
    let dx = sim.points.spacing;
    let row = |y: f64, k: f64| (y - (k + 0.5) * dx).abs() < 1e-9;
    let mut inside = None;
    for i in 0..n {
        let x = &mut sim.points.position[i];
        if row(x.y, 1.0) {
            x.y = 1.3 * dx;
        } else if row(x.y, 0.0) && inside.is_none() && x.x > 0.3 && x.x < 0.7 {
            x.y = 0.3 * dx;
            inside = Some(i);
        }
    }
    let inside = inside.unwrap();
    let before = sim.points.position.clone();
    let mut scratch = Vec::new();
    shift(
        &mut sim.points,
        &sim.neighbours,
        0.1,
        ShiftScale::Global(0.05),
        &mut scratch,
    );
    let after = &sim.points.position;
    let mut clamped = 0;
    for i in 0..n {
        let (b, a) = (before[i], after[i]);
        for d in [a.x, a.y, 1.0 - a.x, 0.5 - a.y] {
            assert!(d >= 0.3 * dx - 1e-12, "point {i} at {a:?}");
        }
        if i == inside {
            assert!(a.y >= b.y - 1e-15, "{b:?} -> {a:?}");
        } else if row(b.y, 0.0) && b.x > 0.1 && b.x < 0.9 {
            assert!(a.y >= 0.5 * dx - 1e-15, "{b:?} -> {a:?}");
            if (a.y - 0.5 * dx).abs() < 1e-15 {
                clamped += 1;
            }
        }
    }
    let moved_up = (0..n)
        .filter(|&i| (before[i].y - 1.3 * dx).abs() < 1e-9 && after[i].y > before[i].y)
        .count();
    println!("bottom-row points held at d0: {clamped}; second-row points moved up: {moved_up}");
    assert!(clamped >= 10, "{clamped}");
    assert!(moved_up >= 10, "{moved_up}");
}
