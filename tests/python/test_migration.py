"""The U*(t*) plot and plateau table of ``pddo.migration`` on synthetic run summaries."""

import json

import pytest

from pddo import migration


def write_run(directory, t_star, u_star, wall=12.0):
    directory.mkdir()
    summary = {
        "series": {"t_star": t_star, "U_star": u_star},
        "wall_seconds": wall,
        "points": {"fluid": 4096, "wall": 804},
        "steps": 12000,
    }
    (directory / "summary.json").write_text(json.dumps(summary))
    return directory


def test_plateau_table_and_plot(tmp_path):
    t = [0.0, 0.5, 1.0, 1.5, 2.0]
    a = write_run(tmp_path / "a", t, [0.0, 0.1, 0.14, 0.15, 0.16])
    b = write_run(tmp_path / "b", t, [0.0, 0.1, 0.2, 0.2, 0.2], wall=30.0)
    runs = [migration.MigrationRun.load("a", a), migration.MigrationRun.load("b", b)]
    assert runs[0].plateau() == pytest.approx(0.15)
    assert runs[1].plateau() == pytest.approx(0.2)
    text = migration.table(runs)
    assert "| a | 4096 | 12000 | 0.1500 | 12 |" in text
    out = tmp_path / "u.png"
    assert migration.main([str(out), f"a={a}", f"b={b}"]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_run_without_migration_series_is_refused(tmp_path):
    d = tmp_path / "heat"
    d.mkdir()
    (d / "summary.json").write_text(json.dumps({"series": {"time": [0.0]}}))
    with pytest.raises(ValueError, match="no U_star"):
        migration.MigrationRun.load("heat", d)
    assert migration.main(["out.png", "no-equals-sign"]) == 2
