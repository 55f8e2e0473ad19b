"""Sessile drops by pddo and interFoam (spec §6.3): contact angle, cap height and base width of
both solvers, measured the same way.

    python -m pddo.checks.wetting SCENE [--cells 50,100] [--out DIR] [--angle-tolerance 3]
                                  [--height-tolerance 0.05] [--set KEY=VALUE]... [--quiet]

``pddo crosscheck openfoam SCENE`` comes here for a scene with ``[effects.wetting]``. At each
``--cells`` N the scene is written as an interFoam case (``pddo.openfoam``) into
``OUT/openfoam-N/`` and run, and pddo runs it at dx = Lx / N into ``OUT/pddo-N/``. Both
interfaces (pddo's bond midpoints, OpenFOAM's alpha = 0.5 contour) are fitted, away from the
box sides, by the circle fit of ``crates/pddo/src/analysis/contact_angle.rs`` (``pddo.fit_circle``,
Kasa 1976); with d_c the signed distance of the centre from the resting wall, cos theta = -d_c / R, h = R + d_c,
w = 2 sqrt(R^2 - d_c^2). Equilibria come from ``pddo.equilibrium`` (the Rust damped-sinusoid fit).

Verdict at the finest resolution (exit 0, else 1): the equilibrium angles within
``--angle-tolerance`` degrees and the cap heights within ``--height-tolerance`` of each other.
Exit 2 for invalid input (``FILE: KEY: MESSAGE``), 3 when a solver fails. Outputs in DIR:
``report.json``, ``report.md``, ``wetting.png``.

Measurement, equilibrium and outputs in detail: ``docs/crosschecks.md``.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from pathlib import Path

import numpy as np

import pddo

from ..foamrun import SolverFailure, add_processes_argument, contour, pddo_interface, read_case, run_mode, write_and_run
from ..openfoam import FoamProblem
from .report import write_report

CLEARANCE = 2.0  # interface points closer than CLEARANCE dx to a side are left out (Eq. 71's d_max)
MIN_FIT_POINTS = 5
SIDES = ("bottom", "top", "left", "right")


def inside(side: str, xy, size) -> np.ndarray:
    """Distance of the points from a side of the box [0, Lx] x [0, Ly], positive inside."""
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    lx, ly = size
    return {"bottom": xy[:, 1], "top": ly - xy[:, 1], "left": xy[:, 0], "right": lx - xy[:, 0]}[side]


def resting_wall(wet, walls, size, spacing: float) -> str | None:
    """The listed wall with the most wetting-fluid points (cell centres) closer than dx to it,
    the last of equal counts as Rust's ``max_by_key``; None when no point is that close."""
    best, resting = 0, None
    for side in walls:
        count = int((inside(side, wet, size) < spacing).sum())
        if count > 0 and count >= best:
            best, resting = count, side
    return resting


NO_CONTACT = {
    "angle_deg": math.nan,
    "cap_height": math.nan,
    "base_width": math.nan,
    "centre": [math.nan, math.nan],
    "radius": math.nan,
}


def measure(points, wall: str | None, size, spacing: float) -> dict:
    """Contact angle (degrees, inside the fluid), cap height and base width of the circle fitted
    to the interface points farther than CLEARANCE dx from every side; NaN without a resting
    wall or with fewer than MIN_FIT_POINTS points."""
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    away = np.all([inside(side, points, size) > CLEARANCE * spacing for side in SIDES], axis=0)
    kept = points[away]
    fit = pddo.fit_circle(kept) if wall is not None and len(kept) >= MIN_FIT_POINTS else None
    if fit is None:
        return {**NO_CONTACT, "points": int(len(kept))}
    centre, radius = fit
    d_c = float(inside(wall, centre, size)[0])
    return {
        "angle_deg": math.degrees(math.acos(min(1.0, max(-1.0, -d_c / radius)))),
        "cap_height": radius + d_c,
        "base_width": 2.0 * math.sqrt(max(radius * radius - d_c * d_c, 0.0)),
        "centre": centre.tolist(),
        "radius": radius,
        "points": int(len(kept)),
    }


def circular_cap(area: float, angle_deg: float) -> dict:
    """The 2D circular cap of area A meeting the wall at theta (spec §6.3): R, h, w, y_c."""
    theta = math.radians(angle_deg)
    radius = math.sqrt(area / (theta - math.sin(theta) * math.cos(theta)))
    return {
        "area": area,
        "angle_deg": angle_deg,
        "radius": radius,
        "cap_height": radius * (1 - math.cos(theta)),
        "base_width": 2 * radius * math.sin(theta),
        "centre_height": -radius * math.cos(theta),
    }


def _window_values(times, values, window: tuple[float, float]) -> np.ndarray:
    t, v = np.asarray(times, dtype=float), np.asarray(values, dtype=float)
    lo, hi = window
    return v[(t >= lo - 1e-9 * abs(lo)) & (t < hi) & np.isfinite(v)]


def contour_points(lines: list[np.ndarray]) -> np.ndarray:
    """The vertices of the contour lines, the closing vertex of a closed line once."""
    kept = [line[:-1] if len(line) > 1 and np.allclose(line[0], line[-1]) else line for line in lines]
    return np.concatenate(kept) if kept else np.zeros((0, 2))


def window_range(times, values, window: tuple[float, float]) -> list[float]:
    """[min, max] of the finite values written in the window: the oscillation about the
    equilibrium."""
    v = _window_values(times, values, window)
    return [float(v.min()), float(v.max())] if len(v) else [math.nan, math.nan]


def contact_lost_at(times, angles) -> float | None:
    """The first written time from which on no circle is fitted (the drop has left the wall),
    None when the last output has one."""
    finite = np.isfinite(np.asarray(angles, dtype=float))
    if finite[-1]:
        return None
    last = np.flatnonzero(finite)
    return float(times[last[-1] + 1] if len(last) else times[0])


def figures(series: dict, end_time: float, cap: dict, seconds: float) -> dict:
    """Equilibrium (each figure's ``pddo.equilibrium``, with the range over its window) and final
    figures of a solver's series."""
    keys = ("angle_deg", "cap_height", "base_width")
    times = np.asarray(series["time"], dtype=float)
    fits = {k: pddo.equilibrium(times, np.asarray(series[k], dtype=float)) for k in keys}
    window = fits["angle_deg"]["window"] if fits["angle_deg"] else [0.25 * end_time, end_time]
    return {
        "equilibrium": {k: fits[k]["value"] if fits[k] else math.nan for k in keys},
        "equilibrium_fit": {k: fits[k] for k in keys},
        "range": {k: window_range(series["time"], series[k], window) for k in keys},
        "window": [window[0], min(window[1], end_time)],
        "final": {k: float(series[k][-1]) for k in keys},
        "contact_lost_at": contact_lost_at(series["time"], series["angle_deg"]),
        "analytic": cap,
        "seconds": seconds,
        "series": series,
    }


def run_openfoam(scene, cells: int, out: Path, progress: bool, angle: float, processes: int = 1) -> dict:
    problem = FoamProblem.from_scene(scene, cells, thermal=False)
    case = out / f"openfoam-{cells}"
    seconds, execution = write_and_run(problem, case, progress, "wettingcheck", processes)
    foam = read_case(case, problem, seconds, execution)
    series = {"time": foam.times.tolist(), "angle_deg": [], "cap_height": [], "base_width": [], "area": []}
    fits = []
    for alpha in foam.alpha:
        wall = resting_wall(foam.centres[alpha >= 0.5], problem.wetting["walls"], problem.size, problem.spacing)
        lines = contour(problem, alpha)
        fit = measure(contour_points(lines), wall, problem.size, problem.spacing)
        for key in ("angle_deg", "cap_height", "base_width"):
            series[key].append(fit[key])
        series["area"].append(float(alpha @ foam.area))
        fits.append((lines, fit))
    result = figures(series, problem.end_time, circular_cap(series["area"][0], angle), seconds)
    lines, fit = fits[-1]
    result.update(cells=list(problem.cells), execution_seconds=execution, end_fit=fit)
    return result | {"_plot": {"lines": lines, "problem": problem}}


def run_pddo(scene, cells: int, fluid: str, walls: list[str], out: Path, progress: bool, angle: float) -> dict:
    started = time.perf_counter()
    result = pddo.run(scene, out=out / f"pddo-{cells}", progress=progress)
    seconds = time.perf_counter() - started
    summary = result.summary
    if fluid not in summary["series"].get("contact_angle_deg", {}):
        raise SolverFailure(f"{scene.source}: pddo reports no contact_angle_deg.{fluid}")
    s = summary["series"]
    series = {"time": s["time"]}
    for key, name in (("angle_deg", "contact_angle_deg"), ("cap_height", "cap_height"), ("base_width", "base_width")):
        series[key] = [math.nan if v is None else float(v) for v in s[name][fluid]]
    first, last = result.snapshot(0), result.snapshot(-1)
    spacing = float(scene.domain["spacing"])
    size = tuple(float(v) for v in scene.domain["size"])
    liquid = int(((first.kind == 0) & (first.phase == 1)).sum())
    # the end-time fit again, in Python from the snapshot: the same points as the Rust measurement
    wet = last.position[(last.kind == 0) & (last.phase == 1)]
    points = pddo_interface(last, spacing)
    fit = measure(points, resting_wall(wet, walls, size, spacing), size, spacing)
    figures_ = figures(series, float(scene.run["end_time"]), circular_cap(liquid * spacing**2, angle), seconds)
    figures_.update(
        points=summary["points"]["fluid"],
        liquid_points=liquid,
        steps=summary["steps"],
        threads=os.environ.get("RAYON_NUM_THREADS", str(os.cpu_count())),
        end_fit=fit,
    )
    return figures_ | {"_plot": {"points": points}}


def resolution(path: Path, overrides: list[str], cells: int, out: Path, progress: bool, processes: int = 1) -> dict:
    scene = pddo.Scene.load(path, overrides)
    scene.set("domain.spacing", float(scene.domain["size"][0]) / cells)
    wetting = scene.effects["wetting"]
    angle = float(wetting["contact_angle"])
    foam = run_openfoam(scene, cells, out, progress, angle, processes)
    ours = run_pddo(scene, cells, wetting["fluid"], list(wetting["walls"]), out, progress, angle)
    f, p = foam["equilibrium"], ours["equilibrium"]
    return {
        "cells": foam["cells"],
        "spacing": float(scene.domain["spacing"]),
        "openfoam": foam,
        "pddo": ours,
        "angle_difference": f["angle_deg"] - p["angle_deg"],
        "height_difference": f["cap_height"] / p["cap_height"] - 1,
        "width_difference": f["base_width"] / p["base_width"] - 1,
    }


def plot(runs: list[dict], prescribed: float, out: Path) -> str:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    finest = runs[-1]
    problem = finest["openfoam"]["_plot"]["problem"]
    dx = problem.spacing
    fig, (ax, tax) = plt.subplots(1, 2, figsize=(13, 4.8), gridspec_kw={"width_ratios": [1.3, 1]})
    for k, line in enumerate(finest["openfoam"]["_plot"]["lines"]):
        ax.plot(line[:, 0], line[:, 1], "C0-", lw=1.5, label="OpenFOAM alpha = 0.5" if k == 0 else None)
    points = finest["pddo"]["_plot"]["points"]
    if len(points):
        ax.plot(points[:, 0], points[:, 1], "C3.", ms=3, label="pddo interface points")
    phi = np.linspace(0, 2 * np.pi, 400)
    for name, colour in (("openfoam", "C0"), ("pddo", "C3")):
        fit = finest[name]["end_fit"]
        if np.isfinite(fit["radius"]):
            (cx, cy), r = fit["centre"], fit["radius"]
            ax.plot(cx + r * np.cos(phi), cy + r * np.sin(phi), "--", color=colour, lw=1,
                    label=f"{name} circle: {fit['angle_deg']:.1f} deg")
    ax.axhspan(0, CLEARANCE * dx, color="0.9", zorder=0, label=f"left out (< {CLEARANCE:g} dx from a side)")
    drop = points if len(points) else np.array([[0.0, 0.0], problem.size])
    margin = 0.3 * np.ptp(drop[:, 0]) + 4 * dx
    ax.set_xlim(drop[:, 0].min() - margin, drop[:, 0].max() + margin)
    ax.set_ylim(0, min(problem.size[1], drop[:, 1].max() + margin))
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"t = {finest['openfoam']['series']['time'][-1]:g} s, {problem.cells[0]}x{problem.cells[1]} cells", fontsize=9)
    ax.legend(fontsize=7, loc="upper right")
    for run in runs:
        for name, style in (("openfoam", "--"), ("pddo", "-")):
            s = run[name]["series"]
            label = f"{name}, {run['cells'][0]} cells: {run[name]['equilibrium']['angle_deg']:.1f}"
            line = tax.plot(s["time"], s["angle_deg"], style, label=label)[0]
            if run is runs[-1]:
                tax.axvspan(*run[name]["window"], color=line.get_color(), alpha=0.12, zorder=0)
    tax.axhline(prescribed, color="k", lw=0.8, ls=":", label=f"prescribed {prescribed:g}")
    tax.set_xlabel("t (s)")
    tax.set_ylabel("contact angle (deg, inside the liquid)")
    tax.set_title("equilibrium: damped-sinusoid fit over the shaded window of each solver", fontsize=9)
    tax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "wetting.png", dpi=110)
    plt.close(fig)
    return "wetting.png"


def markdown(report: dict) -> str:
    mm = 1e3
    lines = [
        f"# Sessile drop: pddo and interFoam ({report['scene']}, prescribed {report['prescribed_angle']:g} deg)",
        "",
        f"Scene `{report['source']}`{' with ' + ', '.join(report['overrides']) if report['overrides'] else ''}, "
        f"to {report['end_time']:g} s. Equilibrium = {report['equilibrium']} (window per solver below); "
        "angle range = min..max over that window; analytic = the circular cap of the solver's discrete liquid area "
        "at the prescribed angle.",
        "",
        "| cells | solver | angle eq. (deg) | angle range | window (s) | h eq. (mm) | w eq. (mm) | angle final | h final "
        "| w final | A (mm^2) | analytic h / w (mm) | run time (s) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for run in report["resolutions"]:
        for name in ("openfoam", "pddo"):
            r = run[name]
            e, f, a = r["equilibrium"], r["final"], r["analytic"]
            low, high = r["range"]["angle_deg"]
            t0, t1 = r["window"]
            lines.append(
                f"| {run['cells'][0]}x{run['cells'][1]} | {name} | {e['angle_deg']:.2f} | {low:.1f}..{high:.1f} | {t0:g}..{t1:g} | "
                f"{mm * e['cap_height']:.3f} | {mm * e['base_width']:.3f} | {f['angle_deg']:.2f} | {mm * f['cap_height']:.3f} | {mm * f['base_width']:.3f} | "
                f"{mm**2 * a['area']:.1f} | {mm * a['cap_height']:.3f} / {mm * a['base_width']:.3f} | {r['seconds']:.1f} |"
            )
    lines += ["", "| cells | angle difference (OpenFOAM - pddo) | h difference | w difference |", "|---|---|---|---|"]
    for run in report["resolutions"]:
        lines.append(
            f"| {run['cells'][0]} | {run['angle_difference']:+.2f} deg | {100 * run['height_difference']:+.2f} % | "
            f"{100 * run['width_difference']:+.2f} % |"
        )
    for run in report["resolutions"]:
        for name in ("openfoam", "pddo"):
            lost = run[name]["contact_lost_at"]
            if lost is not None:
                lines.append(
                    f"\n{name}, {run['cells'][0]} cells: no wetting fluid within dx of the wall (no fit) "
                    f"from t = {lost:g} s on: the drop has left the wall."
                )
    finest = report["resolutions"][-1]
    p = finest["pddo"]
    verdict = "PASS" if report["passed"] else "FAIL"
    lines += [
        "",
        f"pddo: {p['points']} fluid points ({p['liquid_points']} liquid), {p['steps']} steps on {p['threads']} thread(s); "
        f"its end-time angle refitted here from the snapshot: {p['end_fit']['angle_deg']:.6f} deg (summary "
        f"{p['final']['angle_deg']:.6f}). OpenFOAM: interFoam {run_mode(report['openfoam_processes'])}, ExecutionTime {finest['openfoam']['execution_seconds']:.1f} s.",
        "",
        f"**{verdict}** at {finest['cells'][0]} cells: angle difference {finest['angle_difference']:+.2f} deg "
        f"(tolerance {report['angle_tolerance']:g}), cap height difference {100 * finest['height_difference']:+.2f} % "
        f"(tolerance {100 * report['height_tolerance']:g} %).",
        "",
        "![wetting](wetting.png)",
        "",
    ]
    return "\n".join(lines)


def validate(args) -> tuple[object, list[int]]:
    """The scene with the overrides and the resolutions; ValueError / SceneError on bad input."""
    for key in ("angle_tolerance", "height_tolerance"):
        value = getattr(args, key)
        if not (value > 0 and math.isfinite(value)):
            raise ValueError(f"--{key.replace('_', '-')}: must be a positive number, got {value}")
    scene = pddo.Scene.load(args.scene, args.overrides)
    wetting = scene.effects.get("wetting")
    if wetting is None:
        raise ValueError(f"{args.scene}: effects.wetting: the sessile-drop check needs [effects.wetting]")
    if wetting["fluid"] != scene.fluids[-1]["name"]:
        raise ValueError(
            f"{args.scene}: effects.wetting.fluid: the check measures the cap of the second fluid "
            f"({scene.fluids[-1]['name']!r}, the one the regions paint), got {wetting['fluid']!r}"
        )
    width = float(scene.domain["size"][0])
    try:
        cells = [int(c) for c in args.cells.split(",") if c.strip()]
    except ValueError:
        raise ValueError(f"--cells: {args.cells!r} is not a list of whole numbers") from None
    cells = cells or [int(round(width / float(scene.domain["spacing"])))]
    for n in cells:
        FoamProblem.from_scene(scene, n, thermal=False)
        pddo.Scene.load(args.scene, args.overrides).set("domain.spacing", width / n)
    return scene, cells


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pddo.checks.wetting", description=__doc__.split("\n\n")[0])
    parser.add_argument("scene", type=Path)
    parser.add_argument("--cells", default="", help="comma-separated cells across Lx (default Lx / spacing)")
    parser.add_argument("--out", type=Path, help="report directory (default runs/wettingcheck-NAME)")
    parser.add_argument("--angle-tolerance", type=float, default=3.0, help="degrees (default 3)")
    parser.add_argument("--height-tolerance", type=float, default=0.05, help="relative (default 0.05)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    add_processes_argument(parser)
    parser.add_argument("--quiet", action="store_true")
    args = parser.parse_args(argv)
    try:
        scene, cells = validate(args)
    except (pddo.SceneError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    out = args.out or Path("runs") / f"wettingcheck-{scene.name}"
    out.mkdir(parents=True, exist_ok=True)
    try:
        runs = [resolution(args.scene, args.overrides, n, out, not args.quiet, args.processes) for n in cells]
    except (SolverFailure, pddo.NumericalFailure) as e:
        print(f"error: {e}", file=sys.stderr)
        return 3
    finest = runs[-1]
    prescribed = float(scene.effects["wetting"]["contact_angle"])
    report = {
        "scene": scene.name,
        "source": str(args.scene),
        "overrides": args.overrides,
        "prescribed_angle": prescribed,
        "end_time": float(scene.run["end_time"]),
        "equilibrium": "m of a damped-sinusoid fit m + exp(-lambda t) (a cos wt + b sin wt) to each figure "
        "after end_time / 4 (pddo.equilibrium), else the mean over whole periods or the last quarter",
        "angle_tolerance": args.angle_tolerance,
        "height_tolerance": args.height_tolerance,
        "openfoam_processes": args.processes,
        "passed": bool(
            abs(finest["angle_difference"]) <= args.angle_tolerance and abs(finest["height_difference"]) <= args.height_tolerance
        ),
        "plots": [plot(runs, prescribed, out)],
    }
    for run in runs:
        for name in ("openfoam", "pddo"):
            del run[name]["_plot"]
    report["resolutions"] = runs
    return write_report(out, report, markdown(report), args.quiet)


if __name__ == "__main__":
    sys.exit(main())
