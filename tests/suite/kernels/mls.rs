//! Linear MLS smoothing: linear exactness (lattice and perturbed points, walls, interfaces),
//! phases kept apart, noise reduction, Shepard fallback.

use crate::common::scene;
use pddo::kernels::mls::MlsSmoother;
use pddo::kernels::neighbours::{CellList, NeighbourList};
use pddo::kernels::periodic::Periodicity;
use pddo::kernels::points::MaterialPoints;
use pddo::{Vec2, Vec3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

const DX: f64 = 5.0e-5;
const L: f64 = 1.0e-3;

/// A 1 mm box with fluids "a" (1000 kg/m³) and "b" (1.2 kg/m³) and the given regions of "b".
fn points(regions: &str) -> MaterialPoints {
    MaterialPoints::from_scene(&scene(&format!(
        r#"
name = "mls"
[domain]
size = [{L:e}, {L:e}]
spacing = {DX:e}
[[fluids]]
name = "a"
density = 1000.0
[[fluids]]
name = "b"
density = 1.2
{regions}
[run]
end_time = 0.0
"#
    )))
}

/// Moves the fluid points by up to ±0.2 dx and varies their volumes by up to ±10 %.
fn perturb(points: &mut MaterialPoints, seed: u64) {
    let mut rng = StdRng::seed_from_u64(seed);
    for i in 0..points.n_fluid {
        points.position[i] += Vec2::new(rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2)) * DX;
        points.volume[i] *= rng.random_range(0.9..1.1);
    }
}

/// The fluid families as the solver searches them.
fn families(points: &MaterialPoints) -> NeighbourList {
    let radius = points.horizon * (1.0 + 1e-9);
    let cells = CellList::build(&points.position, radius, points.periodicity);
    let mut out = NeighbourList::default();
    cells.search_into(&points.position, 0..points.n_fluid, radius, |_| true, &mut out);
    out
}

/// The values of `f` at the fluid points, NaN at the fictitious ones (they must not be read).
fn sample<T: Copy>(points: &MaterialPoints, nan: T, mut f: impl FnMut(Vec2) -> T) -> Vec<T> {
    (0..points.len())
        .map(|i| {
            if i < points.n_fluid {
                f(points.position[i])
            } else {
                nan
            }
        })
        .collect()
}

/// Largest relative error of the smoothed linear scalar and vector fields, and of a constant.
fn linear_errors(points: &MaterialPoints, smoother: &mut MlsSmoother) -> [f64; 3] {
    let neighbours = families(points);
    smoother.rebuild(points, &neighbours);
    let scalar = |x: Vec2| 3.0 + Vec2::new(2.0e3, -1.5e3).dot(&x);
    let vector = |x: Vec2| Vec2::new(-0.2 + 4.0e2 * x.x + 1.0e2 * x.y, 0.1 - 3.0e2 * x.x + 5.0e2 * x.y);
    let mut s = sample(points, f64::NAN, scalar);
    let mut v = sample(points, Vec2::repeat(f64::NAN), vector);
    let mut c = sample(points, f64::NAN, |_| 1000.0);
    smoother.smooth(&neighbours, &mut s);
    smoother.smooth(&neighbours, &mut v);
    smoother.smooth(&neighbours, &mut c);
    assert!(
        s[points.n_fluid..].iter().all(|x| x.is_nan()),
        "fictitious values written"
    );
    let mut errors = [0.0f64; 3];
    for (i, x) in points.position[..points.n_fluid].iter().enumerate() {
        errors[0] = errors[0].max((s[i] - scalar(*x)).abs() / scalar(*x).abs());
        errors[1] = errors[1].max((v[i] - vector(*x)).norm() / vector(*x).norm());
        errors[2] = errors[2].max((c[i] - 1000.0).abs() / 1000.0);
    }
    assert!(errors.iter().all(|e| e.is_finite()), "{errors:?}");
    errors
}

#[test]
fn linear_fields_are_reproduced_next_to_walls() {
    let mut smoother = MlsSmoother::default();
    let mut lattice = points("");
    let exact = linear_errors(&lattice, &mut smoother);
    assert_eq!(smoother.fallbacks(), 0);
    perturb(&mut lattice, 7);
    let perturbed = linear_errors(&lattice, &mut smoother);
    assert_eq!(smoother.fallbacks(), 0);
    eprintln!("MLS linear errors: lattice {exact:?}, perturbed {perturbed:?}");
    for e in exact.iter().chain(&perturbed) {
        assert!(*e < 1e-10, "{exact:?} {perturbed:?}");
    }
    assert!(exact[2] < 1e-13 && perturbed[2] < 1e-13, "constant not preserved");
}

#[test]
fn phases_are_not_mixed() {
    let circle = "[[regions]]\nfluid = \"b\"\ncircle = { center = [4.6e-4, 5.3e-4], radius = 2.7e-4 }";
    let mut p = points(circle);
    perturb(&mut p, 11);
    let neighbours = families(&p);
    let mut smoother = MlsSmoother::default();
    smoother.rebuild(&p, &neighbours);
    assert_eq!(smoother.fallbacks(), 0);
    let interface = (0..p.n_fluid)
        .filter(|&i| {
            neighbours
                .of(i)
                .iter()
                .any(|&j| (j as usize) < p.n_fluid && p.phase[j as usize] != p.phase[i])
        })
        .count();
    assert!(interface > 50, "only {interface} points next to the interface");
    let density = |i: usize| if p.phase[i] == 0 { 1000.0 } else { 1.2 };
    let mut rho: Vec<f64> = (0..p.len()).map(density).collect();
    smoother.smooth(&neighbours, &mut rho);
    for (i, r) in rho[..p.n_fluid].iter().enumerate() {
        assert!((r - density(i)).abs() < 1e-13 * density(i), "point {i}: {r}");
    }
    // a linear field stays exact on the interface-truncated member sets too
    let [scalar, vector, _] = linear_errors(&p, &mut smoother);
    assert!(scalar < 1e-10 && vector < 1e-10, "{scalar:e} {vector:e}");
}

#[test]
fn smoothing_reduces_noise() {
    let mut p = points("");
    let smooth = |x: Vec2| 1000.0 * (1.0 + 0.02 * (x.x / L) + 0.01 * (x.y / L).powi(2));
    for perturbed in [false, true] {
        if perturbed {
            perturb(&mut p, 3);
        }
        let neighbours = families(&p);
        let mut smoother = MlsSmoother::default();
        smoother.rebuild(&p, &neighbours);
        let mut rng = StdRng::seed_from_u64(1);
        let mut f = sample(&p, f64::NAN, |x| {
            smooth(x) * (1.0 + rng.random_range(-0.01..0.01))
        });
        let rms = |f: &[f64]| {
            let sum: f64 = p.position[..p.n_fluid]
                .iter()
                .zip(f)
                .map(|(x, v)| (v - smooth(*x)).powi(2))
                .sum();
            (sum / p.n_fluid as f64).sqrt()
        };
        let before = rms(&f);
        smoother.smooth(&neighbours, &mut f);
        let ratio = rms(&f) / before;
        eprintln!("MLS noise RMS ratio after one smoothing (perturbed: {perturbed}): {ratio:.3}");
        assert!(ratio < 0.6, "{ratio}");
    }
}

#[test]
fn sparse_rows_fall_back_to_shepard() {
    // an isolated pair of "b" points (2 members each) and a one-point-wide "b" strip of 16
    // points (collinear members: singular M)
    let regions = "[[regions]]\nfluid = \"b\"\nrectangle = { min = [4.1e-4, 2.1e-4], max = [4.9e-4, 2.4e-4] }\n\
                   [[regions]]\nfluid = \"b\"\nrectangle = { min = [1.0e-4, 7.1e-4], max = [9.0e-4, 7.4e-4] }";
    let p = points(regions);
    assert_eq!(p.phase_counts(2)[1], 2 + 16);
    let neighbours = families(&p);
    let mut smoother = MlsSmoother::default();
    smoother.rebuild(&p, &neighbours);
    assert_eq!(smoother.fallbacks(), 2 + 16);
    let scalar = |x: Vec2| 3.0 + Vec2::new(2.0e3, -1.5e3).dot(&x);
    let mut f = sample(&p, f64::NAN, scalar);
    let old = f.clone();
    smoother.smooth(&neighbours, &mut f);
    for i in (0..p.n_fluid).filter(|&i| p.phase[i] == 1) {
        // Shepard: a convex combination of the same-phase values
        let same = neighbours
            .of(i)
            .iter()
            .map(|&j| j as usize)
            .filter(|&j| j < p.n_fluid && p.phase[j] == 1);
        let (lo, hi) = same.chain([i]).fold((f64::MAX, f64::MIN), |(lo, hi), j| {
            (lo.min(old[j]), hi.max(old[j]))
        });
        assert!(
            f[i].is_finite() && f[i] >= lo - 1e-12 && f[i] <= hi + 1e-12,
            "point {i}: {}",
            f[i]
        );
    }
    let mut c = sample(&p, f64::NAN, |_| 1.2);
    smoother.smooth(&neighbours, &mut c);
    assert!(c[..p.n_fluid].iter().all(|v| (v - 1.2).abs() < 1e-14));
}

/// A 3D box of n^3 fluid points of one phase (no fictitious points), moved by up to ±0.2 dx,
/// volumes varied by up to ±10 %, and a sphere of the second phase in its middle.
fn points_3d(n: usize, seed: u64) -> MaterialPoints<3> {
    let mut rng = StdRng::seed_from_u64(seed);
    let position: Vec<Vec3> = (0..n * n * n)
        .map(|k| {
            let node = Vec3::new((k % n) as f64, (k / n % n) as f64, (k / (n * n)) as f64);
            (node + Vec3::repeat(0.5) + Vec3::from_fn(|_, _| rng.random_range(-0.2..0.2))) * DX
        })
        .collect();
    let centre = Vec3::repeat(0.5 * n as f64 * DX);
    let phase: Vec<u8> = position
        .iter()
        .map(|x| u8::from((x - centre).norm() < 0.25 * n as f64 * DX))
        .collect();
    let count = position.len();
    MaterialPoints {
        volume: (0..count)
            .map(|_| DX * DX * DX * rng.random_range(0.9..1.1))
            .collect(),
        position,
        kind: vec![0; count],
        phase,
        mass: vec![0.0; count],
        n_fluid: count,
        walls: Vec::new(),
        size: [n as f64 * DX; 3],
        spacing: DX,
        horizon: 3.0 * DX,
        periodicity: Periodicity::NONE,
    }
}

/// In 3D (basis [1, x, y, z], 4x4 moments) the smoothing reproduces every linear field exactly
/// at every point of either phase, next to the interface and at the box's faces included,
/// within 1e-9 of the field's range; no row falls back, and unit white noise keeps under a fifth
/// of its variance.
#[test]
fn linear_fields_are_reproduced_in_3d() {
    let points = points_3d(12, 4);
    let radius = points.horizon * (1.0 + 1e-9);
    let neighbours = CellList::build(&points.position, radius, points.periodicity).search(
        &points.position,
        0..points.n_fluid,
        radius,
        |_| true,
    );
    let mut smoother = MlsSmoother::default();
    smoother.rebuild(&points, &neighbours);
    assert_eq!(smoother.fallbacks(), 0);
    let gradient = Vec3::new(0.7, -1.3, 2.1) / DX;
    let exact: Vec<f64> = points.position.iter().map(|x| 4.0 + gradient.dot(x)).collect();
    let mut smoothed = exact.clone();
    smoother.smooth(&neighbours, &mut smoothed);
    let range = exact.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    for (i, (s, e)) in smoothed.iter().zip(&exact).enumerate() {
        assert!((s - e).abs() <= 1e-9 * range, "point {i}: {s} against {e}");
    }
    assert!(points.phase.contains(&1), "the sphere is painted");
    // and it does average: white noise of unit variance loses most of it
    let mut rng = StdRng::seed_from_u64(5);
    let noise: Vec<f64> = (0..points.len())
        .map(|_| rng.random_range(-3f64.sqrt()..3f64.sqrt()))
        .collect();
    let mut smoothed = noise.clone();
    smoother.smooth(&neighbours, &mut smoothed);
    let variance = smoothed.iter().map(|v| v * v).sum::<f64>() / smoothed.len() as f64;
    assert!(variance < 0.2, "variance {variance} of smoothed unit noise");
}
