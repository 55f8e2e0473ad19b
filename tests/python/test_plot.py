"""`pddo run --plot` and `pddo plot RUN`: series.png with one panel per summary.json series, and
snapshot.png of the last snapshot."""

import json
import os
import subprocess
from pathlib import Path

import matplotlib.image
import pytest

from pddo.plot import series_of

REPO = Path(__file__).resolve().parents[2]
BINARY = Path(os.environ.get("PDDO_BIN", REPO / "target/release/pddo"))


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("plot") / "run"
    result = subprocess.run(
        [str(BINARY), "run", str(REPO / "cases/static_drop.toml"), "--out", str(out), "--quiet",
         "--set", "run.end_time=0.1", "--set", "run.output_interval=0.05", "--plot"],
        capture_output=True, text=True, timeout=600,
    )
    assert result.returncode == 0, result.stderr
    return out


def test_run_plot_draws_every_series_and_the_last_snapshot(run):
    summary = json.loads((run / "summary.json").read_text())
    names = series_of(summary)
    assert {"kinetic_energy", "max_density_deviation", "fluids.drop.radius", "pressure_jump.drop"} <= set(names)
    assert all(len(v) == len(summary["series"]["time"]) for v in names.values())
    for picture in ["series.png", "snapshot.png"]:
        image = matplotlib.image.imread(run / picture)
        assert image.shape[0] > 300 and image.shape[1] > 300, picture
    listed = subprocess.run(
        [str(BINARY), "plot", str(run)], capture_output=True, text=True, timeout=600,
    )
    assert listed.returncode == 0, listed.stderr
    assert f"wrote {run / 'series.png'}" in listed.stderr


def test_plot_of_a_directory_without_a_run_exits_2(tmp_path):
    result = subprocess.run([str(BINARY), "plot", str(tmp_path)], capture_output=True, text=True)
    assert result.returncode == 2
    assert "no summary.json" in result.stderr
