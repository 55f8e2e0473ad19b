//! The memory a scene needs, estimated from its keys before anything is allocated.
//!
//! Points: the fluid lattice round(Lx / dx) x round(Ly / dx) and `wall_layers` fictitious
//! layers around it (none across a periodic direction). Each point holds its fields and its
//! family: about pi h^2 members at a horizon of h spacings, each with its index, its weight
//! and its PDDO function values. [`BYTES_PER_POINT`] and [`BYTES_PER_MEMBER`] bound what the
//! shipped scenes measure (peak resident memory less the program's own, `summary.json`
//! `peak_memory_bytes`), so the estimate errs on the large side. A scene whose estimate exceeds
//! the memory the machine has available (Linux `MemAvailable`), or a limit given
//! (`--max-memory`), is refused with the estimate and the keys that set it, before the lattice
//! is painted.

use crate::scene::{Scene, SceneError};
use std::f64::consts::PI;

/// The fields and bookkeeping of one point (bytes).
pub const BYTES_PER_POINT: f64 = 1024.0;
/// One family member: index, weight, bond and PDDO function values (bytes).
pub const BYTES_PER_MEMBER: f64 = 96.0;

/// The lattice cells along x and y, in floating point so that no size overflows.
fn lattice_cells(scene: &Scene) -> [f64; 2] {
    let d = &scene.domain;
    [0, 1].map(|axis| (d.size[axis] / d.spacing).round())
}

/// (points, bytes) of a scene, in floating point so that no size overflows.
pub fn estimate(scene: &Scene) -> (f64, f64) {
    let d = &scene.domain;
    let layers = d.wall_layers as f64;
    let cells = lattice_cells(scene);
    let along = |axis: usize| match d.periodic[axis] {
        true => cells[axis],
        false => cells[axis] + 2.0 * layers,
    };
    let points = along(0) * along(1);
    let members = (PI * d.horizon * d.horizon).max(1.0);
    (points, points * (BYTES_PER_POINT + BYTES_PER_MEMBER * members))
}

/// The memory available to a new process (bytes): `MemAvailable` of /proc/meminfo.
pub fn available() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

/// Refuse a scene whose estimate exceeds `limit` bytes (`--max-memory`; default: [`available`]).
pub fn require_memory(scene: &Scene, limit: Option<f64>) -> Result<(), SceneError> {
    let (limit, what) = match limit {
        Some(bytes) => (bytes, format!("--max-memory {}", human(bytes))),
        None => match available() {
            Some(bytes) => (bytes, format!("{} available", human(bytes))),
            None => return Ok(()),
        },
    };
    let (points, bytes) = estimate(scene);
    if bytes <= limit {
        return Ok(());
    }
    let d = &scene.domain;
    let [nx, ny] = lattice_cells(scene);
    let key = if points > 2.0 * nx * ny {
        "domain.wall_layers"
    } else if PI * d.horizon * d.horizon > 8.0 * BYTES_PER_POINT / BYTES_PER_MEMBER {
        "domain.horizon"
    } else {
        "domain.spacing"
    };
    Err(SceneError::new(
        &scene.source,
        key,
        format!(
            "{points:.3e} points (lattice {:.0} x {:.0} at dx = {:e} m, {} wall layers, horizon {}) \
             need about {} of memory, more than the {what}: coarsen domain.spacing, or \
             lower domain.wall_layers or domain.horizon",
            nx,
            ny,
            d.spacing,
            d.wall_layers,
            d.horizon,
            human(bytes),
        ),
    ))
}

/// Bytes as GB / MB text.
fn human(bytes: f64) -> String {
    if bytes >= 1e9 {
        format!("{:.3e} GB", bytes / 1e9)
    } else {
        format!("{:.1} MB", bytes / 1e6)
    }
}
