//! `pddo bench --scene FILE --roofline`: where the main passes of a step stand against the
//! machine's two limits, the memory bandwidth and the FMA peak (the roofline model of Williams,
//! Waterman & Patterson 2009; the limits from `machine.rs`).
//!
//! Each counted pass (a timing slot, stage.owner) costs F flops and B bytes per fluid point and
//! step: a part per fluid bond, per fictitious bond and per fluid point, counted from its loops,
//! times the scene's measured bonds per fluid point. Conventions: an add, a multiply, a division
//! or a square root is 1 flop, a fused multiply-add 2, an `exp` 20 (its reduction and
//! polynomial); B is the compulsory memory traffic, each per-bond array the pass reads once (a
//! write twice, with its write-allocate read) and each per-point array once, the members'
//! per-point values coming from cache (a family overlaps the one before it). At F/B = I the
//! pass can reach min(peak, I x bandwidth) flop/s; the fraction is what it reaches over that.
//! Passes outside the model (the interface, the wall stencils, the updates) keep their time
//! in the remainder. Counts and their sources: docs/performance.md, "Roofline".

use crate::commands::machine::Limits;
use pddo::kernels::operators::{GradientOrder, OperatorRequest, Weight};
use pddo::scene::{Scene, ShiftingSpeed};
use std::fmt::Write;

/// Flops and bytes of one unit of work (a bond or a point).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Work {
    pub flops: f64,
    pub bytes: f64,
}

impl std::ops::Add for Work {
    type Output = Work;
    fn add(self, o: Work) -> Work {
        Work {
            flops: self.flops + o.flops,
            bytes: self.bytes + o.bytes,
        }
    }
}

const fn work(flops: f64, bytes: f64) -> Work {
    Work { flops, bytes }
}

/// The cost of one pass: per fluid bond, per fictitious bond and per fluid point.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PassCost {
    pub fluid_bond: Work,
    pub wall_bond: Work,
    pub point: Work,
}

impl PassCost {
    /// Flops and bytes per fluid point and step at the given bonds per fluid point.
    pub fn per_point(&self, fluid_bonds: f64, wall_bonds: f64) -> Work {
        work(
            self.fluid_bond.flops * fluid_bonds + self.wall_bond.flops * wall_bonds + self.point.flops,
            self.fluid_bond.bytes * fluid_bonds + self.wall_bond.bytes * wall_bonds + self.point.bytes,
        )
    }
}

/// Flops of one `exp`.
const EXP: f64 = 20.0;
/// Candidates per kept member of the Verlet filter: ((delta + skin) / delta)^2 at the skin of
/// 0.1 delta.
const CANDIDATES: f64 = 1.21;

/// The PDDO build (`operators::RowJob::run`) for `request`: per bond the scaled bond and its
/// square (7), the weight times V_j (exp + 1, the taper 2 more), the moments (9 for the 2x2
/// system, 23 more for the 5x5) and the functions written (9 for g_1 of the 2x2, 3 for the
/// 5x5 monomials, 10 for the Laplacian, 21 for g_1 of the 5x5, 48 for the Hessian); per point
/// the 2x2 inverse (20) and the 5x5 Cholesky, inverse and condition number (500). Bytes: the
/// member index and each function written; per point x, V and the row offsets.
pub fn operators(request: &OperatorRequest) -> PassCost {
    let second_gradient = request.gradient == Some(GradientOrder::Second);
    let first = request.gradient == Some(GradientOrder::First);
    let second = second_gradient || request.laplacian || request.hessian;
    let taper = if request.weight == Weight::Tapered {
        2.0
    } else {
        0.0
    };
    let mut bond = work(7.0 + EXP + 1.0 + taper + 9.0, 4.0);
    let mut point = work(0.0, 32.0);
    if first {
        bond = bond + work(9.0, 32.0);
        point = point + work(20.0, 0.0);
    }
    if second {
        bond = bond + work(23.0 + 3.0, 0.0);
        point = point + work(500.0, 0.0);
    }
    if second_gradient {
        bond = bond + work(21.0, 32.0);
    }
    if request.laplacian {
        bond = bond + work(10.0, 16.0);
    }
    if request.hessian {
        bond = bond + work(48.0, 48.0);
    }
    PassCost {
        fluid_bond: bond,
        point,
        ..PassCost::default()
    }
}

/// The Verlet filter of every step (`neighbours::Verlet::update` without a new cell search):
/// per candidate the bond, its square and the test (6) and the index read (4 B), the kept index
/// written (8 B); per point the skin test (8) on x and its reference, and the row offsets.
pub fn neighbour_filter() -> PassCost {
    PassCost {
        fluid_bond: work(6.0 * CANDIDATES, 4.0 * CANDIDATES + 8.0),
        point: work(8.0, 48.0),
        ..PassCost::default()
    }
}

/// The drift stage of the flow: the half kick (4 per point; the fictitious velocities, 4 per
/// wall bond), the continuity (`FlowModel::continuity`: the divergence 5 and the own-phase
/// moment 10 per bond, 30 per point; with density diffusion the PDDO density gradient 5 and the
/// diffusion sum 18 per bond), the drift (4 per point) and, with shifting, the shift (15 per
/// bond, 19 with the family speed; 30 per point). Bytes: g_1 and the index per bond and sum,
/// the stencil weight and index per wall bond; v, a, x, rho, its rate, the phase, the density
/// gradient and the shift per point.
pub fn flow_drift(scene: &Scene) -> PassCost {
    let numerics = &scene.numerics;
    let mut bond = work(15.0, 20.0);
    let mut point = work(4.0 + 30.0 + 4.0, 48.0 + 57.0 + 48.0);
    if numerics.density_diffusion > 0.0 {
        bond = bond + work(5.0 + 18.0, 20.0);
        point = point + work(0.0, 32.0);
    }
    if numerics.shifting > 0.0 {
        let family = numerics.shifting_speed == ShiftingSpeed::Family;
        bond = bond + work(if family { 19.0 } else { 15.0 }, if family { 8.0 } else { 4.0 });
        point = point + work(30.0, 80.0);
    }
    PassCost {
        fluid_bond: bond,
        wall_bond: work(4.0, 12.0),
        point,
    }
}

/// The flow's forces (`FlowModel::acceleration`): per bond the pair weight (3), the pressure
/// term (5) and the viscous term (7), reading the index, g_1 and the Laplacian's function; per
/// point 10, reading rho, p, v, the phase and the interface force and writing a.
pub fn flow_forces() -> PassCost {
    PassCost {
        fluid_bond: work(15.0, 28.0),
        point: work(10.0, 81.0),
        ..PassCost::default()
    }
}

/// The counted passes of a scene: (slot, cost).
pub fn passes(scene: &Scene, request: &OperatorRequest) -> Vec<(&'static str, PassCost)> {
    let mut passes = vec![
        ("neighbour_search.core", neighbour_filter()),
        ("operators.core", operators(request)),
    ];
    if pddo::physics::flow::Flow::of(scene).is_some() {
        passes.push(("drift.flow", flow_drift(scene)));
        passes.push(("forces.flow", flow_forces()));
    }
    passes
}

/// One measured pass: its slot, seconds per step and its work per fluid point and step.
pub struct Measured {
    pub slot: &'static str,
    pub seconds: f64,
    pub work: Work,
}

/// The roofline table of one spacing and thread count: per counted pass its share of the step,
/// flops and bytes per point-step, intensity, the rates reached, the nearer limit and the
/// fraction of it reached; then the remainder's share.
pub fn table(points: usize, step_seconds: f64, passes: &[Measured], limits: &Limits) -> String {
    let mut s = String::new();
    let ridge = limits.peak / limits.bandwidth;
    let _ = writeln!(
        s,
        "{} thread(s): bandwidth {:.1} GB/s, peak {:.1} GFLOP/s, ridge {ridge:.2} flop/B\n{:<22} {:>7} {:>9} {:>9} {:>7} {:>9} {:>8} {:>7} {:>9}",
        limits.threads,
        limits.bandwidth * 1e-9,
        limits.peak * 1e-9,
        "pass",
        "% step",
        "flop/pt",
        "B/pt",
        "flop/B",
        "GFLOP/s",
        "GB/s",
        "bound",
        "fraction"
    );
    let mut counted = 0.0;
    for m in passes {
        counted += m.seconds;
        let rate = points as f64 / m.seconds.max(1e-12);
        let (flops, bytes) = (m.work.flops * rate, m.work.bytes * rate);
        let intensity = m.work.flops / m.work.bytes;
        let (bound, attainable) = if intensity * limits.bandwidth < limits.peak {
            ("memory", intensity * limits.bandwidth)
        } else {
            ("FMA", limits.peak)
        };
        let _ = writeln!(
            s,
            "{:<22} {:>7.1} {:>9.0} {:>9.0} {:>7.2} {:>9.2} {:>8.2} {:>7} {:>8.1}%",
            m.slot,
            100.0 * m.seconds / step_seconds,
            m.work.flops,
            m.work.bytes,
            intensity,
            flops * 1e-9,
            bytes * 1e-9,
            bound,
            100.0 * flops / attainable
        );
    }
    let _ = writeln!(
        s,
        "{:<22} {:>7.1}",
        "rest (not counted)",
        100.0 * (step_seconds - counted).max(0.0) / step_seconds
    );
    s
}
