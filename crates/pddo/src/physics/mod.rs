//! Physical effects, one module per effect (PySPH equation groups, Basilisk headers).
//!
//! Each effect owns its terms, the fields it allocates and its time-step limit. The solver builds
//! only the effects a scene enables (see `plan`), so a scene without heat has no temperature array,
//! no temperature output and no thermal dt limit.

pub mod buoyancy;
pub mod effect;
pub mod fields;
pub mod flow;
pub mod gravity;
pub mod heat;
pub mod marangoni;
pub mod registry;
pub mod surface_tension;
pub mod wetting;

pub use fields::Fields;

/// A time-step restriction of one effect.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DtLimit {
    /// Effect that owns the limit.
    pub effect: &'static str,
    /// What it limits, with the spec equation.
    pub name: &'static str,
    /// The largest admissible dt (s).
    pub value: f64,
}

/// One term of the governing equations that the step evaluates.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Term {
    pub effect: &'static str,
    pub name: &'static str,
    /// Equation of the spec / paper it implements.
    pub equation: &'static str,
}
