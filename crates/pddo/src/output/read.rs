//! Reading back the HDF5 file of a run (layout in [`super::hdf5`]): the scene TOML, the version
//! and every snapshot, with its fields as owned arrays. Used by the Python bindings
//! (`pddo.open`) and the tests.

use std::path::{Path, PathBuf};

use hdf5::types::VarLenUnicode;
use hdf5::{File, Group};
use ndarray::{Array1, Array2};

/// Values of one field read back: N scalars or N x 2 vectors.
#[derive(Debug, Clone, PartialEq)]
pub enum FieldValues {
    Scalar(Vec<f64>),
    Vector(Vec<[f64; 2]>),
}

/// One snapshot read back.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredSnapshot {
    pub time: f64,
    /// Steps taken to reach `time` (None in files written before pddo stored it).
    pub step: Option<u64>,
    pub position: Vec<[f64; 2]>,
    pub kind: Vec<u8>,
    pub phase: Vec<u8>,
    /// Fields in the order of the file (alphabetical).
    pub fields: Vec<(String, FieldValues)>,
}

/// The contents of a run's HDF5 file.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredRun {
    pub path: PathBuf,
    /// The resolved scene as TOML (root attribute `scene`).
    pub scene: String,
    pub version: String,
    /// In snapshot order.
    pub snapshots: Vec<StoredSnapshot>,
}

/// Why a file could not be read back; the message names the file.
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct ReadError {
    pub path: PathBuf,
    pub message: String,
}

/// The one `*.h5` file of an output directory (a run's `NAME.h5`), else the one
/// `.NAME.h5.partial` of a run that is going or was stopped (it is flushed after every
/// snapshot; the file of a live run is locked by its writer, `open_message`).
pub fn find_hdf5(dir: &Path) -> Result<PathBuf, ReadError> {
    let fail = |message: String| ReadError {
        path: dir.to_path_buf(),
        message,
    };
    let entries = std::fs::read_dir(dir).map_err(|e| fail(format!("cannot list the directory: {e}")))?;
    let names: Vec<String> = entries
        .filter_map(|e| e.ok())
        .filter(|e| e.path().is_file())
        .filter_map(|e| e.file_name().into_string().ok())
        .collect();
    let pick = |keep: &dyn Fn(&str) -> bool| {
        let mut found: Vec<String> = names.iter().filter(|n| keep(n)).cloned().collect();
        found.sort();
        found
    };
    let finished = pick(&|n| n.ends_with(".h5") && !n.starts_with('.'));
    let partial = pick(&|n| n.starts_with('.') && n.ends_with(".h5.partial"));
    let candidates = if finished.is_empty() { partial } else { finished };
    match candidates.as_slice() {
        [one] => Ok(dir.join(one)),
        [] => Err(fail(
            "no .h5 file (was the run made with run.outputs including \"hdf5\"?)".into(),
        )),
        many => Err(fail(format!(
            "{} HDF5 files ({}); expected one",
            many.len(),
            many.join(", ")
        ))),
    }
}

/// Read a whole HDF5 file written by a run: every snapshot written whole (a group without its
/// `time` attribute, half-written when a write failed, is skipped).
pub fn read_hdf5(path: &Path) -> Result<StoredRun, ReadError> {
    read_file(path, Pick::All)
}

/// Read the scene, the version and one snapshot of a run's HDF5 file (a restart's source): the
/// last one, or the one at `time` (to a relative 1e-9); `snapshots` is empty if the file holds
/// none. The `.partial` file of a run that was stopped can be read too: it is flushed after
/// every snapshot.
pub fn read_one_snapshot(path: &Path, time: Option<f64>) -> Result<StoredRun, ReadError> {
    read_file(path, time.map_or(Pick::Last, Pick::At))
}

/// HDF5's error on opening a file, told in the run's terms where it is the lock of a writer: a
/// run that is still going holds its `.partial` file locked until it ends.
fn open_message(e: &hdf5::Error) -> String {
    let text = e.to_string();
    if text.contains("unable to lock file") {
        format!(
            "locked by the process writing it (a run still going?): it can be read when that \
             process ends; its VTK snapshots can be read meanwhile ({text})"
        )
    } else {
        text
    }
}

/// Which snapshots `read_file` reads.
enum Pick {
    All,
    Last,
    At(f64),
}

fn read_file(path: &Path, pick: Pick) -> Result<StoredRun, ReadError> {
    let fail = |message: String| ReadError {
        path: path.to_path_buf(),
        message,
    };
    let hdf5_fail = |e: hdf5::Error| fail(e.to_string());
    let file = File::open(path).map_err(|e| fail(open_message(&e)))?;
    let scene = string_attr(&file, "scene").map_err(hdf5_fail)?;
    let version = string_attr(&file, "version").map_err(hdf5_fail)?;
    let group = file.group("snapshots").map_err(hdf5_fail)?;
    let mut names = Vec::new();
    for name in group.member_names().map_err(hdf5_fail)? {
        let attributes = group
            .group(&name)
            .and_then(|g| g.attr_names())
            .map_err(hdf5_fail)?;
        if attributes.iter().any(|a| a == "time") {
            names.push(name);
        }
    }
    names.sort();
    let picked = match pick {
        Pick::All => names,
        Pick::Last => names.split_off(names.len().saturating_sub(1)),
        Pick::At(time) => {
            let times = names
                .iter()
                .map(|name| group.group(name)?.attr("time")?.read_scalar::<f64>())
                .collect::<hdf5::Result<Vec<f64>>>()
                .map_err(hdf5_fail)?;
            match times
                .iter()
                .position(|t| (t - time).abs() <= 1e-9 * time.abs().max(1e-12))
            {
                Some(i) => vec![names.swap_remove(i)],
                None => {
                    let range = match (times.first(), times.last()) {
                        (Some(first), Some(last)) => {
                            format!("{} snapshots from t = {first} to {last} s", times.len())
                        }
                        _ => "no snapshots".to_string(),
                    };
                    return Err(fail(format!("no snapshot at t = {time} s ({range})")));
                }
            }
        }
    };
    let snapshots = picked
        .iter()
        .map(|name| read_snapshot(&group.group(name)?))
        .collect::<hdf5::Result<Vec<_>>>()
        .map_err(hdf5_fail)?;
    Ok(StoredRun {
        path: path.to_path_buf(),
        scene,
        version,
        snapshots,
    })
}

fn string_attr(file: &File, name: &str) -> hdf5::Result<String> {
    Ok(file
        .attr(name)?
        .read_scalar::<VarLenUnicode>()?
        .as_str()
        .to_string())
}

fn read_snapshot(group: &Group) -> hdf5::Result<StoredSnapshot> {
    let time = group.attr("time")?.read_scalar::<f64>()?;
    let step = match group.attr_names()?.iter().any(|n| n == "step") {
        true => Some(group.attr("step")?.read_scalar::<u64>()?),
        false => None,
    };
    let position = pairs(group.dataset("position")?.read_2d::<f64>()?, "position")?;
    let kind = group.dataset("kind")?.read_raw::<u8>()?;
    let phase = group.dataset("phase")?.read_raw::<u8>()?;
    let mut names = group.member_names()?;
    names.sort();
    let mut fields = Vec::new();
    for name in names
        .into_iter()
        .filter(|n| !["position", "kind", "phase"].contains(&n.as_str()))
    {
        let dataset = group.dataset(&name)?;
        let values = match dataset.ndim() {
            1 => FieldValues::Scalar(dataset.read_1d::<f64>().map(Array1::into_raw_vec_and_offset)?.0),
            _ => FieldValues::Vector(pairs(dataset.read_2d::<f64>()?, &name)?),
        };
        fields.push((name, values));
    }
    Ok(StoredSnapshot {
        time,
        step,
        position,
        kind,
        phase,
        fields,
    })
}

fn pairs(array: Array2<f64>, name: &str) -> hdf5::Result<Vec<[f64; 2]>> {
    if array.ncols() != 2 {
        return Err(format!("dataset `{name}` has {} columns, expected 2", array.ncols()).into());
    }
    Ok(array.rows().into_iter().map(|r| [r[0], r[1]]).collect())
}
