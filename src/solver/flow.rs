//! State of the flow inside the step: density, velocity, pressure, the one acceleration array
//! all forces add into, wall values, surface tension, MLS smoothing, blow-up checks.
//!
//! MLS smoothing (spec §5.12) leaves the density of the interface band (points with a nonzero
//! colour gradient) as it is: there the density carries the pressure gradient that balances the
//! surface force, and smoothing it every `mls_every` steps knocked that balance over. Measured on
//! the spec §6.1 square droplet: smoothing the band's density made the run fail at t = 0.636 s
//! (and at 0.737 s with the density alone smoothed), keeping it runs to 1.0 s with a maximum
//! density deviation of 1.3 % (1.8 % without any smoothing).

use super::{Fields, Timings};
use crate::effects::flow::FlowModel;
use crate::effects::surface_tension::{Colour, Interface, InterfaceInput};
use crate::effects::wetting::TripleLine;
use crate::mls::MlsSmoother;
use crate::neighbours::NeighbourList;
use crate::operators::Operators;
use crate::points::MaterialPoints;
use crate::scene::{ColourDifference, CurvatureCorrection, NormalEstimate, Scene};
use crate::wall_bc::FlowWalls;
use crate::Vec2;
use rayon::prelude::*;
use std::time::Instant;

/// Surface tension with a constant coefficient.
struct SurfaceState {
    interface: Interface,
    colour: Colour,
    normal_estimate: NormalEstimate,
    correction: CurvatureCorrection,
    /// gamma of every fluid point.
    gamma: Vec<f64>,
    /// The normals the curvature and the force use.
    normals: Vec<Vec2>,
    /// Surface force per unit volume of every fluid point.
    force: Vec<Vec2>,
    /// The contact-angle correction of the normals, with wetting.
    triple_line: Option<TripleLine>,
}

pub(super) struct FlowState {
    model: FlowModel,
    pub(super) walls: FlowWalls,
    body: Vec2,
    density_rate: Vec<f64>,
    acceleration: Vec<Vec2>,
    surface: Option<SurfaceState>,
    mls: MlsSmoother,
    pub(super) shift_scratch: Vec<Vec2>,
    /// Densities of the interface band, kept through the MLS smoothing.
    band_scratch: Vec<(usize, f64)>,
    pub(super) initial_mass: f64,
}

/// Largest norm in a slice of vectors.
pub(super) fn max_speed(v: &[Vec2]) -> f64 {
    v.par_iter().map(|v| v.norm()).reduce(|| 0.0, f64::max)
}

impl FlowState {
    /// Allocates density, pressure and velocity with the initial state: the scene's initial
    /// velocity, and rest density, or with gravity along y the hydrostatic density of each
    /// lattice column (integrated from the top down, so that the run starts in balance).
    pub(super) fn new(
        scene: &Scene,
        model: FlowModel,
        body: Vec2,
        points: &MaterialPoints,
        walls_nbrs: &NeighbourList,
        fields: &mut Fields,
    ) -> FlowState {
        let n = points.n_fluid;
        let mut rest: Vec<f64> = (0..points.len())
            .map(|i| {
                if i < n {
                    model.rest_density[points.phase[i] as usize]
                } else {
                    0.0
                }
            })
            .collect();
        if body.x == 0.0 && body.y != 0.0 {
            hydrostatic_density(scene, &model, points, body.y, &mut rest);
        }
        let v0 = Vec2::new(scene.initial.velocity[0], scene.initial.velocity[1]);
        fields.velocity = Some(
            (0..points.len())
                .map(|i| if i < n { v0 } else { Vec2::zeros() })
                .collect(),
        );
        fields.pressure = Some(vec![model.background_pressure; points.len()]);
        fields.density = Some(rest);
        let surface = scene.effects.surface_tension.as_ref().map(|st| {
            fields.normal = Some(vec![Vec2::zeros(); points.len()]);
            fields.curvature = Some(vec![0.0; points.len()]);
            fields.surface_force = Some(vec![Vec2::zeros(); points.len()]);
            if scene.effects.wetting.is_some() {
                fields.raw_normal = Some(vec![Vec2::zeros(); points.len()]);
                fields.wall_normal = Some(vec![Vec2::zeros(); points.len()]);
            }
            SurfaceState {
                interface: Interface::default(),
                colour: match st.colour {
                    ColourDifference::Plain => Colour::Plain,
                    ColourDifference::DensityWeighted => Colour::DensityWeighted,
                },
                normal_estimate: st.normals,
                correction: st.curvature,
                gamma: vec![st.coefficient; n],
                normals: vec![Vec2::zeros(); n],
                force: vec![Vec2::zeros(); n],
                triple_line: scene.effects.wetting.as_ref().map(TripleLine::new),
            }
        });
        FlowState {
            walls: FlowWalls::new(
                points,
                &scene.walls,
                walls_nbrs,
                scene.numerics.wall_extrapolation,
                scene.fluids.len(),
            ),
            initial_mass: points.mass[..n].iter().sum(),
            model,
            body,
            density_rate: vec![0.0; n],
            acceleration: vec![Vec2::zeros(); n],
            surface,
            mls: MlsSmoother::default(),
            shift_scratch: Vec::new(),
            band_scratch: Vec::new(),
        }
    }

    /// Velocity, pressure and density of the fictitious points.
    pub(super) fn boundary_values(
        &mut self,
        points: &MaterialPoints,
        walls_nbrs: &NeighbourList,
        fields: &mut Fields,
    ) {
        let n = points.n_fluid;
        let velocity = fields.velocity.as_mut().expect("flow allocates velocity");
        self.walls.apply_velocity(walls_nbrs, velocity, n);
        let density = fields.density.as_mut().expect("flow allocates density");
        self.walls.apply_zero_gradient(walls_nbrs, density, n);
        let pressure = fields.pressure.as_mut().expect("flow allocates pressure");
        self.walls
            .apply_pressure(points, walls_nbrs, &density[..n], self.body, pressure);
    }

    /// drho/dt at step n (Eq. 95).
    pub(super) fn continuity(&mut self, neighbours: &NeighbourList, operators: &Operators, fields: &Fields) {
        let velocity = fields.velocity.as_ref().expect("flow allocates velocity");
        let density = fields.density.as_ref().expect("flow allocates density");
        self.model
            .continuity(neighbours, operators, velocity, density, &mut self.density_rate);
    }

    /// v* = v + dt/2 a; x += dt v*.
    pub(super) fn half_kick_and_drift(&self, dt: f64, points: &mut MaterialPoints, fields: &mut Fields) {
        let n = points.n_fluid;
        let periodicity = points.periodicity;
        let velocity = fields.velocity.as_mut().expect("flow allocates velocity");
        velocity[..n]
            .par_iter_mut()
            .zip(points.position[..n].par_iter_mut())
            .zip(self.acceleration.par_iter())
            .for_each(|((v, x), a)| {
                *v += 0.5 * dt * a;
                *x = periodicity.wrap(*x + dt * *v);
            });
    }

    /// V = m / rho of the fluid points.
    pub(super) fn sync_volumes(&self, points: &mut MaterialPoints, fields: &Fields) {
        let n = points.n_fluid;
        let density = fields.density.as_ref().expect("flow allocates density");
        for ((v, m), rho) in points.volume[..n]
            .iter_mut()
            .zip(&points.mass[..n])
            .zip(&density[..n])
        {
            *v = m / rho;
        }
    }

    /// rho += dt drho/dt; V = m / rho.
    pub(super) fn update_density(&self, dt: f64, points: &mut MaterialPoints, fields: &mut Fields) {
        let n = points.n_fluid;
        let density = fields.density.as_mut().expect("flow allocates density");
        density[..n]
            .par_iter_mut()
            .zip(points.volume[..n].par_iter_mut())
            .zip(points.mass[..n].par_iter().zip(self.density_rate.par_iter()))
            .for_each(|((rho, v), (m, rate))| {
                *rho += dt * rate;
                *v = m / *rho;
            });
    }

    /// p from rho (Eq. 96).
    pub(super) fn equation_of_state(&self, points: &MaterialPoints, fields: &mut Fields) {
        let density = fields.density.as_ref().expect("flow allocates density");
        let pressure = fields.pressure.as_mut().expect("flow allocates pressure");
        self.model
            .equation_of_state(points, &density[..points.n_fluid], pressure);
    }

    /// Every force into the one acceleration array.
    pub(super) fn forces(
        &mut self,
        points: &MaterialPoints,
        neighbours: &NeighbourList,
        operators: &Operators,
        fields: &Fields,
        timings: &mut Timings,
    ) {
        let start = Instant::now();
        let velocity = fields.velocity.as_ref().expect("flow allocates velocity");
        let pressure = fields.pressure.as_ref().expect("flow allocates pressure");
        let density = &fields.density.as_ref().expect("flow allocates density")[..points.n_fluid];
        self.model.acceleration(
            points,
            neighbours,
            operators,
            velocity,
            pressure,
            self.walls.phase_pressure(),
            density,
            self.body,
            &mut self.acceleration,
        );
        let computed = Instant::now();
        timings.flow += computed - start;
        if let Some(surface) = self.surface.as_mut() {
            let input = InterfaceInput {
                points,
                density,
                neighbours,
                operators,
                colour: surface.colour,
                normals: surface.normal_estimate,
                correction: surface.correction,
            };
            surface.interface.detect(&input);
            surface.normals.copy_from_slice(&surface.interface.normal);
            if let Some(triple_line) = surface.triple_line.as_mut() {
                triple_line.detect_walls(points, neighbours, operators);
                let plain = &surface.interface.plain;
                triple_line.correct(&points.phase, |i| plain[i] != Vec2::zeros(), &mut surface.normals);
            }
            surface.interface.curvature_from(&input, &surface.normals);
            surface.force.iter_mut().for_each(|f| *f = Vec2::zeros());
            surface
                .interface
                .add_normal_force(&surface.gamma, &surface.normals, &mut surface.force);
            self.acceleration
                .par_iter_mut()
                .zip(surface.force.par_iter().zip(density.par_iter()))
                .for_each(|(a, (f, rho))| *a += f / *rho);
            timings.surface_tension += computed.elapsed();
        }
    }

    /// v = v* + dt/2 a, and the wall velocities for the next step.
    pub(super) fn second_half_kick(
        &self,
        dt: f64,
        points: &MaterialPoints,
        walls_nbrs: &NeighbourList,
        fields: &mut Fields,
    ) {
        let n = points.n_fluid;
        let velocity = fields.velocity.as_mut().expect("flow allocates velocity");
        velocity[..n]
            .par_iter_mut()
            .zip(self.acceleration.par_iter())
            .for_each(|(v, a)| *v += 0.5 * dt * a);
        self.walls.apply_velocity(walls_nbrs, velocity, n);
    }

    /// Linear MLS smoothing of density (but for the interface band) and velocity, then p from the
    /// EOS and the wall values.
    pub(super) fn smooth(
        &mut self,
        points: &MaterialPoints,
        neighbours: &NeighbourList,
        walls_nbrs: &NeighbourList,
        fields: &mut Fields,
    ) {
        self.mls.rebuild(points, neighbours);
        let density = fields.density.as_mut().expect("flow allocates density");
        self.band_scratch.clear();
        if let Some(surface) = &self.surface {
            let band = surface
                .interface
                .delta
                .iter()
                .enumerate()
                .filter(|(_, d)| **d > 0.0);
            self.band_scratch.extend(band.map(|(i, _)| (i, density[i])));
        }
        self.mls.smooth(neighbours, density);
        for &(i, rho) in &self.band_scratch {
            density[i] = rho;
        }
        self.mls.smooth(
            neighbours,
            fields.velocity.as_mut().expect("flow allocates velocity"),
        );
        self.equation_of_state(points, fields);
        self.boundary_values(points, walls_nbrs, fields);
    }

    /// Copy the interface quantities into the output fields.
    pub(super) fn fill_outputs(&self, n: usize, fields: &mut Fields) {
        let Some(surface) = &self.surface else {
            return;
        };
        if let Some(normal) = fields.normal.as_mut() {
            normal[..n].copy_from_slice(&surface.normals);
        }
        if let Some(curvature) = fields.curvature.as_mut() {
            curvature[..n].copy_from_slice(&surface.interface.curvature);
        }
        if let Some(force) = fields.surface_force.as_mut() {
            force[..n].copy_from_slice(&surface.force);
        }
        if let Some(triple_line) = &surface.triple_line {
            if let Some(raw) = fields.raw_normal.as_mut() {
                raw[..n].copy_from_slice(&surface.interface.normal);
            }
            if let Some(wall) = fields.wall_normal.as_mut() {
                wall[..n].copy_from_slice(&triple_line.wall_normal);
            }
        }
    }

    /// A non-finite value, a density off by more than 50 %, a speed above the largest sound
    /// speed or a fluid point more than one spacing outside the box: (field, point, value).
    pub(super) fn check(
        &self,
        points: &MaterialPoints,
        fields: &Fields,
    ) -> Option<(&'static str, usize, f64)> {
        let n = points.n_fluid;
        let density = fields.density.as_ref()?;
        let velocity = fields.velocity.as_ref()?;
        let c_max = self.model.max_sound_speed();
        let [lx, ly] = points.size;
        let margin = points.spacing;
        (0..n).into_par_iter().find_map_any(|i| {
            let rho0 = self.model.rest_density[points.phase[i] as usize];
            let deviation = density[i] / rho0 - 1.0;
            let speed = velocity[i].norm();
            let x = points.position[i];
            if !deviation.is_finite() || deviation.abs() > 0.5 {
                Some(("density deviation", i, deviation))
            } else if !speed.is_finite() || speed > c_max {
                Some(("speed", i, speed))
            } else if !(x.x >= -margin && x.x <= lx + margin && x.y >= -margin && x.y <= ly + margin) {
                Some((
                    "distance outside the box",
                    i,
                    (x.x.min(x.y)).min(lx - x.x).min(ly - x.y),
                ))
            } else {
                None
            }
        })
    }
}

/// rho = rho0 + (p - p0) / c0^2 with p the hydrostatic pressure of each lattice column (points
/// still on their initial lattice, fluid points stored row by row), zero at the free end.
fn hydrostatic_density(
    scene: &Scene,
    model: &FlowModel,
    points: &MaterialPoints,
    gy: f64,
    density: &mut [f64],
) {
    let [nx, ny] = scene.lattice_counts();
    let dx = points.spacing;
    let rows: Vec<usize> = if gy < 0.0 {
        (0..ny).rev().collect()
    } else {
        (0..ny).collect()
    };
    for i in 0..nx {
        let mut above = 0.0;
        for &j in &rows {
            let k = j * nx + i;
            let phase = points.phase[k] as usize;
            let rho0 = model.rest_density[phase];
            let p = gy.abs() * (above + 0.5 * rho0 * dx);
            above += rho0 * dx;
            density[k] = rho0 + p / model.sound_speed[phase].powi(2);
        }
    }
}
