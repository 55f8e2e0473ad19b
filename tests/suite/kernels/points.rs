//! Lattice, regions and fictitious layers.

use crate::common::scene;
use pddo::kernels::points::{MaterialPoints, KIND_FLUID, KIND_WALL};
use pddo::scene::WallSide;

const TWO_FLUIDS: &str = r#"
name = "t"
[domain]
size = [1.0, 0.5]
spacing = 0.05
[[fluids]]
name = "a"
density = 2.0
[[fluids]]
name = "b"
density = 8.0
[[regions]]
fluid = "b"
circle = { center = [0.5, 0.25], radius = 0.1 }
[run]
end_time = 0.0
"#;

#[test]
fn lattice_counts_and_layers() {
    let p = MaterialPoints::from_scene(&scene(TWO_FLUIDS));
    assert_eq!(p.n_fluid, 20 * 10);
    assert_eq!(p.n_wall(), 26 * 16 - 200);
    assert!(p.kind[..p.n_fluid].iter().all(|&k| k == KIND_FLUID));
    assert!(p.kind[p.n_fluid..].iter().all(|&k| k == KIND_WALL));
    for (i, x) in p.position[..p.n_fluid].iter().enumerate() {
        assert!(
            x.x > 0.0 && x.x < 1.0 && x.y > 0.0 && x.y < 0.5,
            "fluid point {i} outside"
        );
    }
    for (r, w) in p.walls.iter().enumerate() {
        let x = p.position[p.n_fluid + r];
        assert_eq!(w.side[0] == Some(WallSide::Left), x.x < 0.0);
        assert_eq!(w.side[0] == Some(WallSide::Right), x.x > 1.0);
        assert_eq!(w.side[1] == Some(WallSide::Bottom), x.y < 0.0);
        assert_eq!(w.side[1] == Some(WallSide::Top), x.y > 0.5);
        assert!(x.x > -0.15 - 1e-12 && x.y < 0.65 + 1e-12);
    }
}

#[test]
fn regions_paint_phase_and_mass() {
    let p = MaterialPoints::from_scene(&scene(TWO_FLUIDS));
    let counts = p.phase_counts(2);
    // cell centres within r = 0.1 of (0.5, 0.25), spacing 0.05: 12 points
    assert_eq!(counts, vec![200 - 12, 12]);
    for i in 0..p.n_fluid {
        let rho = if p.phase[i] == 1 { 8.0 } else { 2.0 };
        approx::assert_relative_eq!(p.mass[i], rho * 0.05 * 0.05, max_relative = 1e-14);
        approx::assert_relative_eq!(p.volume[i], 0.05 * 0.05, max_relative = 1e-14);
    }
}

#[test]
fn perturbation_displaces_each_point_within_its_cell_reproducibly() {
    let lattice = MaterialPoints::from_scene(&scene(TWO_FLUIDS));
    let with = |seed: u64| {
        let text = format!("{TWO_FLUIDS}[initial]\nperturbation = {{ amplitude = 0.3, seed = {seed} }}\n");
        MaterialPoints::from_scene(&scene(&text))
    };
    let (a, again, other) = (with(1), with(1), with(2));
    let dx = lattice.spacing;
    let mut largest: f64 = 0.0;
    for i in 0..lattice.n_fluid {
        let d = a.position[i] - lattice.position[i];
        assert!(d.x.abs() <= 0.3 * dx && d.y.abs() <= 0.3 * dx, "point {i}: {d}");
        largest = largest.max(d.x.abs()).max(d.y.abs());
        assert_eq!(a.position[i], again.position[i], "same seed, same lattice");
        assert_eq!((a.phase[i], a.mass[i]), (lattice.phase[i], lattice.mass[i]));
    }
    assert!(largest > 0.25 * dx, "draws fill the range: {largest}");
    assert!((0..lattice.n_fluid).any(|i| a.position[i] != other.position[i]));
    assert_eq!(
        a.position[a.n_fluid..],
        lattice.position[lattice.n_fluid..],
        "fictitious points stay on the lattice"
    );
}
