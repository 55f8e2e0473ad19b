//! What surface tension can resolve, checked on the painted lattice before a run starts.
//!
//! The curvature is a second derivative of the colour taken over a horizon of about 3 dx on
//! each side of the interface, so a body of one fluid (`analysis::bodies`) needs at least
//! [`MIN_POINTS_ACROSS`] points across; below that the two sides of the drop share one family
//! and the curvature, the CSF force and the run fail within a few hundred steps.

use crate::analysis::bodies::{bodies, painted_at};
use crate::kernels::points::MaterialPoints;
use crate::scene::{Scene, SceneError, Shape};

/// The fewest points across a body of one fluid that surface tension resolves.
pub const MIN_POINTS_ACROSS: usize = 6;

/// Refuse a scene with surface tension that paints a body under [`MIN_POINTS_ACROSS`] points
/// across, naming the region that paints it and the spacing that would resolve it.
pub fn require_resolved_bodies(scene: &Scene, points: &MaterialPoints) -> Result<(), SceneError> {
    if super::SurfaceTension::of(scene).is_none() {
        return Ok(());
    }
    let dx = scene.domain.spacing;
    let phase = &points.phase[..points.n_fluid];
    let thinnest = bodies(phase, scene.lattice_counts(), scene.domain.periodic)
        .into_iter()
        .min_by_key(|b| b.points_across);
    let Some(body) = thinnest.filter(|b| b.points_across < MIN_POINTS_ACROSS) else {
        return Ok(());
    };
    let (x, painter) = painted_at(scene, body.seed);
    let what = match painter {
        Some(k) => format!(
            "regions[{k}] ({}, {})",
            scene.fluids[body.phase as usize].name,
            describe(&scene.regions[k].shape)
        ),
        None => format!("the background fluid {}", scene.fluids[body.phase as usize].name),
    };
    let across = body.points_across as f64 * dx;
    Err(SceneError::new(
        &scene.source,
        "domain.spacing",
        format!(
            "{what} paints a body {} points across at dx = {dx:e} m (near x = [{:.4e}, {:.4e}] m); \
             surface tension resolves a body from {MIN_POINTS_ACROSS} points across: set \
             domain.spacing <= {:.3e} m or enlarge the body",
            body.points_across,
            x[0],
            x[1],
            across / MIN_POINTS_ACROSS as f64
        ),
    ))
}

fn describe(shape: &Shape) -> String {
    match shape {
        Shape::Rectangle { min, max } => format!("rectangle {min:?} to {max:?}"),
        Shape::Circle { center, radius } => format!("circle at {center:?} of radius {radius}"),
    }
}
