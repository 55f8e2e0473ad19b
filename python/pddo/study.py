"""Plots of a ``pddo study`` (``study.json``, see ``src/study.rs``): what accuracy costs.

    python -m pddo.study STUDY_DIR/study.json

writes next to it ``error_vs_spacing.png`` (log-log, with the fitted order), ``error_vs_time.png``
(error against wall time; the Pareto front joins the runs that no other run beats in both) and
``memory_vs_points.png`` (peak resident memory of each run against its fluid points).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.ticker  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402


def ok_runs(study: dict) -> list[dict]:
    """Runs that finished and have a finite positive error."""
    return [
        r
        for r in study["runs"]
        if r["status"] == "ok" and r.get("error") is not None and r["error"] > 0 and r["error"] == r["error"]
    ]


def pareto_front(runs: list[dict]) -> list[dict]:
    """Runs not beaten by another in both wall time and error, by increasing wall time."""
    front, best = [], float("inf")
    for r in sorted(runs, key=lambda r: (r["wall_seconds"], r["error"])):
        if r["error"] < best:
            front.append(r)
            best = r["error"]
    return front


def plot(path: Path) -> list[Path]:
    study = json.loads(Path(path).read_text())
    out = Path(path).parent
    metric, runs = study["metric"], ok_runs(study)
    written = []

    fig, ax = plt.subplots(figsize=(5.6, 4.0))
    ax.loglog([r["spacing"] for r in runs], [r["error"] for r in runs], "o-")
    order = study.get("order")
    ax.set_title(f"{metric}: error vs spacing" + (f" (order {order:.2f})" if order is not None else ""))
    ax.set_xlabel("spacing dx (m)")
    # ticks at the runs' spacings: a log axis over less than a decade labels its minor ticks
    # on top of each other
    spacings = sorted({r["spacing"] for r in runs})
    ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xticks(spacings, [f"{s:.3g}" for s in spacings])
    ax.set_ylabel(f"{metric} error ({study['reference']} reference)")
    fig.tight_layout()
    written.append(out / "error_vs_spacing.png")
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(5.6, 4.0))
    ax.loglog([r["wall_seconds"] for r in runs], [r["error"] for r in runs], "o", label="runs")
    front = pareto_front(runs)
    ax.loglog([r["wall_seconds"] for r in front], [r["error"] for r in front], "-", label="Pareto front")
    for r in runs:
        ax.annotate(f"{r['points']}", (r["wall_seconds"], r["error"]), fontsize=7)
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel(f"{metric} error")
    ax.set_title("the cost of accuracy (labels: fluid points)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    written.append(out / "error_vs_time.png")
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)

    measured = [r for r in study["runs"] if r.get("peak_memory_bytes")]
    fig, ax = plt.subplots(figsize=(5.6, 4.0))
    ax.loglog([r["points"] for r in measured], [r["peak_memory_bytes"] / 2**20 for r in measured], "o-")
    ax.set_xlabel("fluid points")
    ax.set_ylabel("peak resident memory (MiB)")
    ax.set_title("memory vs points")
    fig.tight_layout()
    written.append(out / "memory_vs_points.png")
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)
    return written


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print("usage: python -m pddo.study STUDY_DIR/study.json", file=sys.stderr)
        return 2
    for p in plot(Path(argv[0])):
        print(f"wrote {p}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
