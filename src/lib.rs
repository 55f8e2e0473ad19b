//! pddo: a Lagrangian peridynamic differential operator (PDDO) solver for 2D multiphase flow
//! with surface tension, wetting and thermo-capillarity. See README.md and ARCHITECTURE.md.

pub mod bench;
pub mod check;
pub mod compare;
pub mod contact_angle;
pub mod crosscheck;
pub mod diagnostics;
pub mod effects;
pub mod equilibrium;
pub mod footprint;
pub mod heap;
pub mod interrupt;
pub mod mls;
pub mod neighbours;
pub mod operators;
pub mod output;
pub mod periodic;
pub mod plan;
pub mod plot;
pub mod points;
pub mod resolution;
pub mod restart;
pub mod run;
pub mod scene;
pub mod shifting;
pub mod solver;
pub mod study;
pub mod wall_bc;

pub use plan::IMPLEMENTED_EFFECTS;

/// A 2D vector of the physics (positions, velocities, gradients).
pub type Vec2 = nalgebra::Vector2<f64>;

/// Load a scene, apply `--set` overrides and refuse effects the solver cannot simulate yet.
pub fn load_scene(path: &std::path::Path, overrides: &[String]) -> Result<scene::Scene, scene::SceneError> {
    let scene = scene::Scene::load_with(path, overrides)?;
    scene.require_effects_implemented(IMPLEMENTED_EFFECTS)?;
    plan::Plan::new(&scene)?;
    Ok(scene)
}
