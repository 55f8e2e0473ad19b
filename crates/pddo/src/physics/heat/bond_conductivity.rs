//! The conductivity k_ij of a bond between points of different materials.
//!
//! * `harmonic` (Eq. 112): k_ij = 2 k_i k_j / (k_i + k_j), the series conductance of a bond cut
//!   at its midpoint. It is exact only where the interface halves the bond, so beside a material
//!   interface the flux of a bond that crosses it off-centre is wrong: first order.
//! * `series`: the bond as a series of its pieces in each material,
//!   k_ij = |xi| / int_bond ds / k(s), with k(s) the conductivity of the point nearest to s (the
//!   material cells of the points, the staircase interface that finite-volume and finite-element
//!   peers see on the same lattice). With it k_ij (T_j - T_i) = q |xi| for every 1D piecewise-
//!   linear field of flux q, which the PDDO Laplacian then balances exactly. The integral takes
//!   the midpoints of `SAMPLES` equal pieces: exact crossing fractions on a lattice, where an
//!   interface between layers cuts a bond spanning n <= 3 layers at a multiple of 1/(2n).
//!
//! `series` is computed once for fixed points; bonds whose neighbourhood holds one material keep
//! k_i.

use crate::kernels::neighbours::NeighbourList;
use crate::kernels::points::MaterialPoints;
use rayon::prelude::*;

/// Pieces of a bond in the series integral (a multiple of 2, 4 and 6).
pub const SAMPLES: usize = 12;

/// The candidates for the point nearest to a sample lie within this many dx of the bond: more
/// than the largest distance from any place in the body to its nearest point (dx / sqrt 2 on a
/// lattice, below 1.5 dx with the largest initial perturbation).
const REACH: f64 = 1.5;

/// The series conductivity of every bond of the fluid families (aligned with `neighbours`).
/// `conductivity` and `phase` of every point (fictitious points: those of their mirror image).
pub fn series(
    points: &MaterialPoints,
    neighbours: &NeighbourList,
    conductivity: &[f64],
    phase: &[u8],
) -> Vec<f64> {
    let n_fluid = points.n_fluid;
    let x = &points.position;
    let bond = |from: usize, to: usize| points.periodicity.bond(x[from], x[to]);
    let near_interface: Vec<bool> = (0..n_fluid)
        .into_par_iter()
        .map(|i| neighbours.of(i).iter().any(|&j| phase[j as usize] != phase[i]))
        .collect();
    let mut out = vec![0.0; neighbours.bonds()];
    let offsets = neighbours.offsets();
    let mut rows: Vec<&mut [f64]> = Vec::with_capacity(n_fluid);
    let mut rest = out.as_mut_slice();
    for i in 0..n_fluid {
        let (row, tail) = rest.split_at_mut(offsets[i + 1] - offsets[i]);
        rows.push(row);
        rest = tail;
    }
    rows.into_par_iter()
        .enumerate()
        .for_each_init(Vec::new, |candidates, (i, row)| {
            for (k, &j) in row.iter_mut().zip(neighbours.of(i)) {
                let j = j as usize;
                let crosses = near_interface[i] || (j < n_fluid && near_interface[j]);
                *k = conductivity[i];
                if !crosses {
                    continue;
                }
                // the points whose cells the bond can cross: within REACH of the segment
                let xi = bond(i, j);
                let length2 = xi.norm_squared();
                let reach2 = (REACH * points.spacing).powi(2);
                let near_segment = |c: usize| {
                    let d = bond(i, c);
                    let s = (d.dot(&xi) / length2).clamp(0.0, 1.0);
                    (d - xi * s).norm_squared() <= reach2
                };
                candidates.clear();
                candidates.push(i);
                let family_j = if j < n_fluid { neighbours.of(j) } else { &[] };
                for &c in neighbours.of(i).iter().chain(family_j) {
                    let c = c as usize;
                    if c != i && near_segment(c) && !candidates.contains(&c) {
                        candidates.push(c);
                    }
                }
                if candidates.iter().all(|&c| phase[c] == phase[i]) {
                    continue;
                }
                let mut resistance = 0.0;
                let mut uniform = true;
                for s in 0..SAMPLES {
                    let at = xi * ((s as f64 + 0.5) / SAMPLES as f64);
                    let nearest = candidates
                        .iter()
                        .copied()
                        .min_by(|&a, &b| {
                            let da = (bond(i, a) - at).norm_squared();
                            let db = (bond(i, b) - at).norm_squared();
                            da.total_cmp(&db).then(a.cmp(&b))
                        })
                        .expect("the bond's own point is a candidate");
                    uniform &= phase[nearest] == phase[i];
                    resistance += 1.0 / conductivity[nearest];
                }
                if !uniform {
                    *k = SAMPLES as f64 / resistance;
                }
            }
        });
    out
}

/// Eq. 112.
#[inline(always)]
pub fn harmonic(ki: f64, kj: f64) -> f64 {
    2.0 * ki * kj / (ki + kj)
}
