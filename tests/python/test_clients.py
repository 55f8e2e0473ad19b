"""Third-party clients open pddo's outputs: ParaView (Debian's pvpython, off-screen under
xvfb-run) reads the .pvd and the HDF5 series through its XDMF sidecar and renders the drop;
pyvista's PVDReader and vtk's vtkXMLUnstructuredGridReader read the same series; Python's csv
reads back a study with a quoted parameter value.
"""

import csv
import json
import os
import shutil
import subprocess
from pathlib import Path

import h5py
import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
BINARY = Path(os.environ.get("PDDO_BIN", REPO / "target/release/pddo"))
NAME = "static_drop"
SPACING = 1.0 / 64


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("clients") / "run"
    result = subprocess.run(
        [str(BINARY), "run", str(REPO / "cases/static_drop.toml"), "--out", str(out), "--quiet",
         "--set", f"domain.spacing={SPACING}", "--set", "run.end_time=0.2",
         "--set", "run.output_interval=0.05"],
        capture_output=True, text=True, timeout=600,
    )
    assert result.returncode == 0, result.stderr
    return out


@pytest.fixture(scope="module")
def summary(run):
    return json.loads((run / "summary.json").read_text())


@pytest.fixture(scope="module")
def paraview(run, tmp_path_factory):
    if shutil.which("pvpython") is None or shutil.which("xvfb-run") is None:
        pytest.fail("pvpython and xvfb-run are needed (scripts/setup.sh installs them)")
    render = tmp_path_factory.mktemp("render")
    png, server_log = render / "last.png", render / "xvfb.log"
    # A virtual X server that is not yet accepting connections when pvpython opens its window
    # aborts the client ("bad X server connection"); that start-up is retried, nothing else.
    for _ in range(3):
        result = subprocess.run(
            ["xvfb-run", "-a", "-e", str(server_log), "pvpython",
             str(REPO / "tests/python/pvpython_client.py"), str(run), NAME, str(png), str(SPACING)],
            capture_output=True, text=True, timeout=600,
        )
        if "bad X server connection" not in result.stderr:
            break
    log = server_log.read_text(errors="replace") if server_log.exists() else ""
    assert result.returncode == 0, result.stderr + log
    assert png.is_file()
    return json.loads(result.stdout.strip().splitlines()[-1])


def point_count(summary):
    return summary["points"]["fluid"] + summary["points"]["wall"]


def test_paraview_steps_through_the_pvd_with_its_time_values(paraview, summary):
    times = summary["series"]["time"]
    steps = paraview["pvd"]
    assert [s["time"] for s in steps] == pytest.approx(times, rel=1e-12)
    for s in steps:
        assert s["time_value"] == pytest.approx(s["time"], rel=1e-12)
        assert s["points"] == s["cells"] == point_count(summary)
        assert s["arrays"][:2] == ["phase", "kind"]
        assert set(summary["fields"]) <= set(s["arrays"])


def test_paraview_opens_the_hdf5_series_through_its_sidecar(paraview, summary):
    assert paraview["xdmf_reader"].startswith("Xdmf")
    steps = paraview["xdmf"]
    assert [s["time"] for s in steps] == pytest.approx(summary["series"]["time"], rel=1e-12)
    for s, v in zip(steps, paraview["pvd"]):
        assert s["points"] == s["cells"] == point_count(summary)
        assert set(s["arrays"]) == set(v["arrays"])


def test_the_rendered_drop_covers_its_area_fraction(paraview, run):
    with h5py.File(run / f"{NAME}.h5", "r") as f:
        last = sorted(f["snapshots"])[-1]
        kind = f["snapshots"][last]["kind"][()]
        phase = f["snapshots"][last]["phase"][()]
    area_fraction = np.count_nonzero((kind == 0) & (phase == 1)) / kind.size
    pixel_fraction = paraview["drop_pixels"] / paraview["lit_pixels"]
    assert pixel_fraction == pytest.approx(area_fraction, rel=0.10), (pixel_fraction, area_fraction)


def test_pyvista_and_vtk_read_the_series(run, summary):
    import pyvista
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

    reader = pyvista.PVDReader(str(run / f"{NAME}.pvd"))
    assert reader.time_values == pytest.approx(summary["series"]["time"], rel=1e-12)
    for t, dataset in zip(reader.time_values, reader.datasets):
        reader.set_active_time_value(t)
        mesh = reader.read()[0]
        assert mesh.n_points == point_count(summary)
        assert mesh.field_data["TimeValue"][0] == pytest.approx(t, rel=1e-12)
        assert mesh.active_scalars_name == "phase"
        vtk_reader = vtkXMLUnstructuredGridReader()
        vtk_reader.SetFileName(str(run / dataset.path))
        vtk_reader.Update()
        grid = vtk_reader.GetOutput()
        assert grid.GetNumberOfPoints() == mesh.n_points
        assert grid.GetPointData().GetScalars().GetName() == "phase"


def test_a_quoted_parameter_value_reads_back_from_the_study_csv(tmp_path):
    value = 'walls.top.velocity="free-slip"'
    result = subprocess.run(
        [str(BINARY), "study", str(REPO / "cases/static_drop.toml"), "--param",
         f'{value},"no-slip"', "--set", "run.end_time=0.0", "--set", "domain.spacing=3.125e-2",
         "--metric", "radius", "--threads", "1", "--quiet", "--out", str(tmp_path / "study")],
        capture_output=True, text=True, timeout=600,
    )
    with open(tmp_path / "study" / "study.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [r["set"] for r in rows] == [value, 'walls.top.velocity="no-slip"'], result.stderr


def test_a_vtu_is_at_most_35_percent_of_its_uncompressed_size(run):
    import meshio

    for vtu in sorted((run / "vtk").glob("*.vtu"))[1:]:
        mesh = meshio.read(vtu)
        n = len(mesh.points)
        # what inline base64 without compression holds: points, connectivity, offsets and types,
        # then every point array
        raw = n * (3 * 8 + 8 + 8 + 1) + sum(a.nbytes for a in mesh.point_data.values())
        assert vtu.stat().st_size <= 0.35 * raw * 4 / 3, (vtu.stat().st_size, raw * 4 / 3)
