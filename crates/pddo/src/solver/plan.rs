//! What a scene's effects ask of the step: terms, PDDO functions and time-step limits.
//!
//! The time step is the fixed `numerics.time_step` when given, otherwise the smallest limit of
//! the enabled effects (spec §5.10, Eqs. 123–127), re-evaluated every step while points move
//! (the acoustic limit depends on |v|max). Heat on fixed points sets its own step from its
//! assembled operator (`effects::heat::implicit`). `pddo check` prints this plan.

use crate::kernels::operators::{GradientOrder, OperatorRequest, Weight};
use crate::physics::effect::LimitInput;
use crate::physics::flow::FlowModel;
use crate::physics::heat::temperature_bounds;
use crate::physics::marangoni::{Marangoni, SurfaceTensionLaw};
use crate::physics::{gravity, registry, DtLimit, Term};
use crate::scene::{PddoWeight, Scene, SceneError};
use crate::Vec2;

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
    /// Flow constants (sound speeds, background pressure), with flow.
    pub flow: Option<FlowModel>,
    /// Body acceleration (zero without gravity).
    pub body: Vec2,
    /// The limits at the initial state.
    pub dt_limits: Vec<DtLimit>,
    /// The initial time step (s).
    pub time_step: f64,
    /// Whether the time step is fixed by the scene.
    pub fixed_time_step: bool,
    /// The surface tension law and the largest gamma over the scene's temperature range.
    pub surface_tension: Option<(SurfaceTensionLaw, f64)>,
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
        let surface_tension = match SurfaceTensionLaw::of(scene) {
            Some(law) => Some((law, max_surface_tension(scene, &law)?)),
            None => None,
        };
        if crate::physics::surface_tension::SurfaceTension::of(&scene).is_some()
            && crate::physics::flow::Flow::of(&scene).is_none()
            && Marangoni::of(scene).is_none()
        {
            return Err(SceneError::new(
                &scene.source,
                "effects.surface_tension",
                "needs [effects.flow] (without flow only [effects.marangoni] uses the interface, \
                 evaluated on fixed points)",
            ));
        }
        let effects = scene.effects.enabled();
        let terms = registry::terms(scene);
        let mut operators = OperatorRequest {
            gradient: None,
            laplacian: false,
            hessian: false,
            weight: match scene.numerics.pddo_weight {
                PddoWeight::Gaussian => Weight::Gaussian,
                PddoWeight::Tapered => Weight::Tapered,
            },
        };
        let flow = match crate::physics::flow::Flow::of(scene) {
            Some(_) => Some(FlowModel::new(scene)?),
            None => None,
        };
        if crate::physics::heat::Heat::of(&scene).is_some() {
            operators.laplacian = true;
        }
        if flow.is_some() {
            operators.laplacian = true;
            operators.gradient = Some(if scene.numerics.second_order_gradient {
                GradientOrder::Second
            } else {
                GradientOrder::First
            });
        }
        if Marangoni::of(scene).is_some() {
            operators.gradient.get_or_insert(GradientOrder::First);
        }
        let body = gravity::body(scene);
        let initial_speed = crate::physics::flow::max_prescribed_speed(scene);
        let mut plan = Plan {
            effects,
            terms,
            operators,
            flow,
            body,
            dt_limits: Vec::new(),
            time_step: 0.0,
            fixed_time_step: scene.numerics.time_step.is_some(),
            surface_tension,
        };
        plan.dt_limits = plan.limits(scene, initial_speed);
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
            flow: self.flow.as_ref(),
            surface_tension: self.surface_tension,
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

/// The largest gamma(T) over the temperatures the scene can reach (the maximum principle bounds
/// them by the initial field in the box and the Dirichlet wall values); an error if gamma falls
/// to zero or below in that range.
fn max_surface_tension(scene: &Scene, law: &SurfaceTensionLaw) -> Result<f64, SceneError> {
    let Some((low, high)) = temperature_bounds(scene.into()).filter(|_| law.varies()) else {
        return Ok(law.coefficient);
    };
    let (min_gamma, at) = [low, high]
        .map(|t| (law.at(t), t))
        .into_iter()
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .expect("two values");
    if min_gamma <= 0.0 {
        return Err(SceneError::new(
            &scene.source,
            "effects.surface_tension.temperature_coefficient",
            format!(
                "gamma(T) = coefficient + temperature_coefficient (T - reference_temperature) falls to \
                 {min_gamma:e} N/m at T = {at} K, within the temperatures of the scene ({low} to {high} K); \
                 it must stay positive"
            ),
        ));
    }
    Ok(law.at(low).max(law.at(high)))
}
