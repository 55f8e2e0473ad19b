//! `[effects.wetting]`: `contact_angle` (degrees, inside `fluid`) and `fluid` required; `walls`
//! (default: every wall), `wall_colour`, `prescribed_normal`, and the Navier slip of a no-slip
//! wall near a contact line, `slip_length` (default dx) within `slip_band` (default the horizon).
//! It needs `[effects.surface_tension]` and a wall.

use std::sync::Arc;

use serde::Deserialize;
use toml::{Table, Value};

use super::EFFECT;
use crate::kernels::walls::contact_line::SlipBand;
use crate::physics::surface_tension::SurfaceTension;
use crate::scene::value_checks::{fluid_ref, quoted, Ctx};
use crate::scene::{read_section, SceneError, Section, SectionKind, SectionValue, WallSide};
use crate::scene::{Facts, HasSections, Record, Resolving};

#[derive(Debug, Clone, PartialEq)]
pub struct Wetting {
    /// Equilibrium contact angle in degrees, measured inside `fluid`.
    pub contact_angle: f64,
    /// Index into `Scene::fluids`.
    pub fluid: usize,
    /// The name of that fluid, as the scene writes it.
    pub fluid_name: String,
    /// Walls where the contact angle is prescribed (default: all walls, periodic sides excluded).
    pub walls: Vec<WallSide>,
    /// The colour the fictitious points of those walls carry.
    pub wall_colour: WallColour,
    /// Where the prescribed normal of a band point beside those walls comes from.
    pub prescribed_normal: PrescribedNormal,
    /// Navier slip length (m) of a no-slip wetting wall within `slip_band` of a contact line.
    pub slip_length: f64,
    /// Half-width (m) of that band along the wall; 0 = no slip anywhere.
    pub slip_band: f64,
}

/// The prescribed normal of the band points beside a wetting wall (`physics/wetting.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PrescribedNormal {
    /// The angle at the point's own height above the wall, blended out by Eq. 71 (default).
    OwnHeight,
    /// The cap continued from the first layer's contact crossing through the point, over the
    /// whole transition.
    ContinuedCap,
}

/// The colour of the fictitious points at wetting walls (`physics/wetting.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WallColour {
    /// None (default): the colour gradient beside a wall is one-sided.
    None,
    /// The phase on their side of the interface continued into the wall at the prescribed
    /// angle, with the Laplace jump across it in their ghost pressures.
    ContactAngle,
}

impl Wetting {
    /// The scene's section, when it enables wetting.
    pub fn of(scene: &impl HasSections) -> Option<&Wetting> {
        scene.sections().get(EFFECT)
    }

    /// The Navier slip of the no-slip wetting walls near their contact lines.
    pub fn slip_band(&self) -> SlipBand {
        SlipBand {
            liquid: self.fluid as u8,
            walls: self.walls.clone(),
            slip_length: self.slip_length,
            band: self.slip_band,
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawWetting {
    contact_angle: f64,
    fluid: String,
    walls: Option<Vec<String>>,
    wall_colour: Option<String>,
    prescribed_normal: Option<String>,
    slip_length: Option<f64>,
    slip_band: Option<f64>,
}

pub const SECTION: SectionKind = SectionKind {
    name: EFFECT,
    resolve,
};

impl SectionValue for Wetting {
    fn to_table(&self) -> Table {
        let name = |s: &str| Value::String(s.to_string());
        Table::from_iter([
            ("contact_angle".to_string(), Value::Float(self.contact_angle)),
            ("fluid".to_string(), name(&self.fluid_name)),
            (
                "walls".to_string(),
                Value::Array(self.walls.iter().map(|w| name(w.name())).collect()),
            ),
            (
                "wall_colour".to_string(),
                name(match self.wall_colour {
                    WallColour::None => "none",
                    WallColour::ContactAngle => "contact-angle",
                }),
            ),
            (
                "prescribed_normal".to_string(),
                name(match self.prescribed_normal {
                    PrescribedNormal::OwnHeight => "own-height",
                    PrescribedNormal::ContinuedCap => "continued-cap",
                }),
            ),
            ("slip_length".to_string(), Value::Float(self.slip_length)),
            ("slip_band".to_string(), Value::Float(self.slip_band)),
        ])
    }

    fn declare(&self, facts: &mut Facts) {
        facts.wetting = true;
    }
}

fn resolve(table: &Table, scene: &Resolving, record: &mut Record) -> Result<Section, SceneError> {
    let raw: RawWetting = read_section(table, scene, EFFECT)?;
    let ctx = Ctx { file: scene.source };
    if SurfaceTension::of(scene).is_none() {
        return Err(ctx.err("effects.wetting", "needs [effects.surface_tension]"));
    }
    let (fluids, domain) = (scene.fluids, scene.domain);
    let contact_angle = ctx.within(
        "effects.wetting.contact_angle",
        raw.contact_angle,
        |a| a > 0.0 && a < 180.0,
        "(0, 180) degrees",
    )?;
    let fluid = fluid_ref(&ctx, "effects.wetting.fluid", &raw.fluid, fluids)?;
    if domain.periodic == [true, true] {
        return Err(ctx.err(
            "effects.wetting",
            "needs a wall, but the domain is periodic in x and y (domain.periodic)",
        ));
    }
    let walls = match &raw.walls {
        None => WallSide::ALL
            .into_iter()
            .filter(|&s| domain.has_wall(s))
            .collect(),
        Some(names) if names.is_empty() => {
            return Err(ctx.err(
                "effects.wetting.walls",
                "must not be empty (leave it out for all four walls)",
            ))
        }
        Some(names) => {
            let mut walls = Vec::with_capacity(names.len());
            for (i, name) in names.iter().enumerate() {
                let key = format!("effects.wetting.walls[{i}]");
                let side = WallSide::ALL
                    .into_iter()
                    .find(|s| s.name() == name)
                    .ok_or_else(|| {
                        ctx.err(
                            key.as_str(),
                            format!(
                                "unknown wall {}; walls are: bottom, top, left, right",
                                quoted(name)
                            ),
                        )
                    })?;
                if walls.contains(&side) {
                    return Err(ctx.err(key, format!("duplicate wall {}", quoted(name))));
                }
                if !domain.has_wall(side) {
                    let direction = ["x", "y"][side.axis()];
                    return Err(ctx.err(
                        key,
                        format!(
                            "there is no {} wall: the domain is periodic in {direction} (domain.periodic)",
                            quoted(name)
                        ),
                    ));
                }
                walls.push(side);
            }
            walls
        }
    };
    let wall_colour = ctx.choice(
        "effects.wetting.wall_colour",
        "wall colour",
        raw.wall_colour.as_deref(),
        WallColour::None,
        &[
            ("none", WallColour::None),
            ("contact-angle", WallColour::ContactAngle),
        ],
    )?;
    let prescribed_normal = ctx.choice(
        "effects.wetting.prescribed_normal",
        "prescribed normal",
        raw.prescribed_normal.as_deref(),
        PrescribedNormal::OwnHeight,
        &[
            ("own-height", PrescribedNormal::OwnHeight),
            ("continued-cap", PrescribedNormal::ContinuedCap),
        ],
    )?;
    let slip_length = ctx.positive(
        "effects.wetting.slip_length",
        raw.slip_length.unwrap_or(domain.spacing),
    )?;
    let slip_band = ctx.non_negative(
        "effects.wetting.slip_band",
        raw.slip_band.unwrap_or(domain.horizon * domain.spacing),
    )?;
    record.number(
        raw.slip_length.is_some(),
        "effects.wetting.slip_length",
        slip_length,
        "one spacing, the numerical slip of a VOF cell",
    );
    record.number(
        raw.slip_band.is_some(),
        "effects.wetting.slip_band",
        slip_band,
        "the horizon: the families that reach the contact line",
    );
    Ok(Arc::new(Wetting {
        contact_angle,
        fluid,
        fluid_name: raw.fluid.clone(),
        walls,
        wall_colour,
        prescribed_normal,
        slip_length,
        slip_band,
    }))
}
