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


RUST = REPO / "scripts/rust_import_cycles.py"
LAYERS = "scene,kernels,analysis,output,physics,solver"


def rust_check(*args):
    return subprocess.run([sys.executable, str(RUST), *map(str, args)], capture_output=True, text=True, timeout=60)


def test_the_rust_crates_have_no_import_circle_and_the_library_keeps_its_layers():
    run = rust_check("--layers", LAYERS, REPO / "crates/pddo/src")
    assert run.returncode == 0, run.stdout
    assert "no circle, layers hold" in run.stdout
    for crate in ("crates/pddo-compare/src", "src"):
        run = rust_check(REPO / crate)
        assert run.returncode == 0, run.stdout


def test_a_rust_circle_and_a_layer_break_are_found(tmp_path):
    (tmp_path / "physics").mkdir()
    (tmp_path / "lib.rs").write_text("pub mod kernels;\npub mod physics;\n")
    (tmp_path / "kernels.rs").write_text("use crate::physics::wetting::NO_COLOUR;\n")
    (tmp_path / "physics/mod.rs").write_text("pub mod surface;\npub mod wetting;\n")
    (tmp_path / "physics/surface.rs").write_text("use super::wetting::NO_COLOUR;\n")
    (tmp_path / "physics/wetting.rs").write_text("use crate::physics::surface::RELIABLE;\n")
    run = rust_check("--layers", "kernels,physics", tmp_path)
    assert run.returncode == 1
    assert "circle: physics::surface <-> physics::wetting" in run.stdout
    assert "layer: kernels uses physics::wetting" in run.stdout
