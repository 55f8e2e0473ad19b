//! The comparison interpolator: exact for linear fields, second order for smooth ones,
//! phase-aware at a sharp jump; the norms.

use pddo::Vec2;
use pddo_compare::{norms, Interpolator, NormsError};
use rand::{Rng, SeedableRng};

/// Cell centres of an n x n lattice on the unit square.
fn lattice(n: usize) -> Vec<Vec2> {
    let dx = 1.0 / n as f64;
    (0..n * n)
        .map(|k| Vec2::new((k % n) as f64 + 0.5, (k / n) as f64 + 0.5) * dx)
        .collect()
}

/// Random points in [0, 1]^2 (boundary strips included, where the stencils are one-sided).
fn queries(count: usize, seed: u64) -> Vec<Vec2> {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    (0..count)
        .map(|_| Vec2::new(rng.random::<f64>(), rng.random::<f64>()))
        .collect()
}

#[test]
fn linear_fields_are_reproduced_exactly() {
    let mut particles = lattice(20);
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    for p in &mut particles {
        *p += Vec2::new(rng.random_range(-0.3..0.3), rng.random_range(-0.3..0.3)) / 20.0;
    }
    let f = |p: &Vec2| 2.0 - 3.0 * p.x + 0.7 * p.y;
    let values: Vec<f64> = particles.iter().map(f).collect();
    let points = queries(500, 1);
    let interpolator = Interpolator::new(&particles, None, Some(1.0 / 20.0));
    let stencil = interpolator.stencil(&points, None);
    assert_eq!(stencil.fallbacks, 0);
    for (x, v) in points.iter().zip(stencil.apply(&values)) {
        assert!((v - f(x)).abs() < 1e-11, "at {x:?}: {v} vs {}", f(x));
    }
}

#[test]
fn smooth_fields_converge_at_second_order() {
    let f = |p: &Vec2| (2.0 * p.x).sin() * (3.0 * p.y).cos();
    let points = queries(2000, 2);
    let errors: Vec<f64> = [16, 32, 64]
        .iter()
        .map(|&n| {
            let particles = lattice(n);
            let values: Vec<f64> = particles.iter().map(f).collect();
            let stencil = Interpolator::new(&particles, None, None).stencil(&points, None);
            let exact: Vec<f64> = points.iter().map(f).collect();
            norms(&stencil.apply(&values), &exact, None).unwrap().linf
        })
        .collect();
    let orders: Vec<f64> = errors.windows(2).map(|e| (e[0] / e[1]).log2()).collect();
    println!("MLS interpolation max error at n = 16, 32, 64: {errors:?}, orders {orders:?}");
    assert!(errors[2] < 1e-3, "{errors:?}");
    assert!(orders.iter().all(|&o| o > 1.8), "orders {orders:?}");
}

#[test]
fn phase_aware_at_a_sharp_jump() {
    // two phases split at x = 0.5 with different linear fields: a jump of value and gradient
    let particles = lattice(20);
    let phases: Vec<u8> = particles.iter().map(|p| u8::from(p.x > 0.5)).collect();
    let f = |p: &Vec2, phase: u8| match phase {
        0 => 1.0 + p.x + p.y,
        _ => 10.0 + 3.0 * p.x - 2.0 * p.y,
    };
    let values: Vec<f64> = particles.iter().zip(&phases).map(|(p, &k)| f(p, k)).collect();
    let points: Vec<Vec2> = queries(500, 4)
        .into_iter()
        .filter(|p| (p.x - 0.5).abs() > 1e-3)
        .collect();
    let given: Vec<u8> = points.iter().map(|p| u8::from(p.x > 0.5)).collect();
    let aware = Interpolator::new(&particles, Some(&phases), None);
    for query_phases in [Some(given.as_slice()), None] {
        let got = aware.stencil(&points, query_phases).apply(&values);
        for ((x, v), &k) in points.iter().zip(got).zip(&given) {
            assert!(
                (v - f(x, k)).abs() < 1e-10,
                "at {x:?} (phase {k}): {v} vs {}",
                f(x, k)
            );
        }
    }
    // without phases the jump is smeared over the support
    let blind = Interpolator::new(&particles, None, None)
        .stencil(&points, None)
        .apply(&values);
    let worst = points
        .iter()
        .zip(&blind)
        .zip(&given)
        .map(|((x, v), &k)| (v - f(x, k)).abs())
        .fold(0.0, f64::max);
    assert!(worst > 1.0, "phase-blind error {worst}");
}

#[test]
fn isolated_phase_falls_back_to_its_nearest_particle() {
    let particles = lattice(10);
    let mut phases = vec![0u8; particles.len()];
    phases[55] = 1;
    let values: Vec<f64> = (0..particles.len()).map(|i| i as f64).collect();
    let point = [particles[55] + Vec2::new(0.01, 0.0)];
    let stencil = Interpolator::new(&particles, Some(&phases), None).stencil(&point, Some(&[1]));
    assert_eq!(stencil.fallbacks, 1);
    assert_eq!(stencil.apply(&values), vec![55.0]);
}

#[test]
fn norms_of_a_known_difference() {
    let a = [1.0, 2.0, 3.0, 4.0];
    let b = [1.0, 1.0, 3.0, 1.0];
    let n = norms(&a, &b, None).unwrap();
    assert!((n.l1 - 1.0).abs() < 1e-15 && (n.l2 - (10.0f64 / 4.0).sqrt()).abs() < 1e-15);
    assert_eq!(n.linf, 3.0);
    let w = norms(&a, &b, Some(&[0.0, 1.0, 1.0, 0.0])).unwrap();
    assert!((w.l1 - 0.5).abs() < 1e-15 && w.linf == 3.0);
    assert_eq!(norms(&a, &b[..3], None), Err(NormsError::Length { a: 4, b: 3 }));
    assert!(norms(&[f64::NAN], &[0.0], None).unwrap().linf.is_nan());
}
