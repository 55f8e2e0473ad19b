//! Fixed-radius neighbour search (families) with cell lists.
//!
//! The family of point i is H_i = { j != i : |x_j - x_i| <= radius } (spec §1 and §2.1,
//! "family"; the horizon is delta = 3 dx with the inclusive tolerance delta (1 + 1e-9), §5.14).
//! It is found with a uniform grid of square (cubic) cells of side h >= radius (cell lists, e.g.
//! Allen & Tildesley, "Computer Simulation of Liquids", §5.3), in D = 2 or 3 dimensions: points
//! are binned by a counting sort, and the candidates of a query point are the points of the
//! (2 k + 1)^D cells around its own, k = ceil(radius / h) (k = 1 for h = radius).
//!
//! Membership is decided by one rounding-free test, `d_1 * d_1 + ... + d_D * d_D <= radius^2`
//! with d = x_j - x_i evaluated in the same order everywhere, so that the cell list and
//! the O(N^2) oracle [`naive_search`] return exactly the same families. In periodic directions
//! the bond is the minimum image ([`Periodicity::bond`]) and the cells wrap around the period.
//!
//! The result is a compressed-row [`NeighbourList`] built in parallel (rayon) by a count pass,
//! a prefix sum and a fill pass, without per-point allocations. Moving points reuse candidate
//! families found with a skin (`verlet.rs`) and only filter them at each step.

use crate::kernels::periodic::Periodicity;
use crate::VecN;
use rayon::prelude::*;
use std::ops::Range;

/// Query rows per sequential task in the parallel passes.
const ROWS_PER_TASK: usize = 1024;

/// Relative enlargement of the cells, so that a cell size equal to the radius keeps the
/// candidate stencil at 3 x 3 cells despite rounding of the cell coordinates.
const CELL_GUARD: f64 = 1e-9;

/// Compressed rows: the neighbours of query row r are `indices[offsets[r]..offsets[r+1]]`,
/// sorted ascending.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct NeighbourList {
    offsets: Vec<usize>,
    indices: Vec<u32>,
}

impl NeighbourList {
    /// Number of query points (rows).
    pub fn rows(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// Total number of entries (bonds) over all rows.
    pub fn bonds(&self) -> usize {
        self.indices.len()
    }

    /// The neighbours of one row, sorted ascending.
    pub fn of(&self, row: usize) -> &[u32] {
        &self.indices[self.range(row)]
    }

    /// The bond indices of one row (positions in [`Self::indices`]).
    pub fn range(&self, row: usize) -> Range<usize> {
        self.offsets[row]..self.offsets[row + 1]
    }

    /// Row offsets, `rows() + 1` entries starting with 0 (empty for the default value).
    pub fn offsets(&self) -> &[usize] {
        &self.offsets
    }

    /// Neighbour indices of all rows, concatenated.
    pub fn indices(&self) -> &[u32] {
        &self.indices
    }
}

/// Uniform grid of cells with the points binned in cell order (row-major cells, x fastest).
/// Cells are square (cubic) except along a periodic direction, where the period is split into a
/// whole number of cells.
#[derive(Debug, Clone)]
pub struct CellList<const D: usize = 2> {
    origin: VecN<D>,
    /// Cell side along each axis.
    cell: [f64; D],
    /// Number of cells along each axis.
    counts: [usize; D],
    /// Rounding bound of a computed cell coordinate, in cell units, along each axis.
    slack: [f64; D],
    periodicity: Periodicity<D>,
    /// `cell_start[c]..cell_start[c + 1]` are the entries of cell c in `order` / `sorted`.
    cell_start: Vec<usize>,
    order: Vec<u32>,
    sorted: Vec<VecN<D>>,
}

/// The membership test shared by every search: |bond(x_i, x_j)|^2 <= radius^2. `PERIODIC =
/// false` skips the minimum image, which is the identity without periodic directions (a faster
/// path for the same bits).
#[inline(always)]
fn within<const PERIODIC: bool, const D: usize>(
    periodicity: &Periodicity<D>,
    xi: &VecN<D>,
    xj: &VecN<D>,
    radius2: f64,
) -> bool {
    let d = if PERIODIC {
        periodicity.bond(*xi, *xj)
    } else {
        xj - xi
    };
    let mut length2 = d[0] * d[0];
    for a in 1..D {
        length2 += d[a] * d[a];
    }
    length2 <= radius2
}

/// The D-th root of `x` (the square root exactly in 2D).
fn root<const D: usize>(x: f64) -> f64 {
    if D == 2 {
        x.sqrt()
    } else {
        x.powf(1.0 / D as f64)
    }
}

/// Calls `visit(base)` for every cell row of the stencil `around` (the cells along axes 1..D),
/// `base` the index of the row's first cell; axis 0 (x) is left to the caller. The rows come in
/// the order of their axes, the last outermost.
#[inline(always)]
fn for_each_row<const D: usize>(
    around: &[[Range<usize>; 2]; D],
    stride: &[usize; D],
    axis: usize,
    base: usize,
    visit: &mut impl FnMut(usize),
) {
    if axis == 0 {
        visit(base);
        return;
    }
    for c in around[axis].iter().cloned().flatten() {
        for_each_row(around, stride, axis - 1, base + c * stride[axis], visit);
    }
}

/// The cells within `reach` of cell `c` on an axis of `n` cells: one range, or two across a
/// periodic seam. When the stencil 2 reach + 1 covers a periodic axis, every cell once.
fn around(c: usize, reach: usize, n: usize, periodic: bool) -> [Range<usize>; 2] {
    if !periodic {
        [c.saturating_sub(reach)..(c + reach).min(n - 1) + 1, 0..0]
    } else if 2 * reach + 1 >= n {
        [0..n, 0..0]
    } else if c < reach {
        [0..c + reach + 1, n + c - reach..n]
    } else if c + reach >= n {
        [c - reach..n, 0..c + reach + 1 - n]
    } else {
        [c - reach..c + reach + 1, 0..0]
    }
}

impl<const D: usize> CellList<D> {
    /// Bins `positions` (which must be finite) into cells of side at least `cell_size`.
    ///
    /// Along a non-periodic direction the grid covers the bounding box of the points. Along a
    /// periodic direction of period L it covers [0, L) with floor(L / cell_size) cells (at least
    /// one) and the points are binned by their wrapped positions; the search then wraps the
    /// candidate cells around, and when the stencil of a query spans the whole period (a period
    /// shorter than 2 k + 1 cells, e.g. 3 cells for k = 1) it visits every cell of that
    /// direction exactly once, so that no member is found twice and none is missed. Members are
    /// tested with the minimum-image bond: a point is found once, by its nearest image, so the
    /// period should exceed twice the search radius (the scene validation guarantees it).
    ///
    /// The cell count is capped at about 4 N + 64, the cell size growing as needed, so that
    /// outliers cannot blow up the memory.
    pub fn build(positions: &[VecN<D>], cell_size: f64, periodicity: Periodicity<D>) -> CellList<D> {
        assert!(
            cell_size.is_finite() && cell_size > 0.0,
            "cell size must be positive and finite, got {cell_size}"
        );
        assert!(
            periodicity
                .period
                .iter()
                .flatten()
                .all(|l| l.is_finite() && *l > 0.0),
            "periods must be positive and finite, got {:?}",
            periodicity.period
        );
        assert!(
            u32::try_from(positions.len()).is_ok(),
            "at most u32::MAX points are supported"
        );
        let (lo, hi) = positions.iter().fold(
            (
                VecN::<D>::repeat(f64::INFINITY),
                VecN::<D>::repeat(f64::NEG_INFINITY),
            ),
            |(lo, hi), p| (lo.inf(p), hi.sup(p)),
        );
        if positions.is_empty() {
            return CellList {
                origin: VecN::zeros(),
                cell: [cell_size; D],
                counts: [1; D],
                slack: [0.0; D],
                periodicity,
                cell_start: vec![0, 0],
                order: Vec::new(),
                sorted: Vec::new(),
            };
        }
        let extent = hi - lo;
        assert!(extent.iter().all(|e| e.is_finite()), "positions must be finite");
        let period = periodicity.period;
        let cap = (4 * positions.len() + 64) as f64;
        let mut cell = cell_size * (1.0 + CELL_GUARD);
        let count = |cell: f64, a: usize| match period[a] {
            Some(l) => (l / cell).floor().max(1.0),
            None => (extent[a] / cell).floor() + 1.0,
        };
        let product = |f: &[f64; D]| f.iter().skip(1).fold(f[0], |p, n| p * n);
        let mut f: [f64; D] = std::array::from_fn(|a| count(cell, a));
        while product(&f) > cap {
            cell *= root::<D>(product(&f) / cap).max(1.0 + 1e-6);
            f = std::array::from_fn(|a| count(cell, a));
        }
        let counts = f.map(|n| n as usize);
        let side: [f64; D] = std::array::from_fn(|a| period[a].map_or(cell, |l| l / counts[a] as f64));
        let origin = VecN::from_fn(|a, _| if period[a].is_some() { 0.0 } else { lo[a] });
        let magnitude = period
            .iter()
            .flatten()
            .fold(lo.abs().max().max(hi.abs().max()), |m, l| m.max(*l));
        let slack = side.map(|h| 8.0 * f64::EPSILON * (2.0 * magnitude / h + 1.0));
        let mut grid = CellList {
            origin,
            cell: side,
            counts,
            slack,
            periodicity,
            cell_start: Vec::new(),
            order: Vec::new(),
            sorted: Vec::new(),
        };
        grid.bin(positions);
        grid
    }

    /// Counting sort of the points by cell (stable: ascending index within a cell).
    fn bin(&mut self, positions: &[VecN<D>]) {
        let stride = self.strides();
        let cells = stride[D - 1] * self.counts[D - 1];
        let ids: Vec<u32> = positions
            .par_iter()
            .map(|p| {
                let c = self.cell_of::<true>(p);
                (0..D).map(|a| c[a] * stride[a]).sum::<usize>() as u32
            })
            .collect();
        let mut start = vec![0usize; cells + 1];
        for &c in &ids {
            start[c as usize + 1] += 1;
        }
        for c in 0..cells {
            start[c + 1] += start[c];
        }
        let mut next = start.clone();
        let mut order = vec![0u32; positions.len()];
        let mut sorted = vec![VecN::zeros(); positions.len()];
        for (i, &c) in ids.iter().enumerate() {
            let slot = &mut next[c as usize];
            order[*slot] = i as u32;
            sorted[*slot] = positions[i];
            *slot += 1;
        }
        self.cell_start = start;
        self.order = order;
        self.sorted = sorted;
    }

    /// The index step of one cell along each axis (x fastest).
    fn strides(&self) -> [usize; D] {
        let mut stride = [1; D];
        for a in 1..D {
            stride[a] = stride[a - 1] * self.counts[a - 1];
        }
        stride
    }

    /// Cell coordinates of a point (wrapped in periodic directions if `PERIODIC`), clamped to
    /// the grid.
    #[inline]
    fn cell_of<const PERIODIC: bool>(&self, p: &VecN<D>) -> [usize; D] {
        let p = if PERIODIC { self.periodicity.wrap(*p) } else { *p };
        let clamp = |u: f64, n: usize| (u.max(0.0) as usize).min(n - 1);
        std::array::from_fn(|a| clamp((p[a] - self.origin[a]) / self.cell[a], self.counts[a]))
    }

    /// Stencil half-width (in cells) along axis `a` that contains every point within `radius`.
    fn reach(&self, radius: f64, a: usize) -> usize {
        let k = (radius / self.cell[a] * (1.0 + 4.0 * f64::EPSILON) + 2.0 * self.slack[a]).ceil();
        (k as usize).min(self.counts.iter().copied().max().unwrap_or(1))
    }

    /// Calls `visit(j)` for every member j of the family of point i, in cell order. `PERIODIC`
    /// must be true if the list has a periodic direction.
    #[inline]
    fn family<const PERIODIC: bool>(
        &self,
        positions: &[VecN<D>],
        i: usize,
        radius2: f64,
        reach: [usize; D],
        accept: &(impl Fn(usize) -> bool + Sync),
        mut visit: impl FnMut(u32),
    ) {
        let xi = &positions[i];
        let c = self.cell_of::<PERIODIC>(xi);
        let stencil: [[Range<usize>; 2]; D] = std::array::from_fn(|a| {
            around(
                c[a],
                reach[a],
                self.counts[a],
                self.periodicity.period[a].is_some(),
            )
        });
        let mut row = |base: usize| {
            for x in &stencil[0] {
                let span = self.cell_start[base + x.start]..self.cell_start[base + x.end];
                for (xj, &j) in self.sorted[span.clone()].iter().zip(&self.order[span]) {
                    if within::<PERIODIC, D>(&self.periodicity, xi, xj, radius2)
                        && j as usize != i
                        && accept(j as usize)
                    {
                        visit(j);
                    }
                }
            }
        };
        for_each_row(&stencil, &self.strides(), D - 1, 0, &mut row);
    }

    /// For each query point i in `queries` (row i - queries.start): every j != i with
    /// |x_j - x_i| <= radius and accept(j). `positions` must be those the list was built from;
    /// `accept` must be deterministic (it is evaluated in a count and in a fill pass).
    pub fn search(
        &self,
        positions: &[VecN<D>],
        queries: Range<usize>,
        radius: f64,
        accept: impl Fn(usize) -> bool + Sync,
    ) -> NeighbourList {
        let mut out = NeighbourList::default();
        self.search_into(positions, queries, radius, accept, &mut out);
        out
    }

    /// Same as [`Self::search`], but reuses the allocations of `out`.
    pub fn search_into(
        &self,
        positions: &[VecN<D>],
        queries: Range<usize>,
        radius: f64,
        accept: impl Fn(usize) -> bool + Sync,
        out: &mut NeighbourList,
    ) {
        assert_eq!(
            positions.len(),
            self.order.len(),
            "positions differ from those the cell list was built from"
        );
        assert!(queries.start <= queries.end && queries.end <= positions.len());
        let radius2 = radius * radius;
        let reach: [usize; D] = std::array::from_fn(|a| self.reach(radius, a));
        let periodic = self.periodicity != Periodicity::NONE;
        let first = queries.start;
        let rows = queries.len();

        out.offsets.clear();
        out.offsets.resize(rows + 1, 0);
        out.offsets[1..]
            .par_chunks_mut(ROWS_PER_TASK)
            .enumerate()
            .for_each(|(chunk, counts)| {
                for (k, count) in counts.iter_mut().enumerate() {
                    let i = first + chunk * ROWS_PER_TASK + k;
                    let visit = |_| *count += 1;
                    if periodic {
                        self.family::<true>(positions, i, radius2, reach, &accept, visit);
                    } else {
                        self.family::<false>(positions, i, radius2, reach, &accept, visit);
                    }
                }
            });
        for r in 0..rows {
            out.offsets[r + 1] += out.offsets[r];
        }

        out.indices.clear();
        out.indices.resize(out.offsets[rows], 0);
        for_each_row_block(&out.offsets, &mut out.indices[..], &|rows, block: &mut [u32]| {
            let base = out.offsets[rows.start];
            for r in rows {
                let slot = &mut block[out.offsets[r] - base..out.offsets[r + 1] - base];
                let mut n = 0;
                let visit = |j| {
                    slot[n] = j;
                    n += 1;
                };
                if periodic {
                    self.family::<true>(positions, first + r, radius2, reach, &accept, visit);
                } else {
                    self.family::<false>(positions, first + r, radius2, reach, &accept, visit);
                }
                debug_assert_eq!(n, slot.len(), "accept must be deterministic");
                slot.sort_unstable();
            }
            Vec::<()>::new()
        });
    }
}

/// Per-bond output storage that can be split at a bond index: a slice, or a tuple of slices.
/// An empty slice stands for an output that is not computed and splits into two empty ones.
pub(crate) trait BondSlices: Send + Sized {
    fn split_at_bond(self, at: usize) -> (Self, Self);
}

impl<T: Send> BondSlices for &mut [T] {
    fn split_at_bond(self, at: usize) -> (Self, Self) {
        if self.is_empty() {
            (self, &mut [])
        } else {
            self.split_at_mut(at)
        }
    }
}

impl<A: BondSlices, B: BondSlices, C: BondSlices> BondSlices for (A, B, C) {
    fn split_at_bond(self, at: usize) -> (Self, Self) {
        let (a0, a1) = self.0.split_at_bond(at);
        let (b0, b1) = self.1.split_at_bond(at);
        let (c0, c1) = self.2.split_at_bond(at);
        ((a0, b0, c0), (a1, b1, c1))
    }
}

/// Runs `work(rows, block)` in parallel over blocks of consecutive rows, where `block` is the
/// part of the per-bond storage `data` that belongs to `rows` (bond `offsets[rows.start]` first).
/// The results of the blocks are concatenated in row order.
pub(crate) fn for_each_row_block<D: BondSlices, R: Send>(
    offsets: &[usize],
    data: D,
    work: &(impl Fn(Range<usize>, D) -> Vec<R> + Sync),
) -> Vec<R> {
    fn split<D: BondSlices, R: Send>(
        offsets: &[usize],
        rows: Range<usize>,
        data: D,
        work: &(impl Fn(Range<usize>, D) -> Vec<R> + Sync),
    ) -> Vec<R> {
        if rows.len() <= ROWS_PER_TASK {
            return work(rows, data);
        }
        let mid = rows.start + rows.len() / 2;
        let (left, right) = data.split_at_bond(offsets[mid] - offsets[rows.start]);
        let (mut a, mut b) = rayon::join(
            || split(offsets, rows.start..mid, left, work),
            || split(offsets, mid..rows.end, right, work),
        );
        a.append(&mut b);
        a
    }
    let rows = offsets.len().saturating_sub(1);
    if rows == 0 {
        return Vec::new();
    }
    split(offsets, 0..rows, data, work)
}

/// O(N^2) oracle with the same semantics as [`CellList::search`] on a list built with
/// `periodicity`, for tests and tiny problems.
pub fn naive_search<const D: usize>(
    positions: &[VecN<D>],
    queries: Range<usize>,
    radius: f64,
    periodicity: Periodicity<D>,
    accept: impl Fn(usize) -> bool + Sync,
) -> NeighbourList {
    assert!(queries.start <= queries.end && queries.end <= positions.len());
    let radius2 = radius * radius;
    let families: Vec<Vec<u32>> = queries
        .into_par_iter()
        .map(|i| {
            (0..positions.len())
                .filter(|&j| {
                    within::<true, D>(&periodicity, &positions[i], &positions[j], radius2)
                        && j != i
                        && accept(j)
                })
                .map(|j| j as u32)
                .collect()
        })
        .collect();
    let mut offsets = Vec::with_capacity(families.len() + 1);
    offsets.push(0);
    for family in &families {
        offsets.push(offsets.last().copied().unwrap_or(0) + family.len());
    }
    NeighbourList {
        offsets,
        indices: families.concat(),
    }
}

impl NeighbourList {
    /// The sub-list of the members within `radius` of their query point, in the same order: row
    /// r is point `first_query + r` and keeps its members j with |bond(x_i, x_j)|^2 <= radius^2,
    /// the test of [`CellList::search`]. Filtering candidates found with a larger radius thus
    /// gives exactly the list a search with `radius` would give, as long as the candidates
    /// contain every member (see [`crate::kernels::verlet::VerletLists`]). `flags` is scratch storage.
    pub fn filter_into<const D: usize>(
        &self,
        positions: &[VecN<D>],
        first_query: usize,
        radius: f64,
        periodicity: Periodicity<D>,
        flags: &mut Vec<bool>,
        out: &mut NeighbourList,
    ) {
        assert!(first_query + self.rows() <= positions.len());
        if periodicity == Periodicity::NONE {
            self.filter_pass::<false, D>(positions, first_query, radius * radius, periodicity, flags, out);
        } else {
            self.filter_pass::<true, D>(positions, first_query, radius * radius, periodicity, flags, out);
        }
    }

    fn filter_pass<const PERIODIC: bool, const D: usize>(
        &self,
        positions: &[VecN<D>],
        first_query: usize,
        radius2: f64,
        periodicity: Periodicity<D>,
        flags: &mut Vec<bool>,
        out: &mut NeighbourList,
    ) {
        flags.clear();
        flags.resize(self.bonds(), false);
        let offsets = &self.offsets;
        let counts = for_each_row_block(offsets, &mut flags[..], &|rows, block: &mut [bool]| {
            let base = offsets[rows.start];
            rows.map(|r| {
                let xi = &positions[first_query + r];
                let row = &mut block[offsets[r] - base..offsets[r + 1] - base];
                let mut n = 0;
                for (flag, &j) in row.iter_mut().zip(self.of(r)) {
                    *flag = within::<PERIODIC, D>(&periodicity, xi, &positions[j as usize], radius2);
                    n += usize::from(*flag);
                }
                n
            })
            .collect()
        });
        out.offsets.clear();
        out.offsets.reserve(self.rows() + 1);
        out.offsets.push(0);
        let mut total = 0;
        for n in counts {
            total += n;
            out.offsets.push(total);
        }
        out.indices.clear();
        out.indices.resize(total, 0);
        let flags = &flags[..];
        for_each_row_block(&out.offsets, &mut out.indices[..], &|rows, block: &mut [u32]| {
            let mut slots = block.iter_mut();
            for r in rows {
                for (&flag, &j) in flags[self.range(r)].iter().zip(self.of(r)) {
                    if flag {
                        *slots.next().expect("one slot per kept member") = j;
                    }
                }
            }
            Vec::<()>::new()
        });
    }
}
