//! Material-point shifting (spec §5.11, Eqs. 128–132; Xu, Stansby & Laurence 2009).
//!
//!   du*_i = C alpha U_i,   alpha = |v|max dt,
//!   U_i = sum_j (xi_bar_i^2 / |xi_ij|^2) (-xi_ij / |xi_ij|),   xi_bar_i = mean_j |xi_ij|,
//!
//! over the whole family, fictitious points included (so points are pushed away from walls),
//! with the minus sign that moves points away from close neighbours (a public code's plus sign
//! clusters them). The shift is capped at 0.2 dx (spec's optional safety cap), and it never
//! takes a point closer to a wall than the first lattice layer, d0 = dx / 2 (nor closer than it
//! already is when it is inside that half cell): its wall-normal part is raised to
//! min(0, d0 - d_i). There the wall-gap pressure of `effects::flow` (the equation of state of the
//! half cell, rho0 c0^2 (d0 / d_i - 1)) pushes back, so a shift that holds a point inside the
//! gap builds a velocity the point does not follow: measured on spec §6.3 at dx = 1e-3 (60°,
//! sound speeds 2x), the liquid's bottom-row foot point carried v_y = +2 to +11 mm/s while the
//! shift kept it at y = 0.49–0.50 mm, and the continuity equation turned that into an 80 Pa
//! pressure split between the first two rows, 25x the cap's Laplace pressure.
//!
//! `numerics.shifting_speed = "family"` scales each point's shift by its own flow instead,
//! alpha_i = dt max(|v_i|, max_{j fluid in H_i} |v_j|). With the global |v|max a point where
//! the fluid is nearly at rest is still shifted as far as the fastest point of the box, so the
//! shift holds it near its lattice-like place while its velocity says it moves: measured on
//! spec §6.3 (`cases/wetting_90.toml`, dx = 2e-3, shifting 0.1, Navier-slip bottom), the
//! contact line then does not move (base width 22.2–22.6 mm at 30°, 45° and 60° against
//! 55.7, 37.1 mm of the caps; the measured angle 101° for all three), and at dx = 1e-3 the
//! corner gas point kept 4–19 mm/s for 0.1 s without moving until it failed. With the
//! family's speed the 60° drop spreads (base 32.4 mm, angle 72° at 0.5 s).

use crate::kernels::neighbours::NeighbourList;
use crate::kernels::points::MaterialPoints;
use crate::kernels::walls::inward_normal;
use crate::scene::WallSide;
use crate::Vec2;
use rayon::prelude::*;

/// The alpha of Eq. 130.
#[derive(Clone, Copy)]
pub enum ShiftScale<'a> {
    /// |v|max dt, the same for every point.
    Global(f64),
    /// dt times the largest speed among each point and its fluid family members.
    Family { velocity: &'a [Vec2], dt: f64 },
}

/// Shift the fluid points; `scratch` holds the shifts (reused between steps).
pub fn shift(
    points: &mut MaterialPoints,
    neighbours: &NeighbourList,
    c: f64,
    scale: ShiftScale,
    scratch: &mut Vec<Vec2>,
) {
    let n_fluid = points.n_fluid;
    let cap = 0.2 * points.spacing;
    let rest_gap = points.rest_gap();
    let x = &points.position;
    scratch.resize(n_fluid, Vec2::zeros());
    scratch
        .par_iter_mut()
        .enumerate()
        .for_each_init(Vec::new, |buf: &mut Vec<(Vec2, f64)>, (i, du)| {
            // bonds and their lengths, computed once per member (per-task scratch)
            let xi = x[i];
            buf.clear();
            buf.extend(neighbours.of(i).iter().map(|&j| {
                let b = points.periodicity.bond(xi, x[j as usize]);
                (b, b.norm())
            }));
            if buf.is_empty() {
                *du = Vec2::zeros();
                return;
            }
            let mean = buf.iter().map(|b| b.1).sum::<f64>() / buf.len() as f64;
            let mut u = Vec2::zeros();
            for &(b, r) in buf.iter() {
                if r > 0.0 {
                    // (mean^2 / r^2) b / r with one division
                    let inv = 1.0 / r;
                    u -= b * (mean * mean * inv * inv * inv);
                }
            }
            let alpha = match scale {
                ShiftScale::Global(alpha) => alpha,
                ShiftScale::Family { velocity, dt } => {
                    let fastest = neighbours
                        .of(i)
                        .iter()
                        .filter(|&&j| (j as usize) < n_fluid)
                        .fold(velocity[i].norm_squared(), |m, &j| {
                            m.max(velocity[j as usize].norm_squared())
                        });
                    dt * fastest.sqrt()
                }
            };
            let d = c * alpha * u;
            let norm = d.norm();
            *du = if norm > cap { d * (cap / norm) } else { d };
            for side in WallSide::ALL.into_iter().filter(|&side| points.has_wall(side)) {
                // never into the half cell between the first lattice layer and the wall
                let n = inward_normal(side);
                let floor = (rest_gap - points.distance_inside(side, xi)).min(0.0);
                let normal = du.dot(&n);
                if normal < floor {
                    *du += (floor - normal) * n;
                }
            }
        });
    let periodicity = points.periodicity;
    points.position[..n_fluid]
        .par_iter_mut()
        .zip(scratch.par_iter())
        .for_each(|(x, du)| *x = periodicity.wrap(*x + du));
}
