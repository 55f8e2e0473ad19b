//! PDDO operators: reference values (spec App. A.1), exactness, convergence, degeneracy.

use crate::kernels::neighbours::lattice;
use nalgebra::{Matrix2, Matrix3};
use pddo::kernels::neighbours::{CellList, NeighbourList};
use pddo::kernels::operators::{GradientOrder, OperatorRequest, Operators, Weight};
use pddo::kernels::periodic::Periodicity;
use pddo::{Vec2, Vec3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use std::ops::Range;

const ALL: OperatorRequest = OperatorRequest {
    gradient: Some(GradientOrder::First),
    laplacian: true,
    hessian: true,
    weight: Weight::Gaussian,
};

const SECOND: OperatorRequest = OperatorRequest {
    gradient: Some(GradientOrder::Second),
    laplacian: true,
    hessian: true,
    weight: Weight::Gaussian,
};

/// Families with the inclusive horizon 3 dx (1 + 1e-9).
fn families(points: &[Vec2], dx: f64, queries: Range<usize>) -> NeighbourList {
    let radius = 3.0 * dx * (1.0 + 1e-9);
    CellList::build(points, radius, Periodicity::NONE).search(points, queries, radius, |_| true)
}

fn build(
    points: &[Vec2],
    volumes: &[f64],
    dx: f64,
    queries: Range<usize>,
    request: &OperatorRequest,
) -> (NeighbourList, Operators) {
    let list = families(points, dx, queries.clone());
    let mut ops = Operators::<2>::default();
    ops.rebuild(
        points,
        volumes,
        &list,
        queries.start,
        3.0 * dx,
        request,
        Periodicity::NONE,
    );
    (list, ops)
}

/// Spec App. A.1: bond (a, b) -> [g1^10, g2^20, g2^02, g2^11] for dx = 1, delta = 3, V = 1.
const TABLE: [((i32, i32), [f64; 4]); 7] = [
    ((1, 0), [8.864646e-02, 7.065421e-02, -2.392096e-02, 0.0]),
    ((0, 1), [0.0, -2.392096e-02, 7.065421e-02, 0.0]),
    ((1, 1), [5.683837e-02, 2.996445e-02, 2.996445e-02, 5.923451e-02]),
    ((2, 0), [4.673390e-02, 7.449699e-02, -2.522199e-02, 0.0]),
    ((2, 1), [2.996486e-02, 4.372305e-02, -4.230339e-03, 3.122810e-02]),
    ((2, 2), [7.898652e-03, 8.328133e-03, 8.328133e-03, 1.646327e-02]),
    ((3, 0), [7.596691e-03, 1.816446e-02, -6.149827e-03, 0.0]),
];

/// [h_xx, h_yy, h_xy] of a 2D Hessian, which must be symmetric.
fn triple(h: Matrix2<f64>) -> [f64; 3] {
    assert_eq!(h[(0, 1)], h[(1, 0)], "the Hessian is symmetric");
    [h[(0, 0)], h[(1, 1)], h[(0, 1)]]
}

fn close(got: f64, want: f64, what: &str) {
    let ok = if want == 0.0 {
        got.abs() <= 1e-12
    } else {
        ((got - want) / want).abs() <= 1e-6
    };
    assert!(ok, "{what}: got {got:e}, want {want:e}");
}

#[test]
fn appendix_a1_reference_values() {
    let n = 13;
    let centre = (n / 2) * n + n / 2;
    for dx in [1.0, 1e-4] {
        let points = lattice(n, dx, Vec2::new(0.3, -0.2));
        let volumes = vec![dx * dx; points.len()];
        let (list, ops) = build(&points, &volumes, dx, centre..centre + 1, &ALL);
        assert_eq!(list.of(0).len(), 28);
        assert!(ops.degenerate.is_empty());
        let bond = |k: usize| {
            let xi = (points[list.indices()[k] as usize] - points[centre]) / dx;
            (xi.x.round() as i32, xi.y.round() as i32)
        };
        // m2 = sum w xi1^2 V in lattice units, and g1^10 = w xi1 / m2.
        let m2: f64 = list
            .range(0)
            .map(|k| {
                let (a, _) = bond(k);
                let w = (-4.0 * (points[list.indices()[k] as usize] - points[centre]).norm_squared()
                    / (9.0 * dx * dx))
                    .exp();
                w * (a * a) as f64
            })
            .sum();
        close(m2, 7.233006439, "m2");
        for ((a, b), [g10, g20, g02, g11]) in TABLE {
            for (bx, by, sx, sy) in [(a, b, 1.0, 1.0), (-a, b, -1.0, 1.0), (a, -b, 1.0, -1.0)] {
                let k = list
                    .range(0)
                    .find(|&k| bond(k) == (bx, by))
                    .unwrap_or_else(|| panic!("bond ({bx},{by}) missing"));
                let what = format!("dx {dx:e} bond ({bx},{by})");
                // Stored values are g V with V = dx^2: g1 V = table / dx, g2 V = table / dx^2.
                let g = ops.gradient[k] * dx;
                let h = triple(ops.hessian[k].map(|v| v * dx * dx));
                close(g.x, sx * g10, &format!("{what} g1^10"));
                close(h[0], g20, &format!("{what} g2^20"));
                close(h[1], g02, &format!("{what} g2^02"));
                close(h[2], sx * sy * g11, &format!("{what} g2^11"));
                close(ops.laplacian[k] * dx * dx, g20 + g02, &format!("{what} lap"));
                let (bxf, byf) = (bx as f64, by as f64);
                let w = (-4.0 * (bxf * bxf + byf * byf) / 9.0).exp();
                close(g.x, w * bxf / m2, &format!("{what} w xi1 / m2"));
            }
        }
    }
}

/// A quadratic c0 + cx x + cy y + cxx x^2 + cxy x y + cyy y^2 in lattice units u = x / dx.
#[derive(Clone, Copy)]
struct Quadratic([f64; 6]);

impl Quadratic {
    fn value(&self, u: Vec2) -> f64 {
        let c = self.0;
        c[0] + c[1] * u.x + c[2] * u.y + c[3] * u.x * u.x + c[4] * u.x * u.y + c[5] * u.y * u.y
    }
    fn gradient(&self, u: Vec2) -> Vec2 {
        let c = self.0;
        Vec2::new(
            c[1] + 2.0 * c[3] * u.x + c[4] * u.y,
            c[2] + c[4] * u.x + 2.0 * c[5] * u.y,
        )
    }
    fn hessian(&self) -> [f64; 3] {
        let c = self.0;
        [2.0 * c[3], 2.0 * c[5], c[4]]
    }
    fn degree(&self) -> usize {
        if self.0[3..].iter().any(|&c| c != 0.0) {
            2
        } else {
            usize::from(self.0[1..3].iter().any(|&c| c != 0.0))
        }
    }
}

/// The monomials of degree <= 2 and the spec's f = 3 + 2x - y + 0.5x^2 + 1.5xy - 0.7y^2.
fn quadratics() -> Vec<Quadratic> {
    let mut all: Vec<Quadratic> = (0..6)
        .map(|k| {
            let mut c = [0.0; 6];
            c[k] = 1.0;
            Quadratic(c)
        })
        .collect();
    all.push(Quadratic([3.0, 2.0, -1.0, 0.5, 1.5, -0.7]));
    all.push(Quadratic([0.5, -1.5, 2.5, 0.0, 0.0, 0.0]));
    all
}

/// Every quadratic reproduced by every operator of sufficient order at every query row
/// (derivatives compared in lattice units, relative tolerance 1e-10).
fn assert_exact(points: &[Vec2], volumes: &[f64], dx: f64, queries: Range<usize>) {
    let tol = |want: f64| 1e-10 * (1.0 + want.abs());
    for request in [ALL, SECOND] {
        let (list, ops) = build(points, volumes, dx, queries.clone(), &request);
        assert!(ops.degenerate.is_empty(), "unexpected degenerate rows");
        let second = request.gradient == Some(GradientOrder::Second);
        for q in quadratics() {
            let f: Vec<f64> = points.iter().map(|p| q.value(p / dx)).collect();
            for r in 0..list.rows() {
                let u = points[queries.start + r] / dx;
                if q.degree() <= 1 || second {
                    let g = ops.gradient_at(&list, queries.start, &f, r) * dx;
                    let want = q.gradient(u);
                    assert!((g - want).abs().max() <= tol(want.abs().max()), "grad {g} {want}");
                }
                let h = triple(ops.hessian_at(&list, queries.start, &f, r).map(|v| v * dx * dx));
                let want = q.hessian();
                for (got, want) in h.iter().zip(want) {
                    assert!((got - want).abs() <= tol(want), "hessian {h:?} {want}");
                }
                let lap = ops.laplacian_at(&list, queries.start, &f, r) * dx * dx;
                assert!((lap - want[0] - want[1]).abs() <= tol(want[0] + want[1]));
            }
        }
    }
}

#[test]
fn polynomials_reproduced_on_lattice_including_edges() {
    for dx in [1.0, 1e-5] {
        let points = lattice(15, dx, Vec2::new(-7.0, -7.0) * dx);
        let volumes = vec![dx * dx; points.len()];
        assert_exact(&points, &volumes, dx, 0..points.len());
        assert_exact(&points, &volumes, dx, 40..130);
    }
}

#[test]
fn polynomials_reproduced_on_perturbed_lattice() {
    for (seed, dx) in [(11u64, 1.0), (12, 1e-5), (13, 1.0), (14, 1e-5)] {
        let mut rng = StdRng::seed_from_u64(seed);
        let jitter = |rng: &mut StdRng| Vec2::new(rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3));
        let points: Vec<Vec2> = lattice(15, dx, Vec2::new(-7.0, -7.0) * dx)
            .into_iter()
            .map(|p| p + jitter(&mut rng) * dx)
            .collect();
        let volumes: Vec<f64> = (0..points.len())
            .map(|_| dx * dx * rng.random_range(0.8..1.2))
            .collect();
        assert_exact(&points, &volumes, dx, 0..points.len());
    }
}

#[test]
fn first_and_second_order_gradients_coincide_on_symmetric_lattice() {
    let (n, dx) = (15, 0.01);
    let points = lattice(n, dx, Vec2::zeros());
    let volumes = vec![dx * dx; points.len()];
    let (list, first) = build(&points, &volumes, dx, 0..points.len(), &ALL);
    let (_, second) = build(&points, &volumes, dx, 0..points.len(), &SECOND);
    let scale = first.gradient.iter().map(|g| g.abs().max()).fold(0.0, f64::max);
    let interior = |r: usize| (3..n - 3).contains(&(r % n)) && (3..n - 3).contains(&(r / n));
    for r in (0..list.rows()).filter(|&r| interior(r)) {
        for k in list.range(r) {
            let diff = (first.gradient[k] - second.gradient[k]).abs().max();
            assert!(diff <= 1e-12 * scale, "row {r} bond {k}: {diff:e}");
        }
    }
}

#[test]
fn convergence_order_for_smooth_function() {
    let f = |p: &Vec2| (2.0 * p.x).sin() * (3.0 * p.y).cos();
    let grad = |p: &Vec2| {
        Vec2::new(
            2.0 * (2.0 * p.x).cos() * (3.0 * p.y).cos(),
            -3.0 * (2.0 * p.x).sin() * (3.0 * p.y).sin(),
        )
    };
    let mut errors = Vec::new();
    for n in [16usize, 32, 64] {
        let dx = 1.0 / n as f64;
        let points = lattice(n, dx, Vec2::repeat(0.5 * dx));
        let volumes = vec![dx * dx; points.len()];
        let values: Vec<f64> = points.iter().map(f).collect();
        let (list, first) = build(&points, &volumes, dx, 0..points.len(), &ALL);
        let (_, second) = build(&points, &volumes, dx, 0..points.len(), &SECOND);
        let mut e = [0.0f64; 4];
        for (r, p) in points.iter().enumerate() {
            if p.x < 0.25 || p.x > 0.75 || p.y < 0.25 || p.y > 0.75 {
                continue;
            }
            let want = grad(p);
            let hess = triple(first.hessian_at(&list, 0, &values, r));
            let want_h = [
                -4.0 * f(p),
                -9.0 * f(p),
                -6.0 * (2.0 * p.x).cos() * (3.0 * p.y).sin(),
            ];
            e[0] = e[0].max((first.gradient_at(&list, 0, &values, r) - want).norm());
            e[1] = e[1].max((second.gradient_at(&list, 0, &values, r) - want).norm());
            e[2] = e[2].max((first.laplacian_at(&list, 0, &values, r) + 13.0 * f(p)).abs());
            let eh = hess.iter().zip(want_h).map(|(a, b)| (a - b).abs());
            e[3] = e[3].max(eh.fold(0.0, f64::max));
        }
        errors.push(e);
    }
    let names = ["gradient N=1", "gradient N=2", "laplacian", "hessian"];
    for (k, name) in names.iter().enumerate() {
        let orders: Vec<f64> = errors.windows(2).map(|w| (w[0][k] / w[1][k]).log2()).collect();
        println!(
            "{name}: max errors {:.3e} {:.3e} {:.3e}, orders {:.3} {:.3}",
            errors[0][k], errors[1][k], errors[2][k], orders[0], orders[1]
        );
        assert!(orders.iter().all(|&o| o >= 1.8), "{name}: orders {orders:?}");
    }
}

#[test]
fn degenerate_families_are_reported_not_hidden() {
    // Points on a line: the moment matrices are singular.
    let line: Vec<Vec2> = (0..10).map(|k| Vec2::new(k as f64, 2.0)).collect();
    let volumes = vec![1.0; line.len()];
    let (list, ops) = build(&line, &volumes, 1.0, 0..line.len(), &ALL);
    assert_eq!(ops.degenerate, (0..10).collect::<Vec<u32>>());
    assert!(ops.gradient.iter().all(|g| g.iter().all(|v| v.is_finite())));
    assert!(ops.hessian.iter().flatten().all(|v| v.is_finite()));
    // The pseudo-inverse still differentiates along the line.
    let f: Vec<f64> = line.iter().map(|p| 1.0 + 2.0 * p.x).collect();
    for r in 0..list.rows() {
        let g = ops.gradient_at(&list, 0, &f, r);
        assert!((g - Vec2::new(2.0, 0.0)).norm() < 1e-9, "row {r}: {g}");
    }

    // Point 0 has two neighbours: enough for N = 1, not for N = 2. Point 3 is isolated.
    let few = [
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(0.0, 1.0),
        Vec2::new(50.0, 50.0),
    ];
    let volumes = [1.0; 4];
    let list = families(&few, 0.5, 0..1);
    let mut ops = Operators::<2>::default();
    let gradient_only = OperatorRequest {
        gradient: Some(GradientOrder::First),
        ..OperatorRequest::default()
    };
    ops.rebuild(&few, &volumes, &list, 0, 1.5, &gradient_only, Periodicity::NONE);
    assert!(ops.degenerate.is_empty());
    assert!(ops.laplacian.is_empty() && ops.hessian.is_empty());
    let f: Vec<f64> = few.iter().map(|p| 3.0 * p.x - p.y).collect();
    assert!((ops.gradient_at(&list, 0, &f, 0) - Vec2::new(3.0, -1.0)).norm() < 1e-12);
    ops.rebuild(&few, &volumes, &list, 0, 1.5, &ALL, Periodicity::NONE);
    assert_eq!(ops.degenerate, vec![0]);
    assert!(ops.laplacian.iter().all(|v| v.is_finite()));
    let list = families(&few, 0.5, 3..4);
    ops.rebuild(&few, &volumes, &list, 3, 1.5, &ALL, Periodicity::NONE);
    assert_eq!((list.bonds(), ops.degenerate.clone()), (0, vec![0]));
}

#[test]
fn rebuild_reuse_gives_identical_results() {
    let mut rng = StdRng::seed_from_u64(5);
    let dx = 0.02;
    let points: Vec<Vec2> = lattice(30, dx, Vec2::zeros())
        .into_iter()
        .map(|p| p + Vec2::new(rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2)) * dx)
        .collect();
    let volumes = vec![dx * dx; points.len()];
    let (list, fresh) = build(&points, &volumes, dx, 0..points.len(), &ALL);
    let mut ops = fresh.clone();
    let lap_only = OperatorRequest {
        laplacian: true,
        ..OperatorRequest::default()
    };
    ops.rebuild(
        &points,
        &volumes,
        &list,
        0,
        3.0 * dx,
        &lap_only,
        Periodicity::NONE,
    );
    assert!(ops.gradient.is_empty() && ops.hessian.is_empty());
    assert_eq!(ops.laplacian, fresh.laplacian);
    for _ in 0..2 {
        ops.rebuild(&points, &volumes, &list, 0, 3.0 * dx, &ALL, Periodicity::NONE);
        assert_eq!(ops.gradient, fresh.gradient);
        assert_eq!(ops.laplacian, fresh.laplacian);
        assert_eq!(ops.hessian, fresh.hessian);
        assert_eq!(ops.degenerate, fresh.degenerate);
    }
}

/// The 3D families (horizon 3 dx, inclusive) and operators of `request` on `points`.
fn build_3d(
    points: &[Vec3],
    dx: f64,
    periodicity: Periodicity<3>,
    request: &OperatorRequest,
) -> (NeighbourList, Operators<3>) {
    let radius = 3.0 * dx * (1.0 + 1e-9);
    let list = CellList::build(points, radius, periodicity).search(points, 0..points.len(), radius, |_| true);
    let mut ops = Operators::<3>::default();
    let volumes = vec![dx * dx * dx; points.len()];
    ops.rebuild(points, &volumes, &list, 0, 3.0 * dx, request, periodicity);
    (list, ops)
}

/// A cubic lattice of n^3 points of spacing dx, x fastest, each moved by up to `jitter` dx
/// along every axis.
fn cubic_lattice(n: usize, dx: f64, jitter: f64, rng: &mut StdRng) -> Vec<Vec3> {
    (0..n * n * n)
        .map(|k| {
            let node = Vec3::new((k % n) as f64, (k / n % n) as f64, (k / (n * n)) as f64);
            (node + Vec3::from_fn(|_, _| rng.random_range(-jitter..=jitter))) * dx
        })
        .collect()
}

/// f = c + b . u + u^T Q u / 2 in lattice units u = x / dx: its gradient b + Q u, Hessian Q.
struct Quadratic3 {
    c: f64,
    b: Vec3,
    q: Matrix3<f64>,
}

impl Quadratic3 {
    fn value(&self, u: &Vec3) -> f64 {
        self.c + self.b.dot(u) + 0.5 * u.dot(&(self.q * u))
    }
}

/// Every quadratic in 3D, on a lattice moved by up to 0.2 dx, edges and corners included: the
/// second-order gradient, the Laplacian and the Hessian within 1e-10 of the exact ones (lattice
/// units, relative), the first-order gradient so for the linear ones.
#[test]
fn polynomials_reproduced_in_3d_on_a_perturbed_lattice() {
    let mut rng = StdRng::seed_from_u64(9);
    let dx = 2e-3;
    let points = cubic_lattice(8, dx, 0.2, &mut rng);
    let (list, first) = build_3d(&points, dx, Periodicity::NONE, &ALL);
    let (_, second) = build_3d(&points, dx, Periodicity::NONE, &SECOND);
    assert!(first.degenerate.is_empty() && second.degenerate.is_empty());
    let tol = |want: f64| 1e-10 * (1.0 + want.abs());
    for trial in 0..6 {
        let linear = trial < 2;
        let q = Matrix3::from_fn(|_, _| if linear { 0.0 } else { rng.random_range(-2.0..2.0) });
        let f = Quadratic3 {
            c: rng.random_range(-1.0..1.0),
            b: Vec3::from_fn(|_, _| rng.random_range(-3.0..3.0)),
            q: q + q.transpose(),
        };
        let values: Vec<f64> = points.iter().map(|p| f.value(&(p / dx))).collect();
        for (r, point) in points.iter().enumerate() {
            let u = point / dx;
            let want = f.b + f.q * u;
            let g = second.gradient_at(&list, 0, &values, r) * dx;
            assert!(
                (g - want).abs().max() <= tol(want.abs().max()),
                "row {r}: {g} against {want}"
            );
            if linear {
                let g = first.gradient_at(&list, 0, &values, r) * dx;
                assert!(
                    (g - want).abs().max() <= tol(want.abs().max()),
                    "first order, row {r}"
                );
            }
            let h = first.hessian_at(&list, 0, &values, r) * (dx * dx);
            assert!(
                (h - f.q).abs().max() <= tol(f.q.abs().max()),
                "row {r}: {h} against {}",
                f.q
            );
            let lap = first.laplacian_at(&list, 0, &values, r) * dx * dx;
            assert!((lap - f.q.trace()).abs() <= tol(f.q.trace()), "row {r}: {lap}");
        }
    }
}

/// A smooth field in the unit cube at 20 and 40 points per side, measured where the families
/// are whole (0.25 <= x, y, z <= 0.75): both gradients and the Laplacian converge at order >= 1.9,
/// and on the symmetric lattice the first-order gradient is the second-order one.
#[test]
fn the_3d_operators_converge_at_second_order() {
    let f = |p: &Vec3| (2.0 * p.x).sin() * (3.0 * p.y).cos() * (1.5 * p.z).sin();
    let grad = |p: &Vec3| {
        let (sx, cx) = (2.0 * p.x).sin_cos();
        let (sy, cy) = (3.0 * p.y).sin_cos();
        let (sz, cz) = (1.5 * p.z).sin_cos();
        Vec3::new(2.0 * cx * cy * sz, -3.0 * sx * sy * sz, 1.5 * sx * cy * cz)
    };
    let without_hessian = |request: OperatorRequest| OperatorRequest {
        hessian: false,
        ..request
    };
    let mut errors = Vec::new();
    for n in [20, 40] {
        let dx = 1.0 / n as f64;
        let mut rng = StdRng::seed_from_u64(0);
        let points: Vec<Vec3> = cubic_lattice(n, dx, 0.0, &mut rng)
            .into_iter()
            .map(|p| p + Vec3::repeat(0.5 * dx))
            .collect();
        let (list, first) = build_3d(&points, dx, Periodicity::NONE, &without_hessian(ALL));
        let (_, second) = build_3d(&points, dx, Periodicity::NONE, &without_hessian(SECOND));
        let values: Vec<f64> = points.iter().map(f).collect();
        let mut e = [0.0f64; 3];
        for (r, p) in points.iter().enumerate() {
            if p.iter().any(|&c| !(0.25..=0.75).contains(&c)) {
                continue;
            }
            assert_eq!(list.of(r).len(), 122, "a whole family");
            let g1 = first.gradient_at(&list, 0, &values, r);
            let g2 = second.gradient_at(&list, 0, &values, r);
            assert!((g1 - g2).norm() <= 1e-9, "row {r}: {g1} against {g2}");
            e[0] = e[0].max((g1 - grad(p)).norm());
            e[1] = e[1].max((g2 - grad(p)).norm());
            e[2] = e[2].max((first.laplacian_at(&list, 0, &values, r) + 15.25 * f(p)).abs());
        }
        errors.push(e);
    }
    for (what, m) in ["first-order gradient", "second-order gradient", "Laplacian"]
        .iter()
        .zip(0..3)
    {
        let order = (errors[0][m] / errors[1][m]).log2();
        println!(
            "{what}: max errors {:.3e} {:.3e}, order {order:.3}",
            errors[0][m], errors[1][m]
        );
        assert!(order >= 1.9, "{what}: order {order:.3}");
    }
}

/// On a cubic lattice (dx = 1, delta = 3, V = 1) the moment systems decouple, which gives the 3D
/// PD functions in closed form from the lattice moments m2 = sum w x^2, m4 = sum w x^4 and
/// m22 = sum w x^2 y^2 (sums over the family):
///   g1 = w xi / m2,   g2 of d2/dx dy = w x y / m22,
///   g2 of d2/dx^2 = 2 w (x^2 - c |xi|^2) / (m4 - m22),   c = m22 / (m4 + 2 m22),
/// the inverse of the squares' block (m4 - m22) I + m22 1 1^T. Every bond of the centre point's
/// family is checked against them (relative 1e-9).
#[test]
fn the_3d_functions_on_a_cubic_lattice_have_their_closed_forms() {
    let n = 9;
    let mut rng = StdRng::seed_from_u64(0);
    let points = cubic_lattice(n, 1.0, 0.0, &mut rng);
    let centre = (n / 2) * (n * n + n + 1);
    let (list, ops) = build_3d(&points, 1.0, Periodicity::NONE, &ALL);
    let family = list.of(centre);
    assert_eq!(family.len(), 122);
    let bond = |j: u32| points[j as usize] - points[centre];
    let w = |xi: &Vec3| (-4.0 * xi.norm_squared() / 9.0).exp();
    let moment = |f: &dyn Fn(&Vec3) -> f64| family.iter().map(|&j| w(&bond(j)) * f(&bond(j))).sum::<f64>();
    let m2 = moment(&|xi| xi.x * xi.x);
    let m4 = moment(&|xi| xi.x.powi(4));
    let m22 = moment(&|xi| xi.x * xi.x * xi.y * xi.y);
    let c = m22 / (m4 + 2.0 * m22);
    let close = |got: f64, want: f64, what: &str| {
        assert!(
            (got - want).abs() <= 1e-9 * (want.abs() + 1e-6),
            "{what}: got {got:e}, want {want:e}"
        );
    };
    for (k, &j) in list.range(centre).zip(family) {
        let xi = bond(j);
        let wk = w(&xi);
        let what = format!("bond {xi:?}");
        for a in 0..3 {
            close(ops.gradient[k][a], wk * xi[a] / m2, &format!("{what} g1[{a}]"));
            for b in 0..3 {
                let want = if a == b {
                    2.0 * wk * (xi[a] * xi[a] - c * xi.norm_squared()) / (m4 - m22)
                } else {
                    wk * xi[a] * xi[b] / m22
                };
                close(ops.hessian[k][(a, b)], want, &format!("{what} g2[{a}{b}]"));
            }
        }
        let trace = ops.hessian[k].trace();
        close(ops.laplacian[k], trace, &format!("{what} laplacian"));
    }
}
