//! The simulation state and one time step (spec §5.13), assembled from the enabled effects.
//!
//! Geometry stage (every step once points move; once at start while they are fixed):
//! cell-list neighbour search of fluid families (all points within delta(1 + 1e-9), §2.1) and of
//! fictitious families (fluid points within delta + dx, see `wall_bc`), volumes V = m / rho, PDDO functions
//! (Eqs. 87–94) and the Eq. 115 wall weights.
//! Step stage: fictitious values from the boundary conditions (Eqs. 113–118), the rates of each
//! enabled effect, explicit update (Eq. 111 for heat), health check.
//! See ARCHITECTURE.md for where a new effect goes.

use crate::effects::heat::HeatConduction;
use crate::neighbours::{CellList, NeighbourList};
use crate::operators::Operators;
use crate::output::{Field, FieldData};
use crate::plan::Plan;
use crate::points::MaterialPoints;
use crate::scene::{InitialTemperature, Scene, WallTemperature};
use crate::wall_bc::{wall_family_radius, TemperatureWalls};
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// Relative tolerance on the horizon so that lattice neighbours at exactly delta are members.
pub const HORIZON_TOLERANCE: f64 = 1e-9;

/// Where the wall-clock time of the steps went.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timings {
    pub neighbour_search: Duration,
    pub operators: Duration,
    pub boundary_conditions: Duration,
    pub heat: Duration,
    pub update: Duration,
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

/// Fields allocated for the enabled effects only.
#[derive(Debug, Clone, Default)]
pub struct Fields {
    /// Temperature of every point (K), with heat.
    pub temperature: Option<Vec<f64>>,
}

impl Fields {
    /// Output view of the allocated fields, in a fixed order.
    pub fn output(&self) -> Vec<Field<'_>> {
        let mut fields = Vec::new();
        if let Some(t) = &self.temperature {
            fields.push(Field {
                name: "temperature",
                data: FieldData::Scalar(t),
            });
        }
        fields
    }

    /// Names of the allocated fields.
    pub fn names(&self) -> Vec<&str> {
        self.output().into_iter().map(|f| f.name).collect()
    }
}

/// State of the heat effect.
#[derive(Debug, Clone)]
struct HeatState {
    model: HeatConduction,
    walls: TemperatureWalls,
    /// Whether each fictitious row is a Dirichlet point (for the energy balance).
    dirichlet: Vec<bool>,
    rate: Vec<f64>,
    initial_energy: f64,
    /// Heat received from Dirichlet walls since t = 0 (J per m of depth).
    wall_heat: f64,
    /// Temperatures outside [low, high] mean a blow-up (the maximum principle bounds them).
    bounds: (f64, f64),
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
    heat: Option<HeatState>,
    pub time: f64,
    pub steps: u64,
    pub timings: Timings,
}

impl Simulation {
    /// Build points, families and operators for a validated scene.
    pub fn new(scene: Scene) -> Simulation {
        let plan = Plan::new(&scene);
        let points = MaterialPoints::from_scene(&scene);
        let mut sim = Simulation {
            plan,
            points,
            neighbours: NeighbourList::default(),
            wall_neighbours: NeighbourList::default(),
            operators: Operators::default(),
            fields: Fields::default(),
            heat: None,
            time: 0.0,
            steps: 0,
            timings: Timings::default(),
            scene,
        };
        sim.rebuild_geometry();
        if sim.scene.effects.heat.is_some() {
            sim.init_heat();
        }
        sim
    }

    /// Neighbour search, PDDO functions and wall weights for the current positions.
    pub fn rebuild_geometry(&mut self) {
        self.search_neighbours();
        self.build_operators();
    }

    /// Cell-list search of the fluid and fictitious families.
    pub fn search_neighbours(&mut self) {
        let start = Instant::now();
        let points = &self.points;
        let radius = points.horizon * (1.0 + HORIZON_TOLERANCE);
        let cells = CellList::build(&points.position, radius, points.periodicity);
        let n_fluid = points.n_fluid;
        cells.search_into(
            &points.position,
            0..n_fluid,
            radius,
            |_| true,
            &mut self.neighbours,
        );
        cells.search_into(
            &points.position,
            n_fluid..points.len(),
            wall_family_radius(points) * (1.0 + HORIZON_TOLERANCE),
            |j| j < n_fluid,
            &mut self.wall_neighbours,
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
        self.timings.operators += start.elapsed();
    }

    fn init_heat(&mut self) {
        let scene = &self.scene;
        let points = &self.points;
        let initial = scene
            .initial
            .temperature
            .expect("validated: heat needs initial.temperature");
        let mut temperature: Vec<f64> = points.position.iter().map(|x| initial.at([x.x, x.y])).collect();
        let walls = TemperatureWalls::new(
            points,
            &scene.walls,
            &self.wall_neighbours,
            scene.numerics.wall_extrapolation,
        );
        walls.apply(&self.wall_neighbours, &mut temperature, points.n_fluid);
        let model = HeatConduction::new(scene, points, walls.mirror_phase());
        let initial_energy = model.energy(points, &temperature);
        let dirichlet = (0..points.n_wall()).map(|r| walls.is_dirichlet(r)).collect();
        self.heat = Some(HeatState {
            rate: vec![0.0; points.n_fluid],
            bounds: temperature_bounds(scene, &temperature[..points.n_fluid], initial),
            model,
            walls,
            dirichlet,
            initial_energy,
            wall_heat: 0.0,
        });
        self.fields.temperature = Some(temperature);
    }

    /// Advance by `dt`.
    pub fn step(&mut self, dt: f64) -> Result<(), NumericalFailure> {
        if let (Some(heat), Some(temperature)) = (self.heat.as_mut(), self.fields.temperature.as_mut()) {
            let start = Instant::now();
            let q = heat.model.rate(
                &self.points,
                &self.neighbours,
                &self.operators,
                temperature,
                &heat.dirichlet,
                &mut heat.rate,
            );
            let rated = Instant::now();
            self.timings.heat += rated - start;
            heat.wall_heat += q * dt;
            temperature[..self.points.n_fluid]
                .par_iter_mut()
                .zip(&heat.rate)
                .for_each(|(t, r)| *t += dt * r);
            let updated = Instant::now();
            self.timings.update += updated - rated;
            heat.walls
                .apply(&self.wall_neighbours, temperature, self.points.n_fluid);
            self.timings.boundary_conditions += updated.elapsed();
        }
        self.time += dt;
        self.steps += 1;
        self.check_health(dt)
    }

    /// Fail on a NaN or a temperature outside its bounds (only a blow-up can get there).
    fn check_health(&self, dt: f64) -> Result<(), NumericalFailure> {
        let (Some(heat), Some(temperature)) = (&self.heat, &self.fields.temperature) else {
            return Ok(());
        };
        let (low, high) = heat.bounds;
        let worst = temperature[..self.points.n_fluid]
            .par_iter()
            .enumerate()
            .filter(|(_, t)| !(low..=high).contains(*t))
            .map(|(i, &t)| (i, t))
            .max_by(|a, b| badness(a.1, low, high).total_cmp(&badness(b.1, low, high)));
        match worst {
            None => Ok(()),
            Some((point, value)) => {
                let x = self.points.position[point];
                let limit = heat.model.dt_limit(self.points.spacing).value;
                let hint = if dt > limit {
                    format!("; dt = {dt:.3e} s exceeds the thermal limit {limit:.3e} s (Eq. 126)")
                } else {
                    String::new()
                };
                Err(NumericalFailure {
                    step: self.steps,
                    time: self.time,
                    field: "temperature",
                    value,
                    point,
                    x: x.x,
                    y: x.y,
                    hint,
                })
            }
        }
    }

    /// Diagnostics of the enabled effects at the current time (name, value).
    pub fn diagnostics(&self) -> Vec<(&'static str, f64)> {
        let mut out = Vec::new();
        if let (Some(heat), Some(temperature)) = (&self.heat, &self.fields.temperature) {
            let fluid = &temperature[..self.points.n_fluid];
            let (min, max) = fluid
                .par_iter()
                .fold(
                    || (f64::INFINITY, f64::NEG_INFINITY),
                    |(lo, hi), &t| (lo.min(t), hi.max(t)),
                )
                .reduce(
                    || (f64::INFINITY, f64::NEG_INFINITY),
                    |a, b| (a.0.min(b.0), a.1.max(b.1)),
                );
            let energy = heat.model.energy(&self.points, temperature);
            out.push(("max_temperature", max));
            out.push(("min_temperature", min));
            out.push((
                "energy_error",
                (energy - heat.initial_energy - heat.wall_heat) / heat.initial_energy.abs(),
            ));
        }
        out
    }
}

/// How far outside [low, high] a value is (NaN is the worst).
fn badness(t: f64, low: f64, high: f64) -> f64 {
    if t.is_nan() {
        f64::INFINITY
    } else {
        (low - t).max(t - high)
    }
}

/// Initial and Dirichlet temperatures bound the solution (maximum principle); leave a wide
/// margin for overshoot so that only a blow-up trips the check.
fn temperature_bounds(scene: &Scene, fluid: &[f64], initial: InitialTemperature) -> (f64, f64) {
    let walls = crate::scene::WallSide::ALL
        .iter()
        .filter_map(|&s| match scene.walls.get(s).temperature {
            WallTemperature::Dirichlet(t) => Some(t),
            WallTemperature::Insulated => None,
        });
    let seed = match initial {
        InitialTemperature::Uniform(t) => t,
        InitialTemperature::Linear { value, .. } => value,
    };
    let (low, high) = fluid
        .iter()
        .copied()
        .chain(walls)
        .fold((seed, seed), |(lo, hi), t| (lo.min(t), hi.max(t)));
    let margin = 10.0 * (high - low) + 1.0;
    (low - margin, high + margin)
}
