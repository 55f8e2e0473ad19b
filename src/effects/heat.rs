//! Heat conduction on material points (spec §4.8 and §5.7, Eqs. 111–112; §3.5 Eq. 48).
//!
//!   rho_i cp_i dT_i/dt = sum_j k_ij (T_j - T_i) (g2^20 + g2^02)(xi_ij) V_j,
//!   k_ij = 2 k_i k_j / (k_i + k_j) (Eq. 112),
//!
//! integrated explicitly (Eq. 111). Fictitious temperatures come from `wall_bc` (Eqs. 117/118).
//! A fictitious point j takes the conductivity of the phase at its mirror image (spec §5.7
//! suggests k_ij = k_i): where a material interface meets an insulated wall, the bond i–j then
//! has the conductivity of its mirror bond inside the box, which keeps a layered field layered
//! (tests/suite/effects/heat.rs, two materials).
//! Stability: dt <= 0.125 dx^2 / max(k / (rho cp)) (Eq. 126).
//!
//! The rate also returns the heat exchanged with Dirichlet fictitious points,
//! Q = sum_i V_i sum_{j Dirichlet} k_i (T_j - T_i) L_ij, so that the energy balance
//! E(t) - E(0) - int Q dt can be checked (it vanishes for an exactly conservative operator).

use super::{DtLimit, Term};
use crate::neighbours::NeighbourList;
use crate::operators::Operators;
use crate::points::MaterialPoints;
use crate::scene::Scene;
use rayon::prelude::*;

/// Terms this effect adds to the step.
pub const TERMS: &[Term] = &[Term {
    effect: "heat",
    name: "heat conduction k_ij (T_j - T_i) (g2^20 + g2^02) V_j, harmonic-mean k",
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
}

impl HeatConduction {
    /// The scene has been validated: with heat on, every fluid has k and cp. `mirror_phase`:
    /// the phase each fictitious point stands for.
    pub fn new(scene: &Scene, points: &MaterialPoints, mirror_phase: &[u8]) -> HeatConduction {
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
        let conductivity = points.phase[..n]
            .iter()
            .chain(mirror_phase)
            .map(|&p| k_of(p))
            .collect();
        HeatConduction {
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
        let k = &self.conductivity;
        let lap = &operators.laplacian;
        rate.par_iter_mut()
            .enumerate()
            .map(|(i, out)| {
                let (ti, ki) = (temperature[i], k[i]);
                let mut sum = 0.0;
                let mut from_dirichlet = 0.0;
                for (b, &j) in neighbours.range(i).zip(neighbours.of(i)) {
                    let j = j as usize;
                    let kj = k[j];
                    let flux = 2.0 * ki * kj / (ki + kj) * (temperature[j] - ti) * lap[b];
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

/// Eq. 126.
pub fn thermal_limit(spacing: f64, max_diffusivity: f64) -> DtLimit {
    DtLimit {
        effect: "heat",
        name: "thermal diffusion 0.125 dx^2 / max(k / rho cp) (Eq. 126)",
        value: 0.125 * spacing * spacing / max_diffusivity,
    }
}
