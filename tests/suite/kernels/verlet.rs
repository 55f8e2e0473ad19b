//! Verlet lists against fresh cell-list searches and the O(N^2) oracle on moving points.

use pddo::kernels::neighbours::{naive_search, CellList, NeighbourList};
use pddo::kernels::periodic::Periodicity;
use pddo::kernels::verlet::{Query, VerletLists};
use pddo::{Vec2, Vec3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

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

/// Verlet lists on points drifting across the periodic z seam of a 3D box equal the oracle at
/// every update, searching only when the skin is used up.
#[test]
fn verlet_lists_in_3d_equal_the_oracle_on_moving_points() {
    let mut rng = StdRng::seed_from_u64(31);
    let periodicity = Periodicity::new([1.0, 1.0, 0.5], [false, false, true]);
    let mut pts: Vec<Vec3> = (0..1500)
        .map(|_| {
            Vec3::new(
                rng.random_range(0.0..1.0),
                rng.random_range(0.0..1.0),
                rng.random_range(0.0..0.5),
            )
        })
        .collect();
    let (radius, skin) = (0.12, 0.03);
    let mut verlet = VerletLists::default();
    let mut family = NeighbourList::default();
    let steps = 40;
    for step in 0..steps {
        let queries = [Query {
            rows: 0..pts.len(),
            radius,
            accept: &|_| true,
        }];
        verlet.update(&pts, periodicity, skin, &queries, &mut [&mut family]);
        let oracle = naive_search(&pts, 0..pts.len(), radius, periodicity, |_| true);
        assert_eq!(family, oracle, "step {step}");
        for x in &mut pts {
            *x += Vec3::new(
                rng.random_range(-5e-4..5e-4),
                rng.random_range(-5e-4..5e-4),
                0.0015,
            );
            *x = periodicity.wrap(*x);
        }
    }
    assert!(
        verlet.searches > 2 && verlet.searches < steps / 3,
        "{} searches",
        verlet.searches
    );
}
