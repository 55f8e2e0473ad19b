//! Discrete peridynamic differential operator (PDDO) in 2D and 3D, first and second order.
//!
//! Madenci, Barut & Futch (2016) CMAME 304; Madenci, Barut & Dorduncu (2019), book; spec
//! §2, Eqs. (1)–(13), discrete form §2.1, Eqs. (≈87)–(≈94). For point i with family H_i and
//! bond xi_ij = x_j - x_i (the minimum image in periodic directions, see `periodic`),
//! derivatives are sums over the family in the difference form (Eq. 1),
//!
//!   (d^P f)_i = sum_j (f_j - f_i) g_N^P(xi_ij) V_j,
//!
//! with the PD functions (Eqs. 8, 12) g_N^P(xi) = w(|xi|) P_N(xi)^T a_N^P, the weight
//! (Eq. 9) w = exp(-4 |xi|^2 / delta^2), the monomials P_1 = [x, y] and
//! P_2 = [x, y, x^2, xy, y^2] (in 3D [x, y, z] and [x, y, z, x^2, xy, xz, y^2, yz, z^2]), and the
//! moment system (Eqs. 10–11, 13) A_N a_N^P = b_N^P, A_N = sum_j w P_N P_N^T V_j, b = e_a for
//! d/dx_a and 2 e or e at the monomial x_a x_b for d2/dx_a^2 or d2/dx_a dx_b. The orthogonality
//! (Eqs. 5–7) makes the operators exact for every polynomial of total degree <= N, whatever the
//! point layout.
//!
//! Conditioning (§2.1 notes): the monomials are built from the scaled bond xi / delta, and the
//! right-hand side is rescaled by 1/delta for the linear and 1/delta^2 for the quadratic
//! monomials, which is exact algebra. Each A is factorised once per point by Cholesky; if that fails or
//! its reciprocal 1-norm condition number is below 1e-12, an SVD pseudo-inverse is used
//! instead and the point is listed in [`Operators::degenerate`]. One 5x5 (9x9) factorisation
//! serves the Laplacian, the Hessian and (for [`GradientOrder::Second`]) the gradient together.
//! The bases per dimension and the 3D closed forms on a lattice: `docs/method/operators.md`.

use crate::kernels::neighbours::{for_each_row_block, NeighbourList};
use crate::kernels::periodic::Periodicity;
use crate::VecN;
use nalgebra::{Const, DMatrix, DimMin, SMatrix, SVector};
use std::ops::Range;

/// Smallest accepted reciprocal condition number of a (scaled) moment matrix.
const MIN_RCOND: f64 = 1e-12;

/// Which moment system gives the first derivatives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GradientOrder {
    /// N = 1 (2x2 system), the paper's g_1^{10}, g_1^{01}.
    First,
    /// N = 2 (5x5 system); identical on a symmetric lattice, more accurate when disordered.
    Second,
}

/// The PDDO weight as a function of q = |xi| / delta.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Weight {
    /// Eq. 9: w = exp(-4 q^2). It is exp(-4) = 0.018 at the horizon, so a member crossing the
    /// horizon changes the operator by a jump: fine on fixed points, impulsive on moving ones.
    #[default]
    Gaussian,
    /// w = exp(-4 q^2) - exp(-4), continuous (zero) at the horizon.
    Tapered,
}

impl Weight {
    /// w at q^2 = |xi|^2 / delta^2 (0 beyond the horizon).
    #[inline(always)]
    pub fn at(self, q2: f64) -> f64 {
        match self {
            Weight::Gaussian => (-4.0 * q2).exp(),
            Weight::Tapered => ((-4.0 * q2).exp() - (-4.0f64).exp()).max(0.0),
        }
    }
}

/// The operators to build.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct OperatorRequest {
    pub gradient: Option<GradientOrder>,
    pub laplacian: bool,
    pub hessian: bool,
    pub weight: Weight,
}

/// Per-bond PD functions multiplied by the neighbour volume V_j, aligned with the bonds of a
/// [`NeighbourList`], in D dimensions.
#[derive(Debug, Clone)]
pub struct Operators<const D: usize = 2> {
    /// g_1(xi_ij) V_j (empty when not requested).
    pub gradient: Vec<VecN<D>>,
    /// (sum_a g_2 of d2/dx_a^2)(xi_ij) V_j (empty when not requested).
    pub laplacian: Vec<f64>,
    /// The symmetric matrix of the g_2 of d2/dx_a dx_b, times V_j (empty when not requested).
    pub hessian: Vec<SMatrix<f64, D, D>>,
    /// Query rows whose moment matrix needed the pseudo-inverse fallback, ascending.
    pub degenerate: Vec<u32>,
    /// The weight the functions were built with.
    pub weight: Weight,
}

impl<const D: usize> Default for Operators<D> {
    fn default() -> Self {
        Operators {
            gradient: Vec::new(),
            laplacian: Vec::new(),
            hessian: Vec::new(),
            degenerate: Vec::new(),
            weight: Weight::default(),
        }
    }
}

/// The index of the monomial x_a x_b (a <= b) in P_2 of D dimensions: after the D linear ones,
/// the pairs in lexicographic order.
const fn quadratic_index(d: usize, a: usize, b: usize) -> usize {
    d + a * d - a * a.saturating_sub(1) / 2 + (b - a)
}

/// P_2 of the scaled bond s in D dimensions (M = D + D (D + 1) / 2 entries).
fn monomials<const D: usize, const M: usize>(s: &VecN<D>) -> SVector<f64, M> {
    let mut p = SVector::<f64, M>::zeros();
    for a in 0..D {
        p[a] = s[a];
        for b in a..D {
            p[quadratic_index(D, a, b)] = s[a] * s[b];
        }
    }
    p
}

/// The moment matrices of one family, from its scaled bonds s and their w V_j: A_1 = sum w V s
/// s^T and, when `second`, A_2 = sum w V P_2 P_2^T (zero otherwise).
trait MomentSums<const D: usize, const M: usize> {
    fn sums(bonds: &[(VecN<D>, f64)], second: bool) -> (SMatrix<f64, D, D>, SMatrix<f64, M, M>);
}

/// The monomial bases of the dimensions the operators are built in ([`Dimension`]).
pub struct Basis;

impl MomentSums<2, 5> for Basis {
    /// The distinct moments sum w V s1^a s2^b, each summed once (A_2 repeats them).
    fn sums(bonds: &[(VecN<2>, f64)], second: bool) -> (SMatrix<f64, 2, 2>, SMatrix<f64, 5, 5>) {
        // m20 m11 m02 | m30 m21 m12 m03 | m40 m31 m22 m13 m04
        let mut m = [0.0f64; 12];
        for &(s, wv) in bonds {
            let (x, y) = (s.x, s.y);
            let (wxx, wxy, wyy) = (wv * x * x, wv * x * y, wv * y * y);
            m[0] += wxx;
            m[1] += wxy;
            m[2] += wyy;
            if second {
                m[3] += wxx * x;
                m[4] += wxx * y;
                m[5] += wyy * x;
                m[6] += wyy * y;
                m[7] += wxx * x * x;
                m[8] += wxx * x * y;
                m[9] += wxx * y * y;
                m[10] += wxy * y * y;
                m[11] += wyy * y * y;
            }
        }
        #[rustfmt::skip]
        let a5 = SMatrix::<f64, 5, 5>::new(
            m[0], m[1], m[3], m[4], m[5],
            m[1], m[2], m[4], m[5], m[6],
            m[3], m[4], m[7], m[8], m[9],
            m[4], m[5], m[8], m[9], m[10],
            m[5], m[6], m[9], m[10], m[11],
        );
        (SMatrix::<f64, 2, 2>::new(m[0], m[1], m[1], m[2]), a5)
    }
}

impl MomentSums<3, 9> for Basis {
    /// A_2 by symmetric rank-one updates of its lower triangle; A_1 is its leading 3x3 block.
    fn sums(bonds: &[(VecN<3>, f64)], second: bool) -> (SMatrix<f64, 3, 3>, SMatrix<f64, 9, 9>) {
        let mut a1 = SMatrix::<f64, 3, 3>::zeros();
        let mut a2 = SMatrix::<f64, 9, 9>::zeros();
        for (s, wv) in bonds {
            if second {
                let p = monomials::<3, 9>(s);
                a2.syger(*wv, &p, &p, 1.0);
            } else {
                a1.syger(*wv, s, s, 1.0);
            }
        }
        if second {
            a2.fill_upper_triangle_with_lower_triangle();
            a1 = a2.fixed_view::<3, 3>(0, 0).into_owned();
        } else {
            a1.fill_upper_triangle_with_lower_triangle();
        }
        (a1, a2)
    }
}

/// Inverse of the first-order moment matrix: in 2D, [[a, b], [b, c]] in closed form when it is
/// positive definite (a > 0, ac - b^2 > 0: exactly when Cholesky succeeds) and its reciprocal
/// 1-norm condition number is at least `MIN_RCOND`; otherwise (and in 3D) the general path of
/// [`invert`].
fn invert_first<const D: usize>(m: &SMatrix<f64, D, D>) -> (SMatrix<f64, D, D>, bool)
where
    Const<D>: DimMin<Const<D>, Output = Const<D>>,
{
    if D != 2 {
        return invert(m);
    }
    let (a, b, c) = (m[(0, 0)], m[(0, 1)], m[(1, 1)]);
    let det = a * c - b * b;
    if a > 0.0 && det > 0.0 && det.is_finite() {
        let adjugate = [[c, -b], [-b, a]];
        let inv = SMatrix::<f64, D, D>::from_fn(|r, k| adjugate[r][k] / det);
        // symmetric: the 1-norm is the largest row sum of |entries|
        let norm = (a.abs() + b.abs()).max(b.abs() + c.abs());
        let inv_norm = (c.abs() + b.abs()).max(b.abs() + a.abs()) / det;
        if 1.0 / (norm * inv_norm) >= MIN_RCOND {
            return (inv, false);
        }
    }
    invert(m)
}

/// Inverse of a symmetric positive definite moment matrix, or its SVD pseudo-inverse when
/// Cholesky fails or the matrix is badly conditioned, zero if it is not finite (second value
/// `true` in both fallbacks).
fn invert<const D: usize>(a: &SMatrix<f64, D, D>) -> (SMatrix<f64, D, D>, bool)
where
    Const<D>: DimMin<Const<D>, Output = Const<D>>,
{
    if !a.iter().all(|v| v.is_finite()) {
        return (SMatrix::<f64, D, D>::zeros(), true);
    }
    if let Some(chol) = a.cholesky() {
        let inv = spd_inverse(&chol.unpack());
        let norm1 = |m: &SMatrix<f64, D, D>| m.abs().row_sum().max();
        let rcond = 1.0 / (norm1(a) * norm1(&inv));
        if rcond >= MIN_RCOND {
            return (inv, false);
        }
    }
    // Rare path: the dynamic SVD avoids the static-dimension trait bounds.
    let svd = DMatrix::from_column_slice(D, D, a.as_slice()).svd(true, true);
    let eps = MIN_RCOND * svd.singular_values.max();
    let pinv = svd
        .pseudo_inverse(eps.max(0.0))
        .expect("singular vectors were computed");
    (SMatrix::from_column_slice(pinv.as_slice()), true)
}

/// A^{-1} = L^{-T} L^{-1} from the Cholesky factor L (A = L L^T), by forward substitution;
/// unrolled for the small fixed sizes, much faster than solving against the identity.
fn spd_inverse<const D: usize>(l: &SMatrix<f64, D, D>) -> SMatrix<f64, D, D> {
    let mut li = SMatrix::<f64, D, D>::zeros();
    for c in 0..D {
        li[(c, c)] = 1.0 / l[(c, c)];
        for r in c + 1..D {
            let sum: f64 = (c..r).map(|k| l[(r, k)] * li[(k, c)]).sum();
            li[(r, c)] = -sum / l[(r, r)];
        }
    }
    li.tr_mul(&li)
}

/// What one row has to compute.
struct RowJob<'a, const D: usize> {
    positions: &'a [VecN<D>],
    periodicity: Periodicity<D>,
    volumes: &'a [f64],
    inv_delta: f64,
    weight: Weight,
    /// The D x D system gives the gradient.
    first: bool,
    /// The second-order system is needed, and whether it also gives the gradient.
    second: bool,
    second_gradient: bool,
}

impl<const D: usize> RowJob<'_, D>
where
    Const<D>: DimMin<Const<D>, Output = Const<D>>,
{
    /// Fills the per-bond values of point i; returns whether a fallback was needed. `bonds` is
    /// scratch storage for the scaled bonds xi / delta and their w V_j.
    fn run<const M: usize>(
        &self,
        i: usize,
        family: &[u32],
        bonds: &mut Vec<(VecN<D>, f64)>,
        gradient: &mut [VecN<D>],
        laplacian: &mut [f64],
        hessian: &mut [SMatrix<f64, D, D>],
    ) -> bool
    where
        Basis: MomentSums<D, M>,
        Const<M>: DimMin<Const<M>, Output = Const<M>>,
    {
        let xi = self.positions[i];
        // Three passes, so that no sum is live across the calls of exp: the scaled bonds and
        // |s|^2, the weights w V_j, the moments.
        bonds.clear();
        bonds.extend(family.iter().map(|&j| {
            let s = self.periodicity.bond(xi, self.positions[j as usize]) * self.inv_delta;
            (s, s.norm_squared())
        }));
        for (b, &j) in bonds.iter_mut().zip(family) {
            b.1 = self.weight.at(b.1) * self.volumes[j as usize];
        }
        let (a1, a2) = Basis::sums(bonds, self.second);
        let mut degenerate = false;
        let inv2 = if self.second {
            let (inv, bad) = invert(&a2);
            degenerate |= bad;
            inv
        } else {
            SMatrix::zeros()
        };
        let inv1 = if self.first {
            let (inv, bad) = invert_first(&a1);
            degenerate |= bad;
            inv
        } else {
            SMatrix::zeros()
        };

        let d1 = self.inv_delta;
        let d2 = d1 * d1;
        // Only the rows of A^-1 b that an output needs: the Laplacian is one dot product per bond.
        let row = |r: usize| inv2.row(r).transpose();
        let squares = (1..D).fold(row(quadratic_index(D, 0, 0)), |sum, a| {
            sum + row(quadratic_index(D, a, a))
        });
        let lap_row = squares * (2.0 * d2);
        for (k, &(s, wv)) in bonds.iter().enumerate() {
            if self.second {
                let p = monomials::<D, M>(&s);
                if self.second_gradient {
                    gradient[k] = VecN::<D>::from_fn(|a, _| row(a).dot(&p)) * (wv * d1);
                }
                if !laplacian.is_empty() {
                    laplacian[k] = lap_row.dot(&p) * wv;
                }
                if !hessian.is_empty() {
                    let c = inv2 * p * wv;
                    hessian[k] = SMatrix::<f64, D, D>::from_fn(|a, b| {
                        let (a, b) = (a.min(b), a.max(b));
                        let factor = if a == b { 2.0 } else { 1.0 };
                        factor * c[quadratic_index(D, a, b)] * d2
                    });
                }
            }
            if self.first {
                gradient[k] = inv1 * s * (wv * d1);
            }
        }
        degenerate
    }
}

/// The part of a per-bond output for the given bonds; an output not built stays empty.
fn bond_rows<'a, T>(out: &'a mut [T], bonds: &Range<usize>) -> &'a mut [T] {
    if out.is_empty() {
        out
    } else {
        &mut out[bonds.clone()]
    }
}

/// A dimension the operators are built in: 2 (5 monomials in P_2) or 3 (9).
pub trait Dimension<const D: usize> {
    /// Builds `request` on `geometry` into `operators`.
    fn build(operators: &mut Operators<D>, geometry: &BuildGeometry<D>, request: &OperatorRequest);
}

impl Dimension<2> for Basis {
    fn build(operators: &mut Operators<2>, geometry: &BuildGeometry<2>, request: &OperatorRequest) {
        operators.build::<5>(geometry, request);
    }
}

impl Dimension<3> for Basis {
    fn build(operators: &mut Operators<3>, geometry: &BuildGeometry<3>, request: &OperatorRequest) {
        operators.build::<9>(geometry, request);
    }
}

impl<const D: usize> Operators<D>
where
    Basis: Dimension<D>,
{
    /// Rebuilds the requested operators for all rows of `neighbours`; row r is point
    /// `first_query + r`, `volumes[j]` is V_j and `horizon` is delta; bonds are the minimum
    /// images of `periodicity`. Reuses the allocations.
    #[expect(
        clippy::too_many_arguments,
        reason = "the geometry, the rows and the request of one build; callers name them all"
    )]
    pub fn rebuild(
        &mut self,
        positions: &[VecN<D>],
        volumes: &[f64],
        neighbours: &NeighbourList,
        first_query: usize,
        horizon: f64,
        request: &OperatorRequest,
        periodicity: Periodicity<D>,
    ) {
        let geometry = BuildGeometry {
            positions,
            volumes,
            neighbours,
            first_query,
            horizon,
            periodicity,
        };
        Basis::build(self, &geometry, request);
    }
}

/// The points, families and horizon of one build.
pub struct BuildGeometry<'a, const D: usize> {
    positions: &'a [VecN<D>],
    volumes: &'a [f64],
    neighbours: &'a NeighbourList,
    first_query: usize,
    horizon: f64,
    periodicity: Periodicity<D>,
}

impl<const D: usize> Operators<D>
where
    Const<D>: DimMin<Const<D>, Output = Const<D>>,
{
    /// The build of `rebuild` with the M monomials of P_2 in D dimensions.
    fn build<const M: usize>(&mut self, geometry: &BuildGeometry<D>, request: &OperatorRequest)
    where
        Basis: MomentSums<D, M>,
        Const<M>: DimMin<Const<M>, Output = Const<M>>,
    {
        let (positions, volumes, neighbours) = (geometry.positions, geometry.volumes, geometry.neighbours);
        let (first_query, horizon, periodicity) =
            (geometry.first_query, geometry.horizon, geometry.periodicity);
        assert_eq!(positions.len(), volumes.len(), "one volume per point");
        assert!(first_query + neighbours.rows() <= positions.len());
        assert!(horizon > 0.0 && horizon.is_finite(), "horizon must be positive");
        let bonds = neighbours.bonds();
        // every bond of a requested output is written below: no clearing
        let resize = |on: bool| if on { bonds } else { 0 };
        self.gradient
            .resize(resize(request.gradient.is_some()), VecN::zeros());
        self.laplacian.resize(resize(request.laplacian), 0.0);
        self.hessian.resize(resize(request.hessian), SMatrix::zeros());

        self.weight = request.weight;
        let second_gradient = request.gradient == Some(GradientOrder::Second);
        let job = RowJob {
            positions,
            periodicity,
            volumes,
            inv_delta: 1.0 / horizon,
            weight: request.weight,
            first: request.gradient == Some(GradientOrder::First),
            second: second_gradient || request.laplacian || request.hessian,
            second_gradient,
        };
        let offsets = neighbours.offsets();
        let data = (
            &mut self.gradient[..],
            &mut self.laplacian[..],
            &mut self.hessian[..],
        );
        self.degenerate = for_each_row_block(offsets, data, &|rows, (g, l, h)| {
            let base = offsets[rows.start];
            let mut degenerate = Vec::new();
            let mut scratch = Vec::new();
            for r in rows {
                let bonds = offsets[r] - base..offsets[r + 1] - base;
                let bad = job.run::<M>(
                    first_query + r,
                    neighbours.of(r),
                    &mut scratch,
                    bond_rows(g, &bonds),
                    bond_rows(l, &bonds),
                    bond_rows(h, &bonds),
                );
                if bad {
                    degenerate.push(r as u32);
                }
            }
            degenerate
        });
    }
}

impl<const D: usize> Operators<D> {
    /// Gradient at query row `row`: sum_j (f_j - f_i) g_1(xi_ij) V_j.
    pub fn gradient_at(
        &self,
        neighbours: &NeighbourList,
        first_query: usize,
        f: &[f64],
        row: usize,
    ) -> VecN<D> {
        assert_eq!(self.gradient.len(), neighbours.bonds(), "gradient not built");
        let fi = f[first_query + row];
        neighbours
            .range(row)
            .map(|k| self.gradient[k] * (f[neighbours.indices()[k] as usize] - fi))
            .sum()
    }

    /// Laplacian at query row `row`: sum_j (f_j - f_i) (g_2^20 + g_2^02)(xi_ij) V_j.
    pub fn laplacian_at(&self, neighbours: &NeighbourList, first_query: usize, f: &[f64], row: usize) -> f64 {
        assert_eq!(self.laplacian.len(), neighbours.bonds(), "laplacian not built");
        let fi = f[first_query + row];
        neighbours
            .range(row)
            .map(|k| self.laplacian[k] * (f[neighbours.indices()[k] as usize] - fi))
            .sum()
    }

    /// Hessian at query row `row`: the symmetric matrix of d2 f / dx_a dx_b.
    pub fn hessian_at(
        &self,
        neighbours: &NeighbourList,
        first_query: usize,
        f: &[f64],
        row: usize,
    ) -> SMatrix<f64, D, D> {
        assert_eq!(self.hessian.len(), neighbours.bonds(), "hessian not built");
        let fi = f[first_query + row];
        neighbours.range(row).fold(SMatrix::zeros(), |acc, k| {
            acc + self.hessian[k] * (f[neighbours.indices()[k] as usize] - fi)
        })
    }
}
