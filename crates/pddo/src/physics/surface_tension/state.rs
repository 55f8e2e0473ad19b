//! The interface effect inside the step: surface tension (normal CSF force with gamma(T)) and
//! the triple-line correction of the normals (wetting).
//!
//! With flow, every step (`interface`): detect the interface (colour gradient, delta, normals),
//! correct the normals at wetting walls, curvature and normal force gamma_i kappa_i n*_i delta_i
//! with gamma_i = gamma(T_i) (Eq. 25; gamma_i kappa_i grad c_i beside walls). It hands the
//! normals, the delta and the force the wall pressure condition reads (the normal force in the
//! form of Eq. 79) to the other effects (`Exchange`), and adds (F_s,n + F_s,t) / rho to the
//! acceleration after the flow's forces (`forces`), F_s,t from the Marangoni effect.
//!
//! Without flow (heat and Marangoni on fixed points, spec §6.4) the interface is detected once,
//! with the fluids' rest densities in the colour difference: no curvature, no normal force.

use super::{ColourDifference, CurvatureCorrection, ForceCurvature, NormalEstimate};
use crate::kernels::neighbours::NeighbourList;
use crate::kernels::operators::Operators;
use crate::kernels::points::MaterialPoints;
use crate::physics::effect::{Effect, Exchange, Geometry, Registration};
use crate::physics::flow::DENSITY;
use crate::physics::heat::TEMPERATURE;
use crate::physics::marangoni::SurfaceTensionLaw;
use crate::physics::surface_tension::{
    capillary_limit, Colour, Interface, InterfaceInput, WallColours, TERMS,
};
use crate::physics::surface_tension::{CURVATURE, NORMAL, SURFACE_FORCE};
use crate::physics::wetting::{LastCurvature, TripleLine};
use crate::physics::wetting::{RAW_NORMAL, WALL_NORMAL};
use crate::physics::Fields;
use crate::scene::Scene;
use crate::scene::SceneError;
use crate::Vec2;
use rayon::prelude::*;

/// What the interface effects read at one evaluation.
struct SurfaceInput<'a> {
    pub points: &'a MaterialPoints,
    pub neighbours: &'a NeighbourList,
    pub operators: &'a Operators,
    /// Density of the fluid points (len `n_fluid`).
    pub density: &'a [f64],
    /// Temperature of all points, with heat.
    pub temperature: Option<&'a [f64]>,
}

/// Surface tension in the registry: on with `[effects.surface_tension]` (without flow only the
/// interface, for Marangoni on fixed points); with flow the capillary limit of Eq. 125.
pub const REGISTRATION: Registration = Registration {
    name: super::EFFECT,
    section: Some(super::section::SECTION),
    terms: |scene| match (
        crate::physics::surface_tension::SurfaceTension::of(&scene),
        crate::physics::flow::Flow::of(&scene),
    ) {
        (Some(_), Some(_)) => TERMS.to_vec(),
        (Some(_), None) => TERMS[..1].to_vec(),
        (None, _) => Vec::new(),
    },
    dt_limits: |input| match (input.surface_tension, input.flow) {
        (Some((_, max_gamma)), Some(_)) => {
            let fluids = &input.scene.fluids;
            let mean = fluids.iter().map(|f| f.density).sum::<f64>() / fluids.len() as f64;
            vec![capillary_limit(input.scene.domain.spacing, mean, max_gamma)]
        }
        _ => Vec::new(),
    },
    check: |scene| {
        let alone = super::SurfaceTension::of(scene).is_some()
            && crate::physics::flow::Flow::of(scene).is_none()
            && crate::physics::marangoni::Marangoni::of(scene).is_none();
        if alone {
            return Err(SceneError::new(
                &scene.source,
                "effects.surface_tension",
                "needs [effects.flow] (without flow only [effects.marangoni] uses the interface, \
                 evaluated on fixed points)",
            ));
        }
        Ok(())
    },
    check_painted: super::resolution::require_resolved_bodies,
    build: |b| {
        let g = b.geometry;
        SurfaceState::new(g.scene, g.points, b.fields).map(|s| Box::new(s) as Box<dyn Effect>)
    },
    driving_pressure: super::laplace_pressure,
    ..Registration::QUIET
};

pub(crate) struct SurfaceState {
    pub(crate) interface: Interface,
    colour: Colour,
    normal_estimate: NormalEstimate,
    correction: CurvatureCorrection,
    force_curvature: ForceCurvature,
    law: SurfaceTensionLaw,
    /// Whether the normal force is evaluated (with flow).
    normal_force: bool,
    /// gamma of every fluid point.
    gamma: Vec<f64>,
    /// The normals the curvature and the forces use.
    normals: Vec<Vec2>,
    /// Normal surface force per unit volume of every fluid point as applied (with flow): along
    /// the colour gradient beside walls (`physics/surface_tension/mod.rs`).
    force: Vec<Vec2>,
    triple_line: Option<TripleLine>,
    /// With `wall_colour = "contact-angle"`: the colour of each fictitious point, the rest
    /// density of each fluid, and gamma_i kappa_i of each fluid point (the jump the wall bonds
    /// carry, `physics/flow/mod.rs`).
    wall_colour: Vec<u8>,
    rest_density: Vec<f64>,
    jump: Vec<f64>,
}

impl SurfaceState {
    /// Allocates the interface buffers and output fields of the enabled interface effects.
    pub(crate) fn new(scene: &Scene, points: &MaterialPoints, fields: &mut Fields) -> Option<SurfaceState> {
        let st = crate::physics::surface_tension::SurfaceTension::of(&scene)?;
        let (n_fluid, n_points) = (points.n_fluid, points.len());
        let law = SurfaceTensionLaw::of(scene).expect("surface tension is on");
        let normal_force = crate::physics::flow::Flow::of(&scene).is_some();
        fields.insert(NORMAL, vec![Vec2::zeros(); n_points]);
        if normal_force {
            fields.insert(CURVATURE, vec![0.0; n_points]);
            fields.insert(SURFACE_FORCE, vec![Vec2::zeros(); n_points]);
        }
        if crate::physics::wetting::Wetting::of(&scene).is_some() {
            fields.insert(RAW_NORMAL, vec![Vec2::zeros(); n_points]);
            fields.insert(WALL_NORMAL, vec![Vec2::zeros(); n_points]);
        }
        Some(SurfaceState {
            interface: Interface::default(),
            colour: match st.colour {
                ColourDifference::Plain => Colour::Plain,
                ColourDifference::DensityWeighted => Colour::DensityWeighted,
            },
            normal_estimate: st.normals,
            correction: st.curvature,
            force_curvature: st.force_curvature,
            law,
            normal_force,
            gamma: vec![st.coefficient; n_fluid],
            normals: vec![Vec2::zeros(); n_fluid],
            force: if normal_force {
                vec![Vec2::zeros(); n_fluid]
            } else {
                Vec::new()
            },
            triple_line: crate::physics::wetting::Wetting::of(&scene).map(TripleLine::new),
            wall_colour: Vec::new(),
            rest_density: scene.fluids.iter().map(|f| f.density).collect(),
            jump: Vec::new(),
        })
    }

    /// Interface, corrected normals, and the normal force with flow.
    /// With flow, F_s,n in the form of Eq. 79 goes into `reaction`, the force the wall pressure
    /// condition reads (`Exchange::interface_force`).
    fn detect(&mut self, input: &SurfaceInput, reaction: &mut Vec<Vec2>) {
        let n = input.points.n_fluid;
        if let Some(triple_line) = self.triple_line.as_mut() {
            triple_line.detect_walls(input.points, input.neighbours, input.operators);
            if triple_line.colours_walls() {
                // from the last evaluation's corrected normals and reliable flags; none at the
                // first
                let last = &self.interface.reliable;
                let reliable = |i: usize| last.len() == n && last[i];
                triple_line.colour_walls(
                    input.points,
                    input.neighbours,
                    &self.normals,
                    reliable,
                    &mut self.wall_colour,
                );
            }
        }
        let interface_input = InterfaceInput {
            points: input.points,
            density: input.density,
            neighbours: input.neighbours,
            operators: input.operators,
            colour: self.colour,
            normals: self.normal_estimate,
            correction: self.correction,
            force_curvature: self.force_curvature,
            wall_colour: (!self.wall_colour.is_empty()).then_some(WallColours {
                colour: &self.wall_colour,
                rest_density: &self.rest_density,
            }),
        };
        self.interface.detect(&interface_input);
        self.normals.copy_from_slice(&self.interface.normal);
        if let Some(triple_line) = self.triple_line.as_mut() {
            let interface = &self.interface;
            let last = (interface.curvature.len() == n).then(|| LastCurvature {
                curvature: &interface.curvature,
                delta: &interface.delta,
                offset: &interface.offset,
                reliable: &interface.reliable,
                beside_wall: &interface.beside_wall,
            });
            triple_line.correct(
                input.points,
                input.neighbours,
                |i| interface.plain[i] != Vec2::zeros(),
                last.as_ref(),
                &mut self.normals,
            );
        }
        if !self.normal_force {
            return;
        }
        if self.law.varies() {
            let temperature = input.temperature.expect("validated: gamma(T) needs heat");
            let law = self.law;
            self.gamma
                .par_iter_mut()
                .zip(temperature.par_iter())
                .for_each(|(gamma, &t)| *gamma = law.at(t));
        }
        self.interface.curvature_from(&interface_input, &self.normals);
        self.force.iter_mut().for_each(|f| *f = Vec2::zeros());
        reaction.clear();
        reaction.resize(n, Vec2::zeros());
        self.interface
            .add_normal_force(&self.gamma, &self.normals, &mut self.force, reaction);
        if !self.wall_colour.is_empty() {
            let interface = &self.interface;
            self.jump.resize(n, 0.0);
            self.jump
                .par_iter_mut()
                .zip(self.gamma.par_iter())
                .enumerate()
                .for_each(|(i, (jump, &gamma))| {
                    *jump = if interface.delta[i] > 0.0 {
                        gamma * interface.force_curvature[i]
                    } else {
                        0.0
                    };
                });
        }
    }

    /// Hands the interface (normals, delta) and, with coloured
    /// walls, the jump the wall bonds carry to the other effects (after [`Self::detect`]).
    fn publish(&self, exchange: &mut Exchange) {
        exchange.interface_normal.clone_from(&self.normals);
        exchange.interface_delta.clone_from(&self.interface.delta);
        if !self.wall_colour.is_empty() && self.jump.len() == self.gamma.len() {
            exchange.wall_colour.clone_from(&self.wall_colour);
            exchange.wall_jump.clone_from(&self.jump);
        } else {
            exchange.wall_colour.clear();
            exchange.wall_jump.clear();
        }
    }

    /// a += (F_s,n + F_s,t) / rho, F_s,n as applied (balanced beside walls).
    fn add_acceleration(&self, density: &[f64], tangential: Option<&[Vec2]>, acceleration: &mut [Vec2]) {
        acceleration
            .par_iter_mut()
            .enumerate()
            .zip(self.force.par_iter().zip(density.par_iter()))
            .for_each(|((i, a), (f, rho))| {
                let t = tangential.map_or(Vec2::zeros(), |t| t[i]);
                *a += (f + t) / *rho;
            });
    }

    /// Copy the interface quantities into the output fields.
    fn fill_outputs(&self, n: usize, fields: &mut Fields) {
        if let Some(normal) = fields.get_mut(NORMAL) {
            normal[..n].copy_from_slice(&self.normals);
        }
        if self.normal_force {
            if let Some(curvature) = fields.get_mut(CURVATURE) {
                curvature[..n].copy_from_slice(&self.interface.curvature);
            }
            if let Some(force) = fields.get_mut(SURFACE_FORCE) {
                force[..n].copy_from_slice(&self.force);
            }
        }
        if let Some(triple_line) = &self.triple_line {
            if let Some(raw) = fields.get_mut(RAW_NORMAL) {
                raw[..n].copy_from_slice(&self.interface.normal);
            }
            if let Some(wall) = fields.get_mut(WALL_NORMAL) {
                wall[..n].copy_from_slice(&triple_line.wall_normal);
            }
        }
    }
}

impl Effect for SurfaceState {
    fn name(&self) -> &'static str {
        "surface_tension"
    }

    /// Without flow the interface of the fixed points, detected once with the rest densities.
    fn start(&mut self, geometry: Geometry, fields: &mut Fields, exchange: &mut Exchange) {
        if self.normal_force {
            return;
        }
        let points = geometry.points;
        let rest_density: Vec<f64> = points.phase[..points.n_fluid]
            .iter()
            .map(|&p| geometry.scene.fluids[p as usize].density)
            .collect();
        let input = SurfaceInput {
            points,
            neighbours: geometry.neighbours,
            operators: geometry.operators,
            density: &rest_density,
            temperature: fields.get(TEMPERATURE),
        };
        self.detect(&input, &mut exchange.interface_force);
        self.publish(exchange);
    }

    fn interface(&mut self, geometry: Geometry, fields: &Fields, exchange: &mut Exchange) {
        let density = fields.get(DENSITY).expect("the interface moves with flow");
        let input = SurfaceInput {
            points: geometry.points,
            neighbours: geometry.neighbours,
            operators: geometry.operators,
            density: &density[..geometry.points.n_fluid],
            temperature: fields.get(TEMPERATURE),
        };
        self.detect(&input, &mut exchange.interface_force);
        self.publish(exchange);
    }

    fn forces(&mut self, geometry: Geometry, fields: &Fields, exchange: &mut Exchange) {
        let density = fields.get(DENSITY).expect("forces need flow");
        let tangential = (!exchange.tangential_force.is_empty()).then_some(&exchange.tangential_force[..]);
        self.add_acceleration(
            &density[..geometry.points.n_fluid],
            tangential,
            &mut exchange.acceleration,
        );
    }

    fn outputs(&mut self, geometry: Geometry, fields: &mut Fields, _: &mut Exchange) {
        self.fill_outputs(geometry.points.n_fluid, fields);
    }
}
