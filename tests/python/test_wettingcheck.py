"""The sessile-drop cross-check of pddo and interFoam (issue 6, spec §6.3; `pddo.checks.wetting`):
the circle fit of crates/pddo/src/analysis/contact_angle.rs through the bindings (`pddo.fit_circle`) and the angle /
height / width formulas on exact arcs, the analytic cap of spec §6.3, the input errors, short runs
of both solvers through `pddo crosscheck openfoam` (which routes wetting scenes to
`pddo.checks.wetting`), and pddo's 150 deg drop with equal densities."""

import json
import math
import subprocess
from types import SimpleNamespace

import numpy as np
import pytest
from test_openfoam import PDDO_BIN, REPO, crosscheck

import pddo
from pddo import fit_circle
from pddo.checks import wetting
from pddo.checks.wetting import circular_cap, measure, resting_wall
from pddo.foamrun import contour, pddo_interface

# the settings under which pddo runs the spec §6.3 drops at dx = 2e-3 (Navier slip on the bottom)
SLIP = ["numerics.shifting=0.1", "walls.bottom.velocity={ slip_length = 2e-3 }", 'numerics.shifting_speed="family"']
SIZE = (0.1, 0.05)
DX = 1e-3


def to_box(along, normal, wall: str) -> np.ndarray:
    """(along the wall, distance into the box) -> (x, y); along is centred on the wall's middle."""
    lx, ly = SIZE
    return np.column_stack(
        {
            "bottom": (0.5 * lx + along, normal),
            "top": (0.5 * lx + along, ly - normal),
            "left": (normal, 0.5 * ly + along),
            "right": (lx - normal, 0.5 * ly + along),
        }[wall]
    )


def cap_arc(angle_deg: float, radius: float, wall: str, n: int = 400) -> np.ndarray:
    """The part inside the box of the circle of a cap meeting ``wall`` at ``angle_deg`` (inside
    the fluid)."""
    d_c = -radius * math.cos(math.radians(angle_deg))  # signed centre distance from the wall
    phi = np.linspace(0, 2 * np.pi, n, endpoint=False)
    along, normal = radius * np.cos(phi), d_c + radius * np.sin(phi)
    return to_box(along[normal > 0], normal[normal > 0], wall)


@pytest.mark.parametrize("angle", [30.0, 90.0, 150.0])
@pytest.mark.parametrize("wall", ["bottom", "top", "left", "right"])
def test_fit_gives_angle_height_and_width_of_an_exact_arc(angle, wall):
    radius = 0.03 if angle == 30.0 else 0.012
    points = cap_arc(angle, radius, wall)
    # points within 2 dx of the wall, off the circle, are left out as in crates/pddo/src/analysis/contact_angle.rs
    stray = to_box(np.linspace(-0.02, 0.02, 30), np.full(30, 1.5 * DX), wall)
    got = measure(np.concatenate([points, stray]), wall, SIZE, DX)
    theta = math.radians(angle)
    assert got["points"] == int((wetting.inside(wall, points, SIZE) > 2 * DX).sum())
    assert abs(got["angle_deg"] - angle) < 1e-9
    assert abs(got["radius"] - radius) < 1e-9 * radius
    assert abs(got["cap_height"] - radius * (1 - math.cos(theta))) < 1e-9 * radius
    assert abs(got["base_width"] - 2 * radius * math.sin(theta)) < 1e-9 * radius


def test_degenerate_input_gives_no_fit():
    centre, radius = fit_circle([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0]])
    assert np.allclose(centre, [0.0, 0.0], atol=1e-12) and abs(radius - 1.0) < 1e-12
    assert fit_circle([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]]) is None  # collinear
    assert fit_circle([[0.0, 0.0], [1.0, 1.0]]) is None
    few = measure(cap_arc(90.0, 0.01, "bottom", n=8), "bottom", SIZE, DX)
    assert few["points"] < 5 and math.isnan(few["angle_deg"])
    assert math.isnan(measure(cap_arc(90.0, 0.01, "bottom"), None, SIZE, DX)["angle_deg"])



def former_fit_circle(points):
    """The numpy copy of crates/pddo/src/analysis/contact_angle.rs::fit_circle that the check carried until it took
    the Rust fit through the bindings, kept here as the oracle of the change."""
    points = np.asarray(points, dtype=float)
    if len(points) < 3:
        return None
    mean = points.mean(axis=0)
    d = points - mean
    rows = np.column_stack([d, np.ones(len(d))])
    normal = rows.T @ rows
    eigenvalues = np.linalg.eigvalsh(normal)
    if eigenvalues.min() <= 1e-12 * eigenvalues.max():
        return None
    a, b, c = np.linalg.solve(normal, -rows.T @ (d**2).sum(axis=1))
    centre = np.array([-0.5 * a, -0.5 * b])
    r2 = centre @ centre - c
    return (mean + centre, math.sqrt(r2)) if r2 > 0 else None


def interface_point_sets():
    """(points, resting wall): exact and noisy cap arcs on every wall, a lattice drop's interface
    midpoints (pddo's initial drop of wetting_90 at 2 dx) and the vertices of an alpha = 0.5
    contour of a cap."""
    rng = np.random.default_rng(6)
    sets = []
    for angle, radius in ((30.0, 0.03), (60.0, 0.02), (90.0, 0.012), (150.0, 0.012)):
        for wall in ("bottom", "top", "left", "right"):
            arc = cap_arc(angle, radius, wall)
            sets += [(arc, wall), (arc + rng.normal(0.0, 0.3 * DX, arc.shape), wall)]
    scene = pddo.Scene.load(REPO / "cases/wetting_90.toml", ["domain.spacing=2e-3", "run.end_time=0.02"])
    sets.append((pddo_interface(pddo.run(scene, progress=False).snapshot(0), 2e-3), "bottom"))
    x, y = np.meshgrid((np.arange(100) + 0.5) * DX, (np.arange(50) + 0.5) * DX)
    alpha = np.clip(0.5 + (0.0134 - np.hypot(x - 0.05, y + 0.004)) / (2 * DX), 0.0, 1.0)
    cells = SimpleNamespace(cells=(100, 50), spacing=DX)
    sets.append((wetting.contour_points(contour(cells, alpha.ravel())), "bottom"))
    return sets


def test_the_rust_fit_gives_the_figures_of_the_former_numpy_fit(monkeypatch):
    """pddo.fit_circle (crates/pddo/src/analysis/contact_angle.rs through the bindings) against the numpy copy it
    replaced, on the same points: centres and radii within 1e-12 of the radius, and measure's
    angle, height and width (the figures of the reports) within 1e-12 relative; the same None for
    degenerate input."""
    sets = interface_point_sets()
    assert len(sets[-2][0]) > 20 and len(sets[-1][0]) > 20
    for points, _ in sets:
        (centre, radius), (centre0, radius0) = fit_circle(points), former_fit_circle(points)
        assert isinstance(centre, np.ndarray) and centre.shape == (2,) and isinstance(radius, float)
        assert np.abs(centre - centre0).max() <= 1e-12 * radius0 and abs(radius - radius0) <= 1e-12 * radius0
    ours = [measure(points, wall, SIZE, DX) for points, wall in sets]
    monkeypatch.setattr(pddo, "fit_circle", former_fit_circle)
    theirs = [measure(points, wall, SIZE, DX) for points, wall in sets]
    for a, b in zip(ours, theirs):
        assert a["points"] == b["points"] >= 5
        for key in ("angle_deg", "cap_height", "base_width", "radius"):
            assert abs(a[key] - b[key]) <= 1e-12 * abs(b[key]), (key, a[key], b[key])
    for degenerate in ([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]], [[0.0, 0.0], [1.0, 1.0]], np.zeros((0, 2))):
        assert fit_circle(degenerate) is None and former_fit_circle(degenerate) is None


def test_fit_circle_refuses_what_is_no_list_of_points():
    with pytest.raises(ValueError, match=r"points must have shape \(N, 2\), got \[4, 3\]"):
        fit_circle(np.zeros((4, 3)))
    with pytest.raises(ValueError, match="points holds a non-finite coordinate"):
        fit_circle([[0.0, 0.0], [1.0, math.nan], [2.0, 1.0]])
    centre, radius = fit_circle([(1, 0), (0, 1), (-1, 0), (0, -1)])  # integers and tuples are converted
    assert np.allclose(centre, [0.0, 0.0], atol=1e-15) and radius == pytest.approx(1.0, abs=1e-15)

def test_resting_wall_range_and_lost_contact():
    wet = np.array([[0.05, 0.5 * DX], [0.051, 0.5 * DX], [0.5 * DX, 0.02]])
    assert resting_wall(wet, ["bottom", "left"], SIZE, DX) == "bottom"
    assert resting_wall(wet, ["top"], SIZE, DX) is None
    times = np.linspace(0, 1, 51)
    values = np.where(times >= 0.75, 2.0, 1.0)
    values[-1] = np.nan  # a failed fit is skipped
    assert wetting.window_range(times, values, (0.75, 1.0)) == [2.0, 2.0]
    angles = [90.0, math.nan, 95.0, math.nan, math.nan]
    assert wetting.contact_lost_at([0.0, 0.1, 0.2, 0.3, 0.4], angles) == 0.3
    assert wetting.contact_lost_at([0.0, 0.1], [90.0, 91.0]) is None


def test_the_equilibrium_does_not_depend_on_the_end_phase():
    """A decaying oscillation about 90 deg with interFoam's period (0.45 s), sampled every 0.02 s
    to 1 s: the fitted equilibrium (the Rust code through the bindings, as crates/pddo/src/analysis/equilibrium.rs's
    tests) is within 0.01 deg of 90 at every end phase, the last-quarter mean is not; no finite
    sample gives None and arrays of different lengths a ValueError."""
    times = np.linspace(0, 1, 51)
    worst_fit, worst_quarter = 0.0, 0.0
    for phase in np.arange(0.0, 6.0, 0.7):
        values = 90 + 8 * np.exp(-times / 2) * np.sin(2 * np.pi * times / 0.45 + phase)
        fit = pddo.equilibrium(times, values)
        assert fit["method"] == "fit" and fit["window"] == [0.25, 1.0]
        assert abs(fit["period"] - 0.45) < 0.01 and abs(fit["decay"] - 0.5) < 0.05
        worst_fit = max(worst_fit, abs(fit["value"] - 90))
        worst_quarter = max(worst_quarter, abs(values[times >= 0.75].mean() - 90))
    assert worst_fit < 0.01
    assert worst_quarter > 1.5
    assert pddo.equilibrium(times, np.full_like(times, np.nan)) is None
    with pytest.raises(ValueError, match="51 times but 50 values"):
        pddo.equilibrium(times, times[:-1])


def test_circular_cap_matches_the_table_of_spec_6_3():
    """Spec §6.3's table for the nominal A = 2.8125e-4 m^2 (R, h, w in mm)."""
    table = {60.0: (21.40, 10.70, 37.06), 90.0: (13.38, 13.38, 26.76), 150.0: (9.60, 17.92, 9.60)}
    for angle, (r, h, w) in table.items():
        cap = circular_cap(2.8125e-4, angle)
        assert (round(1e3 * cap["radius"], 2), round(1e3 * cap["cap_height"], 2), round(1e3 * cap["base_width"], 2)) == (r, h, w)
        theta = math.radians(angle)
        assert abs(cap["radius"] ** 2 * (theta - math.sin(theta) * math.cos(theta)) / 2.8125e-4 - 1) < 1e-12


def test_bad_input_names_the_key(capsys):
    assert wetting.main([str(REPO / "cases/static_drop.toml")]) == 2
    assert "static_drop.toml: effects.wetting: the sessile-drop check needs [effects.wetting]" in capsys.readouterr().err
    assert wetting.main([str(REPO / "cases/wetting_90.toml"), "--set", 'effects.wetting.fluid="gas"']) == 2
    assert "wetting_90.toml: effects.wetting.fluid: the check measures the cap of the second fluid" in capsys.readouterr().err
    assert wetting.main([str(REPO / "cases/wetting_90.toml"), "--angle-tolerance=-1"]) == 2
    assert "--angle-tolerance: must be a positive number" in capsys.readouterr().err
    assert wetting.main([str(REPO / "cases/wetting_90.toml"), "--cells=3"]) == 2
    assert "--cells: at least 4 cells across Lx" in capsys.readouterr().err
    assert wetting.main([str(REPO / "cases/wetting_90.toml"), "--cells=33"]) == 2
    assert "domain.size: Ly = 0.05 m is not a whole number of cells" in capsys.readouterr().err


def test_crosscheck_openfoam_routes_wetting_scenes_here(tmp_path):
    """`pddo crosscheck openfoam` sends a wetting scene to pddo.checks.wetting (its own input
    checks answer) and keeps the drop cross-check's errors for the others."""
    run = crosscheck("openfoam", str(REPO / "cases/wetting_90.toml"), '--set=effects.wetting.fluid="gas"', f"--out={tmp_path}")
    assert run.returncode == 2 and "effects.wetting.fluid: the check measures the cap of the second fluid" in run.stderr
    smoothed = crosscheck("openfoam", str(REPO / "cases/wetting_90.toml"), "--curvature-smoothing=2", f"--out={tmp_path}")
    assert smoothed.returncode == 2 and "--curvature-smoothing: the smoothed curvature skips" in smoothed.stderr
    negative = crosscheck("openfoam", str(REPO / "cases/wetting_90.toml"), "--angle-tolerance=-1", f"--out={tmp_path}")
    assert negative.returncode == 2 and "--angle-tolerance: must be a positive number, got -1" in negative.stderr


@pytest.fixture(scope="module")
def sessile_90_at_50_cells(tmp_path_factory):
    """wetting_90 at 50 x 25 cells (dx = 2e-3, 11 x 6.5 cells of liquid) to 1 s, about two
    periods of the drop's capillary oscillation (0.55-0.65 s), with the settings pddo needs at
    this spacing (a Navier-slip bottom, L = dx, and the spec's eta = 1 % of Eq. 34: the scene's
    0.25 %, which the dx = 1e-3 runs need, gave 103.2 deg here, -8.0 deg against interFoam),
    through `pddo crosscheck openfoam`: (the completed process, report.json, the output
    directory). 1 s, not 0.5 s: 0.5 s holds less than one of interFoam's periods, whose
    equilibrium then falls back to its last quarter (95.25 deg, +5.15 deg against pddo)."""
    out = tmp_path_factory.mktemp("sessile") / "report"
    sets = [f"--set={s}" for s in SLIP + ["numerics.density_variation=0.01", "run.end_time=1.0"]]
    tolerances = ["--angle-tolerance=3", "--height-tolerance=0.05"]
    run = crosscheck("openfoam", str(REPO / "cases/wetting_90.toml"), "--cells=50", *sets, *tolerances, f"--out={out}")
    return run, json.loads((out / "report.json").read_text()), out


def test_sessile_drop_90_of_both_solvers_at_50_cells(sessile_90_at_50_cells):
    """The cross-check's run, report and measurement. The angle oscillates in both solvers
    (interFoam 75.5..105.2 deg after 0.1 s; pddo 82.0..95.1 deg) with periods of 0.55-0.65 s
    and not the same phase; the band of the angles is the measured range plus 6 deg. pddo's
    equilibrium (the damped-sinusoid fit, RMS residual 0.07 deg) is 90.25 deg. The issue's
    figures are the next test."""
    run, report, out = sessile_90_at_50_cells
    (res,) = report["resolutions"]
    assert (report["angle_tolerance"], report["height_tolerance"]) == (3.0, 0.05)  # passed through the binary
    assert run.returncode == (0 if report["passed"] else 1), run.stdout + run.stderr
    assert report["passed"] == (abs(res["angle_difference"]) <= 3.0 and abs(res["height_difference"]) <= 0.05)
    assert "wettingcheck: openfoam 50x25 cells" in run.stderr and "step" in run.stderr  # both solvers' progress
    written = ("report.md", "report.json", "wetting.png", "openfoam-50/log.interFoam", "openfoam-50/1/alpha.liquid")
    for name in (*written, "pddo-50/summary.json"):
        assert (out / name).stat().st_size > 0, name
    assert (out / "wetting.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert res["cells"] == [50, 25] and report["prescribed_angle"] == 90.0
    foam, ours = res["openfoam"], res["pddo"]
    assert foam["series"]["time"] == pytest.approx(ours["series"]["time"], abs=1e-9) and len(ours["series"]["time"]) == 51
    # the same measurement: the Python fit of pddo's end snapshot is pddo's own (Rust) figure
    assert abs(ours["end_fit"]["angle_deg"] - ours["final"]["angle_deg"]) < 1e-6
    # discrete areas: MULES keeps the exact 22 x 13 mm of the alpha fractions; pddo has 12 x 6 points of 4 mm^2
    assert np.allclose(foam["series"]["area"], 286e-6, rtol=1e-6) and ours["liquid_points"] == 72
    assert foam["analytic"]["cap_height"] == pytest.approx(circular_cap(286e-6, 90.0)["cap_height"], rel=1e-12)
    assert ours["analytic"]["cap_height"] == pytest.approx(circular_cap(288e-6, 90.0)["cap_height"], rel=1e-12)
    for solver in (foam, ours):
        t, angle = np.array(solver["series"]["time"]), np.array(solver["series"]["angle_deg"])
        assert np.isfinite(angle).all() and np.isfinite(solver["series"]["cap_height"]).all()
        assert np.abs(angle[t >= 0.1] - 90.0).max() < 25.0, angle
    assert "| 50x25 | openfoam |" in (out / "report.md").read_text()
    # pddo's own equilibrium at this spacing: within the issue's 3 deg of the prescribed 90
    assert ours["equilibrium_fit"]["angle_deg"]["method"] == "fit"
    assert abs(ours["equilibrium"]["angle_deg"] - 90.0) < 3.0, ours["equilibrium"]


def test_sessile_drop_90_at_50_cells_meets_the_issue_figures(sessile_90_at_50_cells):
    """The issue's 3 deg and 5 % between the equilibrium angles and cap heights of the two
    solvers. Measured over 1 s: interFoam 89.67 deg (the mean over whole periods, 0.42-0.96 s:
    its series leaves an RMS residual above a tenth of its swing against the damped-sinusoid
    fit, so crates/pddo/src/analysis/equilibrium.rs falls back), pddo 90.25 deg (the fit), -0.58 deg; cap height
    -1.19 %. Over 0.5 s interFoam's last quarter gives 95.25 deg, +5.15 deg."""
    (res,) = sessile_90_at_50_cells[1]["resolutions"]
    assert abs(res["angle_difference"]) < 3.0 and abs(res["height_difference"]) < 0.05, res


def test_viscous_sessile_drop_60_of_both_solvers_at_50_cells(tmp_path):
    """wetting_60 with a liquid 16 000 times more viscous (0.5 Pa s: Ohnesorge number
    mu / sqrt(rho gamma R) about 0.6, so that the drop creeps to its cap instead of sloshing;
    the equilibrium shape of spec §6.3 does not depend on the viscosity) at 50 x 25 cells to
    1.5 s, with pddo's settings at this spacing (as above). With the scene's own liquid
    interFoam's 60 deg drop sloshes over 22-103 deg for 3 s (period about 0.75 s) and has no
    equilibrium to compare. Measured: interFoam 57.36 deg (the fit, an exponential approach,
    RMS 0.12 deg; 57.24 at 1.5 s), pddo 58.18 deg (the last quarter, 56.9-58.9 deg; 257 s at
    1 thread beside other runs); difference -0.82 deg, cap height -1.78 %, within the issue's
    3 deg and 5 %."""
    out = tmp_path / "report"
    sets = SLIP + ["numerics.density_variation=0.01", "run.end_time=1.5", "fluids.liquid.viscosity=0.5"]
    run = crosscheck(
        "openfoam", str(REPO / "cases/wetting_60.toml"), "--cells=50", *[f"--set={s}" for s in sets], f"--out={out}"
    )
    (res,) = json.loads((out / "report.json").read_text())["resolutions"]
    assert run.returncode == 0, run.stdout + run.stderr
    foam = res["openfoam"]
    t, angle = np.array(foam["series"]["time"]), np.array(foam["series"]["angle_deg"])
    # interFoam's drop creeps: its angle does not rise again over the last 0.5 s
    late = angle[t >= 1.0]
    assert np.all(np.diff(late) <= 1e-6), late
    assert foam["equilibrium_fit"]["angle_deg"]["method"] == "fit"
    assert abs(res["angle_difference"]) < 3.0 and abs(res["height_difference"]) < 0.05, res


def test_obtuse_drop_reaches_150_deg_when_the_phases_have_equal_densities(tmp_path):
    """The wetting prescription itself, apart from the density ratio: cases/wetting_150.toml at
    dx = 1e-3 with the gas as dense as the liquid (1000 kg/m^3) and both fluids at 0.5 Pa s (the
    drop creeps to its cap; spec §6.3's equilibrium shape depends on neither density nor
    viscosity), 2 s. Measured: 149.06 deg (the fit, an exponential approach), cap height
    17.93 mm against the cap's 18.07 (-0.75 %), base width 9.93 mm against 9.68 (+2.6 %,
    within half a spacing). At the scene's 1000 : 1.2 the same viscous
    drop holds 151.6 deg over 0.6-1.2 s (docs/method/wetting.md)."""
    out = tmp_path / "run"
    sets = ["fluids.gas.density=1000.0", "fluids.gas.viscosity=0.5", "fluids.liquid.viscosity=0.5", "run.end_time=2.0"]
    run = subprocess.run(
        [str(PDDO_BIN), "run", str(REPO / "cases/wetting_150.toml"), f"--out={out}", "--threads=1", "--quiet",
         *[a for s in sets for a in ("--set", s)]],
        capture_output=True, text=True, timeout=900,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    series = json.loads((out / "summary.json").read_text())["series"]
    t = np.array(series["time"])
    cap = circular_cap(22 * 13 * DX * DX, 150.0)
    angle = pddo.equilibrium(t, np.array(series["contact_angle_deg"]["liquid"], dtype=float))
    height = pddo.equilibrium(t, np.array(series["cap_height"]["liquid"], dtype=float))
    assert angle["method"] == "fit", angle
    assert abs(angle["value"] - 150.0) < 3.0, angle
    assert abs(height["value"] / cap["cap_height"] - 1) < 0.03, (height, cap)


def test_interfoam_drop_of_the_spec_liquid_at_150_deg_jumps_off_the_wall(tmp_path):
    """With the scene's own liquid (3.16e-5 Pa s, Ohnesorge number 4e-5) the 150 deg drop has
    no sessile equilibrium to measure, so issue 4's 150 deg figures need a damped drop. Released
    from the 22 x 13 mm rectangle it gives up gamma (L_lg - cos theta L_sl) = 5.6e-4 J/m of
    surface energy on its way to the 150 deg cap, 9 times the 6.1e-5 J/m that leaving the wall
    costs (a free circle of the same area), and its viscous time R^2 / nu is 3000 s. interFoam
    at the scene's spacing (100 x 50 cells) has the base shrink to nothing by 0.16 s and the
    drop off the wall from 0.28 s on; over 1 s it never returns (its centroid rises at
    14 mm/s). The equilibrium shape of spec §6.3 does not depend on the viscosity."""
    scene = pddo.Scene.load(REPO / "cases/wetting_150.toml", ["run.end_time=0.4"])
    foam = wetting.run_openfoam(scene, 100, tmp_path, False, 150.0)
    t, width = np.array(foam["series"]["time"]), np.array(foam["series"]["base_width"])
    lost = foam["contact_lost_at"]
    assert lost is not None and lost <= 0.3, foam["series"]["angle_deg"]
    assert np.nanmin(width[t < lost]) < DX, width
