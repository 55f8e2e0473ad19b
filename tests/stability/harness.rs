//! The checks every stability case must pass, step by step: no NaN (the solver stops with a
//! `NumericalFailure` first), every fluid point inside the box after every step, the kinetic
//! energy under a physical bound, the mass conserved to 1e-12 and max |rho/rho0 - 1| under 3 %
//! at every sample.

use crate::diagnostics::{diagnostics, number};
use pddo::scene::Scene;
use pddo::solver::Simulation;
use std::path::{Path, PathBuf};

/// Largest accepted max |rho/rho0 - 1| (issue 8).
pub const DENSITY_DEVIATION: f64 = 0.03;
/// Largest accepted relative mass error.
pub const MASS_ERROR: f64 = 1e-12;

/// A shipped case (`cases/NAME`) or a stability scene (`tests/stability/scenes/NAME`) with
/// overrides; outputs are always off.
pub fn scene(path: &str, overrides: &[&str]) -> Scene {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut all: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    all.push("run.outputs=[]".to_string());
    pddo::load_scene(&root.join(path), &all).unwrap_or_else(|e| panic!("{e}"))
}

/// What a checked run saw.
#[derive(Debug)]
pub struct Record {
    pub steps: u64,
    /// (time, kinetic energy) at every sample.
    pub energy: Vec<(f64, f64)>,
    pub max_density_deviation: f64,
    pub max_mass_error: f64,
}

impl Record {
    pub fn peak_energy(&self) -> f64 {
        self.energy.iter().map(|e| e.1).fold(0.0, f64::max)
    }

    /// Mean kinetic energy over the samples at t >= `from`.
    pub fn mean_energy_after(&self, from: f64) -> f64 {
        let late: Vec<f64> = self.energy.iter().filter(|e| e.0 >= from).map(|e| e.1).collect();
        assert!(!late.is_empty(), "no sample after t = {from}");
        late.iter().sum::<f64>() / late.len() as f64
    }
}

/// Runs `scene` to `end` (s) or for `max_steps` steps, whichever comes first, at the time step
/// the limits give, sampling the diagnostics every `sample` seconds, and fails on the first
/// broken check. `energy_bound` is the largest physically possible kinetic energy (J/m).
pub fn run_checked(
    label: &str,
    scene: Scene,
    end: f64,
    max_steps: u64,
    sample: f64,
    energy_bound: f64,
) -> Record {
    let mut sim = Simulation::new(scene).unwrap_or_else(|e| panic!("{label}: {e}"));
    let [lx, ly] = sim.points.size;
    let mut record = Record {
        steps: 0,
        energy: Vec::new(),
        max_density_deviation: 0.0,
        max_mass_error: 0.0,
    };
    let mut next_sample = 0.0;
    while sim.time < end * (1.0 - 1e-12) && record.steps < max_steps {
        let dt = sim.time_step().min(end - sim.time);
        sim.step(dt).unwrap_or_else(|e| panic!("{label}: {e}"));
        record.steps += 1;
        let p = &sim.points;
        if let Some(i) = (0..p.n_fluid).find(|&i| {
            let x = p.position[i];
            !(x.x > 0.0 && x.x < lx && x.y > 0.0 && x.y < ly)
        }) {
            panic!(
                "{label}: t = {:.4e} s, step {}: fluid point {i} (phase {}) at ({:.6e}, {:.6e}) m left the box",
                sim.time, record.steps, p.phase[i], p.position[i].x, p.position[i].y
            );
        }
        if sim.time >= next_sample || sim.time >= end * (1.0 - 1e-12) || record.steps == max_steps {
            next_sample += sample;
            let d = diagnostics(&sim);
            let energy = number(&d, "kinetic_energy");
            let deviation = number(&d, "max_density_deviation");
            let mass = number(&d, "mass_error");
            assert!(
                energy.is_finite() && energy <= energy_bound,
                "{label}: t = {:.4e} s: kinetic energy {energy:e} J/m above the bound {energy_bound:e}",
                sim.time
            );
            assert!(
                deviation < DENSITY_DEVIATION,
                "{label}: t = {:.4e} s: max |rho/rho0 - 1| = {deviation:.4}",
                sim.time
            );
            assert!(
                mass <= MASS_ERROR,
                "{label}: t = {:.4e} s: mass error {mass:e}",
                sim.time
            );
            record.energy.push((sim.time, energy));
            record.max_density_deviation = record.max_density_deviation.max(deviation);
            record.max_mass_error = record.max_mass_error.max(mass);
        }
    }
    println!(
        "{label}: {} steps to t = {:.4e} s; kinetic energy peak {:.3e} (bound {energy_bound:.3e}) J/m, \
         max density deviation {:.4}, mass error {:e}",
        record.steps,
        sim.time,
        record.peak_energy(),
        record.max_density_deviation,
        record.max_mass_error
    );
    record
}

/// The `pddo` binary of this build.
pub fn pddo_bin() -> &'static Path {
    Path::new(env!("CARGO_BIN_EXE_pddo"))
}
