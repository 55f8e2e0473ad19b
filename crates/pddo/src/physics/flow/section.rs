//! `[effects.flow]`: takes no keys. It needs a positive `viscosity` of every fluid.

use std::sync::Arc;

use serde::Deserialize;
use toml::Table;

use super::EFFECT;
use crate::scene::value_checks::{num, quoted, Ctx};
use crate::scene::{read_section, SceneError, Section, SectionKind, SectionValue};
use crate::scene::{Facts, HasSections, Record, Resolving};

/// The resolved section: its presence makes the points move.
#[derive(Debug, Clone, PartialEq)]
pub struct Flow;

impl Flow {
    /// The scene's section, when it enables flow.
    pub fn of(scene: &impl HasSections) -> Option<&Flow> {
        scene.sections().get(EFFECT)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFlow {}

pub const SECTION: SectionKind = SectionKind {
    name: EFFECT,
    resolve,
};

impl SectionValue for Flow {
    fn to_table(&self) -> Table {
        Table::new()
    }

    fn declare(&self, facts: &mut Facts) {
        facts.flow = true;
    }
}

fn resolve(table: &Table, scene: &Resolving, _: &mut Record) -> Result<Section, SceneError> {
    let RawFlow {} = read_section(table, scene, EFFECT)?;
    let ctx = Ctx { file: scene.source };
    for (i, fluid) in scene.fluids.iter().enumerate() {
        let key = format!("fluids[{i}].viscosity");
        let who = format!("(fluid {})", quoted(&fluid.name));
        match fluid.viscosity {
            None => return Err(ctx.err(key, format!("required when [effects.flow] is on {who}"))),
            Some(mu) if mu <= 0.0 => {
                return Err(ctx.err(
                    key,
                    format!("must be > 0 when [effects.flow] is on {who}, got {}", num(mu)),
                ))
            }
            Some(_) => {}
        }
    }
    Ok(Arc::new(Flow))
}
