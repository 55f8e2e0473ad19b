//! Wetting: the contact angle prescribed at the triple line (spec §4.5, Eqs. 65–71; Breinlinger
//! et al. 2013; Meier, Fuchs, Hart & Wall 2021 and their 4C code for the two-phase handling).
//!
//! Wall normal (Eqs. 66–67 in the difference form, c_sf = 1 in any fluid, 0 in the solid):
//!
//!   grad c_sf,i = -sum_{j fictitious} g1(xi_ij) V_j,   n_sf,i = grad c_sf,i / |grad c_sf,i|,
//!
//! for fluid points whose family holds fictitious points of a listed wall and whose |grad c_sf|
//! exceeds 0.01 / dx. Wall distance d_w,i = min_j (-xi_ij . n_sf,i) - dx over those members;
//! transition f_w = clamp(1 - d_w / d_max, 0, 1), d_max = 2 dx (Eq. 71). With s = +1 in the
//! wetting fluid and -1 elsewhere, n_t the normal s n_i projected on the wall plane (Eqs. 65–70):
//!
//!   n_cor,i = s (n_sf cos theta_h + n_t sin theta_h),
//!   n*_i = (f_w n_cor,i + (1 - f_w) n_i) / |f_w n_cor,i + (1 - f_w) n_i|,
//!
//! on interface points with a wall normal (elsewhere n* = n); the curvature and the normal force
//! use n* (`surface_tension.rs`). theta_h (not in the paper) is theta carried to the point's
//! height h above the wall plane on the circle of the band's Laplace jump, per piece of the band
//! (kappa its wetting fluid's curvature, d_l and d_b the offsets of that fluid's band and of the
//! whole band from the interface, `Interface::offset`):
//!   cos theta_h = (h kappa + (1 + kappa d_l) cos theta) / (1 + kappa (d_l - d_b)).
//! Options: `prescribed_normal = "continued-cap"` (the cap continued from the first layer's
//! contact crossing m through each band point) and `wall_colour = "contact-angle"` (fictitious
//! points beside a contact line take the phase of the interface continued into the wall).
//! Derivations, measurements and known limits: `docs/method/wetting.md`.

pub mod resolution;
pub mod section;

use super::effect::Registration;
use super::surface_tension::{MIN_OFFSET_FACTOR, RELIABLE_FRACTION};
use super::{terms_when, Term};
use crate::kernels::neighbours::NeighbourList;
use crate::kernels::operators::Operators;
use crate::kernels::points::{MaterialPoints, WallPlacement};
use crate::kernels::walls::NO_COLOUR;
use crate::physics::fields::FieldKey;
use crate::scene::WallSide;
use crate::Vec2;
use rayon::prelude::*;
pub use section::{PrescribedNormal, WallColour, Wetting};

/// Name of the effect in scenes, plans and reports.
pub const EFFECT: &str = "wetting";

/// Interface normal before the triple-line correction (Eq. 63).
pub const RAW_NORMAL: FieldKey<Vec2> = FieldKey::vector("raw_normal", "1");
/// Wall normal n_sf (Eq. 66; zero away from the wetting walls).
pub const WALL_NORMAL: FieldKey<Vec2> = FieldKey::vector("wall_normal", "1");

/// d_max of Eq. 71 in spacings.
pub const TRANSITION_SPACINGS: f64 = 2.0;

/// Wetting in the registry: its terms; surface tension evaluates it (`TripleLine`).
pub const REGISTRATION: Registration = Registration {
    name: EFFECT,
    section: Some(section::SECTION),
    terms: |scene| terms_when(Wetting::of(scene).is_some(), TERMS),
    check_painted: resolution::require_resolved_equilibrium,
    ..Registration::QUIET
};

/// Terms this effect adds to the step.
pub const TERMS: &[Term] = &[
    Term {
        effect: EFFECT,
        name: "wall normal from the solid-fluid colour gradient, wall distance to the nearest \
               fictitious point",
        equation: "Eqs. 66-68",
    },
    Term {
        effect: EFFECT,
        name: "prescribed normal n_sf cos theta_h + n_t sin theta_h (liquid orientation; \
               theta_h the angle at height h above the wall on the circle of the band's jump, \
               cos theta_h = (h kappa + (1 + kappa d_l) cos theta) / (1 + kappa (d_l - d_b))), continued from \
               the first layer's contact crossing through each band point on the circle of \
               curvature kappa, else blended with the computed one by f_w = 1 - d_w / 2dx",
        equation: "Eqs. 65, 69-71",
    },
];

/// Whether a fictitious point belongs to one of `walls` (corner points to both of theirs).
fn listed(walls: &[WallSide], placement: &WallPlacement) -> bool {
    placement.walls().any(|side| walls.contains(&side))
}

/// The triple-line treatment of one wetting fluid, with its per-fluid-point buffers.
#[derive(Debug, Clone)]
pub struct TripleLine {
    /// Phase index of the wetting fluid.
    pub liquid: u8,
    cos: f64,
    sin: f64,
    walls: Vec<WallSide>,
    /// n_sf of every fluid point (zero where its family holds no fictitious point of a listed
    /// wall).
    pub wall_normal: Vec<Vec2>,
    /// f_w of Eq. 71 (zero where there is no wall normal).
    pub blend: Vec<f64>,
    /// Height h of the point above the wall plane, half a spacing beyond the nearest
    /// fictitious point (zero where there is no wall normal).
    height: Vec<f64>,
    /// The cap the height correction uses, per fluid point (empty without a last curvature;
    /// zero but for the points of `cap_written`).
    cap: Vec<CapShape>,
    /// The points whose `cap` entry the last evaluation wrote (reset at the next).
    cap_written: Vec<usize>,
    /// The band's points (buffer of `cap_curvatures`).
    band_points: Vec<usize>,
    /// Union-find parents of the band's pieces, and each piece's sums, per fluid point; only
    /// the entries of the wetting fluid's band points are set and read (buffers).
    piece: Vec<usize>,
    piece_sums: Vec<[PieceSums; 2]>,
    colour_mode: WallColour,
    prescription: PrescribedNormal,
    /// Per fictitious point, the (blend, squared distance, index) of the interface point its
    /// wall colour comes from (buffer of `colour_walls`; index `usize::MAX` for none).
    colour_source: Vec<(f64, f64, usize)>,
    /// Per fluid point, its contact crossing on the first layer (see `find_crossings`): the
    /// bond to the crossing and the cap's liquid-oriented normal there.
    crossing: Vec<Option<(Vec2, Vec2)>>,
}

/// The cap of a band piece, from the last evaluation: its curvature kappa (positive when
/// convex seen from the wetting fluid: the delta-weighted mean of -kappa** over the wetting
/// fluid's band points), the delta-weighted mean distance d_l of those points inside the
/// interface, and the delta-weighted mean signed distance d_b of the whole band's points
/// (both fluids', positive inside the wetting fluid): where the band's jump lies.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CapShape {
    pub curvature: f64,
    pub own_offset: f64,
    pub band_offset: f64,
}

/// Delta-weighted sums of one band piece: (-kappa delta, delta, d delta) over the wetting
/// fluid's points, (s d delta, delta) over all its points (s = +1 wetting, -1 other).
#[derive(Debug, Clone, Copy, Default)]
struct PieceSums {
    curvature: f64,
    weight: f64,
    own_offset: f64,
    band_offset: f64,
    band_weight: f64,
}

/// The curvature of the last evaluation, which the height correction of the prescribed angle
/// reads (see the module notes), with the current interface's weights and flags. All slices
/// have one value per fluid point.
pub struct LastCurvature<'a> {
    /// kappa of each point at the last evaluation, from its own phase's side
    /// (`Interface::curvature`).
    pub curvature: &'a [f64],
    /// The current delta of each point, the weight of its curvature.
    pub delta: &'a [f64],
    /// d of each point at the last evaluation (`Interface::offset`).
    pub offset: &'a [f64],
    /// The current reliable flags (Eq. 73).
    pub reliable: &'a [bool],
    /// Whether each point's family holds fictitious points (current).
    pub beside_wall: &'a [bool],
}

impl TripleLine {
    pub fn new(wetting: &Wetting) -> TripleLine {
        let theta = wetting.contact_angle.to_radians();
        TripleLine {
            liquid: wetting.fluid as u8,
            cos: theta.cos(),
            sin: theta.sin(),
            walls: wetting.walls.clone(),
            wall_normal: Vec::new(),
            blend: Vec::new(),
            height: Vec::new(),
            cap: Vec::new(),
            cap_written: Vec::new(),
            band_points: Vec::new(),
            piece: Vec::new(),
            piece_sums: Vec::new(),
            colour_mode: wetting.wall_colour,
            prescription: wetting.prescribed_normal,
            colour_source: Vec::new(),
            crossing: Vec::new(),
        }
    }

    /// Whether the fictitious points carry a colour (`wall_colour = "contact-angle"`).
    pub fn colours_walls(&self) -> bool {
        self.colour_mode == WallColour::ContactAngle
    }

    /// The colour of the listed walls' fictitious points near a contact line (the phase each
    /// stands for in the colour gradient, [`NO_COLOUR`] for none), one per fictitious point
    /// into `colour`, from the interface continued into the wall along its tangent at the
    /// prescribed angle. Each fictitious point takes the reliable interface point beside it
    /// with the largest blend f_w (the first layer first), the nearest among equal ones; the
    /// interface lies half a spacing from that point along its normal n*, and the fictitious
    /// point is of the wetting fluid on the wetting fluid's side of the line through it normal
    /// to n*, of the other fluid on the other side. Fictitious points with no such point in
    /// reach carry no colour. `normals` are the corrected normals n* (those of the last
    /// evaluation), `reliable[i]` whether point i has a reliable normal (Eq. 73).
    pub fn colour_walls(
        &mut self,
        points: &MaterialPoints,
        neighbours: &NeighbourList,
        normals: &[Vec2],
        reliable: impl Fn(usize) -> bool,
        colour: &mut Vec<u8>,
    ) {
        let n = points.n_fluid;
        let rows = points.len() - n;
        colour.clear();
        colour.resize(rows, NO_COLOUR);
        let walls = &self.walls;
        let best = &mut self.colour_source;
        best.clear();
        best.resize(rows, (0.0, f64::INFINITY, usize::MAX));
        for i in (0..n).filter(|&i| self.blend[i] > 0.0 && reliable(i) && normals[i] != Vec2::zeros()) {
            let xi = points.position[i];
            for j in neighbours.of(i).iter().map(|&j| j as usize) {
                if j < n || !listed(walls, &points.walls[j - n]) {
                    continue;
                }
                let distance = points.periodicity.bond(xi, points.position[j]).norm_squared();
                let kept = &mut best[j - n];
                if self.blend[i] > kept.0 || (self.blend[i] == kept.0 && distance < kept.1) {
                    *kept = (self.blend[i], distance, i);
                }
            }
        }
        for (r, &(_, _, i)) in self.colour_source.iter().enumerate() {
            if i == usize::MAX {
                continue;
            }
            let wetting = points.phase[i] == self.liquid;
            let other = if wetting {
                match neighbours
                    .of(i)
                    .iter()
                    .map(|&j| j as usize)
                    .find(|&j| j < n && points.phase[j] != self.liquid)
                {
                    Some(j) => points.phase[j],
                    None => continue,
                }
            } else {
                points.phase[i]
            };
            let s = if wetting { 1.0 } else { -1.0 };
            let liquid_normal = normals[i] * s;
            let bond = points
                .periodicity
                .bond(points.position[i], points.position[n + r]);
            let beyond = bond.dot(&liquid_normal) - s * 0.5 * points.spacing;
            colour[r] = if beyond < 0.0 { self.liquid } else { other };
        }
    }

    /// Wall normals and blend weights of all fluid points for the current positions.
    pub fn detect_walls(
        &mut self,
        points: &MaterialPoints,
        neighbours: &NeighbourList,
        operators: &Operators,
    ) {
        let n = points.n_fluid;
        self.wall_normal.resize(n, Vec2::zeros());
        self.blend.resize(n, 0.0);
        self.height.resize(n, 0.0);
        let d_max = TRANSITION_SPACINGS * points.spacing;
        let threshold = RELIABLE_FRACTION / points.spacing;
        let walls = &self.walls;
        let listed = |j: usize| j >= n && listed(walls, &points.walls[j - n]);
        (&mut self.wall_normal, &mut self.blend, &mut self.height)
            .into_par_iter()
            .enumerate()
            .for_each(|(i, (wall_normal, blend, height))| {
                *wall_normal = Vec2::zeros();
                *blend = 0.0;
                *height = 0.0;
                // members are sorted ascending: the fictitious ones (index n and up) come last
                let bonds = neighbours.range(i);
                let family = neighbours.of(i);
                let first_wall = family.partition_point(|&j| (j as usize) < n);
                let members = &family[first_wall..];
                if !members.iter().any(|&j| listed(j as usize)) {
                    return;
                }
                // Eq. 67 in the difference form: c_sf(x_j) - c_sf(x_i) = -1 for a fictitious
                // (solid) member, 0 for a fluid one (see the module notes)
                let mut gradient = Vec2::zeros();
                for b in bonds.start + first_wall..bonds.end {
                    gradient -= operators.gradient[b];
                }
                let size = gradient.norm();
                if size <= threshold {
                    return;
                }
                let normal = gradient / size;
                let xi = points.position[i];
                let nearest = members
                    .iter()
                    .map(|&j| j as usize)
                    .filter(|&j| listed(j))
                    .map(|j| -points.periodicity.bond(xi, points.position[j]).dot(&normal))
                    .fold(f64::INFINITY, f64::min);
                *wall_normal = normal;
                *blend = (1.0 - (nearest - points.spacing) / d_max).clamp(0.0, 1.0);
                *height = (nearest - 0.5 * points.spacing).max(0.0);
            });
    }

    /// The cap of the wetting fluid's interface for every fluid point, into `cap`: its
    /// curvature (positive for a convex cap of it), the delta-weighted mean of the last
    /// curvature over the reliable band points of the wetting fluid not beside a wall, per
    /// connected piece of its band (points joined through their families), so that each drop
    /// gets its own; over all its reliable band points if every one is beside a wall. The two
    /// offsets of [`CapShape`] are delta-weighted means over the same points, the band's over
    /// them and the reliable points of the other fluids that take the piece. A point of another
    /// fluid takes the piece of its first wetting band member; zero if it has none.
    fn cap_curvatures(
        &mut self,
        neighbours: &NeighbourList,
        phase: &[u8],
        band: &(impl Fn(usize) -> bool + Sync),
        last: &LastCurvature,
    ) {
        let n = self.blend.len();
        let wetting = |i: usize| phase[i] == self.liquid && band(i);
        let root = |piece: &mut [usize], mut i: usize| {
            while piece[i] != i {
                piece[i] = piece[piece[i]];
                i = piece[i];
            }
            i
        };
        // only the band's points are visited: the buffers keep one entry per fluid point, of
        // which those of the wetting band are set here and the caps written last time reset
        let mut band_points = std::mem::take(&mut self.band_points);
        band_points.clear();
        band_points.par_extend((0..n).into_par_iter().filter(|&i| band(i)));
        self.piece.resize(n, 0);
        self.piece_sums.resize(n, [PieceSums::default(); 2]);
        for &i in band_points.iter().filter(|&&i| wetting(i)) {
            self.piece[i] = i;
            self.piece_sums[i] = [PieceSums::default(); 2];
        }
        for &i in band_points.iter().filter(|&&i| wetting(i)) {
            for j in neighbours.of(i).iter().map(|&j| j as usize) {
                if j < n && wetting(j) {
                    let (a, b) = (root(&mut self.piece, i), root(&mut self.piece, j));
                    self.piece[a.max(b)] = a.min(b);
                }
            }
        }
        // the wetting band member whose piece a point takes
        let member = |i: usize| {
            if wetting(i) {
                Some(i)
            } else {
                neighbours
                    .of(i)
                    .iter()
                    .map(|&j| j as usize)
                    .find(|&j| j < n && wetting(j))
            }
        };
        // [away from walls, all]: a point beside a wall adds to the second only
        for &i in band_points.iter().filter(|&&i| last.reliable[i]) {
            let Some(m) = member(i) else { continue };
            let r = root(&mut self.piece, m);
            let (delta, offset) = (last.delta[i], last.offset[i]);
            let kept = if last.beside_wall[i] { 1 } else { 0 };
            for sums in &mut self.piece_sums[r][kept..] {
                if m == i {
                    sums.curvature -= last.curvature[i] * delta;
                    sums.weight += delta;
                    sums.own_offset += offset * delta;
                    sums.band_offset += offset * delta;
                } else {
                    sums.band_offset -= offset * delta;
                }
                sums.band_weight += delta;
            }
        }
        if self.cap.len() == n {
            for &i in &self.cap_written {
                self.cap[i] = CapShape::default();
            }
        } else {
            self.cap.clear();
            self.cap.resize(n, CapShape::default());
        }
        self.cap_written.clear();
        for &i in band_points.iter().filter(|&&i| self.blend[i] > 0.0) {
            if let Some(m) = member(i) {
                let sums = self.piece_sums[root(&mut self.piece, m)];
                let sums = if sums[0].weight > 0.0 { sums[0] } else { sums[1] };
                if sums.weight > 0.0 {
                    self.cap[i] = CapShape {
                        curvature: sums.curvature / sums.weight,
                        own_offset: sums.own_offset / sums.weight,
                        band_offset: sums.band_offset / sums.band_weight,
                    };
                    self.cap_written.push(i);
                }
            }
        }
        self.band_points = band_points;
    }

    /// The cap point i's prescription reads (none without a last curvature): with the continued
    /// cap, which prescribes the interface's own circle throughout, without the band offsets.
    fn cap_at(&self, i: usize) -> Option<CapShape> {
        let cap = *self.cap.get(i)?;
        Some(match self.prescription {
            PrescribedNormal::OwnHeight => cap,
            PrescribedNormal::ContinuedCap => CapShape {
                curvature: cap.curvature,
                ..CapShape::default()
            },
        })
    }

    /// The liquid-oriented normal the cap has at height `height` on the wall of normal `wall`,
    /// turned along `tangent` (liquid to gas): n_sf cos theta_h + t sin theta_h with, on the
    /// circle of the band's jump (see the module notes),
    /// cos theta_h = (h kappa + (1 + kappa d_l) cos theta) / max(1 + kappa (d_l - d_b), 1/2),
    /// which is cos theta + h kappa for d_l = d_b = 0 (theta itself without a cap).
    fn wall_plane_normal(&self, wall: Vec2, tangent: Vec2, height: f64, cap: Option<CapShape>) -> Vec2 {
        let (cos, sin) = match cap {
            Some(cap) => {
                let kappa = cap.curvature;
                let scale = (1.0 + kappa * (cap.own_offset - cap.band_offset)).max(MIN_OFFSET_FACTOR);
                let cos =
                    ((height * kappa + (1.0 + kappa * cap.own_offset) * self.cos) / scale).clamp(-1.0, 1.0);
                (cos, (1.0 - cos * cos).sqrt())
            }
            None => (self.cos, self.sin),
        };
        wall * cos + tangent * sin
    }

    /// The contact crossings of the first layer, into `crossing`: for each first-layer point
    /// a of the wetting fluid (height under one spacing) whose nearest first-layer member b of
    /// another fluid lies along the wall (|xi_ab . n_sf| under half a spacing), the bond
    /// from a to the midpoint m of ab and the liquid-oriented normal the cap has at m.
    fn find_crossings(&mut self, points: &MaterialPoints, neighbours: &NeighbourList) {
        let n = points.n_fluid;
        let spacing = points.spacing;
        let mut crossing = std::mem::take(&mut self.crossing);
        let this = &*self;
        let first_layer =
            |i: usize| i < n && this.wall_normal[i] != Vec2::zeros() && this.height[i] < spacing;
        crossing.clear();
        crossing.resize(n, None);
        crossing.par_iter_mut().enumerate().for_each(|(a, crossing)| {
            if !first_layer(a) || points.phase[a] != this.liquid {
                return;
            }
            let wall = this.wall_normal[a];
            // the nearest first-layer member along the wall of the other kind than `from`'s
            let nearest = |from: usize| {
                let x = points.position[from];
                let wetting = points.phase[from] == this.liquid;
                neighbours
                    .of(from)
                    .iter()
                    .map(|&b| b as usize)
                    .filter(|&b| first_layer(b) && (points.phase[b] == this.liquid) != wetting)
                    .map(|b| (b, points.periodicity.bond(x, points.position[b])))
                    .filter(|(_, bond)| bond.dot(&this.wall_normal[from]).abs() < 0.5 * spacing)
                    .min_by(|x, y| x.1.norm_squared().total_cmp(&y.1.norm_squared()))
            };
            let pair = nearest(a).filter(|&(b, _)| nearest(b).map(|(c, _)| c) == Some(a));
            if let Some((b, bond)) = pair {
                let along = bond - wall * bond.dot(&wall);
                let size = along.norm();
                if size > 0.0 {
                    let height = 0.5 * (this.height[a] + this.height[b]);
                    let normal = this.wall_plane_normal(wall, along / size, height, this.cap_at(a));
                    *crossing = Some((bond * 0.5, normal));
                }
            }
        });
        self.crossing = crossing;
    }

    /// n* (Eq. 70) of the interface points near listed walls, in place; `band[i]` whether
    /// point i has a non-zero colour gradient. With `prescribed_normal = "continued-cap"` a
    /// point with a contact crossing in its family (its own or a member's, the nearest) gets
    /// the normal of the cap continued from that
    /// crossing through the point, the circle of the cap's curvature kappa:
    /// n_cor = s (n_m + kappa (x_i - m)) / |...|, n_m the cap's normal at the crossing m (at
    /// the wall plane's angle); other points (all with the default `"own-height"`) the angle
    /// at their own height, blended by Eq. 71. With `last`
    /// (the curvature of the previous evaluation) the angle is prescribed at the wall plane:
    /// cos theta_h = cos theta + h kappa at height h (see the module notes); without it theta
    /// and kappa = 0.
    pub fn correct(
        &mut self,
        points: &MaterialPoints,
        neighbours: &NeighbourList,
        band: impl Fn(usize) -> bool + Sync,
        last: Option<&LastCurvature>,
        normals: &mut [Vec2],
    ) {
        let phase = &points.phase;
        match last {
            Some(last) => self.cap_curvatures(neighbours, phase, &band, last),
            None => self.cap.clear(),
        }
        if self.prescription == PrescribedNormal::ContinuedCap {
            self.find_crossings(points, neighbours);
        } else {
            self.crossing.clear();
        }
        let this = &*self;
        normals.par_iter_mut().enumerate().for_each(|(i, normal)| {
            let blend = this.blend[i];
            if blend == 0.0 || !band(i) {
                return;
            }
            let cap = this.cap_at(i);
            let kappa = cap.map(|cap| cap.curvature);
            let xi = points.position[i];
            let continued = std::iter::once(i)
                .chain(neighbours.of(i).iter().map(|&j| j as usize))
                .filter_map(|a| {
                    let (half, normal) = this.crossing.get(a).copied().flatten()?;
                    let from_m = points.periodicity.bond(points.position[a], xi) - half;
                    Some((from_m, normal))
                })
                .min_by(|x, y| x.0.norm_squared().total_cmp(&y.0.norm_squared()))
                .map(|(from_m, normal)| normal + from_m * kappa.unwrap_or(0.0))
                .filter(|normal| normal.norm() > 0.5);
            let s = if phase[i] == this.liquid { 1.0 } else { -1.0 };
            let liquid = match continued {
                Some(normal) => normal.normalize(),
                None => {
                    let wall = this.wall_normal[i];
                    let liquid = *normal * s;
                    let along = liquid - wall * liquid.dot(&wall);
                    let size = along.norm();
                    let tangent = if size < 1e-12 { liquid } else { along / size };
                    this.wall_plane_normal(wall, tangent, this.height[i], cap)
                }
            };
            let prescribed = liquid * s;
            let blend = if continued.is_some() { 1.0 } else { blend };
            let blended = prescribed * blend + *normal * (1.0 - blend);
            let size = blended.norm();
            if size > 0.0 {
                *normal = blended / size;
            }
        });
    }
}
