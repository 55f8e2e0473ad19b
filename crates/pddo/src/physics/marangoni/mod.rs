//! Thermo-capillary (Marangoni) force: the tangential part of the CSF force of a
//! temperature-dependent surface tension (spec §3.3 Eqs. 25–29, §4.7 Eqs. 80–83; Brackbill,
//! Kothe & Zemach 1992; the discrete form of the 4C code of Meier, Fuchs & Wall 2021).
//!
//!   gamma(T) = gamma0 + dgamma/dT (T - T_ref)                                (Eq. 25)
//!   grad T_i = sum_j (T_j - T_i) g1(xi_ij) V_j                               (Eq. 81)
//!   F_t,i    = dgamma/dT [grad T_i - (n*_i . grad T_i) n*_i] delta_i         (Eq. 83)
//!
//! over the whole family of i, fictitious members included (they carry the wall temperatures of
//! Eqs. 117/118). n* is the normal the normal force uses (at a wetting wall the corrected one of
//! Eq. 70) and delta the surface delta of Eq. 64 with the scene's colour difference. F_t is
//! invariant under n* -> -n*; with dgamma/dT < 0 a drop migrates towards the hot side.
//!
//! Diagnostics: the interface-averaged traction t_M = sum_i F_t,i V_i / sum_i delta_i V_i
//! (N/m^2), dgamma/dT (grad T)_t on a flat interface whatever dx (spec §6.4); for one drop with
//! flow, U_r = |dgamma/dT| G R / mu_outer, t_r = R / U_r (spec §6.5, Ma & Bothe 2011), U_star =
//! (u_drop . e_G) / U_r and t_star = t / t_r, G the [`imposed_gradient`].
//!
//! Time-step limit: dt <= 0.25 sqrt(dx / a_M) (Monaghan 1992, as Eq. 127), a_M = |dgamma/dT| G
//! dc_max / (rho_min dx) the largest Marangoni acceleration. Details: `docs/method/marangoni.md`.

mod section;
pub(crate) mod state;

use super::{force_limit, DtLimit, Term};
use crate::kernels::neighbours::NeighbourList;
use crate::kernels::operators::Operators;
use crate::kernels::points::MaterialPoints;
use crate::physics::fields::FieldKey;
use crate::physics::heat::temperature_bounds;
use crate::scene::{InitialTemperature, Scene, SceneError, WallSide};
use crate::Vec2;
use rayon::prelude::*;
pub use section::Marangoni;

/// Name of the effect in scenes, plans and reports.
pub const EFFECT: &str = "marangoni";

/// Tangential (Marangoni) force per unit volume (N/m^3, Eq. 83), filled for the outputs.
pub const MARANGONI_FORCE: FieldKey<Vec2> = FieldKey::vector("marangoni_force", "N/m^3");

/// Terms this effect adds to the step.
pub const TERMS: &[Term] = &[
    Term {
        effect: EFFECT,
        name: "temperature gradient sum_j (T_j - T_i) g1 V_j",
        equation: "Eq. 81",
    },
    Term {
        effect: EFFECT,
        name: "tangential CSF force dgamma/dT [grad T - (n* . grad T) n*] delta",
        equation: "Eqs. 82-83",
    },
];

/// The temperature-dependent surface tension of Eq. 25.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceTensionLaw {
    /// gamma0 (N/m).
    pub coefficient: f64,
    /// dgamma/dT (N/(m K)); 0 for a constant surface tension.
    pub temperature_coefficient: f64,
    /// T at which gamma = gamma0 (K).
    pub reference_temperature: f64,
}

impl SurfaceTensionLaw {
    /// The law of the scene's surface tension (constant without a temperature coefficient).
    pub fn of(scene: &Scene) -> Option<SurfaceTensionLaw> {
        let st = crate::physics::surface_tension::SurfaceTension::of(&scene)?;
        Some(SurfaceTensionLaw {
            coefficient: st.coefficient,
            temperature_coefficient: st.temperature_coefficient.unwrap_or(0.0),
            reference_temperature: st.reference_temperature.unwrap_or(0.0),
        })
    }

    /// gamma(T) (Eq. 25).
    pub fn at(&self, temperature: f64) -> f64 {
        self.coefficient + self.temperature_coefficient * (temperature - self.reference_temperature)
    }

    /// Whether gamma depends on T.
    pub fn varies(&self) -> bool {
        self.temperature_coefficient != 0.0
    }

    /// The largest gamma(T) over the temperatures `scene` can reach (the maximum principle
    /// bounds them by the initial field in the box and the Dirichlet wall values); an error if
    /// gamma falls to zero or below in that range.
    pub fn largest(&self, scene: &Scene) -> Result<f64, SceneError> {
        let Some((low, high)) = temperature_bounds(scene.into()).filter(|_| self.varies()) else {
            return Ok(self.coefficient);
        };
        let (min_gamma, at) = [low, high]
            .map(|t| (self.at(t), t))
            .into_iter()
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .expect("two values");
        if min_gamma <= 0.0 {
            return Err(SceneError::new(
                &scene.source,
                "effects.surface_tension.temperature_coefficient",
                format!(
                    "gamma(T) = coefficient + temperature_coefficient (T - reference_temperature) falls to \
                     {min_gamma:e} N/m at T = {at} K, within the temperatures of the scene ({low} to {high} K); \
                     it must stay positive"
                ),
            ));
        }
        Ok(self.at(low).max(self.at(high)))
    }
}

/// grad T of every fluid point (Eq. 81) into `gradient` (len = rows of `neighbours`).
pub fn temperature_gradient(
    neighbours: &NeighbourList,
    operators: &Operators,
    temperature: &[f64],
    gradient: &mut [Vec2],
) {
    assert_eq!(gradient.len(), neighbours.rows(), "one gradient per fluid point");
    assert_eq!(
        operators.gradient.len(),
        neighbours.bonds(),
        "the gradient PDDO functions must be built"
    );
    let g = &operators.gradient;
    gradient.par_iter_mut().enumerate().for_each(|(i, out)| {
        let ti = temperature[i];
        let mut sum = Vec2::zeros();
        for (b, &j) in neighbours.range(i).zip(neighbours.of(i)) {
            sum += g[b] * (temperature[j as usize] - ti);
        }
        *out = sum;
    });
}

/// F_t = dgamma/dT [grad T - (n . grad T) n] delta (Eq. 83) of every fluid point into `force`
/// (overwritten); zero where delta = 0.
pub fn tangential_force(
    temperature_coefficient: f64,
    gradient: &[Vec2],
    normals: &[Vec2],
    delta: &[f64],
    force: &mut [Vec2],
) {
    let n = force.len();
    assert!(
        gradient.len() == n && normals.len() == n && delta.len() == n,
        "one gradient, normal and delta per fluid point"
    );
    (force, gradient, normals, delta)
        .into_par_iter()
        .for_each(|(f, g, normal, &d)| {
            *f = if d > 0.0 {
                (g - normal * normal.dot(g)) * (temperature_coefficient * d)
            } else {
                Vec2::zeros()
            };
        });
}

/// The interface-averaged traction sum F V / sum delta V (zero without an interface).
pub fn traction(force: &[Vec2], delta: &[f64], volume: &[f64]) -> Vec2 {
    let (weighted, band) = (force, delta, volume)
        .into_par_iter()
        .map(|(f, &d, &v)| (f * v, d * v))
        .reduce(|| (Vec2::zeros(), 0.0), |a, b| (a.0 + b.0, a.1 + b.1));
    if band > 0.0 {
        weighted / band
    } else {
        Vec2::zeros()
    }
}

/// The temperature gradient the scene imposes: along each axis, the difference of Dirichlet
/// temperatures on opposite walls over the distance of the wall surfaces; where an axis has no
/// such pair, the gradient of a linear initial field along it (zero for a uniform one).
pub fn imposed_gradient(scene: &Scene) -> Vec2 {
    let dirichlet = |side: WallSide| scene.walls.dirichlet_temperature(side);
    let initial = match scene.initial.temperature {
        Some(InitialTemperature::Linear { gradient, .. }) => gradient,
        _ => [0.0, 0.0],
    };
    let [lx, ly] = scene.domain.size;
    let along =
        |low: WallSide, high: WallSide, length: f64, fallback: f64| match (dirichlet(low), dirichlet(high)) {
            (Some(a), Some(b)) => (b - a) / length,
            _ => fallback,
        };
    Vec2::new(
        along(WallSide::Left, WallSide::Right, lx, initial[0]),
        along(WallSide::Bottom, WallSide::Top, ly, initial[1]),
    )
}

/// The force-based limit 0.25 sqrt(dx / a_M), a_M = |dgamma/dT| G dc_max / (rho_min dx).
pub fn limit(
    spacing: f64,
    law: &SurfaceTensionLaw,
    gradient: f64,
    max_colour: f64,
    min_density: f64,
) -> DtLimit {
    let acceleration = law.temperature_coefficient.abs() * gradient * max_colour / (min_density * spacing);
    force_limit(
        EFFECT,
        "Marangoni force 0.25 sqrt(dx / a_M), a_M = |dgamma/dT| G dc_max / (rho_min dx)",
        spacing,
        acceleration,
    )
}

/// The reference velocity and time of thermo-capillary migration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MigrationScale {
    /// Phase index of the drop.
    pub drop: u8,
    /// Unit vector of the imposed temperature gradient (towards the hot side).
    pub direction: Vec2,
    /// U_r = |dgamma/dT| G R / mu_outer (m/s).
    pub velocity: f64,
    /// t_r = R / U_r (s).
    pub time: f64,
    /// R (m).
    pub radius: f64,
}

impl MigrationScale {
    /// The scales of a scene with flow, Marangoni and one drop, at its initial points; None
    /// for other scenes or without an imposed gradient.
    pub fn of(scene: &Scene, points: &MaterialPoints) -> Option<MigrationScale> {
        Marangoni::of(scene)?;
        crate::physics::flow::Flow::of(&scene)?;
        let law = SurfaceTensionLaw::of(scene)?;
        if scene.fluids.len() != 2 || scene.regions.iter().filter(|r| r.fluid == 1).count() != 1 {
            return None;
        }
        let gradient = imposed_gradient(scene);
        let mu_outer = scene.fluids[0].viscosity?;
        let area: f64 = (0..points.n_fluid)
            .filter(|&i| points.phase[i] == 1)
            .map(|i| points.volume[i])
            .sum();
        let radius = (area / std::f64::consts::PI).sqrt();
        let velocity = law.temperature_coefficient.abs() * gradient.norm() * radius / mu_outer;
        (velocity > 0.0).then(|| MigrationScale {
            drop: 1,
            direction: gradient.normalize(),
            velocity,
            time: radius / velocity,
            radius,
        })
    }

    /// (U_star, t_star) of the drop with mass-weighted mean velocity `u` at time `t`.
    pub fn scaled(&self, u: Vec2, t: f64) -> (f64, f64) {
        (u.dot(&self.direction) / self.velocity, t / self.time)
    }
}
