//! The effects pddo simulates, in the fixed order in which every stage calls them, and the
//! catalogue of the scene sections they read themselves. Adding an effect adds one line to
//! [`EFFECTS`] (ARCHITECTURE.md, "Adding an effect").

use std::path::Path;

use super::effect::{Build, Effect, LimitInput, Registration, Shared};
use super::flow::FlowModel;
use super::marangoni::SurfaceTensionLaw;
use super::{DrivingPressure, DtLimit, Term};
use crate::kernels::operators::OperatorRequest;
use crate::kernels::points::MaterialPoints;
use crate::output::restart::{RestartError, RestartField, RestartState};
use crate::scene::{Scene, SceneError, SectionKind};

/// Every effect, in stage order.
pub const EFFECTS: &[Registration] = &[
    super::heat::state::REGISTRATION,
    super::flow::state::REGISTRATION,
    super::surface_tension::state::REGISTRATION,
    super::wetting::REGISTRATION,
    super::marangoni::state::REGISTRATION,
    super::gravity::REGISTRATION,
    super::buoyancy::REGISTRATION,
];

/// The enabled effects, built in their fixed order.
pub fn build(build: &mut Build) -> Vec<Box<dyn Effect>> {
    EFFECTS
        .iter()
        .filter_map(|effect| (effect.build)(build))
        .collect()
}

/// The terms of the enabled effects, in order.
pub fn terms(scene: &Scene) -> Vec<Term> {
    EFFECTS.iter().flat_map(|effect| (effect.terms)(scene)).collect()
}

/// The time-step limits of the enabled effects, in order.
pub fn dt_limits(input: &LimitInput) -> Vec<DtLimit> {
    EFFECTS
        .iter()
        .flat_map(|effect| (effect.dt_limits)(input))
        .collect()
}

/// The constants the effects share, each from the effect that owns it.
pub fn shared(scene: &Scene) -> Result<Shared, SceneError> {
    let surface_tension = match SurfaceTensionLaw::of(scene) {
        Some(law) => Some((law, law.largest(scene)?)),
        None => None,
    };
    Ok(Shared {
        flow: flow_model(scene)?,
        body: super::gravity::body(scene),
        surface_tension,
        initial_speed: super::flow::max_prescribed_speed(scene),
    })
}

/// The flow model of a scene with flow: its sound speeds sized on the largest pressure
/// difference the enabled effects drive (the first of equal ones, in registry order).
pub fn flow_model(scene: &Scene) -> Result<Option<FlowModel>, SceneError> {
    if super::flow::Flow::of(scene).is_none() {
        return Ok(None);
    }
    let driving = EFFECTS
        .iter()
        .filter_map(|effect| (effect.driving_pressure)(scene))
        .fold(None, |largest: Option<DrivingPressure>, d| match largest {
            Some(l) if l.pressure >= d.pressure => Some(l),
            _ => Some(d),
        });
    FlowModel::new(scene, driving).map(Some)
}

/// The PDDO functions the enabled effects need, added to `request`.
pub fn operators(scene: &Scene, request: &mut OperatorRequest) {
    for effect in EFFECTS {
        (effect.operators)(scene, request);
    }
}

/// Every effect's check of how the scene's sections fit together, in order.
pub fn check(scene: &Scene) -> Result<(), SceneError> {
    EFFECTS.iter().try_for_each(|effect| (effect.check)(scene))
}

/// Every effect's check of the painted lattice, in order.
pub fn check_painted(scene: &Scene, points: &MaterialPoints) -> Result<(), SceneError> {
    EFFECTS
        .iter()
        .try_for_each(|effect| (effect.check_painted)(scene, points))
}

/// The stored fields a restart of `scene` must hold, for its enabled effects in order.
pub fn restart_fields(scene: &Scene) -> Vec<RestartField> {
    let enabled = scene.effects.enabled();
    EFFECTS
        .iter()
        .filter(|effect| enabled.contains(&effect.name))
        .flat_map(|effect| effect.restart_fields.iter().copied())
        .collect()
}

/// Reading a restart with the fields of the scene's effects.
impl RestartState {
    /// Read the last snapshot of `source` (a file or a run's directory), or the one at `time`,
    /// and check it against the points and the effects of `scene`.
    pub fn load(source: &Path, time: Option<f64>, scene: &Scene) -> Result<RestartState, RestartError> {
        RestartState::read(source, time, scene, &restart_fields(scene))
    }
}

/// Whether an enabled effect needs fictitious families that reach the mirror images.
pub fn wide_wall_families(scene: &Scene) -> bool {
    let enabled = scene.effects.enabled();
    EFFECTS
        .iter()
        .any(|effect| enabled.contains(&effect.name) && (effect.wide_wall_families)(scene))
}

/// The sections the effects read themselves.
pub fn catalogue() -> Vec<SectionKind> {
    EFFECTS.iter().filter_map(|effect| effect.section).collect()
}

/// Loading a scene with the sections of every registered effect.
impl Scene {
    /// Reads and validates a scene file.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        Scene::load_with(path, &[])
    }

    /// Reads a scene file, applies the `KEY=VALUE` overrides in order, and validates.
    pub fn load_with(path: &Path, overrides: &[String]) -> Result<Scene, SceneError> {
        Scene::load_with_catalogue(path, overrides, &catalogue())
    }

    /// Parses scene text; `source` is the file named in errors and stored in `Scene::source`.
    pub fn from_toml_str(text: &str, source: &Path, overrides: &[String]) -> Result<Scene, SceneError> {
        Scene::parse_with_catalogue(text, source, overrides, &catalogue())
    }
}
