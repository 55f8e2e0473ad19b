//! The simulation state and one time step (spec §5.13), assembled from the enabled effects.
//!
//! Geometry (every step once points move; once at start while they are fixed): cell-list
//! neighbour search of the fluid families (all points within delta(1 + 1e-9), §2.1) and of the
//! fictitious families (fluid points within delta + dx, see `kernels::walls`), volumes V = m / rho, PDDO
//! functions (Eqs. 87–94) and the wall stencils.
//!
//! Step with flow (velocity Verlet, §5.9/§5.13): rates at step n (continuity Eq. 95, heat
//! Eq. 111) -> half kick v* = v + dt/2 a -> drift x += dt v* -> shifting (Eqs. 128–132) ->
//! rho and T updates -> geometry at n+1 -> EOS (Eq. 96) and wall values (Eqs. 113–118) -> forces
//! a(v*, p, rho) into one acceleration array -> second half kick -> MLS smoothing every
//! `mls_every` steps (§5.12). Without flow only the heat update runs, on fixed points.
//! See ARCHITECTURE.md for where a new effect goes.

pub mod footprint;
pub mod plan;
pub mod resolution;
pub mod restart;
pub mod run;

mod flow;
mod heat;
mod surface;

use crate::kernels::neighbours::{NeighbourList, Query, VerletLists};
use crate::kernels::operators::Operators;
use crate::kernels::points::MaterialPoints;
use crate::kernels::shifting::ShiftScale;
use crate::kernels::walls::{image_reach, wall_family_radius};
use crate::output::{Field, FieldData};
use crate::scene::{Scene, SceneError, ShiftingSpeed, WallExtrapolation};
use crate::solver::plan::Plan;
use crate::solver::restart::RestartState;
use crate::Vec2;
use flow::{FlowState, InterfaceLoad};
use heat::HeatState;
use std::time::{Duration, Instant};
use surface::{SurfaceInput, SurfaceState};

/// Relative tolerance on the horizon so that lattice neighbours at exactly delta are members.
pub const HORIZON_TOLERANCE: f64 = 1e-9;

/// Default Verlet skin of the neighbour search, relative to the horizon (see
/// [`Simulation::neighbour_skin`]).
pub const NEIGHBOUR_SKIN: f64 = 0.1;

/// Where the wall-clock time of the steps went.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timings {
    pub neighbour_search: Duration,
    pub operators: Duration,
    pub boundary_conditions: Duration,
    pub heat: Duration,
    pub flow: Duration,
    pub surface_tension: Duration,
    pub marangoni: Duration,
    pub shifting: Duration,
    pub smoothing: Duration,
    pub update: Duration,
}

impl Timings {
    /// (name, seconds) of every part.
    pub fn parts(&self) -> [(&'static str, f64); 10] {
        [
            ("neighbour_search", self.neighbour_search.as_secs_f64()),
            ("operators", self.operators.as_secs_f64()),
            ("boundary_conditions", self.boundary_conditions.as_secs_f64()),
            ("heat", self.heat.as_secs_f64()),
            ("flow", self.flow.as_secs_f64()),
            ("surface_tension", self.surface_tension.as_secs_f64()),
            ("marangoni", self.marangoni.as_secs_f64()),
            ("shifting", self.shifting.as_secs_f64()),
            ("smoothing", self.smoothing.as_secs_f64()),
            ("update", self.update.as_secs_f64()),
        ]
    }
}

/// A NaN or a blow-up detected after a step.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "numerical failure at step {step}, t = {time:.6e} s: {field} = {value:e} at point {point} \
     (x = {x:.6e}, y = {y:.6e} m){hint}"
)]
pub struct NumericalFailure {
    pub step: u64,
    pub time: f64,
    pub field: &'static str,
    pub value: f64,
    pub point: usize,
    pub x: f64,
    pub y: f64,
    pub hint: String,
}

/// Fields allocated for the enabled effects only; every array has one entry per point.
#[derive(Debug, Clone, Default)]
pub struct Fields {
    /// Temperature (K), with heat.
    pub temperature: Option<Vec<f64>>,
    /// Density (kg/m^3), with flow.
    pub density: Option<Vec<f64>>,
    /// Pressure (Pa), with flow.
    pub pressure: Option<Vec<f64>>,
    /// Velocity (m/s), with flow.
    pub velocity: Option<Vec<Vec2>>,
    /// Acceleration (m/s^2): all forces per unit mass, the one array of the flow's last
    /// evaluation, with flow (filled for the outputs; the first half kick of a restart uses it).
    pub acceleration: Option<Vec<Vec2>>,
    /// Interface normal the curvature and force use (with wetting the corrected n* of Eq. 70),
    /// with surface tension (filled for the outputs).
    pub normal: Option<Vec<Vec2>>,
    /// Interface curvature (1/m), with surface tension (filled for the outputs).
    pub curvature: Option<Vec<f64>>,
    /// Surface force per unit volume (N/m^3), with surface tension (filled for the outputs).
    pub surface_force: Option<Vec<Vec2>>,
    /// Interface normal before the triple-line correction (Eq. 63), with wetting.
    pub raw_normal: Option<Vec<Vec2>>,
    /// Wall normal n_sf (Eq. 66; zero away from the wetting walls), with wetting.
    pub wall_normal: Option<Vec<Vec2>>,
    /// Tangential (Marangoni) force per unit volume (N/m^3, Eq. 83), with Marangoni (filled for
    /// the outputs).
    pub marangoni_force: Option<Vec<Vec2>>,
}

impl Fields {
    /// Output view of the allocated fields, in a fixed order.
    pub fn output(&self) -> Vec<Field<'_>> {
        let mut fields = Vec::new();
        let scalars = [
            ("temperature", "K", &self.temperature),
            ("density", "kg/m^3", &self.density),
            ("pressure", "Pa", &self.pressure),
            ("curvature", "1/m", &self.curvature),
        ];
        for (name, unit, f) in scalars {
            if let Some(v) = f {
                fields.push(Field {
                    name,
                    unit,
                    data: FieldData::Scalar(v),
                });
            }
        }
        for (name, unit, f) in [
            ("velocity", "m/s", &self.velocity),
            ("acceleration", "m/s^2", &self.acceleration),
            ("normal", "1", &self.normal),
            ("surface_force", "N/m^3", &self.surface_force),
            ("raw_normal", "1", &self.raw_normal),
            ("wall_normal", "1", &self.wall_normal),
            ("marangoni_force", "N/m^3", &self.marangoni_force),
        ] {
            if let Some(v) = f {
                fields.push(Field {
                    name,
                    unit,
                    data: FieldData::Vector(v),
                });
            }
        }
        fields
    }

    /// Names of the allocated fields.
    pub fn names(&self) -> Vec<&str> {
        self.output().into_iter().map(|f| f.name).collect()
    }
}

/// The fictitious families' radius (see [`Simulation::wall_radius`]); the images stay out of
/// reach where a period is too short for the larger families.
fn wall_radius(scene: &Scene, points: &MaterialPoints) -> f64 {
    let base = wall_family_radius(points);
    let quadratic = scene.numerics.temperature_extrapolation == WallExtrapolation::Quadratic;
    if scene.effects.heat.is_none() || scene.effects.flow.is_some() || !quadratic {
        return base;
    }
    let reach = image_reach(points) * (1.0 + 1e-6);
    let fits = points
        .periodicity
        .period
        .iter()
        .flatten()
        .all(|&period| 2.0 * reach < period);
    if fits {
        base.max(reach)
    } else {
        base
    }
}

/// A running simulation.
pub struct Simulation {
    pub scene: Scene,
    pub plan: Plan,
    pub points: MaterialPoints,
    /// Fluid families: row i = fluid point i, members among all points.
    pub neighbours: NeighbourList,
    /// Fictitious families: row r = point n_fluid + r, fluid members only.
    pub wall_neighbours: NeighbourList,
    pub operators: Operators,
    pub fields: Fields,
    /// Verlet skin of the neighbour search relative to the horizon: the cell lists are searched
    /// with the radius enlarged by it, and only filtered while the points move less than half
    /// of it (identical families, see [`VerletLists`]); 0 searches at every rebuild.
    pub neighbour_skin: f64,
    /// The candidate families of the skin.
    pub verlet: VerletLists,
    /// Radius of the fictitious families: delta + dx, or with the temperature's `quadratic`
    /// walls on fixed points the distance that reaches every point's mirror image.
    pub wall_radius: f64,
    heat: Option<HeatState>,
    flow: Option<FlowState>,
    surface: Option<SurfaceState>,
    /// Rest density of every fluid point: the colour difference of the interface without flow.
    rest_density: Vec<f64>,
    pub time: f64,
    pub steps: u64,
    /// The HDF5 file the run restarted from (`Simulation::restart`).
    pub restarted_from: Option<std::path::PathBuf>,
    pub timings: Timings,
}

impl Simulation {
    /// Build points, families, operators and the initial state of a validated scene.
    pub fn new(scene: Scene) -> Result<Simulation, SceneError> {
        Simulation::build(scene, None)
    }

    /// Build the simulation of a validated scene at a stored state (`solver/restart.rs`, which
    /// checked that the state's points are the scene's): positions, density, velocity,
    /// acceleration and temperature of the fluid points, time and step count.
    pub fn restart(scene: Scene, state: &RestartState) -> Result<Simulation, SceneError> {
        Simulation::build(scene, Some(state))
    }

    fn build(scene: Scene, state: Option<&RestartState>) -> Result<Simulation, SceneError> {
        let plan = Plan::new(&scene)?;
        let mut points = MaterialPoints::from_scene(&scene);
        crate::solver::resolution::require_resolved_bodies(&scene, &points)?;
        if let Some(state) = state {
            points.position[..points.n_fluid].copy_from_slice(&state.position);
        }
        let mut sim = Simulation {
            plan,
            points,
            neighbours: NeighbourList::default(),
            wall_neighbours: NeighbourList::default(),
            operators: Operators::default(),
            fields: Fields::default(),
            neighbour_skin: NEIGHBOUR_SKIN,
            verlet: VerletLists::default(),
            wall_radius: 0.0,
            heat: None,
            flow: None,
            surface: None,
            rest_density: Vec::new(),
            time: 0.0,
            steps: 0,
            restarted_from: None,
            timings: Timings::default(),
            scene,
        };
        sim.wall_radius = wall_radius(&sim.scene, &sim.points);
        sim.rebuild_geometry();
        if sim.scene.effects.heat.is_some() {
            let heat = HeatState::new(
                &sim.scene,
                &sim.points,
                &sim.neighbours,
                &sim.operators,
                &sim.wall_neighbours,
                &mut sim.fields,
            );
            if let Some(stored) = state.and_then(|s| s.temperature.as_ref()) {
                let temperature = sim
                    .fields
                    .temperature
                    .as_mut()
                    .expect("heat allocates temperature");
                temperature[..sim.points.n_fluid].copy_from_slice(stored);
                heat.boundary_values(&sim.points, &sim.wall_neighbours, &mut sim.fields);
            }
            sim.heat = Some(heat);
        }
        sim.surface = SurfaceState::new(&sim.scene, &sim.points, &mut sim.fields);
        if let Some(model) = sim.plan.flow.clone() {
            let flow = FlowState::new(
                &sim.scene,
                model,
                sim.plan.body,
                &sim.points,
                &sim.wall_neighbours,
                &mut sim.fields,
            );
            let n = sim.points.n_fluid;
            if let Some(density) = state.and_then(|s| s.density.as_ref()) {
                sim.fields.density.as_mut().expect("flow allocates density")[..n].copy_from_slice(density);
            }
            if let Some(velocity) = state.and_then(|s| s.velocity.as_ref()) {
                sim.fields.velocity.as_mut().expect("flow allocates velocity")[..n].copy_from_slice(velocity);
            }
            let stored_acceleration = state.and_then(|s| s.acceleration.as_ref());
            flow.sync_volumes(&mut sim.points, &sim.fields);
            sim.flow = Some(flow);
            sim.build_operators();
            let flow = sim.flow.as_mut().expect("just set");
            flow.equation_of_state(&sim.points, &mut sim.fields);
            flow.boundary_values(&sim.points, &sim.wall_neighbours, &mut sim.fields);
            sim.forces();
            if let Some(acceleration) = stored_acceleration {
                // The stored one is the last step's (of v* and the state before its MLS
                // smoothing), which the next half kick uses; the evaluation above gave the
                // surface state its reliable flags and cap curvature.
                sim.flow
                    .as_mut()
                    .expect("just set")
                    .acceleration
                    .copy_from_slice(acceleration);
            }
        } else if let Some(surface) = sim.surface.as_mut() {
            let points = &sim.points;
            sim.rest_density = points.phase[..points.n_fluid]
                .iter()
                .map(|&p| sim.scene.fluids[p as usize].density)
                .collect();
            let input = SurfaceInput {
                points,
                neighbours: &sim.neighbours,
                operators: &sim.operators,
                density: &sim.rest_density,
                temperature: sim.fields.temperature.as_deref(),
            };
            let start = Instant::now();
            surface.detect(&input);
            sim.timings.surface_tension += start.elapsed();
        }
        if let Some(state) = state {
            sim.time = state.time;
            sim.steps = state.step;
            sim.restarted_from = Some(state.source.clone());
        }
        Ok(sim)
    }

    /// Every force of the flow into its one acceleration array: the interface forces F_s
    /// (`surface.rs`) first, since the wall pressure condition reads them, then pressure,
    /// viscosity and body (`physics/flow.rs`), then F_s / rho.
    fn forces(&mut self) {
        let flow = self.flow.as_mut().expect("forces need flow");
        let density = &self.fields.density.as_ref().expect("flow allocates density")[..self.points.n_fluid];
        let interface = match self.surface.as_mut() {
            None => None,
            Some(surface) => {
                let input = SurfaceInput {
                    points: &self.points,
                    neighbours: &self.neighbours,
                    operators: &self.operators,
                    density,
                    temperature: self.fields.temperature.as_deref(),
                };
                let start = Instant::now();
                surface.detect(&input);
                self.timings.surface_tension += start.elapsed();
                if surface.has_marangoni() {
                    let start = Instant::now();
                    surface.marangoni(&input);
                    self.timings.marangoni += start.elapsed();
                }
                let (force, wall_jump) = surface.sum_forces();
                Some(InterfaceLoad { force, wall_jump })
            }
        };
        flow.forces(
            &self.points,
            &self.neighbours,
            &self.operators,
            &self.fields,
            interface,
            &mut self.timings,
        );
        if let Some(surface) = self.surface.as_ref() {
            let start = Instant::now();
            surface.add_acceleration(density, &mut flow.acceleration);
            self.timings.surface_tension += start.elapsed();
        }
    }

    /// Neighbour search, PDDO functions and wall stencils for the current positions.
    pub fn rebuild_geometry(&mut self) {
        self.search_neighbours();
        self.build_operators();
    }

    /// Fluid and fictitious families (cell lists with a Verlet skin).
    pub fn search_neighbours(&mut self) {
        let start = Instant::now();
        let points = &self.points;
        let n_fluid = points.n_fluid;
        let queries = [
            Query {
                rows: 0..n_fluid,
                radius: points.horizon * (1.0 + HORIZON_TOLERANCE),
                accept: &|_| true,
            },
            Query {
                rows: n_fluid..points.len(),
                radius: self.wall_radius * (1.0 + HORIZON_TOLERANCE),
                accept: &|j| j < n_fluid,
            },
        ];
        self.verlet.update(
            &points.position,
            points.periodicity,
            self.neighbour_skin * points.horizon,
            &queries,
            &mut [&mut self.neighbours, &mut self.wall_neighbours],
        );
        self.timings.neighbour_search += start.elapsed();
    }

    /// PDDO functions of the fluid families and the boundary stencils of the fictitious ones.
    pub fn build_operators(&mut self) {
        let start = Instant::now();
        let points = &self.points;
        self.operators.rebuild(
            &points.position,
            &points.volume,
            &self.neighbours,
            0,
            points.horizon,
            &self.plan.operators,
            points.periodicity,
        );
        if let Some(heat) = self.heat.as_mut() {
            heat.walls.rebuild(points, &self.wall_neighbours);
        }
        if let Some(flow) = self.flow.as_mut() {
            flow.walls.rebuild(points, &self.wall_neighbours);
        }
        self.timings.operators += start.elapsed();
    }

    /// The time step for the next step: fixed, or the smallest current limit.
    pub fn time_step(&self) -> f64 {
        if self.plan.fixed_time_step {
            return self.plan.time_step;
        }
        if self.flow.is_none() {
            return self
                .heat
                .as_ref()
                .and_then(HeatState::fixed_time_step)
                .unwrap_or(self.plan.time_step);
        }
        let limits = self.plan.limits(&self.scene, self.max_speed());
        self.plan.adaptive(&limits).unwrap_or(self.plan.time_step)
    }

    /// The time-step limits at the start: the plan's, and that of heat on fixed points.
    pub fn dt_limits(&self) -> Vec<crate::physics::DtLimit> {
        let mut limits = self.plan.dt_limits.clone();
        limits.extend(self.heat.as_ref().and_then(HeatState::fixed_limit));
        limits
    }

    /// Largest fluid speed (0 without flow).
    pub fn max_speed(&self) -> f64 {
        self.fields
            .velocity
            .as_ref()
            .map_or(0.0, |v| flow::max_speed(&v[..self.points.n_fluid]))
    }

    /// Advance by `dt`.
    pub fn step(&mut self, dt: f64) -> Result<(), NumericalFailure> {
        match self.flow.is_some() {
            true => self.flow_step(dt),
            false => self.heat_step(dt),
        }
        self.time += dt;
        self.steps += 1;
        self.check_health(dt)
    }

    /// Heat on fixed points: one step of its scheme and the wall values.
    fn heat_step(&mut self, dt: f64) {
        if let Some(heat) = self.heat.as_mut() {
            heat.fixed_step(dt, self.steps, &self.points, &mut self.fields, &mut self.timings);
        }
    }

    /// One velocity-Verlet step (spec §5.13).
    fn flow_step(&mut self, dt: f64) {
        let flow = self.flow.as_mut().expect("flow step without flow");
        let start = Instant::now();
        flow.continuity(&self.points, &self.neighbours, &self.operators, &self.fields);
        self.timings.flow += start.elapsed();
        if let Some(heat) = self.heat.as_mut() {
            heat.rate(
                &self.points,
                &self.neighbours,
                &self.operators,
                &self.fields,
                &mut self.timings,
            );
        }
        let start = Instant::now();
        flow.half_kick_and_drift(dt, &mut self.points, &mut self.fields);
        self.timings.update += start.elapsed();
        let shifting = self.scene.numerics.shifting;
        if shifting > 0.0 {
            let start = Instant::now();
            let velocity = self.fields.velocity.as_deref().expect("flow allocates velocity");
            let scale = match self.scene.numerics.shifting_speed {
                ShiftingSpeed::Global => {
                    ShiftScale::Global(flow::max_speed(&velocity[..self.points.n_fluid]) * dt)
                }
                ShiftingSpeed::Family => ShiftScale::Family { velocity, dt },
            };
            crate::kernels::shifting::shift(
                &mut self.points,
                &self.neighbours,
                shifting,
                scale,
                &mut flow.shift_scratch,
            );
            self.timings.shifting += start.elapsed();
        }
        let start = Instant::now();
        flow.update_density(dt, &mut self.points, &mut self.fields);
        self.timings.update += start.elapsed();
        if let Some(heat) = self.heat.as_mut() {
            heat.update(
                dt,
                &self.points,
                &self.wall_neighbours,
                &mut self.fields,
                &mut self.timings,
            );
        }
        self.rebuild_geometry();
        let flow = self.flow.as_mut().expect("flow step without flow");
        let start = Instant::now();
        flow.equation_of_state(&self.points, &mut self.fields);
        flow.boundary_values(&self.points, &self.wall_neighbours, &mut self.fields);
        if let Some(heat) = self.heat.as_mut() {
            heat.boundary_values(&self.points, &self.wall_neighbours, &mut self.fields);
        }
        self.timings.boundary_conditions += start.elapsed();
        self.forces();
        let flow = self.flow.as_mut().expect("flow step without flow");
        let start = Instant::now();
        flow.second_half_kick(dt, &self.points, &self.wall_neighbours, &mut self.fields);
        self.timings.update += start.elapsed();
        let every = self.scene.numerics.mls_every as u64;
        if every > 0 && (self.steps + 1).is_multiple_of(every) {
            let start = Instant::now();
            flow.smooth(
                &self.points,
                &self.neighbours,
                &self.wall_neighbours,
                self.surface.as_ref().map(SurfaceState::band),
                &mut self.fields,
            );
            self.timings.smoothing += start.elapsed();
        }
    }

    /// Refresh the derived output fields (normals, curvature, surface and Marangoni forces);
    /// without flow this is where the fictitious temperatures are filled and the Marangoni
    /// force on the fixed points is evaluated.
    pub fn refresh_outputs(&mut self) {
        let n = self.points.n_fluid;
        if let (Some(flow), Some(acceleration)) = (self.flow.as_ref(), self.fields.acceleration.as_mut()) {
            acceleration[..n].copy_from_slice(&flow.acceleration);
        }
        if let (None, Some(heat)) = (self.flow.as_ref(), self.heat.as_ref()) {
            let start = Instant::now();
            heat.boundary_values(&self.points, &self.wall_neighbours, &mut self.fields);
            self.timings.boundary_conditions += start.elapsed();
        }
        let Some(surface) = self.surface.as_mut() else {
            return;
        };
        if self.flow.is_none() {
            let input = SurfaceInput {
                points: &self.points,
                neighbours: &self.neighbours,
                operators: &self.operators,
                density: &self.rest_density,
                temperature: self.fields.temperature.as_deref(),
            };
            let start = Instant::now();
            surface.marangoni(&input);
            self.timings.marangoni += start.elapsed();
        }
        surface.fill_outputs(n, &mut self.fields);
    }

    /// Fail on a NaN or a blow-up (only a blow-up can get a field out of its bounds).
    fn check_health(&self, dt: f64) -> Result<(), NumericalFailure> {
        let mut failure = None;
        if let Some(heat) = &self.heat {
            failure = heat.check(&self.points, &self.fields);
        }
        if failure.is_none() {
            if let Some(flow) = &self.flow {
                failure = flow.check(&self.points, &self.fields);
            }
        }
        match failure {
            None => Ok(()),
            Some((field, point, value)) => {
                let x = self.points.position[point];
                // an adaptive dt was the smallest limit when the step began: no hint then
                let adaptive = !self.plan.fixed_time_step && self.flow.is_some();
                let limit = (!adaptive)
                    .then(|| {
                        let mut limits = self.plan.limits(&self.scene, self.max_speed());
                        limits.extend(self.heat.as_ref().and_then(HeatState::stability_limit));
                        self.plan.adaptive(&limits)
                    })
                    .flatten();
                let hint = match limit {
                    Some(l) if dt > l * (1.0 + 1e-9) => {
                        format!("; dt = {dt:.3e} s exceeds the smallest time-step limit {l:.3e} s (pddo check lists them)")
                    }
                    _ => String::new(),
                };
                Err(NumericalFailure {
                    step: self.steps,
                    time: self.time,
                    field,
                    value,
                    point,
                    x: x.x,
                    y: x.y,
                    hint,
                })
            }
        }
    }

    /// Diagnostics of the enabled effects at the current time (dotted name, value).
    pub fn diagnostics(&self) -> Vec<(String, serde_json::Value)> {
        let mut out = Vec::new();
        if let Some(heat) = &self.heat {
            out.extend(heat.diagnostics(&self.points, &self.fields));
        }
        if let Some(flow) = &self.flow {
            out.extend(crate::analysis::diagnostics::flow(
                &self.scene,
                &self.points,
                &self.neighbours,
                &self.fields,
                flow.initial_mass,
                self.surface
                    .as_ref()
                    .and_then(SurfaceState::migration)
                    .map(|scale| (scale, self.time)),
            ));
        }
        if let Some(surface) = &self.surface {
            out.extend(surface.diagnostics(&self.points));
        }
        out
    }
}
