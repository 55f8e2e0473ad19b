//! Velocity and pressure of the fictitious points (spec §5.8, Eqs. 113–116).
//!
//! Velocity: no-slip v_i = 2 v_wall - v^_i; free slip mirrors the normal component,
//! v_i = v^_i - 2 (v^_i . n) n; Navier slip u_t = L du_t/dn (Navier 1823) gives the tangential
//! velocity v^_t (L - d) / (L + d) at a point d behind the wall, the normal one mirrored.
//! A corner point stands for its image across both walls and takes both walls' rules in turn,
//! v_i = R_a(R_b(v^_i)), a the wall that dominates (no-slip).
//!
//! Pressure (Eq. 116 with Adami's body-force term): p_i = p^_i + b . sum_j a_ij rho_j (x_i - x_j).
//! With several fluids each fictitious point carries one pressure per fluid k, from the stencil
//! of the members of fluid k alone, limited to the range of their pressures where the family
//! also holds other fluids; a fluid point of fluid k reads p_i^(k). The momentum equation takes
//! its own ghost pressure per bond (`effects::flow`); these values serve the outputs and the
//! wall tests. Why: `docs/method/walls.md`.

use super::contact_line::{ContactLineSlip, SlipBand};
use super::{choose_side, Mirror, WallStencil};
use crate::kernels::neighbours::NeighbourList;
use crate::kernels::points::inward_normal;
use crate::kernels::points::MaterialPoints;
use crate::scene::{WallExtrapolation, WallSide, WallVelocity, Walls};
use crate::Vec2;
use rayon::prelude::*;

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

    /// The linear part L of `reflect`: reflect(v) = L v + reflect(0).
    fn linear(self) -> nalgebra::Matrix2<f64> {
        let identity = nalgebra::Matrix2::identity();
        match self {
            VelocityRule::NoSlip(_) => -identity,
            VelocityRule::FreeSlip(n) => identity - 2.0 * n * n.transpose(),
            VelocityRule::Navier(n, factor) => {
                let normal = n * n.transpose();
                (identity - normal) * factor - normal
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

/// Velocity and pressure boundary conditions of every fictitious point (Eqs. 113–116).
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
    /// Navier slip near the contact lines of no-slip wetting walls (`contact_line`), the rule
    /// each row takes in a band and whether it is in one now.
    contact_line: Option<ContactLineSlip>,
    band_rules: Vec<Option<VelocityRule>>,
    slipping: Vec<bool>,
}

impl FlowWalls {
    pub fn new(
        points: &MaterialPoints,
        walls: &Walls,
        neighbours: &NeighbourList,
        extrapolation: WallExtrapolation,
        fluids: usize,
        slip: Option<&SlipBand>,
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
                match placement.walls().find(|&other| other != side) {
                    Some(other) => Mirror::Corner(side, other),
                    None => Mirror::Wall(side),
                }
            })
            .collect();
        let rules: Vec<(VelocityRule, Option<VelocityRule>)> = mirrors
            .iter()
            .enumerate()
            .map(|(r, mirror)| match *mirror {
                Mirror::Wall(side) => (rule(side, r), None),
                Mirror::Corner(side, other) => (rule(side, r), Some(rule(other, r))),
            })
            .collect();
        let slipping_sides: Vec<WallSide> = slip
            .filter(|w| w.band > 0.0)
            .map(|w| {
                w.walls
                    .iter()
                    .copied()
                    .filter(|&s| walls.get(s).velocity == WallVelocity::NoSlip)
                    .collect()
            })
            .unwrap_or_default();
        let band_rules: Vec<Option<VelocityRule>> = sides
            .iter()
            .enumerate()
            .map(|(r, &side)| {
                let length = slip?.slip_length;
                slipping_sides.contains(&side).then(|| {
                    let behind = -points.distance_inside(side, points.position[points.n_fluid + r]);
                    VelocityRule::Navier(inward_normal(side), (length - behind) / (length + behind))
                })
            })
            .collect();
        let contact_line = slip
            .filter(|_| !slipping_sides.is_empty())
            .map(|w| ContactLineSlip::new(w.liquid, w.band, slipping_sides));
        let mut walls = FlowWalls {
            slipping: vec![false; rules.len()],
            band_rules,
            contact_line,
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

    /// Find the contact lines of the slipping walls at the current positions and the rows in
    /// their bands.
    pub fn locate_contact_lines(&mut self, points: &MaterialPoints) {
        let Some(contact_line) = self.contact_line.as_mut() else {
            return;
        };
        contact_line.locate(points);
        let contact_line = &*contact_line;
        let (sides, band_rules) = (&self.sides, &self.band_rules);
        self.slipping.par_iter_mut().enumerate().for_each(|(r, slips)| {
            *slips = band_rules[r].is_some()
                && contact_line.slips(points, sides[r], points.position[points.n_fluid + r]);
        });
    }

    /// Whether each fictitious row slips now (in a band around a contact line).
    pub fn slipping(&self) -> &[bool] {
        &self.slipping
    }

    /// Fill the velocities of the fictitious points (`velocity[n_fluid..]`).
    pub fn apply_velocity(&self, neighbours: &NeighbourList, velocity: &mut [Vec2], n_fluid: usize) {
        let (fluid, wall) = velocity.split_at_mut(n_fluid);
        let fluid: &[Vec2] = fluid;
        wall.par_iter_mut().enumerate().for_each(|(r, v)| {
            let (mut outer, inner) = self.rules[r];
            if self.slipping[r] {
                outer = self.band_rules[r].expect("a slipping row has a band rule");
            }
            *v = match self.stencil.value(neighbours, fluid, r) {
                Some(inside) => outer.reflect(inner.map_or(inside, |rule| rule.reflect(inside))),
                None => outer.unreached(),
            };
        });
    }

    /// The transpose of `apply_velocity`'s dependence on the fluid velocities: with
    /// v_r = L_r sum_q a_rq v_q + c_r, adds sum_r a_rq L_r^T f_r to `out[q]` for the per-row
    /// vectors `rows` (an unreached row depends on no fluid velocity).
    pub fn add_transposed_velocity(&self, neighbours: &NeighbourList, rows: &[Vec2], out: &mut [Vec2]) {
        for (r, f) in rows.iter().enumerate() {
            let Some(row) = self.stencil.row(neighbours, r) else {
                continue;
            };
            let (mut outer, inner) = self.rules[r];
            if self.slipping[r] {
                outer = self.band_rules[r].expect("a slipping row has a band rule");
            }
            let linear = outer.linear() * inner.map_or(nalgebra::Matrix2::identity(), VelocityRule::linear);
            let reflected = linear.transpose() * f;
            for (&a, &q) in row.iter().zip(neighbours.of(r)) {
                out[q as usize] += reflected * a;
            }
        }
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
            let hydrostatic: f64 = stencil
                .row(neighbours, r)
                .expect("a reached row")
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
