"""The heat-conduction cross-check: pddo against FiPy and scikit-fem (and the analytic series
where one exists). ``pddo crosscheck heat|fipy|skfem SCENE`` runs this module through
``python -m pddo.checks heat|fipy|skfem``.

For each resolution (``--cells N``: dx = Lx / N) the scene is run by pddo (``pddo.run``), by the
FiPy model and by the scikit-fem model (``pddo.fipy``, ``pddo.skfem``). All three are compared at
each output time on the lattice cell centres: pddo through ``pddo.compare.interpolate``
(phase-aware MLS), scikit-fem through ``Basis.probes``; each is also compared with the analytic
series (``pddo.analytic``) where the scene has one. Time to accuracy (``pddo.accuracy``): each
solver's end-time error against wall time, against the analytic solution or a finer scikit-fem
reference (``--reference-cells``).

Outputs in ``--out``: ``report.json``, ``report.md``, ``fields.png``, ``profile.png``,
``error_vs_time.png``. Exit status: 0 when every pairwise difference and every difference from
the analytic solution at the finest resolution and the end time is within ``--tolerance`` (K)
in ``--metric``; 1 when it is not; 2 for invalid input. Details: ``docs/crosschecks.md``.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

import pddo

from .. import accuracy, compare
from ..analytic import solution as analytic_solution
from ..heat import HeatProblem
from .report import write_report

SOLVERS = {"heat": ("fipy", "skfem"), "fipy": ("fipy",), "skfem": ("skfem",)}


def _external(name: str):
    if name == "fipy":
        from .. import fipy as module
    else:
        from .. import skfem as module
    return module


def resolution(scene, steps_per_output: int, solvers, progress: bool) -> dict:
    """Run pddo and the external solvers on one scene; the comparison figures and fields."""
    problem = HeatProblem.from_scene(scene)
    exact = analytic_solution(problem)
    centres = problem.cell_centres()
    centre_phase = problem.phase_at(centres[:, 0], centres[:, 1])
    area = np.full(len(centres), problem.spacing**2)
    started = time.perf_counter()
    result = pddo.run(scene, progress=progress)
    seconds = {"pddo": time.perf_counter() - started}
    solutions = {}
    for name in solvers:
        started = time.perf_counter()
        solutions[name] = _external(name).setup(scene, steps_per_output=steps_per_output).run()
        seconds[name] = time.perf_counter() - started
    times = problem.output_times
    if len(result) != len(times):
        raise RuntimeError(f"pddo wrote {len(result)} snapshots for {len(times)} output times")
    on_centres = {name: [] for name in ("pddo", *solvers)}
    pairs = {}
    versus_exact = {}
    for i, t in enumerate(times):
        snapshot = result.snapshot(i)
        on_centres["pddo"].append(compare.interpolate(snapshot, centres, "temperature", centre_phase))
        for name, sol in solutions.items():
            on_centres[name].append(sol.at(centres, i))
        names = list(on_centres)
        for a in range(len(names)):
            for b in range(a + 1, len(names)):
                key = f"{names[a]}-{names[b]}"
                pairs.setdefault(key, []).append(compare.norms(on_centres[names[a]][-1], on_centres[names[b]][-1], area))
        if exact is not None:
            fluid = snapshot.kind == 0
            points = snapshot.position[fluid]
            versus_exact.setdefault("pddo", []).append(
                compare.norms(snapshot["temperature"][fluid], exact(points, t))
            )
            for name, sol in solutions.items():
                versus_exact.setdefault(name, []).append(compare.norms(sol.temperature[i], exact(sol.points, t)))
    return {
        "spacing": problem.spacing,
        "cells": list(problem.cells),
        "times": times.tolist(),
        "seconds": seconds,
        "pairs": pairs,
        "exact": versus_exact,
        "fields": {k: np.array(v) for k, v in on_centres.items()},
        "centres": centres,
        "problem": problem,
        "result": result,
        "solutions": solutions,
        "exact_solution": exact,
    }


def warm_up(scene, solvers) -> None:
    """Run each external solver once, untimed, with one step per output interval: the timed
    runs then exclude the imports and first-call set-up (about 0.5 s for FiPy)."""
    for name in solvers:
        _external(name).setup(scene, steps_per_output=1).run()


def final(series: list[dict], metric: str) -> float:
    """The norm at the end time."""
    return series[-1][metric]


def reference(scene_path: Path, overrides: list[str], runs: list[dict], cells: int | None, steps_per_output: int):
    """The reference of the errors: its report entry and its values at given points at the end
    time: the analytic solution when the scene has one, else a scikit-fem run at ``cells``
    cells across Lx (default twice the finest run) with ``steps_per_output`` scaled by the same
    factor over the finest (rounded up)."""
    finest = max(runs, key=lambda r: r["cells"][0])
    exact = finest["exact_solution"]
    end = finest["times"][-1]
    if exact is not None:
        entry = {"kind": "analytic", "description": exact.description, "cells": None, "steps_per_output": None, "seconds": None}
        return entry, lambda points: exact(points, end)
    from .. import skfem

    n = cells or 2 * finest["cells"][0]
    steps = steps_per_output * max(1, math.ceil(n / finest["cells"][0]))
    scene = pddo.Scene.load(scene_path, overrides)
    scene.set("domain.spacing", finest["problem"].size[0] / n)
    started = time.perf_counter()
    model = skfem.setup(scene, steps_per_output=steps)
    sol = model.run()
    entry = {
        "kind": "skfem",
        "description": f"scikit-fem at {n} cells across Lx",
        "cells": list(model.problem.cells),
        "steps_per_output": steps,
        "seconds": time.perf_counter() - started,
    }
    return entry, lambda points: sol.at(points, -1)


def errors(run: dict, values) -> dict:
    """Each solver's norms against the reference at the end time, on the lattice cell centres."""
    area = np.full(len(run["centres"]), run["problem"].spacing ** 2)
    target = values(run["centres"])
    out = {}
    for name, field in run["fields"].items():
        norms = compare.norms(field[-1], target, area)
        out[name] = {m: float(norms[m]) for m in ("l1", "l2", "linf")}
    return out


def plots(run: dict, out: Path) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    problem = run["problem"]
    nx, ny = problem.cells
    lx, ly = problem.size
    fields = {k: v[-1].reshape(ny, nx) for k, v in run["fields"].items()}
    names = list(fields)
    extent = [0, lx * 1e3, 0, ly * 1e3]
    fig, axes = plt.subplots(2, len(names), figsize=(4.2 * len(names), 7.6), squeeze=False)
    lo = min(f.min() for f in fields.values())
    hi = max(f.max() for f in fields.values())
    for ax, name in zip(axes[0], names):
        im = ax.imshow(fields[name], origin="lower", extent=extent, vmin=lo, vmax=hi, cmap="inferno")
        ax.set_title(f"{name}: T at t = {run['times'][-1]:g} s")
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)")
        fig.colorbar(im, ax=ax, label="K")
    differences = [(a, b) for i, a in enumerate(names) for b in names[i + 1 :]]
    for ax in axes[1]:
        ax.set_visible(False)
    for ax, (a, b) in zip(axes[1], differences):
        ax.set_visible(True)
        d = fields[a] - fields[b]
        m = max(abs(d).max(), 1e-300)
        im = ax.imshow(d, origin="lower", extent=extent, vmin=-m, vmax=m, cmap="RdBu_r")
        ax.set_title(f"{a} - {b}")
        ax.set_xlabel("x (mm)")
        fig.colorbar(im, ax=ax, label="K")
    fig.tight_layout()
    fig.savefig(out / "fields.png", dpi=110)
    plt.close(fig)

    y = np.linspace(0.0, ly, 241)
    line = np.column_stack([np.full_like(y, lx / 2), y])
    phase = problem.phase_at(line[:, 0], line[:, 1])
    fig, (ax, dax) = plt.subplots(1, 2, figsize=(11, 4.4))
    curves = {"pddo": compare.interpolate(run["result"].snapshot(-1), line, "temperature", phase)}
    for name, sol in run["solutions"].items():
        curves[name] = sol.at(line, -1)
    reference = None
    if run["exact_solution"] is not None:
        reference = run["exact_solution"](line, run["times"][-1])
        ax.plot(y * 1e3, reference, "k-", lw=3, alpha=0.3, label="analytic")
    for name, values in curves.items():
        ax.plot(y * 1e3, values, label=name)
        base = reference if reference is not None else curves["pddo"]
        if reference is not None or name != "pddo":
            dax.plot(y * 1e3, values - base, label=f"{name} - {'analytic' if reference is not None else 'pddo'}")
    ax.set_xlabel("y (mm) at x = Lx / 2")
    ax.set_ylabel("T (K)")
    ax.set_title(f"centre line, t = {run['times'][-1]:g} s")
    ax.legend()
    dax.set_xlabel("y (mm)")
    dax.set_ylabel("difference (K)")
    dax.legend()
    fig.tight_layout()
    fig.savefig(out / "profile.png", dpi=110)
    plt.close(fig)
    return ["fields.png", "profile.png"]


def markdown(report: dict) -> str:
    metric = report["metric"]
    lines = [
        f"# Heat cross-check: {report['scene']}",
        "",
        f"Scene `{report['source']}`, solvers pddo, {', '.join(report['solvers'])}; output times "
        f"0 to {report['end_time']:g} s. Differences in K at the end time, on the "
        "lattice cell centres (pairs) or at each solver's own points (analytic).",
        "",
    ]
    columns = list(report["resolutions"][0]["pairs"]) + [f"{k}-analytic" for k in report["resolutions"][0]["exact"]]
    for norm in ("linf", "l2"):
        lines += [f"**{norm}**", "", "| dx | cells | " + " | ".join(columns) + " |", "|---|---|" + "---|" * len(columns)]
        for r in report["resolutions"]:
            values = [r["pairs"][c][norm] for c in r["pairs"]] + [r["exact"][k][norm] for k in r["exact"]]
            lines.append(
                f"| {r['spacing']:.4e} | {r['cells'][0]}x{r['cells'][1]} | " + " | ".join(f"{v:.3e}" for v in values) + " |"
            )
        lines.append("")
    lines += ["| dx | " + " | ".join(f"{k} s" for k in report["resolutions"][0]["seconds"]) + " |",
              "|---|" + "---|" * len(report["resolutions"][0]["seconds"])]
    for r in report["resolutions"]:
        lines.append(f"| {r['spacing']:.4e} | " + " | ".join(f"{v:.2f}" for v in r["seconds"].values()) + " |")
    lines += ["", *accuracy.markdown(report["time_to_accuracy"], report["reference"])]
    verdict = "PASS" if report["passed"] else "FAIL"
    lines += [
        "",
        f"**{verdict}**: worst {metric} difference at the finest resolution and the end time "
        f"{report['worst']:.3e} K, "
        f"tolerance {report['tolerance']:g} K.",
        "",
        "![fields](fields.png)",
        "",
        "![profile](profile.png)",
        "",
        "![error against wall time](error_vs_time.png)",
        "",
    ]
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="pddo crosscheck", description=__doc__.split("\n\n")[0])
    parser.add_argument("solvers", choices=sorted(SOLVERS), help="heat = FiPy and scikit-fem")
    parser.add_argument("scene", type=Path)
    parser.add_argument("--out", type=Path, help="report directory (default runs/crosscheck-NAME)")
    parser.add_argument("--tolerance", type=float, default=1e-3, help="K (default 1e-3)")
    parser.add_argument("--metric", choices=["linf", "l2", "l1"], default="linf")
    parser.add_argument("--cells", default="", help="comma-separated cells across Lx, e.g. 16,32,64")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--steps-per-output", type=int, default=20, help="FiPy / scikit-fem steps per output interval")
    parser.add_argument(
        "--reference-cells",
        type=int,
        help="cells across Lx of the scikit-fem reference of scenes without an analytic solution (default 2x the finest)",
    )
    parser.add_argument("--quiet", action="store_true")
    args = parser.parse_args(argv)
    if not (args.tolerance > 0):
        print(f"error: --tolerance must be positive, got {args.tolerance}", file=sys.stderr)
        return 2
    try:
        base = pddo.Scene.load(args.scene, args.overrides)
        HeatProblem.from_scene(base)
        cells = [int(c) for c in args.cells.split(",") if c.strip()]
        if any(c < 4 for c in cells):
            raise ValueError(f"--cells: each entry must be at least 4, got {args.cells}")
        if args.reference_cells is not None and args.reference_cells < 4:
            raise ValueError(f"--reference-cells: must be at least 4, got {args.reference_cells}")
        scenes = []
        for n in cells or [None]:
            scene = pddo.Scene.load(args.scene, args.overrides)
            if n is not None:
                scene.set("domain.spacing", base.domain["size"][0] / n)
            # pddo's snapshots are read back from its HDF5 file; VTK files would only cost time
            scene.set("run.outputs", ["hdf5"])
            scenes.append(scene)
    except (pddo.SceneError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    solvers = SOLVERS[args.solvers]
    out = args.out or Path("runs") / f"crosscheck-{base.name}"
    out.mkdir(parents=True, exist_ok=True)
    warm_up(min(scenes, key=lambda s: s.domain["size"][0] / s.domain["spacing"]), solvers)
    runs = []
    for scene in scenes:
        if not args.quiet:
            print(f"crosscheck: {scene.name} at dx = {scene.domain['spacing']:.4e} m", file=sys.stderr)
        runs.append(resolution(scene, args.steps_per_output, solvers, progress=not args.quiet))
    finest = runs[-1]
    reference_entry, reference_values = reference(args.scene, args.overrides, runs, args.reference_cells, args.steps_per_output)
    versus_reference = [errors(r, reference_values) for r in runs]
    series = list(finest["pairs"].values()) + list(finest["exact"].values())
    worst_value = max(final(s, args.metric) for s in series)
    passed = bool(worst_value <= args.tolerance)
    report = {
        "scene": base.name,
        "source": str(args.scene),
        "overrides": args.overrides,
        "solvers": list(solvers),
        "end_time": float(finest["times"][-1]),
        "metric": args.metric,
        "tolerance": args.tolerance,
        "steps_per_output": args.steps_per_output,
        "worst": worst_value,
        "passed": passed,
        "reference": reference_entry,
        "resolutions": [
            {
                "spacing": r["spacing"],
                "cells": r["cells"],
                "seconds": r["seconds"],
                "pairs": {k: {m: final(v, m) for m in ("l1", "l2", "linf")} for k, v in r["pairs"].items()},
                "exact": {k: {m: final(v, m) for m in ("l1", "l2", "linf")} for k, v in r["exact"].items()},
                "error": e,
                "series": {"time": r["times"], "pairs": r["pairs"], "exact": r["exact"]},
            }
            for r, e in zip(runs, versus_reference)
        ],
        "time_to_accuracy": accuracy.time_to_accuracy(runs, versus_reference, solvers),
    }
    report["plots"] = [*plots(finest, out), accuracy.plot(report["time_to_accuracy"], reference_entry, out)]
    return write_report(out, report, markdown(report), args.quiet)


if __name__ == "__main__":
    sys.exit(main())
