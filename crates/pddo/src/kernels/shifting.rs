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
//! min(0, d0 - d_i), since the wall-gap pressure of `effects::flow` pushes back there.
//!
//! `numerics.shifting_speed = "family"` scales each point's shift by its own flow instead,
//! alpha_i = dt max(|v_i|, max_{j fluid in H_i} |v_j|), so that a point where the fluid is
//! nearly at rest is not shifted as far as the fastest point of the box. Why both matter at a
//! contact line, with measurements: `docs/method/flow.md`, `docs/method/wetting.md`.

use crate::kernels::neighbours::NeighbourList;
use crate::kernels::points::inward_normal;
use crate::kernels::points::MaterialPoints;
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
