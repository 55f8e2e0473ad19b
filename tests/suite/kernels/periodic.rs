//! Periodic boundaries: minimum-image bonds, the periodic cell list against the oracle, the
//! edge-free periodic lattice, PDDO convergence across the seam, and heat conduction in a
//! channel periodic in x against the analytic series.

use crate::common::scene;
use crate::physics::heat::{advance, series, L, T_BOTTOM, T_TOP};
use pddo::kernels::neighbours::{naive_search, CellList, NeighbourList};
use pddo::kernels::operators::{GradientOrder, OperatorRequest, Operators, Weight};
use pddo::kernels::periodic::Periodicity;
use pddo::kernels::points::MaterialPoints;
use pddo::physics::heat::TEMPERATURE;
use pddo::scene::{Scene, WallSide};
use pddo::solver::Simulation;
use pddo::Vec2;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use std::f64::consts::PI;
use std::path::Path;

#[test]
fn bond_is_the_minimum_image() {
    let p = Periodicity::new([2.0, 1.0], [true, false]);
    assert_eq!(p.period, [Some(2.0), None]);
    let b = p.bond(Vec2::new(0.1, 0.2), Vec2::new(1.9, 0.9));
    assert!((b - Vec2::new(-0.2, 0.7)).norm() < 1e-15, "{b}");
    // Antisymmetric, also for an image far away.
    let (a, c) = (Vec2::new(0.3, 0.4), Vec2::new(-5.7, 3.0));
    assert!((p.bond(a, c) + p.bond(c, a)).norm() < 1e-14);
    assert!((p.bond(a, c) - Vec2::new(0.0, 2.6)).norm() < 1e-14);
    // Components never exceed half a period.
    let both = Periodicity::new([2.0, 1.0], [true, true]);
    let mut rng = StdRng::seed_from_u64(5);
    for _ in 0..1000 {
        let from = Vec2::new(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0));
        let to = Vec2::new(rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0));
        let b = both.bond(from, to);
        assert!(b.x.abs() <= 1.0 + 1e-12 && b.y.abs() <= 0.5 + 1e-12, "{b}");
        let k = (to - from - b).component_div(&Vec2::new(2.0, 1.0));
        assert!((k - k.map(f64::round)).norm() < 1e-9, "not an image: {k}");
    }
    // Without periodic directions the bond is the plain difference, bit for bit.
    let (u, v) = (Vec2::new(0.1, 0.7), Vec2::new(0.3, -0.2));
    assert_eq!(Periodicity::NONE.bond(u, v), v - u);
    assert_eq!(Periodicity::<2>::default(), Periodicity::NONE);
    assert_eq!(Periodicity::new([2.0, 1.0], [false, false]), Periodicity::NONE);
}

#[test]
fn wrap_brings_positions_into_the_period() {
    let p = Periodicity::new([2.0, 1.0], [true, false]);
    let w = p.wrap(Vec2::new(-0.5, -0.5));
    assert!((w - Vec2::new(1.5, -0.5)).norm() < 1e-15, "{w}");
    assert_eq!(p.wrap(Vec2::new(4.25, 7.0)), Vec2::new(0.25, 7.0));
    assert_eq!(p.wrap(Vec2::new(2.0, 0.0)).x, 0.0);
    // A tiny negative coordinate must not round up to the period itself.
    assert_eq!(p.wrap(Vec2::new(-1e-20, 0.0)).x, 0.0);
    let both = Periodicity::new([2.0, 1.0], [true, true]);
    let mut rng = StdRng::seed_from_u64(6);
    for _ in 0..1000 {
        let x = Vec2::new(rng.random_range(-9.0..9.0), rng.random_range(-9.0..9.0));
        let w = both.wrap(x);
        assert!((0.0..2.0).contains(&w.x) && (0.0..1.0).contains(&w.y), "{w}");
        assert!(both.bond(x, w).norm() < 1e-12);
    }
}

/// Periodic cell list (cell side `cell`) and periodic oracle agree; returns the list.
fn check(positions: &[Vec2], radius: f64, cell: f64, periodicity: Periodicity) -> NeighbourList {
    let n = positions.len();
    let grid = CellList::build(positions, cell, periodicity);
    let fast = grid.search(positions, 0..n, radius, |_| true);
    let slow = naive_search(positions, 0..n, radius, periodicity, |_| true);
    assert_eq!(fast, slow, "cell {cell}, {periodicity:?}");
    for r in 0..n {
        assert!(
            fast.of(r).windows(2).all(|w| w[0] < w[1]),
            "row {r} not sorted or twice"
        );
    }
    let mut reused = NeighbourList::default();
    grid.search_into(positions, 0..n, radius, |_| true, &mut reused);
    assert_eq!(reused, fast);
    fast
}

/// Random points in [0, 2] x [0, 1], some beyond the box (wall layers, drifted points), plus a
/// pair across each seam.
fn random_box(seed: u64, n: usize) -> Vec<Vec2> {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut pts: Vec<Vec2> = (0..n)
        .map(|_| Vec2::new(rng.random_range(-0.1..2.1), rng.random_range(-0.1..1.1)))
        .collect();
    pts.extend([
        Vec2::new(0.01, 0.5),
        Vec2::new(1.99, 0.5),
        Vec2::new(1.0, 0.005),
        Vec2::new(1.0, 0.995),
    ]);
    pts
}

#[test]
fn periodic_cell_list_matches_periodic_oracle() {
    for (seed, periodic) in [(1, [true, false]), (2, [false, true]), (3, [true, true])] {
        let periodicity = Periodicity::new([2.0, 1.0], periodic);
        let pts = random_box(seed, 3000);
        let n = pts.len();
        for radius in [0.03, 0.07] {
            let list = check(&pts, radius, radius, periodicity);
            assert!(list.bonds() > n, "{periodic:?}: too few bonds to be a test");
            // The pairs across the seams are members of each other's families.
            let across = |a: usize, b: usize| list.of(a).contains(&(b as u32));
            assert_eq!(across(n - 4, n - 3), periodic[0], "{periodic:?}: x seam");
            assert_eq!(across(n - 2, n - 1), periodic[1], "{periodic:?}: y seam");
            check(&pts, radius, 2.7 * radius, periodicity);
            check(&pts, radius, 0.4 * radius, periodicity);
        }
    }
}

#[test]
fn short_periods_find_each_member_once() {
    // Periods of 1, 2, 3 and 4 cells, and a period shorter than the radius: the stencil covers
    // the whole period and every member is still found exactly once (by its nearest image).
    for (seed, cells) in [
        (11u64, 1.0),
        (12, 2.0),
        (13, 2.5),
        (14, 3.0),
        (15, 4.0),
        (16, 0.6),
    ] {
        let mut rng = StdRng::seed_from_u64(seed);
        let radius = 0.1;
        let period = cells * radius;
        let pts: Vec<Vec2> = (0..400)
            .map(|_| Vec2::new(rng.random_range(0.0..period), rng.random_range(0.0..1.0)))
            .collect();
        for periodic in [[true, false], [true, true]] {
            let periodicity = Periodicity::new([period, 1.0], periodic);
            let list = check(&pts, radius, radius, periodicity);
            assert!(list.bonds() > 0);
            check(&pts, radius, 0.3 * radius, periodicity);
        }
    }
}

/// A box of `nx` x `ny` cells of side 1/`n`, periodic in x (walls at the bottom and top).
fn periodic_x_scene(n: usize, nx: usize, ny: usize) -> Scene {
    let dx = 1.0 / n as f64;
    scene(&format!(
        r#"
name = "t"
[domain]
size = [{}, {}]
spacing = {dx}
periodic = ["x"]
[[fluids]]
name = "a"
density = 1.0
[run]
end_time = 0.0
"#,
        nx as f64 * dx,
        ny as f64 * dx
    ))
}

/// Fluid families with the inclusive horizon delta (1 + 1e-9).
fn families(points: &MaterialPoints) -> NeighbourList {
    let radius = points.horizon * (1.0 + 1e-9);
    let grid = CellList::build(&points.position, radius, points.periodicity);
    grid.search(&points.position, 0..points.n_fluid, radius, |_| true)
}

#[test]
fn periodic_lattice_has_no_edge() {
    let (nx, ny) = (12, 10);
    let points = MaterialPoints::from_scene(&periodic_x_scene(10, nx, ny));
    let lx = points.size[0];
    assert!((lx - 1.2).abs() < 1e-12);
    assert_eq!(points.periodicity, Periodicity::new(points.size, [true, false]));
    assert_eq!(points.n_fluid, nx * ny);
    // Bottom and top layers only, spanning exactly the period: no corners, no side layers.
    assert_eq!(points.n_wall(), 2 * 3 * nx);
    for (r, w) in points.walls.iter().enumerate() {
        let x = points.position[points.n_fluid + r];
        assert_eq!(w.side[0], None);
        assert_eq!(w.side[1] == Some(WallSide::Bottom), x.y < 0.0);
        assert_eq!(w.side[1] == Some(WallSide::Top), x.y > 1.0);
        assert!(x.x > 0.0 && x.x < lx, "wall point {r} at {x}");
    }
    let list = families(&points);
    for i in 0..points.n_fluid {
        assert_eq!(list.of(i).len(), 28, "fluid point {i} at {}", points.position[i]);
    }
    let dx = points.spacing;
    let first = points.position[0];
    let last = points.position[nx - 1];
    assert!((first.x - dx / 2.0).abs() < 1e-12 && (last.x - (lx - dx / 2.0)).abs() < 1e-12);
    assert!(
        list.of(0).contains(&(nx as u32 - 1)),
        "x = dx/2 and Lx - dx/2 are neighbours"
    );
    // Matches the oracle, walls included.
    let radius = points.horizon * (1.0 + 1e-9);
    let all = CellList::build(&points.position, radius, points.periodicity).search(
        &points.position,
        0..points.len(),
        radius,
        |_| true,
    );
    let oracle = naive_search(
        &points.position,
        0..points.len(),
        radius,
        points.periodicity,
        |_| true,
    );
    assert_eq!(all, oracle);
    // Periodic in x and y: no fictitious points at all, every family full.
    let text = "name = \"t\"\n[domain]\nsize = [1.0, 1.0]\nspacing = 0.1\nperiodic = [\"y\", \"x\"]\n\
                [[fluids]]\nname = \"a\"\ndensity = 1.0\n[run]\nend_time = 0.0\n";
    let both = MaterialPoints::from_scene(&scene(text));
    assert_eq!((both.n_fluid, both.n_wall()), (100, 0));
    let list = families(&both);
    assert!((0..100).all(|i| list.of(i).len() == 28));
}

/// The PDDO gradient and Laplacian of sin(k x), k = 2 pi / Lx, at spacing 1/n (Lx = 1), as
/// multiples of the exact ones, k cos(k x) and -k^2 sin(k x), at every fluid point: on an
/// edge-free lattice both ratios are the same at every point. Also the largest |d/dy|.
fn sine_ratios(n: usize) -> (Vec<f64>, Vec<f64>, f64) {
    let points = MaterialPoints::from_scene(&periodic_x_scene(n, n, n / 4));
    let list = families(&points);
    let mut ops = Operators::<2>::default();
    let request = OperatorRequest {
        gradient: Some(GradientOrder::First),
        laplacian: true,
        hessian: false,
        weight: Weight::Gaussian,
    };
    ops.rebuild(
        &points.position,
        &points.volume,
        &list,
        0,
        points.horizon,
        &request,
        points.periodicity,
    );
    let k = 2.0 * PI;
    let f: Vec<f64> = points.position.iter().map(|x| (k * x.x).sin()).collect();
    let (mut gradient, mut laplacian, mut dy) = (Vec::new(), Vec::new(), 0.0f64);
    for i in 0..points.n_fluid {
        let x = points.position[i].x;
        let g = ops.gradient_at(&list, 0, &f, i);
        gradient.push(g.x / (k * (k * x).cos()));
        laplacian.push(ops.laplacian_at(&list, 0, &f, i) / (-k * k * (k * x).sin()));
        dy = dy.max(g.y.abs());
    }
    (gradient, laplacian, dy)
}

#[test]
fn pddo_of_a_periodic_sine_converges_at_second_order_everywhere() {
    let mut errors = Vec::new();
    for n in [16, 32, 64] {
        let (gradient, laplacian, dy) = sine_ratios(n);
        // Lattice points at x = dx/2 and Lx - dx/2 (first and last columns) included.
        for (name, ratios) in [("gradient", &gradient), ("laplacian", &laplacian)] {
            let (lo, hi) = ratios
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &r| {
                    (lo.min(r), hi.max(r))
                });
            assert!(
                hi - lo < 1e-9,
                "n = {n}: {name} ratio varies over [{lo}, {hi}]: an edge"
            );
        }
        assert!(dy < 1e-9, "n = {n}: d/dy = {dy:e}");
        errors.push([(1.0 - gradient[0]).abs(), (1.0 - laplacian[0]).abs()]);
    }
    println!("periodic sine, relative [gradient, laplacian] error at n = 16, 32, 64: {errors:?}");
    for pair in errors.windows(2) {
        for (q, (coarse, fine)) in pair[0].iter().zip(&pair[1]).enumerate() {
            let order = (coarse / fine).log2();
            assert!(
                (1.9..2.1).contains(&order),
                "quantity {q}: order {order}, {errors:?}"
            );
        }
    }
    assert!(errors[2][0] < 1e-2 && errors[2][1] < 1e-2, "{:?}", errors[2]);
}

#[test]
fn periodic_channel_scene_resolves_and_round_trips() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes/good/periodic_channel.toml");
    let s = Scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(s.domain.periodic, [true, false]);
    assert!(!s.domain.has_wall(WallSide::Left) && s.domain.has_wall(WallSide::Top));
    let text = s.to_toml();
    assert!(text.contains("periodic = [\"x\"]"), "{text}");
    assert!(
        !text.contains("[walls.left]") && !text.contains("[walls.right]"),
        "{text}"
    );
    assert!(text.contains("[walls.top]"), "{text}");
    let again = Scene::from_toml_str(&text, &s.source, &[]).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert_eq!(again, s);
}

/// Conduction between Dirichlet bottom/top walls in a layer periodic in x (spec §6.4 with the
/// side walls replaced by periodicity), 64 spacings over the height L and L/4 wide, to t = 0.1 s;
/// the second fluid (identical) fills x >= L/8 when `two_phases`. Returns the largest spread
/// of T along x over the rows (K) and the max |T - series| / (T_top - T_bottom).
fn periodic_layer(two_phases: bool) -> (f64, f64) {
    let cells = 64;
    let dx = L / cells as f64;
    let width = L / 4.0;
    let painted = if two_phases { "right" } else { "left" };
    let text = format!(
        r#"
name = "periodic_layer"
[domain]
size = [{width:e}, {L:e}]
spacing = {dx:e}
periodic = ["x"]
[walls.bottom]
temperature = {T_BOTTOM:?}
[walls.top]
temperature = {T_TOP:?}
[[fluids]]
name = "left"
density = 250.0
conductivity = 1.2e-6
heat_capacity = 0.5e-4
[[fluids]]
name = "right"
density = 250.0
conductivity = 1.2e-6
heat_capacity = 0.5e-4
[[regions]]
fluid = "{painted}"
rectangle = {{ min = [{:e}, 0.0], max = [{width:e}, {L:e}] }}
[initial]
temperature = {T_BOTTOM:?}
[effects.heat]
[run]
end_time = 0.1
outputs = []
"#,
        width / 2.0
    );
    let mut sim = Simulation::new(scene(&text)).unwrap();
    let nx = cells / 4;
    assert_eq!(sim.points.n_fluid, nx * cells);
    advance(&mut sim, 0.1);
    let t = sim.fields.get(TEMPERATURE).expect("heat is on");
    let spread = t[..sim.points.n_fluid]
        .chunks(nx)
        .map(|row| {
            let (lo, hi) = row
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                    (lo.min(v), hi.max(v))
                });
            hi - lo
        })
        .fold(0.0, f64::max);
    let alpha = 1.2e-6 / (250.0 * 0.5e-4);
    let error = (0..sim.points.n_fluid)
        .map(|i| (t[i] - series(sim.points.position[i].y, 0.1, alpha)).abs())
        .fold(0.0, f64::max)
        / (T_TOP - T_BOTTOM);
    (spread, error)
}

#[test]
fn heat_in_a_periodic_layer_is_independent_of_x_and_matches_the_series() {
    let (spread, error) = periodic_layer(false);
    println!("periodic layer at L/64, one phase: spread in x {spread:e} K, max error / dT {error:e}");
    assert!(spread < 1e-9, "T depends on x: spread {spread:e} K");
    // The tolerance of effects::heat at L/64.
    assert!(error < 1e-3, "error at L/64 = {error:e}");
    // Two identical phases: the linear wall fit uses only the members of the phase at the
    // mirror image, one-sided next to the two interfaces (x = Lx/2 and the seam), so its
    // truncation error differs there: a spread of about 2e-8 K that comes from the wall stencil
    // at material interfaces, not from the periodicity.
    let (spread, error) = periodic_layer(true);
    println!("periodic layer at L/64, two phases: spread in x {spread:e} K, max error / dT {error:e}");
    assert!(spread < 1e-7, "T depends on x: spread {spread:e} K");
    assert!(error < 1e-3, "error at L/64 = {error:e}");
}
