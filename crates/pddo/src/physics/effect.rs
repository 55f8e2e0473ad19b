//! The seam between the core step and the effects: the [`Effect`] trait, whose hooks are the
//! stages of the step, what an effect sees at a stage ([`Geometry`]), what effects hand each
//! other between stages ([`Exchange`]), and the wall-clock time of each stage and effect
//! ([`Timings`]), and what the core knows of an effect before it is built ([`Registration`]).
//!
//! The core (`solver/mod.rs`) owns the points, the families and the PDDO functions. At each
//! stage it calls the hook of every enabled effect in the fixed order of `physics/registry.rs`
//! and times it in the slot of that stage and effect; it names no effect. Every hook does
//! nothing by default, so an effect implements only the stages it takes part in. The stages
//! and the order of a step are in ARCHITECTURE.md.

use crate::kernels::neighbours::NeighbourList;
use crate::kernels::operators::OperatorRequest;
use crate::kernels::operators::Operators;
use crate::kernels::points::MaterialPoints;
use crate::output::restart::{RestartField, RestartState};
use crate::physics::flow::FlowModel;
use crate::physics::marangoni::{MigrationScale, SurfaceTensionLaw};
use crate::physics::{DrivingPressure, DtLimit, Term};
use crate::scene::{Scene, SceneError, SectionKind};
use crate::Vec2;
use std::time::Duration;

use super::Fields;

/// One effect as the registry lists it: its name, the scene section it reads itself, the terms,
/// PDDO functions and time-step limits it adds to the plan, its checks of the scene and of the
/// painted lattice, and how it is built (`None` when the scene does not enable it).
#[derive(Clone, Copy)]
pub struct Registration {
    pub name: &'static str,
    pub section: Option<SectionKind>,
    pub terms: fn(&Scene) -> Vec<Term>,
    pub dt_limits: fn(&LimitInput) -> Vec<DtLimit>,
    /// Adds the PDDO functions it needs to the request (called in registry order).
    pub operators: fn(&Scene, &mut OperatorRequest),
    /// Refuses a scene whose sections, each valid, do not fit together for it.
    pub check: fn(&Scene) -> Result<(), SceneError>,
    /// Refuses a painted lattice it cannot resolve (before the run starts).
    pub check_painted: fn(&Scene, &MaterialPoints) -> Result<(), SceneError>,
    pub build: fn(&mut Build) -> Option<Box<dyn Effect>>,
    /// The stored fields a restart must hold for it (`Effect::initial_state` reads them).
    pub restart_fields: &'static [RestartField],
    /// Whether the fictitious families must reach the mirror images of their points, for the
    /// quadratic fit there (the solver widens them when the periods allow).
    pub wide_wall_families: fn(&Scene) -> bool,
    /// The pressure difference it drives the flow with; the sound speeds are sized on the
    /// largest of the effects' (spec Eq. 34).
    pub driving_pressure: fn(&Scene) -> Option<DrivingPressure>,
}

impl Registration {
    /// An effect that takes part in no hook: each registration names the hooks it fills and
    /// completes itself with `..Registration::QUIET`.
    pub const QUIET: Registration = Registration {
        name: "",
        section: None,
        terms: |_| Vec::new(),
        dt_limits: |_| Vec::new(),
        operators: |_, _| {},
        check: |_| Ok(()),
        check_painted: |_, _| Ok(()),
        build: |_| None,
        restart_fields: &[],
        wide_wall_families: |_| false,
        driving_pressure: |_| None,
    };
}

/// The constants the effects share through the plan, each resolved once from the scene by the
/// effect that owns it: the flow model (sound speeds, background pressure), the body
/// acceleration (zero without gravity), the surface tension law with the largest gamma over
/// the temperatures the scene reaches, and the largest speed the scene prescribes
/// (`registry::shared`).
#[derive(Debug, Clone)]
pub struct Shared {
    pub flow: Option<FlowModel>,
    pub body: Vec2,
    pub surface_tension: Option<(SurfaceTensionLaw, f64)>,
    pub initial_speed: f64,
}

/// What the time-step limits read: the scene, the plan's flow constants and surface tension
/// law (with the largest gamma the scene reaches), and the largest fluid speed.
pub struct LimitInput<'a> {
    pub scene: &'a Scene,
    pub flow: Option<&'a FlowModel>,
    pub surface_tension: Option<(SurfaceTensionLaw, f64)>,
    pub max_speed: f64,
}

/// What an effect is built from: the flow model and body force of the scene's plan, the
/// initial geometry, and the fields and exchange it allocates its entries in.
pub struct Build<'a> {
    pub flow: Option<&'a FlowModel>,
    pub body: Vec2,
    pub geometry: Geometry<'a>,
    pub fields: &'a mut Fields,
    pub exchange: &'a mut Exchange,
}

/// The geometry of the current positions, read-only, as every effect sees it at a stage.
#[derive(Clone, Copy)]
pub struct Geometry<'a> {
    pub scene: &'a Scene,
    pub points: &'a MaterialPoints,
    /// Fluid families: row i = fluid point i, members among all points.
    pub neighbours: &'a NeighbourList,
    /// Fictitious families: row r = point n_fluid + r, fluid members only.
    pub wall_neighbours: &'a NeighbourList,
    pub operators: &'a Operators,
    /// Steps taken before the current one.
    pub steps: u64,
}

/// What effects hand each other between the stages, owned by the simulation. Each entry names
/// the stage that writes it and the stages that read it.
#[derive(Debug, Default)]
pub struct Exchange {
    /// All forces per unit mass of every fluid point: zeroed and filled by the effect that
    /// integrates the motion (`forces`), added to by the others after it, read by `drift` and
    /// `kick`. Empty while nothing moves the points.
    pub acceleration: Vec<Vec2>,
    /// The interface as detected in `interface`: the normals the curvature and the forces use
    /// and the delta of every fluid point (non-zero on the interface band), or empty.
    pub interface_normal: Vec<Vec2>,
    pub interface_delta: Vec<f64>,
    /// The interface force per unit volume that the wall pressure condition reads (F_s,n in the
    /// form of Eq. 79 plus F_s,t), written in `interface`, read in `forces`; empty without one.
    pub interface_force: Vec<Vec2>,
    /// The tangential (Marangoni) force per unit volume of every fluid point, written in
    /// `interface`; empty without one.
    pub tangential_force: Vec<Vec2>,
    /// With coloured fictitious points: the colour of each and gamma kappa of each fluid point,
    /// the Laplace jump the wall bonds carry in the pressure sum (`interface` -> `forces`).
    pub wall_colour: Vec<u8>,
    pub wall_jump: Vec<f64>,
    /// The scales of a migrating drop (written when the effects are built).
    pub migration: Option<MigrationScale>,
    /// A body acceleration that varies from point to point, on top of the uniform one the flow
    /// owns (per fluid point, m/s^2): written whole at `interface` by the one effect that owns
    /// it, read in `forces` by the momentum equation and the wall pressure condition; empty
    /// without one.
    pub body_acceleration: Vec<Vec2>,
}

/// A NaN or a value beyond an effect's bounds: (field, point, value).
pub type Unhealthy = (&'static str, usize, f64);

/// Diagnostics at one time: (dotted name, value).
pub type Diagnostics = Vec<(String, serde_json::Value)>;

/// One enabled physical effect. Every hook is a stage of the step (ARCHITECTURE.md); the core
/// calls the hooks of all enabled effects in their fixed order at each stage.
#[allow(unused_variables)]
pub trait Effect: Send {
    /// The effect's name: its scene section, its timing slots.
    fn name(&self) -> &'static str;

    /// Whether it moves the points (then the geometry is rebuilt every step).
    fn moves_points(&self) -> bool {
        false
    }

    /// The initial state: the fields a restart stored over the initial ones, and the volumes
    /// of the points. Returns whether it changed the volumes (then the PDDO functions are
    /// rebuilt before `start`).
    fn initial_state(
        &mut self,
        restart: Option<&RestartState>,
        geometry: &mut MovingGeometry,
        fields: &mut Fields,
    ) -> bool {
        false
    }

    /// The first evaluation at the initial (or restored) state, after the PDDO functions were
    /// rebuilt for the restored volumes.
    fn start(&mut self, geometry: Geometry, fields: &mut Fields, exchange: &mut Exchange) {}

    /// The stored acceleration of a restart over the one `start` evaluated.
    fn restore_acceleration(&mut self, state: &RestartState, exchange: &mut Exchange) {}

    /// Rates at step n, before the points move.
    fn rates(&mut self, geometry: Geometry, fields: &Fields) {}

    /// The motion of the points over dt (the first half kick, the drift and the shifting).
    fn drift(&mut self, dt: f64, geometry: &mut MovingGeometry, fields: &mut Fields, exchange: &Exchange) {}

    /// The update of the evolved fields over dt, after the drift (on fixed points: the whole
    /// step of the effect).
    fn update(&mut self, dt: f64, geometry: &mut MovingGeometry, fields: &mut Fields) {}

    /// The wall stencils for the current families.
    fn rebuild_walls(&mut self, points: &MaterialPoints, wall_neighbours: &NeighbourList) {}

    /// Values of the fictitious points (and the fields derived from the evolved ones).
    fn boundary_values(&mut self, geometry: Geometry, fields: &mut Fields) {}

    /// The interface and its forces, before the other forces.
    fn interface(&mut self, geometry: Geometry, fields: &Fields, exchange: &mut Exchange) {}

    /// Forces into `exchange.acceleration`.
    fn forces(&mut self, geometry: Geometry, fields: &Fields, exchange: &mut Exchange) {}

    /// The second half kick.
    fn kick(&mut self, dt: f64, geometry: Geometry, fields: &mut Fields, exchange: &Exchange) {}

    /// Smoothing after the step (every few steps).
    fn smooth(&mut self, geometry: Geometry, fields: &mut Fields, exchange: &Exchange) {}

    /// The output fields for a snapshot.
    fn outputs(&mut self, geometry: Geometry, fields: &mut Fields, exchange: &mut Exchange) {}

    /// The step of its own scheme when the scene fixes none.
    fn scheme_time_step(&self) -> Option<f64> {
        None
    }

    /// The time-step limits it adds to the plan's at the start.
    fn dt_limits(&self) -> Vec<DtLimit> {
        Vec::new()
    }

    /// The limit a fixed step must not exceed for its scheme to stay stable.
    fn stability_limit(&self) -> Option<DtLimit> {
        None
    }

    /// The largest speed of its fluid points (m/s), which the time-step limits read.
    fn max_speed(&self, points: &MaterialPoints, fields: &Fields) -> f64 {
        0.0
    }

    /// A NaN or a blow-up after a step.
    fn health(&self, points: &MaterialPoints, fields: &Fields) -> Option<Unhealthy> {
        None
    }

    /// Its diagnostics at the current time (dotted name, value).
    fn diagnostics(
        &self,
        geometry: Geometry,
        fields: &Fields,
        exchange: &Exchange,
        time: f64,
    ) -> Diagnostics {
        Vec::new()
    }
}

/// The points, mutable, with their families, for the stages that move points or update the
/// volumes.
pub struct MovingGeometry<'a> {
    pub scene: &'a Scene,
    pub points: &'a mut MaterialPoints,
    pub neighbours: &'a NeighbourList,
    pub wall_neighbours: &'a NeighbourList,
    /// The PDDO functions of the positions before the drift.
    pub operators: &'a Operators,
    pub steps: u64,
}

/// The stages of the step, each with one timing slot per effect (and one for the core's).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Stage {
    NeighbourSearch,
    Operators,
    Start,
    Rates,
    Drift,
    Update,
    BoundaryValues,
    Interface,
    Forces,
    Kick,
    Smooth,
    Outputs,
}

impl Stage {
    pub fn name(self) -> &'static str {
        match self {
            Stage::NeighbourSearch => "neighbour_search",
            Stage::Operators => "operators",
            Stage::Start => "start",
            Stage::Rates => "rates",
            Stage::Drift => "drift",
            Stage::Update => "update",
            Stage::BoundaryValues => "boundary_values",
            Stage::Interface => "interface",
            Stage::Forces => "forces",
            Stage::Kick => "kick",
            Stage::Smooth => "smooth",
            Stage::Outputs => "outputs",
        }
    }
}

/// The owner of the core's slots (neighbour search, PDDO functions).
pub const CORE: &str = "core";

/// Where the wall-clock time of the steps went: one slot per stage and effect.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Timings {
    slots: Vec<(Stage, &'static str, Duration)>,
}

impl Timings {
    /// Adds `elapsed` to the slot of `stage` and `owner`.
    pub fn add(&mut self, stage: Stage, owner: &'static str, elapsed: Duration) {
        match self.slots.iter_mut().find(|(s, o, _)| *s == stage && *o == owner) {
            Some(slot) => slot.2 += elapsed,
            None => self.slots.push((stage, owner, elapsed)),
        }
    }

    /// A guard that adds the time until it is dropped to the slot of `stage` and `owner`.
    pub fn guard(&mut self, stage: Stage, owner: &'static str) -> TimingGuard<'_> {
        TimingGuard {
            timings: self,
            stage,
            owner,
            start: std::time::Instant::now(),
        }
    }

    /// The time of one stage and owner.
    pub fn of(&self, stage: Stage, owner: &str) -> Duration {
        self.slots
            .iter()
            .filter(|(s, o, _)| *s == stage && *o == owner)
            .map(|slot| slot.2)
            .sum()
    }

    /// The time of one stage over all owners.
    pub fn of_stage(&self, stage: Stage) -> Duration {
        self.slots
            .iter()
            .filter(|(s, _, _)| *s == stage)
            .map(|slot| slot.2)
            .sum()
    }

    /// The time of one owner over all stages.
    pub fn of_owner(&self, owner: &str) -> Duration {
        self.slots
            .iter()
            .filter(|(_, o, _)| *o == owner)
            .map(|slot| slot.2)
            .sum()
    }

    /// ("stage.owner", seconds) of every slot, in stage order.
    pub fn parts(&self) -> Vec<(String, f64)> {
        let mut slots = self.slots.clone();
        slots.sort_by_key(|(s, o, _)| (*s, *o));
        slots
            .into_iter()
            .map(|(s, o, d)| (format!("{}.{o}", s.name()), d.as_secs_f64()))
            .collect()
    }
}

/// Adds its lifetime to one slot of the timings when dropped ([`Timings::guard`]).
pub struct TimingGuard<'a> {
    timings: &'a mut Timings,
    stage: Stage,
    owner: &'static str,
    start: std::time::Instant,
}

impl Drop for TimingGuard<'_> {
    fn drop(&mut self) {
        self.timings.add(self.stage, self.owner, self.start.elapsed());
    }
}
