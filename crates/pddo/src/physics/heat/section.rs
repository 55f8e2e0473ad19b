//! `[effects.heat]`: takes no keys. It needs the `conductivity` and `heat_capacity` of every
//! fluid and `initial.temperature`.

use std::sync::Arc;

use serde::Deserialize;
use toml::Table;

use super::EFFECT;
use crate::scene::value_checks::{quoted, Ctx};
use crate::scene::{read_section, SceneError, Section, SectionKind, SectionValue};
use crate::scene::{Facts, HasSections, Record, Resolving};

/// The resolved section: its presence switches conduction on.
#[derive(Debug, Clone, PartialEq)]
pub struct Heat;

impl Heat {
    /// The scene's section, when it enables heat.
    pub fn of(scene: &impl HasSections) -> Option<&Heat> {
        scene.sections().get(EFFECT)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHeat {}

pub const SECTION: SectionKind = SectionKind {
    name: EFFECT,
    resolve,
};

impl SectionValue for Heat {
    fn to_table(&self) -> Table {
        Table::new()
    }

    fn declare(&self, facts: &mut Facts) {
        facts.heat = true;
    }
}

fn resolve(table: &Table, scene: &Resolving, _: &mut Record) -> Result<Section, SceneError> {
    let RawHeat {} = read_section(table, scene, EFFECT)?;
    let ctx = Ctx { file: scene.source };
    for (i, fluid) in scene.fluids.iter().enumerate() {
        for (field, value) in [
            ("conductivity", fluid.conductivity),
            ("heat_capacity", fluid.heat_capacity),
        ] {
            if value.is_none() {
                return Err(ctx.err(
                    format!("fluids[{i}].{field}"),
                    format!(
                        "required when [effects.heat] is on (fluid {})",
                        quoted(&fluid.name)
                    ),
                ));
            }
        }
    }
    if scene.initial.temperature.is_none() {
        return Err(ctx.err("initial.temperature", "required when [effects.heat] is on"));
    }
    Ok(Arc::new(Heat))
}
