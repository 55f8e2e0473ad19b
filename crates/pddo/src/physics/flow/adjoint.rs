//! The pressure gradient as the adjoint of the continuity's divergence, walls included
//! (`numerics.pressure_gradient = "adjoint"`, the default with one fluid).
//!
//! The continuity (Eq. 95) is drho_k/dt = -rho_k D_k(v), D_k(v) = sum_j (v_j - v_k) . g_kj with
//! g_kj = g1(xi_kj) V_j, and the fictitious velocities v_r = L_r sum_q a_rq v_q + c_r of
//! `FlowWalls::apply_velocity`. The pressure term G is minus its adjoint in the volume-weighted
//! product, sum_k V_k p_k D_k(v) = -sum_m V_m G_m . v_m for every v:
//!   G_m = p_m sum_j g_mj - sum_{k fluid} (V_k / V_m) p_k g_km - (1/V_m) sum_r a_rm L_r^T F_r,
//!   F_r = sum_k V_k p_k g_kr  (the bonds of fluid point k to fictitious point r),
//! so the pressure's work is exactly the compression work and the walls feed no energy into
//! the sound waves, which the difference form's own-pressure wall ghosts do
//! (`docs/method/flow.md`). In a full family G_m is the symmetric sum_j (p_m + p_j) g_mj. It
//! acts on p - p_h, p_h = p0 + c0^2 (rho_h - rho0) the hydrostatic state of the equation of
//! state, rho_h = rho_* exp(b_h . (x - <x>) / c0^2) (b_h the gravity's components along the
//! walled directions, which a pressure can balance; rho_* gives <p_h> = <p>, volume means), and
//! the rest of the body force enters as b - b_h rho_h / rho + a_b: a fluid at rest under
//! gravity is balanced exactly, with no discrete gradient of its hydrostatic pressure.
//! A summation-by-parts closure of the boundary terms, as in the SBP finite differences of
//! Strand (1994) and Mattsson & Nordström (2004).

use crate::kernels::neighbours::NeighbourList;
use crate::kernels::points::MaterialPoints;
use crate::kernels::walls::FlowWalls;
use crate::Vec2;
use rayon::prelude::*;

/// What the adjoint pressure term reads.
pub struct AdjointInput<'a> {
    pub points: &'a MaterialPoints,
    pub neighbours: &'a NeighbourList,
    pub wall_neighbours: &'a NeighbourList,
    /// g_kj = g1(xi_kj) V_j per bond of `neighbours`.
    pub gradient: &'a [Vec2],
    pub walls: &'a FlowWalls,
    /// Of the fluid points.
    pub pressure: &'a [f64],
    pub density: &'a [f64],
    pub rest_density: f64,
    pub sound_speed: f64,
    pub background_pressure: f64,
    /// Gravity.
    pub body: Vec2,
    /// The per-point body acceleration of other effects (empty: none).
    pub body_acceleration: &'a [Vec2],
}

/// The adjoint gradient G of `relative` (fluid points).
fn adjoint_gradient(input: &AdjointInput, relative: &[f64]) -> Vec<Vec2> {
    let (points, neighbours, g) = (input.points, input.neighbours, input.gradient);
    let n = points.n_fluid;
    let volume = &points.volume;
    let zeros = || (vec![Vec2::zeros(); n], vec![Vec2::zeros(); points.n_wall()]);
    let (mut out, flux) = (0..n)
        .into_par_iter()
        .fold(zeros, |(mut out, mut flux), k| {
            let weighted = volume[k] * relative[k];
            let mut own = Vec2::zeros();
            for (b, &j) in neighbours.range(k).zip(neighbours.of(k)) {
                let j = j as usize;
                own += g[b];
                if j < n {
                    out[j] -= g[b] * (weighted / volume[j]);
                } else {
                    flux[j - n] += g[b] * weighted;
                }
            }
            out[k] += own * relative[k];
            (out, flux)
        })
        .reduce(zeros, |(mut a, mut fa), (b, fb)| {
            a.iter_mut().zip(&b).for_each(|(x, y)| *x += y);
            fa.iter_mut().zip(&fb).for_each(|(x, y)| *x += y);
            (a, fa)
        });
    let mut through_walls = vec![Vec2::zeros(); n];
    input
        .walls
        .add_transposed_velocity(input.wall_neighbours, &flux, &mut through_walls);
    out.par_iter_mut()
        .zip(through_walls.par_iter().zip(&volume[..n]))
        .for_each(|(o, (w, v))| *o -= w / *v);
    out
}

/// Adds -G(p - p_h) / rho + b - b_h rho_h / rho + a_b to `acceleration` (fluid points).
pub fn add_pressure_and_body(input: &AdjointInput, acceleration: &mut [Vec2]) {
    let points = input.points;
    let n = points.n_fluid;
    let (volume, x) = (&points.volume[..n], &points.position[..n]);
    let total: f64 = volume.iter().sum();
    let mean_p = volume.iter().zip(input.pressure).map(|(v, p)| v * p).sum::<f64>() / total;
    let mean_x = volume
        .iter()
        .zip(x)
        .fold(Vec2::zeros(), |acc, (v, x)| acc + x * *v)
        / total;
    let (rho0, b, c2, p0) = (
        input.rest_density,
        input.body,
        input.sound_speed.powi(2),
        input.background_pressure,
    );
    let period = points.periodicity.period;
    let balanced = Vec2::new(
        if period[0].is_none() { b.x } else { 0.0 },
        if period[1].is_none() { b.y } else { 0.0 },
    );
    let profile: Vec<f64> = x
        .par_iter()
        .map(|x| (balanced.dot(&(x - mean_x)) / c2).exp())
        .collect();
    let mean_profile = volume.iter().zip(&profile).map(|(v, e)| v * e).sum::<f64>() / total;
    let scale = (rho0 + (mean_p - p0) / c2) / mean_profile;
    let hydrostatic: Vec<f64> = profile.iter().map(|e| scale * e).collect();
    let relative: Vec<f64> = input.pressure[..n]
        .par_iter()
        .zip(hydrostatic.par_iter())
        .map(|(p, rho_h)| p - p0 - c2 * (rho_h - rho0))
        .collect();
    let gradient = adjoint_gradient(input, &relative);
    acceleration[..n].par_iter_mut().enumerate().for_each(|(i, a)| {
        let extra = input
            .body_acceleration
            .get(i)
            .copied()
            .unwrap_or_else(Vec2::zeros);
        let rho = input.density[i];
        *a += -gradient[i] / rho + b - balanced * (hydrostatic[i] / rho) + extra;
    });
}
