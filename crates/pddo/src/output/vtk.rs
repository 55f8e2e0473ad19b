//! VTK XML time series for ParaView: `DIR/NAME.pvd` and `DIR/vtk/NAME_NNNNNN.vtu`.
//!
//! Each `.vtu` (written by vtkio) is an UnstructuredGrid holding all points (z = 0) and one
//! VTK_VERTEX cell per point, so ParaView shows the points without a Glyph filter. Point data:
//! `phase` first (Int8, the active scalar ParaView colours by: the fluid's index, -1 on wall
//! points), `kind` (UInt8, 0 fluid, 1 wall), then each field under its own name: scalars with 1
//! component, vectors with 3 (Float64, z = 0). Arrays are inline binary (base64, UInt64 headers,
//! little endian), zlib-compressed (vtkio's `vtkZLibDataCompressor` blocks) unless
//! `run.vtk_encoding = "base64"`.
//!
//! FieldData (added to vtkio's XML, which has no dataset FieldData), numbers only so that
//! meshio reads it too: `TimeValue` (the time, s; ParaView's time of the dataset), `phase NAME`
//! (the `phase` value of each fluid NAME, and of `wall`) and `ARRAY [UNIT]` (the SI unit of each
//! point array, value 1: the factor to SI).
//!
//! The `.pvd` collection lists every snapshot written so far with its time (shortest text that
//! reads back to the same f64) and its path relative to DIR. It is rewritten after each
//! snapshot. Both kinds of file go through [`write_atomic`], so they are never half-written.

use std::fs;
use std::path::{Path, PathBuf};

use vtkio::model::{
    Attribute, Attributes, ByteOrder, CellType, Cells, DataSet, UnstructuredGridPiece, Version,
    VertexNumbers, Vtk,
};
use vtkio::xml::Compressor;

use super::{index_tag, write_atomic, FieldData, OutputError, SeriesInfo, Snapshot};
use crate::kernels::points::KIND_WALL;
use crate::scene::VtkEncoding;

/// zlib level of the arrays (6: zlib's default balance of size and time).
const ZLIB_LEVEL: u32 = 6;
/// `phase` of a wall point: no fluid's index.
pub const WALL_PHASE: i8 = -1;

/// Subdirectory of DIR that holds the `.vtu` files.
const VTU_DIR: &str = "vtk";

/// The VTK side of an output set.
pub(super) struct VtkSeries {
    dir: PathBuf,
    name: String,
    fluids: Vec<String>,
    compressor: Compressor,
    /// (time, path relative to DIR) of each snapshot, by index.
    entries: Vec<(f64, String)>,
}

impl VtkSeries {
    /// Create DIR/vtk and an empty (valid) collection. A DIR/vtk that is not a directory (a
    /// symbolic link, which the claim of DIR removes or refuses, planted since) is an error:
    /// the `.vtu` files are never written through it.
    pub(super) fn create(dir: &Path, info: &SeriesInfo) -> Result<VtkSeries, OutputError> {
        let vtu_dir = dir.join(VTU_DIR);
        match fs::create_dir(&vtu_dir) {
            Err(e) if e.kind() != std::io::ErrorKind::AlreadyExists => {
                return Err(OutputError::io(&vtu_dir, e));
            }
            _ => {}
        }
        if !fs::symlink_metadata(&vtu_dir).is_ok_and(|m| m.is_dir()) {
            let e = std::io::Error::other("not a directory (a symbolic link?): refused");
            return Err(OutputError::io(&vtu_dir, e));
        }
        let series = VtkSeries {
            dir: dir.to_path_buf(),
            name: info.name.to_string(),
            fluids: info.fluids.iter().map(|f| f.to_string()).collect(),
            compressor: match info.vtk_encoding {
                VtkEncoding::Zlib => Compressor::ZLib,
                VtkEncoding::Base64 => Compressor::None,
            },
            entries: Vec::new(),
        };
        series.write_pvd()?;
        Ok(series)
    }

    /// Write snapshot `index` as a `.vtu`, then the collection that lists it.
    pub(super) fn write(&mut self, index: usize, snapshot: &Snapshot) -> Result<(), OutputError> {
        let relative = format!("{VTU_DIR}/{}_{}.vtu", self.name, index_tag(index));
        let path = self.dir.join(&relative);
        let vtk_error = |source| OutputError::Vtk {
            path: path.clone(),
            source,
        };
        let mut bytes = Vec::new();
        vtu_model(snapshot)
            .try_into_xml_format(self.compressor, ZLIB_LEVEL)
            .and_then(|file| file.write(&mut bytes))
            .map_err(|e| vtk_error(e.into()))?;
        let text = String::from_utf8(bytes).expect("vtkio writes UTF-8");
        let text = with_field_data(&text, &field_data(snapshot, &self.fluids))
            .ok_or_else(|| vtk_error(vtkio::Error::Unknown))?;
        write_atomic(&path, text.as_bytes()).map_err(|e| OutputError::io(&path, e))?;
        self.entries.truncate(index);
        self.entries.push((snapshot.time, relative));
        self.write_pvd()
    }

    /// The collection is complete after every write; this only gives its path.
    pub(super) fn finish(self) -> PathBuf {
        self.pvd_path()
    }

    fn pvd_path(&self) -> PathBuf {
        self.dir.join(format!("{}.pvd", self.name))
    }

    fn write_pvd(&self) -> Result<(), OutputError> {
        let path = self.pvd_path();
        write_atomic(&path, pvd_text(&self.entries).as_bytes()).map_err(|e| OutputError::io(&path, e))
    }
}

/// The text of a `.pvd` collection.
fn pvd_text(entries: &[(f64, String)]) -> String {
    let mut text = String::from(
        "<?xml version=\"1.0\"?>\n\
         <VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (time, file) in entries {
        text.push_str(&format!(
            "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
            format_time(*time),
            xml_escape(file)
        ));
    }
    text.push_str("  </Collection>\n</VTKFile>\n");
    text
}

/// Shortest decimal text that parses back to exactly `t`; exponent form for very small or large.
fn format_time(t: f64) -> String {
    let magnitude = t.abs();
    if t == 0.0 || (1e-4..1e15).contains(&magnitude) {
        format!("{t}")
    } else {
        format!("{t:e}")
    }
}

fn xml_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The vtkio model of one snapshot: points, one vertex cell per point, point data.
fn vtu_model(snapshot: &Snapshot) -> Vtk {
    let n = snapshot.position.len();
    let points: Vec<f64> = snapshot.position.iter().flat_map(|p| [p.x, p.y, 0.0]).collect();
    let cells = Cells {
        cell_verts: VertexNumbers::XML {
            connectivity: (0..n as u64).collect(),
            offsets: (1..=n as u64).collect(),
        },
        types: vec![CellType::Vertex; n],
    };
    let phase: Vec<i8> = snapshot
        .kind
        .iter()
        .zip(snapshot.phase)
        .map(|(&k, &p)| if k == KIND_WALL { WALL_PHASE } else { p as i8 })
        .collect();
    let mut point = vec![
        Attribute::scalars("phase", 1).with_data(phase),
        Attribute::scalars("kind", 1).with_data(snapshot.kind.to_vec()),
    ];
    for field in snapshot.fields {
        point.push(match field.data {
            FieldData::Scalar(values) => Attribute::scalars(field.name, 1).with_data(values.to_vec()),
            FieldData::Vector(values) => Attribute::vectors(field.name)
                .with_data(values.iter().flat_map(|v| [v.x, v.y, 0.0]).collect::<Vec<f64>>()),
        });
    }
    Vtk {
        version: Version::new_xml(1, 0),
        title: String::new(),
        byte_order: ByteOrder::LittleEndian,
        data: DataSet::inline(UnstructuredGridPiece {
            points: points.into(),
            cells,
            data: Attributes {
                point,
                cell: Vec::new(),
            },
        }),
        file_path: None,
    }
}

/// The `<FieldData>` element of a snapshot: `TimeValue`, the phase of each fluid and the wall,
/// and the unit of each point array. Numbers only (no String arrays, which meshio cannot read).
fn field_data(snapshot: &Snapshot, fluids: &[String]) -> String {
    let array = |kind: &str, name: &str, value: String| {
        format!(
            "<DataArray type=\"{kind}\" Name=\"{}\" NumberOfTuples=\"1\" format=\"ascii\">{value}</DataArray>\n",
            xml_escape(name)
        )
    };
    let mut text = String::from("<FieldData>\n");
    text += &array("Float64", "TimeValue", format_time(snapshot.time));
    for (phase, fluid) in fluids.iter().enumerate() {
        text += &array("Int8", &format!("phase {fluid}"), phase.to_string());
    }
    text += &array("Int8", "phase wall", WALL_PHASE.to_string());
    let units = [("phase", "1"), ("kind", "1")]
        .into_iter()
        .chain(snapshot.fields.iter().map(|f| (f.name, f.unit)));
    for (name, unit) in units {
        text += &array("Float64", &format!("{name} [{unit}]"), "1".to_string());
    }
    text + "</FieldData>\n"
}

/// `xml` with `field_data` as the first child of its `<UnstructuredGrid>`; None if it has none.
fn with_field_data(xml: &str, field_data: &str) -> Option<String> {
    let open = xml.find("<UnstructuredGrid")?;
    let end = open + xml[open..].find('>')? + 1;
    Some(format!("{}\n{field_data}{}", &xml[..end], &xml[end..]))
}
