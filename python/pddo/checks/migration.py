"""Thermo-capillary migration by both solvers (issue 6, spec §6.5):

    python -m pddo.checks.migration SCENE [--cells 32,64] [--spacings 1.2e-4] [--out DIR]
                                    [--tolerance 0.10] [--set KEY=VALUE]... [--quiet]

runs, at each ``--cells`` N, interThermocapillaryFoam on N cells across Lx (``pddo.openfoam``'s
case writer, ``pddo.foamrun``'s runner, ``pddo.checks.thermo``'s reader) and pddo at the matched
spacing Lx / N, and pddo alone at each extra ``--spacings`` value (the resolution study). Every
run gives U*(t*) = (u_drop . e_G) / U_r over t / t_r (spec §6.5; pddo's ``U_star`` / ``t_star``
series, OpenFOAM's alpha-weighted velocity by ``pddo.checks.thermo.migration``) and the plateau,
the mean U* over 1 <= t* <= 2 (the definition of ``pddo study``'s ``migration_plateau``). Writes
into DIR (default runs/migrationcheck-NAME) ``report.json``, ``report.md`` (plateau, run time and
steps of every run; the relative difference of the two solvers at each matched resolution) and
``migration.png`` (all the U* curves on one plot). Exit status 1 when a matched pair's plateaus
differ by more than ``--tolerance`` (relative to pddo's), 2 for a bad scene, 3 when a solver fails.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

import pddo

from ..foamrun import SolverFailure, add_processes_argument, write_and_run
from ..openfoam import FoamProblem
from .report import write_report
from .thermo import migration, plateau, read_thermocapillary


def number(kind, option: str, text: str):
    """``kind(text)``, or a ValueError that names the option."""
    try:
        return kind(text)
    except ValueError:
        raise ValueError(f"{option}: {text.strip()!r} is not a {'whole number' if kind is int else 'number'}") from None


def run_openfoam(scene, cells: int, out: Path, progress: bool, processes: int = 1) -> dict:
    problem = FoamProblem.from_scene(scene, cells)
    case = out / f"openfoam-{cells}"
    seconds, execution = write_and_run(problem, case, progress, "migrationcheck", processes)
    m = migration(read_thermocapillary(case, problem, seconds), problem)
    return {
        "solver": "openfoam",
        "cells": cells,
        "spacing": problem.spacing,
        "seconds": seconds,
        "cpu_seconds": execution,
        "t_star": m["t_star"],
        "u_star": m["u_star"],
        "plateau": m["plateau"],
        "radius": m["radius"],
        "displacement": (np.asarray(m["centroid"][-1]) - np.asarray(m["centroid"][0])).tolist(),
        "area_change": m["area_change"],
    }


def run_pddo(path: Path, overrides: list[str], spacing: float, out: Path, progress: bool) -> dict:
    scene = pddo.Scene.load(path, [*overrides, f"domain.spacing={spacing!r}"])
    started = time.perf_counter()
    result = pddo.run(scene, out=out / f"pddo-{spacing:.4g}", progress=progress)
    seconds = time.perf_counter() - started
    series = result.summary["series"]
    if "U_star" not in series:
        raise SolverFailure(f"{path}: pddo reports no U_star: the scene is not one migrating drop with Marangoni")
    return {
        "solver": "pddo",
        "spacing": spacing,
        "points": result.summary["points"]["fluid"],
        "steps": result.summary["steps"],
        "seconds": seconds,
        "t_star": series["t_star"],
        "u_star": series["U_star"],
        "plateau": plateau(series["t_star"], series["U_star"]),
    }


def label(run: dict, radius: float) -> str:
    r_dx = radius / run["spacing"]
    if run["solver"] == "openfoam":
        return f"interFoam + Marangoni, {run['cells']} cells (R/dx {r_dx:.3g})"
    return f"pddo, R/dx {r_dx:.3g}"


def plot(runs: list[dict], radius: float, out: Path) -> str:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for run in sorted(runs, key=lambda r: (r["solver"], -r["spacing"])):
        style = "--" if run["solver"] == "openfoam" else "-"
        ax.plot(run["t_star"], run["u_star"], style, label=f"{label(run, radius)}: plateau {run['plateau']:.3f}")
    ax.axvspan(1.0, 2.0, color="0.92", zorder=0)
    ax.set_xlabel("t* = t / t_r")
    ax.set_ylabel("U* = u_drop / U_r")
    ax.set_title("thermo-capillary migration (plateau: mean over the shaded 1 <= t* <= 2)", fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "migration.png", dpi=110)
    plt.close(fig)
    return "migration.png"


def markdown(report: dict) -> str:
    radius = report["radius"]
    lines = [
        f"# Thermo-capillary migration: pddo and interThermocapillaryFoam ({report['scene']})",
        "",
        "| solver | resolution | plateau U* | run time (s) | steps / points |",
        "|---|---|---|---|---|",
    ]
    for run in report["runs"]:
        size = f"{run['points']} points, {run['steps']} steps" if run["solver"] == "pddo" else f"{run['cells']}^2 cells"
        lines.append(f"| {run['solver']} | R/dx {radius / run['spacing']:.3g} | {run['plateau']:.4f} | {run['seconds']:.1f} | {size} |")
    lines += ["", "| R/dx | plateau difference (OpenFOAM vs pddo) | tolerance |", "|---|---|---|"]
    for pair in report["pairs"]:
        lines.append(f"| {radius / pair['spacing']:.3g} | {100 * pair['difference']:+.1f} % | {100 * report['tolerance']:.0f} % |")
    lines += ["", f"passed: {report['passed']}", "", "![migration](migration.png)", ""]
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pddo.checks.migration")
    parser.add_argument("scene", type=Path)
    parser.add_argument("--cells", default="32", help="comma-separated cells across Lx, run by both solvers")
    parser.add_argument("--spacings", default="", help="comma-separated extra pddo spacings (m)")
    parser.add_argument("--out", type=Path)
    parser.add_argument("--tolerance", type=float, default=0.10, help="relative plateau difference (default 0.10)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    add_processes_argument(parser)
    parser.add_argument("--quiet", action="store_true")
    args = parser.parse_args(argv)
    try:
        cells = [number(int, "--cells", c) for c in args.cells.split(",") if c.strip()]
        extra = [number(float, "--spacings", s) for s in args.spacings.split(",") if s.strip()]
        if not cells:
            raise ValueError("--cells: give at least one resolution for both solvers")
        scene = pddo.Scene.load(args.scene, args.overrides)
        problem = FoamProblem.from_scene(scene, cells[0])
        if problem.thermal is None or not problem.flow:
            raise ValueError(f"{args.scene}: the migration needs [effects.heat], [effects.flow] and [effects.marangoni]")
    except (pddo.SceneError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    out = args.out or Path("runs") / f"migrationcheck-{problem.name}"
    out.mkdir(parents=True, exist_ok=True)
    progress = not args.quiet
    width = problem.size[0]
    runs, pairs = [], []
    try:
        for n in cells:
            foam = run_openfoam(scene, n, out, progress, args.processes)
            ours = run_pddo(args.scene, args.overrides, width / n, out, progress)
            runs += [foam, ours]
            pairs.append({"cells": n, "spacing": width / n, "difference": foam["plateau"] / ours["plateau"] - 1})
        for spacing in extra:
            runs.append(run_pddo(args.scene, args.overrides, spacing, out, progress))
    except SolverFailure as e:
        print(f"error: {e}", file=sys.stderr)
        return 3
    # the equivalent radius of the exact initial area fractions of the OpenFOAM case
    radius = runs[0]["radius"]
    report = {
        "scene": problem.name,
        "radius": radius,
        "tolerance": args.tolerance,
        "pddo_threads": os.environ.get("RAYON_NUM_THREADS", str(os.cpu_count())),
        "runs": runs,
        "pairs": pairs,
        "passed": bool(pairs) and all(abs(p["difference"]) <= args.tolerance for p in pairs),
    }
    report["plots"] = [plot(runs, radius, out)]
    return write_report(out, report, markdown(report), args.quiet)


if __name__ == "__main__":
    sys.exit(main())
