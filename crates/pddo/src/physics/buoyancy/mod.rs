//! Boussinesq buoyancy: the density of a fluid varies with temperature in the body force only,
//!
//!   rho = rho0 (1 - beta (T - T0)),  so each fluid point feels  a_b = -beta (T - T0) g
//!
//! on top of gravity g, while the continuity equation and the equation of state keep rho0
//! (Boussinesq 1903; valid for beta |T - T0| << 1, Gray & Giorgini 1976).
//!
//! `[effects.buoyancy]` takes `expansion` (beta, 1/K) and `reference_temperature` (T0, K) and
//! needs `[effects.heat]` and `[effects.gravity]`. At the `interface` stage the effect writes
//! a_b of every fluid point into `Exchange::body_acceleration`, which the momentum equation and
//! the wall pressure condition (Eq. 116) read with g. Its limit is the body-force one of
//! Eq. 127 for the largest |a_b| over the temperatures the scene reaches (its initial field and
//! Dirichlet walls bound them). Its diagnostic `buoyancy_heat_transport` is the heat the flow
//! carries, H = sum_i V_i rho_i cp_i v_i (T_i - T_mean) (W per m of depth, times m), from which
//! the mean Nusselt number of a cavity is 1 + H_x / (k dT L). The model, its coupling and the
//! cavity of de Vahl Davis (1983) it is to be checked against: `docs/method/buoyancy.md`.

mod section;

use crate::physics::flow::{DENSITY, VELOCITY};
use rayon::prelude::*;

use serde_json::json;

use super::effect::{Diagnostics, Effect, Exchange, Geometry, Registration};
use super::heat::{temperature_bounds, TEMPERATURE};
use super::{force_limit, gravity, terms_when, DtLimit, Fields, Term};
use crate::Vec2;
pub use section::Buoyancy;

/// Name of the effect in scenes, plans and reports.
pub const EFFECT: &str = "buoyancy";

pub const TERMS: &[Term] = &[Term {
    effect: EFFECT,
    name: "Boussinesq body force -beta (T - T0) g in the momentum equation and the wall pressure",
    equation: "rho = rho0 (1 - beta (T - T0)) in rho g",
}];

/// Buoyancy in the registry: its section, term, limit and force.
pub const REGISTRATION: Registration = Registration {
    name: EFFECT,
    section: Some(section::SECTION),
    terms: |scene| terms_when(Buoyancy::of(scene).is_some(), TERMS),
    dt_limits: |input| match Buoyancy::of(input.scene) {
        Some(b) => vec![limit(
            input.scene.domain.spacing,
            b.largest_acceleration(input.scene),
        )],
        None => Vec::new(),
    },
    build: |b| {
        let section = Buoyancy::of(b.geometry.scene)?;
        Some(Box::new(BuoyancyForce {
            per_kelvin: -section.expansion * b.body,
            reference_temperature: section.reference_temperature,
            heat_capacity: b
                .geometry
                .scene
                .fluids
                .iter()
                .map(|f| f.heat_capacity.expect("validated: heat needs cp"))
                .collect(),
        }))
    },
    ..Registration::QUIET
};

impl Buoyancy {
    /// The largest |a_b| = |beta| |g| max |T - T0| over the temperatures the scene reaches.
    pub fn largest_acceleration(&self, scene: &crate::scene::Scene) -> f64 {
        let g = gravity::body(scene).norm();
        temperature_bounds(scene.into()).map_or(0.0, |(low, high)| {
            let dt = (low - self.reference_temperature)
                .abs()
                .max((high - self.reference_temperature).abs());
            self.expansion.abs() * g * dt
        })
    }
}

/// 0.25 sqrt(dx / |a_b|max) (Eq. 127 with the buoyant acceleration).
pub fn limit(spacing: f64, acceleration: f64) -> DtLimit {
    force_limit(
        EFFECT,
        "buoyancy 0.25 sqrt(dx / |a_b|max), a_b = -beta (T - T0) g (Eq. 127)",
        spacing,
        acceleration,
    )
}

/// The buoyant acceleration of every fluid point from its temperature.
struct BuoyancyForce {
    /// -beta g (m/s^2 per K).
    per_kelvin: Vec2,
    reference_temperature: f64,
    /// cp of each fluid (heat validated it).
    heat_capacity: Vec<f64>,
}

impl Effect for BuoyancyForce {
    fn name(&self) -> &'static str {
        EFFECT
    }

    fn interface(&mut self, geometry: Geometry, fields: &Fields, exchange: &mut Exchange) {
        let n = geometry.points.n_fluid;
        let temperature = &fields.get(TEMPERATURE).expect("validated: buoyancy needs heat")[..n];
        let acceleration = &mut exchange.body_acceleration;
        acceleration.resize(n, Vec2::zeros());
        let (per_kelvin, t0) = (self.per_kelvin, self.reference_temperature);
        acceleration
            .par_iter_mut()
            .zip(temperature.par_iter())
            .for_each(|(a, t)| *a = per_kelvin * (t - t0));
    }

    fn diagnostics(&self, geometry: Geometry, fields: &Fields, _: &Exchange, _: f64) -> Diagnostics {
        let points = geometry.points;
        let n = points.n_fluid;
        let volume = &points.volume[..n];
        let temperature = &fields.get(TEMPERATURE).expect("validated: buoyancy needs heat")[..n];
        let density = &fields.get(DENSITY).expect("validated: buoyancy needs flow")[..n];
        let velocity = &fields.get(VELOCITY).expect("validated: buoyancy needs flow")[..n];
        let total: f64 = volume.iter().sum();
        let mean = volume.iter().zip(temperature).map(|(v, t)| v * t).sum::<f64>() / total;
        let transport = (0..n).fold(Vec2::zeros(), |sum, i| {
            let cp = self.heat_capacity[points.phase[i] as usize];
            sum + volume[i] * density[i] * cp * (temperature[i] - mean) * velocity[i]
        });
        vec![(
            "buoyancy_heat_transport".into(),
            json!([transport.x, transport.y]),
        )]
    }
}
