//! VTK XML time series for ParaView: `DIR/NAME.pvd` and `DIR/vtk/NAME_NNNNNN.vtu`.
//!
//! Each `.vtu` (written by vtkio) is an UnstructuredGrid holding all points (z = 0) and one
//! VTK_VERTEX cell per point, so ParaView shows the points without a Glyph filter. Point data:
//! `kind` and `phase` (UInt8), then each field under its own name: scalars with 1 component
//! (Float64), vectors with 3 components (Float64, z = 0). Arrays are inline binary (base64,
//! little endian, UInt64 headers, uncompressed), as vtkio writes them.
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

use super::{index_tag, write_atomic, FieldData, OutputError, Snapshot};

/// Subdirectory of DIR that holds the `.vtu` files.
const VTU_DIR: &str = "vtk";

/// The VTK side of an output set.
pub(super) struct VtkSeries {
    dir: PathBuf,
    name: String,
    /// (time, path relative to DIR) of each snapshot, by index.
    entries: Vec<(f64, String)>,
}

impl VtkSeries {
    /// Create DIR/vtk and an empty (valid) collection.
    pub(super) fn create(dir: &Path, name: &str) -> Result<VtkSeries, OutputError> {
        let vtu_dir = dir.join(VTU_DIR);
        fs::create_dir_all(&vtu_dir).map_err(|e| OutputError::io(&vtu_dir, e))?;
        let series = VtkSeries {
            dir: dir.to_path_buf(),
            name: name.to_string(),
            entries: Vec::new(),
        };
        series.write_pvd()?;
        Ok(series)
    }

    /// Write snapshot `index` as a `.vtu`, then the collection that lists it.
    pub(super) fn write(&mut self, index: usize, snapshot: &Snapshot) -> Result<(), OutputError> {
        let relative = format!("{VTU_DIR}/{}_{}.vtu", self.name, index_tag(index));
        let path = self.dir.join(&relative);
        let mut bytes = Vec::new();
        vtu_model(snapshot)
            .write_xml(&mut bytes)
            .map_err(|source| OutputError::Vtk {
                path: path.clone(),
                source,
            })?;
        write_atomic(&path, &bytes).map_err(|e| OutputError::io(&path, e))?;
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
    let mut point = vec![
        Attribute::scalars("kind", 1).with_data(snapshot.kind.to_vec()),
        Attribute::scalars("phase", 1).with_data(snapshot.phase.to_vec()),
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
