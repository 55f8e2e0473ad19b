//! Fictitious-point values from the boundary conditions (spec §5.8, Eqs. 113–118; Adami, Hu &
//! Adams 2012; mirror points after Marrone et al. 2011).
//!
//! Every fictitious point i reads its fluid family members j through a stencil a_ij,
//! phi^_i = sum_j a_ij phi_j, and the boundary condition then sets
//!
//! * Dirichlet value phi_w (Eqs. 113/117): phi_i = 2 phi_w - phi^_i;
//! * zero flux (insulated, Eq. 118): phi_i = phi^_i.
//!
//! Two stencils (`numerics.wall_extrapolation`):
//!
//! * `mirror`, Eqs. 114–115 as printed: the normalised weights a_ij = W_ij / sum_j W_ij of the
//!   truncated Gaussian W(r) = exp(-(r/h)^2) - exp(-(R/h)^2), r <= R, h = delta/3. phi^ is then a
//!   smoothed value somewhere in front of the wall, not at the mirror image of i, so the
//!   boundary value is only approximate (first order).
//! * `linear` (default): a_ij from a weighted linear least-squares fit of the members,
//!   evaluated at the mirror image x_m of i across its wall, so that phi^_i = phi(x_m) for every
//!   linear field. The fit weights exp(-(|x_j - x_m| / h)^2) are centred on the mirror image, so
//!   that the members next to x_m dominate (for the first layer x_m is a lattice site) and the
//!   fit of the outer layers, whose members all lie 3 to 4 dx away from i, stays well conditioned.
//!   The fit uses only the members of the phase found at x_m (the phase of the member nearest to
//!   it), so that a field with a kink at a material interface meeting the wall is not smeared
//!   across it; it falls back to all members, then to the weighted average. Dirichlet values are then exact at the wall surface and insulated
//!   walls have an exactly zero normal difference between i and x_m. Rows whose members do not
//!   span a plane fall back to the `mirror` weights.
//!
//! Eq. 115 cuts at R = 3h = delta, which would leave the outermost fictitious layer, exactly delta
//! from the first fluid layer, with zero weight although it is a member of fluid families
//! (|xi| <= delta inclusive). So fictitious families reach R = `wall_family_radius` = delta + dx:
//! every fictitious point inside a fluid family gets a positive weight sum.
//!
//! Distances between points are minimum-image bonds (`points.periodicity`), so that the stencils
//! of the bottom and top layers of a box periodic in x reach across the seam; periodic sides
//! have no fictitious points, and a mirror image keeps the periodic coordinate of its point.
//!
//! Corner points lie behind two walls. For the temperature they follow a Dirichlet wall over an
//! insulated one (spec: "no-slip and Dirichlet dominate"), otherwise the wall they lie farther
//! behind (ties: the bottom or top wall), and are mirrored across that wall alone. For the flow a
//! corner point stands for its image across both walls, diagonally opposite inside the fluid, and
//! takes both walls' velocity rules in turn, v_i = R_a(R_b(v^_i)) with a the wall chosen as
//! above (no-slip dominates) and b the other one: the field continued across wall b, then
//! across wall a, as for any point behind one wall. Mirrored across wall a alone, its image would
//! lie behind wall b, where the fit of the fluid members extrapolates (and, for a slip wall b
//! meeting a no-slip wall a, stands for no rule of wall b at all). All rules here are diagonal in
//! the wall axes, so the order matters only for a moving wall, whose value then wins.
//!
//! Pressure with several fluids (`FlowWalls`): one value per fluid k,
//! p_i^(k) = sum_{j in fluid k} a^(k)_ij p_j, the stencil built from the members of fluid k alone,
//! limited to [min p_j, max p_j] over them where the family also holds other fluids; a fluid point
//! of fluid k reads p_i^(k). The plain stencil's row fitted from the members of its mirror phase
//! k is then the row of fluid k's stencil, and is copied from it instead of fitted twice.

use crate::neighbours::NeighbourList;
use crate::points::MaterialPoints;
use crate::scene::{WallExtrapolation, WallSide, WallVelocity, Walls};
use crate::Vec2;
use nalgebra::{Matrix3, Vector3};
use rayon::prelude::*;

/// Truncated Gaussian of Eq. 115 without its normalisation constant (it cancels), cut at
/// `cut` (Eq. 115: cut = 3h).
pub fn truncated_gaussian(r: f64, h: f64, cut: f64) -> f64 {
    if r > cut {
        0.0
    } else {
        (-(r / h).powi(2)).exp() - (-(cut / h).powi(2)).exp()
    }
}

/// Radius of the fictitious points' families: delta + dx (see the module notes).
pub fn wall_family_radius(points: &MaterialPoints) -> f64 {
    points.horizon + points.spacing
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
            .map_init(Vec::new, |basis, (r, row)| {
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
                let fitted = fit_at(xm, h, members, &bond, same_phase, row, basis);
                let _ = fitted || (restrict.is_none() && fit_at(xm, h, members, &bond, |_| true, row, basis));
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

/// Replace the weights `row` by the coefficients of a linear least-squares fit of the members,
/// weighted by a Gaussian of width `h` around `xm` and evaluated at `xm`; `bond(xm, j)` is the
/// bond from `xm` to member j; `basis` is scratch. Returns false (and leaves the weights) if the
/// members span no plane.
fn fit_at(
    xm: Vec2,
    h: f64,
    members: &[u32],
    bond: &impl Fn(Vec2, u32) -> Vec2,
    include: impl Fn(u32) -> bool,
    row: &mut [f64],
    basis: &mut Vec<(Vector3<f64>, f64)>,
) -> bool {
    // the basis [1, d] and the weight of each member, computed once
    basis.clear();
    basis.extend(members.iter().map(|&j| {
        let d = bond(xm, j) / h;
        let w = if include(j) {
            (-d.norm_squared()).exp()
        } else {
            0.0
        };
        (Vector3::new(1.0, d.x, d.y), w)
    }));
    let moment: Matrix3<f64> = basis.iter().map(|(p, w)| p * p.transpose() * *w).sum();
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

/// The wall row r is mirrored across, given which walls are Dirichlet for this field.
fn choose_side(points: &MaterialPoints, r: usize, is_dirichlet: impl Fn(WallSide) -> bool) -> WallSide {
    let placement = points.walls[r];
    let x = points.position[points.n_fluid + r];
    let candidates = [placement.y_side, placement.x_side];
    candidates
        .into_iter()
        .flatten()
        .map(|side| (is_dirichlet(side), -points.distance_inside(side, x), side))
        .fold(None, |best: Option<(bool, f64, WallSide)>, c| match best {
            Some(b) if (b.0, b.1) >= (c.0, c.1) => Some(b),
            _ => Some(c),
        })
        .map(|c| c.2)
        .expect("a fictitious point lies behind at least one wall")
}

/// The temperature boundary condition of every fictitious point.
#[derive(Debug, Clone)]
pub struct TemperatureWalls {
    /// Dirichlet value of each fictitious row (None: insulated).
    rules: Vec<Option<f64>>,
    mirrors: Vec<Mirror>,
    extrapolation: WallExtrapolation,
    stencil: WallStencil,
}

impl TemperatureWalls {
    pub fn new(
        points: &MaterialPoints,
        walls: &Walls,
        neighbours: &NeighbourList,
        extrapolation: WallExtrapolation,
    ) -> TemperatureWalls {
        let dirichlet = |side: WallSide| walls.dirichlet_temperature(side);
        let sides: Vec<WallSide> = (0..points.n_wall())
            .map(|r| choose_side(points, r, |s| dirichlet(s).is_some()))
            .collect();
        let mirrors: Vec<Mirror> = sides.iter().map(|&s| Mirror::Wall(s)).collect();
        TemperatureWalls {
            rules: sides.iter().map(|&s| dirichlet(s)).collect(),
            stencil: WallStencil::build(points, neighbours, &mirrors, extrapolation),
            mirrors,
            extrapolation,
        }
    }

    /// Rebuild the stencil after the fluid points moved.
    pub fn rebuild(&mut self, points: &MaterialPoints, neighbours: &NeighbourList) {
        self.stencil = WallStencil::build(points, neighbours, &self.mirrors, self.extrapolation);
    }

    /// Whether fictitious row `r` carries a Dirichlet temperature.
    pub fn is_dirichlet(&self, r: usize) -> bool {
        self.rules[r].is_some()
    }

    /// The phase each fictitious row stands for (found at its mirror image).
    pub fn mirror_phase(&self) -> &[u8] {
        &self.stencil.mirror_phase
    }

    /// Fill the temperatures of the fictitious points (`temperature[n_fluid..]`).
    pub fn apply(&self, neighbours: &NeighbourList, temperature: &mut [f64], n_fluid: usize) {
        let (fluid, wall) = temperature.split_at_mut(n_fluid);
        let fluid: &[f64] = fluid;
        wall.par_iter_mut().enumerate().for_each(|(r, t)| {
            let rule = self.rules[r];
            *t = match (self.stencil.value(neighbours, fluid, r), rule) {
                (Some(inside), Some(wall)) => 2.0 * wall - inside,
                (Some(inside), None) => inside,
                (None, Some(wall)) => wall,
                (None, None) => *t,
            };
        });
    }
}

/// The velocity rule of one fictitious point.
#[derive(Debug, Clone, Copy, PartialEq)]
enum VelocityRule {
    /// No-slip wall moving with this velocity (Eq. 113).
    NoSlip(Vec2),
    /// Zero normal velocity, free tangential velocity; the inward wall normal.
    FreeSlip(Vec2),
    /// Navier slip: the inward wall normal and the tangential factor (L - d) / (L + d) of a
    /// fictitious point d behind the wall, for the slip length L.
    Navier(Vec2, f64),
}

impl VelocityRule {
    /// The velocity behind the wall from the velocity `inside` at the mirror image.
    fn reflect(self, inside: Vec2) -> Vec2 {
        match self {
            VelocityRule::NoSlip(wall) => 2.0 * wall - inside,
            VelocityRule::FreeSlip(n) => inside - 2.0 * inside.dot(&n) * n,
            VelocityRule::Navier(n, factor) => {
                let normal = inside.dot(&n) * n;
                (inside - normal) * factor - normal
            }
        }
    }

    /// The velocity of a point no fluid member reaches.
    fn unreached(self) -> Vec2 {
        match self {
            VelocityRule::NoSlip(wall) => wall,
            VelocityRule::FreeSlip(_) | VelocityRule::Navier(..) => Vec2::zeros(),
        }
    }
}

/// Inward unit normal of wall `side`.
pub fn inward_normal(side: WallSide) -> Vec2 {
    match side {
        WallSide::Bottom => Vec2::new(0.0, 1.0),
        WallSide::Top => Vec2::new(0.0, -1.0),
        WallSide::Left => Vec2::new(1.0, 0.0),
        WallSide::Right => Vec2::new(-1.0, 0.0),
    }
}

/// Velocity and pressure boundary conditions of every fictitious point (Eqs. 113–116).
///
/// The pressure values below are those of the outputs and of the wall tests: the momentum
/// equation takes one ghost pressure per fluid-wall bond from the fluid point's own pressure
/// (`effects::flow`), because the values fitted at the fixed mirror images lie below a
/// compressed point that came closer to the wall than its lattice layer and pulled it in.
///
/// Velocity: no-slip v_i = 2 v_wall - v^_i; free-slip mirrors the normal component,
/// v_i = v^_i - 2 (v^_i . n) n; Navier slip u_t = L du_t/dn at the wall (Navier 1823; the
/// regularisation of a moving contact line, Huh & Scriven 1971) takes the tangential velocity
/// linear through v^_t at the mirror image, a distance d inside, and u_t(0) = L u_t'(0), which
/// at the fictitious point, d behind the wall, gives v_t (L - d) / (L + d) with the normal
/// component mirrored as for free slip (L = 0: no-slip; L -> infinity: free slip).
/// Pressure (Eq. 116 with Adami's body-force term, walls at rest):
/// p_i = p^_i + b . sum_j a_ij rho_j (x_i - x_j), which for the `linear` stencil is the
/// hydrostatic extrapolation p(x_m) + rho b . (x_i - x_m) from the mirror image.
///
/// With several fluids each fictitious point carries one pressure per fluid, p_i^(k), from the
/// stencil of the members of fluid k alone, and a fluid point of fluid k reads p_i^(k) (the
/// continuation of its own phase's pressure behind the wall). The pressure jump across an
/// interface is balanced by the surface force only over the fluid pairs the colour gradient
/// sums (fictitious points carry no colour, spec §5.8), so a fictitious point must not carry it:
/// with one pressure per point, a gas point next to the wall under a liquid foot read the
/// liquid's pressure at full weight, unbalanced (see `effects::flow`). Where the members of
/// fluid k are only part of the family (the interface meets the wall), the fit of fluid k is
/// one-sided and its extrapolation to the mirror image is not controlled (measured: -3 Pa from
/// gas members between 6 and 15 Pa), so p_i^(k) is limited to the range of those members'
/// pressures, as slope limiters do (no new extremum); the body-force term is added after.
#[derive(Debug, Clone)]
pub struct FlowWalls {
    /// The rule of the wall each row is mirrored across last and, in a corner, of the other.
    rules: Vec<(VelocityRule, Option<VelocityRule>)>,
    sides: Vec<WallSide>,
    mirrors: Vec<Mirror>,
    extrapolation: WallExtrapolation,
    stencil: WallStencil,
    /// One stencil per fluid, with more than one fluid.
    phase_stencils: Vec<WallStencil>,
    fluids: usize,
    /// p_r^(k) at `r * fluids + k` for fictitious row r and fluid k.
    phase_pressure: Vec<f64>,
}

impl FlowWalls {
    pub fn new(
        points: &MaterialPoints,
        walls: &Walls,
        neighbours: &NeighbourList,
        extrapolation: WallExtrapolation,
        fluids: usize,
    ) -> FlowWalls {
        let no_slip = |side: WallSide| {
            matches!(
                walls.get(side).velocity,
                WallVelocity::NoSlip | WallVelocity::Moving(_)
            )
        };
        let sides: Vec<WallSide> = (0..points.n_wall())
            .map(|r| choose_side(points, r, no_slip))
            .collect();
        let rule = |side: WallSide, r: usize| match walls.get(side).velocity {
            WallVelocity::NoSlip => VelocityRule::NoSlip(Vec2::zeros()),
            WallVelocity::Moving(v) => VelocityRule::NoSlip(Vec2::new(v[0], v[1])),
            WallVelocity::FreeSlip => VelocityRule::FreeSlip(inward_normal(side)),
            WallVelocity::NavierSlip(length) => {
                let behind = -points.distance_inside(side, points.position[points.n_fluid + r]);
                VelocityRule::Navier(inward_normal(side), (length - behind) / (length + behind))
            }
        };
        // a corner point stands for the image across both walls: the other wall's rule inside
        let mirrors: Vec<Mirror> = sides
            .iter()
            .enumerate()
            .map(|(r, &side)| {
                let placement = points.walls[r];
                match [placement.y_side, placement.x_side]
                    .into_iter()
                    .flatten()
                    .find(|&other| other != side)
                {
                    Some(other) => Mirror::Corner(side, other),
                    None => Mirror::Wall(side),
                }
            })
            .collect();
        let rules = mirrors
            .iter()
            .enumerate()
            .map(|(r, mirror)| match *mirror {
                Mirror::Wall(side) => (rule(side, r), None),
                Mirror::Corner(side, other) => (rule(side, r), Some(rule(other, r))),
            })
            .collect();
        let mut walls = FlowWalls {
            rules,
            stencil: WallStencil::default(),
            phase_stencils: Vec::new(),
            sides,
            mirrors,
            extrapolation,
            fluids,
            phase_pressure: vec![0.0; points.n_wall() * fluids],
        };
        walls.rebuild(points, neighbours);
        walls
    }

    /// Rebuild the stencils after the fluid points moved.
    pub fn rebuild(&mut self, points: &MaterialPoints, neighbours: &NeighbourList) {
        if self.fluids > 1 {
            self.phase_stencils = (0..self.fluids as u8)
                .map(|k| WallStencil::for_phase(points, neighbours, &self.mirrors, self.extrapolation, k))
                .collect();
            self.stencil = WallStencil::build_from_phases(
                points,
                neighbours,
                &self.mirrors,
                self.extrapolation,
                &self.phase_stencils,
            );
        } else {
            self.stencil = WallStencil::build(points, neighbours, &self.mirrors, self.extrapolation);
        }
    }

    /// Fill the velocities of the fictitious points (`velocity[n_fluid..]`).
    pub fn apply_velocity(&self, neighbours: &NeighbourList, velocity: &mut [Vec2], n_fluid: usize) {
        let (fluid, wall) = velocity.split_at_mut(n_fluid);
        let fluid: &[Vec2] = fluid;
        wall.par_iter_mut().enumerate().for_each(|(r, v)| {
            let (outer, inner) = self.rules[r];
            *v = match self.stencil.value(neighbours, fluid, r) {
                Some(inside) => outer.reflect(inner.map_or(inside, |rule| rule.reflect(inside))),
                None => outer.unreached(),
            };
        });
    }

    /// Fill the pressures of the fictitious points, per fluid ([`FlowWalls::phase_pressure`]) and
    /// for the outputs (`pressure[n_fluid..]`: that of the fluid found at the mirror image);
    /// `density` of the fluid points, `body` the body acceleration (zero without gravity).
    pub fn apply_pressure(
        &mut self,
        points: &MaterialPoints,
        neighbours: &NeighbourList,
        density: &[f64],
        body: Vec2,
        pressure: &mut [f64],
    ) {
        let n_fluid = points.n_fluid;
        let (fluid, wall) = pressure.split_at_mut(n_fluid);
        let fluid: &[f64] = fluid;
        let x = &points.position;
        let phase = &points.phase;
        let extrapolated = |stencil: &WallStencil, r: usize, own: Option<u8>| {
            let mut inside = stencil.value(neighbours, fluid, r)?;
            if let Some(k) = own {
                let members = neighbours.of(r).iter().map(|&j| j as usize);
                if members.clone().any(|j| phase[j] != k) {
                    let (low, high) = members
                        .filter(|&j| phase[j] == k)
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), j| {
                            (l.min(fluid[j]), h.max(fluid[j]))
                        });
                    inside = inside.clamp(low, high);
                }
            }
            if body == Vec2::zeros() {
                return Some(inside);
            }
            let xi = x[n_fluid + r];
            let hydrostatic: f64 = stencil.coefficients[neighbours.range(r)]
                .iter()
                .zip(neighbours.of(r))
                .map(|(&a, &j)| {
                    a * density[j as usize] * body.dot(&points.periodicity.bond(x[j as usize], xi))
                })
                .sum();
            Some(inside + hydrostatic)
        };
        let (stencil, phase_stencils) = (&self.stencil, &self.phase_stencils);
        self.phase_pressure
            .par_chunks_mut(self.fluids)
            .zip(wall.par_iter_mut())
            .enumerate()
            .for_each(|(r, (phases, p))| {
                if let Some(value) = extrapolated(stencil, r, None) {
                    *p = value;
                }
                if phase_stencils.is_empty() {
                    phases[0] = *p;
                    return;
                }
                for (k, out) in phases.iter_mut().enumerate() {
                    *out = extrapolated(&phase_stencils[k], r, Some(k as u8)).unwrap_or(*p);
                }
                *p = phases[stencil.mirror_phase[r] as usize];
            });
    }

    /// The wall each fictitious row is mirrored across (the one whose rule wins in a corner).
    pub fn sides(&self) -> &[WallSide] {
        &self.sides
    }

    /// What each fictitious row is mirrored across.
    pub fn mirrors(&self) -> &[Mirror] {
        &self.mirrors
    }

    /// The pressure of every fictitious row r as fluid k reads it, at `r * fluids + k`.
    pub fn phase_pressure(&self) -> &[f64] {
        &self.phase_pressure
    }
}

impl FlowWalls {
    /// Fill a field with zero normal gradient (the stencil value): the density of the
    /// fictitious points, which only the outputs and the pressure-sum weights read.
    pub fn apply_zero_gradient(&self, neighbours: &NeighbourList, values: &mut [f64], n_fluid: usize) {
        let (fluid, wall) = values.split_at_mut(n_fluid);
        let fluid: &[f64] = fluid;
        wall.par_iter_mut().enumerate().for_each(|(r, v)| {
            if let Some(inside) = self.stencil.value(neighbours, fluid, r) {
                *v = inside;
            }
        });
    }
}
