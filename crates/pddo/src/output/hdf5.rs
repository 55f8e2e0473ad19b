//! HDF5 output: `DIR/NAME.h5`, written as `DIR/.NAME.h5.partial` while the run goes, and its
//! XDMF sidecar `DIR/NAME.xdmf` (written when the file gets its final name).
//!
//! Layout:
//!
//! ```text
//! /                      attributes `scene` (variable-length UTF-8: the resolved scene TOML),
//!                        `version` (the pddo version), `fluids` (their names, in phase order)
//!                        and `vectors` (how vectors are stored)
//! /snapshots/NNNNNN      one group per snapshot (6-digit index), attributes `time` (f64, s) and
//!                        `step` (u64, steps taken to reach it), written after its datasets:
//!                        a group without `time` is half-written and readers skip it; datasets
//!     position           N x 2 f64
//!     kind, phase        N u8 (phase: index into `fluids`, as the solver holds it on walls too)
//!     <field>            N f64 (scalar) or N x 2 f64 (vector), named as in the VTK files
//! /topology/vertices     N u32, 0..N: the sidecar's one vertex cell per point
//! ```
//!
//! Every dataset has a `units` attribute (SI, `1` when dimensionless); vectors are N x 2 (x, y).
//! The sidecar is an XDMF 3 temporal collection of Polyvertex grids pointing into `NAME.h5`, so
//! ParaView opens the series (`paraview NAME.xdmf`) while h5py, `pddo.open` and `--restart` read
//! the same file. It is flushed after each snapshot (a killed run keeps them all in `.partial`);
//! [`Hdf5Series::close`] closes it, [`ClosedHdf5::publish`] renames it, and
//! [`Hdf5Series::abandon`] (after a write error) closes it and leaves it `.partial`.

use std::fs;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use hdf5::types::VarLenUnicode;
use hdf5::{File, Group, H5Type};
use ndarray::{Array2, ArrayView1};

use super::{index_tag, write_atomic, FieldData, OutputError, SeriesInfo, Snapshot};
use crate::Vec2;

/// How vectors are stored, as the root attribute `vectors` says.
const VECTORS: &str = "N x 2 (x, y); the VTK files hold the same vectors as N x 3 with z = 0";

/// Group that holds one subgroup per snapshot.
const SNAPSHOTS: &str = "snapshots";
/// Group of the sidecar's vertex list (0..N, the same N in every snapshot).
const TOPOLOGY: &str = "topology";

/// The HDF5 side of an output set.
pub(super) struct Hdf5Series {
    /// Where the file is while the run goes.
    partial: PathBuf,
    /// Where it goes when published.
    path: PathBuf,
    file: File,
    /// The sidecar's grids, by snapshot index.
    grids: Vec<String>,
}

impl Hdf5Series {
    /// Create the `.partial` file with its root attributes, exclusively: an existing path of
    /// that name (a stale file, a symbolic link) is refused, never opened; the claim of the
    /// output directory (`super::dir`) removes a stale one first.
    pub(super) fn create(dir: &Path, info: &SeriesInfo) -> Result<Hdf5Series, OutputError> {
        let name = info.name;
        let path = dir.join(format!("{name}.h5"));
        let partial = dir.join(format!(".{name}.h5.partial"));
        let err = |source| OutputError::Hdf5 {
            path: partial.clone(),
            source,
        };
        let file = File::create_excl(&partial).map_err(err)?;
        write_string_attr(&file, "scene", info.scene_toml).map_err(err)?;
        write_string_attr(&file, "version", env!("CARGO_PKG_VERSION")).map_err(err)?;
        write_string_attr(&file, "vectors", VECTORS).map_err(err)?;
        write_strings_attr(&file, "fluids", info.fluids).map_err(err)?;
        file.create_group(SNAPSHOTS).map_err(err)?;
        file.flush().map_err(err)?;
        Ok(Hdf5Series {
            partial,
            path,
            file,
            grids: Vec::new(),
        })
    }

    /// Write group `snapshots/NNNNNN` (replacing a half-written one of the same index) and flush.
    /// If that fails, the half-written group is unlinked as far as the file still allows
    /// (without its `time` attribute readers skip it anyway).
    pub(super) fn write(&mut self, index: usize, snapshot: &Snapshot) -> Result<(), OutputError> {
        self.write_group(index, snapshot)
            .and_then(|()| self.file.flush())
            .map_err(|source| {
                let _ = self
                    .file
                    .group(SNAPSHOTS)
                    .and_then(|g| g.unlink(&index_tag(index)))
                    .and_then(|()| self.file.flush());
                OutputError::Hdf5 {
                    path: self.partial.clone(),
                    source,
                }
            })?;
        let file_name = self.path.file_name().expect("NAME.h5").to_string_lossy();
        self.grids.truncate(index);
        self.grids.push(xdmf_grid(&file_name, index, snapshot));
        Ok(())
    }

    fn write_group(&self, index: usize, snapshot: &Snapshot) -> hdf5::Result<()> {
        let snapshots = self.file.group(SNAPSHOTS)?;
        let name = index_tag(index);
        if snapshots.link_exists(&name) {
            snapshots.unlink(&name)?;
        }
        if !self.file.link_exists(TOPOLOGY) {
            let count = u32::try_from(snapshot.position.len())
                .map_err(|_| hdf5::Error::from("more than 2^32 points"))?;
            let vertices: Vec<u32> = (0..count).collect();
            write_1d(&self.file.create_group(TOPOLOGY)?, "vertices", "1", &vertices)?;
        }
        let group = snapshots.create_group(&name)?;
        write_vectors(&group, "position", "m", snapshot.position)?;
        write_1d(&group, "kind", "1", snapshot.kind)?;
        write_1d(&group, "phase", "1", snapshot.phase)?;
        for field in snapshot.fields {
            match field.data {
                FieldData::Scalar(values) => write_1d(&group, field.name, field.unit, values)?,
                FieldData::Vector(values) => write_vectors(&group, field.name, field.unit, values)?,
            }
        }
        group
            .new_attr::<u64>()
            .create("step")?
            .write_scalar(&snapshot.step)?;
        group
            .new_attr::<f64>()
            .create("time")?
            .write_scalar(&snapshot.time)
    }

    /// Close the file and write its sidecar; [`ClosedHdf5::publish`] then gives the file its final
    /// name. Should the close or the sidecar fail, the file keeps its `.partial` name.
    pub(super) fn close(self) -> Result<ClosedHdf5, OutputError> {
        let Hdf5Series {
            partial,
            path,
            file,
            grids,
        } = self;
        file.close().map_err(|source| OutputError::Hdf5 {
            path: partial.clone(),
            source,
        })?;
        let sidecar = path.with_extension("xdmf");
        write_atomic(&sidecar, xdmf(&grids).as_bytes()).map_err(|e| OutputError::io(&sidecar, e))?;
        Ok(ClosedHdf5 {
            partial,
            path,
            sidecar,
            published: false,
        })
    }

    /// Close the file after a write error, keeping its `.partial` name (errors ignored: the
    /// write error is the one reported).
    pub(super) fn abandon(self) {
        let _ = self.file.close();
    }
}

/// A closed HDF5 file still under its `.partial` name, with its sidecar written. Dropped
/// unpublished (the run's summary could not be written), it keeps that name and its sidecar is
/// removed, so nothing looks finished.
pub(super) struct ClosedHdf5 {
    partial: PathBuf,
    path: PathBuf,
    sidecar: PathBuf,
    published: bool,
}

impl ClosedHdf5 {
    /// Rename the file to its final name; returns that name.
    pub(super) fn publish(mut self) -> Result<PathBuf, OutputError> {
        fs::rename(&self.partial, &self.path).map_err(|source| OutputError::Io {
            path: self.path.clone(),
            source: std::io::Error::new(
                source.kind(),
                format!("renaming {}: {source}", self.partial.display()),
            ),
        })?;
        self.published = true;
        Ok(self.path.clone())
    }
}

impl Drop for ClosedHdf5 {
    fn drop(&mut self) {
        if !self.published {
            let _ = fs::remove_file(&self.sidecar);
        }
    }
}

/// The XDMF 3 document of a temporal collection of `grids`.
fn xdmf(grids: &[String]) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<Xdmf Version=\"3.0\">\n<Domain>\n\
         <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n{}</Grid>\n\
         </Domain>\n</Xdmf>\n",
        grids.concat()
    )
}

/// One snapshot's grid: its time, N vertices, the XY geometry and every array, read from
/// `file` (relative to the sidecar).
fn xdmf_grid(file: &str, index: usize, snapshot: &Snapshot) -> String {
    let n = snapshot.position.len();
    let group = format!("{file}:/{SNAPSHOTS}/{}", index_tag(index));
    let item = |name: &str, dims: &str, number: &str, precision: u8| {
        format!(
            "<DataItem Dimensions=\"{dims}\" NumberType=\"{number}\" Precision=\"{precision}\" \
             Format=\"HDF\">{group}/{name}</DataItem>"
        )
    };
    let attribute = |name: &str, kind: &str, item: String| {
        format!("<Attribute Name=\"{name}\" AttributeType=\"{kind}\" Center=\"Node\">{item}</Attribute>\n")
    };
    let mut text = format!(
        "<Grid Name=\"{}\" GridType=\"Uniform\">\n<Time Value=\"{:e}\"/>\n\
         <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{n}\" NodesPerElement=\"1\">\
         <DataItem Dimensions=\"{n}\" NumberType=\"UInt\" Precision=\"4\" Format=\"HDF\">\
         {file}:/{TOPOLOGY}/vertices</DataItem></Topology>\n\
         <Geometry GeometryType=\"XY\">{}</Geometry>\n",
        index_tag(index),
        snapshot.time,
        item("position", &format!("{n} 2"), "Float", 8)
    );
    text += &attribute("phase", "Scalar", item("phase", &n.to_string(), "UChar", 1));
    text += &attribute("kind", "Scalar", item("kind", &n.to_string(), "UChar", 1));
    for field in snapshot.fields {
        text += &match field.data {
            FieldData::Scalar(_) => {
                attribute(field.name, "Scalar", item(field.name, &n.to_string(), "Float", 8))
            }
            FieldData::Vector(_) => attribute(
                field.name,
                "Vector",
                item(field.name, &format!("{n} 2"), "Float", 8),
            ),
        };
    }
    text + "</Grid>\n"
}

/// A scalar string attribute of a file, group or dataset.
fn write_string_attr(location: &hdf5::Location, name: &str, value: &str) -> hdf5::Result<()> {
    let value =
        VarLenUnicode::from_str(value).map_err(|e| hdf5::Error::from(format!("attribute `{name}`: {e}")))?;
    location
        .new_attr::<VarLenUnicode>()
        .shape(())
        .create(name)?
        .write_scalar(&value)
}

fn write_strings_attr(file: &File, name: &str, values: &[&str]) -> hdf5::Result<()> {
    let values = values
        .iter()
        .map(|v| VarLenUnicode::from_str(v))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| hdf5::Error::from(format!("attribute `{name}`: {e}")))?;
    file.new_attr::<VarLenUnicode>()
        .shape(values.len())
        .create(name)?
        .write(&values)
}

fn write_1d<T: H5Type>(group: &Group, name: &str, unit: &str, values: &[T]) -> hdf5::Result<()> {
    let dataset = group
        .new_dataset_builder()
        .with_data(ArrayView1::from(values))
        .create(name)?;
    write_string_attr(&dataset, "units", unit)
}

fn write_vectors(group: &Group, name: &str, unit: &str, values: &[Vec2]) -> hdf5::Result<()> {
    let array = Array2::from_shape_fn((values.len(), 2), |(i, j)| values[i][j]);
    let dataset = group.new_dataset_builder().with_data(&array).create(name)?;
    write_string_attr(&dataset, "units", unit)
}
