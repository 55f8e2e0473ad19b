//! Contact angle, cap height and base width of a wetting fluid, measured from the simulated
//! shape (not from the prescription), for `summary.json`.
//!
//! Interface points are the midpoints of the bonds shorter than 1.5 dx between a point of the
//! wetting fluid and a point of another fluid; those closer to a wall than the reach of the
//! triple-line blend (d_max = 2 dx, Eq. 71: the two fluid layers with f_w > 0) are left out,
//! because there the prescription rather than the cap shapes the interface. A circle is
//! fitted to them by algebraic least squares (Kasa 1976: x^2 + y^2 + D x + E y + F = 0, solved
//! for D, E, F in coordinates centred on the points' mean), giving the centre c and radius R.
//! The wall the fluid rests on is the listed wetting wall with the most points of the fluid in
//! its first layer (closer than dx to its surface). With d_c the signed distance of c from that
//! wall surface (positive on the fluid side), the circle meets the wall at the angle, measured
//! inside the fluid (spec §6.3),
//!
//!   cos theta = -d_c / R,   cap height h = R + d_c,   base width w = 2 sqrt(R^2 - d_c^2),
//!
//! so that a cap with theta < 90° has its centre below the wall. The values are NaN (null in
//! JSON) when the fluid touches no listed wall or has fewer than 5 interface points to fit.

use crate::kernels::neighbours::NeighbourList;
use crate::kernels::points::MaterialPoints;
use crate::scene::WallSide;
use crate::Vec2;
use nalgebra::{Matrix3, Vector3};

/// Fewest interface points a circle is fitted to.
pub const MIN_FIT_POINTS: usize = 5;

/// The measured contact: angle (degrees), cap height and base width (m), and the fitted circle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    pub angle_deg: f64,
    pub cap_height: f64,
    pub base_width: f64,
    pub centre: Vec2,
    pub radius: f64,
    pub wall: WallSide,
}

/// Circle through `xs` by algebraic least squares: (centre, radius), None if degenerate
/// (fewer than 3 points, collinear points).
pub fn fit_circle(xs: &[Vec2]) -> Option<(Vec2, f64)> {
    if xs.len() < 3 {
        return None;
    }
    let mean = xs.iter().sum::<Vec2>() / xs.len() as f64;
    let mut normal = Matrix3::zeros();
    let mut rhs = Vector3::zeros();
    for x in xs {
        let d = x - mean;
        let row = Vector3::new(d.x, d.y, 1.0);
        normal += row * row.transpose();
        rhs -= row * d.norm_squared();
    }
    let eigenvalues = normal.symmetric_eigenvalues();
    if eigenvalues.min() <= 1e-12 * eigenvalues.max() {
        return None;
    }
    let [a, b, c]: [f64; 3] = normal.cholesky()?.solve(&rhs).into();
    let centre = Vec2::new(-0.5 * a, -0.5 * b);
    let r2 = centre.norm_squared() - c;
    (r2 > 0.0).then(|| (mean + centre, r2.sqrt()))
}

/// The wall among `walls` with the most points of `phase` in its first layer.
fn resting_wall(points: &MaterialPoints, phase: u8, walls: &[WallSide]) -> Option<WallSide> {
    let counts = walls.iter().map(|&side| {
        let count = (0..points.n_fluid)
            .filter(|&i| {
                points.phase[i] == phase && points.distance_inside(side, points.position[i]) < points.spacing
            })
            .count();
        (count, side)
    });
    counts
        .filter(|(count, _)| *count > 0)
        .max_by_key(|(count, _)| *count)
        .map(|(_, side)| side)
}

/// Measures the contact of the fluid of `phase` with one of `walls`, leaving out the interface
/// within `clearance` (m) of the wall (the wetting's transition band); None when it touches no
/// listed wall or the fit has too few points.
pub fn measure(
    points: &MaterialPoints,
    neighbours: &NeighbourList,
    phase: u8,
    walls: &[WallSide],
    clearance: f64,
) -> Option<Contact> {
    let wall = resting_wall(points, phase, walls)?;
    let n = points.n_fluid;
    let reach = 1.5 * points.spacing;
    let mut interface = Vec::new();
    for i in (0..n).filter(|&i| points.phase[i] == phase) {
        let xi = points.position[i];
        for &j in neighbours.of(i) {
            let j = j as usize;
            if j >= n || points.phase[j] == phase {
                continue;
            }
            let bond = points.periodicity.bond(xi, points.position[j]);
            if bond.norm() >= reach {
                continue;
            }
            let mid = points.periodicity.wrap(xi + 0.5 * bond);
            if WallSide::ALL
                .iter()
                .all(|&side| points.distance_inside(side, mid) > clearance)
            {
                interface.push(mid);
            }
        }
    }
    if interface.len() < MIN_FIT_POINTS {
        return None;
    }
    let (centre, radius) = fit_circle(&interface)?;
    let d_c = points.distance_inside(wall, centre);
    Some(Contact {
        angle_deg: (-d_c / radius).clamp(-1.0, 1.0).acos().to_degrees(),
        cap_height: radius + d_c,
        base_width: 2.0 * (radius * radius - d_c * d_c).max(0.0).sqrt(),
        centre,
        radius,
        wall,
    })
}
