//! Navier slip in a band around each contact line on a no-slip wetting wall.
//!
//! On a no-slip wall a moving contact line is the Huh–Scriven singularity: the viscous stress
//! diverges as 1/r at the line and the dissipation logarithmically, so no finite force moves
//! it. Discretisations move it by their own slip (a VOF cell's face velocity, about one
//! spacing), and where they have none the foot of a particle drop rolls over the gas at the
//! wall. As Spelt (J. Comput. Phys. 207 (2005) 389) and Afkhami, Zaleski & Bussmann
//! (J. Comput. Phys. 228 (2009) 5370) relieve it, the fictitious points of a no-slip wall that
//! carries wetting take the Navier slip u_t = L du_t/dn (the rule of `flow.rs`, slip length
//! L = `effects.wetting.slip_length`) where their mirror image lies within
//! `effects.wetting.slip_band` of a contact line along the wall; everywhere else the wall stays
//! no-slip. At rest the slip has no velocity to act on, so the equilibrium does not depend on
//! L or the band; for a contact-line speed that converges as dx falls, fix both in metres.
//!
//! Contact points: the fluid points of the first layer (under one spacing from the wall)
//! sorted along it; two neighbours in that order of which one is of the wetting fluid and the
//! other not have a contact point at their midpoint (across the period when the wall's
//! direction is periodic).

use crate::kernels::points::MaterialPoints;
use crate::scene::WallSide;
use crate::Vec2;

/// The Navier slip a wetting effect asks of its no-slip walls near the contact lines.
#[derive(Debug, Clone, PartialEq)]
pub struct SlipBand {
    /// The wetting fluid's phase.
    pub liquid: u8,
    /// The wetting walls (those with a no-slip velocity slip).
    pub walls: Vec<WallSide>,
    /// Navier slip length (m).
    pub slip_length: f64,
    /// Half-width of the band along the wall (m); 0 = no slip anywhere.
    pub band: f64,
}

/// The walls that slip near their contact lines and where those lines are.
#[derive(Debug, Clone)]
pub struct ContactLineSlip {
    /// The wetting fluid's phase.
    liquid: u8,
    /// Half-width of the band along the wall (m).
    band: f64,
    /// The no-slip wetting walls.
    sides: Vec<WallSide>,
    /// The contact points on each of `sides`, at the last [`ContactLineSlip::locate`].
    contacts: Vec<Vec<Vec2>>,
    /// Scratch: the first layer of one wall, sorted along it.
    layer: Vec<(f64, usize)>,
}

impl ContactLineSlip {
    pub fn new(liquid: u8, band: f64, sides: Vec<WallSide>) -> ContactLineSlip {
        ContactLineSlip {
            liquid,
            band,
            contacts: vec![Vec::new(); sides.len()],
            layer: Vec::new(),
            sides,
        }
    }

    /// Find the contact points of every wall at the current positions.
    pub fn locate(&mut self, points: &MaterialPoints) {
        for (side, contacts) in self.sides.iter().zip(&mut self.contacts) {
            contact_points(points, *side, self.liquid, &mut self.layer, contacts);
        }
    }

    /// Whether a fictitious point at `x` behind `side` mirrors into a band.
    pub fn slips(&self, points: &MaterialPoints, side: WallSide, x: Vec2) -> bool {
        let Some(k) = self.sides.iter().position(|&s| s == side) else {
            return false;
        };
        let tangent = tangent(side);
        self.contacts[k]
            .iter()
            .any(|&m| points.periodicity.bond(x, m).dot(&tangent).abs() <= self.band)
    }
}

/// The unit direction along `side`.
fn tangent(side: WallSide) -> Vec2 {
    match side {
        WallSide::Bottom | WallSide::Top => Vec2::new(1.0, 0.0),
        WallSide::Left | WallSide::Right => Vec2::new(0.0, 1.0),
    }
}

/// The contact points of the first layer on `side` into `out` (midpoints of the pairs that
/// change between the `liquid` phase and another one along the wall); `layer` is scratch.
pub fn contact_points(
    points: &MaterialPoints,
    side: WallSide,
    liquid: u8,
    layer: &mut Vec<(f64, usize)>,
    out: &mut Vec<Vec2>,
) {
    let tangent = tangent(side);
    layer.clear();
    layer.extend(
        (0..points.n_fluid)
            .filter(|&i| points.distance_inside(side, points.position[i]) < points.spacing)
            .map(|i| (points.position[i].dot(&tangent), i)),
    );
    layer.sort_by(|a, b| a.0.total_cmp(&b.0));
    let periodic = points.periodicity.period[side.axis() ^ 1].is_some();
    let pairs = layer.len().saturating_sub(usize::from(!periodic));
    let wets = |i: usize| points.phase[i] == liquid;
    out.clear();
    out.extend(
        (0..pairs)
            .map(|k| (layer[k].1, layer[(k + 1) % layer.len()].1))
            .filter(|&(a, b)| a != b && wets(a) != wets(b))
            .map(|(a, b)| {
                let (xa, xb) = (points.position[a], points.position[b]);
                points
                    .periodicity
                    .wrap(xa + 0.5 * points.periodicity.bond(xa, xb))
            }),
    );
}
