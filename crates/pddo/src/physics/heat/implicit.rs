//! Conduction on fixed points as one assembled operator: dT/dt = A T + b.
//!
//! Row i of A collects w_i k_ij L_ij (T_j - T_i), w_i = V_i / (m_i cp_i), over the fluid family
//! (Eqs. 111–112), with every fictitious T_j replaced by its affine wall rule
//! T_j = s_j sum_m a_jm T_m + c_j (`kernels::walls::TemperatureWalls`), whose constants go to b.
//! The heat the Dirichlet walls give, Q(T) = q . T + q0, is assembled the same way.
//!
//! Steps (Crank 1947; the startup of Rannacher 1984, as the FiPy and scikit-fem adapters):
//!
//!   (I - theta dt A) T^{n+1} = T^n + dt ((1 - theta) A T^n + b),
//!
//! theta = 1/2 (Crank–Nicolson), after a startup that damps the discontinuity of a step start
//! (Rannacher 1984): the first two steps of a run are each two backward-Euler half steps,
//! theta = 1 with dt/2, which solve with the same matrix I - dt/2 A. That matrix is factorised
//! once per dt and the factors are kept: by faer's sparse Cholesky of D - dt/2 K where the
//! conductance matrix K = D A (D = diag(m_i cp_i / V_i)) is symmetric, as on a lattice with
//! image walls, else by its sparse LU (partial pivoting). The explicit alternative, forward Euler
//! at 0.9 x 2 / rho(A) with the spectral radius rho(A) measured by power iteration
//! ([`ConductionOperator::spectral_radius`]), departs from Eq. 126, whose bound
//! 0.125 dx^2 / alpha is about 13 times smaller than the operator's own.

use super::HeatConduction;
use crate::kernels::neighbours::NeighbourList;
use crate::kernels::operators::Operators;
use crate::kernels::points::MaterialPoints;
use crate::kernels::walls::TemperatureWalls;
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, Lu};
use faer::sparse::{SparseColMat, Triplet};
use faer::Side;
use rayon::prelude::*;

/// Backward-Euler steps at the start of a run before Crank–Nicolson.
pub const STARTUP_STEPS: u64 = 2;

/// Power iterations of the spectral-radius estimate.
const POWER_ITERATIONS: usize = 300;

/// The Crank–Nicolson step when the scene fixes none: the output interval `interval` divided
/// into equal steps of at most 0.2 dx l / (pi alpha), l the longest box side. The step's
/// error on the slowest mode sin(pi x / l), (alpha k^2 dt)^2 / 12 per decay time, then stays
/// a few per cent of the PDDO Laplacian's own, O((k dx)^2), on it; both fall as dx^2.
pub fn accuracy_time_step(spacing: f64, size: [f64; 2], max_diffusivity: f64, interval: f64) -> f64 {
    let longest = size[0].max(size[1]);
    let limit = 0.2 * spacing * longest / (std::f64::consts::PI * max_diffusivity);
    interval / (interval / limit).ceil().max(1.0)
}

/// A, b and the wall-heat functional of conduction on fixed points.
#[derive(Debug, Clone)]
pub struct ConductionOperator {
    offsets: Vec<usize>,
    columns: Vec<usize>,
    values: Vec<f64>,
    source: Vec<f64>,
    wall_heat: Vec<f64>,
    wall_heat_constant: f64,
    /// 1 / w_i = m_i cp_i / V_i: D A is the conductance matrix K.
    capacity: Vec<f64>,
    /// Whether K is symmetric (to 1e-12 of its largest entry).
    symmetric: bool,
}

/// The factors of I - dt/2 A: Cholesky of D - dt/2 K where K is symmetric, else LU.
#[derive(Debug, Clone)]
enum Factors {
    Cholesky(Llt<usize, f64>),
    Lu(Box<Lu<usize, f64>>),
}

/// Adds `value` to column `col` of a row kept as (column, value) pairs.
fn add(row: &mut Vec<(usize, f64)>, col: usize, value: f64) {
    match row.iter_mut().find(|(c, _)| *c == col) {
        Some((_, v)) => *v += value,
        None => row.push((col, value)),
    }
}

impl ConductionOperator {
    /// Assemble for the current geometry; `temperature` gives the value of the fictitious points
    /// that no fluid member reaches (none in a fluid family on a lattice).
    pub fn assemble(
        model: &HeatConduction,
        points: &MaterialPoints,
        neighbours: &NeighbourList,
        operators: &Operators,
        walls: &TemperatureWalls,
        wall_neighbours: &NeighbourList,
        temperature: &[f64],
    ) -> ConductionOperator {
        let n = points.n_fluid;
        let lap = &operators.laplacian;
        type Row = (Vec<(usize, f64)>, f64, Vec<(usize, f64)>, f64);
        let rows: Vec<Row> = (0..n)
            .into_par_iter()
            .map(|i| {
                let w = model.inverse_capacity(points, i);
                let volume = points.volume[i];
                let (mut row, mut source) = (vec![(i, 0.0)], 0.0);
                let (mut heat, mut heat_constant) = (Vec::new(), 0.0);
                for (b, &j) in neighbours.range(i).zip(neighbours.of(i)) {
                    let j = j as usize;
                    let c = model.bond_conductivity(i, b, j) * lap[b];
                    add(&mut row, i, -w * c);
                    if j < n {
                        add(&mut row, j, w * c);
                        continue;
                    }
                    let r = j - n;
                    let dirichlet = walls.is_dirichlet(r);
                    if dirichlet {
                        add(&mut heat, i, -volume * c);
                    }
                    match walls.affine(wall_neighbours, r) {
                        Some((rule, stencil)) => {
                            for (&a, &m) in stencil.iter().zip(wall_neighbours.of(r)) {
                                if a == 0.0 {
                                    continue;
                                }
                                add(&mut row, m as usize, w * c * rule.sign * a);
                                if dirichlet {
                                    add(&mut heat, m as usize, volume * c * rule.sign * a);
                                }
                            }
                            source += w * c * rule.offset;
                            heat_constant += if dirichlet { volume * c * rule.offset } else { 0.0 };
                        }
                        None => {
                            source += w * c * temperature[j];
                            heat_constant += if dirichlet {
                                volume * c * temperature[j]
                            } else {
                                0.0
                            };
                        }
                    }
                }
                row.sort_unstable_by_key(|&(col, _)| col);
                (row, source, heat, heat_constant)
            })
            .collect();
        let mut offsets = Vec::with_capacity(n + 1);
        offsets.push(0);
        let (mut columns, mut values) = (Vec::new(), Vec::new());
        let mut wall_heat = vec![0.0; n];
        let mut wall_heat_constant = 0.0;
        let mut source = Vec::with_capacity(n);
        let capacity: Vec<f64> = (0..n).map(|i| 1.0 / model.inverse_capacity(points, i)).collect();
        for (row, b, heat, constant) in rows {
            for (col, value) in row {
                columns.push(col);
                values.push(value);
            }
            offsets.push(columns.len());
            source.push(b);
            for (col, value) in heat {
                wall_heat[col] += value;
            }
            wall_heat_constant += constant;
        }
        let symmetric = symmetric(&offsets, &columns, &values, &capacity);
        ConductionOperator {
            offsets,
            columns,
            values,
            source,
            wall_heat,
            wall_heat_constant,
            capacity,
            symmetric,
        }
    }

    /// Unknowns (fluid points).
    pub fn len(&self) -> usize {
        self.source.len()
    }

    /// Whether there are no unknowns.
    pub fn is_empty(&self) -> bool {
        self.source.is_empty()
    }

    /// A t (without b) into `out`.
    pub fn multiply(&self, t: &[f64], out: &mut [f64]) {
        out.par_iter_mut().enumerate().for_each(|(i, o)| {
            let range = self.offsets[i]..self.offsets[i + 1];
            *o = self.columns[range.clone()]
                .iter()
                .zip(&self.values[range])
                .map(|(&c, &v)| v * t[c])
                .sum();
        });
    }

    /// dT/dt = A t + b into `out`.
    pub fn rate(&self, t: &[f64], out: &mut [f64]) {
        self.multiply(t, out);
        out.par_iter_mut().zip(&self.source).for_each(|(o, b)| *o += b);
    }

    /// The heat rate Q (W per m of depth) that the Dirichlet walls give the fluid at `t`.
    pub fn wall_heat_rate(&self, t: &[f64]) -> f64 {
        self.wall_heat.par_iter().zip(t).map(|(q, t)| q * t).sum::<f64>() + self.wall_heat_constant
    }

    /// The spectral radius of A, by power iteration from a fixed start.
    pub fn spectral_radius(&self) -> f64 {
        let n = self.len();
        let mut x: Vec<f64> = (0..n)
            .map(|i| 1.0 + ((i.wrapping_mul(2654435761) % 1000) as f64) / 1000.0)
            .collect();
        let mut y = vec![0.0; n];
        let mut radius = 0.0;
        for _ in 0..POWER_ITERATIONS {
            let norm = x.par_iter().map(|v| v * v).sum::<f64>().sqrt();
            if norm == 0.0 || !norm.is_finite() {
                break;
            }
            x.par_iter_mut().for_each(|v| *v /= norm);
            self.multiply(&x, &mut y);
            radius = y.par_iter().map(|v| v * v).sum::<f64>().sqrt();
            std::mem::swap(&mut x, &mut y);
        }
        radius
    }

    /// The factors of I - dt/2 A.
    fn factorise(&self, dt: f64) -> Result<Factors, String> {
        let n = self.len();
        let mut triplets = Vec::with_capacity(self.values.len());
        for i in 0..n {
            for k in self.offsets[i]..self.offsets[i + 1] {
                let c = self.columns[k];
                let identity = if c == i { 1.0 } else { 0.0 };
                let entry = identity - 0.5 * dt * self.values[k];
                match self.symmetric {
                    true if c >= i => triplets.push(Triplet::new(c, i, self.capacity[i] * entry)),
                    true => {}
                    false => triplets.push(Triplet::new(i, c, entry)),
                }
            }
        }
        let matrix = SparseColMat::try_new_from_triplets(n, n, &triplets).map_err(|e| format!("{e:?}"))?;
        Ok(match self.symmetric {
            true => Factors::Cholesky(matrix.sp_cholesky(Side::Lower).map_err(|e| format!("{e:?}"))?),
            false => Factors::Lu(Box::new(matrix.sp_lu().map_err(|e| format!("{e:?}"))?)),
        })
    }

    /// Solve (I - dt/2 A) x = t in place with the factors of `factorise(dt)`.
    fn solve(&self, factors: &Factors, t: &mut [f64]) {
        let n = self.len();
        match factors {
            Factors::Cholesky(llt) => {
                t.par_iter_mut().zip(&self.capacity).for_each(|(t, c)| *t *= c);
                llt.solve_in_place(faer::MatMut::from_column_major_slice_mut(t, n, 1));
            }
            Factors::Lu(lu) => lu.solve_in_place(faer::MatMut::from_column_major_slice_mut(t, n, 1)),
        }
    }
}

/// Whether D A (row i of A times `capacity[i]`) is symmetric to 1e-12 of its largest entry.
fn symmetric(offsets: &[usize], columns: &[usize], values: &[f64], capacity: &[f64]) -> bool {
    let n = capacity.len();
    let entry = |i: usize, j: usize| {
        let range = offsets[i]..offsets[i + 1];
        columns[range.clone()]
            .binary_search(&j)
            .ok()
            .map(|k| capacity[i] * values[range.start + k])
    };
    let largest = (0..n)
        .flat_map(|i| (offsets[i]..offsets[i + 1]).map(move |k| (capacity[i] * values[k]).abs()))
        .fold(0.0, f64::max);
    (0..n).into_par_iter().all(|i| {
        (offsets[i]..offsets[i + 1]).all(|k| {
            let j = columns[k];
            let mirror = entry(j, i).unwrap_or(0.0);
            (capacity[i] * values[k] - mirror).abs() <= 1e-12 * largest
        })
    })
}

/// The Crank–Nicolson steps of one operator, with the LU factors of I - dt/2 A for every dt met
/// so far.
#[derive(Debug, Clone)]
pub struct ThetaStepper {
    pub operator: ConductionOperator,
    factors: Vec<(f64, Factors)>,
    scratch: Vec<f64>,
}

impl ThetaStepper {
    pub fn new(operator: ConductionOperator) -> ThetaStepper {
        ThetaStepper {
            scratch: vec![0.0; operator.len()],
            operator,
            factors: Vec::new(),
        }
    }

    /// Whether step number `step` of the run (counted from 0) is a startup step.
    pub fn startup(step: u64) -> bool {
        step < STARTUP_STEPS
    }

    /// Advance the fluid temperatures `t` by `dt`: two backward-Euler half steps when `startup`,
    /// else one Crank–Nicolson step (both solve with I - dt/2 A). Returns the heat the Dirichlet
    /// walls gave over the step (trapezoidal rule, or the half steps' backward rule); an error
    /// if the system cannot be factorised.
    pub fn step(&mut self, t: &mut [f64], dt: f64, startup: bool) -> Result<f64, String> {
        let same = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs();
        let index = match self.factors.iter().position(|(d, _)| same(dt, *d)) {
            Some(index) => index,
            None => {
                let factors = self.operator.factorise(dt)?;
                self.factors.push((dt, factors));
                self.factors.len() - 1
            }
        };
        let (operator, factors) = (&self.operator, &self.factors[index].1);
        let solve = |t: &mut [f64]| operator.solve(factors, t);
        let source = &self.operator.source;
        if startup {
            let mut heat = 0.0;
            for _ in 0..2 {
                t.par_iter_mut().zip(source).for_each(|(t, b)| *t += 0.5 * dt * b);
                solve(t);
                heat += 0.5 * dt * self.operator.wall_heat_rate(t);
            }
            return Ok(heat);
        }
        let before = self.operator.wall_heat_rate(t);
        self.operator.multiply(t, &mut self.scratch);
        t.par_iter_mut()
            .zip(&self.scratch)
            .zip(source)
            .for_each(|((t, at), b)| *t += dt * (0.5 * at + b));
        solve(t);
        Ok(0.5 * dt * (before + self.operator.wall_heat_rate(t)))
    }
}
