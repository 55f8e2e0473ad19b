//! HDF5 output: `DIR/NAME.h5`, written as `DIR/.NAME.h5.partial` while the run goes.
//!
//! Layout:
//!
//! ```text
//! /                      attributes `scene` (variable-length UTF-8: the resolved scene TOML)
//!                        and `version` (variable-length UTF-8: the pddo version)
//! /snapshots/NNNNNN      one group per snapshot (6-digit index), attributes `time` (f64) and
//!                        `step` (u64, steps taken to reach it), datasets
//!     position           N x 2 f64
//!     kind, phase        N u8
//!     <field>            N f64 (scalar) or N x 2 f64 (vector), named as in the VTK files
//! ```
//!
//! The file is flushed after each snapshot, so the `.partial` file holds every snapshot written
//! so far even if the process is killed; [`Hdf5Series::finish`] closes it and renames it.

use std::fs;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use hdf5::types::VarLenUnicode;
use hdf5::{File, Group, H5Type};
use ndarray::{Array2, ArrayView1};

use super::{index_tag, FieldData, OutputError, Snapshot};
use crate::Vec2;

/// Group that holds one subgroup per snapshot.
const SNAPSHOTS: &str = "snapshots";

/// The HDF5 side of an output set.
pub(super) struct Hdf5Series {
    /// Where the file is while the run goes.
    partial: PathBuf,
    /// Where it goes in `finish`.
    path: PathBuf,
    file: File,
}

impl Hdf5Series {
    /// Create the `.partial` file with its root attributes, exclusively: an existing path of
    /// that name (a stale file, a symbolic link) is refused, never opened; the claim of the
    /// output directory (`super::dir`) removes a stale one first.
    pub(super) fn create(dir: &Path, name: &str, scene_toml: &str) -> Result<Hdf5Series, OutputError> {
        let path = dir.join(format!("{name}.h5"));
        let partial = dir.join(format!(".{name}.h5.partial"));
        let err = |source| OutputError::Hdf5 {
            path: partial.clone(),
            source,
        };
        let file = File::create_excl(&partial).map_err(err)?;
        write_string_attr(&file, "scene", scene_toml).map_err(err)?;
        write_string_attr(&file, "version", env!("CARGO_PKG_VERSION")).map_err(err)?;
        file.create_group(SNAPSHOTS).map_err(err)?;
        file.flush().map_err(err)?;
        Ok(Hdf5Series { partial, path, file })
    }

    /// Write group `snapshots/NNNNNN` (replacing a half-written one of the same index) and flush.
    pub(super) fn write(&mut self, index: usize, snapshot: &Snapshot) -> Result<(), OutputError> {
        self.write_group(index, snapshot)
            .and_then(|()| self.file.flush())
            .map_err(|source| OutputError::Hdf5 {
                path: self.partial.clone(),
                source,
            })
    }

    fn write_group(&self, index: usize, snapshot: &Snapshot) -> hdf5::Result<()> {
        let snapshots = self.file.group(SNAPSHOTS)?;
        let name = index_tag(index);
        if snapshots.link_exists(&name) {
            snapshots.unlink(&name)?;
        }
        let group = snapshots.create_group(&name)?;
        group
            .new_attr::<f64>()
            .create("time")?
            .write_scalar(&snapshot.time)?;
        group
            .new_attr::<u64>()
            .create("step")?
            .write_scalar(&snapshot.step)?;
        write_vectors(&group, "position", snapshot.position)?;
        write_1d(&group, "kind", snapshot.kind)?;
        write_1d(&group, "phase", snapshot.phase)?;
        for field in snapshot.fields {
            match field.data {
                FieldData::Scalar(values) => write_1d(&group, field.name, values)?,
                FieldData::Vector(values) => write_vectors(&group, field.name, values)?,
            }
        }
        Ok(())
    }

    /// Close the file and give it its final name; returns that name.
    pub(super) fn finish(self) -> Result<PathBuf, OutputError> {
        let Hdf5Series { partial, path, file } = self;
        file.close().map_err(|source| OutputError::Hdf5 {
            path: partial.clone(),
            source,
        })?;
        fs::rename(&partial, &path).map_err(|source| OutputError::Io {
            path: path.clone(),
            source: std::io::Error::new(source.kind(), format!("renaming {}: {source}", partial.display())),
        })?;
        Ok(path)
    }
}

fn write_string_attr(file: &File, name: &str, value: &str) -> hdf5::Result<()> {
    let value =
        VarLenUnicode::from_str(value).map_err(|e| hdf5::Error::from(format!("attribute `{name}`: {e}")))?;
    file.new_attr::<VarLenUnicode>()
        .shape(())
        .create(name)?
        .write_scalar(&value)
}

fn write_1d<T: H5Type>(group: &Group, name: &str, values: &[T]) -> hdf5::Result<()> {
    group
        .new_dataset_builder()
        .with_data(ArrayView1::from(values))
        .create(name)?;
    Ok(())
}

fn write_vectors(group: &Group, name: &str, values: &[Vec2]) -> hdf5::Result<()> {
    let array = Array2::from_shape_fn((values.len(), 2), |(i, j)| values[i][j]);
    group.new_dataset_builder().with_data(&array).create(name)?;
    Ok(())
}
