//! Fictitious-point values from the boundary conditions (spec §5.8, Eqs. 113–118; Adami, Hu &
//! Adams 2012).
//!
//! Each fictitious point i takes the weighted average of its fluid family members (Eq. 114)
//!
//!   phi~_i = sum_j phi_j W_ij / sum_j W_ij,
//!
//! with the truncated Gaussian of Eq. 115, W(r) = exp(-(r/h)^2) - exp(-9) for r <= 3h, h = delta/3
//! (its normalisation cancels). A Dirichlet value phi_w at the wall surface is then imposed by
//!
//! * `mirror` (Eqs. 113/117 as printed): phi_i = 2 phi_w - phi~_i;
//! * `linear` (spec §5.8 notes): phi_i = phi_w - (d_i / d~_i) (phi~_i - phi_w), with d_i the
//!   distance of i behind the wall surface and d~_i the same weighted mean of the fluid members'
//!   distances in front of it. This is exact for a field linear in the wall-normal direction.
//!
//! A zero-flux (insulated) wall takes phi_i = phi~_i (Eq. 118). Corner points, which lie behind
//! two walls, follow the Dirichlet wall when only one of the two is Dirichlet (spec: "no-slip and
//! Dirichlet dominate"), otherwise the wall they lie farther behind (ties: bottom/top).

use crate::neighbours::NeighbourList;
use crate::points::MaterialPoints;
use crate::scene::{WallExtrapolation, WallSide, WallTemperature, Walls};
use rayon::prelude::*;

/// Truncated Gaussian of Eq. 115 without its normalisation constant (it cancels).
pub fn truncated_gaussian(r: f64, h: f64) -> f64 {
    let q = r / h;
    if q > 3.0 {
        0.0
    } else {
        (-q * q).exp() - (-9.0f64).exp()
    }
}

/// Normalised Eq. 115 weights of each fictitious point over its fluid family members.
#[derive(Debug, Clone, Default)]
pub struct WallAverager {
    /// W_ij / sum_j W_ij, aligned with the bonds of the wall neighbour list.
    weights: Vec<f64>,
}

impl WallAverager {
    /// `neighbours`: one row per fictitious point (fluid members only), rows in point order.
    pub fn build(points: &MaterialPoints, neighbours: &NeighbourList) -> WallAverager {
        let mut averager = WallAverager::default();
        averager.rebuild(points, neighbours);
        averager
    }

    /// Recompute the weights after the fluid points moved.
    pub fn rebuild(&mut self, points: &MaterialPoints, neighbours: &NeighbourList) {
        let h = points.horizon / 3.0;
        let x = &points.position;
        self.weights.clear();
        self.weights.resize(neighbours.bonds(), 0.0);
        let offsets = neighbours.offsets();
        let n_fluid = points.n_fluid;
        let mut rows: Vec<&mut [f64]> = Vec::with_capacity(neighbours.rows());
        let mut rest = self.weights.as_mut_slice();
        for r in 0..neighbours.rows() {
            let (row, tail) = rest.split_at_mut(offsets[r + 1] - offsets[r]);
            rows.push(row);
            rest = tail;
        }
        rows.into_par_iter().enumerate().for_each(|(r, row)| {
            let xi = x[n_fluid + r];
            let mut sum = 0.0;
            for (w, &j) in row.iter_mut().zip(neighbours.of(r)) {
                *w = truncated_gaussian((x[j as usize] - xi).norm(), h);
                sum += *w;
            }
            if sum > 0.0 {
                row.iter_mut().for_each(|w| *w /= sum);
            }
        });
    }

    /// Weighted fluid average phi~ of fictitious row `r` (None if it has no fluid member).
    pub fn average<T>(&self, neighbours: &NeighbourList, values: &[T], r: usize) -> Option<T>
    where
        T: Copy + std::ops::Mul<f64, Output = T> + std::ops::Add<Output = T>,
    {
        let range = neighbours.range(r);
        let members = neighbours.of(r);
        let mut iter = self.weights[range].iter().zip(members);
        let (&w0, &j0) = iter.next()?;
        Some(iter.fold(values[j0 as usize] * w0, |acc, (&w, &j)| acc + values[j as usize] * w))
    }

    /// The Eq. 115-weighted mean of the fluid members' distances in front of wall `side`.
    pub fn mean_distance(
        &self,
        points: &MaterialPoints,
        neighbours: &NeighbourList,
        side: WallSide,
        r: usize,
    ) -> f64 {
        let range = neighbours.range(r);
        self.weights[range]
            .iter()
            .zip(neighbours.of(r))
            .map(|(&w, &j)| w * points.distance_inside(side, points.position[j as usize]))
            .sum()
    }
}

/// How one fictitious point gets its temperature.
#[derive(Debug, Clone, Copy, PartialEq)]
enum TemperatureRule {
    /// Zero flux: the weighted average.
    Insulated,
    /// Dirichlet value `wall`, imposed with the ratio d_i / d~_i (1 for the plain mirror).
    Dirichlet { wall: f64, ratio: f64 },
}

/// The temperature boundary condition of every fictitious point.
#[derive(Debug, Clone)]
pub struct TemperatureWalls {
    rules: Vec<TemperatureRule>,
}

impl TemperatureWalls {
    pub fn new(
        points: &MaterialPoints,
        walls: &Walls,
        averager: &WallAverager,
        neighbours: &NeighbourList,
        extrapolation: WallExtrapolation,
    ) -> TemperatureWalls {
        let rules = points
            .walls
            .iter()
            .enumerate()
            .map(|(r, placement)| {
                let x = points.position[points.n_fluid + r];
                let candidates = [placement.y_side, placement.x_side];
                let dirichlet: Vec<(WallSide, f64)> = candidates
                    .into_iter()
                    .flatten()
                    .filter_map(|side| match walls.get(side).temperature {
                        WallTemperature::Dirichlet(t) => Some((side, t)),
                        WallTemperature::Insulated => None,
                    })
                    .collect();
                let chosen = dirichlet.into_iter().fold(None, |best: Option<(WallSide, f64)>, c| {
                    match best {
                        Some(b) if -points.distance_inside(b.0, x) >= -points.distance_inside(c.0, x) => Some(b),
                        _ => Some(c),
                    }
                });
                match chosen {
                    None => TemperatureRule::Insulated,
                    Some((side, wall)) => {
                        let ratio = match extrapolation {
                            WallExtrapolation::Mirror => 1.0,
                            WallExtrapolation::Linear => {
                                let behind = -points.distance_inside(side, x);
                                let front = averager.mean_distance(points, neighbours, side, r);
                                if front > 0.0 {
                                    behind / front
                                } else {
                                    1.0
                                }
                            }
                        };
                        TemperatureRule::Dirichlet { wall, ratio }
                    }
                }
            })
            .collect();
        TemperatureWalls { rules }
    }

    /// Whether fictitious row `r` carries a Dirichlet temperature.
    pub fn is_dirichlet(&self, r: usize) -> bool {
        matches!(self.rules[r], TemperatureRule::Dirichlet { .. })
    }

    /// Fill the temperatures of the fictitious points (`temperature[n_fluid..]`).
    pub fn apply(&self, averager: &WallAverager, neighbours: &NeighbourList, temperature: &mut [f64], n_fluid: usize) {
        let (fluid, wall) = temperature.split_at_mut(n_fluid);
        let fluid: &[f64] = fluid;
        wall.par_iter_mut().enumerate().for_each(|(r, t)| {
            let rule = self.rules[r];
            let Some(average) = averager.average(neighbours, fluid, r) else {
                if let TemperatureRule::Dirichlet { wall, .. } = rule {
                    *t = wall;
                }
                return;
            };
            *t = match rule {
                TemperatureRule::Insulated => average,
                TemperatureRule::Dirichlet { wall, ratio } => wall - ratio * (average - wall),
            };
        });
    }
}
