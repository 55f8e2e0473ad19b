"""The Marangoni solver for OpenFOAM (issue 6): scripts/build_openfoam_solver.sh builds
interThermocapillaryFoam (foam-cases/solvers/, interFoam + the energy equation of spec Eq. 48 +
the Marangoni force of Eq. 83 with sigma(T) of Eq. 25), `pddo.openfoam` writes heat + Marangoni
scenes for it, and the flat interface of spec §6.4 (cases/marangoni_layer.toml) run by it gives
the traction |dsigma/dT| |grad T|. The migration of spec §6.5 runs at R/dx 8. Its smoothed CSF
curvature (`curvatureSmoothing`) serves the drop cross-check of scenes without heat too."""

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
from pddo.checks import migration, thermo
from pddo.openfoam import FoamProblem

REPO = Path(__file__).resolve().parents[2]
SOLVER = "interThermocapillaryFoam"
CACHE_BIN = REPO / ".openfoam-src/bin"
PDDO_BIN = Path(os.environ.get("PDDO_BIN", REPO / "target/release/pddo"))
FOAM_ENV = dict(
    os.environ,
    WM_PROJECT_DIR=os.environ.get("WM_PROJECT_DIR", "/usr/share/openfoam"),
    PATH=f"{os.environ.get('PATH', '')}:{CACHE_BIN}",
)

HOT_BAND = """
name = "hot_band"
[domain]
size = [1.0e-3, 1.0e-3]
spacing = 2.5e-4
[walls.left]
temperature = 280.0
[[fluids]]
name = "a"
density = 1.0
viscosity = 0.1
conductivity = 1.0e-4
heat_capacity = 1.0
[[fluids]]
name = "b"
density = 2.0
viscosity = 0.2
conductivity = 3.0e-4
heat_capacity = 4.0
[[regions]]
fluid = "b"
rectangle = { min = [0.0, 0.0], max = [1.0e-3, 0.5e-3] }
[initial]
temperature = 300.0
[effects.heat]
[effects.flow]
[effects.surface_tension]
coefficient = 0.05
%s
[run]
end_time = 0.01
output_interval = 0.01
"""


def solver_available():
    if shutil.which(SOLVER, path=FOAM_ENV["PATH"]) is None:
        pytest.fail(f"{SOLVER} is not built: scripts/build_openfoam_solver.sh (called by scripts/setup.sh)")


def run(problem: FoamProblem, case: Path) -> thermo.ThermoResult:
    solver_available()
    openfoam.write_case(problem, case)
    done = subprocess.run(["sh", str(case / "Allrun")], capture_output=True, text=True, env=FOAM_ENV, timeout=900)
    assert done.returncode == 0, done.stdout + done.stderr
    assert "\nEnd\n" in (case / f"log.{SOLVER}").read_text()
    return thermo.read_thermocapillary(case, problem)


def test_build_script_is_idempotent_and_the_solver_runs():
    """A second call of the build script (setup.sh made the first) only checks the build: it
    exits 0 in seconds and names the binary, which runs."""
    script = REPO / "scripts/build_openfoam_solver.sh"
    assert os.access(script, os.X_OK) and "build_openfoam_solver.sh" in (REPO / "scripts/setup.sh").read_text()
    done = subprocess.run([str(script)], capture_output=True, text=True, timeout=1800)
    assert done.returncode == 0, done.stdout + done.stderr
    binary = Path(done.stdout.strip().splitlines()[-1].split("done: ")[1])
    assert binary.name == SOLVER and os.access(binary, os.X_OK)
    usage = subprocess.run([str(binary), "-help"], capture_output=True, text=True, env=FOAM_ENV, timeout=60)
    assert usage.returncode == 0 and f"Usage: {SOLVER}" in usage.stdout


def test_thermal_scenes_are_written_for_the_new_solver():
    layer = FoamProblem.from_scene(pddo.Scene.load(REPO / "cases/marangoni_layer.toml"))
    assert layer.solver == SOLVER and not layer.flow and layer.cells == (64, 64)
    files = openfoam.case_files(layer)
    assert f"application     {SOLVER};" in files["system/controlDict"]
    assert f"step {SOLVER} {SOLVER}" in files["Allrun"] and "frozenFlow          yes;" in files["system/fvSolution"]
    t = files["0/T"]
    assert "internalField   uniform 289.424;" in t
    assert "bottom\n    {\n        type            fixedValue;\n        value           uniform 289.424;" in t
    assert "top\n    {\n        type            fixedValue;\n        value           uniform 290.576;" in t
    assert t.count("zeroGradient") == 2
    transport = files["constant/transportProperties"]
    assert "sigma           0.01;\ndSigmadT        -0.002;\nTSigma0         290;" in transport
    assert transport.count("    cp              5e-05;\n    kappa           1.2e-06;") == 2
    assert "div(rhoCpPhi,T) Gauss vanLeer;" in files["system/fvSchemes"]

    migration = FoamProblem.from_scene(pddo.Scene.load(REPO / "cases/thermocapillary_migration.toml"))
    files = openfoam.case_files(migration)
    assert migration.flow and "frozenFlow" not in files["system/fvSolution"]
    # per phase: alpha1 = the drop (second fluid) first
    transport = files["constant/transportProperties"]
    assert transport.index("drop\n{") < transport.index("cp              5e-05;") < transport.index("matrix\n{")
    assert "cp              0.0001;\n    kappa           2.4e-06;" in transport
    # the linear initial field at the cell centres: 290 K at the centre, 200 K/m upwards
    values = np.array(files["0/T"].split("(\n")[1].split("\n)")[0].split(), dtype=float).reshape(64, 64)
    dx = 5.76e-3 / 64
    assert np.allclose(values[:, 0], 290.0 + 200.0 * ((np.arange(64) + 0.5) * dx - 2.88e-3), atol=1e-9)
    assert np.ptp(values, axis=1).max() < 1e-9
    assert files["0/U"].count("slip;") == 2
    # the capillary limit with the largest sigma(T) over the box (cold wall: 0.01 + 0.002 * 0.576)
    assert abs(migration.largest_sigma() - 0.011152) < 1e-12


def test_unsupported_thermal_scenes_are_refused_with_file_and_key():
    no_marangoni = pddo.Scene.from_toml(
        HOT_BAND % "temperature_coefficient = -0.001\nreference_temperature = 290.0", "band.toml"
    )
    with pytest.raises(ValueError, match=r"band.toml: effects.marangoni: interThermocapillaryFoam always applies"):
        FoamProblem.from_scene(no_marangoni)
    heat_only = (HOT_BAND % "").replace("[effects.flow]\n[effects.surface_tension]\ncoefficient = 0.05\n", "")
    no_tension = pddo.Scene.from_toml(heat_only, "band.toml")
    with pytest.raises(ValueError, match=r"band.toml: effects.surface_tension: interThermocapillaryFoam needs"):
        FoamProblem.from_scene(no_tension)
    with pytest.raises(ValueError, match=r"marangoni_layer.toml: effects.heat: interFoam cannot run it"):
        FoamProblem.from_scene(pddo.Scene.load(REPO / "cases/marangoni_layer.toml"), thermal=False)


def test_heat_with_constant_sigma_conducts_across_the_phases(tmp_path):
    """Two fluids (rho cp 1 and 8, k 1e-4 and 3e-4: diffusivities 1e-4 and 3.75e-5 m^2/s, L^2 /
    alpha about the end time), a cold left wall: the energy equation runs with the per-phase
    properties and stays within the initial and wall temperatures."""
    problem = FoamProblem.from_scene(pddo.Scene.from_toml(HOT_BAND % "", "band.toml"))
    assert problem.thermal["dsigma_dT"] == 0 and problem.thermal["walls"]["left"] == 280.0
    result = run(problem, tmp_path / "band")
    t = result.temperature[-1].reshape(4, 4)
    assert 280.0 < t.min() and t.max() < 300.0 and (np.diff(t, axis=1) > 0).all()  # warmer away from the wall
    assert np.abs(result.force[-1]).max() == 0.0  # constant sigma: no Marangoni force


def layer_temperature(y, t, bottom=289.424, top=290.576, length=5.76e-3, diffusivity=9.6e-5, modes=200):
    """Spec §6.4: the conduction series from a uniform T_bottom."""
    n = np.arange(1, modes + 1)[:, None]
    dt = top - bottom
    series = (2 * dt * (-1.0) ** n / (n * np.pi) * np.sin(n * np.pi * y / length) * np.exp(-(n * np.pi) ** 2 * diffusivity * t / length**2)).sum(0)
    return bottom + dt * y / length + series


def test_marangoni_layer_traction_matches_the_surface_gradient(tmp_path):
    """Spec §6.4 at dx = 1.8e-4 m (32 x 32 cells), t = 0.1 s: the interface-averaged traction
    sum F_t A / sum |grad alpha| A is dsigma/dT (grad T)_t = -0.4 N/m^2 (towards the cold bottom)
    within 2 %, horizontal part zero; the temperature follows the conduction series."""
    problem = FoamProblem.from_scene(pddo.Scene.load(REPO / "cases/marangoni_layer.toml"), 32)
    result = run(problem, tmp_path / "layer")
    traction = thermo.marangoni_traction(result, problem)
    assert traction["time"] == pytest.approx(0.1) and traction["reference"] == pytest.approx(0.4)
    assert abs(traction["error"]) < 0.02, traction
    assert traction["traction"][1] < 0 and abs(traction["traction"][0]) < 1e-6 * 0.4
    assert traction["interface_length"] == pytest.approx(5.76e-3, rel=1e-9)  # |grad alpha| integrates to 1 per row
    # the force sits in the two columns next to the interface, tangential (vertical)
    force = result.force[-1].reshape(32, 32, 2)
    column = np.abs(force[..., 1]).max(axis=0)
    assert np.flatnonzero(column > 1e-6 * column.max()).tolist() == [15, 16]
    y = result.centres[:, 1].reshape(32, 32)[:, 0]
    analytic = layer_temperature(y, 0.1)
    assert np.abs(result.temperature[-1].reshape(32, 32) - analytic[:, None]).max() < 2e-3


def test_migration_of_both_solvers_at_r_over_dx_8(tmp_path):
    """Spec §6.5 (L = 4R) at 32 x 32 cells and R/dx 8, 0.12 s = 2 t_r, through
    ``python -m pddo.checks.migration``: the drop migrates towards the hot top and U* = u / U_r
    levels off over t* in [1, 2]. Figures of this run: plateau interFoam 0.134, pddo 0.128
    (+5.0 %; App. C of the spec, quasi-steady Stokes in the confined box: 0.153); the bracket
    0.12..0.16 holds the coarse figures and the Stokes estimate; the issue's 10 % between the
    solvers is the command's own tolerance; MULES keeps the drop area within 1e-4."""
    out = tmp_path / "report"
    status = migration.main(
        [str(REPO / "cases/thermocapillary_migration.toml"), "--cells", "32", "--out", str(out), "--quiet"]
    )
    report = json.loads((out / "report.json").read_text())
    assert status == 0 and report["passed"], report["pairs"]
    foam, ours = report["runs"]
    assert (foam["solver"], ours["solver"]) == ("openfoam", "pddo")
    assert ours["points"] == 1024 and foam["radius"] == pytest.approx(1.44e-3, rel=1e-3)
    for run in (foam, ours):
        assert 0.12 < run["plateau"] < 0.16, run
    assert abs(report["pairs"][0]["difference"]) < 0.10
    u, t = np.array(foam["u_star"]), np.array(foam["t_star"])
    assert np.ptp(u[(t >= 1) & (t <= 2)]) < 0.02  # a plateau, not a rise
    assert foam["displacement"][1] > 1e-4 and abs(foam["displacement"][0]) < 1e-6
    assert abs(foam["area_change"]) < 1e-4
    assert (out / "migration.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "plateau difference" in (out / "report.md").read_text()


def test_curvature_smoothing_writes_an_isothermal_case_and_refuses_wetting():
    drop = FoamProblem.from_scene(pddo.Scene.load(REPO / "cases/static_drop.toml"), 32, thermal=False, curvature_smoothing=8)
    assert drop.solver == SOLVER and drop.curvature_smoothing == 8
    files = openfoam.case_files(drop)
    transport = files["constant/transportProperties"]
    assert "curvatureSmoothing 8;" in transport and "dSigmadT        0;" in transport and "sigma           1;" in transport
    assert "internalField   uniform 0;" in files["0/T"] and files["0/T"].count("zeroGradient") == 4
    assert f"step {SOLVER} {SOLVER}" in files["Allrun"]
    # without smoothing the same scene stays an interFoam case
    assert FoamProblem.from_scene(pddo.Scene.load(REPO / "cases/static_drop.toml"), 32, thermal=False).solver == "interFoam"
    with pytest.raises(ValueError, match=r"wetting_90.toml: --curvature-smoothing: the smoothed curvature skips"):
        FoamProblem.from_scene(pddo.Scene.load(REPO / "cases/wetting_90.toml"), thermal=False, curvature_smoothing=4)
    with pytest.raises(ValueError, match=r"static_drop.toml: --curvature-smoothing: a whole number >= 0, got -1"):
        FoamProblem.from_scene(pddo.Scene.load(REPO / "cases/static_drop.toml"), thermal=False, curvature_smoothing=-1)


def test_crosscheck_with_smoothed_curvature_brings_the_static_drop_jumps_within_5_percent(tmp_path):
    """The static drop at R/dx = 8 (32 x 32 cells, 1 s) through `pddo crosscheck openfoam
    --curvature-smoothing 8`. Measured: interThermocapillaryFoam's late jump 3.920 Pa (-2.0 % from
    sigma / R = 4 Pa; interFoam's own curvature gives 3.514 Pa, -12.1 %, and the same solver with
    smoothing 0 reproduces it), pddo 4.013 Pa: difference -2.3 % (interFoam: -12.4 %)."""
    solver_available()
    out = tmp_path / "report"
    env = dict(FOAM_ENV, PDDO_PYTHON=sys.executable)
    command = [str(PDDO_BIN), "crosscheck", "openfoam", str(REPO / "cases/static_drop.toml"), "--cells=32"]
    command += ["--curvature-smoothing=8", "--radius-tolerance=0.02", f"--out={out}", "--quiet"]
    run = subprocess.run(command, capture_output=True, text=True, timeout=1200, env=env)
    assert run.returncode == 0, run.stdout + run.stderr
    report = json.loads((out / "report.json").read_text())
    assert report["passed"] and report["openfoam_solver"] == SOLVER and report["curvature_smoothing"] == 8
    (res,) = report["resolutions"]
    foam = res["summary"]["openfoam"]
    assert abs(foam["late_pressure_jump"] / 4.0 - 1) < 0.03 and abs(res["jump_difference"]) < 0.05
    assert (out / f"openfoam-32/log.{SOLVER}").exists()
    assert "smoothed 8 times" in (out / "report.md").read_text()
