"""Read a pddo output directory with meshio and h5py and check its structure.

The directory comes from running the pddo binary on a scene:

    PDDO_BIN=target/release/pddo pytest tests/python

or, to check an existing directory (for example one left by
`PDDO_KEEP_OUTPUT=DIR cargo test --test suite output::series_reads_back`):

    PDDO_OUTPUT_DIR=DIR pytest tests/python

Layout checked (see crates/pddo/src/output/mod.rs): DIR/NAME.pvd, DIR/vtk/NAME_NNNNNN.vtu, DIR/NAME.h5 with
root attributes `scene` and `version` and groups snapshots/NNNNNN.
"""

import os
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import h5py
import meshio
import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
SCENE = REPO / "tests/scenes/good/conduction.toml"
RESERVED = {"position", "kind", "phase"}


@pytest.fixture(scope="module")
def output_dir(tmp_path_factory):
    existing = os.environ.get("PDDO_OUTPUT_DIR")
    if existing:
        return Path(existing)
    binary = Path(os.environ.get("PDDO_BIN", REPO / "target/release/pddo"))
    if not binary.exists():
        pytest.fail(f"pddo binary {binary} not built (set PDDO_BIN or PDDO_OUTPUT_DIR)")
    out = tmp_path_factory.mktemp("pddo-out")
    result = subprocess.run(
        [str(binary), "run", str(SCENE), "--out", str(out), "--quiet"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, f"pddo failed:\n{result.stdout}\n{result.stderr}"
    return out


@pytest.fixture(scope="module")
def pvd(output_dir):
    """(path, [(time, relative file)]) of the one .pvd in the directory."""
    found = sorted(output_dir.glob("*.pvd"))
    assert len(found) == 1, f"expected one .pvd in {output_dir}, found {found}"
    root = ET.parse(found[0]).getroot()
    assert root.tag == "VTKFile" and root.get("type") == "Collection"
    entries = [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]
    assert entries, "the .pvd lists no dataset"
    return found[0], entries


@pytest.fixture(scope="module")
def name(pvd):
    return pvd[0].stem


def test_no_temporary_files(output_dir):
    leftovers = [p for p in output_dir.rglob("*") if p.name.endswith((".partial", ".tmp"))]
    assert not leftovers


def test_pvd_lists_every_vtu(output_dir, pvd, name):
    _, entries = pvd
    files = [f for _, f in entries]
    expected = [f"vtk/{name}_{i:06d}.vtu" for i in range(len(entries))]
    assert files == expected
    on_disk = sorted(p.relative_to(output_dir).as_posix() for p in (output_dir / "vtk").glob("*.vtu"))
    assert on_disk == sorted(files)


def test_times_increase(pvd):
    times = np.array([t for t, _ in pvd[1]])
    assert np.all(np.isfinite(times))
    assert np.all(np.diff(times) > 0)


def test_vtu_structure(output_dir, pvd):
    field_names = None
    for _, file in pvd[1]:
        mesh = meshio.read(output_dir / file)
        n = len(mesh.points)
        assert n > 0
        assert mesh.points.shape == (n, 3)
        assert np.all(np.isfinite(mesh.points))
        assert np.all(mesh.points[:, 2] == 0.0)
        assert [block.type for block in mesh.cells] == ["vertex"]
        assert np.array_equal(mesh.cells[0].data.ravel(), np.arange(n))
        data = mesh.point_data
        # phase first: the active scalar ParaView colours by
        assert list(data)[:2] == ["phase", "kind"]
        for key in ("kind", "phase"):
            assert data[key].shape in ((n,), (n, 1))
            assert np.issubdtype(data[key].dtype, np.integer)
        assert set(np.unique(data["kind"])) <= {0, 1}
        wall = data["kind"].ravel() == 1
        assert np.all(data["phase"].ravel()[wall] == -1), "walls carry no fluid's phase"
        assert np.all(data["phase"].ravel()[~wall] >= 0)
        assert mesh.field_data["TimeValue"].shape == (1,)
        assert mesh.field_data["phase wall"][0] == -1
        for key in names_with_units(data):
            assert mesh.field_data[key][0] == 1.0, key
        for key, values in data.items():
            assert values.shape[0] == n, key
            assert np.all(np.isfinite(values)), key
            if values.ndim == 2 and values.shape[1] == 3:
                assert np.all(values[:, 2] == 0.0), key
        names = list(data)
        if field_names is None:
            field_names = names
        assert names == field_names, "every snapshot has the same arrays"


UNITS = {"phase": "1", "kind": "1", "temperature": "K", "density": "kg/m^3", "pressure": "Pa",
         "curvature": "1/m", "velocity": "m/s", "acceleration": "m/s^2", "normal": "1",
         "surface_force": "N/m^3", "raw_normal": "1", "wall_normal": "1",
         "marangoni_force": "N/m^3"}


def names_with_units(point_data):
    """The FieldData names `ARRAY [UNIT]` of the point arrays."""
    return [f"{key} [{UNITS[key]}]" for key in point_data]


def test_h5_matches_pvd(output_dir, pvd, name):
    path = output_dir / f"{name}.h5"
    assert path.is_file()
    with h5py.File(path, "r") as f:
        scene = f.attrs["scene"]
        scene = scene.decode() if isinstance(scene, bytes) else str(scene)
        assert scene.strip()
        version = f.attrs["version"]
        version = version.decode() if isinstance(version, bytes) else str(version)
        assert version.count(".") >= 2
        groups = sorted(f["snapshots"])
        assert groups == [f"{i:06d}" for i in range(len(pvd[1]))]
        for group_name, (time, file) in zip(groups, pvd[1]):
            g = f["snapshots"][group_name]
            assert float(g.attrs["time"]) == time
            position = g["position"][()]
            n = position.shape[0]
            assert position.shape == (n, 2) and position.dtype == np.float64
            for key in ("kind", "phase"):
                assert g[key].shape == (n,) and g[key].dtype == np.uint8
            mesh = meshio.read(output_dir / file)
            assert np.array_equal(mesh.points[:, :2], position)
            assert set(g) - RESERVED == set(mesh.point_data) - {"kind", "phase"}
            assert np.array_equal(mesh.point_data["kind"].ravel(), g["kind"][()])
            fluid = g["kind"][()] == 0
            assert np.array_equal(mesh.point_data["phase"].ravel()[fluid], g["phase"][()][fluid])
            for key in set(g):
                assert g[key].attrs["units"], key
            for key in set(g) - RESERVED:
                values = g[key][()]
                assert values.dtype == np.float64
                assert np.all(np.isfinite(values)), key
                vtk_values = mesh.point_data[key]
                if values.ndim == 1:
                    assert values.shape == (n,)
                    assert np.array_equal(vtk_values.ravel(), values), key
                else:
                    assert values.shape == (n, 2)
                    assert np.array_equal(vtk_values[:, :2], values), key
