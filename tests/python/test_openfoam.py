"""The OpenFOAM interFoam cross-check (issue 6): the case generator (`pddo.openfoam`), the
committed cases of foam-cases/, real blockMesh / interFoam runs of generated cases, and
`pddo crosscheck openfoam` end to end on a coarse static drop."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import pddo
from pddo import openfoam
from pddo.openfoam import FoamProblem

REPO = Path(__file__).resolve().parents[2]
PDDO_BIN = Path(os.environ.get("PDDO_BIN", REPO / "target/release/pddo"))
FOAM_ENV = dict(os.environ, WM_PROJECT_DIR=os.environ.get("WM_PROJECT_DIR", "/usr/share/openfoam"))

TWO_FLUIDS = """
name = "periodic_band"
[domain]
size = [0.5, 0.25]
spacing = 0.03125
periodic = ["x"]
[walls.bottom]
velocity = "free-slip"
[walls.top]
velocity = [0.1, 0.0]
[[fluids]]
name = "light"
density = 1.0
viscosity = 0.1
[[fluids]]
name = "heavy"
density = 2.0
viscosity = 0.2
[[regions]]
fluid = "heavy"
rectangle = { min = [0.0, 0.0], max = [0.5, 0.1] }
[effects.flow]
[effects.gravity]
acceleration = [0.0, -1.0]
[effects.surface_tension]
coefficient = 0.05
[run]
end_time = 0.02
output_interval = 0.01
"""


def foam(case: Path, *command):
    run = subprocess.run(list(command), cwd=case, capture_output=True, text=True, env=FOAM_ENV, timeout=300)
    assert run.returncode == 0, f"{' '.join(command)} in {case}:\n{run.stdout[-3000:]}\n{run.stderr[-3000:]}"
    return run.stdout


def test_committed_cases_are_what_the_generator_writes(tmp_path, monkeypatch):
    monkeypatch.chdir(REPO)
    committed = sorted(p.name for p in (REPO / "foam-cases").iterdir() if (p / "system/controlDict").is_file())
    assert committed == ["marangoni_layer", "square_droplet", "static_drop", "thermocapillary_migration"]
    assert openfoam.main([f"cases/{name}.toml" for name in committed] + ["--out", str(tmp_path)]) == 0
    for name in committed:
        want = sorted(p.relative_to(REPO / "foam-cases" / name) for p in (REPO / "foam-cases" / name).rglob("*") if p.is_file())
        got = sorted(p.relative_to(tmp_path / name) for p in (tmp_path / name).rglob("*") if p.is_file())
        assert got == want, name
        for relative in want:
            assert (tmp_path / name / relative).read_text() == (REPO / "foam-cases" / name / relative).read_text(), (
                f"foam-cases/{name}/{relative} differs from the generator: run python -m pddo.openfoam "
                f"cases/{name}.toml"
            )


def test_case_follows_the_square_droplet_scene():
    problem = FoamProblem.from_scene(pddo.Scene.load(REPO / "cases/square_droplet.toml"))
    assert problem.cells == (80, 80) and problem.drop == "drop" and problem.outer == "outer"
    alpha = problem.alpha()
    # the 0.6 m square lies on cell faces: exact fractions, 48 x 48 full cells
    assert np.isin(alpha, [0.0, 1.0]).all() and alpha.sum() == 48 * 48
    files = openfoam.case_files(problem)
    transport = files["constant/transportProperties"]
    assert "phases (drop outer);" in transport and "sigma           1;" in transport
    # nu = mu / rho: 0.2 / 1 for the drop, 1 / 10 for the outer fluid
    assert "nu              0.2;\n    rho             1;" in transport
    assert "nu              0.1;\n    rho             10;" in transport
    control = files["system/controlDict"]
    assert "endTime         2.56;" in control and "writeInterval   0.04;" in control
    assert "pRefCell            0;" in files["system/fvSolution"]
    assert "nHat            Gauss pointLinear;" in files["system/fvSchemes"]
    assert files["0/U"].count("noSlip") == 4 and "(80 80 1)" in files["system/blockMeshDict"]


def test_circle_area_fractions_match_the_circle():
    scene = pddo.Scene.load(REPO / "cases/static_drop.toml")
    for cells in (32, 64):
        problem = FoamProblem.from_scene(scene, cells)
        area = problem.alpha().sum() * problem.spacing**2
        assert abs(area / (np.pi * 0.25**2) - 1) < 1e-4, cells
    # the cell at the centre is full, the corner empty, the cell the circle crosses at 45 degrees partial
    alpha = FoamProblem.from_scene(scene, 32).alpha().reshape(32, 32)
    assert alpha[16, 16] == 1.0 and alpha[0, 0] == 0.0 and 0 < alpha[21, 21] < 1


def slip_band() -> FoamProblem:
    text = TWO_FLUIDS.replace('velocity = "free-slip"', "velocity = { slip_length = 0.046875 }")
    return FoamProblem.from_scene(pddo.Scene.from_toml(text.replace('"periodic_band"', '"slip_band"'), "band.toml"))


def test_navier_slip_walls_become_partial_slip():
    """A slip length L is OpenFOAM's partialSlip with valueFraction (dx/2) / (L + dx/2): a face
    velocity L / (L + dx/2) of the cell's, the Navier condition on the linear profile."""
    problem = slip_band()
    assert problem.walls["bottom"] == {"slip_length": 0.046875}
    bottom = openfoam.case_files(problem)["0/U"].split("bottom")[1].split("}")[0]
    assert "type            partialSlip;" in bottom and "valueFraction   uniform 0.25;" in bottom  # dx/2 = L / 3


def test_unsupported_scenes_are_refused_with_file_and_key():
    with pytest.raises(ValueError, match=r"marangoni_layer.toml: effects.heat: interFoam cannot run it"):
        FoamProblem.from_scene(pddo.Scene.load(REPO / "cases/marangoni_layer.toml"), thermal=False)
    with pytest.raises(ValueError, match=r"hydrostatic.toml: fluids: interFoam is a two-phase solver, the scene has 1"):
        FoamProblem.from_scene(pddo.Scene.load(REPO / "cases/hydrostatic.toml"))
    with pytest.raises(ValueError, match=r"static_drop.toml: --cells: at least 4"):
        FoamProblem.from_scene(pddo.Scene.load(REPO / "cases/static_drop.toml"), 2)
    with pytest.raises(ValueError, match=r"domain.size: Ly = 0.25 m is not a whole number of cells"):
        FoamProblem.from_scene(pddo.Scene.from_toml(TWO_FLUIDS, "band.toml"), 7)


def test_generated_cases_run_in_openfoam(tmp_path):
    """A periodic box with gravity, a free-slip and a moving wall, the same with a Navier-slip
    wall, and a contact-angle wall: all mesh (checkMesh) and step in interFoam with the values
    the scene asked for."""
    band = FoamProblem.from_scene(pddo.Scene.from_toml(TWO_FLUIDS, "band.toml"))
    assert band.cells == (16, 8) and band.periodic == ["x"]
    wetting = FoamProblem.from_scene(pddo.Scene.load(REPO / "cases/wetting_60.toml", ["run.end_time=0.002", "run.output_interval=0.001"]), 20)
    assert wetting.wetting == {"theta0": 60.0, "walls": ["bottom"]}
    for problem in (band, wetting, slip_band()):
        case = tmp_path / problem.name
        openfoam.write_case(problem, case)
        foam(case, "sh", "Allrun")
        assert "Mesh OK." in foam(case, "checkMesh")
        log = (case / "log.interFoam").read_text()
        assert "\nEnd\n" in log
    assert "(0.1 0 0)" in (tmp_path / "periodic_band/0.02/U").read_text().split("top")[1].split("}")[0]
    assert "type            cyclic;" in (tmp_path / "periodic_band/0.02/U").read_text()
    assert "(0 -1 0)" in (tmp_path / "periodic_band/constant/g").read_text()
    alpha = (tmp_path / "wetting_60/0.002/alpha.liquid").read_text()
    assert "constantAlphaContactAngle" in alpha and "theta0          60;" in alpha


def test_allrun_parallel_matches_the_serial_run(tmp_path):
    """``Allrun -parallel 2`` (decomposePar into two slabs, mpirun, reconstructPar) gives the
    serial run's fields up to the linear solvers' tolerances: the static drop at 32 cells, 0.1 s."""
    from pddo.foamrun import read_case, run_case

    problem = FoamProblem.from_scene(pddo.Scene.load(REPO / "cases/static_drop.toml", ["run.end_time=0.1", "run.output_interval=0.05"]), 32)
    results = {}
    for processes in (1, 2):
        case = tmp_path / f"np{processes}"
        openfoam.write_case(problem, case)
        seconds, execution = run_case(case, problem.end_time, False, problem.solver, processes)
        results[processes] = read_case(case, problem, seconds, execution)
    assert "nProcs : 2" in (tmp_path / "np2/log.interFoam").read_text()
    assert (tmp_path / "np2/processor1/0.1").is_dir() and (tmp_path / "np2/0.1/alpha.drop").exists()
    serial, parallel = results[1], results[2]
    assert np.allclose(serial.times, parallel.times)
    assert np.abs(parallel.alpha[-1] - serial.alpha[-1]).max() < 1e-4
    speed = np.abs(serial.velocity[-1]).max()
    assert 0 < speed and np.abs(parallel.velocity[-1] - serial.velocity[-1]).max() < 0.05 * speed
    bad = subprocess.run(["sh", str(tmp_path / "np2/Allrun"), "-parallel", "two"], capture_output=True, text=True, env=FOAM_ENV)
    assert bad.returncode == 2 and "N must be a whole number >= 1, got 'two'" in bad.stderr


@pytest.mark.parametrize("module", ["openfoam", "wetting", "migration"])
def test_processes_below_one_are_refused(module, capsys):
    import importlib

    main = importlib.import_module(f"pddo.checks.{module}").main
    for bad in ("0", "-2", "two"):
        with pytest.raises(SystemExit) as exit_:
            main([str(REPO / "cases/wetting_90.toml"), f"--processes={bad}"])
        assert exit_.value.code == 2
        assert f"--processes: must be a whole number >= 1, got '{bad}'" in capsys.readouterr().err


def crosscheck(*args, timeout=1200):
    if not PDDO_BIN.exists():
        pytest.fail(f"pddo binary {PDDO_BIN} not built (set PDDO_BIN)")
    if shutil.which("interFoam") is None:
        pytest.fail("interFoam not on the PATH: scripts/setup.sh installs Debian's openfoam")
    env = dict(FOAM_ENV, PDDO_PYTHON=sys.executable)
    return subprocess.run([str(PDDO_BIN), "crosscheck", *args], capture_output=True, text=True, timeout=timeout, env=env)


def test_crosscheck_openfoam_refuses_bad_input(tmp_path):
    heat = crosscheck("openfoam", str(REPO / "cases/marangoni_layer.toml"), f"--out={tmp_path}")
    assert heat.returncode == 2 and "effects.heat: interFoam cannot run it" in heat.stderr
    bad = crosscheck("openfoam", str(REPO / "cases/static_drop.toml"), "--radius-tolerance=-1")
    assert bad.returncode == 2 and "--radius-tolerance" in bad.stderr


def test_crosscheck_openfoam_static_drop_end_to_end(tmp_path):
    """The static drop at R/dx = 8 (32 x 32 cells, 1 s): interFoam (on two MPI processes) and
    pddo through the binary.

    Figures reached (report of this run): OpenFOAM keeps the exact circle area (R = 0.24999 m),
    pddo starts from its lattice circle (208 points: R0 = 0.25357 m) and ends at 0.25329 m, so the
    radius difference (-1.3 %) is pddo's staircase start, not the flow. The jump: pddo 4.01 Pa
    (+0.3 % from sigma / R = 4 Pa), interFoam 3.51 Pa (-12 %: its CSF curvature from the sharp
    MULES alpha underestimates 1 / R, also -12 % at R/dx 16), so the late jumps differ by -12.4 %.
    The tolerances of the passing run (2 % radius, 20 % jump) sit above those figures; a strict
    run at 10 % must fail (exit 1)."""
    out = tmp_path / "report"
    common = ["openfoam", str(REPO / "cases/static_drop.toml"), "--cells=32", "--radius-tolerance=0.02"]
    run = crosscheck(*common, "--jump-tolerance=0.2", "--processes=2", f"--out={out}")
    assert run.returncode == 0, run.stdout + run.stderr
    assert "(mpirun -np 2)" in run.stderr and (out / "openfoam-32/processor1").is_dir()
    assert "crosscheck: openfoam t = 1 / 1 s" in run.stderr and "step" in run.stderr  # both solvers' progress
    for name in ("report.md", "report.json", "interface.png", "fields.png", "series.png"):
        assert (out / name).stat().st_size > 0, name
    assert (out / "interface.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (out / "openfoam-32/log.interFoam").exists() and (out / "openfoam-32/1/alpha.drop").exists()
    report = json.loads((out / "report.json").read_text())
    assert report["passed"] and report["drop"] == "drop"
    (res,) = report["resolutions"]
    assert res["cells"] == [32, 32] and len(res["series"]["time"]) == 11
    foam, particles = res["summary"]["openfoam"], res["summary"]["pddo"]
    assert abs(foam["radius"] / 0.25 - 1) < 1e-4  # MULES conserves the sub-sampled area
    assert abs(particles["initial_area"] - 208 / 32**2) < 1e-12 and abs(particles["radius_change"]) < 5e-3
    assert abs(foam["radius_change"]) < 1e-6
    assert abs(particles["late_pressure_jump"] / 4.0 - 1) < 0.02
    assert -0.16 < foam["late_pressure_jump"] / 4.0 - 1 < -0.08
    assert -0.16 < res["jump_difference"] < -0.10 and abs(res["radius_difference"]) < 0.02
    assert np.allclose(foam["centroid"], [0.5, 0.5], atol=1e-6) and np.allclose(particles["centroid"], [0.5, 0.5], atol=1e-6)
    # the interfaces lie within half a cell of each other; the flows are both spurious currents
    assert res["interface_distance"]["mean"] < 0.3 and res["interface_distance"]["max"] < 1.0
    assert res["fields"]["speed"]["linf"] < 0.02 and res["fields"]["alpha"]["l1"] < 0.03
    assert res["seconds"]["openfoam"] > 0 and res["seconds"]["pddo"] > 0
    assert "| 32x32 | 3.1250e-02 |" in (out / "report.md").read_text()
    assert "interFoam (OpenFOAM v1912, mpirun -np 2)" in (out / "report.md").read_text() and report["openfoam_processes"] == 2

    # into the same folder, shorter: the earlier time directories are not read back
    strict = crosscheck(*common, "--jump-tolerance=0.1", "--set=run.end_time=0.5", f"--out={out}", "--quiet")
    assert strict.returncode == 1, strict.stdout + strict.stderr
    report = json.loads((out / "report.json").read_text())
    assert not report["passed"] and report["resolutions"][0]["series"]["time"][-1] == 0.5


def test_foamlib_reads_back_every_generated_dictionary(tmp_path):
    """The templates of pddo.foamdicts are what foamlib (the field's parser) reads: every file of
    a generated case, with the alpha field, the patches and the controls equal to the problem's.
    (The case is written from templates, not by foamlib's writer: foamlib 1.7.10, the last for
    Debian 12's Python 3.11, writes a 3-value scalar field as `uniform (a b c)` of class
    volVectorField, and cannot write the banner that says how to regenerate a case.)"""
    from foamlib import FoamCase, FoamFile

    scene = pddo.Scene.load(REPO / "cases/static_drop.toml")
    problem = FoamProblem.from_scene(scene, cells=32)
    written = openfoam.write_case(problem, tmp_path / "case")
    for path in written:
        if path.name != "Allrun":
            assert FoamFile(path).keys(), path
    case = FoamCase(tmp_path / "case")
    alpha = case[0][f"alpha.{problem.drop}"]
    np.testing.assert_allclose(np.asarray(alpha.internal_field), problem.alpha(), rtol=0, atol=1e-12)
    assert set(alpha.boundary_field) == {"left", "right", "bottom", "top", "frontAndBack"}
    control = case.control_dict
    assert control["application"] == problem.solver
    assert float(control["endTime"]) == pytest.approx(problem.end_time)
    transport = FoamFile(tmp_path / "case/constant/transportProperties")
    assert float(transport["sigma"]) == pytest.approx(problem.sigma)
