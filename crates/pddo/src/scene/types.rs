//! Resolved scene types: what the physics reads after parsing, defaults and validation.
//!
//! Every physical parameter here was written in the scene file (no silent defaults); numerical
//! parameters carry the defaults of spec §5.14. The TOML keys are documented in docs/scenes.md.

use std::path::PathBuf;

/// One value the scene left out, as `pddo check` prints it.
#[derive(Debug, Clone, PartialEq)]
pub struct Derived {
    /// The dotted scene key.
    pub key: String,
    /// The value, as the scene would write it.
    pub value: String,
    /// Why it takes that value here.
    pub reason: String,
}

/// A fully parsed and validated scene. Two scenes are equal when they resolve to the same
/// values, whichever of them were derived (`derived` is provenance).
#[derive(Debug, Clone)]
pub struct Scene {
    /// File the scene was read from (used in error messages).
    pub source: PathBuf,
    /// Output file stem.
    pub name: String,
    pub description: Option<String>,
    pub domain: Domain,
    pub walls: Walls,
    /// At least one; the first fills the box.
    pub fluids: Vec<Fluid>,
    /// Applied in order; each repaints the points inside it.
    pub regions: Vec<Region>,
    pub initial: Initial,
    pub effects: Effects,
    pub numerics: Numerics,
    /// The numerics the scene left out and the values derived for them (`derive`).
    pub derived: Vec<Derived>,
    pub run: Run,
}

impl PartialEq for Scene {
    fn eq(&self, other: &Scene) -> bool {
        let Scene {
            source,
            name,
            description,
            domain,
            walls,
            fluids,
            regions,
            initial,
            effects,
            numerics,
            derived: _,
            run,
        } = self;
        (source, name, description, domain, walls, fluids)
            == (
                &other.source,
                &other.name,
                &other.description,
                &other.domain,
                &other.walls,
                &other.fluids,
            )
            && (regions, initial, effects, numerics, run)
                == (
                    &other.regions,
                    &other.initial,
                    &other.effects,
                    &other.numerics,
                    &other.run,
                )
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Domain {
    /// Fluid box [Lx, Ly] in m, lower-left corner at the origin.
    pub size: [f64; 2],
    /// Initial lattice spacing dx (m).
    pub spacing: f64,
    /// delta / dx (default 3).
    pub horizon: f64,
    /// Number of fictitious layers around the box (default 3), on the non-periodic sides.
    pub wall_layers: usize,
    /// Whether the box is periodic in x and in y (default neither); periodic sides have no walls.
    pub periodic: [bool; 2],
}

impl Domain {
    /// Whether `side` is a wall, i.e. not on a periodic side.
    pub fn has_wall(&self, side: WallSide) -> bool {
        !self.periodic[side.axis()]
    }
}

/// The four walls of the box; those on periodic sides keep the defaults and are never used.
#[derive(Debug, Clone, PartialEq)]
pub struct Walls {
    pub bottom: Wall,
    pub top: Wall,
    pub left: Wall,
    pub right: Wall,
}

/// Names of the walls, in a fixed order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum WallSide {
    Bottom,
    Top,
    Left,
    Right,
}

impl WallSide {
    pub const ALL: [WallSide; 4] = [WallSide::Bottom, WallSide::Top, WallSide::Left, WallSide::Right];

    /// The axis the wall is normal to: 0 (x) for left and right, 1 (y) for bottom and top.
    pub fn axis(self) -> usize {
        match self {
            WallSide::Left | WallSide::Right => 0,
            WallSide::Bottom | WallSide::Top => 1,
        }
    }

    /// Whether the wall lies at the lower end of its axis (x = 0 or y = 0).
    pub fn is_lower(self) -> bool {
        matches!(self, WallSide::Left | WallSide::Bottom)
    }

    pub fn name(self) -> &'static str {
        match self {
            WallSide::Bottom => "bottom",
            WallSide::Top => "top",
            WallSide::Left => "left",
            WallSide::Right => "right",
        }
    }
}

impl Walls {
    pub fn get(&self, side: WallSide) -> &Wall {
        match side {
            WallSide::Bottom => &self.bottom,
            WallSide::Top => &self.top,
            WallSide::Left => &self.left,
            WallSide::Right => &self.right,
        }
    }

    /// The Dirichlet temperature of a wall (None where it is insulated).
    pub fn dirichlet_temperature(&self, side: WallSide) -> Option<f64> {
        match self.get(side).temperature {
            WallTemperature::Dirichlet(t) => Some(t),
            WallTemperature::Insulated => None,
        }
    }

    /// The Dirichlet temperatures of all walls, in `WallSide::ALL` order.
    pub fn dirichlet_temperatures(&self) -> impl Iterator<Item = f64> + '_ {
        WallSide::ALL
            .into_iter()
            .filter_map(|s| self.dirichlet_temperature(s))
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Wall {
    pub velocity: WallVelocity,
    pub temperature: WallTemperature,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WallVelocity {
    /// "no-slip" (default): zero velocity at the wall.
    NoSlip,
    /// "free-slip": zero normal velocity, free tangential velocity.
    FreeSlip,
    /// [u, v]: no-slip wall moving with this velocity (m/s).
    Moving([f64; 2]),
    /// { slip_length = L }: Navier slip u_t = L du_t/dn at the wall (m), zero normal velocity.
    NavierSlip(f64),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WallTemperature {
    /// "insulated" (default): zero normal heat flux.
    Insulated,
    /// A number: Dirichlet temperature in K.
    Dirichlet(f64),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Fluid {
    pub name: String,
    /// rho0, kg/m^3 (required).
    pub density: f64,
    /// mu, Pa s (required when flow is on).
    pub viscosity: Option<f64>,
    /// c0, m/s; None = estimated by the solver (spec Eqs. 34/38).
    pub sound_speed: Option<f64>,
    /// k, W/(m K) (required when heat is on).
    pub conductivity: Option<f64>,
    /// cp, J/(kg K) (required when heat is on).
    pub heat_capacity: Option<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Region {
    /// Index into `Scene::fluids`.
    pub fluid: usize,
    pub shape: Shape,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    Rectangle { min: [f64; 2], max: [f64; 2] },
    Circle { center: [f64; 2], radius: f64 },
}

impl Shape {
    /// Whether the point lies inside (boundary included).
    pub fn contains(&self, p: [f64; 2]) -> bool {
        match *self {
            Shape::Rectangle { min, max } => {
                p[0] >= min[0] && p[0] <= max[0] && p[1] >= min[1] && p[1] <= max[1]
            }
            Shape::Circle { center, radius } => {
                let dx = p[0] - center[0];
                let dy = p[1] - center[1];
                dx * dx + dy * dy <= radius * radius
            }
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Initial {
    /// Initial velocity of every fluid point (default [0, 0]).
    pub velocity: [f64; 2],
    /// Required when heat is on.
    pub temperature: Option<InitialTemperature>,
    /// Random displacement of the fluid points off the lattice (none by default).
    pub perturbation: Option<Perturbation>,
}

/// Every fluid point is displaced by independent uniform draws in [-amplitude, amplitude] dx
/// per coordinate, from a ChaCha8 stream seeded by `seed` (the same lattice on every machine).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Perturbation {
    /// Fraction of dx, 0 < amplitude < 0.5.
    pub amplitude: f64,
    pub seed: u64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InitialTemperature {
    Uniform(f64),
    /// T(x) = value + gradient . (x - at)
    Linear {
        value: f64,
        at: [f64; 2],
        gradient: [f64; 2],
    },
}

impl InitialTemperature {
    pub fn at(&self, p: [f64; 2]) -> f64 {
        match *self {
            InitialTemperature::Uniform(t) => t,
            InitialTemperature::Linear { value, at, gradient } => {
                value + gradient[0] * (p[0] - at[0]) + gradient[1] * (p[1] - at[1])
            }
        }
    }
}

/// Effects the scene enables, each by its section; an effect left out is off and costs nothing.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Effects {
    /// The sections of the enabled effects, resolved by their owners (`scene::section`).
    pub sections: super::section::Sections,
}

impl Effects {
    /// Names of the enabled effects, in the catalogue's fixed order.
    pub fn enabled(&self) -> Vec<&'static str> {
        self.sections.names().collect()
    }
}

/// How the value of a fictitious point is extrapolated from the fluid average (spec §5.8).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WallExtrapolation {
    /// Eqs. 113/117 as printed: phi_w = 2 phi_wall - phi_avg.
    Mirror,
    /// Weighted linear least-squares fit at the mirror image (spec §5.8 notes).
    Linear,
    /// The member at the mirror image, else a weighted quadratic fit there (`kernels::walls`).
    Quadratic,
}

/// The conductivity of a bond between two materials (`effects::heat::bond_conductivity`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BondConductivity {
    /// 2 k_i k_j / (k_i + k_j), Eq. 112.
    Harmonic,
    /// The bond's pieces in each material in series (fixed points).
    Series,
}

/// How heat conduction advances on fixed points (`effects::heat::implicit`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HeatScheme {
    /// Crank–Nicolson after two backward-Euler steps, one sparse LU per time step.
    Implicit,
    /// Forward Euler (Eq. 111) at the measured stability bound of the assembled operator.
    Explicit,
}

/// The speed that scales the shift of each point (spec Eq. 130, `kernels/shifting.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShiftingSpeed {
    /// alpha = |v|max dt over all fluid points, Eq. 130 as printed.
    Global,
    /// alpha_i = dt times the largest speed among point i and its fluid family members.
    Family,
}

/// The PDDO weight function (spec Eq. 9).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PddoWeight {
    /// exp(-4 |xi|^2 / delta^2), Eq. 9 as printed.
    Gaussian,
    /// The same minus its horizon value, so that members crossing the horizon enter smoothly.
    Tapered,
}

/// Density in the pressure sum of the momentum equation (spec §5.5 and §5.5.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PressureSum {
    /// (1/rho_i) sum_j (p_j - p_i) g1 V_j: balances the Laplace jump with the plain colour.
    Own,
    /// sum_j 2/(rho_i + rho_j) (p_j - p_i) g1 V_j: the pair with the density-weighted colour.
    Arithmetic,
    /// sum_j (1/rho_ij) (p_j - p_i) g1 V_j, rho_ij harmonic: the literal reading of the paper;
    /// it cannot balance a Laplace jump at high density ratio (spec §5.5.1).
    Harmonic,
}

/// The discrete pressure gradient of the momentum equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PressureGradient {
    /// -(1/rho_i) sum_j w_ij (p_j - p_i) g1 V_j with own-pressure wall ghosts (spec §5.5).
    Difference,
    /// The volume-weighted adjoint of the continuity's divergence, walls included
    /// (`physics/flow/adjoint.rs`); one fluid.
    Adjoint,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Numerics {
    /// Fixed dt (s); None = adaptive from the limits of the enabled effects.
    pub time_step: Option<f64>,
    /// Coefficient of the acoustic limit (Eq. 123), default 0.25.
    pub cfl: f64,
    /// C of Eq. 129, 0 = off (default 0.01).
    pub shifting: f64,
    /// The speed in alpha of Eq. 130 (default global).
    pub shifting_speed: ShiftingSpeed,
    /// delta of the same-phase density diffusion (`effects::flow`), 0 = off (default).
    pub density_diffusion: f64,
    /// eta of Eq. 34: the density variation the estimated sound speeds allow (default 0.01).
    pub density_variation: f64,
    /// Steps between MLS smoothing, 0 = off (default 20).
    pub mls_every: usize,
    /// Whether the MLS smoothing also smooths the velocity (default: with the difference form).
    pub mls_velocity: bool,
    /// Wall extrapolation rule of the velocity and pressure (default linear).
    pub wall_extrapolation: WallExtrapolation,
    /// Wall extrapolation rule of the temperature (default: `wall_extrapolation` when the
    /// scene writes it, else quadratic on fixed points and linear with flow).
    pub temperature_extrapolation: WallExtrapolation,
    /// Bond conductivity between materials (default: series on fixed points, harmonic with flow).
    pub bond_conductivity: BondConductivity,
    /// Heat on fixed points (default implicit; with flow the coupled step is explicit).
    pub heat_scheme: HeatScheme,
    /// Take first derivatives from the N = 2 system instead of N = 1 (default false).
    pub second_order_gradient: bool,
    /// Density in the pressure sum (default: own, or arithmetic with the density-weighted colour).
    pub pressure_sum: PressureSum,
    /// The pressure gradient (default: adjoint with one fluid, difference with several).
    pub pressure_gradient: PressureGradient,
    /// PDDO weight (default: tapered with flow, Gaussian on fixed points).
    pub pddo_weight: PddoWeight,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum OutputFormat {
    Vtk,
    Hdf5,
}

impl OutputFormat {
    /// The name a scene writes (`run.outputs`).
    pub fn name(self) -> &'static str {
        match self {
            OutputFormat::Vtk => "vtk",
            OutputFormat::Hdf5 => "hdf5",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// Simulated end time (s); 0 writes the initial state only.
    pub end_time: f64,
    /// Simulated seconds between snapshots (default: `end_time`, or 1.0 when `end_time` is 0).
    pub output_interval: f64,
    /// Default: both.
    pub outputs: Vec<OutputFormat>,
    /// How the `.vtu` arrays are stored (default zlib-compressed).
    pub vtk_encoding: VtkEncoding,
}

/// The binary encoding of the `.vtu` arrays (inline, base64).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VtkEncoding {
    /// vtkZLibDataCompressor blocks (about 0.3 of the raw size).
    Zlib,
    /// Uncompressed.
    Base64,
}
