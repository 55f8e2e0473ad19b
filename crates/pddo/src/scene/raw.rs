//! Raw serde mirror of the scene file: exactly the accepted keys, nothing resolved yet.
//!
//! Every table denies unknown keys. Optional keys are `Option`s here; their defaults are
//! filled in by `validate`, which also checks every value. The format:
//!
//! ```toml
//! name = "marangoni_layer"     # output file stem (required; non-empty, no path separators)
//! description = "..."          # optional
//! [domain]
//! size = [5.76e-3, 5.76e-3]    # fluid box [Lx, Ly] in m, lower-left corner at (0, 0) (required)
//! spacing = 9.0e-5             # initial lattice spacing dx (required)
//! horizon = 3.0                # delta/dx, default 3
//! wall_layers = 3              # fictitious layers around the box, default 3
//! periodic = ["x"]             # periodic directions ("x", "y"), default none; no walls there
//! [walls.bottom]               # also top, left, right; every table and key optional
//!                              # (left/right must be absent when periodic in x, bottom/top in y)
//! velocity = "no-slip"         # "no-slip" (default) | "free-slip" | [u, v] (moving no-slip wall)
//!                              # | { slip_length = 1e-3 } (Navier slip, m)
//! temperature = 289.424        # number = Dirichlet (K) | "insulated" (default)
//! [[fluids]]                   # at least one; the first fills the box
//! name = "left"
//! density = 250.0              # required
//! viscosity = 0.012            # required when [effects.flow] is on
//! sound_speed = 1.666          # optional
//! conductivity = 1.2e-6        # required when [effects.heat] is on
//! heat_capacity = 0.5e-4       # required when [effects.heat] is on
//! [[regions]]                  # each repaints the points inside it, in order
//! fluid = "right"
//! rectangle = { min = [2.88e-3, 0.0], max = [5.76e-3, 5.76e-3] }
//! # or circle = { center = [x, y], radius = r }
//! [initial]
//! velocity = [0.0, 0.0]        # default [0, 0]
//! temperature = 290.0          # or { value = 290.0, at = [x, y], gradient = [gx, gy] }
//! perturbation = { amplitude = 0.2, seed = 1 }  # optional: random displacement of every
//!                              # fluid point, uniform in [-a, a] dx per coordinate, 0 < a < 0.5
//! [effects.heat]               # present = on; no keys
//! [effects.flow]               # no keys
//! [effects.gravity]            # acceleration = [0.0, -9.81] (required)
//! [effects.surface_tension]    # coefficient (required); colour = "plain" (default) |
//!                              # "density-weighted"; normals = "smoothed" (default) |
//!                              # "raw"; curvature = "reliable-family" (default) |
//!                              # "kernel-fraction"; force_curvature = "interface"
//!                              # | "point" (default "interface" with the density-
//!                              # weighted colour, else "point"); temperature_coefficient and
//!                              # reference_temperature (both or neither)
//! [effects.marangoni]          # no keys
//! [effects.wetting]            # contact_angle, fluid (required); walls (default all four);
//!                              # wall_colour = "none" (default) | "contact-angle";
//!                              # prescribed_normal = "own-height" (default) |
//!                              # "continued-cap"; on no-slip walls Navier slip of
//!                              # slip_length (m, default dx) within slip_band (m, default
//!                              # the horizon; 0 = none) of each contact line
//! [numerics]
//! time_step = 1.0e-5           # optional fixed dt
//! cfl = 0.25                   # default 0.25
//! shifting = 0.01              # default 0.01
//! shifting_speed = "global"    # "global" (Eq. 130, default) | "family"
//! density_diffusion = 0.1      # delta of the same-phase density diffusion, default 0 (off)
//! density_variation = 0.01     # eta of Eq. 34 for estimated sound speeds, default 0.01
//! mls_every = 20               # default 20
//! wall_extrapolation = "linear"  # velocity and pressure: "linear" (default) | "quadratic" | "mirror"
//! temperature_extrapolation = "quadratic"  # default: wall_extrapolation if written, else
//!                              # "quadratic" on fixed points, "linear" with flow
//! bond_conductivity = "series"  # "series" (default on fixed points) | "harmonic" (with flow)
//! heat_scheme = "implicit"     # fixed points: "implicit" (default) | "explicit"
//! second_order_gradient = false  # default false
//! pressure_sum = "own"         # "own" | "arithmetic" | "harmonic"; default "own", or
//!                              # "arithmetic" with the density-weighted colour
//! pddo_weight = "tapered"      # "gaussian" | "tapered"; default "tapered" with flow
//! [run]
//! end_time = 0.1               # required
//! output_interval = 0.01       # default: end_time, or 1.0 when end_time = 0
//! outputs = ["vtk", "hdf5"]    # default both; may be empty
//! vtk_encoding = "zlib"        # "zlib" (default) | "base64" (uncompressed)
//! ```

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

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawEffects {
    pub heat: Option<RawNoKeys>,
    pub flow: Option<RawNoKeys>,
    pub gravity: Option<RawGravity>,
    pub surface_tension: Option<RawSurfaceTension>,
    pub marangoni: Option<RawNoKeys>,
    pub wetting: Option<RawWetting>,
}

/// An effect table that takes no keys: its presence switches the effect on.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawNoKeys {}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGravity {
    pub acceleration: [f64; 2],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSurfaceTension {
    pub coefficient: f64,
    pub colour: Option<String>,
    pub normals: Option<String>,
    pub curvature: Option<String>,
    pub force_curvature: Option<String>,
    pub temperature_coefficient: Option<f64>,
    pub reference_temperature: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawWetting {
    pub contact_angle: f64,
    pub fluid: String,
    pub walls: Option<Vec<String>>,
    pub wall_colour: Option<String>,
    pub prescribed_normal: Option<String>,
    pub slip_length: Option<f64>,
    pub slip_band: Option<f64>,
}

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
    pub wall_extrapolation: Option<String>,
    pub temperature_extrapolation: Option<String>,
    pub bond_conductivity: Option<String>,
    pub heat_scheme: Option<String>,
    pub second_order_gradient: Option<bool>,
    pub pressure_sum: Option<String>,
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
