//! Linear moving-least-squares (MLS) smoothing of the fluid fields (spec §5.12, Eqs. 133–141;
//! Dilts 1999; Colagrossi & Landrini 2003).
//!
//! The smoothed value of a field phi at fluid point i is (Eqs. 133–135)
//! `phi_i <- sum_{j in H^_i} phi_j W^MLS_ij V_j`, with the linear MLS kernel (Eqs. 138–141)
//! `W^MLS_ij = (beta_0 + beta_1 x_ij + beta_2 y_ij) W_ij`, `beta = M_i^-1 e_1` and
//! `M_i = sum_{j in H^_i} W_ij [1, x_ij, y_ij]^T [1, x_ij, y_ij] V_j`, x_ij = x_i - x_j (in 3D
//! the basis [1, x_ij, y_ij, z_ij] and a 4x4 M).
//! W is the truncated Gaussian of Eq. 115 with h = delta / 3 (= dx), cut at 3h (Eq. 137).
//! By construction the weights reproduce constant and linear fields exactly.
//!
//! Member set (spec [R]): H^_i = {i} plus the fluid members of the family of i that have the
//! phase of i. Fictitious points are excluded and phases are never mixed, so a density jump
//! at an interface is not smeared; near walls and interfaces the set is truncated, which the
//! linear MLS correction handles exactly.
//!
//! Ill-conditioned rows fall back to the Shepard weights `W_ij V_j / sum_j W_ij V_j`: a row
//! falls back when it has fewer than [`MIN_MEMBERS`] members with W > 0 (i included), when the
//! Cholesky factorisation of M fails, or when the reciprocal 1-norm condition number of the
//! dimensionless moment matrix (coordinates in units of h, scaled so that M_00 = 1) is below
//! [`MIN_RCOND`]. Full and wall-truncated lattice stencils have a reciprocal condition number
//! of about 0.1–0.3; one-point-wide filaments of a phase have one of about zero.

use crate::kernels::neighbours::NeighbourList;
use crate::kernels::operators::Basis;
use crate::kernels::points::MaterialPoints;
use crate::kernels::weights::truncated_gaussian;
use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;
use std::ops::{Add, Mul, Range};

/// Fewest members (point i included) for which the linear MLS weights are used.
pub const MIN_MEMBERS: usize = 6;

/// Smallest reciprocal 1-norm condition number of the dimensionless M for the MLS weights.
pub const MIN_RCOND: f64 = 1e-3;

/// Rows per sequential task in the parallel passes.
const ROWS_PER_TASK: usize = 512;

/// Linear MLS smoothing operator of the fluid points, built once per smoothing and applied to
/// several fields.
#[derive(Debug, Clone, Default)]
pub struct MlsSmoother {
    /// W^MLS_ij V_j per bond of the fluid neighbour list; 0 for members outside H^_i.
    weights: Vec<f64>,
    /// W^MLS_ii V_i per fluid point.
    self_weights: Vec<f64>,
    /// Rows that used the Shepard weights at the last rebuild.
    fallbacks: usize,
}

/// The data shared by the rows of a rebuild.
pub struct RowJob<'a, const D: usize> {
    points: &'a MaterialPoints<D>,
    neighbours: &'a NeighbourList,
    h: f64,
    cut: f64,
}

/// A dimension the smoothing is built in: the basis [1, x_ij] has D + 1 entries.
pub trait LinearBasis<const D: usize> {
    /// Runs the rows of `job` into `weights` and `self_weights`; returns the Shepard rows.
    fn run_rows(job: &RowJob<D>, weights: &mut [f64], self_weights: &mut [f64]) -> usize;
}

impl LinearBasis<2> for Basis {
    fn run_rows(job: &RowJob<2>, weights: &mut [f64], self_weights: &mut [f64]) -> usize {
        job.run_rows::<3>(0..job.points.n_fluid, weights, self_weights)
    }
}

impl LinearBasis<3> for Basis {
    fn run_rows(job: &RowJob<3>, weights: &mut [f64], self_weights: &mut [f64]) -> usize {
        job.run_rows::<4>(0..job.points.n_fluid, weights, self_weights)
    }
}

impl<const D: usize> RowJob<'_, D> {
    /// Dimensionless offset [1, x_ij / h, ...] of member j from point i (B = D + 1 entries).
    fn basis<const B: usize>(&self, i: usize, j: usize) -> SVector<f64, B> {
        let d = self
            .points
            .periodicity
            .bond(self.points.position[j], self.points.position[i])
            / self.h;
        SVector::from_fn(|k, _| if k == 0 { 1.0 } else { d[k - 1] })
    }

    /// Writes the weights of row i (`weights` are its bonds); returns true for a Shepard row.
    fn run<const B: usize>(&self, i: usize, weights: &mut [f64], self_weight: &mut f64) -> bool {
        let points = self.points;
        let n_fluid = points.n_fluid;
        let own = truncated_gaussian(0.0, self.h, self.cut) * points.volume[i];
        let mut moments = SMatrix::<f64, B, B>::zeros();
        moments[(0, 0)] = own;
        let mut members = 1;
        for (w, &j) in weights.iter_mut().zip(self.neighbours.of(i)) {
            let j = j as usize;
            *w = 0.0;
            if j < n_fluid && points.phase[j] == points.phase[i] {
                let r = points
                    .periodicity
                    .bond(points.position[j], points.position[i])
                    .norm();
                *w = truncated_gaussian(r, self.h, self.cut) * points.volume[j];
            }
            if *w > 0.0 {
                let p = self.basis::<B>(i, j);
                moments += p * p.transpose() * *w;
                members += 1;
            }
        }
        let scale = moments[(0, 0)];
        let dimensionless = moments / scale;
        let beta = if members < MIN_MEMBERS {
            None
        } else {
            dimensionless
                .cholesky()
                .map(|c| c.inverse())
                .filter(|inv| 1.0 / (norm1(&dimensionless) * norm1(inv)) >= MIN_RCOND)
                .map(|inv| inv.column(0).into_owned())
        };
        let neighbours = self.neighbours.of(i);
        match beta {
            Some(beta) => {
                for (w, &j) in weights.iter_mut().zip(neighbours).filter(|(w, _)| **w > 0.0) {
                    *w *= beta.dot(&self.basis::<B>(i, j as usize)) / scale;
                }
                *self_weight = beta[0] * own / scale;
                false
            }
            None => {
                weights.iter_mut().for_each(|w| *w /= scale);
                *self_weight = own / scale;
                true
            }
        }
    }

    /// Runs the rows `rows` (bond storage `weights`, row storage `self_weights`) in parallel;
    /// returns the number of Shepard rows.
    fn run_rows<const B: usize>(
        &self,
        rows: Range<usize>,
        weights: &mut [f64],
        self_weights: &mut [f64],
    ) -> usize {
        let offsets = self.neighbours.offsets();
        if rows.len() <= ROWS_PER_TASK {
            let base = offsets[rows.start];
            return rows
                .zip(self_weights)
                .map(|(i, s)| self.run::<B>(i, &mut weights[offsets[i] - base..offsets[i + 1] - base], s))
                .filter(|&shepard| shepard)
                .count();
        }
        let mid = rows.start + rows.len() / 2;
        let (w_left, w_right) = weights.split_at_mut(offsets[mid] - offsets[rows.start]);
        let (s_left, s_right) = self_weights.split_at_mut(mid - rows.start);
        let (a, b) = rayon::join(
            || self.run_rows::<B>(rows.start..mid, w_left, s_left),
            || self.run_rows::<B>(mid..rows.end, w_right, s_right),
        );
        a + b
    }
}

/// 1-norm (largest absolute column sum) of a square matrix.
fn norm1<const B: usize>(m: &SMatrix<f64, B, B>) -> f64 {
    m.abs().row_sum().max()
}

impl MlsSmoother {
    /// Builds the weights from the current configuration; `neighbours` are the fluid families
    /// (row i = fluid point i, members among all points). Reuses the allocations.
    pub fn rebuild<const D: usize>(&mut self, points: &MaterialPoints<D>, neighbours: &NeighbourList)
    where
        Basis: LinearBasis<D>,
    {
        assert_eq!(
            neighbours.rows(),
            points.n_fluid,
            "one neighbour row per fluid point"
        );
        let h = points.horizon / 3.0;
        let job = RowJob {
            points,
            neighbours,
            h,
            cut: 3.0 * h,
        };
        self.weights.clear();
        self.weights.resize(neighbours.bonds(), 0.0);
        self.self_weights.clear();
        self.self_weights.resize(points.n_fluid, 0.0);
        self.fallbacks = Basis::run_rows(&job, &mut self.weights, &mut self.self_weights);
    }

    /// Smoothed values of a per-point field (only the first n_fluid entries are read and
    /// written). The old fluid values are copied once per call into a buffer of the call, so
    /// every row reads the unsmoothed values of its members.
    pub fn smooth<T>(&self, neighbours: &NeighbourList, values: &mut [T])
    where
        T: Copy + Send + Sync + Mul<f64, Output = T> + Add<Output = T>,
    {
        let n_fluid = self.self_weights.len();
        assert_eq!(
            self.weights.len(),
            neighbours.bonds(),
            "smoother built for other families"
        );
        assert_eq!(neighbours.rows(), n_fluid, "smoother built for other families");
        assert!(values.len() >= n_fluid, "one value per fluid point");
        let old = values[..n_fluid].to_vec();
        values[..n_fluid]
            .par_iter_mut()
            .enumerate()
            .with_min_len(ROWS_PER_TASK)
            .for_each(|(i, value)| {
                *value = neighbours
                    .range(i)
                    .zip(neighbours.of(i))
                    .filter(|&(k, _)| self.weights[k] != 0.0)
                    .fold(old[i] * self.self_weights[i], |acc, (k, &j)| {
                        acc + old[j as usize] * self.weights[k]
                    });
            });
    }

    /// Rows that fell back to Shepard at the last rebuild.
    pub fn fallbacks(&self) -> usize {
        self.fallbacks
    }
}
