//! Cell-list neighbour search against the O(N^2) oracle.

use pddo::kernels::neighbours::{naive_search, CellList, NeighbourList};
use pddo::kernels::periodic::Periodicity;
use pddo::{Vec2, Vec3};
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

/// Cubic lattice of n^3 points with spacing dx, x fastest, origin at `corner`.
fn cubic_lattice(n: usize, dx: f64, corner: Vec3) -> Vec<Vec3> {
    (0..n * n * n)
        .map(|k| corner + Vec3::new((k % n) as f64, (k / n % n) as f64, (k / (n * n)) as f64) * dx)
        .collect()
}

/// The 3D cell list (cells of `cell`) and the 3D oracle agree, with sorted rows.
fn check_3d(positions: &[Vec3], radius: f64, cell: f64, periodicity: Periodicity<3>) -> NeighbourList {
    let n = positions.len();
    let fast = CellList::build(positions, cell, periodicity).search(positions, 0..n, radius, |_| true);
    assert_eq!(fast, naive_search(positions, 0..n, radius, periodicity, |_| true));
    for r in 0..fast.rows() {
        assert!(fast.of(r).windows(2).all(|w| w[0] < w[1]), "row {r} not sorted");
    }
    fast
}

/// In 3D the family at horizon 3 dx holds the 122 lattice points of the ball of radius 3 (123
/// with the point itself); a corner holds the points of its octant within radius 3, less itself.
#[test]
fn cubic_lattice_has_122_neighbours_inside() {
    let (n, dx) = (11, 0.21);
    let pts = cubic_lattice(n, dx, Vec3::new(0.4, -1.1, 2.0));
    let radius = 3.0 * dx * (1.0 + 1e-9);
    let list = check_3d(&pts, radius, radius, Periodicity::NONE);
    let inside = |c: usize| (3..n - 3).contains(&c);
    for r in 0..list.rows() {
        if inside(r % n) && inside(r / n % n) && inside(r / (n * n)) {
            assert_eq!(list.of(r).len(), 122, "interior point {r}");
        }
    }
    let octant = (0..4usize)
        .flat_map(|a| (0..4usize).flat_map(move |b| (0..4usize).map(move |c| a * a + b * b + c * c)))
        .filter(|&q| q <= 9)
        .count();
    assert_eq!(list.of(0).len(), octant - 1, "corner family");
}

/// Random points in a 3D box, with each choice of periodic directions and cells smaller and
/// larger than the radius: the cell list equals the oracle.
#[test]
fn random_points_in_3d_match_the_oracle() {
    let size = [1.0, 0.6, 0.4];
    for (seed, periodic) in [
        [false, false, false],
        [true, false, false],
        [false, false, true],
        [true, true, true],
    ]
    .into_iter()
    .enumerate()
    {
        let mut rng = StdRng::seed_from_u64(seed as u64 + 20);
        let pts: Vec<Vec3> = (0..2500)
            .map(|_| Vec3::from_fn(|a, _| rng.random_range(0.0..size[a])))
            .collect();
        let periodicity = Periodicity::new(size, periodic);
        let radius = 0.09;
        for cell in [radius, 0.45 * radius, 2.2 * radius] {
            let list = check_3d(&pts, radius, cell, periodicity);
            assert!(
                list.bonds() > 2 * pts.len(),
                "{periodic:?}: too few bonds to be a test"
            );
        }
    }
}
