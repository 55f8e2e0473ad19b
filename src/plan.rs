//! What a scene's effects ask of the step: terms, PDDO functions and time-step limits.
//!
//! The time step is the fixed `numerics.time_step` when given, otherwise the smallest limit of
//! the enabled effects (spec §5.10, Eqs. 123–127). `pddo check` prints this plan.

use crate::effects::{heat, DtLimit, Term};
use crate::operators::OperatorRequest;
use crate::scene::Scene;

/// Effects the solver can simulate in this version.
pub const IMPLEMENTED_EFFECTS: &[&str] = &["heat"];

/// The work a scene selects.
#[derive(Debug, Clone)]
pub struct Plan {
    pub effects: Vec<&'static str>,
    pub terms: Vec<Term>,
    pub operators: OperatorRequest,
    pub dt_limits: Vec<DtLimit>,
    /// The time step the run uses (s).
    pub time_step: f64,
    /// Whether `time_step` was fixed by the scene.
    pub fixed_time_step: bool,
}

impl Plan {
    pub fn new(scene: &Scene) -> Plan {
        let effects = scene.effects.enabled();
        let mut terms = Vec::new();
        let mut dt_limits = Vec::new();
        let mut operators = OperatorRequest {
            gradient: None,
            laplacian: false,
            hessian: false,
        };
        if scene.effects.heat.is_some() {
            terms.extend_from_slice(heat::TERMS);
            operators.laplacian = true;
            dt_limits.push(heat::thermal_limit(
                scene.domain.spacing,
                heat::max_diffusivity(scene),
            ));
        }
        let adaptive = dt_limits.iter().map(|l| l.value).fold(f64::INFINITY, f64::min);
        let (time_step, fixed_time_step) = match scene.numerics.time_step {
            Some(dt) => (dt, true),
            None if adaptive.is_finite() => (adaptive, false),
            None => (scene.run.end_time.max(scene.run.output_interval), false),
        };
        Plan {
            effects,
            terms,
            operators,
            dt_limits,
            time_step,
            fixed_time_step,
        }
    }

    /// The smallest limit, if any effect has one.
    pub fn binding_limit(&self) -> Option<&DtLimit> {
        self.dt_limits.iter().min_by(|a, b| a.value.total_cmp(&b.value))
    }
}
