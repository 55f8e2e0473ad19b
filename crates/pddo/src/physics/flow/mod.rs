//! Weakly compressible two-phase flow (spec §3.1–3.4, §4.1–4.3, §5.3–5.5, §5.10).
//!
//! Continuity (Eq. 95):   drho_i/dt = -rho_i sum_j (v_j - v_i) . g1(xi_ij) V_j
//! Equation of state (Eq. 96, alpha = 1):   p_i = c0_i^2 (rho_i - rho0_i) + p0, p0 = eta B for all
//! fluids (Eq. 97 [R]), B = rho0 c0^2 the common scale (Eq. 38).
//! Momentum (§5.5, force-balanced form):
//!   a_i = -(1/rho_i) sum_j w_ij (p_j - p_i) g1 V_j + (1/rho_i) sum_j mu_ij (v_j - v_i) (g2^20 + g2^02) V_j
//!         + F_s,i / rho_i + b,
//! mu_ij = 2 mu_i mu_j / (mu_i + mu_j), w_ij = 1 (own), 2 rho_i / (rho_i + rho_j) (arithmetic) or
//! rho_i / rho_ij (harmonic rho_ij, §5.5.1); with one fluid by default the continuity's adjoint
//! (`adjoint.rs`) instead, the loop below then adding viscosity and the wall-gap pressure only.
//! Wall bonds (j fictitious, inward wall normal n, d_i the point's distance to the wall, d0 = dx/2):
//!   p_ij - p_i = [(I - n n) G_i + ((rho_i b + f_i) . n) n] . xi_ij +
//!   rho_i c0_i^2 max(0, d0 / max(d_i, d0 / 10) - 1),  rho_j = rho_i,
//! one ghost value per bond from the point's own pressure (G_i its same-phase least-squares
//! gradient, f_i its interface force) with the wall's Neumann condition, plus the wall-gap
//! pressure of the half cell; a bond to a coloured fictitious point of another colour k adds
//! w_ik gamma_i kappa_i (`WallJump`). Density diffusion within each phase (delta-SPH, Antuono et
//! al. 2010; per phase as Hammani et al. 2020), delta = `numerics.density_diffusion`:
//!   drho_i/dt += delta c0_i (delta_h / 2) sum_{j same phase}
//!                 2 [rho_j - rho_i - (G_i + G_j) . xi_ij / 2] (xi_ij . g1_ij) V_j / |xi_ij|^2.
//! A point whose own-phase members span no plane relaxes to their mean pressure (rate c0_i/delta).
//! Sound speeds (Eqs. 34/38): B = max(Delta p / eta, rho_dense |v|max^2 / eta), Delta p the
//! largest of gamma / R and rho_dense |g| Ly, c0 = sqrt(B / rho0) for fluids without
//! `sound_speed`. Time-step limits: acoustic cfl dx / (c_max + |v|max) (Eq. 123), viscous
//! 0.125 dx^2 / nu_max (Eq. 124). Derivations and measurements: `docs/method/flow.md`.

pub mod adjoint;
pub mod diagnostics;
pub mod section;
pub(crate) mod state;

use super::{DrivingPressure, DtLimit, Term};
use crate::kernels::neighbours::NeighbourList;
use crate::kernels::operators::Operators;
use crate::kernels::points::inward_normal;
use crate::kernels::points::MaterialPoints;
use crate::kernels::walls::NO_COLOUR;
use crate::physics::fields::FieldKey;
use crate::scene::{PressureGradient, PressureSum, Scene, SceneError, WallSide, WallVelocity};
use crate::Vec2;
use rayon::prelude::*;

pub use section::Flow;

/// Name of the effect in scenes, plans and reports.
pub const EFFECT: &str = "flow";

/// Density (kg/m^3) of every point.
pub const DENSITY: FieldKey<f64> = FieldKey::scalar("density", "kg/m^3");
/// Pressure (Pa) of every point.
pub const PRESSURE: FieldKey<f64> = FieldKey::scalar("pressure", "Pa");
/// Velocity (m/s) of every point.
pub const VELOCITY: FieldKey<Vec2> = FieldKey::vector("velocity", "m/s");
/// All forces per unit mass (m/s^2), the one array of the last evaluation (filled for the
/// outputs; the first half kick of a restart uses it).
pub const ACCELERATION: FieldKey<Vec2> = FieldKey::vector("acceleration", "m/s^2");

/// Terms this effect adds to the step.
pub const TERMS: &[Term] = &[
    Term {
        effect: "flow",
        name: "continuity -rho sum (v_j - v_i) . g1 V_j",
        equation: "Eq. 95",
    },
    Term {
        effect: "flow",
        name: "linear equation of state, common background pressure",
        equation: "Eqs. 96-97",
    },
    Term {
        effect: "flow",
        name: "pressure gradient -(1/rho) sum w_ij (p_j - p_i) g1 V_j",
        equation: "§5.5",
    },
    Term {
        effect: "flow",
        name: "viscosity (1/rho) sum mu_ij (v_j - v_i) (g2^20 + g2^02) V_j",
        equation: "Eqs. 109-110",
    },
    Term {
        effect: "flow",
        name: "velocity Verlet, shifting, MLS smoothing",
        equation: "§5.9, Eqs. 128-141",
    },
];

/// The pressure term of `numerics.pressure_gradient = "adjoint"` (`adjoint.rs`).
const ADJOINT_PRESSURE: Term = Term {
    effect: "flow",
    name: "pressure gradient -(1/rho) G(p - p_h), G the adjoint of the continuity's divergence",
    equation: "§5.5, adjoint form",
};

/// The flow's terms in `scene` (none without `[effects.flow]`).
pub fn terms(scene: &Scene) -> Vec<Term> {
    let mut terms = super::terms_when(crate::physics::flow::Flow::of(&scene).is_some(), TERMS);
    if scene.numerics.pressure_gradient == PressureGradient::Adjoint {
        for term in terms.iter_mut().filter(|t| t.equation == "§5.5") {
            *term = ADJOINT_PRESSURE;
        }
    }
    terms
}

/// What the flow accelerations read.
#[derive(Clone, Copy)]
pub struct AccelerationInput<'a> {
    pub points: &'a MaterialPoints,
    pub neighbours: &'a NeighbourList,
    pub operators: &'a Operators,
    /// Velocity of every point (fictitious ones from the wall conditions).
    pub velocity: &'a [Vec2],
    /// Pressure of every point.
    pub pressure: &'a [f64],
    /// `wall_sides[r]`: the wall fictitious row r lies behind (its pressure per bond, see the
    /// module notes).
    pub wall_sides: &'a [WallSide],
    /// Density of the fluid points.
    pub density: &'a [f64],
    /// Body acceleration b (gravity).
    pub body: Vec2,
    /// A body acceleration of each fluid point on top of b (`Exchange::body_acceleration`).
    pub body_acceleration: Option<&'a [Vec2]>,
    /// The interface forces per unit volume of the fluid points, for the wall condition.
    pub interface_force: Option<&'a [Vec2]>,
    /// The Laplace jump the wall bonds carry where the fictitious points have a colour.
    pub wall_jump: Option<WallJump<'a>>,
}

/// With coloured fictitious points (`physics/wetting.rs`, `wall_colour = "contact-angle"`): a
/// wall bond from fluid point i to a fictitious point of another colour k carries the jump
/// p_k - p_i = gamma_i kappa_i of the surface force at i, with the pressure-sum weight of the
/// pair (rho_j the rest density of k), as the cross-phase fluid pairs do.
#[derive(Clone, Copy)]
pub struct WallJump<'a> {
    /// The colour of each fictitious point (`NO_COLOUR` for none).
    pub colour: &'a [u8],
    /// gamma_i kappa_i of each fluid point (0 where no surface force acts).
    pub jump: &'a [f64],
}

/// w_ij of the pressure sum (module notes).
fn pair_weight(sum: PressureSum, rho_i: f64, rho_j: f64) -> f64 {
    match sum {
        PressureSum::Own => 1.0,
        PressureSum::Arithmetic => 2.0 * rho_i / (rho_i + rho_j),
        PressureSum::Harmonic => (rho_i + rho_j) / (2.0 * rho_j),
    }
}

/// Per-fluid constants of the flow.
#[derive(Debug, Clone, PartialEq)]
pub struct FlowModel {
    pub rest_density: Vec<f64>,
    pub sound_speed: Vec<f64>,
    pub viscosity: Vec<f64>,
    /// mu_ij = 2 mu_i mu_j / (mu_i + mu_j) of fluids i and j at `i * fluids + j`.
    pub pair_viscosity: Vec<f64>,
    pub background_pressure: f64,
    pub pressure_sum: PressureSum,
    /// delta of the density diffusion (0: off).
    pub density_diffusion: f64,
    /// How the sound speeds were obtained, for `pddo check`.
    pub sound_speed_origin: String,
}

impl FlowModel {
    /// Sound speeds from the scene or Eqs. 34/38, with `driving` the largest pressure difference
    /// the scene's effects drive the flow with (`registry::flow_model`).
    pub fn new(scene: &Scene, driving: Option<DrivingPressure>) -> Result<FlowModel, SceneError> {
        let eta = scene.numerics.density_variation;
        let rho0: Vec<f64> = scene.fluids.iter().map(|f| f.density).collect();
        let dense = rho0.iter().copied().fold(0.0, f64::max);
        let given = scene
            .fluids
            .iter()
            .filter_map(|f| Some(f.density * f.sound_speed?.powi(2)));
        let given_scale = given.fold(0.0, f64::max);
        let (scale, origin) = if given_scale > 0.0 {
            (
                given_scale,
                "B = max rho0 c0^2 of the fluids that give sound_speed (Eq. 38)".to_string(),
            )
        } else {
            let (dp, why) = driving.map_or((0.0, "none".to_string()), |d| (d.pressure, d.reason));
            let v = max_prescribed_speed(scene);
            let kinematic = dense * v * v / eta;
            if dp <= 0.0 && kinematic <= 0.0 {
                return Err(SceneError::new(
                    &scene.source,
                    "fluids[0].sound_speed",
                    "required: no surface tension, gravity, moving wall or initial velocity drives the \
                     flow, so it cannot be estimated (spec Eqs. 34/38)",
                ));
            }
            if dp / eta >= kinematic {
                (
                    dp / eta,
                    format!("B = Delta p / {eta} with Delta p = {dp:.4e} Pa ({why}) (Eqs. 34/38)"),
                )
            } else {
                (
                    kinematic,
                    format!("B = rho0 |v|max^2 / {eta} with |v|max = {v:.4e} m/s (Eqs. 34/38)"),
                )
            }
        };
        let sound_speed = scene
            .fluids
            .iter()
            .map(|f| f.sound_speed.unwrap_or_else(|| (scale / f.density).sqrt()))
            .collect();
        let viscosity: Vec<f64> = scene
            .fluids
            .iter()
            .map(|f| f.viscosity.expect("validated: flow needs viscosity"))
            .collect();
        let pair_viscosity = viscosity
            .iter()
            .flat_map(|&mu_i| {
                viscosity.iter().map(move |&mu_j| {
                    if mu_i + mu_j > 0.0 {
                        2.0 * mu_i * mu_j / (mu_i + mu_j)
                    } else {
                        0.0
                    }
                })
            })
            .collect();
        Ok(FlowModel {
            rest_density: rho0,
            sound_speed,
            viscosity,
            pair_viscosity,
            background_pressure: eta * scale,
            pressure_sum: scene.numerics.pressure_sum,
            density_diffusion: scene.numerics.density_diffusion,
            sound_speed_origin: origin,
        })
    }

    /// Eq. 96 with alpha = 1.
    pub fn pressure_of(&self, phase: u8, rho: f64) -> f64 {
        let k = phase as usize;
        self.sound_speed[k].powi(2) * (rho - self.rest_density[k]) + self.background_pressure
    }

    /// Pressures of the fluid points from their densities.
    pub fn equation_of_state(&self, points: &MaterialPoints, density: &[f64], pressure: &mut [f64]) {
        pressure[..points.n_fluid]
            .par_iter_mut()
            .zip(density.par_iter().zip(&points.phase[..points.n_fluid]))
            .for_each(|(p, (&rho, &phase))| *p = self.pressure_of(phase, rho));
    }

    /// drho/dt of every fluid point (Eq. 95) plus the density diffusion within each phase;
    /// a point whose own-phase members span no plane (a droplet below the resolution) relaxes to
    /// the density of its members' mean pressure.
    /// `gradient` is scratch for the same-phase density gradients.
    #[allow(clippy::too_many_arguments)]
    pub fn continuity(
        &self,
        points: &MaterialPoints,
        neighbours: &NeighbourList,
        operators: &Operators,
        velocity: &[Vec2],
        density: &[f64],
        pressure: &[f64],
        gradient: &mut Vec<Vec2>,
        rate: &mut [f64],
    ) {
        let g = &operators.gradient;
        let n_fluid = points.n_fluid;
        let coefficient = self.density_diffusion;
        if coefficient > 0.0 {
            gradient.resize(n_fluid, Vec2::zeros());
            let phase = &points.phase;
            gradient.par_iter_mut().enumerate().for_each(|(i, out)| {
                let members = neighbours.of(i);
                let own_phase_only = members
                    .iter()
                    .all(|&j| (j as usize) < n_fluid && phase[j as usize] == phase[i]);
                *out = if own_phase_only {
                    // the PDDO gradient, exact for linear fields on a family of one phase
                    operators.gradient_at(neighbours, 0, density, i)
                } else {
                    same_phase_gradient(points, members, density, i)
                };
            });
        }
        let gradient: &[Vec2] = gradient;
        let (x, phase) = (&points.position, &points.phase);
        rate.par_iter_mut().enumerate().for_each(|(i, out)| {
            let vi = velocity[i];
            let mut divergence = 0.0;
            let mut diffusion = 0.0;
            let mut own_moment = nalgebra::Matrix2::zeros();
            for (b, &j) in neighbours.range(i).zip(neighbours.of(i)) {
                let j = j as usize;
                divergence += (velocity[j] - vi).dot(&g[b]);
                let same = j < n_fluid && phase[j] == phase[i];
                if same {
                    let xi = points.periodicity.bond(x[i], x[j]);
                    own_moment += xi * xi.transpose();
                    if coefficient > 0.0 {
                        let residual = density[j] - density[i] - 0.5 * (gradient[i] + gradient[j]).dot(&xi);
                        diffusion += 2.0 * residual * xi.dot(&g[b]) / xi.norm_squared();
                    }
                }
            }
            let c0 = self.sound_speed[phase[i] as usize];
            let members = neighbours.of(i);
            let unresolved = own_moment.determinant() <= 1e-6 * own_moment.trace().powi(2);
            if unresolved && !members.is_empty() {
                // its own phase spans no plane here (a droplet below the resolution): pressure
                // equilibrium with its members over the acoustic time delta / c0 (module header)
                let k = phase[i] as usize;
                let surrounding: f64 = members.iter().map(|&j| pressure[j as usize]).sum();
                let p = surrounding / members.len() as f64;
                let equilibrium = self.rest_density[k] + (p - self.background_pressure) / (c0 * c0);
                *out = (equilibrium - density[i]) * c0 / points.horizon;
                return;
            }
            *out = -density[i] * divergence + coefficient * c0 * 0.5 * points.horizon * diffusion;
        });
    }

    /// Pressure gradient, viscosity and body force into `acceleration` (overwritten).
    pub fn acceleration(&self, input: &AccelerationInput, acceleration: &mut [Vec2]) {
        let AccelerationInput {
            points,
            neighbours,
            operators,
            velocity,
            pressure,
            wall_sides,
            density,
            body,
            body_acceleration,
            interface_force,
            wall_jump,
        } = *input;
        let n_fluid = points.n_fluid;
        let (g, lap) = (&operators.gradient, &operators.laplacian);
        let phase = &points.phase;
        let rest_gap = points.rest_gap();
        let fluids = self.viscosity.len();
        acceleration.par_iter_mut().enumerate().for_each(|(i, out)| {
            let (rho_i, p_i, v_i) = (density[i], pressure[i], velocity[i]);
            let mu_i = self.viscosity[phase[i] as usize];
            let c_i = self.sound_speed[phase[i] as usize];
            let mut pressure_sum = Vec2::zeros();
            let mut viscous_sum = Vec2::zeros();
            let members = neighbours.of(i);
            let tangential = if members.iter().any(|&j| j as usize >= n_fluid) {
                same_phase_gradient(points, members, pressure, i)
            } else {
                Vec2::zeros()
            };
            let body = match body_acceleration {
                Some(extra) => body + extra[i],
                None => body,
            };
            // the force per unit volume the wall's normal pressure gradient balances
            let normal_force = rho_i * body + interface_force.map_or(Vec2::zeros(), |f| f[i]);
            // the coloured walls' jump at i, where a surface force acts there
            let jump = wall_jump.filter(|walls| walls.jump[i] != 0.0);
            for (b, &j) in neighbours.range(i).zip(members) {
                let j = j as usize;
                if let Some(walls) = jump.filter(|_| j >= n_fluid) {
                    let colour = walls.colour[j - n_fluid];
                    if colour != NO_COLOUR && colour != phase[i] {
                        let rho_k = self.rest_density[colour as usize];
                        pressure_sum += pair_weight(self.pressure_sum, rho_i, rho_k) * walls.jump[i] * g[b];
                    }
                }
                let (mu_ij, rho_j, dp) = if j < n_fluid {
                    let mu = self.pair_viscosity[phase[i] as usize * fluids + phase[j] as usize];
                    (mu, density[j], pressure[j] - p_i)
                } else {
                    let side = wall_sides[j - n_fluid];
                    let n = inward_normal(side);
                    let xi = points.periodicity.bond(points.position[i], points.position[j]);
                    let slope = tangential - tangential.dot(&n) * n + normal_force.dot(&n) * n;
                    let gap = points.distance_inside(side, points.position[i]);
                    let squeeze = rho_i * c_i * c_i * (rest_gap / gap.max(0.1 * rest_gap) - 1.0).max(0.0);
                    (mu_i, rho_i, slope.dot(&xi) + squeeze)
                };
                pressure_sum += pair_weight(self.pressure_sum, rho_i, rho_j) * dp * g[b];
                viscous_sum += mu_ij * lap[b] * (velocity[j] - v_i);
            }
            *out = (viscous_sum - pressure_sum) / rho_i + body;
        });
    }

    /// Largest sound speed.
    pub fn max_sound_speed(&self) -> f64 {
        self.sound_speed.iter().copied().fold(0.0, f64::max)
    }

    /// Eqs. 123–124 for the current largest speed.
    pub fn dt_limits(&self, spacing: f64, cfl: f64, max_speed: f64) -> [DtLimit; 2] {
        let nu = self
            .viscosity
            .iter()
            .zip(&self.rest_density)
            .map(|(mu, rho)| mu / rho)
            .fold(0.0, f64::max);
        [
            DtLimit {
                effect: "flow",
                name: "acoustic cfl dx / (c_max + |v|max) (Eq. 123)",
                value: cfl * spacing / (self.max_sound_speed() + max_speed),
            },
            DtLimit {
                effect: "flow",
                name: "viscous 0.125 dx^2 / nu_max (Eq. 124)",
                value: if nu > 0.0 {
                    0.125 * spacing * spacing / nu
                } else {
                    f64::INFINITY
                },
            },
        ]
    }
}

/// Largest speed the scene prescribes (initial velocity, moving walls).
pub fn max_prescribed_speed(scene: &Scene) -> f64 {
    let initial = Vec2::new(scene.initial.velocity[0], scene.initial.velocity[1]).norm();
    WallSide::ALL
        .iter()
        .map(|&s| match scene.walls.get(s).velocity {
            WallVelocity::Moving(v) => Vec2::new(v[0], v[1]).norm(),
            _ => 0.0,
        })
        .fold(initial, f64::max)
}

/// Weighted least-squares gradient of `field` at fluid point i from its fluid members of its
/// own phase, anchored at f_i: G minimises sum_j w_j (f_j - f_i - G . xi_ij)^2 with
/// w_j = exp(-(|xi_ij| / h)^2), h = delta / 3; zero if those members span no plane.
fn same_phase_gradient(points: &MaterialPoints, members: &[u32], field: &[f64], i: usize) -> Vec2 {
    let h = points.horizon / 3.0;
    let (x, phase) = (&points.position, &points.phase);
    let mut moment = nalgebra::Matrix2::zeros();
    let mut rhs = Vec2::zeros();
    for &j in members {
        let j = j as usize;
        if j >= points.n_fluid || phase[j] != phase[i] {
            continue;
        }
        let xi = points.periodicity.bond(x[i], x[j]) / h;
        let w = (-xi.norm_squared()).exp();
        moment += w * xi * xi.transpose();
        rhs += w * (field[j] - field[i]) * xi;
    }
    if moment.determinant() <= 1e-6 * moment.trace().powi(2) {
        return Vec2::zeros();
    }
    moment
        .try_inverse()
        .map_or(Vec2::zeros(), |inverse| inverse * rhs / h)
}
