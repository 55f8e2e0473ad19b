//! pddo: a Lagrangian peridynamic differential operator (PDDO) solver for 2D multiphase flow.

pub mod scene;

/// A 2D vector of the physics (positions, velocities, gradients).
pub type Vec2 = nalgebra::Vector2<f64>;

/// Effects the solver can simulate in this version.
pub const IMPLEMENTED_EFFECTS: &[&str] = &["heat"];

/// Load a scene, apply `--set` overrides and refuse effects the solver cannot simulate yet.
pub fn load_scene(
    path: &std::path::Path,
    overrides: &[String],
) -> Result<scene::Scene, scene::SceneError> {
    let scene = scene::Scene::load_with(path, overrides)?;
    scene.require_effects_implemented(IMPLEMENTED_EFFECTS)?;
    Ok(scene)
}
