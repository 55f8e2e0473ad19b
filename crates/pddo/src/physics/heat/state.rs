//! State of the heat effect inside the step: with flow the rate and explicit update (Eq. 111) of
//! the coupled step; on fixed points the assembled operator stepped implicitly or explicitly
//! (`effects::heat::implicit`); wall values (Eqs. 117/118), energy balance, blow-up bounds.

use crate::kernels::neighbours::NeighbourList;
use crate::kernels::operators::Operators;
use crate::kernels::points::MaterialPoints;
use crate::kernels::walls::TemperatureWalls;
use crate::output::restart::{RestartField, RestartState};
use crate::physics::effect::{
    Diagnostics, Effect, Exchange, Geometry, MovingGeometry, Registration, Unhealthy,
};
use crate::physics::heat::implicit::{accuracy_time_step, ConductionOperator, ThetaStepper};
use crate::physics::heat::TEMPERATURE;
use crate::physics::heat::{fixed_points_limit, max_diffusivity, thermal_limit, HeatConduction, TERMS};
use crate::physics::DtLimit;
use crate::physics::{terms_when, Fields};
use crate::scene::{HeatScheme, InitialTemperature, Scene, WallExtrapolation};
use rayon::prelude::*;
use serde_json::{json, Value};

/// Heat in the registry: on with `[effects.heat]`; on moving points the explicit limit of
/// Eq. 126 (on fixed points its own scheme sets the step, `Effect::scheme_time_step`).
pub const REGISTRATION: Registration = Registration {
    name: super::EFFECT,
    section: Some(super::section::SECTION),
    terms: |scene| terms_when(crate::physics::heat::Heat::of(&scene).is_some(), TERMS),
    dt_limits: |input| match (crate::physics::heat::Heat::of(&input.scene), input.flow) {
        (Some(_), Some(_)) => vec![thermal_limit(
            input.scene.domain.spacing,
            max_diffusivity(input.scene),
        )],
        _ => Vec::new(),
    },
    operators: |scene, request| {
        if crate::physics::heat::Heat::of(scene).is_some() {
            request.laplacian = true;
        }
    },
    build: |b| {
        let g = b.geometry;
        crate::physics::heat::Heat::of(&g.scene)?;
        Some(Box::new(HeatState::new(
            g.scene,
            g.points,
            g.neighbours,
            g.operators,
            g.wall_neighbours,
            b.fields,
        )))
    },
    restart_fields: &[RestartField {
        name: "temperature",
        vector: false,
        positive: false,
    }],
    wide_wall_families: |scene| {
        crate::physics::flow::Flow::of(scene).is_none()
            && scene.numerics.temperature_extrapolation == WallExtrapolation::Quadratic
    },
    ..Registration::QUIET
};

pub(crate) struct HeatState {
    model: HeatConduction,
    pub(crate) walls: TemperatureWalls,
    /// Whether each fictitious row is a Dirichlet point (for the energy balance).
    dirichlet: Vec<bool>,
    rate: Vec<f64>,
    initial_energy: f64,
    /// Heat received from Dirichlet walls since t = 0 (J per m of depth).
    wall_heat: f64,
    /// The rate of `wall_heat` at the last `rate` call.
    wall_heat_rate: f64,
    /// Temperatures outside [low, high] mean a blow-up (the maximum principle bounds them).
    bounds: (f64, f64),
    /// On fixed points: the assembled operator and how it advances.
    fixed: Option<FixedPoints>,
}

/// Conduction on fixed points.
struct FixedPoints {
    scheme: Scheme,
    /// The step this scheme takes when the scene fixes none (s).
    time_step: f64,
}

enum Scheme {
    Implicit(ThetaStepper),
    /// Forward Euler with the operator; `rate` is scratch.
    Explicit {
        operator: ConductionOperator,
        rate: Vec<f64>,
    },
}

impl HeatState {
    /// Allocates the temperature field and fills it with the initial and wall values.
    pub(crate) fn new(
        scene: &Scene,
        points: &MaterialPoints,
        neighbours: &NeighbourList,
        operators: &Operators,
        walls_nbrs: &NeighbourList,
        fields: &mut Fields,
    ) -> HeatState {
        let initial = scene
            .initial
            .temperature
            .expect("validated: heat needs initial.temperature");
        let mut temperature: Vec<f64> = points.position.iter().map(|x| initial.at([x.x, x.y])).collect();
        let walls = TemperatureWalls::new(
            points,
            &scene.walls,
            walls_nbrs,
            scene.numerics.temperature_extrapolation,
        );
        walls.apply(walls_nbrs, &mut temperature, points.n_fluid);
        let model = HeatConduction::new(scene, points, neighbours, walls.mirror_phase());
        let initial_energy = model.energy(points, &temperature);
        let dirichlet = (0..points.n_wall()).map(|r| walls.is_dirichlet(r)).collect();
        let bounds = temperature_bounds(scene, &temperature[..points.n_fluid], initial);
        let fixed = crate::physics::flow::Flow::of(&scene).is_none().then(|| {
            let operator = ConductionOperator::assemble(
                &model,
                points,
                neighbours,
                operators,
                &walls,
                walls_nbrs,
                &temperature,
            );
            match scene.numerics.heat_scheme {
                HeatScheme::Implicit => FixedPoints {
                    time_step: accuracy_time_step(
                        scene.domain.spacing,
                        scene.domain.size,
                        max_diffusivity(scene),
                        scene
                            .run
                            .output_interval
                            .min(scene.run.end_time.max(f64::MIN_POSITIVE)),
                    ),
                    scheme: Scheme::Implicit(ThetaStepper::new(operator)),
                },
                HeatScheme::Explicit => FixedPoints {
                    time_step: 0.9 * 2.0 / operator.spectral_radius(),
                    scheme: Scheme::Explicit {
                        rate: vec![0.0; operator.len()],
                        operator,
                    },
                },
            }
        });
        fields.insert(TEMPERATURE, temperature);
        HeatState {
            fixed,
            rate: vec![0.0; points.n_fluid],
            bounds,
            model,
            walls,
            dirichlet,
            initial_energy,
            wall_heat: 0.0,
            wall_heat_rate: 0.0,
        }
    }

    /// dT/dt at the current state.
    fn temperature_rate(
        &mut self,
        points: &MaterialPoints,
        neighbours: &NeighbourList,
        operators: &Operators,
        fields: &Fields,
    ) {
        let temperature = fields.get(TEMPERATURE).expect("heat allocates temperature");
        self.wall_heat_rate = self.model.rate(
            points,
            neighbours,
            operators,
            temperature,
            &self.dirichlet,
            &mut self.rate,
        );
    }

    /// The step of conduction on fixed points when the scene fixes none (None with flow).
    fn fixed_time_step(&self) -> Option<f64> {
        self.fixed.as_ref().map(|f| f.time_step)
    }

    /// The stability limit of the explicit step on fixed points (None otherwise).
    fn explicit_stability_limit(&self) -> Option<DtLimit> {
        self.fixed_limit().filter(|_| {
            matches!(
                self.fixed.as_ref().map(|f| &f.scheme),
                Some(Scheme::Explicit { .. })
            )
        })
    }

    /// That step as a limit (None with flow).
    fn fixed_limit(&self) -> Option<DtLimit> {
        let fixed = self.fixed.as_ref()?;
        Some(fixed_points_limit(
            matches!(fixed.scheme, Scheme::Implicit(_)),
            fixed.time_step,
        ))
    }

    /// One step on fixed points (`step`: the run's step count before it) and the wall heat by
    /// the scheme's own quadrature; the fictitious values, which the assembled operator does not
    /// read, are left to [`HeatState::boundary_values`]. Without flow only.
    fn fixed_step(&mut self, dt: f64, step: u64, points: &MaterialPoints, fields: &mut Fields) {
        let fixed = self.fixed.as_mut().expect("fixed_step on fixed points");
        let temperature = fields.get_mut(TEMPERATURE).expect("heat allocates temperature");
        let fluid = &mut temperature[..points.n_fluid];
        match &mut fixed.scheme {
            Scheme::Implicit(stepper) => match stepper.step(fluid, dt, ThetaStepper::startup(step)) {
                Ok(heat) => self.wall_heat += heat,
                Err(_) => fluid.fill(f64::NAN),
            },
            Scheme::Explicit { operator, rate } => {
                self.wall_heat += dt * operator.wall_heat_rate(fluid);
                operator.rate(fluid, rate);
                fluid
                    .par_iter_mut()
                    .zip(rate.par_iter())
                    .for_each(|(t, r)| *t += dt * r);
            }
        }
    }

    /// T += dt dT/dt, then the wall values.
    fn coupled_update(
        &mut self,
        dt: f64,
        points: &MaterialPoints,
        walls_nbrs: &NeighbourList,
        fields: &mut Fields,
    ) {
        self.wall_heat += self.wall_heat_rate * dt;
        let temperature = fields.get_mut(TEMPERATURE).expect("heat allocates temperature");
        temperature[..points.n_fluid]
            .par_iter_mut()
            .zip(&self.rate)
            .for_each(|(t, r)| *t += dt * r);
        self.walls.apply(walls_nbrs, temperature, points.n_fluid);
    }

    /// Wall values only (after the points moved).
    fn wall_values(&self, points: &MaterialPoints, walls_nbrs: &NeighbourList, fields: &mut Fields) {
        let temperature = fields.get_mut(TEMPERATURE).expect("heat allocates temperature");
        self.walls.apply(walls_nbrs, temperature, points.n_fluid);
    }

    /// The worst point outside the bounds, if any: (field, point, value).
    fn check(&self, points: &MaterialPoints, fields: &Fields) -> Option<(&'static str, usize, f64)> {
        let temperature = fields.get(TEMPERATURE)?;
        let (low, high) = self.bounds;
        temperature[..points.n_fluid]
            .par_iter()
            .enumerate()
            .filter(|(_, t)| !(low..=high).contains(*t))
            .map(|(i, &t)| (i, t))
            .max_by(|a, b| badness(a.1, low, high).total_cmp(&badness(b.1, low, high)))
            .map(|(i, t)| ("temperature", i, t))
    }

    fn energy_diagnostics(&self, points: &MaterialPoints, fields: &Fields) -> Vec<(String, Value)> {
        let Some(temperature) = fields.get(TEMPERATURE) else {
            return Vec::new();
        };
        let fluid = &temperature[..points.n_fluid];
        let (min, max) = fluid
            .par_iter()
            .fold(
                || (f64::INFINITY, f64::NEG_INFINITY),
                |(lo, hi), &t| (lo.min(t), hi.max(t)),
            )
            .reduce(
                || (f64::INFINITY, f64::NEG_INFINITY),
                |a, b| (a.0.min(b.0), a.1.max(b.1)),
            );
        let energy = self.model.energy(points, temperature);
        vec![
            ("max_temperature".into(), json!(max)),
            ("min_temperature".into(), json!(min)),
            (
                "energy_error".into(),
                json!((energy - self.initial_energy - self.wall_heat) / self.initial_energy.abs()),
            ),
        ]
    }
}

impl Effect for HeatState {
    fn name(&self) -> &'static str {
        "heat"
    }

    fn initial_state(
        &mut self,
        restart: Option<&RestartState>,
        geometry: &mut MovingGeometry,
        fields: &mut Fields,
    ) -> bool {
        if let Some(stored) = restart.and_then(|s| s.scalar("temperature")) {
            let temperature = fields.get_mut(TEMPERATURE).expect("heat allocates temperature");
            temperature[..geometry.points.n_fluid].copy_from_slice(stored);
            self.wall_values(geometry.points, geometry.wall_neighbours, fields);
        }
        false
    }

    fn rates(&mut self, geometry: Geometry, fields: &Fields) {
        self.temperature_rate(geometry.points, geometry.neighbours, geometry.operators, fields);
    }

    /// With flow T += dt dT/dt and the wall values; on fixed points one step of its scheme.
    fn update(&mut self, dt: f64, geometry: &mut MovingGeometry, fields: &mut Fields) {
        match self.fixed.is_some() {
            true => self.fixed_step(dt, geometry.steps, geometry.points, fields),
            false => self.coupled_update(dt, geometry.points, geometry.wall_neighbours, fields),
        }
    }

    fn rebuild_walls(&mut self, points: &MaterialPoints, wall_neighbours: &NeighbourList) {
        self.walls.rebuild(points, wall_neighbours);
    }

    fn boundary_values(&mut self, geometry: Geometry, fields: &mut Fields) {
        self.wall_values(geometry.points, geometry.wall_neighbours, fields);
    }

    /// On fixed points the wall values, which the assembled operator does not read.
    fn outputs(&mut self, geometry: Geometry, fields: &mut Fields, _: &mut Exchange) {
        if self.fixed.is_some() {
            self.wall_values(geometry.points, geometry.wall_neighbours, fields);
        }
    }

    fn scheme_time_step(&self) -> Option<f64> {
        self.fixed_time_step()
    }

    fn dt_limits(&self) -> Vec<DtLimit> {
        self.fixed_limit().into_iter().collect()
    }

    fn stability_limit(&self) -> Option<DtLimit> {
        self.explicit_stability_limit()
    }

    fn health(&self, points: &MaterialPoints, fields: &Fields) -> Option<Unhealthy> {
        self.check(points, fields)
    }

    fn diagnostics(&self, geometry: Geometry, fields: &Fields, _: &Exchange, _: f64) -> Diagnostics {
        self.energy_diagnostics(geometry.points, fields)
    }
}

/// How far outside [low, high] a value is (NaN is the worst).
fn badness(t: f64, low: f64, high: f64) -> f64 {
    if t.is_nan() {
        f64::INFINITY
    } else {
        (low - t).max(t - high)
    }
}

/// Initial and Dirichlet temperatures bound the solution (maximum principle); leave a wide
/// margin for overshoot so that only a blow-up trips the check.
fn temperature_bounds(scene: &Scene, fluid: &[f64], initial: InitialTemperature) -> (f64, f64) {
    let walls = scene.walls.dirichlet_temperatures();
    let seed = match initial {
        InitialTemperature::Uniform(t) => t,
        InitialTemperature::Linear { value, .. } => value,
    };
    let (low, high) = fluid
        .iter()
        .copied()
        .chain(walls)
        .fold((seed, seed), |(lo, hi), t| (lo.min(t), hi.max(t)));
    let margin = 10.0 * (high - low) + 1.0;
    (low - margin, high + margin)
}
