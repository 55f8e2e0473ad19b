"""The package's import graph (scripts/import_cycles.py, read with ast): no circle, the checks
of pddo.checks on top of the models, writers and bindings, their shared report theirs alone; and
the script does find a circle where there is one."""

import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "scripts/import_cycles.py"


def check(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True, text=True, timeout=60)


def test_the_package_has_no_import_circle():
    run = check()
    assert run.returncode == 0, run.stderr
    assert "no circle" in run.stdout


def test_a_lazy_circle_and_a_check_imported_from_below_are_found(tmp_path):
    package = tmp_path / "pddo"
    (package / "checks").mkdir(parents=True)
    (package / "__init__.py").write_text("from ._pddo import run\n")
    (package / "writer.py").write_text("from .checks.report import write_report\n")
    (package / "checks/__init__.py").write_text("")
    (package / "checks/report.py").write_text("")
    (package / "checks/a.py").write_text("from . import b\n")
    (package / "checks/b.py").write_text("def main():\n    from .a import x\n")
    run = check(package)
    assert run.returncode == 1
    assert "circle: pddo.checks.a <-> pddo.checks.b" in run.stderr
    assert "pddo.writer imports pddo.checks.report: only pddo.checks may import the checks" in run.stderr
    assert "pddo.writer imports pddo.checks.report: the report is for the checks only" in run.stderr
