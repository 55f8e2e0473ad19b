//! Raw serde mirror of the scene file: exactly the accepted keys, nothing resolved yet.
//!
//! Every table denies unknown keys. Optional keys are `Option`s here; their defaults are
//! filled in by `validate`, which also checks every value. The format, key by key with its
//! default: `docs/scenes.md`.

use serde::Deserialize;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawScene {
    pub name: String,
    pub description: Option<String>,
    pub domain: RawDomain,
    #[serde(default)]
    pub walls: RawWalls,
    pub fluids: Vec<RawFluid>,
    #[serde(default)]
    pub regions: Vec<RawRegion>,
    #[serde(default)]
    pub initial: RawInitial,
    #[serde(default)]
    pub effects: RawEffects,
    #[serde(default)]
    pub numerics: RawNumerics,
    pub run: RawRun,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDomain {
    pub size: [f64; 2],
    pub spacing: f64,
    pub horizon: Option<f64>,
    pub wall_layers: Option<usize>,
    pub periodic: Option<Vec<String>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawWalls {
    pub bottom: Option<RawWall>,
    pub top: Option<RawWall>,
    pub left: Option<RawWall>,
    pub right: Option<RawWall>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawWall {
    pub velocity: Option<RawWallVelocity>,
    pub temperature: Option<RawWallTemperature>,
}

/// `"no-slip"` / `"free-slip"`, a moving-wall velocity `[u, v]` or a Navier slip
/// `{ slip_length = L }`.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub enum RawWallVelocity {
    Named(String),
    Moving([f64; 2]),
    Slip(RawSlip),
}

/// `{ slip_length = L }` (m).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSlip {
    pub slip_length: f64,
}

/// A Dirichlet temperature in K or `"insulated"`.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub enum RawWallTemperature {
    Dirichlet(f64),
    Named(String),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFluid {
    pub name: String,
    pub density: f64,
    pub viscosity: Option<f64>,
    pub sound_speed: Option<f64>,
    pub conductivity: Option<f64>,
    pub heat_capacity: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRegion {
    pub fluid: String,
    pub rectangle: Option<RawRectangle>,
    pub circle: Option<RawCircle>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRectangle {
    pub min: [f64; 2],
    pub max: [f64; 2],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawCircle {
    pub center: [f64; 2],
    pub radius: f64,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawInitial {
    pub velocity: Option<[f64; 2]>,
    pub temperature: Option<RawInitialTemperature>,
    pub perturbation: Option<RawPerturbation>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPerturbation {
    pub amplitude: f64,
    pub seed: u64,
}

/// A uniform temperature or a linear profile.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub enum RawInitialTemperature {
    Uniform(f64),
    Linear(RawLinearTemperature),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLinearTemperature {
    pub value: f64,
    pub at: [f64; 2],
    pub gradient: [f64; 2],
}

/// `[effects]` after the catalogue's sections were taken out (`load.rs`): any key left is an
/// unknown effect.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawEffects {}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawNumerics {
    pub time_step: Option<f64>,
    pub cfl: Option<f64>,
    pub shifting: Option<f64>,
    pub shifting_speed: Option<String>,
    pub density_diffusion: Option<f64>,
    pub density_variation: Option<f64>,
    pub mls_every: Option<usize>,
    pub mls_velocity: Option<bool>,
    pub wall_extrapolation: Option<String>,
    pub temperature_extrapolation: Option<String>,
    pub bond_conductivity: Option<String>,
    pub heat_scheme: Option<String>,
    pub second_order_gradient: Option<bool>,
    pub pressure_sum: Option<String>,
    pub pressure_gradient: Option<String>,
    pub pddo_weight: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRun {
    pub end_time: f64,
    pub output_interval: Option<f64>,
    pub outputs: Option<Vec<String>>,
    pub vtk_encoding: Option<String>,
}
