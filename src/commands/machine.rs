//! `pddo bench --machine`: the two limits of the roofline model on this machine, per thread
//! count: the memory bandwidth of a STREAM triad and the peak rate of fused multiply-adds.
//!
//! Triad (McCalpin 1995, STREAM): a_i = b_i + s c_i over three arrays of `TRIAD_LEN` f64
//! (3 x 128 MiB, far beyond the caches), each thread on its own contiguous part of the index
//! range; bandwidth = 24 bytes per element / the best time of the repeats (STREAM's
//! convention: the write-allocate read of a_i is not counted). Peak: each thread runs
//! `FMA_CHAINS` independent chains x <- x y + z of 4-lane f64 vectors (AVX2 + FMA, chosen at
//! run time), or of scalars where those are absent; 2 flops per lane and fused multiply-add.
//! The ridge point peak / bandwidth is the arithmetic intensity (flop/byte) from which a pass
//! is bound by the FMA units rather than by memory (Williams, Waterman & Patterson 2009).

use rayon::prelude::*;
use std::time::Instant;

/// Elements of each triad array.
const TRIAD_LEN: usize = 1 << 24;
/// Independent FMA chains per thread: enough to cover the FMA latency on two ports.
const FMA_CHAINS: usize = 12;
/// FMA rounds per chain and timing.
const FMA_ROUNDS: usize = 20_000_000;

/// One thread count's limits.
#[derive(Debug, Clone, Copy)]
pub struct Limits {
    pub threads: usize,
    /// Triad bandwidth, bytes/s.
    pub bandwidth: f64,
    /// Fused multiply-add peak, flop/s.
    pub peak: f64,
    /// Whether the peak ran on 4-lane AVX2 + FMA vectors.
    pub vector: bool,
}

/// Best triad bandwidth of `repeats` on the current rayon pool, over arrays of `len`.
fn triad(len: usize, repeats: usize) -> f64 {
    let b = vec![1.0f64; len];
    let c = vec![2.0f64; len];
    let mut a = vec![0.0f64; len];
    let s = 3.0;
    let chunk = len.div_ceil(rayon::current_num_threads());
    let mut best = f64::INFINITY;
    for _ in 0..repeats.max(1) {
        let start = Instant::now();
        a.par_chunks_mut(chunk)
            .zip(b.par_chunks(chunk).zip(c.par_chunks(chunk)))
            .for_each(|(a, (b, c))| {
                for ((a, b), c) in a.iter_mut().zip(b).zip(c) {
                    *a = b + s * c;
                }
            });
        best = best.min(start.elapsed().as_secs_f64());
    }
    assert!(a.iter().all(|&v| v == 7.0), "the triad computed b + s c");
    24.0 * len as f64 / best
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn fma_chains_avx2(rounds: usize, seed: f64) -> f64 {
    use std::arch::x86_64::*;
    let (y, z) = (_mm256_set1_pd(0.999_999_9), _mm256_set1_pd(1e-7));
    let mut x = [_mm256_set1_pd(seed); FMA_CHAINS];
    for _ in 0..rounds {
        for v in x.iter_mut() {
            *v = _mm256_fmadd_pd(*v, y, z);
        }
    }
    let mut lanes = [0.0f64; 4];
    let sum = x.iter().fold(_mm256_setzero_pd(), |s, &v| _mm256_add_pd(s, v));
    // SAFETY: `lanes` holds the 4 doubles an unaligned store writes.
    unsafe { _mm256_storeu_pd(lanes.as_mut_ptr(), sum) };
    lanes.iter().sum()
}

fn fma_chains_scalar(rounds: usize, seed: f64) -> f64 {
    let (y, z) = (0.999_999_9, 1e-7);
    let mut x = [seed; FMA_CHAINS];
    for _ in 0..rounds {
        for v in x.iter_mut() {
            *v = *v * y + z;
        }
    }
    x.iter().sum()
}

fn has_avx2_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Flops per `fma_chains` call of `rounds` on one thread, and the call's result.
fn fma_chains(rounds: usize, seed: f64, vector: bool) -> (f64, f64) {
    #[cfg(target_arch = "x86_64")]
    if vector {
        // SAFETY: `vector` is true only where `has_avx2_fma` found both features.
        let sum = unsafe { fma_chains_avx2(rounds, seed) };
        return ((rounds * FMA_CHAINS * 4 * 2) as f64, sum);
    }
    let _ = vector;
    ((rounds * FMA_CHAINS * 2) as f64, fma_chains_scalar(rounds, seed))
}

/// Best FMA rate of `repeats` with every thread of the current pool running chains at once.
fn fma_peak(rounds: usize, repeats: usize, vector: bool) -> f64 {
    let mut best = 0.0f64;
    for _ in 0..repeats.max(1) {
        let start = Instant::now();
        let (flops, sums): (Vec<f64>, Vec<f64>) =
            rayon::broadcast(|ctx| fma_chains(rounds, 1.0 + ctx.index() as f64, vector))
                .into_iter()
                .unzip();
        let seconds = start.elapsed().as_secs_f64();
        // every chain converges to z / (1 - y) = 1: a skipped loop would not give that
        assert!(
            sums.iter().all(|s| s.is_finite() && *s > 0.0),
            "the FMA chains ran"
        );
        best = best.max(flops.iter().sum::<f64>() / seconds);
    }
    best
}

/// The limits on each of `threads`, the best of `repeats` each; `scale` (0, 1] shrinks the
/// triad arrays and the FMA rounds (1 for the measurement).
pub fn limits(
    threads: &[usize],
    repeats: usize,
    scale: f64,
) -> Result<Vec<Limits>, rayon::ThreadPoolBuildError> {
    let vector = has_avx2_fma();
    let len = ((TRIAD_LEN as f64 * scale) as usize).max(1024);
    let rounds = ((FMA_ROUNDS as f64 * scale) as usize).max(1000);
    threads
        .iter()
        .map(|&t| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(t).build()?;
            Ok(pool.install(|| Limits {
                threads: t,
                bandwidth: triad(len, repeats),
                peak: fma_peak(rounds, repeats, vector),
                vector,
            }))
        })
        .collect()
}

/// The table `pddo bench --machine` prints.
pub fn table(limits: &[Limits], repeats: usize) -> String {
    let kind = match limits.first() {
        Some(l) if l.vector => "4-lane AVX2 + FMA",
        _ => "scalar multiply-add (no AVX2 + FMA)",
    };
    let mut out = format!(
        "machine limits (best of {repeats}): STREAM triad over 3 x {} MiB, FMA peak of {kind}\n",
        (TRIAD_LEN * 8) >> 20
    );
    out.push_str("threads  triad GB/s  peak GFLOP/s  ridge flop/byte\n");
    for l in limits {
        out.push_str(&format!(
            "{:>7}  {:>10.2}  {:>12.2}  {:>15.2}\n",
            l.threads,
            l.bandwidth / 1e9,
            l.peak / 1e9,
            l.peak / l.bandwidth
        ));
    }
    out
}
