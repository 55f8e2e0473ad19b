//! `[effects.surface_tension]`: `coefficient` (gamma0, N/m) required; `colour`, `normals`,
//! `curvature` and `force_curvature` choose the variants of `mod.rs` (the colour from the density
//! ratio when left out, `scene::derive`); `temperature_coefficient` (dgamma/dT, N/(m K)) with
//! `reference_temperature` (K) make gamma linear in T and need `[effects.heat]`. It needs two
//! fluids.

use std::sync::Arc;

use serde::Deserialize;
use toml::{Table, Value};

use super::EFFECT;
use crate::physics::heat::Heat;
use crate::scene::derive;
use crate::scene::value_checks::{spelling, Ctx};
use crate::scene::{read_section, SceneError, Section, SectionKind, SectionValue};
use crate::scene::{Facts, HasSections, Record, Resolving};

/// Colour difference of a cross-phase pair (spec Eqs. 61/62).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ColourDifference {
    /// Eq. 61: 1 for every cross-phase pair (default).
    Plain,
    /// Eq. 62: 2 rho_i / (rho_i + rho_j), for large density ratios.
    DensityWeighted,
}

/// Where the interface normals come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NormalEstimate {
    /// Kernel average of the neighbours' colour gradients (default; see
    /// `physics/surface_tension/mod.rs`).
    Smoothed,
    /// Eq. 63 as printed: the point's own colour gradient.
    Raw,
}

/// How the curvature sum over reliable normals is corrected for the members it leaves out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CurvatureCorrection {
    /// PDDO functions of the family restricted to reliable members: exact for linear normal
    /// fields (default; see `physics/surface_tension/mod.rs`).
    ReliableFamily,
    /// Eq. 77 as printed: divide by the kernel-mass fraction C of the reliable members (Morris 2000).
    KernelFraction,
}

/// Which curvature the normal force F = gamma kappa n delta carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceCurvature {
    /// The curvature of the interface, carried along the normal from each band point (the
    /// default with the density-weighted colour, whose band lies on the heavy side).
    Interface,
    /// kappa** at the point itself, the curvature of the level set through it (Eq. 79 as
    /// printed; the default with the plain colour, whose band is centred on the interface).
    Point,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceTension {
    /// gamma0, N/m (required).
    pub coefficient: f64,
    /// Colour difference (default plain).
    pub colour: ColourDifference,
    /// Normals (default smoothed).
    pub normals: NormalEstimate,
    /// Curvature correction (default reliable-family).
    pub curvature: CurvatureCorrection,
    /// Curvature of the normal force (default: interface with the density-weighted colour,
    /// point with the plain one).
    pub force_curvature: ForceCurvature,
    /// dgamma/dT, N/(m K); None = temperature-independent.
    pub temperature_coefficient: Option<f64>,
    /// T at which gamma = gamma0 (required with temperature_coefficient).
    pub reference_temperature: Option<f64>,
}

impl SurfaceTension {
    /// The scene's section, when it enables surface tension.
    pub fn of(scene: &impl HasSections) -> Option<&SurfaceTension> {
        scene.sections().get(EFFECT)
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSurfaceTension {
    coefficient: f64,
    colour: Option<String>,
    normals: Option<String>,
    curvature: Option<String>,
    force_curvature: Option<String>,
    temperature_coefficient: Option<f64>,
    reference_temperature: Option<f64>,
}

pub const SECTION: SectionKind = SectionKind {
    name: EFFECT,
    resolve,
};

const COLOURS: [(&str, ColourDifference); 2] = [
    ("plain", ColourDifference::Plain),
    ("density-weighted", ColourDifference::DensityWeighted),
];

impl SectionValue for SurfaceTension {
    fn to_table(&self) -> Table {
        let name = |s: &str| Value::String(s.to_string());
        let mut table = Table::from_iter([
            ("coefficient".to_string(), Value::Float(self.coefficient)),
            ("colour".to_string(), name(spelling(&COLOURS, self.colour))),
            (
                "normals".to_string(),
                name(match self.normals {
                    NormalEstimate::Smoothed => "smoothed",
                    NormalEstimate::Raw => "raw",
                }),
            ),
            (
                "curvature".to_string(),
                name(match self.curvature {
                    CurvatureCorrection::ReliableFamily => "reliable-family",
                    CurvatureCorrection::KernelFraction => "kernel-fraction",
                }),
            ),
            (
                "force_curvature".to_string(),
                name(match self.force_curvature {
                    ForceCurvature::Interface => "interface",
                    ForceCurvature::Point => "point",
                }),
            ),
        ]);
        if let Some(c) = self.temperature_coefficient {
            table.insert("temperature_coefficient".to_string(), Value::Float(c));
        }
        if let Some(t) = self.reference_temperature {
            table.insert("reference_temperature".to_string(), Value::Float(t));
        }
        table
    }

    fn declare(&self, facts: &mut Facts) {
        facts.weighted_colour = self.colour == ColourDifference::DensityWeighted;
    }
}

fn resolve(table: &Table, scene: &Resolving, record: &mut Record) -> Result<Section, SceneError> {
    let raw: RawSurfaceTension = read_section(table, scene, EFFECT)?;
    let ctx = Ctx { file: scene.source };
    let fluids = scene.fluids;
    let key = "effects.surface_tension";
    let coefficient = ctx.positive(&format!("{key}.coefficient"), raw.coefficient)?;
    let temperature_coefficient = raw
        .temperature_coefficient
        .map(|c| ctx.finite(&format!("{key}.temperature_coefficient"), c))
        .transpose()?;
    let reference_temperature = raw
        .reference_temperature
        .map(|t| ctx.temperature(&format!("{key}.reference_temperature"), t))
        .transpose()?;
    match (temperature_coefficient, reference_temperature) {
        (Some(_), None) => {
            return Err(ctx.err(
                format!("{key}.reference_temperature"),
                "required with temperature_coefficient",
            ))
        }
        (None, Some(_)) => {
            return Err(ctx.err(
                format!("{key}.temperature_coefficient"),
                "required with reference_temperature",
            ))
        }
        _ => {}
    }
    if fluids.len() < 2 {
        return Err(ctx.err(
            key,
            format!("needs at least 2 fluids (an interface), got {}", fluids.len()),
        ));
    }
    let weighted = derive::weighted_colour(derive::density_ratio(fluids));
    let colour = ctx.choice(
        &format!("{key}.colour"),
        "colour",
        raw.colour.as_deref(),
        COLOURS[usize::from(weighted.value)].1,
        &COLOURS,
    )?;
    record.note(
        raw.colour.is_some(),
        &format!("{key}.colour"),
        COLOURS[usize::from(weighted.value)].0,
        weighted.reason,
    );
    let normals = ctx.choice(
        &format!("{key}.normals"),
        "normals",
        raw.normals.as_deref(),
        NormalEstimate::Smoothed,
        &[
            ("smoothed", NormalEstimate::Smoothed),
            ("raw", NormalEstimate::Raw),
        ],
    )?;
    let curvature = ctx.choice(
        &format!("{key}.curvature"),
        "curvature correction",
        raw.curvature.as_deref(),
        CurvatureCorrection::ReliableFamily,
        &[
            ("reliable-family", CurvatureCorrection::ReliableFamily),
            ("kernel-fraction", CurvatureCorrection::KernelFraction),
        ],
    )?;
    let force_curvature = ctx.choice(
        &format!("{key}.force_curvature"),
        "force curvature",
        raw.force_curvature.as_deref(),
        match colour {
            ColourDifference::DensityWeighted => ForceCurvature::Interface,
            ColourDifference::Plain => ForceCurvature::Point,
        },
        &[
            ("interface", ForceCurvature::Interface),
            ("point", ForceCurvature::Point),
        ],
    )?;
    if temperature_coefficient.is_some() && Heat::of(scene).is_none() {
        return Err(ctx.err(
            format!("{key}.temperature_coefficient"),
            "needs [effects.heat] (a temperature field)",
        ));
    }
    Ok(Arc::new(SurfaceTension {
        coefficient,
        colour,
        normals,
        curvature,
        force_curvature,
        temperature_coefficient,
        reference_temperature,
    }))
}
