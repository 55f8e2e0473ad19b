//! The equilibrium of a decaying oscillation (`crates/pddo/src/analysis/equilibrium.rs`) against series whose
//! equilibrium is known.

use pddo::analysis::equilibrium::{equilibrium, Method};
use std::f64::consts::PI;

/// Samples every 0.02 s to `end`, as the §6.3 runs write them.
fn times(end: f64) -> Vec<f64> {
    (0..=(end / 0.02).round() as usize)
        .map(|k| 0.02 * k as f64)
        .collect()
}

/// The mean over the last quarter.
fn last_quarter(time: &[f64], v: &[f64]) -> f64 {
    let from = 0.75 * time[time.len() - 1];
    let late: Vec<f64> = time
        .iter()
        .zip(v)
        .filter(|(t, _)| **t >= from)
        .map(|(_, v)| *v)
        .collect();
    late.iter().sum::<f64>() / late.len() as f64
}

/// A small deterministic perturbation in [-1, 1] (the measurement noise of a circle fit).
fn noise(k: usize) -> f64 {
    ((k as f64 * 12.9898).sin() * 43758.5453).fract() * 2.0 - 1.0
}

/// A decaying oscillation about 90° with the §6.3 drops' period (0.45 s) and a 60°-like one with
/// a longer period (0.66 s, 1.1 periods after t_end / 4), to 1 s, and the 90° one to 0.5 s (the
/// sessile cross-check's runs: 0.83 periods after t_end / 4): the fitted equilibrium is within
/// 0.01° of the true one at every phase at which the run ends, and within `tolerance` with a
/// noise of up to 0.3° on every sample (RMS 0.17°; the fit of the §6.3 90° drop at dx = 1e-3 leaves 0.13°),
/// while the last-quarter mean is off by degrees.
#[test]
fn the_fit_does_not_depend_on_the_phase_at_which_the_run_ends() {
    let cases = [
        (1.0, 90.0, 8.0, 0.45, 0.5, 0.3),
        (1.0, 60.0, 18.0, 0.66, 1.3, 0.3),
        (0.5, 90.0, 8.0, 0.45, 0.5, 0.6),
    ];
    for ((end, centre, amplitude, period, decay, _), (size, tolerance)) in cases
        .into_iter()
        .flat_map(|c| [(c, (0.0, 0.01)), (c, (0.3, c.5))])
    {
        let time = times(end);
        let (mut worst_fit, mut worst_quarter) = (0.0f64, 0.0f64);
        for phase in [0.0, 0.7, 1.4, 2.1, 2.8, 3.5, 4.2, 4.9, 5.6] {
            let v: Vec<f64> = time
                .iter()
                .enumerate()
                .map(|(k, t)| {
                    centre
                        + amplitude * (-decay * t).exp() * (2.0 * PI * t / period + phase).sin()
                        + size * noise(k)
                })
                .collect();
            let e = equilibrium(&time, &v).unwrap();
            let Method::Fit { period: fitted, .. } = e.method else {
                panic!("{centre}° phase {phase}: {e:?}");
            };
            assert!((fitted - period).abs() < 0.05 * period, "{e:?}");
            worst_fit = worst_fit.max((e.value - centre).abs());
            worst_quarter = worst_quarter.max((last_quarter(&time, &v) - centre).abs());
        }
        println!(
            "{centre}° to {end} s, noise {size}°: largest offset, fit {worst_fit:.3}°, last quarter \
             {worst_quarter:.3}°"
        );
        assert!(worst_fit < tolerance, "{centre}, noise {size}: {worst_fit}");
        assert!(worst_quarter > 1.5, "{centre}: {worst_quarter}");
    }
}

/// Series that do not oscillate: one that settles (any method gives its end value), a linear
/// drift (the value stays within the late samples' range instead of extrapolating), gaps of
/// failed measurements (skipped) and no finite sample at all (None).
#[test]
fn series_that_do_not_oscillate_keep_their_late_values() {
    let time = times(1.0);
    let settling: Vec<f64> = time.iter().map(|t| 60.0 + 30.0 * (-t / 0.1f64).exp()).collect();
    let settled = equilibrium(&time, &settling).unwrap();
    assert!((settled.value - 60.0).abs() < 0.01, "{settled:?}");
    let drift: Vec<f64> = time.iter().map(|t| 50.0 + 20.0 * t).collect();
    let drifting = equilibrium(&time, &drift).unwrap();
    assert!(drifting.value >= 55.0 && drifting.value <= 70.0, "{drifting:?}");
    let mut gaps: Vec<f64> = time
        .iter()
        .map(|t| 90.0 + 8.0 * (-0.5 * t).exp() * (2.0 * PI * t / 0.45).sin())
        .collect();
    for k in [20, 21, 33, 48] {
        gaps[k] = f64::NAN;
    }
    let with_gaps = equilibrium(&time, &gaps).unwrap();
    assert!((with_gaps.value - 90.0).abs() < 0.05, "{with_gaps:?}");
    assert_eq!(equilibrium(&time, &vec![f64::NAN; time.len()]), None);
    assert_eq!(equilibrium(&[], &[]), None);
}

/// The contact angle of a viscous drop spreading from 90° towards 45° (robustness scene 24: a
/// half disc, Oh 0.3, R/dx 8, 40 samples), still relaxing at the end: an aperiodic fit that
/// crosses the samples and returns would put the equilibrium at 57.3°, above every sample of the
/// last half. What is taken lies within the last quarter's samples (44.31–45.26°).
#[test]
fn a_relaxation_is_not_extrapolated_back_across_its_samples() {
    let time: Vec<f64> = (0..=40).map(|k| 0.178_885 * k as f64 / 40.0).collect();
    let angle = [
        90.29, 90.25, 89.52, 87.93, 86.06, 83.32, 80.3, 77.25, 74.28, 71.44, 68.8, 66.29, 64.01, 61.92,
        60.02, 58.3, 56.75, 55.35, 54.1, 52.97, 51.96, 51.07, 50.29, 48.53, 47.93, 47.4, 46.92, 46.5, 46.12,
        45.79, 45.51, 45.26, 45.05, 44.87, 44.72, 44.6, 44.54, 44.46, 44.39, 44.35, 44.31,
    ];
    let e = equilibrium(&time, &angle).unwrap();
    assert!(e.value >= 44.31 && e.value <= 45.26, "{e:?}");
}
