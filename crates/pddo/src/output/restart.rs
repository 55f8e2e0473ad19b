//! Restart: continue a run from the last snapshot of its HDF5 file, or the one at a given time
//! (`pddo run --restart RUN [--restart-time T]`).
//!
//! A run's state is what its snapshots store: the fluid points' positions, the fields the
//! enabled effects restore themselves from (each effect lists its own: density, velocity and
//! acceleration with flow, temperature with heat), the time and the step count. The masses are
//! the lattice's (m_i = rho0_i dx^2, Eq. 86), so the volumes follow from the density. With
//! flow the snapshot's `acceleration` is part of the state too: velocity Verlet's first half
//! kick uses the last step's acceleration, of the half-step velocity and of the state before
//! that step's MLS smoothing, which an evaluation at the stored state does not give. The
//! scene is the one given on the command line, so that a restart may change the end time, the
//! output interval or a parameter (as OpenFOAM's `startFrom latestTime` reads the current
//! controlDict), but its points must be the stored run's: the same count, kinds and phases in
//! the same order, and the fictitious points at the same places (the same box and spacing).
//!
//! What the snapshot does not hold is recomputed at the restart time: the families, the PDDO
//! functions and the wall values. The surface tension's reliable-normal flags and
//! the wetting's cap curvature come from the previous evaluation in a running simulation; at a
//! restart they are taken from an evaluation at the restart state (test
//! `restart::a_restarted_run_continues_the_uninterrupted_one`).
//!
//! The source is an HDF5 file or a run's output directory (its `NAME.h5`, or the
//! `.NAME.h5.partial` that a run stopped without warning leaves: it is flushed after every
//! snapshot); a directory that holds both is refused, since either could be the one meant.

use crate::kernels::points::{MaterialPoints, KIND_FLUID};
use crate::output::read::{find_hdf5, read_one_snapshot, FieldValues, StoredSnapshot};
use crate::scene::Scene;
use crate::Vec2;
use std::path::{Path, PathBuf};

/// Why a run cannot restart from a file; the message names the file.
#[derive(Debug, thiserror::Error)]
#[error("restart from {}: {message}", path.display())]
pub struct RestartError {
    pub path: PathBuf,
    pub message: String,
}

/// A stored field an effect restores its state from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RestartField {
    pub name: &'static str,
    /// A vector (else a scalar).
    pub vector: bool,
    /// Every value must be positive (a density).
    pub positive: bool,
}

/// The state a run restarts from.
#[derive(Debug, Clone)]
pub struct RestartState {
    /// The HDF5 file it was read from.
    pub source: PathBuf,
    pub time: f64,
    pub step: u64,
    /// Fluid points only (the fictitious points are the scene's).
    pub position: Vec<Vec2>,
    /// The scalar fields asked for, fluid points only.
    scalars: Vec<(&'static str, Vec<f64>)>,
    /// The vector fields asked for, fluid points only.
    vectors: Vec<(&'static str, Vec<Vec2>)>,
}

impl RestartState {
    /// The stored scalar field `name`, fluid points only, when it was asked for.
    pub fn scalar(&self, name: &str) -> Option<&[f64]> {
        self.scalars
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v.as_slice())
    }

    /// The stored vector field `name`, fluid points only, when it was asked for.
    pub fn vector(&self, name: &str) -> Option<&[Vec2]> {
        self.vectors
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v.as_slice())
    }

    /// Read the last snapshot of `source` (a file or a run's directory), or the one at `time`,
    /// check it against the points of `scene` and take the `fields` its effects restore from.
    pub fn read(
        source: &Path,
        time: Option<f64>,
        scene: &Scene,
        fields: &[RestartField],
    ) -> Result<RestartState, RestartError> {
        let path = resolve(source)?;
        let fail = |message: String| RestartError {
            path: path.clone(),
            message,
        };
        let stored = read_one_snapshot(&path, time).map_err(|e| fail(e.message))?;
        let snapshot = stored
            .snapshots
            .last()
            .ok_or_else(|| fail("the file holds no snapshot".into()))?;
        let step = snapshot.step.ok_or_else(|| {
            fail(format!(
                "its snapshot at t = {} has no `step` attribute: it was written by pddo {}, \
                 before restarts were possible",
                snapshot.time, stored.version
            ))
        })?;
        if !snapshot.time.is_finite() || snapshot.time < 0.0 {
            return Err(fail(format!("its snapshot's time is {}", snapshot.time)));
        }
        if snapshot.time >= scene.run.end_time * (1.0 - 1e-12) {
            return Err(fail(format!(
                "its snapshot is at t = {} s, not before run.end_time = {} s: nothing to run \
                 (raise run.end_time, e.g. --set run.end_time=...)",
                snapshot.time, scene.run.end_time
            )));
        }
        let points = MaterialPoints::from_scene(scene);
        check_points(snapshot, &points, scene).map_err(fail)?;
        let n = points.n_fluid;
        let fluid_rows = |v: &[[f64; 2]]| v[..n].iter().map(|p| Vec2::new(p[0], p[1])).collect::<Vec<_>>();
        let mut scalars = Vec::new();
        let mut vectors = Vec::new();
        for wanted in fields {
            let name = wanted.name;
            let values = snapshot
                .fields
                .iter()
                .find(|(f, _)| f == name)
                .map(|(_, values)| values)
                .ok_or_else(|| {
                    fail(format!(
                        "its snapshot has no `{name}` field, which the scene's effects need"
                    ))
                })?;
            match (values, wanted.vector) {
                (FieldValues::Scalar(v), false) => {
                    finite(name, &v[..n]).map_err(fail)?;
                    if let Some(i) = v[..n].iter().position(|&x| wanted.positive && x <= 0.0) {
                        return Err(fail(format!("field `{name}` is {} at fluid point {i}", v[i])));
                    }
                    scalars.push((name, v[..n].to_vec()));
                }
                (FieldValues::Vector(v), true) => {
                    if let Some(i) = non_finite_row(&v[..n]) {
                        return Err(fail(format!("field `{name}` is {:?} at fluid point {i}", v[i])));
                    }
                    vectors.push((name, fluid_rows(v)));
                }
                (FieldValues::Vector(_), false) => {
                    return Err(fail(format!("field `{name}` is a vector, expected a scalar")))
                }
                (FieldValues::Scalar(_), true) => {
                    return Err(fail(format!("field `{name}` is a scalar, expected a vector")))
                }
            }
        }
        if let Some(i) = non_finite_row(&snapshot.position[..n]) {
            return Err(fail(format!("fluid point {i} is at {:?}", snapshot.position[i])));
        }
        let position = fluid_rows(&snapshot.position);
        Ok(RestartState {
            source: path.clone(),
            time: snapshot.time,
            step,
            position,
            scalars,
            vectors,
        })
    }
}

/// The HDF5 file of `source`: itself, or that of a run's directory (`find_hdf5`).
fn resolve(source: &Path) -> Result<PathBuf, RestartError> {
    if source.is_file() {
        return Ok(source.to_path_buf());
    }
    if !source.is_dir() {
        return Err(RestartError {
            path: source.to_path_buf(),
            message: "no such file or directory".into(),
        });
    }
    let path = find_hdf5(source).map_err(|e| RestartError {
        path: e.path,
        message: e.message,
    })?;
    let finished = path
        .file_name()
        .and_then(|n| n.to_str())
        .filter(|n| !n.starts_with('.'));
    if let Some(name) = finished {
        let partial = format!(".{name}.partial");
        if source.join(&partial).exists() {
            return Err(RestartError {
                path: source.to_path_buf(),
                message: format!(
                    "holds both {name} (finished) and {partial} (stopped or still going): \
                     which one to continue is not clear; pass that file as --restart FILE"
                ),
            });
        }
    }
    Ok(path)
}

/// The stored points are the scene's: count, kinds, fluid phases, fictitious positions.
fn check_points(snapshot: &StoredSnapshot, points: &MaterialPoints, scene: &Scene) -> Result<(), String> {
    let [nx, ny] = scene.lattice_counts();
    if snapshot.position.len() != points.len() || snapshot.kind.len() != points.len() {
        return Err(format!(
            "it holds {} points, the scene {} ({} x {} fluid lattice of spacing {} m and {} \
             fictitious points): the domain or the spacing differ",
            snapshot.position.len(),
            points.len(),
            nx,
            ny,
            scene.domain.spacing,
            points.n_wall()
        ));
    }
    if let Some(i) = (0..points.len()).find(|&i| snapshot.kind[i] != points.kind[i]) {
        return Err(format!(
            "point {i} is {} there and {} in the scene: the walls differ",
            kind_name(snapshot.kind[i]),
            kind_name(points.kind[i])
        ));
    }
    if let Some(i) = (0..points.n_fluid).find(|&i| snapshot.phase[i] != points.phase[i]) {
        let name = |p: u8| {
            scene
                .fluids
                .get(p as usize)
                .map_or_else(|| format!("fluid index {p}"), |f| format!("`{}`", f.name))
        };
        return Err(format!(
            "fluid point {i} is {} there and {} in the scene: the fluids or regions differ",
            name(snapshot.phase[i]),
            name(points.phase[i])
        ));
    }
    let tolerance = 1e-9 * scene.domain.spacing;
    if let Some(i) = (points.n_fluid..points.len()).find(|&i| {
        let [x, y] = snapshot.position[i];
        (Vec2::new(x, y) - points.position[i]).norm() > tolerance
    }) {
        return Err(format!(
            "fictitious point {i} is at {:?} there and at ({}, {}) in the scene: the box differs",
            snapshot.position[i], points.position[i].x, points.position[i].y
        ));
    }
    Ok(())
}

fn kind_name(kind: u8) -> &'static str {
    if kind == KIND_FLUID {
        "a fluid point"
    } else {
        "a fictitious point"
    }
}

/// The first row with a non-finite component.
fn non_finite_row(rows: &[[f64; 2]]) -> Option<usize> {
    rows.iter().position(|r| !(r[0].is_finite() && r[1].is_finite()))
}

fn finite(name: &str, values: &[f64]) -> Result<(), String> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(format!("field `{name}` is {} at fluid point {i}", values[i])),
        None => Ok(()),
    }
}
