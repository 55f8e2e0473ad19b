//! Periodic boundaries: minimum-image bonds in a box [0, Lx] x [0, Ly] periodic in x and/or y.
//!
//! In a periodic direction of period L, the bond from x_i to x_j is the shortest of the images
//! x_j + k L - x_i, k integer (the minimum-image convention, e.g. Allen & Tildesley, "Computer
//! Simulation of Liquids", §1.5.2): d - L round(d / L) with d = x_j - x_i. It is the bond to the
//! only image within the horizon as long as L exceeds twice the family radius, which the scene
//! validation guarantees (L > 2 (delta + dx)). Non-periodic directions keep d = x_j - x_i
//! exactly, so that a box without periodic directions behaves bit for bit as before.

use crate::Vec2;

/// Minimum-image bonds in a box [0, Lx] x [0, Ly] that may be periodic in x and/or y.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Periodicity {
    /// The period of each direction (the box size), None where it is not periodic.
    pub period: [Option<f64>; 2],
}

/// The minimum image of a bond component `d` for the period `period`.
#[inline(always)]
fn image(d: f64, period: Option<f64>) -> f64 {
    match period {
        None => d,
        Some(l) => d - l * (d / l).round(),
    }
}

/// `x` brought into [0, L) for the period `period`.
#[inline]
fn wrap_component(x: f64, period: Option<f64>) -> f64 {
    match period {
        None => x,
        Some(l) => {
            let r = x.rem_euclid(l);
            // rem_euclid may round up to l itself for tiny negative x.
            if r < l {
                r
            } else {
                0.0
            }
        }
    }
}

impl Periodicity {
    /// No periodic direction.
    pub const NONE: Periodicity = Periodicity { period: [None, None] };

    /// Periodic with period `size[a]` in each direction a with `periodic[a]`.
    pub fn new(size: [f64; 2], periodic: [bool; 2]) -> Periodicity {
        Periodicity {
            period: [0, 1].map(|a| periodic[a].then_some(size[a])),
        }
    }

    /// x_to - x_from with the minimum-image convention in periodic directions.
    #[inline(always)]
    pub fn bond(&self, from: Vec2, to: Vec2) -> Vec2 {
        let d = to - from;
        Vec2::new(image(d.x, self.period[0]), image(d.y, self.period[1]))
    }

    /// Bring a position back into [0, L) in periodic directions.
    pub fn wrap(&self, x: Vec2) -> Vec2 {
        Vec2::new(
            wrap_component(x.x, self.period[0]),
            wrap_component(x.y, self.period[1]),
        )
    }
}
