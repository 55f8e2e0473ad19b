//! What a scene's effects ask of the step: terms, PDDO functions and time-step limits.
//!
//! The time step is the fixed `numerics.time_step` when given, otherwise the smallest limit of
//! the enabled effects (spec §5.10, Eqs. 123–127), re-evaluated every step while points move
//! (the acoustic limit depends on |v|max). Heat on fixed points sets its own step from its
//! assembled operator (`physics::heat::implicit`). `pddo check` prints this plan.

use crate::kernels::operators::{OperatorRequest, Weight};
use crate::physics::effect::{LimitInput, Shared};
use crate::physics::{registry, DtLimit, Term};
use crate::scene::{PddoWeight, Scene, SceneError};

/// The most steps a run may take.
pub const MAX_STEPS: f64 = 1e9;
/// The most snapshots a run may write.
pub const MAX_SNAPSHOTS: f64 = 1e5;

/// What a scene may ask before it runs, besides being valid: the memory and the number of steps
/// and snapshots it needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Caps {
    /// A memory limit (bytes) besides the memory available (`--max-memory`).
    pub max_memory: Option<f64>,
    /// Refuse more than [`MAX_STEPS`] steps or [`MAX_SNAPSHOTS`] snapshots (`pddo run --force`
    /// lifts it).
    pub bounded_steps: bool,
}

impl Default for Caps {
    fn default() -> Caps {
        Caps {
            max_memory: None,
            bounded_steps: true,
        }
    }
}

/// The work a scene selects.
#[derive(Debug, Clone)]
pub struct Plan {
    pub effects: Vec<&'static str>,
    pub terms: Vec<Term>,
    pub operators: OperatorRequest,
    /// The constants the effects share (flow model, body force, surface tension law).
    pub shared: Shared,
    /// The limits at the initial state.
    pub dt_limits: Vec<DtLimit>,
    /// The initial time step (s).
    pub time_step: f64,
    /// Whether the time step is fixed by the scene.
    pub fixed_time_step: bool,
}

impl Plan {
    pub fn new(scene: &Scene) -> Result<Plan, SceneError> {
        Plan::with_caps(scene, &Caps::default())
    }

    /// The plan of a scene within `caps`.
    pub fn with_caps(scene: &Scene, caps: &Caps) -> Result<Plan, SceneError> {
        crate::solver::footprint::require_memory(scene, None)?;
        if let Some(limit) = caps.max_memory {
            crate::solver::footprint::require_memory(scene, Some(limit))?;
        }
        let shared = registry::shared(scene)?;
        registry::check(scene)?;
        let mut operators = OperatorRequest {
            gradient: None,
            laplacian: false,
            hessian: false,
            weight: match scene.numerics.pddo_weight {
                PddoWeight::Gaussian => Weight::Gaussian,
                PddoWeight::Tapered => Weight::Tapered,
            },
        };
        registry::operators(scene, &mut operators);
        let mut plan = Plan {
            effects: scene.effects.enabled(),
            terms: registry::terms(scene),
            operators,
            shared,
            dt_limits: Vec::new(),
            time_step: 0.0,
            fixed_time_step: scene.numerics.time_step.is_some(),
        };
        plan.dt_limits = plan.limits(scene, plan.shared.initial_speed);
        plan.time_step = match scene.numerics.time_step {
            Some(dt) => dt,
            None => plan
                .adaptive(&plan.dt_limits)
                .unwrap_or(scene.run.end_time.max(scene.run.output_interval)),
        };
        if caps.bounded_steps {
            plan.require_bounded_steps(scene)?;
        }
        Ok(plan)
    }

    /// Refuse a run of more than [`MAX_SNAPSHOTS`] snapshots, or of more than [`MAX_STEPS`]
    /// steps at the initial time step (naming the binding limit).
    fn require_bounded_steps(&self, scene: &Scene) -> Result<(), SceneError> {
        let snapshots = scene.run.end_time / scene.run.output_interval;
        if snapshots > MAX_SNAPSHOTS {
            return Err(SceneError::new(
                &scene.source,
                "run.output_interval",
                format!(
                    "{:e} s over end_time {:e} s is {snapshots:.3e} snapshots, more than \
                     {MAX_SNAPSHOTS:.0e}: lengthen run.output_interval (pddo run --force runs \
                     it anyway)",
                    scene.run.output_interval, scene.run.end_time
                ),
            ));
        }
        let steps = scene.run.end_time / self.time_step;
        if steps <= MAX_STEPS {
            return Ok(());
        }
        let (key, why) = match (self.fixed_time_step, self.binding_limit()) {
            (true, _) | (false, None) => ("numerics.time_step", "the fixed time step".to_string()),
            (false, Some(l)) => ("run.end_time", format!("the {} limit {}", l.effect, l.name)),
        };
        Err(SceneError::new(
            &scene.source,
            key,
            format!(
                "end_time {:e} s is about {steps:.2e} steps of {:.3e} s ({why}), more than \
                 {MAX_STEPS:.0e}: shorten run.end_time, or coarsen domain.spacing or soften what \
                 sets that limit (pddo run --force runs it anyway)",
                scene.run.end_time, self.time_step
            ),
        ))
    }

    /// Every limit of the enabled effects for the largest speed `max_speed`.
    pub fn limits(&self, scene: &Scene, max_speed: f64) -> Vec<DtLimit> {
        registry::dt_limits(&LimitInput {
            scene,
            flow: self.shared.flow.as_ref(),
            surface_tension: self.shared.surface_tension,
            max_speed,
        })
    }

    /// The smallest finite limit.
    pub fn adaptive(&self, limits: &[DtLimit]) -> Option<f64> {
        let dt = limits.iter().map(|l| l.value).fold(f64::INFINITY, f64::min);
        dt.is_finite().then_some(dt)
    }

    /// The smallest initial limit, if any effect has one.
    pub fn binding_limit(&self) -> Option<&DtLimit> {
        self.dt_limits.iter().min_by(|a, b| a.value.total_cmp(&b.value))
    }
}
