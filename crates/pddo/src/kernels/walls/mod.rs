//! Fictitious-point values from the boundary conditions (spec §5.8, Eqs. 113–118; Adami, Hu &
//! Adams 2012; mirror points after Marrone et al. 2011).
//!
//! Every fictitious point i reads its fluid family members j through a stencil a_ij,
//! phi^_i = sum_j a_ij phi_j, the value at its mirror image x_m; the boundary condition then
//! sets phi_i = 2 phi_w - phi^_i (Dirichlet, Eqs. 113/117) or phi_i = phi^_i (zero flux,
//! Eq. 118). The stencils (`WallExtrapolation`):
//!
//! * `mirror`, Eqs. 114–115 as printed: the normalised truncated Gaussian
//!   W(r) = exp(-(r/h)^2) - exp(-(R/h)^2), h = delta/3, a smoothed value in front of the wall
//!   (first order).
//! * `linear`: a weighted linear least-squares fit evaluated at x_m, weights exp(-(|x_j - x_m|/h)^2)
//!   centred on x_m, exact for linear fields.
//! * `quadratic`: the member at x_m where there is one (a fixed lattice: the classical image
//!   method of finite differences, exact reflection), else the weighted quadratic fit, exact for
//!   quadratic fields; a ghost value error O(h^3) keeps the operators of second order up to the
//!   wall.
//!
//! Fits use the members of the phase found at x_m (the phase of the member nearest to it), then
//! all members, then the plain weighted average. Fictitious families reach delta + dx (Eq. 115's
//! cut at delta would give the outermost layer no weight). Bonds are minimum images in periodic
//! directions. Derivations and the corner rules: `docs/method/walls.md`.

pub mod contact_line;
mod flow;
mod temperature;

pub use flow::FlowWalls;
pub use temperature::TemperatureWalls;

use crate::kernels::neighbours::NeighbourList;
use crate::kernels::points::MaterialPoints;
use crate::kernels::weights::truncated_gaussian;
use crate::scene::{WallExtrapolation, WallSide};
use crate::Vec2;
use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

/// The wall colour of a fictitious point that carries none (it takes the phase of every fluid
/// point that reads it).
pub const NO_COLOUR: u8 = u8::MAX;

/// Radius of the fictitious points' families: delta + dx (see the module notes).
pub fn wall_family_radius(points: &MaterialPoints) -> f64 {
    points.horizon + points.spacing
}

/// The largest distance from a fictitious point to its image across the walls it lies behind
/// (both walls for a corner point): the family radius at which every image lies in the family.
pub fn image_reach(points: &MaterialPoints) -> f64 {
    (0..points.n_wall())
        .map(|r| {
            let x = points.position[points.n_fluid + r];
            let placement = points.walls[r];
            let image = placement.walls().fold(x, |y, side| mirror_image(points, side, y));
            (image - x).norm()
        })
        .fold(0.0, f64::max)
}

/// Mirror image of `x` across the surface of wall `side`.
pub fn mirror_image(points: &MaterialPoints, side: WallSide, x: Vec2) -> Vec2 {
    match side {
        WallSide::Bottom => Vec2::new(x.x, -x.y),
        WallSide::Top => Vec2::new(x.x, 2.0 * points.size[1] - x.y),
        WallSide::Left => Vec2::new(-x.x, x.y),
        WallSide::Right => Vec2::new(2.0 * points.size[0] - x.x, x.y),
    }
}

/// The point a fictitious row stands for: its mirror image across one wall, or across both
/// walls of a corner (the image diagonally opposite, inside the fluid).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mirror {
    Wall(WallSide),
    Corner(WallSide, WallSide),
}

impl Mirror {
    /// The mirror image of `x`.
    pub fn image(self, points: &MaterialPoints, x: Vec2) -> Vec2 {
        match self {
            Mirror::Wall(side) => mirror_image(points, side, x),
            Mirror::Corner(a, b) => mirror_image(points, b, mirror_image(points, a, x)),
        }
    }
}

/// The stencil a_ij of every fictitious row, aligned with the bonds of the wall neighbour list.
#[derive(Debug, Clone, Default)]
pub struct WallStencil {
    coefficients: Vec<f64>,
    /// Whether a row has members with a positive weight sum (points far from all fluid do not).
    reached: Vec<bool>,
    /// Phase found at the mirror image of each row (the phase of the member nearest to it; 0 for
    /// rows without members): the material a fictitious point stands for.
    pub mirror_phase: Vec<u8>,
    /// Whether a row holds the least-squares fit (not the weighted-average fallback).
    fitted: Vec<bool>,
}

impl WallStencil {
    /// Build for the current positions. `mirrors[r]` is what row r is mirrored across.
    pub fn build(
        points: &MaterialPoints,
        neighbours: &NeighbourList,
        mirrors: &[Mirror],
        extrapolation: WallExtrapolation,
    ) -> WallStencil {
        Self::build_restricted(points, neighbours, mirrors, extrapolation, None, None)
    }

    /// [`WallStencil::build`] given the stencils of every phase (`phases[k]` from
    /// [`WallStencil::for_phase`] with phase k): a row fitted from the members of its mirror
    /// phase is that phase's row, so it is copied instead of fitted again.
    pub fn build_from_phases(
        points: &MaterialPoints,
        neighbours: &NeighbourList,
        mirrors: &[Mirror],
        extrapolation: WallExtrapolation,
        phases: &[WallStencil],
    ) -> WallStencil {
        Self::build_restricted(points, neighbours, mirrors, extrapolation, None, Some(phases))
    }

    /// Build from the members of phase `phase` only: phi^ is then the continuation of that
    /// phase's field behind the wall (weighted average or fit of its members alone); rows without
    /// a member of the phase are not reached.
    pub fn for_phase(
        points: &MaterialPoints,
        neighbours: &NeighbourList,
        mirrors: &[Mirror],
        extrapolation: WallExtrapolation,
        phase: u8,
    ) -> WallStencil {
        Self::build_restricted(points, neighbours, mirrors, extrapolation, Some(phase), None)
    }

    fn build_restricted(
        points: &MaterialPoints,
        neighbours: &NeighbourList,
        mirrors: &[Mirror],
        extrapolation: WallExtrapolation,
        restrict: Option<u8>,
        phases: Option<&[WallStencil]>,
    ) -> WallStencil {
        let h = points.horizon / 3.0;
        let cut = wall_family_radius(points) * (1.0 + 1e-6);
        let x = &points.position;
        let bond = |from: Vec2, to: u32| points.periodicity.bond(from, x[to as usize]);
        let member = |j: u32| restrict.is_none_or(|k| points.phase[j as usize] == k);
        let n_fluid = points.n_fluid;
        let mut coefficients = vec![0.0; neighbours.bonds()];
        let mut rows: Vec<&mut [f64]> = Vec::with_capacity(neighbours.rows());
        let mut rest = coefficients.as_mut_slice();
        for r in 0..neighbours.rows() {
            let (row, tail) = rest.split_at_mut(neighbours.of(r).len());
            rows.push(row);
            rest = tail;
        }
        let nearest_phase = |xm: Vec2, members: &[u32]| {
            let nearest = members
                .iter()
                .min_by(|&&a, &&b| bond(xm, a).norm_squared().total_cmp(&bond(xm, b).norm_squared()))
                .expect("a reached row has members");
            points.phase[*nearest as usize]
        };
        let outcome: Vec<(bool, u8, bool)> = rows
            .into_par_iter()
            .enumerate()
            .map_init(FitScratch::default, |scratch, (r, row)| {
                let xi = x[n_fluid + r];
                let members = neighbours.of(r);
                let xm = mirrors[r].image(points, xi);
                let mirror_phase =
                    (!members.is_empty()).then(|| restrict.unwrap_or_else(|| nearest_phase(xm, members)));
                if let (Some(phases), Some(phase)) = (phases, mirror_phase) {
                    let shared = &phases[phase as usize];
                    if shared.fitted[r] {
                        row.copy_from_slice(&shared.coefficients[neighbours.range(r)]);
                        return (true, phase, true);
                    }
                }
                let mut sum = 0.0;
                for (a, &j) in row.iter_mut().zip(members) {
                    *a = if member(j) {
                        truncated_gaussian(bond(xi, j).norm(), h, cut)
                    } else {
                        0.0
                    };
                    sum += *a;
                }
                if sum <= 0.0 {
                    return (false, restrict.unwrap_or(0), false);
                }
                row.iter_mut().for_each(|a| *a /= sum);
                let phase = mirror_phase.expect("a reached row has members");
                if extrapolation == WallExtrapolation::Mirror {
                    return (true, phase, false);
                }
                // a row whose members span no plane keeps the weighted average
                let same_phase = |j: u32| points.phase[j as usize] == phase;
                let site = |include| FitSite {
                    xm,
                    h,
                    members,
                    bond: &bond,
                    include,
                };
                let fitted = site(&same_phase).fit(extrapolation, row, scratch);
                let _ = fitted || (restrict.is_none() && site(&|_| true).fit(extrapolation, row, scratch));
                (true, phase, fitted)
            })
            .collect();
        WallStencil {
            coefficients,
            reached: outcome.iter().map(|o| o.0).collect(),
            mirror_phase: outcome.iter().map(|o| o.1).collect(),
            fitted: outcome.iter().map(|o| o.2).collect(),
        }
    }

    /// The coefficients a_rj of fictitious row `r`, aligned with its members (None if it has no
    /// weighted member).
    pub fn row(&self, neighbours: &NeighbourList, r: usize) -> Option<&[f64]> {
        self.reached[r].then(|| &self.coefficients[neighbours.range(r)])
    }

    /// phi^ of fictitious row `r` (None if it has no weighted member).
    pub fn value<T>(&self, neighbours: &NeighbourList, values: &[T], r: usize) -> Option<T>
    where
        T: Copy + std::ops::Mul<f64, Output = T> + std::ops::Add<Output = T>,
    {
        if !self.reached[r] {
            return None;
        }
        let mut terms = self.coefficients[neighbours.range(r)]
            .iter()
            .zip(neighbours.of(r));
        let (&a0, &j0) = terms.next()?;
        Some(terms.fold(values[j0 as usize] * a0, |acc, (&a, &j)| {
            acc + values[j as usize] * a
        }))
    }
}

/// Scratch of the fits: the monomials and weight of each member.
#[derive(Default)]
struct FitScratch {
    linear: Vec<(SVector<f64, 3>, f64)>,
    quadratic: Vec<(SVector<f64, 6>, f64)>,
}

/// Where and from what a row's stencil is fitted: the mirror image `xm`, the weight width `h`,
/// the members, the bond from `xm` to member j, and which members count.
struct FitSite<'a, B: Fn(Vec2, u32) -> Vec2> {
    xm: Vec2,
    h: f64,
    members: &'a [u32],
    bond: &'a B,
    include: &'a dyn Fn(u32) -> bool,
}

impl<B: Fn(Vec2, u32) -> Vec2> FitSite<'_, B> {
    /// Replace the weights `row` by the stencil of `extrapolation` (see the module notes);
    /// false (the weights left) if the members' positions do not determine it.
    fn fit(&self, extrapolation: WallExtrapolation, row: &mut [f64], scratch: &mut FitScratch) -> bool {
        let linear = |d: Vec2| SVector::<f64, 3>::new(1.0, d.x, d.y);
        match extrapolation {
            WallExtrapolation::Mirror => false,
            WallExtrapolation::Linear => self.least_squares(row, &mut scratch.linear, linear),
            WallExtrapolation::Quadratic => {
                let quadratic =
                    |d: Vec2| SVector::<f64, 6>::from([1.0, d.x, d.y, d.x * d.x, d.x * d.y, d.y * d.y]);
                self.image_member(row)
                    || self.least_squares(row, &mut scratch.quadratic, quadratic)
                    || self.least_squares(row, &mut scratch.linear, linear)
            }
        }
    }

    /// The stencil that reads the member lying at `xm` (within 1e-6 h), if one counts.
    fn image_member(&self, row: &mut [f64]) -> bool {
        let tolerance = (1e-6 * self.h).powi(2);
        let Some(at) = self
            .members
            .iter()
            .position(|&j| (self.include)(j) && (self.bond)(self.xm, j).norm_squared() <= tolerance)
        else {
            return false;
        };
        row.fill(0.0);
        row[at] = 1.0;
        true
    }

    /// The coefficients of a least-squares fit of the members in the monomials `basis_of` of
    /// the bond scaled by h, weighted by exp(-(|x_j - xm| / h)^2) and evaluated at `xm`;
    /// `basis` is scratch. False (the weights left) if the moment matrix is singular or
    /// ill-conditioned.
    fn least_squares<const N: usize>(
        &self,
        row: &mut [f64],
        basis: &mut Vec<(SVector<f64, N>, f64)>,
        basis_of: impl Fn(Vec2) -> SVector<f64, N>,
    ) -> bool {
        // the monomials and the weight of each member, computed once
        basis.clear();
        basis.extend(self.members.iter().map(|&j| {
            let d = (self.bond)(self.xm, j) / self.h;
            let w = if (self.include)(j) {
                (-d.norm_squared()).exp()
            } else {
                0.0
            };
            (basis_of(d), w)
        }));
        let moment: SMatrix<f64, N, N> = basis.iter().map(|(p, w)| p * p.transpose() * *w).sum();
        let Some(inverse) = moment.try_inverse() else {
            return false;
        };
        let norm = moment.abs().max() * inverse.abs().max();
        if !norm.is_finite() || norm > 1e10 {
            return false;
        }
        let e0 = inverse.row(0).transpose();
        for (a, (p, w)) in row.iter_mut().zip(basis.iter()) {
            *a = w * e0.dot(p);
        }
        true
    }
}

/// The wall row r is mirrored across, given which walls are Dirichlet for this field.
pub(super) fn choose_side(
    points: &MaterialPoints,
    r: usize,
    is_dirichlet: impl Fn(WallSide) -> bool,
) -> WallSide {
    let placement = points.walls[r];
    let x = points.position[points.n_fluid + r];
    placement
        .walls()
        .map(|side| (is_dirichlet(side), -points.distance_inside(side, x), side))
        .fold(None, |best: Option<(bool, f64, WallSide)>, c| match best {
            Some(b) if (b.0, b.1) >= (c.0, c.1) => Some(b),
            _ => Some(c),
        })
        .map(|c| c.2)
        .expect("a fictitious point lies behind at least one wall")
}
