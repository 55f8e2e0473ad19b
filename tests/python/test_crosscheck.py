"""`pddo crosscheck heat` end to end on the §6.4 layer at L/16: the binary validates the scene,
runs `python -m pddo.checks` in the venv, which runs pddo, FiPy and scikit-fem and writes
the reports and plots; the exit status follows the tolerance. Time to accuracy: the errors
against the analytic series (conduction bar) or a finer scikit-fem run (the inclusion), the
equal-error wall-time ratios, and on the bar at 30, 60 and 120 cells pddo's agreement with the
peers. The wall times at equal error are a benchmark (`benches/heat/run.sh`), not a test."""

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


BAR = REPO / "cases/conduction_bar.toml"
QUICK = ("--set=run.end_time=2", "--set=run.output_interval=1")


def test_time_to_accuracy_against_the_analytic_solution(tmp_path):
    """A quick conduction bar (12 and 24 cells, 2 s): the errors against the analytic series on
    the cell centres, each solver's (cells, seconds, linf) and the equal-error ratios."""
    out = tmp_path / "bar"
    run = crosscheck("heat", str(BAR), "--cells=12,24", *QUICK, f"--out={out}", "--quiet")
    assert run.returncode in (0, 1), run.stdout + run.stderr
    report = json.loads((out / "report.json").read_text())
    assert report["reference"]["kind"] == "analytic"
    assert report["reference"]["description"] == "1D series, Dirichlet-Dirichlet along x"
    assert (out / "error_vs_time.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert report["plots"] == ["fields.png", "profile.png", "error_vs_time.png"]
    accuracy = report["time_to_accuracy"]
    assert accuracy["metric"] == "linf" and set(accuracy["solvers"]) == {"pddo", "fipy", "skfem"}
    for name, points in accuracy["solvers"].items():
        assert [p["cells"] for p in points] == [[12, 2], [24, 4]], name
        for p, res in zip(points, report["resolutions"]):
            assert p["seconds"] == res["seconds"][name] and p["linf"] == res["error"][name]["linf"] > 0
            assert p["l2"] == res["error"][name]["l2"] > 0
    for res in report["resolutions"]:
        # FiPy's points are the cell centres: the same linf as at its own points
        assert res["error"]["fipy"]["linf"] == pytest.approx(res["exact"]["fipy"]["linf"], rel=1e-9)
    assert set(accuracy["ratios"]) == {"fipy", "skfem"}
    for name, entry in accuracy["ratios"].items():
        finest = max(accuracy["solvers"]["pddo"][-1]["linf"], accuracy["solvers"][name][-1]["linf"])
        assert entry["error"] == finest
        if entry["ratio"] is None:
            assert "do not overlap" in entry["reason"]
        else:
            assert entry["reason"] is None
            assert entry["ratio"] == pytest.approx(entry["pddo_seconds"] / entry["peer_seconds"])
    text = (out / "report.md").read_text()
    assert "## Time to accuracy" in text and "against the analytic solution" in text
    assert "| pddo | 24x4 |" in text and "| skfem | " in text


def test_time_to_accuracy_against_a_finer_skfem_run(tmp_path):
    """The inclusion has no analytic solution: the reference is scikit-fem at --reference-cells
    (steps per output scaled by ceil(24 / 16) = 2), or at twice the finest by default."""
    from pddo.checks.heat import main

    out = tmp_path / "inclusion"
    common = [str(REPO / "cases/conduction_inclusion.toml"), "--cells=8,16", "--set=run.end_time=0.02", "--steps-per-output=10", "--quiet"]
    assert main(["skfem", *common, "--reference-cells=24", f"--out={out}"]) in (0, 1)
    report = json.loads((out / "report.json").read_text())
    reference = report["reference"]
    assert reference["kind"] == "skfem" and reference["cells"] == [24, 24] and reference["steps_per_output"] == 20
    assert reference["seconds"] > 0
    assert set(report["time_to_accuracy"]["solvers"]) == {"pddo", "skfem"}
    assert "against scikit-fem at 24x24 cells (20 steps per output)" in (out / "report.md").read_text()
    assert (out / "error_vs_time.png").stat().st_size > 0

    default = tmp_path / "default"
    assert main(["skfem", *common, f"--out={default}"]) in (0, 1)
    assert json.loads((default / "report.json").read_text())["reference"]["cells"] == [32, 32]
    assert main(["skfem", *common, "--reference-cells=2", f"--out={default}"]) == 2


def test_equal_error_ratio_interpolates_log_time_against_log_error():
    from pddo.accuracy import equal_error_ratio, seconds_at

    pddo_points = [{"seconds": 1.0, "linf": 1e-2}, {"seconds": 4.0, "linf": 1e-3}, {"seconds": 16.0, "linf": 1e-4}]
    peer = [{"seconds": 2.0, "linf": 1e-2}, {"seconds": 8.0, "linf": 1e-3}]
    assert seconds_at(pddo_points, 1e-3) == 4.0
    assert seconds_at(pddo_points, 10**-2.5) == pytest.approx(2.0)  # half-way in log-log
    assert seconds_at(pddo_points, 1e-5) is None and seconds_at(pddo_points, 1.0) is None
    entry = equal_error_ratio(pddo_points, peer, "peer")
    assert entry["error"] == 1e-3 and entry["ratio"] == pytest.approx(0.5) and entry["reason"] is None
    # the peer is more accurate at all its resolutions than pddo at its finest: no common error
    apart = equal_error_ratio(pddo_points[:1], peer[1:], "peer")
    assert apart["ratio"] is None and "do not overlap at 1.000e-02 K" in apart["reason"]
    zero = equal_error_ratio(pddo_points, [{"seconds": 1.0, "linf": 0.0}], "peer")
    assert zero["ratio"] is None and "positive" in zero["reason"]


@pytest.fixture(scope="module")
def bar_report(tmp_path_factory):
    """`pddo crosscheck heat cases/conduction_bar.toml --cells 30,60,120` (10 s, about 20 s of
    wall time here)."""
    out = tmp_path_factory.mktemp("bar120")
    run = crosscheck("heat", str(BAR), "--cells=30,60,120", f"--out={out}", "--quiet")
    assert run.returncode in (0, 1), run.stdout + run.stderr
    return json.loads((out / "report.json").read_text())


def test_bar_pddo_is_as_close_to_each_peer_as_the_peers_are_to_each_other(bar_report):
    """At 120 cells pddo's linf difference from FiPy and from scikit-fem is at most twice
    theirs from each other."""
    pairs = bar_report["resolutions"][-1]["pairs"]
    limit = 2 * pairs["fipy-skfem"]["linf"]
    assert pairs["pddo-fipy"]["linf"] <= limit, pairs
    assert pairs["pddo-skfem"]["linf"] <= limit, pairs
