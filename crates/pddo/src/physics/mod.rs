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

/// A pressure difference an effect drives the flow with (Pa; spec Eqs. 35–37), and where it
/// comes from.
#[derive(Debug, Clone, PartialEq)]
pub struct DrivingPressure {
    pub pressure: f64,
    pub reason: String,
}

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

/// `terms` when the effect is on, none otherwise (a registration's `terms`).
pub fn terms_when(on: bool, terms: &[Term]) -> Vec<Term> {
    if on {
        terms.to_vec()
    } else {
        Vec::new()
    }
}

/// The force-based limit of Eq. 127 for an acceleration magnitude a: 0.25 sqrt(dx / a), no
/// limit for a = 0.
pub fn force_limit(effect: &'static str, name: &'static str, spacing: f64, acceleration: f64) -> DtLimit {
    DtLimit {
        effect,
        name,
        value: if acceleration > 0.0 {
            0.25 * (spacing / acceleration).sqrt()
        } else {
            f64::INFINITY
        },
    }
}

/// One term of the governing equations that the step evaluates.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Term {
    pub effect: &'static str,
    pub name: &'static str,
    /// Equation of the spec / paper it implements.
    pub equation: &'static str,
}
