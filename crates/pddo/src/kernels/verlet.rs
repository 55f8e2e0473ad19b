//! Families of moving points by Verlet lists (Verlet 1967; Allen & Tildesley, "Computer
//! Simulation of Liquids", §5.2): candidate families found by a cell-list search with the radius
//! enlarged by a skin, filtered by the exact membership test at each step, in D = 2 or 3
//! dimensions; a new search only when the points have moved too far.

use crate::kernels::neighbours::{CellList, NeighbourList};
use crate::kernels::periodic::Periodicity;
use crate::VecN;
use rayon::prelude::*;
use std::ops::Range;

/// One family search of [`VerletLists::update`]: the rows `rows` (query points), their radius
/// and which members they accept (deterministic).
pub struct Query<'a> {
    pub rows: Range<usize>,
    pub radius: f64,
    pub accept: &'a (dyn Fn(usize) -> bool + Sync),
}

/// Families of moving points by Verlet lists (Verlet 1967; Allen & Tildesley, "Computer
/// Simulation of Liquids", §5.2): a cell-list search with the radius enlarged by a skin s gives
/// candidate families, and while every point has moved by at most d_max since that search with
/// 2 d_max <= s, every pair within the radius now was within radius + s then (triangle
/// inequality, also for minimum-image bonds), so the families are the candidates filtered by the
/// exact membership test ([`NeighbourList::filter_into`]): the same lists, bit for bit, as a
/// fresh search. The bound keeps a relative margin far above the rounding of the bonds; a
/// non-finite displacement forces a new search.
#[derive(Debug, Clone)]
pub struct VerletLists<const D: usize = 2> {
    /// Positions at the last candidate search (empty: none yet).
    reference: Vec<VecN<D>>,
    /// Skin, rows and radii of the candidates.
    skin: f64,
    queries: Vec<(Range<usize>, f64)>,
    candidates: Vec<NeighbourList>,
    flags: Vec<bool>,
    /// Cell-list searches done so far.
    pub searches: u64,
}

impl<const D: usize> Default for VerletLists<D> {
    fn default() -> Self {
        VerletLists {
            reference: Vec::new(),
            skin: 0.0,
            queries: Vec::new(),
            candidates: Vec::new(),
            flags: Vec::new(),
            searches: 0,
        }
    }
}

impl<const D: usize> VerletLists<D> {
    /// Fills `out[k]` with the families of `queries[k]` at `positions`, searching again only when
    /// the points moved too far since the last search. `skin` is an absolute length; 0 searches
    /// every time. The cells are sized for the radius of the first query.
    pub fn update(
        &mut self,
        positions: &[VecN<D>],
        periodicity: Periodicity<D>,
        skin: f64,
        queries: &[Query<'_>],
        out: &mut [&mut NeighbourList],
    ) {
        assert_eq!(queries.len(), out.len(), "one output per query");
        assert!(
            skin >= 0.0 && skin.is_finite(),
            "skin must be finite and non-negative"
        );
        if queries.is_empty() {
            return;
        }
        if skin == 0.0 {
            let cells = CellList::build(positions, queries[0].radius, periodicity);
            for (q, o) in queries.iter().zip(out.iter_mut()) {
                cells.search_into(positions, q.rows.clone(), q.radius, q.accept, o);
            }
            self.reference.clear();
            self.searches += 1;
            return;
        }
        let same: Vec<(Range<usize>, f64)> = queries.iter().map(|q| (q.rows.clone(), q.radius)).collect();
        if self.skin != skin || self.queries != same || !self.within_skin(positions, periodicity) {
            let cells = CellList::build(positions, queries[0].radius + skin, periodicity);
            self.candidates.resize_with(queries.len(), NeighbourList::default);
            for (q, c) in queries.iter().zip(self.candidates.iter_mut()) {
                cells.search_into(positions, q.rows.clone(), q.radius + skin, q.accept, c);
            }
            self.reference.clear();
            self.reference.extend_from_slice(positions);
            self.skin = skin;
            self.queries = same;
            self.searches += 1;
        }
        for ((q, c), o) in queries.iter().zip(&self.candidates).zip(out.iter_mut()) {
            c.filter_into(positions, q.rows.start, q.radius, periodicity, &mut self.flags, o);
        }
    }

    /// Whether twice the largest displacement since the reference search, with a margin, is
    /// within the skin.
    fn within_skin(&self, positions: &[VecN<D>], periodicity: Periodicity<D>) -> bool {
        if self.reference.len() != positions.len() {
            return false;
        }
        let (moved2, magnitude) = positions
            .par_iter()
            .zip(&self.reference)
            .map(|(x, x0)| {
                let d2 = periodicity.bond(*x0, *x).norm_squared();
                let m = x.abs().max();
                if d2.is_finite() && m.is_finite() {
                    (d2, m)
                } else {
                    (f64::INFINITY, f64::INFINITY)
                }
            })
            .reduce(|| (0.0, 0.0), |a, b| (a.0.max(b.0), a.1.max(b.1)));
        let largest = self.queries.iter().fold(0.0f64, |m, q| m.max(q.1)) + self.skin;
        let margin = 1e-6 * self.skin + 64.0 * f64::EPSILON * (magnitude + largest);
        2.0 * moved2.sqrt() <= self.skin - margin
    }
}
