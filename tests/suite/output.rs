//! Output module: writes a small series in both formats and reads it back with vtkio and hdf5.
//!
//! Set `PDDO_KEEP_OUTPUT=DIR` to have `series_reads_back` write into DIR and leave it there
//! (tests/python/test_outputs.py reads such a directory through `PDDO_OUTPUT_DIR`).

use std::fs;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use hdf5::types::VarLenUnicode;
use pddo::output::{write_atomic, Field, FieldData, Finished, OutputError, OutputSet, SeriesInfo, Snapshot};
use pddo::scene::{OutputFormat, VtkEncoding};
use pddo::Vec2;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use vtkio::model::{Attribute, CellType, DataSet, Piece, UnstructuredGridPiece, VertexNumbers};

const NAME: &str = "drops";
const SCENE: &str = "name = \"drops\"\n[domain]\nsize = [1.0, 0.5] # ünïcode\n";
const FLUIDS: [&str; 3] = ["air", "wäter", "oil"];

fn info<'a>(name: &'a str, formats: &'a [OutputFormat]) -> SeriesInfo<'a> {
    SeriesInfo {
        name,
        formats,
        scene_toml: SCENE,
        fluids: &FLUIDS,
        vtk_encoding: VtkEncoding::Zlib,
    }
}
const TIMES: [f64; 3] = [0.0, 0.1, 1.0 / 3.0];
const N: usize = 50;

/// The data of one snapshot, owned.
struct Data {
    time: f64,
    step: u64,
    position: Vec<Vec2>,
    kind: Vec<u8>,
    phase: Vec<u8>,
    temperature: Vec<f64>,
    velocity: Vec<Vec2>,
}

impl Data {
    fn random(rng: &mut StdRng, time: f64) -> Data {
        let vec = |rng: &mut StdRng| Vec2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        Data {
            time,
            step: rng.random_range(0..1_000_000),
            position: (0..N).map(|_| vec(rng)).collect(),
            kind: (0..N).map(|_| rng.random_range(0..2)).collect(),
            phase: (0..N).map(|_| rng.random_range(0..3)).collect(),
            temperature: (0..N).map(|_| rng.random_range(250.0..400.0)).collect(),
            velocity: (0..N).map(|_| vec(rng)).collect(),
        }
    }

    fn fields(&self) -> [Field<'_>; 2] {
        [
            Field {
                name: "temperature",
                unit: "K",
                data: FieldData::Scalar(&self.temperature),
            },
            Field {
                name: "velocity",
                unit: "m/s",
                data: FieldData::Vector(&self.velocity),
            },
        ]
    }

    fn snapshot<'a>(&'a self, fields: &'a [Field<'a>]) -> Snapshot<'a> {
        Snapshot {
            time: self.time,
            step: self.step,
            position: &self.position,
            kind: &self.kind,
            phase: &self.phase,
            fields,
        }
    }
}

fn write_series(dir: &Path, data: &[Data]) -> Vec<PathBuf> {
    let mut set =
        OutputSet::create(dir, &info(NAME, &[OutputFormat::Vtk, OutputFormat::Hdf5])).expect("create");
    for (i, d) in data.iter().enumerate() {
        let fields = d.fields();
        set.write(&d.snapshot(&fields)).expect("write");
        assert_eq!(set.len(), i + 1);
    }
    set.finish().and_then(Finished::publish).expect("finish")
}

/// All file names under `dir`, recursively, relative to it.
fn all_files(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in fs::read_dir(&d).expect("read_dir") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                stack.push(path);
            } else {
                out.push(
                    path.strip_prefix(dir)
                        .expect("prefix")
                        .to_string_lossy()
                        .into_owned(),
                );
            }
        }
    }
    out.sort();
    out
}

/// (timestep, file) of each DataSet line of a .pvd.
fn pvd_entries(text: &str) -> Vec<(f64, String)> {
    let attr = |line: &str, key: &str| -> String {
        let start = line.find(&format!("{key}=\"")).expect("attribute") + key.len() + 2;
        line[start..].split('"').next().expect("quote").to_string()
    };
    text.lines()
        .filter(|l| l.contains("<DataSet"))
        .map(|l| (attr(l, "timestep").parse().expect("time"), attr(l, "file")))
        .collect()
}

fn array<'a>(piece: &'a UnstructuredGridPiece, name: &str) -> &'a vtkio::model::DataArray {
    piece
        .data
        .point
        .iter()
        .find_map(|a| match a {
            Attribute::DataArray(array) if array.name == name => Some(array),
            _ => None,
        })
        .unwrap_or_else(|| panic!("no point data `{name}`"))
}

fn check_vtu(path: &Path, d: &Data) {
    let vtk = vtkio::Vtk::import(path).expect("vtkio import");
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        panic!("not an UnstructuredGrid")
    };
    assert_eq!(pieces.len(), 1);
    let Piece::Inline(piece) = &pieces[0] else {
        panic!("piece not inline")
    };
    assert_eq!(piece.num_points(), N);
    let points: Vec<f64> = piece.points.cast_into().expect("points");
    let expected: Vec<f64> = d.position.iter().flat_map(|p| [p.x, p.y, 0.0]).collect();
    assert_eq!(points, expected);
    assert_eq!(piece.cells.types, vec![CellType::Vertex; N]);
    let VertexNumbers::XML {
        connectivity,
        offsets,
    } = &piece.cells.cell_verts
    else {
        panic!("legacy cells")
    };
    assert_eq!(connectivity, &(0..N as u64).collect::<Vec<_>>());
    assert_eq!(offsets, &(1..=N as u64).collect::<Vec<_>>());

    let names: Vec<&str> = piece.data.point.iter().map(|a| a.name()).collect();
    assert_eq!(names, ["phase", "kind", "temperature", "velocity"]);
    let kind = array(piece, "kind");
    assert_eq!(kind.data.clone().into_vec::<u8>().as_ref(), Some(&d.kind));
    let phase: Vec<i8> = d
        .kind
        .iter()
        .zip(&d.phase)
        .map(|(&k, &p)| if k == 1 { -1 } else { p as i8 })
        .collect();
    assert_eq!(array(piece, "phase").data.clone().into_vec::<i8>(), Some(phase));
    let t = array(piece, "temperature");
    assert_eq!(t.elem.num_comp(), 1);
    assert_eq!(t.data.clone().into_vec::<f64>(), Some(d.temperature.clone()));
    let v = array(piece, "velocity");
    assert_eq!(v.elem.num_comp(), 3);
    let expected: Vec<f64> = d.velocity.iter().flat_map(|v| [v.x, v.y, 0.0]).collect();
    assert_eq!(v.data.clone().into_vec::<f64>(), Some(expected));

    let text = fs::read_to_string(path).expect("read vtu");
    assert!(text.contains("compressor=\"vtkZLibDataCompressor\""));
    check_vtu_arrays(path, d);
}

/// The point data order and the FieldData of a `.vtu`, in either encoding.
fn check_vtu_arrays(path: &Path, d: &Data) {
    let text = fs::read_to_string(path).expect("read vtu");
    assert!(text.contains("<PointData Scalars=\"phase\""));
    let time = field_array(&text, "TimeValue");
    assert_eq!(time.trim().parse::<f64>().expect("TimeValue"), d.time);
    for (phase, fluid) in FLUIDS.iter().enumerate() {
        assert_eq!(field_array(&text, &format!("phase {fluid}")), phase.to_string());
    }
    assert_eq!(field_array(&text, "phase wall"), "-1");
    for array in ["phase [1]", "kind [1]", "temperature [K]", "velocity [m/s]"] {
        assert_eq!(field_array(&text, array), "1", "{array}");
    }
}

/// The ASCII content of the FieldData array `name`.
fn field_array(text: &str, name: &str) -> String {
    let field_data =
        &text[text.find("<FieldData>").expect("FieldData")..text.find("</FieldData>").expect("end")];
    let start = field_data
        .find(&format!("Name=\"{name}\""))
        .unwrap_or_else(|| panic!("no `{name}`"));
    let body = &field_data[start..];
    body[body.find('>').expect(">") + 1..body.find("</DataArray>").expect("end")].to_string()
}

fn check_xdmf(path: &Path, data: &[Data]) {
    let text = fs::read_to_string(path).expect("read xdmf");
    assert!(text.contains("CollectionType=\"Temporal\""));
    let times: Vec<f64> = text
        .split("<Time Value=\"")
        .skip(1)
        .map(|t| t.split('"').next().expect("quote").parse().expect("time"))
        .collect();
    assert_eq!(times, data.iter().map(|d| d.time).collect::<Vec<_>>());
    for (i, _) in data.iter().enumerate() {
        for name in ["position", "phase", "kind", "temperature", "velocity"] {
            assert!(
                text.contains(&format!("drops.h5:/snapshots/{i:06}/{name}<")),
                "{name} of {i}"
            );
        }
    }
    assert!(text.contains(&format!("Dimensions=\"{N} 2\" NumberType=\"Float\"")));
}

fn rows(values: &[Vec2]) -> ndarray::Array2<f64> {
    ndarray::Array2::from_shape_fn((values.len(), 2), |(i, j)| values[i][j])
}

fn check_h5(path: &Path, data: &[Data]) {
    let file = hdf5::File::open(path).expect("open h5");
    let scene: VarLenUnicode = file.attr("scene").and_then(|a| a.read_scalar()).expect("scene");
    assert_eq!(scene.as_str(), SCENE);
    let version: VarLenUnicode = file
        .attr("version")
        .and_then(|a| a.read_scalar())
        .expect("version");
    assert_eq!(
        version,
        VarLenUnicode::from_str(env!("CARGO_PKG_VERSION")).expect("str")
    );
    let fluids: Vec<VarLenUnicode> = file.attr("fluids").and_then(|a| a.read_raw()).expect("fluids");
    assert_eq!(fluids.iter().map(|f| f.as_str()).collect::<Vec<_>>(), FLUIDS);
    let vectors: VarLenUnicode = file
        .attr("vectors")
        .and_then(|a| a.read_scalar())
        .expect("vectors");
    assert!(vectors.as_str().starts_with("N x 2"), "{vectors}");
    let vertices = file
        .dataset("topology/vertices")
        .and_then(|v| v.read_raw::<u32>())
        .expect("vertices");
    assert_eq!(vertices, (0..N as u32).collect::<Vec<_>>());
    let snapshots = file.group("snapshots").expect("snapshots");
    assert_eq!(
        snapshots.member_names().expect("names"),
        ["000000", "000001", "000002"]
    );
    for (i, d) in data.iter().enumerate() {
        let g = snapshots.group(&format!("{i:06}")).expect("group");
        assert_eq!(
            g.attr("time").and_then(|a| a.read_scalar::<f64>()).expect("time"),
            d.time
        );
        assert_eq!(
            g.attr("step").and_then(|a| a.read_scalar::<u64>()).expect("step"),
            d.step
        );
        let read2 = |name: &str| g.dataset(name).and_then(|ds| ds.read_2d::<f64>()).expect(name);
        let read_u8 = |name: &str| g.dataset(name).and_then(|ds| ds.read_raw::<u8>()).expect(name);
        assert_eq!(g.dataset("position").expect("position").shape(), [N, 2]);
        assert_eq!(read2("position"), rows(&d.position));
        assert_eq!(g.dataset("kind").expect("kind").shape(), [N]);
        assert_eq!(read_u8("kind"), d.kind);
        assert_eq!(read_u8("phase"), d.phase);
        let temperature = g.dataset("temperature").expect("temperature");
        assert_eq!(temperature.shape(), [N]);
        assert_eq!(temperature.read_raw::<f64>().expect("temperature"), d.temperature);
        assert_eq!(read2("velocity"), rows(&d.velocity));
        for (name, unit) in [
            ("position", "m"),
            ("kind", "1"),
            ("phase", "1"),
            ("temperature", "K"),
            ("velocity", "m/s"),
        ] {
            let units: VarLenUnicode = g
                .dataset(name)
                .and_then(|ds| ds.attr("units"))
                .and_then(|a| a.read_scalar())
                .expect(name);
            assert_eq!(units.as_str(), unit, "{name}");
        }
    }
}

#[test]
fn series_reads_back() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let dir = match std::env::var_os("PDDO_KEEP_OUTPUT") {
        Some(keep) => PathBuf::from(keep),
        None => tmp.path().join("out"),
    };
    let mut rng = StdRng::seed_from_u64(7);
    let data: Vec<Data> = TIMES.iter().map(|&t| Data::random(&mut rng, t)).collect();
    let finished = write_series(&dir, &data);
    assert_eq!(finished, [dir.join("drops.pvd"), dir.join("drops.h5")]);

    assert_eq!(
        all_files(&dir),
        [
            "drops.h5",
            "drops.pvd",
            "drops.xdmf",
            "vtk/drops_000000.vtu",
            "vtk/drops_000001.vtu",
            "vtk/drops_000002.vtu"
        ]
    );
    let pvd = fs::read_to_string(dir.join("drops.pvd")).expect("read pvd");
    assert!(pvd.contains("<VTKFile type=\"Collection\""));
    let entries = pvd_entries(&pvd);
    let expected: Vec<(f64, String)> = TIMES
        .iter()
        .enumerate()
        .map(|(i, &t)| (t, format!("vtk/drops_{i:06}.vtu")))
        .collect();
    assert_eq!(entries, expected);
    for ((_, file), d) in entries.iter().zip(&data) {
        check_vtu(&dir.join(file), d);
    }
    check_h5(&dir.join("drops.h5"), &data);
    check_xdmf(&dir.join("drops.xdmf"), &data);
}

#[test]
fn pvd_is_valid_after_every_snapshot_and_drop_renames_h5() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let dir = tmp.path();
    let mut rng = StdRng::seed_from_u64(8);
    let data: Vec<Data> = TIMES.iter().map(|&t| Data::random(&mut rng, t)).collect();
    {
        let mut set =
            OutputSet::create(dir, &info(NAME, &[OutputFormat::Vtk, OutputFormat::Hdf5])).expect("create");
        assert!(set.is_empty());
        let pvd = fs::read_to_string(dir.join("drops.pvd")).expect("pvd");
        assert!(pvd_entries(&pvd).is_empty());
        assert!(dir.join(".drops.h5.partial").exists());
        for (i, d) in data.iter().enumerate() {
            let fields = d.fields();
            set.write(&d.snapshot(&fields)).expect("write");
            let pvd = fs::read_to_string(dir.join("drops.pvd")).expect("pvd");
            assert_eq!(pvd_entries(&pvd).len(), i + 1);
        }
        // Dropped without finish.
    }
    assert_eq!(
        all_files(dir)
            .iter()
            .filter(|f| f.contains("partial") || f.contains(".tmp"))
            .count(),
        0
    );
    check_h5(&dir.join("drops.h5"), &data);
}

#[test]
fn wrong_field_length_is_an_error() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let dir = tmp.path().join("out");
    let mut rng = StdRng::seed_from_u64(9);
    let d = Data::random(&mut rng, 0.5);
    let mut set =
        OutputSet::create(&dir, &info(NAME, &[OutputFormat::Vtk, OutputFormat::Hdf5])).expect("create");

    let short = &d.temperature[..N - 1];
    let fields = [Field {
        name: "temperature",
        unit: "K",
        data: FieldData::Scalar(short),
    }];
    let err = set.write(&d.snapshot(&fields)).expect_err("short field");
    assert!(
        matches!(err, OutputError::InvalidSnapshot { index: 0, .. }),
        "{err}"
    );
    assert!(err.to_string().contains("temperature") && err.to_string().contains(&dir.display().to_string()));

    let long: Vec<Vec2> = d.velocity.iter().chain(&d.velocity).copied().collect();
    let fields = [Field {
        name: "velocity",
        unit: "m/s",
        data: FieldData::Vector(&long),
    }];
    assert!(set.write(&d.snapshot(&fields)).is_err());

    let bad_kind = Snapshot {
        kind: &d.kind[..3],
        ..d.snapshot(&[])
    };
    assert!(set.write(&bad_kind).is_err());
    let twice = [d.fields()[0], d.fields()[0]];
    assert!(set.write(&d.snapshot(&twice)).is_err());
    let reserved = [Field {
        name: "kind",
        unit: "1",
        data: FieldData::Scalar(&d.temperature),
    }];
    assert!(set.write(&d.snapshot(&reserved)).is_err());
    let nan_time = Snapshot {
        time: f64::NAN,
        ..d.snapshot(&[])
    };
    assert!(set.write(&nan_time).is_err());

    assert_eq!(set.len(), 0);
    assert_eq!(set.finish().and_then(Finished::publish).expect("finish").len(), 2);
    assert_eq!(all_files(&dir), ["drops.h5", "drops.pvd", "drops.xdmf"]);
}

#[test]
fn no_formats_writes_nothing() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let dir = tmp.path().join("out");
    let mut rng = StdRng::seed_from_u64(10);
    let d = Data::random(&mut rng, 0.0);
    let mut set = OutputSet::create(&dir, &info(NAME, &[])).expect("create");
    let fields = d.fields();
    set.write(&d.snapshot(&fields)).expect("write");
    assert_eq!(set.len(), 1);
    assert!(set
        .finish()
        .and_then(Finished::publish)
        .expect("finish")
        .is_empty());
    assert!(!dir.exists());
}

#[test]
fn invalid_name_is_an_error() {
    let tmp = tempfile::tempdir().expect("tempdir");
    for name in ["", "a/b", ".."] {
        let err = OutputSet::create(tmp.path(), &info(name, &[OutputFormat::Vtk]))
            .err()
            .expect("error");
        assert!(matches!(err, OutputError::InvalidName { .. }), "{err}");
    }
}

#[test]
fn write_atomic_leaves_no_temp_file() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let path = tmp.path().join("a.txt");
    write_atomic(&path, b"first").expect("write");
    write_atomic(&path, b"second").expect("rewrite");
    assert_eq!(fs::read(&path).expect("read"), b"second");
    assert_eq!(all_files(tmp.path()), ["a.txt"]);

    let missing = tmp.path().join("no_such_dir").join("b.txt");
    assert!(write_atomic(&missing, b"x").is_err());
    assert_eq!(all_files(tmp.path()), ["a.txt"]);
}

#[test]
fn base64_encoding_writes_uncompressed_arrays_that_read_back() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let dir = tmp.path().join("plain");
    let mut rng = StdRng::seed_from_u64(11);
    let d = Data::random(&mut rng, 0.25);
    let info = SeriesInfo {
        vtk_encoding: VtkEncoding::Base64,
        ..info(NAME, &[OutputFormat::Vtk])
    };
    let mut set = OutputSet::create(&dir, &info).expect("create");
    let fields = d.fields();
    set.write(&d.snapshot(&fields)).expect("write");
    set.finish().and_then(Finished::publish).expect("finish");
    let path = dir.join("vtk/drops_000000.vtu");
    let text = fs::read_to_string(&path).expect("read");
    assert!(!text.contains("compressor="), "uncompressed");
    check_vtu_arrays(&path, &d);
}
