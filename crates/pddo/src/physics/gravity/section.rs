//! `[effects.gravity]`: `acceleration` (b, m/s^2, a finite pair), required; it needs
//! `[effects.flow]`, which integrates the force.

use std::sync::Arc;

use serde::Deserialize;
use toml::{Table, Value};

use super::EFFECT;
use crate::physics::flow::section::Flow;
use crate::scene::value_checks::Ctx;
use crate::scene::{read_section, SceneError, Section, SectionKind, SectionValue};
use crate::scene::{HasSections, Record, Resolving};

/// The resolved section.
#[derive(Debug, Clone, PartialEq)]
pub struct Gravity {
    /// Body acceleration b (m/s^2).
    pub acceleration: [f64; 2],
}

impl Gravity {
    /// The scene's section, when it enables gravity.
    pub fn of(scene: &impl HasSections) -> Option<&Gravity> {
        scene.sections().get(EFFECT)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGravity {
    acceleration: [f64; 2],
}

pub const SECTION: SectionKind = SectionKind {
    name: EFFECT,
    resolve,
};

impl SectionValue for Gravity {
    fn to_table(&self) -> Table {
        let pair = self.acceleration.iter().map(|&a| Value::Float(a)).collect();
        Table::from_iter([("acceleration".to_string(), Value::Array(pair))])
    }
}

fn resolve(table: &Table, scene: &Resolving, _: &mut Record) -> Result<Section, SceneError> {
    let raw: RawGravity = read_section(table, scene, EFFECT)?;
    let ctx = Ctx { file: scene.source };
    let acceleration = ctx.finite2(&format!("effects.{EFFECT}.acceleration"), raw.acceleration)?;
    if Flow::of(scene).is_none() {
        return Err(ctx.err(format!("effects.{EFFECT}"), "needs [effects.flow]"));
    }
    Ok(Arc::new(Gravity { acceleration }))
}
