//! Temperature of the fictitious points (spec §5.8, Eqs. 117–118).
//!
//! Each fictitious point i reads the temperature T^_i at its mirror image (the stencil of
//! `kernels::walls`) and takes T_i = s_i T^_i + c_i:
//!
//! * behind a Dirichlet wall at T_w: s = -1, c = 2 T_w (the odd reflection, Eq. 117);
//! * behind an insulated wall: s = 1, c = 0 (the even reflection, Eq. 118).
//!
//! With the `linear` and `mirror` stencils a corner point is mirrored across one wall: a
//! Dirichlet wall over an insulated one ("Dirichlet dominates"), otherwise the wall it lies
//! farther behind. With `quadratic` it stands for its image across both walls, diagonally
//! opposite inside the box, and takes the mean of the two walls' rules applied in either order:
//! the reflection odd across a Dirichlet wall and even across an insulated one, so that the
//! extension stays smooth around the corner; two Dirichlet walls give s = 1, c = 0.
//!
//! Since T_i is affine in the fluid temperatures, the rule is also given as coefficients
//! ([`TemperatureWalls::affine`]) for the implicit conduction step.

use super::{choose_side, Mirror, WallStencil};
use crate::kernels::neighbours::NeighbourList;
use crate::kernels::points::MaterialPoints;
use crate::scene::{WallExtrapolation, WallSide, Walls};
use rayon::prelude::*;

/// The reflection of one fictitious point: T_i = sign T^_i + offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reflection {
    pub sign: f64,
    pub offset: f64,
    /// Whether a Dirichlet wall sets it (the heat it exchanges enters the energy balance).
    pub dirichlet: bool,
}

impl Reflection {
    fn of(temperature: Option<f64>) -> Reflection {
        match temperature {
            Some(t) => Reflection {
                sign: -1.0,
                offset: 2.0 * t,
                dirichlet: true,
            },
            None => Reflection {
                sign: 1.0,
                offset: 0.0,
                dirichlet: false,
            },
        }
    }

    /// The mean of a then b and b then a; exact for two rules of which at most one is Dirichlet.
    fn corner(a: Option<f64>, b: Option<f64>) -> Reflection {
        match (a, b) {
            (Some(t), None) | (None, Some(t)) => Reflection::of(Some(t)),
            (None, None) => Reflection::of(None),
            (Some(_), Some(_)) => Reflection {
                sign: 1.0,
                offset: 0.0,
                dirichlet: true,
            },
        }
    }
}

/// The temperature boundary condition of every fictitious point.
#[derive(Debug, Clone)]
pub struct TemperatureWalls {
    rules: Vec<Reflection>,
    /// The Dirichlet value of the wall of each row (for rows no fluid member reaches).
    wall_value: Vec<Option<f64>>,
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
        let mut rules = Vec::with_capacity(points.n_wall());
        let mut wall_value = Vec::with_capacity(points.n_wall());
        let mut mirrors = Vec::with_capacity(points.n_wall());
        for r in 0..points.n_wall() {
            let side = choose_side(points, r, |s| dirichlet(s).is_some());
            let placement = points.walls[r];
            let other = placement.walls().find(|&s| s != side);
            wall_value.push(dirichlet(side));
            match other {
                Some(other) if extrapolation == WallExtrapolation::Quadratic => {
                    mirrors.push(Mirror::Corner(side, other));
                    rules.push(Reflection::corner(dirichlet(side), dirichlet(other)));
                }
                _ => {
                    mirrors.push(Mirror::Wall(side));
                    rules.push(Reflection::of(dirichlet(side)));
                }
            }
        }
        TemperatureWalls {
            rules,
            wall_value,
            stencil: WallStencil::build(points, neighbours, &mirrors, extrapolation),
            mirrors,
            extrapolation,
        }
    }

    /// Rebuild the stencil after the fluid points moved.
    pub fn rebuild(&mut self, points: &MaterialPoints, neighbours: &NeighbourList) {
        self.stencil = WallStencil::build(points, neighbours, &self.mirrors, self.extrapolation);
    }

    /// Whether fictitious row `r` carries a temperature set by a Dirichlet wall.
    pub fn is_dirichlet(&self, r: usize) -> bool {
        self.rules[r].dirichlet
    }

    /// The phase each fictitious row stands for (found at its mirror image).
    pub fn mirror_phase(&self) -> &[u8] {
        &self.stencil.mirror_phase
    }

    /// Row `r` as T_r = sign sum_j a_j T_j + offset over its members j (the coefficients aligned
    /// with `neighbours.of(r)`); None for a row that no fluid member reaches (it is in no
    /// fluid family).
    pub fn affine(&self, neighbours: &NeighbourList, r: usize) -> Option<(Reflection, &[f64])> {
        Some((self.rules[r], self.stencil.row(neighbours, r)?))
    }

    /// Fill the temperatures of the fictitious points (`temperature[n_fluid..]`).
    pub fn apply(&self, neighbours: &NeighbourList, temperature: &mut [f64], n_fluid: usize) {
        let (fluid, wall) = temperature.split_at_mut(n_fluid);
        let fluid: &[f64] = fluid;
        wall.par_iter_mut().enumerate().for_each(|(r, t)| {
            let rule = self.rules[r];
            *t = match (self.stencil.value(neighbours, fluid, r), self.wall_value[r]) {
                (Some(inside), _) => rule.sign * inside + rule.offset,
                (None, Some(wall)) => wall,
                (None, None) => *t,
            };
        });
    }
}
