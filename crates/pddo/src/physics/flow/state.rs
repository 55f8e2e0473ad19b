//! State of the flow inside the step: density, velocity, pressure, the one acceleration array
//! all forces add into, wall values, MLS smoothing, blow-up checks.
//!
//! MLS smoothing (spec §5.12) leaves the density of the interface band (points with a nonzero
//! colour gradient) as it is: there the density carries the pressure gradient that balances the
//! surface force, and smoothing it every `mls_every` steps knocked that balance over. Measured on
//! the spec §6.1 square droplet: smoothing the band's density made the run fail at t = 0.636 s
//! (and at 0.737 s with the density alone smoothed), keeping it runs to 1.0 s with a maximum
//! density deviation of 1.3 % (1.8 % without any smoothing).

use crate::kernels::mls::MlsSmoother;
use crate::kernels::neighbours::NeighbourList;
use crate::kernels::operators::GradientOrder;
use crate::kernels::operators::Operators;
use crate::kernels::points::MaterialPoints;
use crate::kernels::shifting::{shift, ShiftScale};
use crate::kernels::walls::FlowWalls;
use crate::output::restart::{RestartField, RestartState};
use crate::physics::effect::{
    Diagnostics, Effect, Exchange, Geometry, MovingGeometry, Registration, Unhealthy,
};
use crate::physics::flow::adjoint::{self, AdjointInput};
use crate::physics::flow::{self, AccelerationInput, FlowModel, WallJump};
use crate::physics::flow::{ACCELERATION, DENSITY, PRESSURE, VELOCITY};
use crate::physics::Fields;
use crate::scene::{PressureGradient, Scene, ShiftingSpeed};
use crate::Vec2;
use rayon::prelude::*;

/// Flow in the registry: on with `[effects.flow]`; the acoustic and viscous limits of
/// Eqs. 123–124 at the current largest speed.
pub const REGISTRATION: Registration = Registration {
    name: super::EFFECT,
    section: Some(super::section::SECTION),
    terms: flow::terms,
    dt_limits: |input| {
        input.flow.map_or(Vec::new(), |model| {
            let (scene, speed) = (input.scene, input.max_speed);
            model
                .dt_limits(scene.domain.spacing, scene.numerics.cfl, speed)
                .to_vec()
        })
    },
    operators: |scene, request| {
        if super::Flow::of(scene).is_some() {
            request.laplacian = true;
            request.gradient = Some(if scene.numerics.second_order_gradient {
                GradientOrder::Second
            } else {
                GradientOrder::First
            });
        }
    },
    build: |b| {
        let model = b.flow?.clone();
        let g = b.geometry;
        Some(Box::new(FlowState::new(
            g.scene,
            model,
            b.body,
            g.points,
            g.wall_neighbours,
            b.fields,
            b.exchange,
        )))
    },
    restart_fields: &[
        RestartField {
            name: "density",
            vector: false,
            positive: true,
        },
        RestartField {
            name: "velocity",
            vector: true,
            positive: false,
        },
        RestartField {
            name: "acceleration",
            vector: true,
            positive: false,
        },
    ],
    ..Registration::QUIET
};

pub(crate) struct FlowState {
    model: FlowModel,
    pub(crate) walls: FlowWalls,
    body: Vec2,
    density_rate: Vec<f64>,
    /// Scratch: same-phase density gradients of the density diffusion.
    density_gradient: Vec<Vec2>,
    mls: MlsSmoother,
    shift_scratch: Vec<Vec2>,
    /// Shifting (Eqs. 128–132) and its speed scale, and the MLS period in steps (0: never).
    shifting: f64,
    shifting_speed: ShiftingSpeed,
    mls_every: u64,
    /// Whether the MLS smoothing also smooths the velocity.
    mls_velocity: bool,
    pressure_gradient: PressureGradient,
    /// Zero pressures: the momentum loop's input where the adjoint form takes the pressure.
    no_pressure: Vec<f64>,
    /// Densities of the interface band, kept through the MLS smoothing.
    band_scratch: Vec<(usize, f64)>,
    initial_mass: f64,
}

/// Largest norm in a slice of vectors.
pub(crate) fn max_speed(v: &[Vec2]) -> f64 {
    v.par_iter().map(|v| v.norm()).reduce(|| 0.0, f64::max)
}

impl FlowState {
    /// Allocates density, pressure and velocity with the initial state: the scene's initial
    /// velocity, and rest density, or with gravity along y the hydrostatic density of each
    /// lattice column (integrated from the top down, so that the run starts in balance).
    pub(crate) fn new(
        scene: &Scene,
        model: FlowModel,
        body: Vec2,
        points: &MaterialPoints,
        walls_nbrs: &NeighbourList,
        fields: &mut Fields,
        exchange: &mut Exchange,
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
        fields.insert(
            VELOCITY,
            (0..points.len())
                .map(|i| if i < n { v0 } else { Vec2::zeros() })
                .collect(),
        );
        fields.insert(ACCELERATION, vec![Vec2::zeros(); points.len()]);
        fields.insert(DENSITY, rest);
        fields.insert(PRESSURE, vec![model.background_pressure; points.len()]);
        exchange.acceleration = vec![Vec2::zeros(); n];
        FlowState {
            walls: FlowWalls::new(
                points,
                &scene.walls,
                walls_nbrs,
                scene.numerics.wall_extrapolation,
                scene.fluids.len(),
                crate::physics::wetting::Wetting::of(&scene)
                    .map(|w| w.slip_band())
                    .as_ref(),
            ),
            initial_mass: points.mass[..n].iter().sum(),
            model,
            body,
            density_rate: vec![0.0; n],
            density_gradient: Vec::new(),
            mls: MlsSmoother::default(),
            shift_scratch: Vec::new(),
            shifting: scene.numerics.shifting,
            shifting_speed: scene.numerics.shifting_speed,
            mls_every: scene.numerics.mls_every as u64,
            mls_velocity: scene.numerics.mls_velocity,
            pressure_gradient: scene.numerics.pressure_gradient,
            no_pressure: Vec::new(),
            band_scratch: Vec::new(),
        }
    }

    /// Velocity, pressure and density of the fictitious points.
    fn wall_values(&mut self, points: &MaterialPoints, walls_nbrs: &NeighbourList, fields: &mut Fields) {
        let n = points.n_fluid;
        self.walls.locate_contact_lines(points);
        let velocity = fields.get_mut(VELOCITY).expect("flow allocates velocity");
        self.walls.apply_velocity(walls_nbrs, velocity, n);
        let [density, pressure] = fields
            .get_disjoint_mut([DENSITY, PRESSURE])
            .expect("flow allocates density and pressure");
        self.walls.apply_zero_gradient(walls_nbrs, density, n);
        self.walls
            .apply_pressure(points, walls_nbrs, &density[..n], self.body, pressure);
    }

    /// drho/dt at step n (Eq. 95).
    fn continuity(
        &mut self,
        points: &MaterialPoints,
        neighbours: &NeighbourList,
        operators: &Operators,
        fields: &Fields,
    ) {
        let velocity = fields.get(VELOCITY).expect("flow allocates velocity");
        let density = fields.get(DENSITY).expect("flow allocates density");
        let pressure = fields.get(PRESSURE).expect("flow allocates pressure");
        self.model.continuity(
            points,
            neighbours,
            operators,
            velocity,
            density,
            pressure,
            &mut self.density_gradient,
            &mut self.density_rate,
        );
    }

    /// v* = v + dt/2 a, with the wall velocities of v*.
    fn half_kick(
        &self,
        dt: f64,
        acceleration: &[Vec2],
        points: &MaterialPoints,
        walls_nbrs: &NeighbourList,
        fields: &mut Fields,
    ) {
        let n = points.n_fluid;
        let velocity = fields.get_mut(VELOCITY).expect("flow allocates velocity");
        velocity[..n]
            .par_iter_mut()
            .zip(acceleration.par_iter())
            .for_each(|(v, a)| *v += 0.5 * dt * a);
        self.walls.apply_velocity(walls_nbrs, velocity, n);
    }

    /// x += dt v*.
    fn drift_points(&self, dt: f64, points: &mut MaterialPoints, fields: &Fields) {
        let n = points.n_fluid;
        let periodicity = points.periodicity;
        let velocity = fields.get(VELOCITY).expect("flow allocates velocity");
        points.position[..n]
            .par_iter_mut()
            .zip(velocity[..n].par_iter())
            .for_each(|(x, v)| *x = periodicity.wrap(*x + dt * *v));
    }

    /// V = m / rho of the fluid points.
    fn sync_volumes(&self, points: &mut MaterialPoints, fields: &Fields) {
        let n = points.n_fluid;
        let density = fields.get(DENSITY).expect("flow allocates density");
        for ((v, m), rho) in points.volume[..n]
            .iter_mut()
            .zip(&points.mass[..n])
            .zip(&density[..n])
        {
            *v = m / rho;
        }
    }

    /// rho += dt drho/dt; V = m / rho. With the adjoint pressure form the densities are then
    /// scaled by one factor that keeps sum V as it was before the step: the fluid fills the
    /// rigid box, while the discrete continuity's wall bonds let sum V drift
    /// (`docs/method/flow.md`, "The adjoint pressure form").
    fn update_density(&self, dt: f64, points: &mut MaterialPoints, fields: &mut Fields) {
        let n = points.n_fluid;
        let density = fields.get_mut(DENSITY).expect("flow allocates density");
        let total_volume = (self.pressure_gradient == PressureGradient::Adjoint)
            .then(|| points.volume[..n].par_iter().sum::<f64>());
        density[..n]
            .par_iter_mut()
            .zip(points.volume[..n].par_iter_mut())
            .zip(points.mass[..n].par_iter().zip(self.density_rate.par_iter()))
            .for_each(|((rho, v), (m, rate))| {
                *rho += dt * rate;
                *v = m / *rho;
            });
        if let Some(reference) = total_volume {
            let factor = points.volume[..n].par_iter().sum::<f64>() / reference;
            density[..n]
                .par_iter_mut()
                .zip(points.volume[..n].par_iter_mut())
                .for_each(|(rho, v)| {
                    *rho *= factor;
                    *v /= factor;
                });
        }
    }

    /// p from rho (Eq. 96).
    fn equation_of_state(&self, points: &MaterialPoints, fields: &mut Fields) {
        let [density, pressure] = fields
            .get_disjoint_mut([DENSITY, PRESSURE])
            .expect("flow allocates density and pressure");
        self.model
            .equation_of_state(points, &density[..points.n_fluid], pressure);
    }

    /// Pressure, viscous and body forces into the one acceleration array (the interface forces
    /// are added after it, `physics/surface_tension/state.rs`), with the interface force the wall pressure
    /// condition reads.
    fn accelerations(&mut self, geometry: Geometry, fields: &Fields, exchange: &mut Exchange) {
        let points = geometry.points;
        let velocity = fields.get(VELOCITY).expect("flow allocates velocity");
        let pressure = fields.get(PRESSURE).expect("flow allocates pressure");
        let density = &fields.get(DENSITY).expect("flow allocates density")[..points.n_fluid];
        let input = AccelerationInput {
            points,
            neighbours: geometry.neighbours,
            operators: geometry.operators,
            velocity,
            pressure,
            wall_sides: self.walls.sides(),
            density,
            body: self.body,
            body_acceleration: (!exchange.body_acceleration.is_empty())
                .then_some(&exchange.body_acceleration[..]),
            interface_force: (!exchange.interface_force.is_empty()).then_some(&exchange.interface_force[..]),
            wall_jump: (!exchange.wall_colour.is_empty()).then_some(WallJump {
                colour: &exchange.wall_colour,
                jump: &exchange.wall_jump,
            }),
        };
        match self.pressure_gradient {
            PressureGradient::Difference => self.model.acceleration(&input, &mut exchange.acceleration),
            PressureGradient::Adjoint => {
                self.no_pressure.resize(pressure.len(), 0.0);
                let viscous = AccelerationInput {
                    pressure: &self.no_pressure,
                    body: Vec2::zeros(),
                    body_acceleration: None,
                    ..input
                };
                self.model.acceleration(&viscous, &mut exchange.acceleration);
                let adjoint_input = AdjointInput {
                    points,
                    neighbours: geometry.neighbours,
                    wall_neighbours: geometry.wall_neighbours,
                    gradient: &geometry.operators.gradient,
                    walls: &self.walls,
                    pressure,
                    density,
                    rest_density: self.model.rest_density[0],
                    sound_speed: self.model.sound_speed[0],
                    background_pressure: self.model.background_pressure,
                    body: self.body,
                    body_acceleration: &exchange.body_acceleration,
                };
                adjoint::add_pressure_and_body(&adjoint_input, &mut exchange.acceleration);
            }
        }
    }

    /// v = v* + dt/2 a, and the wall velocities for the next step.
    fn second_half_kick(
        &self,
        dt: f64,
        acceleration: &[Vec2],
        points: &MaterialPoints,
        walls_nbrs: &NeighbourList,
        fields: &mut Fields,
    ) {
        let n = points.n_fluid;
        let velocity = fields.get_mut(VELOCITY).expect("flow allocates velocity");
        velocity[..n]
            .par_iter_mut()
            .zip(acceleration.par_iter())
            .for_each(|(v, a)| *v += 0.5 * dt * a);
        self.walls.apply_velocity(walls_nbrs, velocity, n);
    }

    /// Linear MLS smoothing of density (but for the interface band) and velocity, then p from the
    /// EOS and the wall values.
    fn smooth_fields(
        &mut self,
        points: &MaterialPoints,
        neighbours: &NeighbourList,
        walls_nbrs: &NeighbourList,
        band: Option<&[f64]>,
        fields: &mut Fields,
    ) {
        self.mls.rebuild(points, neighbours);
        let density = fields.get_mut(DENSITY).expect("flow allocates density");
        self.band_scratch.clear();
        if let Some(band) = band {
            let band = band.iter().enumerate().filter(|(_, d)| **d > 0.0);
            self.band_scratch.extend(band.map(|(i, _)| (i, density[i])));
        }
        self.mls.smooth(neighbours, density);
        for &(i, rho) in &self.band_scratch {
            density[i] = rho;
        }
        if self.mls_velocity {
            self.mls.smooth(
                neighbours,
                fields.get_mut(VELOCITY).expect("flow allocates velocity"),
            );
        }
        self.equation_of_state(points, fields);
        self.wall_values(points, walls_nbrs, fields);
    }

    /// A non-finite value, a density off by more than 50 %, a speed above the largest sound
    /// speed or a fluid point more than one spacing outside the box: (field, point, value).
    fn check(&self, points: &MaterialPoints, fields: &Fields) -> Option<(&'static str, usize, f64)> {
        let n = points.n_fluid;
        let density = fields.get(DENSITY)?;
        let velocity = fields.get(VELOCITY)?;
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

impl Effect for FlowState {
    fn name(&self) -> &'static str {
        "flow"
    }

    fn moves_points(&self) -> bool {
        true
    }

    fn initial_state(
        &mut self,
        restart: Option<&RestartState>,
        geometry: &mut MovingGeometry,
        fields: &mut Fields,
    ) -> bool {
        let n = geometry.points.n_fluid;
        if let Some(density) = restart.and_then(|s| s.scalar("density")) {
            fields.get_mut(DENSITY).expect("flow allocates density")[..n].copy_from_slice(density);
        }
        if let Some(velocity) = restart.and_then(|s| s.vector("velocity")) {
            fields.get_mut(VELOCITY).expect("flow allocates velocity")[..n].copy_from_slice(velocity);
        }
        self.sync_volumes(geometry.points, fields);
        true
    }

    fn start(&mut self, geometry: Geometry, fields: &mut Fields, _: &mut Exchange) {
        self.equation_of_state(geometry.points, fields);
        self.wall_values(geometry.points, geometry.wall_neighbours, fields);
    }

    fn restore_acceleration(&mut self, state: &RestartState, exchange: &mut Exchange) {
        // the stored one is the last step's (of v* and the state before its MLS smoothing),
        // which the next half kick uses; the evaluation at the start gave the surface state its
        // reliable flags and cap curvature
        if let Some(acceleration) = state.vector("acceleration") {
            exchange.acceleration.copy_from_slice(acceleration);
        }
    }

    /// v* = v + dt/2 a, drho/dt of v* at x^n, x += dt v*, then the shifting of Eqs. 128–132.
    fn drift(&mut self, dt: f64, geometry: &mut MovingGeometry, fields: &mut Fields, exchange: &Exchange) {
        self.half_kick(
            dt,
            &exchange.acceleration,
            geometry.points,
            geometry.wall_neighbours,
            fields,
        );
        self.continuity(geometry.points, geometry.neighbours, geometry.operators, fields);
        self.drift_points(dt, geometry.points, fields);
        if self.shifting > 0.0 {
            let velocity = fields.get(VELOCITY).expect("flow allocates velocity");
            let scale = match self.shifting_speed {
                ShiftingSpeed::Global => {
                    ShiftScale::Global(max_speed(&velocity[..geometry.points.n_fluid]) * dt)
                }
                ShiftingSpeed::Family => ShiftScale::Family { velocity, dt },
            };
            shift(
                geometry.points,
                geometry.neighbours,
                self.shifting,
                scale,
                &mut self.shift_scratch,
            );
        }
    }

    fn update(&mut self, dt: f64, geometry: &mut MovingGeometry, fields: &mut Fields) {
        self.update_density(dt, geometry.points, fields);
    }

    fn rebuild_walls(&mut self, points: &MaterialPoints, wall_neighbours: &NeighbourList) {
        self.walls.rebuild(points, wall_neighbours);
    }

    /// p from the EOS, then the wall values.
    fn boundary_values(&mut self, geometry: Geometry, fields: &mut Fields) {
        self.equation_of_state(geometry.points, fields);
        self.wall_values(geometry.points, geometry.wall_neighbours, fields);
    }

    fn forces(&mut self, geometry: Geometry, fields: &Fields, exchange: &mut Exchange) {
        self.accelerations(geometry, fields, exchange);
    }

    fn kick(&mut self, dt: f64, geometry: Geometry, fields: &mut Fields, exchange: &Exchange) {
        self.second_half_kick(
            dt,
            &exchange.acceleration,
            geometry.points,
            geometry.wall_neighbours,
            fields,
        );
    }

    /// Every `mls_every` steps.
    fn smooth(&mut self, geometry: Geometry, fields: &mut Fields, exchange: &Exchange) {
        if self.mls_every == 0 || !(geometry.steps + 1).is_multiple_of(self.mls_every) {
            return;
        }
        let band = (!exchange.interface_delta.is_empty()).then_some(&exchange.interface_delta[..]);
        self.smooth_fields(
            geometry.points,
            geometry.neighbours,
            geometry.wall_neighbours,
            band,
            fields,
        );
    }

    fn outputs(&mut self, geometry: Geometry, fields: &mut Fields, exchange: &mut Exchange) {
        if let Some(acceleration) = fields.get_mut(ACCELERATION) {
            acceleration[..geometry.points.n_fluid].copy_from_slice(&exchange.acceleration);
        }
    }

    fn max_speed(&self, points: &MaterialPoints, fields: &Fields) -> f64 {
        let velocity = &fields.get(VELOCITY).expect("flow allocates velocity")[..points.n_fluid];
        velocity.par_iter().map(|v| v.norm()).reduce(|| 0.0, f64::max)
    }

    fn health(&self, points: &MaterialPoints, fields: &Fields) -> Option<Unhealthy> {
        self.check(points, fields)
    }

    fn diagnostics(
        &self,
        geometry: Geometry,
        fields: &Fields,
        exchange: &Exchange,
        time: f64,
    ) -> Diagnostics {
        crate::physics::flow::diagnostics::flow(
            geometry.scene,
            geometry.points,
            geometry.neighbours,
            fields,
            self.initial_mass,
            exchange.migration.as_ref().map(|scale| (scale, time)),
        )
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
