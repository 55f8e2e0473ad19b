//! Cell-list neighbour search against the O(N^2) oracle.

use pddo::kernels::neighbours::{naive_search, CellList, NeighbourList, Query, VerletLists};
use pddo::kernels::periodic::Periodicity;
use pddo::Vec2;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

/// Square lattice of n x n points with spacing dx, row-major, origin at `corner`.
pub fn lattice(n: usize, dx: f64, corner: Vec2) -> Vec<Vec2> {
    (0..n * n)
        .map(|k| corner + Vec2::new((k % n) as f64, (k / n) as f64) * dx)
        .collect()
}

/// Cell list (cell size = radius) and oracle agree; returns the list. Also checks the
/// sorted-row invariant and the reuse path.
fn check(positions: &[Vec2], queries: std::ops::Range<usize>, radius: f64) -> NeighbourList {
    check_with(positions, queries, radius, radius, |_| true)
}

fn check_with(
    positions: &[Vec2],
    queries: std::ops::Range<usize>,
    radius: f64,
    cell: f64,
    accept: impl Fn(usize) -> bool + Sync + Copy,
) -> NeighbourList {
    let grid = CellList::build(positions, cell, Periodicity::NONE);
    let fast = grid.search(positions, queries.clone(), radius, accept);
    let slow = naive_search(positions, queries.clone(), radius, Periodicity::NONE, accept);
    assert_eq!(fast, slow);
    assert_eq!(fast.rows(), queries.len());
    assert_eq!(fast.offsets().len(), queries.len() + 1);
    for r in 0..fast.rows() {
        assert!(fast.of(r).windows(2).all(|w| w[0] < w[1]), "row {r} not sorted");
        assert!(!fast.of(r).contains(&((queries.start + r) as u32)));
        assert_eq!(fast.of(r).len(), fast.range(r).len());
    }
    let mut reused = fast.clone();
    grid.search_into(positions, queries, radius, accept, &mut reused);
    assert_eq!(reused, fast);
    fast
}

#[test]
fn lattice_has_28_neighbours_inside() {
    let (n, dx) = (20, 0.37);
    let pts = lattice(n, dx, Vec2::new(-1.3, 2.1));
    let radius = 3.0 * dx * (1.0 + 1e-9);
    let list = check(&pts, 0..pts.len(), radius);
    let mut interior = 0;
    for r in 0..list.rows() {
        let (i, j) = (r % n, r / n);
        if (3..n - 3).contains(&i) && (3..n - 3).contains(&j) {
            assert_eq!(list.of(r).len(), 28, "interior point {r}");
            interior += 1;
        }
    }
    assert_eq!(interior, (n - 6) * (n - 6));
    // Corner: the quarter disc, 3 + 3 + 3 + 1 members (columns a = 0, 1, 2, 3).
    let corner = list.of(0).len();
    assert_eq!(corner, 10, "corner family");
}

#[test]
fn lattice_at_small_spacing_and_larger_cells() {
    let dx = 1e-5;
    let pts = lattice(25, dx, Vec2::new(3e-3, -2e-3));
    let radius = 3.0 * dx * (1.0 + 1e-9);
    check(&pts, 0..pts.len(), radius);
    check_with(&pts, 0..pts.len(), radius, 2.5 * radius, |_| true);
    check_with(&pts, 0..pts.len(), radius, 0.4 * radius, |_| true);
}

#[test]
fn random_points_match_oracle() {
    for seed in [1u64, 2, 3, 42, 1234] {
        let mut rng = StdRng::seed_from_u64(seed);
        let n = 2000 + 500 * (seed as usize % 4);
        let pts: Vec<Vec2> = (0..n)
            .map(|_| Vec2::new(rng.random_range(-1.0..1.0), rng.random_range(0.0..0.5)))
            .collect();
        let radius = rng.random_range(0.02..0.08);
        let list = check(&pts, 0..n, radius);
        assert!(list.bonds() > n, "seed {seed}: too few bonds to be a test");
    }
}

#[test]
fn sub_range_with_accept_filter() {
    let mut rng = StdRng::seed_from_u64(7);
    let n = 3000;
    let pts: Vec<Vec2> = (0..n)
        .map(|_| Vec2::new(rng.random_range(0.0..1.0), rng.random_range(0.0..1.0)))
        .collect();
    let k = 1700;
    let list = check_with(&pts, 1000..2500, 0.05, 0.05, |j| j < k);
    assert_eq!(list.rows(), 1500);
    assert!(list.indices().iter().all(|&j| (j as usize) < k));
    assert!(list.bonds() > 0);
    // Empty query range.
    let empty = check_with(&pts, 10..10, 0.05, 0.05, |j| j < k);
    assert_eq!((empty.rows(), empty.bonds()), (0, 0));
}

#[test]
fn degenerate_inputs() {
    let r = 0.1;
    // No points at all.
    let none = check(&[], 0..0, r);
    assert_eq!((none.rows(), none.bonds()), (0, 0));
    // A single point: no family.
    let one = check(&[Vec2::new(5.0, -3.0)], 0..1, r);
    assert_eq!((one.rows(), one.bonds()), (1, 0));
    // Coincident points: each sees all the others (distance 0), not itself.
    let same = vec![Vec2::new(0.25, 0.25); 7];
    let list = check(&same, 0..7, r);
    assert!((0..7).all(|row| list.of(row).len() == 6));
    // Everything in one cell.
    let mut rng = StdRng::seed_from_u64(3);
    let blob: Vec<Vec2> = (0..300)
        .map(|_| Vec2::new(rng.random_range(0.0..0.01), rng.random_range(0.0..0.01)))
        .collect();
    let list = check(&blob, 0..300, 1.0);
    assert_eq!(list.bonds(), 300 * 299);
    // Widely separated clusters (huge bounding box: the grid must not explode).
    let mut far = Vec::new();
    for c in [Vec2::new(-1e9, 0.0), Vec2::new(1e9, 1e9), Vec2::new(0.0, -1e9)] {
        far.extend(lattice(6, 0.01, c));
    }
    far.push(Vec2::new(1e9 + 0.005, 1e9 + 0.005));
    let list = check(&far, 0..far.len(), 0.03 * (1.0 + 1e-9));
    assert!(list.bonds() > 0);
    // Points exactly at the radius on a line, cells equal to the radius.
    let line: Vec<Vec2> = (0..50).map(|k| Vec2::new(k as f64 * 0.5, 0.0)).collect();
    let list = check(&line, 0..50, 0.5);
    assert_eq!(list.of(10), &[9, 11]);
}

/// Verlet lists on points moving by random steps, in a box periodic in x and wrapped there:
/// at every update the families equal a fresh cell-list search and the O(N^2) oracle bit for
/// bit, while most updates only filter the candidates.
#[test]
fn verlet_lists_equal_fresh_searches_on_moving_points() {
    for periodic in [false, true] {
        let mut rng = StdRng::seed_from_u64(11);
        let (n, n_fluid, size) = (1500, 1200, 1.0);
        let periodicity = if periodic {
            Periodicity::new([size, size], [true, false])
        } else {
            Periodicity::NONE
        };
        let mut pts: Vec<Vec2> = (0..n)
            .map(|_| Vec2::new(rng.random_range(0.0..size), rng.random_range(0.0..size)))
            .collect();
        let (radius, wall_radius, skin) = (0.06, 0.08, 0.02);
        let mut verlet = VerletLists::default();
        let (mut fluid, mut wall) = (NeighbourList::default(), NeighbourList::default());
        let steps = 60;
        for step in 0..steps {
            let queries = [
                Query {
                    rows: 0..n_fluid,
                    radius,
                    accept: &|_| true,
                },
                Query {
                    rows: n_fluid..n,
                    radius: wall_radius,
                    accept: &|j| j < n_fluid,
                },
            ];
            verlet.update(&pts, periodicity, skin, &queries, &mut [&mut fluid, &mut wall]);
            let grid = CellList::build(&pts, radius, periodicity);
            assert_eq!(
                fluid,
                grid.search(&pts, 0..n_fluid, radius, |_| true),
                "step {step}"
            );
            assert_eq!(wall, grid.search(&pts, n_fluid..n, wall_radius, |j| j < n_fluid));
            assert_eq!(
                fluid,
                naive_search(&pts, 0..n_fluid, radius, periodicity, |_| true)
            );
            // fluid points drift to the right (across the seam when periodic) and jitter
            for x in &mut pts[..n_fluid] {
                *x += Vec2::new(
                    0.001 + rng.random_range(-3e-4..3e-4),
                    rng.random_range(-3e-4..3e-4),
                );
                *x = periodicity.wrap(*x);
            }
        }
        assert!(verlet.searches > 2, "the skin was never exceeded");
        assert!(
            verlet.searches < steps / 3,
            "{} searches in {steps} updates",
            verlet.searches
        );
        // skin 0: a search at every update, the same lists
        let mut direct = VerletLists::default();
        let queries = [Query {
            rows: 0..n_fluid,
            radius,
            accept: &|_| true,
        }];
        direct.update(&pts, periodicity, 0.0, &queries, &mut [&mut wall]);
        verlet.update(&pts, periodicity, skin, &queries, &mut [&mut fluid]);
        assert_eq!(fluid, wall);
        assert_eq!(direct.searches, 1);
    }
}
