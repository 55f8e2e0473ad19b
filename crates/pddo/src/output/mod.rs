//! Snapshot output: a ParaView time series (VTK XML) and an HDF5 file, written while the run goes.
//!
//! Layout of an output directory `DIR` for a run named `NAME`:
//!
//! ```text
//! DIR/NAME.pvd                 VTK collection, one <DataSet timestep="T" file="vtk/NAME_NNNNNN.vtu"/> per snapshot
//! DIR/vtk/NAME_NNNNNN.vtu      one UnstructuredGrid per snapshot (NNNNNN = snapshot index, 6 digits)
//! DIR/NAME.h5                  HDF5 file; `.NAME.h5.partial` while the run goes (see [`hdf5`])
//! DIR/NAME.xdmf                XDMF sidecar: the HDF5 snapshots as a time series for ParaView
//! ```
//!
//! Nothing is ever half-written: every `.vtu` and every version of the `.pvd` goes through a
//! temporary file and a rename ([`write_atomic`]), so a run stopped at any moment leaves a valid
//! time series of the snapshots written so far. The HDF5 file is flushed after each snapshot and
//! gets its final name only in [`OutputSet::finish`] (or, failing that, when the set is dropped),
//! and never after a write error: then it stays `.NAME.h5.partial`, holding the snapshots
//! written whole.
//!
//! Every snapshot holds the point positions, `kind` (0 fluid, 1 wall), `phase` and the solver's
//! fields, under the same names and with the same units in both formats; each file also names
//! the fluids (`phase` indexes them) and the unit of every array.

pub mod dir;
mod hdf5;
pub mod read;
pub mod restart;
mod vtk;

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use crate::scene::{OutputFormat, VtkEncoding};
use crate::Vec2;

/// Values of one field, one per point.
#[derive(Debug, Clone, Copy)]
pub enum FieldData<'a> {
    Scalar(&'a [f64]),
    Vector(&'a [Vec2]),
}

impl FieldData<'_> {
    fn len(&self) -> usize {
        match self {
            FieldData::Scalar(values) => values.len(),
            FieldData::Vector(values) => values.len(),
        }
    }
}

/// A named field of a snapshot; the name is used as is in every format.
#[derive(Debug, Clone, Copy)]
pub struct Field<'a> {
    pub name: &'a str,
    /// SI unit, e.g. `kg/m^3` (`1` for a dimensionless field).
    pub unit: &'a str,
    pub data: FieldData<'a>,
}

/// What every file of a series says about itself.
#[derive(Debug, Clone, Copy)]
pub struct SeriesInfo<'a> {
    /// The run's name (file names `NAME.pvd`, `NAME.h5`, ...).
    pub name: &'a str,
    pub formats: &'a [OutputFormat],
    /// The resolved scene, stored in the HDF5 file.
    pub scene_toml: &'a str,
    /// The fluids' names, in phase order.
    pub fluids: &'a [&'a str],
    /// How the `.vtu` arrays are stored.
    pub vtk_encoding: VtkEncoding,
}

/// The state of all points at one time.
#[derive(Debug, Clone, Copy)]
pub struct Snapshot<'a> {
    pub time: f64,
    /// Steps taken to reach `time` (stored in HDF5, so that a restart keeps the step count).
    pub step: u64,
    pub position: &'a [Vec2],
    /// 0 fluid, 1 wall (fictitious).
    pub kind: &'a [u8],
    /// Index into the scene's fluids (wall points: whatever the solver gives).
    pub phase: &'a [u8],
    /// Each of length `position.len()`.
    pub fields: &'a [Field<'a>],
}

/// Names that every snapshot already uses; a field may not take them.
const RESERVED_NAMES: [&str; 3] = ["position", "kind", "phase"];

/// Why output failed; every message names the file or directory involved.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: io::Error },
    #[error("{path}: writing VTK: {source}")]
    Vtk { path: PathBuf, source: vtkio::Error },
    #[error("{path}: HDF5: {source}")]
    Hdf5 { path: PathBuf, source: ::hdf5::Error },
    #[error("{dir}: invalid output name {name:?}: it must be non-empty and hold no path separator")]
    InvalidName { dir: PathBuf, name: String },
    #[error("{dir}: snapshot {index}: {message}")]
    InvalidSnapshot {
        dir: PathBuf,
        index: usize,
        message: String,
    },
}

impl OutputError {
    fn io(path: &Path, source: io::Error) -> OutputError {
        OutputError::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}

/// The output files of one run.
///
/// If the set is dropped without [`OutputSet::finish`] (a panic or an early return elsewhere),
/// the `.pvd` is already valid, and `Drop` closes the HDF5 file and renames it to `NAME.h5`,
/// ignoring errors (there is no one to report them to). After a write error (`failed`) the HDF5
/// file is closed and keeps its `.partial` name. A process killed outright leaves the HDF5 data
/// of the snapshots flushed so far in `.NAME.h5.partial`.
pub struct OutputSet {
    dir: PathBuf,
    vtk: Option<vtk::VtkSeries>,
    hdf5: Option<hdf5::Hdf5Series>,
    written: usize,
    /// A write failed: the series is incomplete and the HDF5 file is never renamed.
    failed: bool,
}

impl OutputSet {
    /// Create DIR (and DIR/vtk) and start the series.
    pub fn create(dir: &Path, info: &SeriesInfo) -> Result<OutputSet, OutputError> {
        let name = info.name;
        if name.is_empty() || name.contains(['/', '\\']) || name == "." || name == ".." {
            return Err(OutputError::InvalidName {
                dir: dir.to_path_buf(),
                name: name.to_string(),
            });
        }
        let mut set = OutputSet {
            dir: dir.to_path_buf(),
            vtk: None,
            hdf5: None,
            written: 0,
            failed: false,
        };
        if info.formats.is_empty() {
            return Ok(set);
        }
        fs::create_dir_all(dir).map_err(|e| OutputError::io(dir, e))?;
        if info.formats.contains(&OutputFormat::Vtk) {
            set.vtk = Some(vtk::VtkSeries::create(dir, info)?);
        }
        if info.formats.contains(&OutputFormat::Hdf5) {
            set.hdf5 = Some(hdf5::Hdf5Series::create(dir, info)?);
        }
        Ok(set)
    }

    /// Append one snapshot (index = number written so far); all formats.
    ///
    /// The snapshot is checked before anything is written (a refused snapshot changes nothing).
    /// If writing fails part way, the snapshot does not count, writing it again replaces what
    /// was written of it, and the set stays failed: its HDF5 file keeps the `.partial` name.
    pub fn write(&mut self, snapshot: &Snapshot) -> Result<(), OutputError> {
        let index = self.written;
        validate(snapshot).map_err(|message| OutputError::InvalidSnapshot {
            dir: self.dir.clone(),
            index,
            message,
        })?;
        let written = self.write_formats(index, snapshot);
        self.failed |= written.is_err();
        written?;
        self.written += 1;
        Ok(())
    }

    fn write_formats(&mut self, index: usize, snapshot: &Snapshot) -> Result<(), OutputError> {
        if let Some(vtk) = &mut self.vtk {
            vtk.write(index, snapshot)?;
        }
        if let Some(hdf5) = &mut self.hdf5 {
            hdf5.write(index, snapshot)?;
        }
        Ok(())
    }

    /// Number of snapshots written.
    pub fn len(&self) -> usize {
        self.written
    }

    /// True if no snapshot has been written yet.
    pub fn is_empty(&self) -> bool {
        self.written == 0
    }

    /// Close everything: final .pvd in place, HDF5 file closed under its `.partial` name, which
    /// [`Finished::publish`] changes to the final one once the run's summary is written. Also
    /// called on the failure paths of the solver (a numerical failure keeps the snapshots
    /// before it).
    pub fn finish(mut self) -> Result<Finished, OutputError> {
        self.close()
    }

    fn close(&mut self) -> Result<Finished, OutputError> {
        let vtk = self.vtk.take().map(vtk::VtkSeries::finish);
        let hdf5 = match self.hdf5.take() {
            Some(hdf5) if self.failed => {
                hdf5.abandon();
                None
            }
            Some(hdf5) => Some(hdf5.close().inspect_err(|_| self.failed = true)?),
            None => None,
        };
        Ok(Finished { vtk, hdf5 })
    }
}

/// A closed output set whose HDF5 file still has its `.partial` name.
pub struct Finished {
    vtk: Option<PathBuf>,
    hdf5: Option<hdf5::ClosedHdf5>,
}

impl Finished {
    /// Give the HDF5 file its final name; returns the paths of the finished files (`.pvd`,
    /// then `.h5`, for the formats asked for). Dropped instead, the HDF5 file stays `.partial`.
    pub fn publish(self) -> Result<Vec<PathBuf>, OutputError> {
        let mut paths: Vec<PathBuf> = self.vtk.into_iter().collect();
        if let Some(hdf5) = self.hdf5 {
            paths.push(hdf5.publish()?);
        }
        Ok(paths)
    }
}

impl Drop for OutputSet {
    /// After `finish` there is nothing left to close; otherwise this finishes what it can.
    fn drop(&mut self) {
        // Drop cannot report errors; if this fails the `.partial` file stays.
        let _ = self.close().and_then(Finished::publish);
    }
}

/// Check lengths, names and values of a snapshot; the message says what is wrong.
fn validate(snapshot: &Snapshot) -> Result<(), String> {
    let n = snapshot.position.len();
    if !snapshot.time.is_finite() {
        return Err(format!("time {} is not finite", snapshot.time));
    }
    let check_len = |what: &str, len: usize| {
        if len == n {
            Ok(())
        } else {
            Err(format!("`{what}` has {len} values, expected {n} (one per point)"))
        }
    };
    check_len("kind", snapshot.kind.len())?;
    check_len("phase", snapshot.phase.len())?;
    for (i, field) in snapshot.fields.iter().enumerate() {
        let name = field.name;
        if name.is_empty() || name == "." || name.contains('/') {
            return Err(format!("field name {name:?} is empty, \".\" or holds a '/'"));
        }
        if RESERVED_NAMES.contains(&name) || snapshot.fields[..i].iter().any(|f| f.name == name) {
            return Err(format!(
                "field name {name:?} is used twice or reserved ({RESERVED_NAMES:?})"
            ));
        }
        check_len(name, field.data.len())?;
    }
    Ok(())
}

/// The 6-digit tag of snapshot `index`, as in `NAME_NNNNNN.vtu` and `snapshots/NNNNNN`.
fn index_tag(index: usize) -> String {
    format!("{index:06}")
}

/// Write bytes to `path` through a temporary file in the same folder and a rename.
///
/// The temporary file is `.FILENAME.PID.RANDOM.tmp` (hidden, its name not known in advance),
/// created exclusively: an existing path of that name, a symbolic link included, is never
/// opened. It is synced before the rename and removed if anything fails, so `path` holds either
/// its old contents or all of `bytes`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let file_name = path
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "path has no file name"))?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(file_name);
    tmp_name.push(format!(
        ".{}.{:016x}.tmp",
        std::process::id(),
        rand::random::<u64>()
    ));
    let tmp = path.with_file_name(tmp_name);
    let mut file = fs::OpenOptions::new().write(true).create_new(true).open(&tmp)?;
    let result = file
        .write_all(bytes)
        .and_then(|()| file.sync_all())
        .and_then(|()| fs::rename(&tmp, path));
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}
