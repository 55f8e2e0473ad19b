//! The equilibrium of a series that oscillates about it while it decays: a drop's contact
//! angle, cap height or pressure jump, as `pddo study` and the cross-checks take it.
//!
//! Damped-sinusoid fit (the linear response of an underdamped drop) over the samples with
//! t >= t_end / 4:
//!
//!   y(t) = m + exp(-lambda (t - t_0)) (a cos(omega (t - t_0)) + b sin(omega (t - t_0))),
//!
//! omega = 2 pi / T, t_0 the first sample; linear in (m, a, b) for fixed (T, lambda): least
//! squares (nalgebra) over a grid of T in [4 sample intervals, 3 L] (L the window's length) and
//! lambda in [0, 4 / L], then over a finer grid around the best node. The aperiodic mode (an
//! overdamped drop), m + exp(-lambda (t - t_0)) (a + b (t - t_0)) with lambda up to one per
//! sample interval, is taken instead where it fits better. The equilibrium is m: it does not
//! depend on the phase at which the run ends, nor need the window hold whole periods.
//!
//! The fit is kept when m lies within the range of the fitted samples and the RMS residual is at
//! most a tenth of the amplitude at the window's start. Otherwise (a monotone drift, or a series
//! the model does not describe) the value is the mean over whole periods: m' is the mean of the
//! samples with t >= t_end / 2 and the window runs from the first to the last crossing of m' in
//! the direction of the last one; with no such pair of crossings, the mean over the last quarter
//! (t >= 3 t_end / 4). Non-finite samples (a failed measurement) are skipped. Measured residuals
//! and the cases behind the rule: `docs/method/equilibrium.md`.

use nalgebra::{Matrix3, Vector3};

/// How the equilibrium was taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// The damped-sinusoid fit: its period T (s), decay rate lambda (1/s), amplitude at the
    /// start of the window sqrt(a^2 + b^2), and RMS residual.
    Fit {
        period: f64,
        decay: f64,
        amplitude: f64,
        rms: f64,
    },
    /// The mean over whole periods, [from, to) in time.
    WholePeriods { from: f64, to: f64 },
    /// The mean over t >= 3 t_end / 4.
    LastQuarter,
}

/// The equilibrium value of a series and how it was taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equilibrium {
    pub value: f64,
    pub method: Method,
    /// The start of the samples considered, t_end / 4.
    pub from: f64,
}

/// Nodes of the coarse grid in T and in lambda, and of the refinement around the best node.
const PERIODS: usize = 120;
const DECAYS: usize = 41;
const REFINE: usize = 21;
/// lambda_max L: the largest decay over the window, e^-4.
const MAX_DECAY_WINDOWS: f64 = 4.0;
/// The largest RMS residual of a fit that is kept, relative to its amplitude.
const MAX_RELATIVE_RESIDUAL: f64 = 0.1;
/// The longest period in window lengths.
const MAX_PERIOD_WINDOWS: f64 = 3.0;
/// The shortest period in sample intervals.
const MIN_PERIOD_SAMPLES: f64 = 4.0;
/// The fastest aperiodic decay, lambda times the sample interval.
const APERIODIC_DECAY_SAMPLES: f64 = 1.0;

/// (m, amplitude, sum of squared residuals) of the fit with period `period` (infinite: the
/// aperiodic mode m + exp(-lambda (t - t_0)) (a + b (t - t_0))) and decay `decay`.
fn fit_at(samples: &[(f64, f64)], period: f64, decay: f64) -> Option<(f64, f64, f64)> {
    let t0 = samples[0].0;
    let omega = 2.0 * std::f64::consts::PI / period;
    let basis = |t: f64| {
        let e = (-decay * (t - t0)).exp();
        if period.is_finite() {
            Vector3::new(1.0, e * (omega * (t - t0)).cos(), e * (omega * (t - t0)).sin())
        } else {
            Vector3::new(1.0, e, e * (t - t0))
        }
    };
    let (mut normal, mut rhs) = (Matrix3::zeros(), Vector3::zeros());
    for &(t, y) in samples {
        let b = basis(t);
        normal += b * b.transpose();
        rhs += b * y;
    }
    let c = normal.cholesky()?.solve(&rhs);
    if !c.iter().all(|c| c.is_finite()) {
        return None;
    }
    let residual: f64 = samples.iter().map(|&(t, y)| (basis(t).dot(&c) - y).powi(2)).sum();
    Some((c[0], c[1].hypot(c[2]), residual))
}

/// The best of the fits with the given periods and decays: (sum of squared residuals, period,
/// decay, m, amplitude).
fn best_of(
    samples: &[(f64, f64)],
    periods: impl Iterator<Item = f64>,
    decays: impl Iterator<Item = f64> + Clone,
) -> Option<(f64, f64, f64, f64, f64)> {
    let mut best: Option<(f64, f64, f64, f64, f64)> = None;
    for period in periods {
        for decay in decays.clone() {
            if let Some((m, amplitude, residual)) = fit_at(samples, period, decay) {
                if best.is_none_or(|b| residual < b.0) {
                    best = Some((residual, period, decay, m, amplitude));
                }
            }
        }
    }
    best
}

/// `n` nodes from `lo` to `hi`, evenly spaced (`geometric`: in the logarithm).
fn nodes(lo: f64, hi: f64, n: usize, geometric: bool) -> impl Iterator<Item = f64> + Clone {
    (0..n).map(move |k| {
        let s = k as f64 / (n - 1) as f64;
        if geometric {
            lo * (hi / lo).powf(s)
        } else {
            lo + (hi - lo) * s
        }
    })
}

/// The damped-sinusoid fit of `samples` (time, value), or the aperiodic one where it fits
/// better; None for fewer than 8 samples or samples at one time.
fn damped_fit(samples: &[(f64, f64)]) -> Option<(f64, Method)> {
    if samples.len() < 8 {
        return None;
    }
    let length = samples[samples.len() - 1].0 - samples[0].0;
    let interval = length / (samples.len() - 1) as f64;
    // with 8 samples or more lo <= 4 L / 7 < hi unless the samples share one time
    if length <= 0.0 || length.is_nan() {
        return None;
    }
    let (lo, hi) = (MIN_PERIOD_SAMPLES * interval, MAX_PERIOD_WINDOWS * length);
    let d_hi = MAX_DECAY_WINDOWS / length;
    let (_, period, decay, ..) = best_of(
        samples,
        nodes(lo, hi, PERIODS, true),
        nodes(0.0, d_hi, DECAYS, false),
    )?;
    let ratio = (hi / lo).powf(1.0 / (PERIODS - 1) as f64);
    let step = d_hi / (DECAYS - 1) as f64;
    let periodic = best_of(
        samples,
        nodes((period / ratio).max(lo), (period * ratio).min(hi), REFINE, true),
        nodes((decay - step).max(0.0), (decay + step).min(d_hi), REFINE, false),
    )?;
    let aperiodic = best_of(
        samples,
        std::iter::once(f64::INFINITY),
        nodes(
            interval / length,
            APERIODIC_DECAY_SAMPLES / interval,
            PERIODS,
            true,
        ),
    );
    let (residual, period, decay, m, amplitude) = match aperiodic {
        Some(a) if a.0 < periodic.0 => a,
        _ => periodic,
    };
    let rms = (residual / samples.len() as f64).sqrt();
    Some((
        m,
        Method::Fit {
            period,
            decay,
            amplitude,
            rms,
        },
    ))
}

/// The equilibrium of `values` sampled at `time` (see the module notes); None when no sample
/// late in the run is finite.
pub fn equilibrium(time: &[f64], values: &[f64]) -> Option<Equilibrium> {
    let end = time.last().copied()?;
    let from = 0.25 * end;
    let late: Vec<(f64, f64)> = time
        .iter()
        .zip(values)
        .filter(|(t, v)| **t >= from && v.is_finite())
        .map(|(t, v)| (*t, *v))
        .collect();
    let (low, high) = late.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), s| {
        (a.min(s.1), b.max(s.1))
    });
    let margin = 1e-9 * (high - low).abs().max(high.abs());
    if let Some((value, method @ Method::Fit { amplitude, rms, .. })) = damped_fit(&late) {
        if value >= low - margin && value <= high + margin && rms <= MAX_RELATIVE_RESIDUAL * amplitude {
            return Some(Equilibrium { value, method, from });
        }
    }
    let mean_of = |window: &[(f64, f64)]| window.iter().map(|s| s.1).sum::<f64>() / window.len() as f64;
    let since =
        |share: f64| -> Vec<(f64, f64)> { late.iter().copied().filter(|s| s.0 >= share * end).collect() };
    let half = since(0.5);
    if half.is_empty() {
        return None;
    }
    let m = mean_of(&half);
    // (index, upward) of every crossing of m
    let crossings: Vec<(usize, bool)> = (1..late.len())
        .filter(|&k| (late[k - 1].1 > m) != (late[k].1 > m))
        .map(|k| (k, late[k].1 > m))
        .collect();
    if let Some(&(last, up)) = crossings.last() {
        if let Some(&(first, _)) = crossings.iter().find(|c| c.1 == up && c.0 < last) {
            return Some(Equilibrium {
                value: mean_of(&late[first..last]),
                method: Method::WholePeriods {
                    from: late[first].0,
                    to: late[last].0,
                },
                from,
            });
        }
    }
    let quarter = since(0.75);
    (!quarter.is_empty()).then(|| Equilibrium {
        value: mean_of(&quarter),
        method: Method::LastQuarter,
        from,
    })
}
