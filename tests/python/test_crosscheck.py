"""`pddo crosscheck heat` end to end on the §6.4 layer at L/16: the binary validates the scene,
runs `python -m pddo.crosscheck` in the venv, which runs pddo, FiPy and scikit-fem and writes
the reports and plots; the exit status follows the tolerance."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
PDDO_BIN = Path(os.environ.get("PDDO_BIN", REPO / "target/release/pddo"))
SCENE = REPO / "cases/marangoni_layer.toml"


def crosscheck(*args):
    if not PDDO_BIN.exists():
        pytest.fail(f"pddo binary {PDDO_BIN} not built (set PDDO_BIN)")
    env = dict(os.environ, PDDO_PYTHON=sys.executable)
    return subprocess.run(
        [str(PDDO_BIN), "crosscheck", *args], capture_output=True, text=True, timeout=900, env=env
    )


def test_crosscheck_heat_end_to_end(tmp_path):
    out = tmp_path / "report"
    run = crosscheck("heat", str(SCENE), "--cells=16", "--steps-per-output=10", f"--out={out}", "--tolerance=5e-3", "--quiet")
    assert run.returncode == 0, run.stdout + run.stderr
    for name in ("report.md", "report.json", "fields.png", "profile.png"):
        assert (out / name).stat().st_size > 0, name
    report = json.loads((out / "report.json").read_text())
    assert report["passed"] and report["solvers"] == ["fipy", "skfem"]
    (res,) = report["resolutions"]
    assert res["cells"] == [16, 16]
    assert set(res["pairs"]) == {"pddo-fipy", "pddo-skfem", "fipy-skfem"}
    assert set(res["exact"]) == {"pddo", "fipy", "skfem"}
    # each solver within 2e-3 K of the series at L/16 (measured 1.1e-3, 4.6e-4, 5.1e-4)
    assert all(v["linf"] < 2e-3 for v in res["exact"].values()), res["exact"]
    assert report["worst"] == max(v["linf"] for v in [*res["pairs"].values(), *res["exact"].values()])
    assert "| 3.6000e-04 | 16x16 |" in (out / "report.md").read_text()
    assert (out / "fields.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

    # the same figures fail a tolerance below them
    strict = crosscheck("skfem", str(SCENE), "--cells=16", "--steps-per-output=10", f"--out={tmp_path / 'strict'}", "--tolerance=1e-4", "--quiet")
    assert strict.returncode == 1, strict.stderr
    assert not json.loads((tmp_path / "strict/report.json").read_text())["passed"]


def test_crosscheck_refuses_bad_input(tmp_path):
    bad = crosscheck("heat", str(REPO / "tests/scenes/bad/negative_spacing.toml"))
    assert bad.returncode == 2
    assert "domain.spacing: must be > 0" in bad.stderr
    flow = crosscheck("fipy", str(REPO / "cases/hydrostatic.toml"), f"--out={tmp_path}")
    assert flow.returncode == 2
    assert "the heat cross-check needs heat on fixed points" in flow.stderr
    key = crosscheck("heat", str(SCENE), "--set", "domain.spacing=-1")
    assert key.returncode == 2 and "domain.spacing" in key.stderr
