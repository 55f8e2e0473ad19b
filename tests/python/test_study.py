"""`pddo study` end to end with the plots (`python -m pddo.study`), and the Pareto front."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from pddo import study

REPO = Path(__file__).resolve().parents[2]
PDDO_BIN = Path(os.environ.get("PDDO_BIN", REPO / "target/release/pddo"))
PNG = b"\x89PNG\r\n\x1a\n"


def test_study_writes_tables_and_plots(tmp_path):
    if not PDDO_BIN.exists():
        pytest.fail(f"pddo binary {PDDO_BIN} not built (set PDDO_BIN)")
    out = tmp_path / "study"
    linear = "initial.temperature={ value = 290.0, at = [0.0, 2.88e-3], gradient = [0.0, 200.0] }"
    run = subprocess.run(
        [
            str(PDDO_BIN), "study", str(REPO / "cases/marangoni_layer.toml"),
            "--param", "domain.spacing=3.6e-4,1.8e-4,9e-5",
            "--set", "run.end_time=0.0", "--set", linear,
            "--python", sys.executable, "--quiet", "--out", str(out),
        ],
        capture_output=True, text=True, timeout=600,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    result = json.loads((out / "study.json").read_text())
    assert [r["points"] for r in result["runs"]] == [256, 1024, 4096]
    assert all(r["error"] < 2e-3 for r in result["runs"])
    for name in ["error_vs_spacing.png", "error_vs_time.png", "memory_vs_points.png"]:
        assert (out / name).read_bytes()[:8] == PNG, name


def test_pareto_front_keeps_the_runs_nothing_beats():
    runs = [
        {"wall_seconds": 1.0, "error": 0.1},
        {"wall_seconds": 2.0, "error": 0.2},
        {"wall_seconds": 3.0, "error": 0.05},
        {"wall_seconds": 4.0, "error": 0.05},
    ]
    assert study.pareto_front(runs) == [runs[0], runs[2]]
    failed = {"status": "failed", "error": None}
    fine = {"status": "ok", "error": 0.01}
    assert study.ok_runs({"runs": [failed, fine, {"status": "ok", "error": 0.0}]}) == [fine]
