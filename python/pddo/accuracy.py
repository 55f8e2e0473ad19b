"""Time to accuracy of the heat cross-check: error against wall time for each solver, and the
ratio of pddo's wall time to a peer's at equal error.

Each solver gives one point per resolution: (cells, wall seconds, error at the end time against
the reference, on the lattice cell centres). ``seconds_at`` interpolates log(seconds) against
log(error) piecewise linearly along the resolutions, in the order they were run, and returns the
time at which the curve first comes down to the error. ``equal_error_ratio`` evaluates pddo and a
peer at the error both reach, the larger of their errors at the finest resolution, and gives
``pddo_seconds / peer_seconds`` there (a ratio below 1: pddo reaches that accuracy sooner), or
None with the reason when one of them does not span that error. ``plot`` draws the log-log
error against wall time (``error_vs_time.png``) and ``markdown`` the tables of ``report.md``.
"""

from __future__ import annotations

import math
from pathlib import Path


def seconds_at(points: list[dict], error: float, metric: str = "linf") -> float | None:
    """The wall time at which a solver's piecewise log-log curve first comes down to ``error``;
    ``points`` are ``{"seconds", metric}`` per resolution in run order. None if it never does,
    or if ``error`` lies above the coarsest resolution's (no run is that cheap)."""
    if not points or points[0][metric] < error:
        return None
    if points[0][metric] == error:
        return points[0]["seconds"]
    for a, b in zip(points, points[1:]):
        if b[metric] <= error < a[metric]:
            w = (math.log(error) - math.log(a[metric])) / (math.log(b[metric]) - math.log(a[metric]))
            return math.exp(math.log(a["seconds"]) + w * (math.log(b["seconds"]) - math.log(a["seconds"])))
    return None


def equal_error_ratio(pddo: list[dict], peer: list[dict], name: str, metric: str = "linf") -> dict:
    """pddo's wall time over the peer's at the error both reach (the larger finest error)."""
    entry = {"error": None, "pddo_seconds": None, "peer_seconds": None, "ratio": None, "reason": None}
    for who, points in (("pddo", pddo), (name, peer)):
        bad = [p for p in points if not (p[metric] > 0 and math.isfinite(p[metric]) and p["seconds"] > 0)]
        if bad or not points:
            entry["reason"] = f"{who}: errors and wall times must be positive and finite"
            return entry
    target = max(pddo[-1][metric], peer[-1][metric])
    entry["error"] = target
    entry["pddo_seconds"] = seconds_at(pddo, target, metric)
    entry["peer_seconds"] = seconds_at(peer, target, metric)
    missing = [
        f"{who} errors span {min(p[metric] for p in points):.3e} to {max(p[metric] for p in points):.3e} K"
        for who, points, value in (("pddo", pddo, entry["pddo_seconds"]), (name, peer, entry["peer_seconds"]))
        if value is None
    ]
    if missing:
        entry["reason"] = f"the error ranges do not overlap at {target:.3e} K: " + "; ".join(missing)
        return entry
    entry["ratio"] = entry["pddo_seconds"] / entry["peer_seconds"]
    return entry


def time_to_accuracy(runs: list[dict], errors: list[dict], solvers, metric: str = "linf") -> dict:
    """``{"metric", "solvers": {name: [{cells, seconds, linf, l2}]}, "ratios": {peer: ...}}``
    from the runs (``cells``, ``seconds``) and their errors against the reference, from the
    coarsest resolution to the finest."""
    ordered = sorted(zip(runs, errors), key=lambda pair: pair[0]["cells"][0])
    table = {
        name: [
            {"cells": r["cells"], "seconds": r["seconds"][name], "linf": e[name]["linf"], "l2": e[name]["l2"]}
            for r, e in ordered
        ]
        for name in ("pddo", *solvers)
    }
    ratios = {name: equal_error_ratio(table["pddo"], table[name], name, metric) for name in solvers}
    other = "l2" if metric == "linf" else "linf"
    return {
        "metric": metric,
        "solvers": table,
        "ratios": ratios,
        f"ratios_{other}": {name: equal_error_ratio(table["pddo"], table[name], name, other) for name in solvers},
    }


def plot(accuracy: dict, reference: dict, out: Path) -> str:
    """error_vs_time.png: log-log max error against wall time, one marker per resolution."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    metric = accuracy["metric"]
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for name, points in accuracy["solvers"].items():
        seconds = [p["seconds"] for p in points]
        values = [max(p[metric], 1e-300) for p in points]
        (line,) = ax.loglog(seconds, values, "-o", label=name)
        for p, s, v in zip(points, seconds, values):
            ax.annotate(f"{p['cells'][0]}", (s, v), textcoords="offset points", xytext=(4, 4), fontsize=8, color=line.get_color())
    for name, entry in accuracy["ratios"].items():
        if entry["ratio"] is not None:
            ax.axhline(entry["error"], color="0.6", lw=0.8, ls=":")
            ax.plot([entry["pddo_seconds"], entry["peer_seconds"]], [entry["error"]] * 2, "kx", ms=6)
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel(f"{metric} error at the end time (K)")
    ax.set_title(f"error against {reference_label(reference)}\nmarkers: resolutions, labelled by cells across Lx; x: equal error", fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "error_vs_time.png", dpi=110)
    plt.close(fig)
    return "error_vs_time.png"


def reference_label(reference: dict) -> str:
    if reference["kind"] == "analytic":
        return f"the analytic solution ({reference['description']})"
    nx, ny = reference["cells"]
    return f"scikit-fem at {nx}x{ny} cells ({reference['steps_per_output']} steps per output)"


def markdown(accuracy: dict, reference: dict) -> list[str]:
    """The time-to-accuracy section of report.md."""
    lines = [
        "## Time to accuracy",
        "",
        f"Errors at the end time on the lattice cell centres against {reference_label(reference)}; "
        "wall times of each whole run.",
        "",
        "| solver | cells | s | linf (K) | l2 (K) |",
        "|---|---|---|---|---|",
    ]
    for name, points in accuracy["solvers"].items():
        for p in points:
            lines.append(f"| {name} | {p['cells'][0]}x{p['cells'][1]} | {p['seconds']:.3f} | {p['linf']:.3e} | {p['l2']:.3e} |")
    lines += [
        "",
        f"pddo's wall time over each peer's at equal {accuracy['metric']} error (the larger of the two finest errors; "
        "log-log interpolation between resolutions):",
        "",
        "| peer | error (K) | pddo s | peer s | pddo / peer |",
        "|---|---|---|---|---|",
    ]
    for name, e in accuracy["ratios"].items():
        if e["ratio"] is None:
            error = "-" if e["error"] is None else f"{e['error']:.3e}"
            lines.append(f"| {name} | {error} | - | - | n/a: {e['reason']} |")
        else:
            lines.append(
                f"| {name} | {e['error']:.3e} | {e['pddo_seconds']:.3f} | {e['peer_seconds']:.3f} | {e['ratio']:.3f} |"
            )
    lines.append("")
    return lines


__all__ = ["equal_error_ratio", "markdown", "plot", "seconds_at", "time_to_accuracy"]
