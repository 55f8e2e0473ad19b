//! `[effects.marangoni]`: takes no keys. It needs a temperature-dependent
//! `[effects.surface_tension]` (its `temperature_coefficient`, which itself needs
//! `[effects.heat]`), whose law it reads.

use std::sync::Arc;

use serde::Deserialize;
use toml::Table;

use super::EFFECT;
use crate::physics::surface_tension::SurfaceTension;
use crate::scene::value_checks::Ctx;
use crate::scene::{read_section, SceneError, Section, SectionKind, SectionValue};
use crate::scene::{HasSections, Record, Resolving};

/// The resolved section: its presence switches the effect on.
#[derive(Debug, Clone, PartialEq)]
pub struct Marangoni;

impl Marangoni {
    /// The scene's section, when it enables Marangoni.
    pub fn of(scene: &impl HasSections) -> Option<&Marangoni> {
        scene.sections().get(EFFECT)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMarangoni {}

pub const SECTION: SectionKind = SectionKind {
    name: EFFECT,
    resolve,
};

impl SectionValue for Marangoni {
    fn to_table(&self) -> Table {
        Table::new()
    }
}

fn resolve(table: &Table, scene: &Resolving, _: &mut Record) -> Result<Section, SceneError> {
    let RawMarangoni {} = read_section(table, scene, EFFECT)?;
    let ctx = Ctx { file: scene.source };
    let key = format!("effects.{EFFECT}");
    match SurfaceTension::of(scene) {
        None => return Err(ctx.err(key, "needs [effects.surface_tension]")),
        Some(st) if st.temperature_coefficient.is_none() => return Err(ctx.err(
            key,
            "needs effects.surface_tension.temperature_coefficient (a temperature-dependent surface tension)",
        )),
        Some(_) => {}
    }
    Ok(Arc::new(Marangoni))
}
