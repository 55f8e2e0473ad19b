//! Gravity: a uniform body acceleration b added to every fluid point (spec Eq. 15, 21), the
//! hydrostatic term of the wall pressure (Eq. 116, Adami et al. 2012) and the body-force limit
//! dt <= 0.25 sqrt(dx / |b|) (Eq. 127). Its scene section: `section.rs`.

pub mod section;

use super::effect::Registration;
use super::{force_limit, terms_when, DrivingPressure, DtLimit, Term};
use crate::scene::Scene;
use crate::Vec2;
pub use section::Gravity;

/// Name of the effect in scenes, plans and reports.
pub const EFFECT: &str = "gravity";

/// Gravity in the registry: its terms and limit; the flow integrates its force (`Build::body`).
pub const REGISTRATION: Registration = Registration {
    name: EFFECT,
    section: Some(section::SECTION),
    terms: |scene| terms_when(Gravity::of(scene).is_some(), TERMS),
    dt_limits: |input| match Gravity::of(input.scene) {
        Some(_) => vec![limit(input.scene.domain.spacing, body(input.scene))],
        None => Vec::new(),
    },
    driving_pressure: hydrostatic_pressure,
    ..Registration::QUIET
};

pub const TERMS: &[Term] = &[Term {
    effect: EFFECT,
    name: "body force b in the momentum equation and the wall pressure",
    equation: "Eqs. 21, 116",
}];

/// The body acceleration of the scene (zero without gravity).
pub fn body(scene: &Scene) -> Vec2 {
    Gravity::of(scene).map_or(Vec2::zeros(), |g| Vec2::new(g.acceleration[0], g.acceleration[1]))
}

/// The hydrostatic pressure difference rho g H of the densest fluid over the box's height.
pub fn hydrostatic_pressure(scene: &Scene) -> Option<DrivingPressure> {
    Gravity::of(scene)?;
    let dense = scene.fluids.iter().map(|f| f.density).fold(0.0, f64::max);
    Some(DrivingPressure {
        pressure: dense * body(scene).norm() * scene.domain.size[1],
        reason: "hydrostatic rho g H".to_string(),
    })
}

/// Eq. 127 (infinite for a zero acceleration).
pub fn limit(spacing: f64, body: Vec2) -> DtLimit {
    force_limit(
        EFFECT,
        "body force 0.25 sqrt(dx / |b|) (Eq. 127)",
        spacing,
        body.norm(),
    )
}
