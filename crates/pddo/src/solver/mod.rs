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
pub mod run;

use crate::kernels::neighbours::NeighbourList;
use crate::kernels::operators::Operators;
use crate::kernels::points::MaterialPoints;
use crate::kernels::verlet::{Query, VerletLists};
use crate::kernels::walls::{image_reach, wall_family_radius};
use crate::output::restart::RestartState;
pub use crate::physics::effect::Timings;
use crate::physics::effect::{Effect, Exchange, Geometry, MovingGeometry, Stage, CORE};
use crate::physics::{registry, Fields};
use crate::scene::{Scene, SceneError};
use crate::solver::plan::{Caps, Plan};

/// Relative tolerance on the horizon so that lattice neighbours at exactly delta are members.
pub const HORIZON_TOLERANCE: f64 = 1e-9;

/// Default Verlet skin of the neighbour search, relative to the horizon (see
/// [`Simulation::neighbour_skin`]).
pub const NEIGHBOUR_SKIN: f64 = 0.1;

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

/// The fictitious families' radius (see [`Simulation::wall_radius`]); the images stay out of
/// reach where a period is too short for the larger families.
fn wall_radius(scene: &Scene, points: &MaterialPoints) -> f64 {
    let base = wall_family_radius(points);
    if !registry::wide_wall_families(scene) {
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
    /// The enabled effects, in the order every stage calls them (`registry.rs`).
    effects: Vec<Box<dyn Effect>>,
    /// What the effects hand each other between the stages.
    exchange: Exchange,
    /// Whether an effect moves the points (then the geometry is rebuilt every step).
    moving: bool,
    pub time: f64,
    pub steps: u64,
    /// The HDF5 file the run restarted from (`Simulation::restart`).
    pub restarted_from: Option<std::path::PathBuf>,
    pub timings: Timings,
}

/// Calls one hook of every effect in order, each timed in its slot of the stage.
macro_rules! stage {
    ($sim:ident, $stage:expr, |$effect:ident, $geometry:ident| $call:expr) => {
        for $effect in $sim.effects.iter_mut() {
            let $geometry = Geometry {
                scene: &$sim.scene,
                points: &$sim.points,
                neighbours: &$sim.neighbours,
                wall_neighbours: &$sim.wall_neighbours,
                operators: &$sim.operators,
                steps: $sim.steps,
            };
            let _timer = $sim.timings.guard($stage, $effect.name());
            $call;
        }
    };
}

/// The same for the stages that move the points or change their volumes.
macro_rules! moving_stage {
    ($sim:ident, $stage:expr, |$effect:ident, $geometry:ident| $call:expr) => {
        for $effect in $sim.effects.iter_mut() {
            let mut $geometry = MovingGeometry {
                scene: &$sim.scene,
                points: &mut $sim.points,
                neighbours: &$sim.neighbours,
                wall_neighbours: &$sim.wall_neighbours,
                operators: &$sim.operators,
                steps: $sim.steps,
            };
            let _timer = $sim.timings.guard($stage, $effect.name());
            $call;
        }
    };
}

impl Simulation {
    /// Build points, families, operators and the initial state of a validated scene.
    pub fn new(scene: Scene) -> Result<Simulation, SceneError> {
        Simulation::within(scene, None, &Caps::default())
    }

    /// Build the simulation of a validated scene at a stored state (`restart.rs`, which
    /// checked that the state's points are the scene's): positions, density, velocity,
    /// acceleration and temperature of the fluid points, time and step count.
    pub fn restart(scene: Scene, state: &RestartState) -> Result<Simulation, SceneError> {
        Simulation::within(scene, Some(state), &Caps::default())
    }

    /// [`Simulation::new`] or, with a `state`, [`Simulation::restart`], the plan within `caps`.
    pub fn within(scene: Scene, state: Option<&RestartState>, caps: &Caps) -> Result<Simulation, SceneError> {
        let plan = Plan::with_caps(&scene, caps)?;
        let mut points = MaterialPoints::from_scene(&scene);
        registry::check_painted(&scene, &points)?;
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
            effects: Vec::new(),
            exchange: Exchange::default(),
            moving: false,
            time: 0.0,
            steps: 0,
            restarted_from: None,
            timings: Timings::default(),
            scene,
        };
        sim.wall_radius = wall_radius(&sim.scene, &sim.points);
        sim.rebuild_geometry();
        sim.effects = registry::build(&mut crate::physics::effect::Build {
            flow: sim.plan.shared.flow.as_ref(),
            body: sim.plan.shared.body,
            geometry: Geometry {
                scene: &sim.scene,
                points: &sim.points,
                neighbours: &sim.neighbours,
                wall_neighbours: &sim.wall_neighbours,
                operators: &sim.operators,
                steps: 0,
            },
            fields: &mut sim.fields,
            exchange: &mut sim.exchange,
        });
        sim.moving = sim.effects.iter().any(|e| e.moves_points());
        let mut volumes_changed = false;
        moving_stage!(sim, Stage::Start, |effect, geometry| {
            volumes_changed |= effect.initial_state(state, &mut geometry, &mut sim.fields)
        });
        if volumes_changed {
            sim.build_operators();
        }
        stage!(sim, Stage::Start, |effect, geometry| effect.start(
            geometry,
            &mut sim.fields,
            &mut sim.exchange
        ));
        if sim.moving {
            sim.forces();
        }
        if let Some(state) = state {
            for effect in sim.effects.iter_mut() {
                effect.restore_acceleration(state, &mut sim.exchange);
            }
            sim.time = state.time;
            sim.steps = state.step;
            sim.restarted_from = Some(state.source.clone());
        }
        Ok(sim)
    }

    /// Every force into the one acceleration array: the interface and its forces first (the
    /// wall pressure condition reads them), then the forces of each effect in order.
    fn forces(&mut self) {
        stage!(self, Stage::Interface, |effect, geometry| effect.interface(
            geometry,
            &self.fields,
            &mut self.exchange
        ));
        stage!(self, Stage::Forces, |effect, geometry| effect.forces(
            geometry,
            &self.fields,
            &mut self.exchange
        ));
    }

    /// Neighbour search, PDDO functions and wall stencils for the current positions.
    pub fn rebuild_geometry(&mut self) {
        self.search_neighbours();
        self.build_operators();
    }

    /// Fluid and fictitious families (cell lists with a Verlet skin).
    pub fn search_neighbours(&mut self) {
        let _timer = self.timings.guard(Stage::NeighbourSearch, CORE);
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
    }

    /// PDDO functions of the fluid families and the boundary stencils of the fictitious ones.
    pub fn build_operators(&mut self) {
        let timer = self.timings.guard(Stage::Operators, CORE);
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
        drop(timer);
        for effect in self.effects.iter_mut() {
            let _timer = self.timings.guard(Stage::Operators, effect.name());
            effect.rebuild_walls(&self.points, &self.wall_neighbours);
        }
    }

    /// The time step for the next step: fixed, or the smallest current limit.
    pub fn time_step(&self) -> f64 {
        if self.plan.fixed_time_step {
            return self.plan.time_step;
        }
        if !self.moving {
            return self
                .effects
                .iter()
                .find_map(|e| e.scheme_time_step())
                .unwrap_or(self.plan.time_step);
        }
        let limits = self.plan.limits(&self.scene, self.max_speed());
        self.plan.adaptive(&limits).unwrap_or(self.plan.time_step)
    }

    /// The time-step limits at the start: the plan's and those of the effects' own schemes.
    pub fn dt_limits(&self) -> Vec<crate::physics::DtLimit> {
        let mut limits = self.plan.dt_limits.clone();
        limits.extend(self.effects.iter().flat_map(|e| e.dt_limits()));
        limits
    }

    /// The smallest limit a fixed time step must not exceed to stay stable: the plan's limits at
    /// the start and those of the effects' own schemes (an implicit scheme has none); None
    /// without any.
    pub fn stability_limit(&self) -> Option<crate::physics::DtLimit> {
        self.plan
            .dt_limits
            .iter()
            .cloned()
            .chain(self.effects.iter().filter_map(|e| e.stability_limit()))
            .min_by(|a, b| a.value.total_cmp(&b.value))
    }

    /// Refuse a fixed `numerics.time_step` above [`Simulation::stability_limit`] (`pddo run`
    /// without `--force`).
    pub fn require_stable_time_step(&self) -> Result<(), SceneError> {
        let (Some(dt), Some(limit)) = (self.scene.numerics.time_step, self.stability_limit()) else {
            return Ok(());
        };
        if dt <= limit.value * (1.0 + 1e-9) {
            return Ok(());
        }
        Err(SceneError::new(
            &self.scene.source,
            "numerics.time_step",
            format!(
                "{dt:e} s exceeds the smallest stability limit, the {} limit {} of {:.4e} s \
                 (pddo check lists them): lower it or leave it out for the adaptive step, or pass \
                 --force to run it anyway",
                limit.effect, limit.name, limit.value
            ),
        ))
    }

    /// Largest fluid speed (0 without flow).
    pub fn max_speed(&self) -> f64 {
        self.effects
            .iter()
            .map(|e| e.max_speed(&self.points, &self.fields))
            .fold(0.0, f64::max)
    }

    /// Advance by `dt`: on moving points the velocity Verlet of spec §5.13, on fixed points the
    /// update of each effect.
    pub fn step(&mut self, dt: f64) -> Result<(), NumericalFailure> {
        if self.moving {
            stage!(self, Stage::Rates, |effect, geometry| effect
                .rates(geometry, &self.fields));
            moving_stage!(self, Stage::Drift, |effect, geometry| effect.drift(
                dt,
                &mut geometry,
                &mut self.fields,
                &self.exchange
            ));
        }
        moving_stage!(self, Stage::Update, |effect, geometry| effect.update(
            dt,
            &mut geometry,
            &mut self.fields
        ));
        if self.moving {
            self.rebuild_geometry();
            stage!(self, Stage::BoundaryValues, |effect, geometry| effect
                .boundary_values(geometry, &mut self.fields));
            self.forces();
            stage!(self, Stage::Kick, |effect, geometry| effect.kick(
                dt,
                geometry,
                &mut self.fields,
                &self.exchange
            ));
            stage!(self, Stage::Smooth, |effect, geometry| effect.smooth(
                geometry,
                &mut self.fields,
                &self.exchange
            ));
        }
        self.time += dt;
        self.steps += 1;
        self.check_health(dt)
    }

    /// Refresh the output fields of every effect (on fixed points this is where the fictitious
    /// temperatures are filled and the Marangoni force is evaluated).
    pub fn refresh_outputs(&mut self) {
        stage!(self, Stage::Outputs, |effect, geometry| effect.outputs(
            geometry,
            &mut self.fields,
            &mut self.exchange
        ));
    }

    /// Fail on a NaN or a blow-up (only a blow-up can get a field out of its bounds).
    fn check_health(&self, dt: f64) -> Result<(), NumericalFailure> {
        let failure = self
            .effects
            .iter()
            .find_map(|e| e.health(&self.points, &self.fields));
        let Some((field, point, value)) = failure else {
            return Ok(());
        };
        let x = self.points.position[point];
        // an adaptive dt was the smallest limit when the step began: no hint then
        let adaptive = !self.plan.fixed_time_step && self.moving;
        let limit = (!adaptive)
            .then(|| {
                let mut limits = self.plan.limits(&self.scene, self.max_speed());
                limits.extend(self.effects.iter().filter_map(|e| e.stability_limit()));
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

    /// Diagnostics of the enabled effects at the current time (dotted name, value).
    pub fn diagnostics(&self) -> Vec<(String, serde_json::Value)> {
        let geometry = Geometry {
            scene: &self.scene,
            points: &self.points,
            neighbours: &self.neighbours,
            wall_neighbours: &self.wall_neighbours,
            operators: &self.operators,
            steps: self.steps,
        };
        self.effects
            .iter()
            .flat_map(|e| e.diagnostics(geometry, &self.fields, &self.exchange, self.time))
            .collect()
    }
}
