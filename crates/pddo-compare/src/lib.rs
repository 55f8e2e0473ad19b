//! Comparison of particle fields with grid or mesh solutions: moving-least-squares (MLS)
//! interpolation of scattered particle values onto arbitrary points, and difference norms.
//!
//! Interpolation (linear MLS, Lancaster & Salkauskas 1981; the same kernel as `kernels/mls.rs`): the value
//! at a query point x is
//!
//!   f(x) = sum_j w_j(x) f_j,   w_j(x) = W(|x_j - x| / h) p(x_j - x)^T M(x)^-1 e_1,
//!   M(x) = sum_j W(|x_j - x| / h) p(x_j - x) p(x_j - x)^T,   p(d) = [1, d_x / h, d_y / h],
//!
//! with the Gaussian W(q) = exp(-q^2) cut at q = [`SUPPORT`] and h the particle spacing. The
//! weights reproduce constant and linear fields exactly and interpolate smooth fields with an
//! O(h^2) error. They depend only on the positions, so an [`Interpolator`] (particles binned
//! once) builds a [`Stencil`] for a set of query points once and applies it to every field.
//!
//! Phase awareness: each query point has a phase (given, or that of its nearest particle) and
//! only particles of that phase enter its sum, so a jump of a field or of its gradient at a
//! material interface is not smeared across it: piecewise-linear fields are reproduced exactly
//! on both sides. Where the same-phase members within the support are too few or collinear
//! (reciprocal condition number of M below [`MIN_RCOND`]), the support is doubled (at most
//! [`WIDENINGS`] times); a query point that still has no usable fit takes the value of its
//! nearest same-phase particle.
//!
//! Norms of a difference d = a - b with weights w (cell areas, or 1): L1 = sum w |d| / sum w,
//! L2 = sqrt(sum w d^2 / sum w), Linf = max |d| (see [`norms`]).

mod norms;

pub use norms::{norms, Norms, NormsError};

use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;

/// A 2D point of the particle fields and query grids.
pub type Vec2 = nalgebra::Vector2<f64>;

/// Kernel cut-off in units of h.
pub const SUPPORT: f64 = 2.5;
/// Smallest reciprocal 1-norm condition number of the scaled moment matrix that is accepted.
pub const MIN_RCOND: f64 = 1e-6;
/// How many times the support is doubled before falling back to the nearest particle.
pub const WIDENINGS: usize = 3;

/// Scattered particles binned on a uniform grid of cells of size h.
#[derive(Debug, Clone)]
pub struct Interpolator {
    positions: Vec<Vec2>,
    phases: Vec<u8>,
    h: f64,
    origin: Vec2,
    cells: [usize; 2],
    /// Particles of cell c are `order[start[c]..start[c + 1]]`.
    start: Vec<usize>,
    order: Vec<u32>,
}

/// Interpolation weights of a set of query points, reusable for every field of the particles.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Stencil {
    /// Members of query point q are `members[offsets[q]..offsets[q + 1]]`.
    pub offsets: Vec<usize>,
    pub members: Vec<u32>,
    pub weights: Vec<f64>,
    /// Query points that fell back to their nearest particle.
    pub fallbacks: usize,
}

impl Stencil {
    /// Interpolated values of `values` (one per particle) at the query points.
    pub fn apply(&self, values: &[f64]) -> Vec<f64> {
        self.offsets
            .windows(2)
            .map(|w| {
                (w[0]..w[1])
                    .map(|b| self.weights[b] * values[self.members[b] as usize])
                    .sum()
            })
            .collect()
    }

    /// Number of query points.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl Interpolator {
    /// Bin the particles. `phases` (one per particle) makes the interpolation phase-aware;
    /// `None` treats all particles as one phase. `spacing` is h; `None` estimates it as
    /// sqrt(bounding-box area / particle count), the lattice spacing of a filled box.
    ///
    /// Panics if `positions` is empty or `phases` has another length (callers check).
    pub fn new(positions: &[Vec2], phases: Option<&[u8]>, spacing: Option<f64>) -> Interpolator {
        assert!(!positions.is_empty(), "no particles to interpolate from");
        let phases = phases.map_or_else(|| vec![0; positions.len()], <[u8]>::to_vec);
        assert_eq!(phases.len(), positions.len(), "one phase per particle");
        let (lo, hi) = positions.iter().fold(
            (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY)),
            |(lo, hi), p| (lo.inf(p), hi.sup(p)),
        );
        let extent = hi - lo;
        let h = spacing.unwrap_or_else(|| {
            let area = extent.x.max(f64::MIN_POSITIVE) * extent.y.max(f64::MIN_POSITIVE);
            (area / positions.len() as f64).sqrt()
        });
        let cells = [0, 1].map(|a| ((extent[a] / h).floor() as usize + 1).min(1 << 15));
        let cell_of = |p: &Vec2| -> usize {
            let c = [0, 1].map(|a| (((p[a] - lo[a]) / h) as usize).min(cells[a] - 1));
            c[1] * cells[0] + c[0]
        };
        let mut count = vec![0usize; cells[0] * cells[1] + 1];
        for p in positions {
            count[cell_of(p) + 1] += 1;
        }
        for c in 1..count.len() {
            count[c] += count[c - 1];
        }
        let start = count.clone();
        let mut fill = count;
        let mut order = vec![0u32; positions.len()];
        for (i, p) in positions.iter().enumerate() {
            let c = cell_of(p);
            order[fill[c]] = i as u32;
            fill[c] += 1;
        }
        Interpolator {
            positions: positions.to_vec(),
            phases,
            h,
            origin: lo,
            cells,
            start,
            order,
        }
    }

    /// The kernel length h.
    pub fn spacing(&self) -> f64 {
        self.h
    }

    /// Weights at `points`; `phases` gives the phase of each query point, `None` takes that of
    /// the nearest particle.
    pub fn stencil(&self, points: &[Vec2], phases: Option<&[u8]>) -> Stencil {
        let rows: Vec<(Vec<u32>, Vec<f64>, bool)> = points
            .par_iter()
            .enumerate()
            .map(|(q, x)| {
                let phase = match phases {
                    Some(p) => p[q],
                    None => self.phases[self.nearest(x, None) as usize],
                };
                self.row(x, phase)
            })
            .collect();
        let mut stencil = Stencil {
            offsets: Vec::with_capacity(points.len() + 1),
            ..Stencil::default()
        };
        stencil.offsets.push(0);
        for (members, weights, fallback) in rows {
            stencil.members.extend(members);
            stencil.weights.extend(weights);
            stencil.offsets.push(stencil.members.len());
            stencil.fallbacks += usize::from(fallback);
        }
        stencil
    }

    /// Members and weights of one query point; true when it fell back to the nearest particle.
    fn row(&self, x: &Vec2, phase: u8) -> (Vec<u32>, Vec<f64>, bool) {
        let mut radius = SUPPORT * self.h;
        for _ in 0..=WIDENINGS {
            if let Some((members, weights)) = self.fit(x, phase, radius) {
                return (members, weights, false);
            }
            radius *= 2.0;
        }
        let same = self.nearest(x, Some(phase));
        (vec![same], vec![1.0], true)
    }

    /// Linear MLS weights over the same-phase particles within `radius`, if well conditioned.
    fn fit(&self, x: &Vec2, phase: u8, radius: f64) -> Option<(Vec<u32>, Vec<f64>)> {
        let scale = radius / (SUPPORT * self.h);
        let h = self.h * scale;
        let mut members = Vec::new();
        self.visit(x, radius, |j| {
            if self.phases[j as usize] == phase && (self.positions[j as usize] - x).norm() <= radius {
                members.push(j);
            }
        });
        if members.len() < 3 {
            return None;
        }
        let basis = |j: u32| {
            let d = (self.positions[j as usize] - x) / h;
            (Vector3::new(1.0, d.x, d.y), (-d.norm_squared()).exp())
        };
        let mut m = Matrix3::zeros();
        for &j in &members {
            let (p, w) = basis(j);
            m += w * p * p.transpose();
        }
        let inverse = m.try_inverse()?;
        let rcond = 1.0 / (one_norm(&m) * one_norm(&inverse));
        if rcond.is_nan() || rcond < MIN_RCOND {
            return None;
        }
        let beta = inverse.column(0).into_owned();
        let weights = members
            .iter()
            .map(|&j| {
                let (p, w) = basis(j);
                w * p.dot(&beta)
            })
            .collect();
        Some((members, weights))
    }

    /// Index of the particle nearest to `x` (of `phase` if given; any phase if none has it).
    fn nearest(&self, x: &Vec2, phase: Option<u8>) -> u32 {
        let mut radius = self.h;
        let span = self.cells[0].max(self.cells[1]) as f64 * self.h * 2.0 + (x - self.origin).norm();
        loop {
            let mut best: Option<(f64, u32)> = None;
            self.visit(x, radius, |j| {
                if phase.is_none_or(|p| self.phases[j as usize] == p) {
                    let d = (self.positions[j as usize] - x).norm();
                    if d <= radius && best.is_none_or(|(b, _)| d < b) {
                        best = Some((d, j));
                    }
                }
            });
            if let Some((_, j)) = best {
                return j;
            }
            if radius > span {
                return self.nearest(x, None);
            }
            radius *= 2.0;
        }
    }

    /// Calls `f` for every particle in the cells that overlap the disc (x, radius).
    fn visit(&self, x: &Vec2, radius: f64, mut f: impl FnMut(u32)) {
        let range = |a: usize| {
            let lo = ((x[a] - radius - self.origin[a]) / self.h).floor();
            let hi = ((x[a] + radius - self.origin[a]) / self.h).floor();
            let max = self.cells[a] as f64 - 1.0;
            (
                lo.clamp(0.0, max) as usize,
                hi.clamp(0.0, max) as usize,
                hi < 0.0 || lo > max,
            )
        };
        let (x0, x1, xout) = range(0);
        let (y0, y1, yout) = range(1);
        if xout || yout {
            return;
        }
        for cy in y0..=y1 {
            for cx in x0..=x1 {
                let c = cy * self.cells[0] + cx;
                for &j in &self.order[self.start[c]..self.start[c + 1]] {
                    f(j);
                }
            }
        }
    }
}

fn one_norm(m: &Matrix3<f64>) -> f64 {
    (0..3)
        .map(|c| m.column(c).iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}
