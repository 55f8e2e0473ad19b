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
//! sample interval, is taken instead where it fits better. A fit counts only where its model
//! ends near m (3 RMS residuals, or 5 % of its largest deviation) or, after crossing m, turns
//! back by as much inside the window (else m extrapolates a relaxation back across the
//! samples). The equilibrium is m: it does not depend on the phase at which the run ends, nor
//! need the window hold whole periods.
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
/// The return a fit's model must make after it crosses m: the larger of this many RMS residuals
/// and `RETURN_FRACTION` of its largest deviation in the window; and the nodes over the window on
/// which it is checked.
const RETURN_RESIDUALS: f64 = 3.0;
const RETURN_FRACTION: f64 = 0.05;
const RETURN_NODES: usize = 400;

/// The model's basis (1, its two decaying modes) at tau = t - t_0 for `period` (infinite: the
/// aperiodic mode) and `decay`.
fn basis(period: f64, decay: f64, tau: f64) -> Vector3<f64> {
    let e = (-decay * tau).exp();
    if period.is_finite() {
        let omega = 2.0 * std::f64::consts::PI / period;
        Vector3::new(1.0, e * (omega * tau).cos(), e * (omega * tau).sin())
    } else {
        Vector3::new(1.0, e, e * tau)
    }
}

/// A fit: its coefficients (m, a, b), amplitude at t_0 and sum of squared residuals.
#[derive(Clone, Copy)]
struct Fit {
    coefficients: Vector3<f64>,
    amplitude: f64,
    residual: f64,
}

/// The fit with period `period` (infinite: the aperiodic mode m + exp(-lambda (t - t_0))
/// (a + b (t - t_0))) and decay `decay`.
fn fit_at(samples: &[(f64, f64)], period: f64, decay: f64) -> Option<Fit> {
    let t0 = samples[0].0;
    let basis = |t: f64| basis(period, decay, t - t0);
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
    // the deviation at t_0 is a; the sinusoid's envelope there is |(a, b)|
    let amplitude = if period.is_finite() {
        c[1].hypot(c[2])
    } else {
        c[1].abs()
    };
    Some(Fit {
        coefficients: c,
        amplitude,
        residual,
    })
}

/// Whether the samples support the model's m: the model ends within a tolerance of m (the larger
/// of `RETURN_RESIDUALS` RMS residuals and `RETURN_FRACTION` of its largest deviation in the
/// window), or after its first crossing of m inside the window its deviation passes a largest
/// value and falls by the tolerance before the window ends (checked on `RETURN_NODES` nodes).
/// Otherwise m is an extrapolation of a relaxation the samples have not finished, back across
/// them.
fn shows_return(samples: &[(f64, f64)], period: f64, decay: f64, fit: &Fit) -> bool {
    let length = samples[samples.len() - 1].0 - samples[0].0;
    let rms = (fit.residual / samples.len() as f64).sqrt();
    let deviation: Vec<f64> = (0..RETURN_NODES)
        .map(|k| {
            let tau = length * k as f64 / (RETURN_NODES - 1) as f64;
            basis(period, decay, tau).dot(&fit.coefficients) - fit.coefficients[0]
        })
        .collect();
    let peak = deviation.iter().fold(0.0f64, |p, d| p.max(d.abs()));
    let tolerance = (RETURN_RESIDUALS * rms).max(RETURN_FRACTION * peak);
    if deviation[RETURN_NODES - 1].abs() <= tolerance {
        return true;
    }
    let Some(crossing) = deviation.windows(2).position(|d| (d[0] > 0.0) != (d[1] > 0.0)) else {
        return false;
    };
    let mut largest = 0.0f64;
    deviation[crossing + 1..].iter().any(|d| {
        largest = largest.max(d.abs());
        largest - d.abs() >= tolerance
    })
}

/// The best of the fits with the given periods and decays: (period, decay, fit).
fn best_of(
    samples: &[(f64, f64)],
    periods: impl Iterator<Item = f64>,
    decays: impl Iterator<Item = f64> + Clone,
) -> Option<(f64, f64, Fit)> {
    let mut best: Option<(f64, f64, Fit)> = None;
    for period in periods {
        for decay in decays.clone() {
            if let Some(fit) = fit_at(samples, period, decay) {
                if best.is_none_or(|b| fit.residual < b.2.residual) {
                    best = Some((period, decay, fit));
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
    let (period, decay, _) = best_of(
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
    let (period, decay, fit) = [Some(periodic), aperiodic]
        .into_iter()
        .flatten()
        .filter(|(period, decay, fit)| shows_return(samples, *period, *decay, fit))
        .min_by(|a, b| a.2.residual.total_cmp(&b.2.residual))?;
    let rms = (fit.residual / samples.len() as f64).sqrt();
    Some((
        fit.coefficients[0],
        Method::Fit {
            period,
            decay,
            amplitude: fit.amplitude,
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
