//! Weakly compressible two-phase flow (spec §3.1–3.4, §4.1–4.3, §5.3–5.5, §5.10).
//!
//! Continuity (Eq. 95):   drho_i/dt = -rho_i sum_j (v_j - v_i) . g1(xi_ij) V_j
//! Equation of state (Eq. 96, alpha = 1):   p_i = c0_i^2 (rho_i - rho0_i) + p0, with one background
//! pressure p0 = 0.01 B for all fluids (Eq. 97 [R]) and the common scale B = rho0 c0^2 (Eq. 38).
//! Momentum (§5.5, force-balanced form):
//!   a_i = -(1/rho_i) sum_j w_ij (p_j - p_i) g1 V_j + (1/rho_i) sum_j mu_ij (v_j - v_i) (g2^20 + g2^02) V_j
//!         + F_s,i / rho_i + b,
//! with mu_ij = 2 mu_i mu_j / (mu_i + mu_j) (mu_i for fictitious j) and the pressure-sum weight
//! w_ij = 1 (own), 2 rho_i / (rho_i + rho_j) (arithmetic) or rho_i / rho_ij (harmonic rho_ij,
//! the literal reading that cannot balance a Laplace jump, §5.5.1).
//! For a fictitious j, p_j is the pressure of i's own fluid continued behind the wall
//! (`wall_bc::FlowWalls`, one value per fluid) and rho_j = rho_i: the surface force balances the
//! Laplace jump only over the cross-phase fluid pairs of the colour gradient (§5.5.1), and
//! fictitious points carry no colour, so a wall pair must carry no jump. Measured on spec §6.3
//! (`cases/wetting_90.toml`, dx = 2e-3): with one fictitious pressure per point, the gas point
//! next to the liquid foot read the liquid's pressure behind the wall (up to 13 Pa above its own)
//! at weight 1, and the net of its wall and gas terms drove it into the foot at 250-400 m/s^2
//! from t = 0.01 s; the run stopped at t = 0.033 s with a gas point through the wall (0.050 s
//! with one pressure per fluid; issue 4 is still open).
//! Sound speeds (Eqs. 34/38): B = max(Delta p / eta, rho_dense (10 |v|max)^2), eta = 0.01, where
//! Delta p is the largest of gamma / R (2D Young–Laplace of the largest drop, R its area-equivalent
//! radius) and rho_dense |g| Ly; each fluid without `sound_speed` gets c0 = sqrt(B / rho0). When
//! some fluids give `sound_speed`, B is the largest rho0 c0^2 among them.
//! Time-step limits: acoustic cfl dx / (c_max + |v|max) (Eq. 123), viscous 0.125 dx^2 / nu_max
//! (Eq. 124).

use super::{DtLimit, Term};
use crate::neighbours::NeighbourList;
use crate::operators::Operators;
use crate::points::{painted_counts, MaterialPoints};
use crate::scene::{PressureSum, Scene, SceneError, WallSide, WallVelocity};
use crate::Vec2;
use rayon::prelude::*;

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

/// Target maximum density variation eta of Eq. 34.
const ETA: f64 = 0.01;

/// Per-fluid constants of the flow.
#[derive(Debug, Clone, PartialEq)]
pub struct FlowModel {
    pub rest_density: Vec<f64>,
    pub sound_speed: Vec<f64>,
    pub viscosity: Vec<f64>,
    pub background_pressure: f64,
    pub pressure_sum: PressureSum,
    /// How the sound speeds were obtained, for `pddo check`.
    pub sound_speed_origin: String,
}

impl FlowModel {
    /// Sound speeds from the scene or Eqs. 34/38.
    pub fn new(scene: &Scene) -> Result<FlowModel, SceneError> {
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
            let (dp, why) = driving_pressure(scene);
            let v = max_prescribed_speed(scene);
            let kinematic = dense * (10.0 * v).powi(2);
            if dp <= 0.0 && kinematic <= 0.0 {
                return Err(SceneError::new(
                    &scene.source,
                    "fluids[0].sound_speed",
                    "required: no surface tension, gravity, moving wall or initial velocity drives the \
                     flow, so it cannot be estimated (spec Eqs. 34/38)",
                ));
            }
            if dp / ETA >= kinematic {
                (
                    dp / ETA,
                    format!("B = Delta p / 0.01 with Delta p = {dp:.4e} Pa ({why}) (Eqs. 34/38)"),
                )
            } else {
                (
                    kinematic,
                    format!("B = rho0 (10 |v|max)^2 with |v|max = {v:.4e} m/s (Eqs. 34/38)"),
                )
            }
        };
        let sound_speed = scene
            .fluids
            .iter()
            .map(|f| f.sound_speed.unwrap_or_else(|| (scale / f.density).sqrt()))
            .collect();
        Ok(FlowModel {
            rest_density: rho0,
            sound_speed,
            viscosity: scene
                .fluids
                .iter()
                .map(|f| f.viscosity.expect("validated: flow needs viscosity"))
                .collect(),
            background_pressure: ETA * scale,
            pressure_sum: scene.numerics.pressure_sum,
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

    /// drho/dt of every fluid point (Eq. 95).
    pub fn continuity(
        &self,
        neighbours: &NeighbourList,
        operators: &Operators,
        velocity: &[Vec2],
        density: &[f64],
        rate: &mut [f64],
    ) {
        let g = &operators.gradient;
        rate.par_iter_mut().enumerate().for_each(|(i, out)| {
            let vi = velocity[i];
            let divergence: f64 = neighbours
                .range(i)
                .zip(neighbours.of(i))
                .map(|(b, &j)| (velocity[j as usize] - vi).dot(&g[b]))
                .sum();
            *out = -density[i] * divergence;
        });
    }

    /// Pressure gradient, viscosity and body force into `acceleration` (overwritten);
    /// `wall_pressure[r * fluids + k]` is the pressure of fictitious row r as fluid k reads it.
    #[allow(clippy::too_many_arguments)]
    pub fn acceleration(
        &self,
        points: &MaterialPoints,
        neighbours: &NeighbourList,
        operators: &Operators,
        velocity: &[Vec2],
        pressure: &[f64],
        wall_pressure: &[f64],
        density: &[f64],
        body: Vec2,
        acceleration: &mut [Vec2],
    ) {
        let n_fluid = points.n_fluid;
        let (g, lap) = (&operators.gradient, &operators.laplacian);
        let phase = &points.phase;
        let fluids = self.rest_density.len();
        acceleration.par_iter_mut().enumerate().for_each(|(i, out)| {
            let (rho_i, p_i, v_i) = (density[i], pressure[i], velocity[i]);
            let mu_i = self.viscosity[phase[i] as usize];
            let mut pressure_sum = Vec2::zeros();
            let mut viscous_sum = Vec2::zeros();
            for (b, &j) in neighbours.range(i).zip(neighbours.of(i)) {
                let j = j as usize;
                let (mu_ij, rho_j, p_j) = if j < n_fluid {
                    let mu_j = self.viscosity[phase[j] as usize];
                    let mu = if mu_i + mu_j > 0.0 {
                        2.0 * mu_i * mu_j / (mu_i + mu_j)
                    } else {
                        0.0
                    };
                    (mu, density[j], pressure[j])
                } else {
                    let k = (j - n_fluid) * fluids + phase[i] as usize;
                    (mu_i, rho_i, wall_pressure[k])
                };
                let w = match self.pressure_sum {
                    PressureSum::Own => 1.0,
                    PressureSum::Arithmetic => 2.0 * rho_i / (rho_i + rho_j),
                    PressureSum::Harmonic => (rho_i + rho_j) / (2.0 * rho_j),
                };
                pressure_sum += w * (p_j - p_i) * g[b];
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

/// The largest pressure change that drives the flow (Eqs. 35–37) and what it comes from.
fn driving_pressure(scene: &Scene) -> (f64, String) {
    let mut dp = 0.0;
    let mut why = String::from("none");
    if let Some(st) = &scene.effects.surface_tension {
        let counts = painted_counts(scene);
        let dx2 = scene.domain.spacing.powi(2);
        let largest = counts.iter().skip(1).copied().max().unwrap_or(0);
        if largest > 0 {
            let radius = (largest as f64 * dx2 / std::f64::consts::PI).sqrt();
            dp = st.coefficient / radius;
            why = format!("Young-Laplace gamma / R, R = {radius:.4e} m");
        }
    }
    if let Some(g) = &scene.effects.gravity {
        let dense = scene.fluids.iter().map(|f| f.density).fold(0.0, f64::max);
        let hydrostatic =
            dense * Vec2::new(g.acceleration[0], g.acceleration[1]).norm() * scene.domain.size[1];
        if hydrostatic > dp {
            dp = hydrostatic;
            why = "hydrostatic rho g H".to_string();
        }
    }
    (dp, why)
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
