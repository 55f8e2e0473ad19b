//! The effects a scene enables, built in the fixed order in which every stage calls them:
//! heat, flow (with gravity as its body force), surface tension (with wetting), Marangoni.
//! Adding an effect adds one line here.

use super::effect::{Effect, Exchange, Geometry};
use super::flow::state::FlowState;
use super::flow::FlowModel;
use super::heat::state::HeatState;
use super::marangoni::state::MarangoniState;
use super::marangoni::{MigrationScale, SurfaceTensionLaw};
use super::surface_tension::state::SurfaceState;
use super::Fields;
use crate::Vec2;

/// What an effect is built from: the flow model and body force of the scene's plan, the
/// initial geometry, and the fields and exchange it allocates its entries in.
pub struct Build<'a> {
    pub flow: Option<&'a FlowModel>,
    pub body: Vec2,
    pub geometry: Geometry<'a>,
    pub fields: &'a mut Fields,
    pub exchange: &'a mut Exchange,
}

type Builder = fn(&mut Build) -> Option<Box<dyn Effect>>;

const EFFECTS: [Builder; 4] = [heat, flow, surface_tension, marangoni];

/// The enabled effects in their fixed order.
pub fn build(build: &mut Build) -> Vec<Box<dyn Effect>> {
    EFFECTS.iter().filter_map(|effect| effect(build)).collect()
}

fn heat(b: &mut Build) -> Option<Box<dyn Effect>> {
    let g = b.geometry;
    g.scene.effects.heat.as_ref()?;
    Some(Box::new(HeatState::new(
        g.scene,
        g.points,
        g.neighbours,
        g.operators,
        g.wall_neighbours,
        b.fields,
    )))
}

fn flow(b: &mut Build) -> Option<Box<dyn Effect>> {
    let model = b.flow?.clone();
    let g = b.geometry;
    Some(Box::new(FlowState::new(
        g.scene,
        model,
        b.body,
        g.points,
        g.wall_neighbours,
        b.fields,
        b.exchange,
    )))
}

fn surface_tension(b: &mut Build) -> Option<Box<dyn Effect>> {
    let g = b.geometry;
    SurfaceState::new(g.scene, g.points, b.fields).map(|s| Box::new(s) as Box<dyn Effect>)
}

fn marangoni(b: &mut Build) -> Option<Box<dyn Effect>> {
    let g = b.geometry;
    g.scene.effects.marangoni.as_ref()?;
    let law = SurfaceTensionLaw::of(g.scene).expect("validated: Marangoni needs surface tension");
    b.fields.marangoni_force = Some(vec![Vec2::zeros(); g.points.len()]);
    b.exchange.migration = MigrationScale::of(g.scene, g.points);
    let fixed_points = g.scene.effects.flow.is_none();
    Some(Box::new(MarangoniState::new(law, g.points.n_fluid, fixed_points)))
}
