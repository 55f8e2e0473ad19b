//! Non-local continuum-surface-force (CSF) surface tension (spec §3.3, §4.4, §4.6, §5.6;
//! Brackbill, Kothe & Zemach 1992; Morris 2000; Adami, Hu & Adams 2010).
//!
//! Colour gradient (Eqs. 60–62) over the members j of fluid point i of a *different* phase
//! (dc_ij = 0 for same-phase and fictitious members), delta_i = |grad c_i| (Eq. 64):
//!
//!   grad c_i = sum_j dc_ij g1(xi_ij) V_j,   dc_ij = 1 (Eq. 61) or 2 rho_i / (rho_i + rho_j) (Eq. 62).
//!
//! The normal comes from the plain gradient G_i of Eq. 61 (Eq. 63), by default smoothed as the
//! kernel average of the family's G_j turned towards i's other phase (`normals = "smoothed"`);
//! reliable normals (Eq. 73): N_i = 1 if |G_i| > 0.01 / dx. Curvature (Eqs. 74–78) of the
//! corrected normals n* (`wetting.rs`), phi_ij = -1 across the interface and +1 within a phase:
//!
//!   kappa_i = -tr(G_i B_i^-T),   G_i = sum_j min(N_i, N_j) (phi_ij n*_j - n*_i) (g1(xi_ij) V_j)^T,
//!
//! B_i the moment matrix of the reliable members (`curvature = "reliable-family"`; Eq. 77's
//! kernel-mass fraction C as `"kernel-fraction"` and where det B <= 1e-3). Normal force (Eqs. 24,
//! 79): F_i = gamma_i kappa_i n*_i delta_i; beside a wall F_i = gamma_i kappa_i grad c_i, the
//! direction the pressure sum's jump balances. With `force_curvature = "interface"` (the default
//! with the weighted colour) the force carries the curvature of the parallel curve through the
//! interface, kappa_Gamma = kappa** / max(1 - kappa** d, 1/2), d the distance to the interface.
//! Capillary limit (Eq. 125): dt <= 0.25 sqrt(rho_bar dx^3 / (2 pi gamma_max)).
//! Derivations and measurements: `docs/method/surface_tension.md`.

pub mod resolution;
pub mod section;
pub(crate) mod state;

use super::{DrivingPressure, DtLimit, Term};
use crate::kernels::neighbours::NeighbourList;
use crate::kernels::operators::Operators;
use crate::kernels::points::{painted_counts, MaterialPoints};
use crate::kernels::walls::NO_COLOUR;
use crate::physics::fields::FieldKey;
use crate::scene::Scene;
use crate::Vec2;
use nalgebra::Matrix2;
use rayon::prelude::*;
pub use section::{ColourDifference, CurvatureCorrection, ForceCurvature, NormalEstimate, SurfaceTension};

/// Name of the effect in scenes, plans and reports.
pub const EFFECT: &str = "surface_tension";

/// The Young-Laplace jump gamma / R of the largest painted body (R of the disc of its area).
pub fn laplace_pressure(scene: &Scene) -> Option<DrivingPressure> {
    let st = SurfaceTension::of(scene)?;
    let largest = painted_counts(scene)
        .into_iter()
        .skip(1)
        .max()
        .filter(|&c| c > 0)?;
    let radius = (largest as f64 * scene.domain.spacing.powi(2) / std::f64::consts::PI).sqrt();
    Some(DrivingPressure {
        pressure: st.coefficient / radius,
        reason: format!("Young-Laplace gamma / R, R = {radius:.4e} m"),
    })
}

/// Interface curvature (1/m) (filled for the outputs).
pub const CURVATURE: FieldKey<f64> = FieldKey::scalar("curvature", "1/m");
/// Interface normal the curvature and force use (with wetting the corrected n* of Eq. 70),
/// filled for the outputs.
pub const NORMAL: FieldKey<Vec2> = FieldKey::vector("normal", "1");
/// Surface force per unit volume (N/m^3) (filled for the outputs).
pub const SURFACE_FORCE: FieldKey<Vec2> = FieldKey::vector("surface_force", "N/m^3");

/// Morris's reliable-normal threshold eps = RELIABLE_FRACTION / dx (Eq. 73).
pub const RELIABLE_FRACTION: f64 = 0.01;

/// Smallest det B (B = I for a full family) for which the reliable-family divergence is used;
/// below it the kept bonds are too close to one line and the kernel fraction C is used.
pub const MIN_MOMENT_DETERMINANT: f64 = 1e-3;

/// Half-width of the cylinder about a point's normal line, in its local spacing sqrt(V_i), in
/// which the members that place the interface are sought (see `band_offset`): wide enough to
/// hold a lattice neighbour of a 45° normal (0.71 spacings off the line).
pub const BAND_CYLINDER: f64 = 0.75;

/// Smallest 1 - kappa d of the interface curvature kappa / (1 - kappa d) (curvature radius
/// under 2 d is not resolved).
pub const MIN_OFFSET_FACTOR: f64 = 0.5;

/// Terms this effect adds to the step.
pub const TERMS: &[Term] = &[
    Term {
        effect: EFFECT,
        name: "colour gradient sum_j dc_ij g1 V_j over cross-phase fluid pairs, delta = |grad c|, \
               unit normal from the plain gradient",
        equation: "Eqs. 60-64",
    },
    Term {
        effect: EFFECT,
        name: "curvature: divergence of phi_ij n_j over the reliable members (eps = 0.01/dx), \
               PDDO functions of the reliable family or the correction factor C, phase-normal \
               coefficient phi",
        equation: "Eqs. 72-78",
    },
    Term {
        effect: EFFECT,
        name: "normal CSF force gamma kappa n delta (gamma kappa grad c beside walls), kappa at the \
               point or carried along n to the interface",
        equation: "Eq. 79",
    },
];

/// Colour difference of a cross-phase pair (spec Eqs. 61/62).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Colour {
    /// dc_ij = 1 (Eq. 61).
    Plain,
    /// dc_ij = 2 rho_i / (rho_i + rho_j) (Eq. 62, Adami et al. 2010), for large density ratios.
    DensityWeighted,
}

/// Inputs of one evaluation. Everything per point is indexed like [`MaterialPoints`]: fluid
/// points `0..n_fluid`, then fictitious points.
pub struct InterfaceInput<'a> {
    /// Positions, phase, volume, `n_fluid`, spacing and horizon.
    pub points: &'a MaterialPoints,
    /// Current density of the fluid points (len `n_fluid`).
    pub density: &'a [f64],
    /// Fluid families (row r is fluid point r).
    pub neighbours: &'a NeighbourList,
    /// PDDO functions of the fluid families; `gradient` (g1 V_j) must be built.
    pub operators: &'a Operators,
    pub colour: Colour,
    pub normals: NormalEstimate,
    pub correction: CurvatureCorrection,
    pub force_curvature: ForceCurvature,
    /// The phase each fictitious point stands for in the colour gradient, or none for all
    /// (`physics/wetting.rs`: `NO_COLOUR` for none), with the fluids' rest densities for the
    /// weighted colour difference of those members.
    pub wall_colour: Option<WallColours<'a>>,
}

/// The colours of the fictitious points (one per fictitious point) and the rest density of each
/// fluid.
#[derive(Clone, Copy)]
pub struct WallColours<'a> {
    pub colour: &'a [u8],
    pub rest_density: &'a [f64],
}

impl InterfaceInput<'_> {
    /// Panics if the inputs do not fit together.
    fn check(&self) {
        let n = self.points.n_fluid;
        assert_eq!(self.density.len(), n, "one density per fluid point");
        assert_eq!(self.neighbours.rows(), n, "one neighbour row per fluid point");
        assert_eq!(
            self.operators.gradient.len(),
            self.neighbours.bonds(),
            "the gradient PDDO functions must be built"
        );
    }

    /// Plain (Eq. 61) and chosen-colour colour gradients of fluid point i, in one pass, and
    /// whether its family holds fictitious points. With wall colours the fictitious members of
    /// another colour complete the gradients of points that have a fluid member of another
    /// phase; they make no other point an interface point.
    fn colour_gradients(&self, i: usize) -> (Vec2, Vec2, bool) {
        let points = self.points;
        let (phase, rho) = (points.phase[i], self.density[i]);
        let weighted = self.colour == Colour::DensityWeighted;
        let dc = |rho_j: f64| if weighted { 2.0 * rho / (rho + rho_j) } else { 1.0 };
        let mut plain = Vec2::zeros();
        let mut chosen = Vec2::zeros();
        let mut wall_plain = Vec2::zeros();
        let mut wall_chosen = Vec2::zeros();
        let mut beside_wall = false;
        for (b, &j) in self.neighbours.range(i).zip(self.neighbours.of(i)) {
            let j = j as usize;
            let g = self.operators.gradient[b];
            if j >= points.n_fluid {
                beside_wall = true;
                if let Some(walls) = self.wall_colour {
                    let colour = walls.colour[j - points.n_fluid];
                    if colour != NO_COLOUR && colour != phase {
                        wall_plain += g;
                        wall_chosen += g * dc(walls.rest_density[colour as usize]);
                    }
                }
            } else if points.phase[j] != phase {
                plain += g;
                chosen += g * dc(self.density[j]);
            }
        }
        if plain != Vec2::zeros() {
            plain += wall_plain;
            chosen += wall_chosen;
        }
        (plain, chosen, beside_wall)
    }

    /// Unit normal of fluid point i from the kernel average of the plain colour gradients of its
    /// fluid family, each turned towards i's other phase (`plain[i]` must be non-zero).
    fn smoothed_normal(&self, i: usize, plain: &[Vec2]) -> Vec2 {
        let points = self.points;
        let (xi, phase) = (points.position[i], points.phase[i]);
        let inv_delta2 = 1.0 / (points.horizon * points.horizon);
        let w = self.operators.weight;
        let mut sum = plain[i] * (w.at(0.0) * points.volume[i]);
        for &j in self.neighbours.of(i) {
            let j = j as usize;
            if j >= points.n_fluid || plain[j] == Vec2::zeros() {
                continue;
            }
            let weight = w.at(points.periodicity.bond(xi, points.position[j]).norm_squared() * inv_delta2)
                * points.volume[j];
            let towards_other = if points.phase[j] == phase { 1.0 } else { -1.0 };
            sum += plain[j] * (towards_other * weight);
        }
        let size = sum.norm();
        if size > 0.0 {
            sum / size
        } else {
            plain[i].normalize()
        }
    }

    /// Distance d_i from fluid point i along its normal to the interface, halfway between the
    /// farthest member of its own phase (i itself included) and the nearest member of the other
    /// phase, among the fluid members within `BAND_CYLINDER` of i's local spacing of the normal
    /// line; 0 when no member of the other phase lies there.
    fn band_offset(&self, i: usize, normal: Vec2) -> f64 {
        let points = self.points;
        let (xi, phase) = (points.position[i], points.phase[i]);
        let reach = BAND_CYLINDER * points.volume[i].sqrt();
        let (mut own, mut other) = (0.0_f64, f64::INFINITY);
        for &j in self.neighbours.of(i) {
            let j = j as usize;
            if j >= points.n_fluid {
                continue;
            }
            let bond = points.periodicity.bond(xi, points.position[j]);
            let along = bond.dot(&normal);
            if (bond - normal * along).norm() >= reach {
                continue;
            }
            if points.phase[j] == phase {
                own = own.max(along);
            } else {
                other = other.min(along);
            }
        }
        if other.is_finite() {
            0.5 * (own + other)
        } else {
            0.0
        }
    }

    /// kappa** of a reliable fluid point i (Eq. 77, or the reliable-family divergence); 0 if no
    /// member is kept.
    fn curvature(&self, i: usize, reliable: &[bool], normals: &[Vec2]) -> f64 {
        let points = self.points;
        let (xi, ni, phase) = (points.position[i], normals[i], points.phase[i]);
        let kept = |j: usize| j < points.n_fluid && reliable[j];
        let mut jacobian = Matrix2::zeros();
        let mut moments = Matrix2::zeros();
        for (b, &j) in self.neighbours.range(i).zip(self.neighbours.of(i)) {
            let j = j as usize;
            if kept(j) {
                let nj = if points.phase[j] == phase {
                    normals[j]
                } else {
                    -normals[j]
                };
                let g = self.operators.gradient[b];
                jacobian += (nj - ni) * g.transpose();
                moments += g * points.periodicity.bond(xi, points.position[j]).transpose();
            }
        }
        if self.correction == CurvatureCorrection::ReliableFamily
            && moments.determinant() > MIN_MOMENT_DETERMINANT
        {
            if let Some(inverse) = moments.transpose().try_inverse() {
                return -(jacobian * inverse).trace();
            }
        }
        // the kernel fraction C: weights only where it is used
        let inv_delta2 = 1.0 / (points.horizon * points.horizon);
        let w = self.operators.weight;
        let (mut kept_weight, mut all) = (0.0, 0.0);
        for &j in self.neighbours.of(i) {
            let j = j as usize;
            let q2 = points.periodicity.bond(xi, points.position[j]).norm_squared() * inv_delta2;
            let weight = w.at(q2) * points.volume[j];
            all += weight;
            if kept(j) {
                kept_weight += weight;
            }
        }
        if kept_weight > 0.0 {
            -jacobian.trace() * all / kept_weight
        } else {
            0.0
        }
    }
}

/// Per-fluid-point interface quantities (len `n_fluid` each), reused between steps: after the
/// first evaluation nothing is allocated while the number of fluid points stays the same.
#[derive(Debug, Clone, Default)]
pub struct Interface {
    /// grad c with the chosen colour difference (Eq. 61 or 62).
    pub gradient: Vec<Vec2>,
    /// grad c with the plain colour difference (Eq. 61), which gives the normals.
    pub plain: Vec<Vec2>,
    /// delta = |grad c| (Eq. 64).
    pub delta: Vec<f64>,
    /// Unit normal from the plain colour gradient (Eq. 63, smoothed or raw), from the point's
    /// own phase towards the other; zero where the point's plain gradient vanishes.
    pub normal: Vec<Vec2>,
    /// N (Eq. 73): |G| > 0.01 / dx on the plain gradient.
    pub reliable: Vec<bool>,
    /// Whether the point's family holds fictitious points: there the normal force takes the
    /// direction of the colour gradient (see the module comment).
    pub beside_wall: Vec<bool>,
    /// kappa** (Eqs. 74–78); 0 where not reliable or C = 0.
    pub curvature: Vec<f64>,
    /// The curvature the normal force carries: kappa** itself, or carried along the normal
    /// to the interface, kappa** / max(1 - kappa** d, 1/2) (see the module comment).
    pub force_curvature: Vec<f64>,
    /// d: the distance along the point's normal to the interface (`band_offset`), where the
    /// curvature is non-zero; 0 elsewhere. The wetting correction places the band's jump with
    /// it (`physics/wetting.rs`).
    pub offset: Vec<f64>,
}

impl Interface {
    /// Colour gradient, delta, normals and reliable flags (first pass).
    pub fn detect(&mut self, input: &InterfaceInput) {
        input.check();
        let n = input.points.n_fluid;
        self.gradient.resize(n, Vec2::zeros());
        self.plain.resize(n, Vec2::zeros());
        self.delta.resize(n, 0.0);
        self.normal.resize(n, Vec2::zeros());
        self.reliable.resize(n, false);
        self.beside_wall.resize(n, false);
        let eps = RELIABLE_FRACTION / input.points.spacing;
        (
            &mut self.gradient,
            &mut self.plain,
            &mut self.delta,
            (&mut self.normal, &mut self.reliable, &mut self.beside_wall),
        )
            .into_par_iter()
            .enumerate()
            .for_each(
                |(i, (gradient, plain_gradient, delta, (normal, reliable, beside_wall)))| {
                    let (plain, chosen, wall) = input.colour_gradients(i);
                    *beside_wall = wall;
                    *gradient = chosen;
                    *plain_gradient = plain;
                    *delta = chosen.norm();
                    let size = plain.norm();
                    *normal = if size > 0.0 { plain / size } else { Vec2::zeros() };
                    *reliable = size > eps;
                },
            );
        if input.normals == NormalEstimate::Smoothed {
            let plain = &self.plain;
            self.normal.par_iter_mut().enumerate().for_each(|(i, normal)| {
                if plain[i] != Vec2::zeros() {
                    *normal = input.smoothed_normal(i, plain);
                }
            });
        }
    }

    /// Curvature from `normals` (normally `self.normal`; with wetting the corrected n*) — the
    /// second pass, after [`Self::detect`].
    pub fn curvature_from(&mut self, input: &InterfaceInput, normals: &[Vec2]) {
        input.check();
        let n = input.points.n_fluid;
        assert_eq!(self.reliable.len(), n, "detect the interface first");
        assert_eq!(normals.len(), n, "one normal per fluid point");
        self.curvature.resize(n, 0.0);
        self.force_curvature.resize(n, 0.0);
        self.offset.resize(n, 0.0);
        let reliable = &self.reliable;
        (&mut self.curvature, &mut self.force_curvature, &mut self.offset)
            .into_par_iter()
            .enumerate()
            .for_each(|(i, (kappa, carried, offset))| {
                *kappa = if reliable[i] {
                    input.curvature(i, reliable, normals)
                } else {
                    0.0
                };
                *offset = if *kappa != 0.0 {
                    input.band_offset(i, normals[i])
                } else {
                    0.0
                };
                *carried = if *kappa != 0.0 && input.force_curvature == ForceCurvature::Interface {
                    *kappa / (1.0 - *kappa * *offset).max(MIN_OFFSET_FACTOR)
                } else {
                    *kappa
                };
            });
    }

    /// Normal CSF force per unit volume F_i = gamma_i kappa_i n*_i delta_i (Eq. 79), and
    /// gamma_i kappa_i grad c_i beside a wall, added into `force` (len `n_fluid`); Eq. 79 at
    /// every point added into `reaction`: the force the wall's normal pressure gradient
    /// balances (see the module comment). `gamma`: one value per fluid point; `normals` as in
    /// [`Self::curvature_from`].
    pub fn add_normal_force(
        &self,
        gamma: &[f64],
        normals: &[Vec2],
        force: &mut [Vec2],
        reaction: &mut [Vec2],
    ) {
        let n = self.curvature.len();
        assert_eq!(self.delta.len(), n, "detect and curvature must be computed");
        assert_eq!(gamma.len(), n, "one surface tension per fluid point");
        assert_eq!(normals.len(), n, "one normal per fluid point");
        assert_eq!(force.len(), n, "one force per fluid point");
        assert_eq!(reaction.len(), n, "one reaction per fluid point");
        (force, reaction, normals, gamma, &self.force_curvature)
            .into_par_iter()
            .zip((&self.delta, &self.gradient, &self.beside_wall))
            .for_each(
                |((f, r, normal, &gamma, &kappa), (&delta, gradient, &beside_wall))| {
                    if kappa != 0.0 && delta > 0.0 {
                        let eq79 = normal * (gamma * kappa * delta);
                        *f += if beside_wall {
                            gradient * (gamma * kappa)
                        } else {
                            eq79
                        };
                        *r += eq79;
                    }
                },
            );
    }
}

/// The capillary time-step limit (Eq. 125): 0.25 sqrt(rho_bar dx^3 / (2 pi gamma_max)), with
/// rho_bar the mean of the fluids' reference densities (Brackbill 1992).
pub fn capillary_limit(spacing: f64, mean_density: f64, max_gamma: f64) -> DtLimit {
    DtLimit {
        effect: EFFECT,
        name: "capillary 0.25 sqrt(rho_bar dx^3 / (2 pi gamma_max)) (Eq. 125)",
        value: 0.25 * (mean_density * spacing.powi(3) / (2.0 * std::f64::consts::PI * max_gamma)).sqrt(),
    }
}
