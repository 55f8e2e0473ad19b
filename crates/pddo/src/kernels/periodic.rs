//! Periodic boundaries: minimum-image bonds in a box [0, L_1] x ... x [0, L_D] periodic in any of
//! its directions.
//!
//! In a periodic direction of period L, the bond from x_i to x_j is the shortest of the images
//! x_j + k L - x_i, k integer (the minimum-image convention, e.g. Allen & Tildesley, "Computer
//! Simulation of Liquids", §1.5.2): d - L round(d / L) with d = x_j - x_i. It is the bond to the
//! only image within the horizon as long as L exceeds twice the family radius, which the scene
//! validation guarantees (L > 2 (delta + dx)). Non-periodic directions keep d = x_j - x_i
//! exactly, so that a box without periodic directions behaves bit for bit as before.

use crate::VecN;

/// Minimum-image bonds in a box of D dimensions that may be periodic in any direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Periodicity<const D: usize = 2> {
    /// The period of each direction (the box size), None where it is not periodic.
    pub period: [Option<f64>; D],
}

impl<const D: usize> Default for Periodicity<D> {
    fn default() -> Self {
        Self::NONE
    }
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

impl<const D: usize> Periodicity<D> {
    /// No periodic direction.
    pub const NONE: Periodicity<D> = Periodicity { period: [None; D] };

    /// Periodic with period `size[a]` in each direction a with `periodic[a]`.
    pub fn new(size: [f64; D], periodic: [bool; D]) -> Periodicity<D> {
        Periodicity {
            period: std::array::from_fn(|a| periodic[a].then_some(size[a])),
        }
    }

    /// x_to - x_from with the minimum-image convention in periodic directions.
    #[inline(always)]
    pub fn bond(&self, from: VecN<D>, to: VecN<D>) -> VecN<D> {
        let d = to - from;
        VecN::from_fn(|a, _| image(d[a], self.period[a]))
    }

    /// Bring a position back into [0, L) in periodic directions.
    pub fn wrap(&self, x: VecN<D>) -> VecN<D> {
        VecN::from_fn(|a, _| wrap_component(x[a], self.period[a]))
    }
}
