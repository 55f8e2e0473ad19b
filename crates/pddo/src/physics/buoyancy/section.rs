//! `[effects.buoyancy]`: `expansion` (beta, 1/K) and `reference_temperature` (T0, K), both
//! required; it needs `[effects.heat]` and `[effects.gravity]`, and rho0 (1 - beta (T - T0))
//! must stay positive over the temperatures the scene reaches.

use std::sync::Arc;

use serde::Deserialize;
use toml::{Table, Value};

use super::EFFECT;
use crate::physics::gravity::Gravity;
use crate::physics::heat::{temperature_bounds, Heat};
use crate::scene::value_checks::{num, Ctx};
use crate::scene::{read_section, SceneError, Section, SectionKind, SectionValue};
use crate::scene::{HasSections, Record, Resolving};

/// The resolved section.
#[derive(Debug, Clone, PartialEq)]
pub struct Buoyancy {
    /// beta (1/K).
    pub expansion: f64,
    /// T0 (K), where the density is rho0.
    pub reference_temperature: f64,
}

impl Buoyancy {
    /// The scene's section, when it enables buoyancy.
    pub fn of(scene: &impl HasSections) -> Option<&Buoyancy> {
        scene.sections().get(EFFECT)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBuoyancy {
    expansion: f64,
    reference_temperature: f64,
}

pub const SECTION: SectionKind = SectionKind {
    name: EFFECT,
    resolve,
};

impl SectionValue for Buoyancy {
    fn to_table(&self) -> Table {
        Table::from_iter([
            ("expansion".to_string(), Value::Float(self.expansion)),
            (
                "reference_temperature".to_string(),
                Value::Float(self.reference_temperature),
            ),
        ])
    }
}

fn resolve(table: &Table, scene: &Resolving, _: &mut Record) -> Result<Section, SceneError> {
    let raw: RawBuoyancy = read_section(table, scene, EFFECT)?;
    let ctx = Ctx { file: scene.source };
    let key = |k: &str| format!("effects.{EFFECT}.{k}");
    let expansion = ctx.finite(&key("expansion"), raw.expansion)?;
    let t0 = ctx.temperature(&key("reference_temperature"), raw.reference_temperature)?;
    let missing: Vec<&str> = [
        ("[effects.heat]", Heat::of(scene).is_none()),
        ("[effects.gravity]", Gravity::of(scene).is_none()),
    ]
    .into_iter()
    .filter_map(|(name, absent)| absent.then_some(name))
    .collect();
    if !missing.is_empty() {
        return Err(ctx.err(
            format!("effects.{EFFECT}"),
            format!(
                "needs {} (the temperature and the gravity it scales)",
                missing.join(" and ")
            ),
        ));
    }
    if let Some((low, high)) = temperature_bounds(scene.into()) {
        for t in [low, high] {
            let factor = 1.0 - expansion * (t - t0);
            if factor <= 0.0 {
                return Err(ctx.err(
                    key("expansion"),
                    format!(
                        "rho0 (1 - expansion (T - reference_temperature)) falls to {} rho0 at T = {} K, \
                         within the temperatures of the scene ({} to {} K); it must stay positive",
                        num(factor),
                        num(t),
                        num(low),
                        num(high)
                    ),
                ));
            }
        }
    }
    Ok(Arc::new(Buoyancy {
        expansion,
        reference_temperature: t0,
    }))
}
