"""The OpenFOAM interFoam cross-check of two-fluid flow scenes: ``pddo crosscheck openfoam SCENE``
runs this module through ``python -m pddo.checks openfoam``.

For each resolution (``--cells N``: N cells across Lx for interFoam and pddo dx = Lx / N) the
scene is written as an interFoam case (``pddo.openfoam``) into ``OUT/openfoam-N/``, run there by
``pddo.foamrun`` (serially or on ``--processes`` MPI processes), read back with foamlib, and run
by pddo into ``OUT/pddo-N/``. A scene with ``[effects.wetting]`` goes to ``pddo.checks.wetting``.

Figures of the drop phase at every output time: area and equivalent radius, centroid and
velocity, the bulk pressure jump (the definition of pddo's diagnostics), and the distance of
OpenFOAM's alpha = 0.5 contour from pddo's interface points. Fields at the end time on the cell
centres through ``pddo.compare.interpolate``, with L1 / L2 / Linf of the differences.

Verdict (exit 0, else 1): at the finest resolution the equivalent radii within
``--radius-tolerance`` (default 0.5 %) and the late pressure jumps within ``--jump-tolerance``
(default 5 %) of each other. Exit 2 for invalid input (``FILE: KEY: MESSAGE``), 3 when a solver
fails. Outputs: ``report.md``, ``report.json``, ``interface.png``, ``fields.png``, ``series.png``.

Every definition in detail: ``docs/crosschecks.md``. References: spec §6.1; Deshpande, Anumolu &
Trujillo, Comput. Sci. Disc. 5 (2012) 014016; Brackbill, Kothe & Zemach (1992).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

import pddo

from .. import compare
from ..foamrun import (
    FoamResult,
    SolverFailure,
    add_processes_argument,
    contour,
    pddo_interface,
    read_case,
    run_mode,
    write_and_run,
)
from ..openfoam import FoamProblem
from . import wetting
from .report import write_report

LATE = 0.8


def bulk(centres: np.ndarray, drop: np.ndarray, problem: FoamProblem) -> tuple[np.ndarray, np.ndarray]:
    """Masks of the drop's and the outer fluid's bulk cells: no cell of the other phase and no
    wall within the horizon."""
    from scipy.spatial import cKDTree

    margin = problem.horizon * problem.spacing
    lx, ly = problem.size
    x, y = centres[:, 0], centres[:, 1]
    away = np.ones(len(centres), dtype=bool)
    if "x" not in problem.periodic:
        away &= (x > margin) & (lx - x > margin)
    if "y" not in problem.periodic:
        away &= (y > margin) & (ly - y > margin)
    masks = []
    for phase in (drop, ~drop):
        other = centres[~phase]
        if len(other) == 0:
            masks.append(phase & away)
            continue
        distance, _ = cKDTree(other).query(centres[phase])
        mask = np.zeros(len(centres), dtype=bool)
        mask[np.flatnonzero(phase)] = distance > margin
        masks.append(mask & away)
    return masks[0], masks[1]


def foam_metrics(foam: FoamResult, problem: FoamProblem, i: int) -> dict:
    """Area, radius, centroid, velocity and pressure jump of the drop at written time i."""
    alpha = foam.alpha[i]
    weight = alpha * foam.area
    area = float(weight.sum())
    inner, outer = bulk(foam.centres, alpha >= 0.5, problem)
    p = foam.pressure[i]
    jump = float(p[inner].mean() - p[outer].mean()) if inner.any() and outer.any() else float("nan")
    return {
        "area": area,
        "radius": float(np.sqrt(area / np.pi)),
        "centroid": (weight @ foam.centres / area).tolist(),
        "velocity": (weight @ foam.velocity[i] / area).tolist(),
        "pressure_jump": jump,
        "bulk_cells": [int(inner.sum()), int(outer.sum())],
    }


def pddo_metrics(result, drop: str) -> list[dict]:
    """The same figures from pddo's summary series."""
    series = result.summary["series"]
    fluid = series["fluids"][drop]
    keys = ("area", "radius", "centroid", "velocity")
    return [
        {**{k: fluid[k][i] for k in keys}, "pressure_jump": series["pressure_jump"][drop][i]}
        for i in range(len(series["time"]))
    ]






def interface_distance(lines: list[np.ndarray], points: np.ndarray, spacing: float) -> dict:
    """Mean and largest distance (in cells) from the points to the contour lines."""
    from scipy.spatial import cKDTree

    if not lines or len(points) == 0:
        return {"mean": float("nan"), "max": float("nan")}
    dense = []
    for line in lines:
        for a, b in zip(line[:-1], line[1:]):
            n = max(2, int(np.ceil(np.linalg.norm(b - a) / (0.02 * spacing))))
            dense.append(a + np.linspace(0, 1, n)[:, None] * (b - a))
    distance, _ = cKDTree(np.concatenate(dense)).query(points)
    return {"mean": float(distance.mean() / spacing), "max": float(distance.max() / spacing)}


def field_differences(foam: FoamResult, problem: FoamProblem, snapshot, inner_outer) -> tuple[dict, dict]:
    """({field: norms}, {field: (openfoam, pddo) arrays}) at the end time on the cell centres."""
    centres = foam.centres
    fluid = snapshot.kind == 0
    indicator = (snapshot.phase[fluid] == 1).astype(float)
    blind = compare.Interpolator(snapshot.position[fluid], None, snapshot.spacing).weights(centres)
    pddo_alpha = np.clip(blind.apply(indicator), 0.0, 1.0)
    on_centres = compare.interpolate(snapshot, centres)
    pddo_velocity = on_centres["velocity"]
    pddo_pressure = on_centres["pressure"]
    _, foam_outer = inner_outer
    pddo_drop = pddo_alpha >= 0.5
    _, pddo_outer = bulk(centres, pddo_drop, problem)
    foam_p = foam.pressure[-1] - foam.pressure[-1][foam_outer].mean()
    pddo_p = pddo_pressure - pddo_pressure[pddo_outer].mean()
    speed = np.linalg.norm(foam.velocity[-1], axis=1), np.linalg.norm(pddo_velocity, axis=1)
    fields = {
        "alpha": (foam.alpha[-1], pddo_alpha),
        "speed": speed,
        "pressure": (foam_p, pddo_p),
    }
    norms = {k: compare.norms(a, b, foam.area) for k, (a, b) in fields.items()}
    du = np.linalg.norm(foam.velocity[-1] - pddo_velocity, axis=1)
    norms["velocity"] = compare.norms(du, np.zeros_like(du), foam.area)
    return norms, fields


def late_mean(times, values, end_time: float) -> float:
    times = np.asarray(times)
    values = np.asarray(values, dtype=float)
    late = (times >= LATE * end_time - 1e-12) & (times > 0) & np.isfinite(values)
    return float(values[late].mean()) if late.any() else float("nan")


def resolution(scene, cells: int, out: Path, progress: bool, curvature_smoothing: int = 0, processes: int = 1) -> dict:
    """Generate, run both solvers and compare at one resolution."""
    problem = FoamProblem.from_scene(scene, cells, thermal=False, curvature_smoothing=curvature_smoothing)
    case = out / f"openfoam-{cells}"
    seconds, execution = write_and_run(problem, case, progress, processes=processes)
    foam = read_case(case, problem, seconds, execution)
    if progress:
        print(f"crosscheck: openfoam done in {seconds:.1f} s; pddo dx = {problem.spacing:.4e} m", file=sys.stderr, flush=True)
    started = time.perf_counter()
    result = pddo.run(scene, out=out / f"pddo-{cells}", progress=progress)
    pddo_seconds = time.perf_counter() - started
    foam_series = [foam_metrics(foam, problem, i) for i in range(len(foam.times))]
    pddo_series = pddo_metrics(result, problem.drop)
    if len(foam.times) != len(result.times) or not np.allclose(foam.times, result.times, atol=1e-9 * problem.end_time):
        raise SolverFailure(f"output times differ: OpenFOAM {foam.times.tolist()}, pddo {result.times.tolist()}")
    snapshot = result.snapshot(-1)
    inner_outer = bulk(foam.centres, foam.alpha[-1] >= 0.5, problem)
    norms, fields = field_differences(foam, problem, snapshot, inner_outer)
    lines = contour(problem, foam.alpha[-1])
    points = pddo_interface(snapshot, problem.spacing)
    times = foam.times.tolist()
    summary = {}
    for name, series in (("openfoam", foam_series), ("pddo", pddo_series)):
        summary[name] = {
            "radius": series[-1]["radius"],
            "area": series[-1]["area"],
            "centroid": series[-1]["centroid"],
            "velocity": series[-1]["velocity"],
            "pressure_jump": series[-1]["pressure_jump"],
            "late_pressure_jump": late_mean(times, [s["pressure_jump"] for s in series], problem.end_time),
            "initial_area": series[0]["area"],
            "radius_change": series[-1]["radius"] / series[0]["radius"] - 1,
        }
    f, p = summary["openfoam"], summary["pddo"]
    return {
        "cells": list(problem.cells),
        "spacing": problem.spacing,
        "seconds": {"openfoam": seconds, "openfoam_execution": execution, "pddo": pddo_seconds},
        "pddo_threads": os.environ.get("RAYON_NUM_THREADS", str(os.cpu_count())),
        "pddo_steps": result.summary["steps"],
        "summary": summary,
        "radius_difference": (f["radius"] - p["radius"]) / p["radius"],
        "jump_difference": (f["late_pressure_jump"] - p["late_pressure_jump"]) / p["late_pressure_jump"],
        "interface_distance": interface_distance(lines, points, problem.spacing),
        "fields": norms,
        "series": {"time": times, "openfoam": foam_series, "pddo": pddo_series},
        "_plot": {"problem": problem, "fields": fields, "lines": lines, "points": points, "initial": contour(problem, foam.alpha[0])},
    }


def plots(run: dict, sigma: float, out: Path) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = run["_plot"]
    problem = data["problem"]
    nx, ny = problem.cells
    lx, ly = problem.size
    extent = [0, lx, 0, ly]
    t = run["series"]["time"][-1]

    fig, ax = plt.subplots(figsize=(6, 6))
    for k, line in enumerate(data["initial"]):
        ax.plot(line[:, 0], line[:, 1], "k:", lw=1, label="initial alpha = 0.5" if k == 0 else None)
    for k, line in enumerate(data["lines"]):
        ax.plot(line[:, 0], line[:, 1], "C0-", lw=2, label=f"OpenFOAM alpha = 0.5, t = {t:g} s" if k == 0 else None)
    if len(data["points"]):
        ax.plot(data["points"][:, 0], data["points"][:, 1], "C3.", ms=2, label="pddo interface points")
    ax.set_aspect("equal")
    ax.set_xlim(0, lx)
    ax.set_ylim(0, ly)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    d = run["interface_distance"]
    ax.set_title(f"{nx}x{ny} cells: distance pddo-contour mean {d['mean']:.2f}, max {d['max']:.2f} cells")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "interface.png", dpi=110)
    plt.close(fig)

    fig, axes = plt.subplots(3, 3, figsize=(12.5, 11.5))
    units = {"alpha": "", "speed": "m/s", "pressure": "Pa (minus outer bulk)"}
    for row, (name, (a, b)) in zip(axes, data["fields"].items()):
        a = a.reshape(ny, nx)
        b = b.reshape(ny, nx)
        lo, hi = min(a.min(), b.min()), max(a.max(), b.max())
        for ax, values, title in ((row[0], a, "OpenFOAM"), (row[1], b, "pddo")):
            im = ax.imshow(values, origin="lower", extent=extent, vmin=lo, vmax=hi, cmap="viridis")
            ax.set_title(f"{title}: {name}")
            fig.colorbar(im, ax=ax, label=units[name])
        diff = a - b
        m = max(float(np.abs(diff).max()), 1e-300)
        im = row[2].imshow(diff, origin="lower", extent=extent, vmin=-m, vmax=m, cmap="RdBu_r")
        row[2].set_title(f"OpenFOAM - pddo: {name}")
        fig.colorbar(im, ax=row[2], label=units[name])
    fig.suptitle(f"t = {t:g} s, {nx}x{ny} cells")
    fig.tight_layout()
    fig.savefig(out / "fields.png", dpi=100)
    plt.close(fig)

    series = run["series"]
    fig, (ax, jax) = plt.subplots(1, 2, figsize=(11, 4.2))
    for name in ("openfoam", "pddo"):
        ax.plot(series["time"], [s["radius"] for s in series[name]], label=name)
        jax.plot(series["time"], [s["pressure_jump"] for s in series[name]], label=name)
    if sigma > 0:
        radius = run["summary"]["openfoam"]["radius"]
        jax.axhline(sigma / radius, color="k", ls="--", lw=1, label="sigma / R (OpenFOAM R)")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("equivalent radius (m)")
    ax.legend()
    jax.set_xlabel("t (s)")
    jax.set_ylabel("pressure jump (Pa)")
    jax.legend()
    fig.tight_layout()
    fig.savefig(out / "series.png", dpi=110)
    plt.close(fig)
    return ["interface.png", "fields.png", "series.png"]


def markdown(report: dict) -> str:
    solver = report["openfoam_solver"]
    if report["curvature_smoothing"]:
        solver += f" (CSF curvature of alpha smoothed {report['curvature_smoothing']} times)"
    lines = [
        f"# OpenFOAM cross-check: {report['scene']}",
        "",
        f"Scene `{report['source']}`{' with ' + ', '.join(report['overrides']) if report['overrides'] else ''}: "
        f"{solver} (OpenFOAM v1912, {run_mode(report['openfoam_processes'])}) and pddo to {report['end_time']:g} s. Drop = `{report['drop']}` "
        f"(alpha1); late jump = mean over t >= {LATE:g} end_time.",
        "",
        "| cells | dx (m) | R OpenFOAM (m) | R pddo (m) | R diff | jump OpenFOAM (Pa) | jump pddo (Pa) | late jump OpenFOAM | late jump pddo | jump diff | interface distance mean / max (cells) | OpenFOAM s | pddo s |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in report["resolutions"]:
        f, p = r["summary"]["openfoam"], r["summary"]["pddo"]
        d = r["interface_distance"]
        lines.append(
            f"| {r['cells'][0]}x{r['cells'][1]} | {r['spacing']:.4e} | {f['radius']:.5f} | {p['radius']:.5f} | "
            f"{100 * r['radius_difference']:+.3f} % | {f['pressure_jump']:.4f} | {p['pressure_jump']:.4f} | "
            f"{f['late_pressure_jump']:.4f} | {p['late_pressure_jump']:.4f} | {100 * r['jump_difference']:+.2f} % | "
            f"{d['mean']:.2f} / {d['max']:.2f} | {r['seconds']['openfoam']:.1f} | {r['seconds']['pddo']:.1f} |"
        )
    finest = report["resolutions"][-1]
    lines += [
        "",
        f"Run times: wall seconds at the same resolution; OpenFOAM = the whole Allrun (interFoam's own "
        f"ExecutionTime {finest['seconds']['openfoam_execution']:.1f} s at the finest), pddo on "
        f"{finest['pddo_threads']} thread(s), {finest['pddo_steps']} steps.",
        "",
        f"Fields at the end time on the cell centres ({finest['cells'][0]}x{finest['cells'][1]}), OpenFOAM - pddo:",
        "",
        "| field | L1 | L2 | Linf |",
        "|---|---|---|---|",
    ]
    for name, n in finest["fields"].items():
        lines.append(f"| {name} | {n['l1']:.3e} | {n['l2']:.3e} | {n['linf']:.3e} |")
    verdict = "PASS" if report["passed"] else "FAIL"
    lines += [
        "",
        f"**{verdict}**: radius difference {100 * finest['radius_difference']:+.3f} % "
        f"(tolerance {100 * report['radius_tolerance']:g} %), late jump difference "
        f"{100 * finest['jump_difference']:+.2f} % (tolerance {100 * report['jump_tolerance']:g} %).",
        "",
        "![interface](interface.png)",
        "",
        "![series](series.png)",
        "",
        "![fields](fields.png)",
        "",
    ]
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="pddo crosscheck openfoam", description=__doc__.split("\n\n")[0])
    parser.add_argument("scene", type=Path)
    parser.add_argument("--out", type=Path, help="report directory (default runs/crosscheck-openfoam-NAME)")
    parser.add_argument("--cells", default="", help="comma-separated cells across Lx, e.g. 40,80")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--radius-tolerance", type=float, default=0.005, help="relative (default 0.005)")
    parser.add_argument("--jump-tolerance", type=float, default=0.05, help="relative (default 0.05)")
    parser.add_argument("--angle-tolerance", type=float, default=3.0, help="wetting scenes: degrees (default 3)")
    parser.add_argument("--height-tolerance", type=float, default=0.05, help="wetting scenes: relative (default 0.05)")
    parser.add_argument(
        "--curvature-smoothing",
        type=int,
        default=0,
        help="N > 0: interThermocapillaryFoam with the CSF curvature of alpha smoothed N times (default 0: interFoam)",
    )
    add_processes_argument(parser)
    parser.add_argument("--quiet", action="store_true")
    args = parser.parse_args(argv)
    try:
        for key in ("radius_tolerance", "jump_tolerance"):
            if not (getattr(args, key) > 0):
                raise ValueError(f"--{key.replace('_', '-')}: must be positive, got {getattr(args, key)}")
        base = pddo.Scene.load(args.scene, args.overrides)
        FoamProblem.from_scene(base, thermal=False, curvature_smoothing=args.curvature_smoothing)
        cells = [int(c) for c in args.cells.split(",") if c.strip()] or [int(round(base.domain["size"][0] / base.domain["spacing"]))]
        scenes = []
        for n in cells:
            scene = pddo.Scene.load(args.scene, args.overrides)
            scene.set("domain.spacing", base.domain["size"][0] / n)
            FoamProblem.from_scene(scene, n, thermal=False, curvature_smoothing=args.curvature_smoothing)
            scenes.append((n, scene))
    except (pddo.SceneError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    out = args.out or Path("runs") / f"crosscheck-openfoam-{base.name}"
    if "wetting" in base.effects:
        forwarded = [str(args.scene), f"--out={out}", *(f"--set={s}" for s in args.overrides)]
        forwarded += [f"--angle-tolerance={args.angle_tolerance}", f"--height-tolerance={args.height_tolerance}"]
        forwarded += [f"--processes={args.processes}"]
        forwarded += [f"--cells={args.cells}"] if args.cells.strip() else []
        return wetting.main(forwarded + (["--quiet"] if args.quiet else []))
    out.mkdir(parents=True, exist_ok=True)
    runs = []
    try:
        for n, scene in scenes:
            runs.append(resolution(scene, n, out, not args.quiet, args.curvature_smoothing, args.processes))
    except (SolverFailure, pddo.NumericalFailure) as e:
        print(f"error: {e}", file=sys.stderr)
        return 3
    finest = runs[-1]
    passed = bool(
        abs(finest["radius_difference"]) <= args.radius_tolerance and abs(finest["jump_difference"]) <= args.jump_tolerance
    )
    problem = finest["_plot"]["problem"]
    report = {
        "scene": base.name,
        "source": str(args.scene),
        "overrides": args.overrides,
        "solvers": ["openfoam", "pddo"],
        "drop": problem.drop,
        "end_time": problem.end_time,
        "sigma": problem.sigma,
        "radius_tolerance": args.radius_tolerance,
        "jump_tolerance": args.jump_tolerance,
        "openfoam_solver": problem.solver,
        "curvature_smoothing": args.curvature_smoothing,
        "openfoam_processes": args.processes,
        "passed": passed,
        "resolutions": [{k: v for k, v in r.items() if k != "_plot"} for r in runs],
    }
    report["plots"] = plots(finest, problem.sigma, out)
    return write_report(out, report, markdown(report), args.quiet)


if __name__ == "__main__":
    sys.exit(main())
