//! Material points and fictitious wall layers (spec §5.1, Eq. 86; §5.8).
//!
//! Fluid points sit at the cell centres of a uniform lattice of spacing dx covering the box
//! [0, Lx] x [0, Ly]; each carries a constant mass m_i = rho0_i dx^2 and a volume V_i = m_i / rho_i
//! (Eq. 86). Regions repaint the phase of the points inside them, in order. `wall_layers` layers
//! of fixed fictitious points, on the same lattice, wrap the box; they keep V = dx^2 and get their
//! values from the boundary conditions (Eqs. 113–118, see `kernels::walls`). With
//! `[initial] perturbation` every fluid point is then displaced by uniform draws in
//! [-a, a] dx per coordinate (a < 0.5: it stays in its own cell, so inside the box); its phase,
//! mass and volume are those of its lattice cell.
//!
//! Periodic directions (`domain.periodic`) have no wall layers: with periodic x there are only
//! bottom and top layers, spanning exactly the period 0 < x < Lx (no corners); with periodic x
//! and y there are no fictitious points at all. Bonds then follow [`MaterialPoints::periodicity`].
//!
//! Storage order: all fluid points first (row-major, y outer), then all wall points, so that a
//! point index `i < n_fluid` is fluid and `i >= n_fluid` is fictitious.

use crate::kernels::periodic::Periodicity;
use crate::scene::{Scene, WallSide};
use crate::{Vec2, VecN};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Point kind as written to the outputs.
pub const KIND_FLUID: u8 = 0;
/// Point kind of fictitious (wall) points.
pub const KIND_WALL: u8 = 1;

/// The fluid a lattice point at `x` gets: the last region containing it, else the first fluid.
pub fn painted_phase(scene: &Scene, x: Vec2) -> usize {
    scene
        .regions
        .iter()
        .rev()
        .find(|r| r.shape.contains([x.x, x.y]))
        .map_or(0, |r| r.fluid)
}

/// Number of lattice points each fluid gets (without building the points).
pub fn painted_counts(scene: &Scene) -> Vec<usize> {
    let dx = scene.domain.spacing;
    let [nx, ny] = scene.lattice_counts();
    let mut counts = vec![0; scene.fluids.len()];
    for j in 0..ny {
        for i in 0..nx {
            let x = Vec2::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
            counts[painted_phase(scene, x)] += 1;
        }
    }
    counts
}

/// Where a fictitious point lies relative to the box: beyond one wall, or beyond two or more
/// (edges and corners).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallPlacement<const D: usize = 2> {
    /// Along each axis, the wall the point lies beyond (left or right when beyond x = 0 or
    /// x = Lx, bottom or top when beyond y = 0 or y = Ly), None within the box's extent.
    pub side: [Option<WallSide>; D],
}

impl<const D: usize> WallPlacement<D> {
    /// The walls the point lies beyond, the last axis first (bottom or top before left or
    /// right in 2D): the order in which a corner is mirrored and its ties are broken.
    pub fn walls(&self) -> impl Iterator<Item = WallSide> {
        self.side.into_iter().rev().flatten()
    }
}

/// All material points of a scene, in D dimensions.
#[derive(Debug, Clone)]
pub struct MaterialPoints<const D: usize = 2> {
    pub position: Vec<VecN<D>>,
    /// `KIND_FLUID` or `KIND_WALL`.
    pub kind: Vec<u8>,
    /// Index into the scene's fluids (fictitious points carry 0; use `kind`).
    pub phase: Vec<u8>,
    /// Constant mass, kg (per unit depth in 2D, kg/m; 0 for fictitious points).
    pub mass: Vec<f64>,
    /// Current volume V_i = m_i / rho_i (an area in 2D); dx^D for fictitious points.
    pub volume: Vec<f64>,
    /// Number of fluid points (they come first).
    pub n_fluid: usize,
    /// Placement of each fictitious point, index `i - n_fluid`.
    pub walls: Vec<WallPlacement<D>>,
    /// Box size along each axis (m).
    pub size: [f64; D],
    /// Initial lattice spacing dx (m).
    pub spacing: f64,
    /// Horizon delta (m).
    pub horizon: f64,
    /// Minimum-image bonds in the periodic directions of the scene.
    pub periodicity: Periodicity<D>,
}

impl MaterialPoints<2> {
    /// Lay out the lattice, paint the regions and wrap the box in fictitious layers.
    pub fn from_scene(scene: &Scene) -> MaterialPoints {
        let dx = scene.domain.spacing;
        let [nx, ny] = scene.lattice_counts();
        let layers = scene.domain.wall_layers as i64;
        let [lx, ly] = scene.domain.periodic.map(|p| if p { 0 } else { layers });
        let (nx, ny) = (nx as i64, ny as i64);
        let fluid_count = (nx * ny) as usize;
        let wall_count = ((nx + 2 * lx) * (ny + 2 * ly)) as usize - fluid_count;
        let total = fluid_count + wall_count;

        let mut points = MaterialPoints {
            position: Vec::with_capacity(total),
            kind: Vec::with_capacity(total),
            phase: Vec::with_capacity(total),
            mass: Vec::with_capacity(total),
            volume: Vec::with_capacity(total),
            n_fluid: fluid_count,
            walls: Vec::with_capacity(wall_count),
            size: scene.domain.size,
            spacing: dx,
            horizon: scene.domain.horizon * dx,
            periodicity: Periodicity::new(scene.domain.size, scene.domain.periodic),
        };
        let centre = |i: i64, j: i64| Vec2::new((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);

        for j in 0..ny {
            for i in 0..nx {
                let x = centre(i, j);
                let phase = painted_phase(scene, x);
                let rho0 = scene.fluids[phase].density;
                points.position.push(x);
                points.kind.push(KIND_FLUID);
                points.phase.push(phase as u8);
                points.mass.push(rho0 * dx * dx);
                points.volume.push(dx * dx);
            }
        }
        if let Some(p) = scene.initial.perturbation {
            let mut rng = ChaCha8Rng::seed_from_u64(p.seed);
            let a = p.amplitude * dx;
            for x in &mut points.position {
                *x += Vec2::new(rng.random_range(-a..=a), rng.random_range(-a..=a));
            }
        }
        for j in -ly..ny + ly {
            for i in -lx..nx + lx {
                let x_side = if i < 0 {
                    Some(WallSide::Left)
                } else if i >= nx {
                    Some(WallSide::Right)
                } else {
                    None
                };
                let y_side = if j < 0 {
                    Some(WallSide::Bottom)
                } else if j >= ny {
                    Some(WallSide::Top)
                } else {
                    None
                };
                if x_side.is_none() && y_side.is_none() {
                    continue;
                }
                points.position.push(centre(i, j));
                points.kind.push(KIND_WALL);
                points.phase.push(0);
                points.mass.push(0.0);
                points.volume.push(dx * dx);
                points.walls.push(WallPlacement {
                    side: [x_side, y_side],
                });
            }
        }
        points
    }
}

impl<const D: usize> MaterialPoints<D> {
    pub fn len(&self) -> usize {
        self.position.len()
    }

    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    pub fn n_wall(&self) -> usize {
        self.len() - self.n_fluid
    }

    /// Number of fluid points of each phase.
    pub fn phase_counts(&self, fluids: usize) -> Vec<usize> {
        let mut counts = vec![0; fluids];
        for &p in &self.phase[..self.n_fluid] {
            counts[p as usize] += 1;
        }
        counts
    }

    /// Distance d0 = dx / 2 of the first lattice layer from a wall surface: the wall-gap pressure
    /// of `effects::flow` acts below it, and the shift never takes a point there (`shifting`).
    pub fn rest_gap(&self) -> f64 {
        0.5 * self.spacing
    }

    /// Whether side `side` is a wall (its axis is not periodic).
    pub fn has_wall(&self, side: WallSide) -> bool {
        self.periodicity.period[side.axis()].is_none()
    }

    /// Distance of `x` from the surface of wall `side`, positive on the fluid side.
    pub fn distance_inside(&self, side: WallSide, x: VecN<D>) -> f64 {
        let a = side.axis();
        if side.is_lower() {
            x[a]
        } else {
            self.size[a] - x[a]
        }
    }
}

/// Inward unit normal of wall `side` in D dimensions.
pub fn inward_normal<const D: usize>(side: WallSide) -> VecN<D> {
    let sign = if side.is_lower() { 1.0 } else { -1.0 };
    VecN::from_fn(|a, _| if a == side.axis() { sign } else { 0.0 })
}
