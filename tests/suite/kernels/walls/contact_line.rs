//! Contact-line slip (`crates/pddo/src/kernels/walls/contact_line.rs`): the contact points found along a wall
//! against the painted feet, the rows of the band, and the velocity a slipping row takes.

use crate::common::scene;
use pddo::kernels::walls::contact_line::contact_points;
use pddo::kernels::walls::FlowWalls;
use pddo::physics::wetting::Wetting;
use pddo::scene::WallSide;
use pddo::solver::Simulation;
use pddo::Vec2;

/// A liquid rectangle over x in [x0, x1] on the bottom of a 40 x 20 mm box, dx = 1 mm.
fn sessile(x0: f64, x1: f64, extra: &str) -> Simulation {
    Simulation::new(scene(&format!(
        r#"
name = "foot"
[domain]
size = [0.04, 0.02]
spacing = 1e-3
{extra}
[[fluids]]
name = "gas"
density = 1.2
viscosity = 1e-3
[[fluids]]
name = "liquid"
density = 1000.0
viscosity = 1e-3
[[regions]]
fluid = "liquid"
rectangle = {{ min = [{x0}, 0.0], max = [{x1}, 0.006] }}
[effects.flow]
[effects.surface_tension]
coefficient = 0.07
[effects.wetting]
contact_angle = 90.0
fluid = "liquid"
walls = ["bottom"]
[run]
end_time = 0.0
outputs = []
"#
    )))
    .unwrap()
}

/// The contact points on `side` (the wetting fluid is phase 1).
fn contacts(sim: &Simulation, side: WallSide) -> Vec<Vec2> {
    let mut out = Vec::new();
    contact_points(&sim.points, side, 1, &mut Vec::new(), &mut out);
    out
}

fn xs(points: &[Vec2]) -> Vec<f64> {
    let mut x: Vec<f64> = points.iter().map(|p| p.x).collect();
    x.sort_by(f64::total_cmp);
    x
}

#[test]
fn contact_points_sit_at_the_painted_feet() {
    let sim = sessile(0.012, 0.025, "");
    let found = contacts(&sim, WallSide::Bottom);
    let x = xs(&found);
    assert_eq!(x.len(), 2, "{found:?}");
    approx::assert_abs_diff_eq!(x[0], 0.012, epsilon = 1e-12);
    approx::assert_abs_diff_eq!(x[1], 0.025, epsilon = 1e-12);
    assert!(found.iter().all(|m| (m.y - 0.0005).abs() < 1e-12), "{found:?}");
    // the top wall has no liquid in its first layer
    assert!(contacts(&sim, WallSide::Top).is_empty());
}

#[test]
fn a_foot_across_the_period_has_its_contact_point_at_the_seam() {
    let sim = sessile(0.0, 0.01, "periodic = [\"x\"]");
    let x = xs(&contacts(&sim, WallSide::Bottom));
    assert_eq!(x.len(), 2, "{x:?}");
    approx::assert_abs_diff_eq!(x[0], 0.0, epsilon = 1e-12);
    approx::assert_abs_diff_eq!(x[1], 0.01, epsilon = 1e-12);
}

/// In the band (mirror image within slip_band of a contact point along the wall) a row of the
/// no-slip wetting wall reflects the tangential velocity by Navier's (L - d) / (L + d); outside
/// it, and on the walls without wetting, by no-slip's -1.
#[test]
fn rows_within_the_band_slip_and_the_rest_stay_no_slip() {
    let band = 2.2e-3;
    let length = 2e-3;
    let sim = sessile(0.012, 0.025, "");
    let mut slip = Wetting::of(&sim.scene).unwrap().slip_band();
    slip.band = band;
    slip.slip_length = length;
    let p = &sim.points;
    let mut walls = FlowWalls::new(
        p,
        &sim.scene.walls,
        &sim.wall_neighbours,
        sim.scene.numerics.wall_extrapolation,
        2,
        Some(&slip),
    );
    walls.locate_contact_lines(p);
    let n = p.n_fluid;
    let u = Vec2::new(0.3, 0.0);
    let mut velocity = vec![u; p.len()];
    walls.apply_velocity(&sim.wall_neighbours, &mut velocity, n);
    let (mut slipping, mut sticking) = (0, 0);
    for r in 0..p.n_wall() {
        let x = p.position[n + r];
        let placement = p.walls[r];
        let bottom_only = placement.side[1] == Some(WallSide::Bottom) && placement.side[0].is_none();
        if !bottom_only {
            assert!(!walls.slipping()[r], "row {r} at {x:?}");
            continue;
        }
        let in_band = [0.012, 0.025].iter().any(|&m: &f64| (x.x - m).abs() <= band);
        assert_eq!(walls.slipping()[r], in_band, "row {r} at {x:?}");
        let d = -x.y;
        let expected = if in_band {
            (length - d) / (length + d)
        } else {
            -1.0
        };
        approx::assert_relative_eq!(velocity[n + r].x, expected * u.x, max_relative = 1e-9);
        approx::assert_abs_diff_eq!(velocity[n + r].y, 0.0, epsilon = 1e-12);
        if in_band {
            slipping += 1;
        } else {
            sticking += 1;
        }
    }
    // 2 feet x 4 columns x 3 layers in the band
    assert_eq!(slipping, 24);
    assert!(sticking > 0);
}
