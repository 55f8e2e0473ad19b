"""Ctrl-C during `pddo.run`: the run ends as the CLI's SIGINT ends it (a final snapshot,
summary.json "status": "interrupted") and KeyboardInterrupt is raised within 1 s."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pddo

REPO = Path(__file__).resolve().parents[2]

# A run of about 1e5 output intervals; prints the monotonic clock when KeyboardInterrupt arrives.
CHILD = """
import sys, time
import pddo
scene = pddo.Scene.load(sys.argv[1])
scene.set("domain.spacing", 3.6e-4)
scene.set("run.end_time", 1000.0)
try:
    pddo.run(scene, out=sys.argv[2], progress=False)
except KeyboardInterrupt:
    print("KeyboardInterrupt", time.monotonic(), flush=True)
    sys.exit(130)
print("finished", flush=True)
"""


def snapshots_listed(out: Path) -> int:
    try:
        return (out / "marangoni_layer.pvd").read_text().count("<DataSet")
    except FileNotFoundError:
        return 0


def test_ctrl_c_stops_pddo_run_with_a_final_snapshot_and_raises_keyboard_interrupt(tmp_path):
    out = tmp_path / "run"
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, str(REPO / "cases/marangoni_layer.toml"), str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        started = time.monotonic()
        while snapshots_listed(out) < 2:
            assert child.poll() is None, child.communicate()
            assert time.monotonic() - started < 120, "the run wrote no second snapshot"
            time.sleep(0.02)
        sent = time.monotonic()
        os.kill(child.pid, signal.SIGINT)
        stdout, stderr = child.communicate(timeout=30)
    finally:
        if child.poll() is None:
            child.kill()
            child.communicate()
    assert child.returncode == 130, (stdout, stderr)
    word, at = stdout.split()
    assert word == "KeyboardInterrupt"
    assert float(at) - sent < 1.0, f"KeyboardInterrupt {float(at) - sent:.2f} s after SIGINT"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert 0.0 < summary["end_time"] < 1000.0
    result = pddo.open(out)
    assert result.snapshot(-1).time == summary["end_time"]
