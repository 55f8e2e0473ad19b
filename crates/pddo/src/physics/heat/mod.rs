//! Heat conduction on material points (spec §4.8 and §5.7, Eqs. 111–112; §3.5 Eq. 48).
//!
//!   rho_i cp_i dT_i/dt = sum_j k_ij (T_j - T_i) (g2^20 + g2^02)(xi_ij) V_j,
//!
//! with the bond conductivity k_ij of `bond_conductivity` (harmonic, Eq. 112, or series), and
//! integrated explicitly (Eq. 111) or, on fixed points, implicitly (`implicit`). Fictitious
//! temperatures come from `kernels::walls` (Eqs. 117/118). A fictitious point j takes the conductivity
//! of the phase at its mirror image (spec §5.7 suggests k_ij = k_i): where a material interface
//! meets a wall, the bond i–j then has the conductivity of its mirror bond inside the box.
//! Explicit stability: dt <= 0.125 dx^2 / max(k / (rho cp)) (Eq. 126).
//!
//! The rate also returns the heat exchanged with Dirichlet fictitious points,
//! Q = sum_i V_i sum_{j Dirichlet} k_i (T_j - T_i) L_ij, so that the energy balance
//! E(t) - E(0) - int Q dt can be checked (it vanishes for an exactly conservative operator).

pub mod bond_conductivity;
pub mod implicit;
pub mod section;
pub(crate) mod state;

use super::{DtLimit, Term};
use crate::kernels::neighbours::NeighbourList;
use crate::kernels::operators::Operators;
use crate::kernels::points::MaterialPoints;
use crate::physics::fields::FieldKey;
use crate::scene::BondConductivity;
use crate::scene::Resolving;
use crate::scene::{Domain, Initial, Scene, Walls};
use rayon::prelude::*;

pub use section::Heat;

/// Name of the effect in scenes, plans and reports.
pub const EFFECT: &str = "heat";

/// Temperature (K) of every point.
pub const TEMPERATURE: FieldKey<f64> = FieldKey::scalar("temperature", "K");

/// Terms this effect adds to the step.
pub const TERMS: &[Term] = &[Term {
    effect: "heat",
    name: "heat conduction k_ij (T_j - T_i) (g2^20 + g2^02) V_j",
    equation: "Eqs. 111-112",
}];

/// Per-point material data of the conduction term.
#[derive(Debug, Clone)]
pub struct HeatConduction {
    /// k of every point (fictitious points: that of the phase at their mirror image).
    conductivity: Vec<f64>,
    /// cp of every fluid point.
    heat_capacity: Vec<f64>,
    /// max over fluids of k / (rho0 cp).
    max_diffusivity: f64,
    /// k_ij of every bond of the fluid families (series rule, fixed points); None: harmonic.
    bond: Option<Vec<f64>>,
}

impl HeatConduction {
    /// The scene has been validated: with heat on, every fluid has k and cp. `mirror_phase`:
    /// the phase each fictitious point stands for.
    /// `neighbours`: the fluid families, fixed for the length of the run when the series rule
    /// tabulates k_ij.
    pub fn new(
        scene: &Scene,
        points: &MaterialPoints,
        neighbours: &NeighbourList,
        mirror_phase: &[u8],
    ) -> HeatConduction {
        let k_of = |p: u8| {
            scene.fluids[p as usize]
                .conductivity
                .expect("validated: heat needs conductivity")
        };
        let cp_of = |p: u8| {
            scene.fluids[p as usize]
                .heat_capacity
                .expect("validated: heat needs heat_capacity")
        };
        let n = points.n_fluid;
        let phase: Vec<u8> = points.phase[..n].iter().chain(mirror_phase).copied().collect();
        let conductivity: Vec<f64> = phase.iter().map(|&p| k_of(p)).collect();
        let bond = (scene.numerics.bond_conductivity == BondConductivity::Series)
            .then(|| bond_conductivity::series(points, neighbours, &conductivity, &phase));
        HeatConduction {
            bond,
            conductivity,
            heat_capacity: points.phase[..n].iter().map(|&p| cp_of(p)).collect(),
            max_diffusivity: max_diffusivity(scene),
        }
    }

    pub fn dt_limit(&self, spacing: f64) -> DtLimit {
        thermal_limit(spacing, self.max_diffusivity)
    }

    /// dT/dt of every fluid point into `rate`; returns the heat rate Q (W per m of depth) that
    /// the fluid receives from Dirichlet fictitious points (`dirichlet[r]` for wall row r).
    pub fn rate(
        &self,
        points: &MaterialPoints,
        neighbours: &NeighbourList,
        operators: &Operators,
        temperature: &[f64],
        dirichlet: &[bool],
        rate: &mut [f64],
    ) -> f64 {
        let n_fluid = points.n_fluid;
        let lap = &operators.laplacian;
        rate.par_iter_mut()
            .enumerate()
            .map(|(i, out)| {
                let ti = temperature[i];
                let mut sum = 0.0;
                let mut from_dirichlet = 0.0;
                for (b, &j) in neighbours.range(i).zip(neighbours.of(i)) {
                    let j = j as usize;
                    let flux = self.bond_conductivity(i, b, j) * (temperature[j] - ti) * lap[b];
                    sum += flux;
                    if j >= n_fluid && dirichlet[j - n_fluid] {
                        from_dirichlet += flux;
                    }
                }
                let volume = points.volume[i];
                *out = sum * volume / (points.mass[i] * self.heat_capacity[i]);
                from_dirichlet * volume
            })
            .sum()
    }

    /// k_ij of bond `b` from fluid point i to point j.
    #[inline(always)]
    pub fn bond_conductivity(&self, i: usize, b: usize, j: usize) -> f64 {
        match &self.bond {
            Some(table) => table[b],
            None => bond_conductivity::harmonic(self.conductivity[i], self.conductivity[j]),
        }
    }

    /// V_i / (m_i cp_i) of fluid point i: dT_i/dt = that times the sum of the bond fluxes.
    #[inline(always)]
    pub fn inverse_capacity(&self, points: &MaterialPoints, i: usize) -> f64 {
        points.volume[i] / (points.mass[i] * self.heat_capacity[i])
    }

    /// Thermal energy sum_i m_i cp_i T_i (J per m of depth).
    pub fn energy(&self, points: &MaterialPoints, temperature: &[f64]) -> f64 {
        (0..points.n_fluid)
            .into_par_iter()
            .map(|i| points.mass[i] * self.heat_capacity[i] * temperature[i])
            .sum()
    }
}

/// max over fluids of k / (rho0 cp).
pub fn max_diffusivity(scene: &Scene) -> f64 {
    scene
        .fluids
        .iter()
        .filter_map(|f| Some(f.conductivity? / (f.density * f.heat_capacity?)))
        .fold(0.0, f64::max)
}

/// The step of conduction on fixed points: Crank–Nicolson by accuracy, or forward Euler at the
/// measured bound.
pub fn fixed_points_limit(implicit: bool, value: f64) -> DtLimit {
    DtLimit {
        effect: "heat",
        name: if implicit {
            "Crank-Nicolson: the output interval in steps <= 0.2 dx l / (pi alpha)"
        } else {
            "forward Euler at 0.9 x 2 / rho(A), rho measured (Eq. 126: about 12x less)"
        },
        value,
    }
}

/// Eq. 126.
pub fn thermal_limit(spacing: f64, max_diffusivity: f64) -> DtLimit {
    DtLimit {
        effect: "heat",
        name: "thermal diffusion 0.125 dx^2 / max(k / rho cp) (Eq. 126)",
        value: 0.125 * spacing * spacing / max_diffusivity,
    }
}

/// Where the temperatures of a scene come from: its initial field and its Dirichlet walls.
#[derive(Clone, Copy)]
pub struct TemperatureSources<'a> {
    pub initial: &'a Initial,
    pub domain: &'a Domain,
    pub walls: &'a Walls,
}

impl<'a> From<&'a Scene> for TemperatureSources<'a> {
    fn from(scene: &'a Scene) -> Self {
        TemperatureSources {
            initial: &scene.initial,
            domain: &scene.domain,
            walls: &scene.walls,
        }
    }
}

impl<'a> From<&Resolving<'a>> for TemperatureSources<'a> {
    fn from(scene: &Resolving<'a>) -> Self {
        TemperatureSources {
            initial: scene.initial,
            domain: scene.domain,
            walls: scene.walls,
        }
    }
}

/// The lowest and highest temperature the scene can reach: by the maximum principle, those of
/// its initial field over the box (a linear field takes them at the corners) and of its
/// Dirichlet walls; `None` without an initial temperature.
pub fn temperature_bounds(scene: TemperatureSources) -> Option<(f64, f64)> {
    let initial = scene.initial.temperature?;
    let [lx, ly] = scene.domain.size;
    let corners = [[0.0, 0.0], [lx, 0.0], [0.0, ly], [lx, ly]].map(|c| initial.at(c));
    let walls = scene.walls.dirichlet_temperatures();
    Some(
        corners
            .into_iter()
            .chain(walls)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), t| {
                (lo.min(t), hi.max(t))
            }),
    )
}
