//! The Marangoni effect inside the step: grad T (Eq. 81) and the tangential force
//! F_t = dgamma/dT (I - n n) grad T delta (Eq. 83) on the interface the surface-tension effect
//! hands over (its corrected normals and delta, `Exchange`).
//!
//! With flow, every step (`interface`, after the surface tension): F_t is added to the force the
//! wall pressure condition reads and handed to the surface-tension effect, which adds
//! (F_s,n + F_s,t) / rho to the acceleration. On fixed points (spec §6.4) F_t is evaluated from
//! the current temperature when outputs and diagnostics are taken. Diagnostics: the traction
//! (`marangoni_traction`, its magnitude); with flow and one drop the migration scales U_r and
//! t_r go to the flow's diagnostics.

use crate::kernels::operators::GradientOrder;
use crate::physics::effect::{Diagnostics, Effect, Exchange, Geometry, Registration};
use crate::physics::heat::TEMPERATURE;
use crate::physics::marangoni::MARANGONI_FORCE;
use crate::physics::marangoni::{self, Marangoni, MigrationScale, SurfaceTensionLaw, TERMS};
use crate::physics::surface_tension::ColourDifference;
use crate::physics::{terms_when, Fields};
use crate::scene::{InitialTemperature, Scene};
use crate::Vec2;
use rayon::prelude::*;
use serde_json::json;

/// Marangoni in the registry: on with `[effects.marangoni]`; with flow the force-based limit of
/// the largest temperature gradient the scene imposes or starts from.
pub const REGISTRATION: Registration = Registration {
    name: marangoni::EFFECT,
    section: Some(marangoni::section::SECTION),
    terms: |scene| terms_when(Marangoni::of(scene).is_some(), TERMS),
    dt_limits: |input| {
        let scene = input.scene;
        match (Marangoni::of(scene), input.surface_tension, input.flow) {
            (Some(_), Some((law, _)), Some(_)) => {
                let min_density = scene
                    .fluids
                    .iter()
                    .map(|f| f.density)
                    .fold(f64::INFINITY, f64::min);
                let max_colour =
                    match crate::physics::surface_tension::SurfaceTension::of(&scene).map(|st| st.colour) {
                        Some(ColourDifference::DensityWeighted) => 2.0,
                        _ => 1.0,
                    };
                let gradient = marangoni::imposed_gradient(scene)
                    .norm()
                    .max(initial_gradient(scene));
                let dx = scene.domain.spacing;
                vec![marangoni::limit(dx, &law, gradient, max_colour, min_density)]
            }
            _ => Vec::new(),
        }
    },
    operators: |scene, request| {
        if Marangoni::of(scene).is_some() {
            request.gradient.get_or_insert(GradientOrder::First);
        }
    },
    build: |b| {
        let g = b.geometry;
        Marangoni::of(g.scene)?;
        let law = SurfaceTensionLaw::of(g.scene).expect("validated: Marangoni needs surface tension");
        b.fields
            .insert(MARANGONI_FORCE, vec![Vec2::zeros(); g.points.len()]);
        b.exchange.migration = MigrationScale::of(g.scene, g.points);
        let fixed_points = crate::physics::flow::Flow::of(&g.scene).is_none();
        Some(Box::new(MarangoniState::new(law, g.points.n_fluid, fixed_points)))
    },
    ..Registration::QUIET
};

/// The norm of the gradient of a linear initial temperature (0 for a uniform one).
fn initial_gradient(scene: &Scene) -> f64 {
    match scene.initial.temperature {
        Some(InitialTemperature::Linear { gradient, .. }) => gradient[0].hypot(gradient[1]),
        _ => 0.0,
    }
}

pub(crate) struct MarangoniState {
    /// dgamma/dT (N/(m K)).
    temperature_coefficient: f64,
    /// grad T of every fluid point (Eq. 81).
    temperature_gradient: Vec<Vec2>,
    /// F_t per unit volume of every fluid point (Eq. 83).
    force: Vec<Vec2>,
    /// Without flow: evaluated when outputs are taken.
    fixed_points: bool,
}

impl MarangoniState {
    pub(crate) fn new(law: SurfaceTensionLaw, n_fluid: usize, fixed_points: bool) -> MarangoniState {
        MarangoniState {
            fixed_points,
            temperature_coefficient: law.temperature_coefficient,
            temperature_gradient: vec![Vec2::zeros(); n_fluid],
            force: vec![Vec2::zeros(); n_fluid],
        }
    }

    /// F_t from the current temperature on the handed-over interface.
    fn evaluate(&mut self, geometry: Geometry, fields: &Fields, exchange: &Exchange) {
        let temperature = fields.get(TEMPERATURE).expect("validated: Marangoni needs heat");
        marangoni::temperature_gradient(
            geometry.neighbours,
            geometry.operators,
            temperature,
            &mut self.temperature_gradient,
        );
        marangoni::tangential_force(
            self.temperature_coefficient,
            &self.temperature_gradient,
            &exchange.interface_normal,
            &exchange.interface_delta,
            &mut self.force,
        );
    }
}

impl Effect for MarangoniState {
    fn name(&self) -> &'static str {
        "marangoni"
    }

    fn interface(&mut self, geometry: Geometry, fields: &Fields, exchange: &mut Exchange) {
        self.evaluate(geometry, fields, exchange);
        exchange
            .interface_force
            .par_iter_mut()
            .zip(self.force.par_iter())
            .for_each(|(t, f)| *t += f);
        exchange.tangential_force.clone_from(&self.force);
    }

    fn outputs(&mut self, geometry: Geometry, fields: &mut Fields, exchange: &mut Exchange) {
        if self.fixed_points {
            self.evaluate(geometry, fields, exchange);
        }
        if let Some(force) = fields.get_mut(MARANGONI_FORCE) {
            force[..geometry.points.n_fluid].copy_from_slice(&self.force);
        }
    }

    fn diagnostics(&self, geometry: Geometry, _: &Fields, exchange: &Exchange, _: f64) -> Diagnostics {
        let n = geometry.points.n_fluid;
        let t = marangoni::traction(
            &self.force,
            &exchange.interface_delta,
            &geometry.points.volume[..n],
        );
        vec![
            ("marangoni_traction".into(), json!([t.x, t.y])),
            ("marangoni_traction_magnitude".into(), json!(t.norm())),
        ]
    }
}
