//! pddo: a Lagrangian peridynamic differential operator (PDDO) solver for 2D multiphase flow
//! with surface tension, wetting and thermo-capillarity. See README.md and ARCHITECTURE.md.
//!
//! Layers, each depending only on those before it (no import circles):
//! - `scene`: TOML scenes parsed, validated and resolved (no physics);
//! - `kernels`: material points, neighbour search, PDDO functions, wall values, shifting, MLS;
//! - `analysis`: contact angles and equilibria of a state or a series;
//! - `output`: VTK and HDF5 writers, the reader of a run's HDF5 file and restart states;
//! - `physics`: one folder per effect (its kernels, its state in the step, its diagnostics),
//!   the `Effect` trait whose hooks are the stages of the step, and the registry of effects;
//! - `solver`: the plan of a scene, the simulation and its step, the run loop.

pub mod analysis;
pub mod kernels;
pub mod output;
pub mod physics;
pub mod scene;
pub mod solver;

/// A vector of the physics in D dimensions (positions, velocities, gradients).
pub type VecN<const D: usize> = nalgebra::SVector<f64, D>;
/// A 2D vector of the physics.
pub type Vec2 = VecN<2>;
/// A 3D vector of the physics.
pub type Vec3 = VecN<3>;

/// Load a scene, apply `--set` overrides and check that its plan can be built.
pub fn load_scene(path: &std::path::Path, overrides: &[String]) -> Result<scene::Scene, scene::SceneError> {
    load_scene_within(path, overrides, &solver::plan::Caps::default())
}

/// [`load_scene`], its plan within `caps`.
pub fn load_scene_within(
    path: &std::path::Path,
    overrides: &[String],
    caps: &solver::plan::Caps,
) -> Result<scene::Scene, scene::SceneError> {
    let scene = scene::Scene::load_with(path, overrides)?;
    solver::plan::Plan::with_caps(&scene, caps)?;
    Ok(scene)
}
