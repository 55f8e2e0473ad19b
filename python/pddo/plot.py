"""Pictures of a pddo run (what ``pddo plot RUN`` and ``pddo run --plot`` call):

    python -m pddo.plot RUN_DIR

writes into RUN_DIR ``series.png`` (every diagnostic series of ``summary.json`` against time,
one panel each; a per-fluid series such as ``fluids.drop.radius`` has its own panel) and
``snapshot.png`` (the last snapshot: the points coloured by phase, the walls grey, the velocity
as arrows). Prints the panel titles, one per line.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

#: At most this many velocity arrows in ``snapshot.png``.
MAX_ARROWS = 600


def series_of(summary: dict) -> dict[str, list[float]]:
    """Every numeric series of summary.json's ``series`` by dotted name (NaN for null)."""
    out: dict[str, list[float]] = {}

    def walk(name: str, value) -> None:
        if isinstance(value, dict):
            for key, inner in value.items():
                walk(f"{name}.{key}", inner)
        elif isinstance(value, list) and value and all(v is None or isinstance(v, (int, float)) for v in value):
            out[name] = [math.nan if v is None else float(v) for v in value]

    for key, value in summary.get("series", {}).items():
        if key != "time":
            walk(key, value)
    return out


def plot_series(summary: dict, path: Path) -> list[str]:
    times = summary["series"]["time"]
    series = series_of(summary)
    names = sorted(series)
    columns = 3
    rows = max(1, math.ceil(len(names) / columns))
    fig, axes = plt.subplots(rows, columns, figsize=(4.2 * columns, 2.6 * rows), squeeze=False)
    for ax, name in zip(axes.flat, names):
        ax.plot(times, series[name], ".-")
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("t (s)", fontsize=8)
        ax.tick_params(labelsize=7)
    for ax in axes.flat[len(names):]:
        ax.axis("off")
    fig.suptitle(f"{summary.get('name', '')}: summary.json series ({summary.get('status', '')})")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return names


def last_snapshot(run: Path):
    """(time, position, kind, phase, velocity or None) of the run's last snapshot."""
    try:
        import pddo

        snap = pddo.open(run)[-1]
        velocity = snap.fields.get("velocity")
        return snap.time, snap.position, snap.kind, snap.phase.astype(int), velocity
    except (OSError, ImportError):
        import meshio

        pvd = sorted(run.glob("*.pvd"))
        vtus = sorted((run / "vtk").glob("*.vtu"))
        if not pvd or not vtus:
            raise
        mesh = meshio.read(vtus[-1])
        data = mesh.point_data
        velocity = data["velocity"][:, :2] if "velocity" in data else None
        time = float(mesh.field_data["TimeValue"][0]) if "TimeValue" in mesh.field_data else math.nan
        return time, mesh.points[:, :2], data["kind"].ravel(), data["phase"].ravel().astype(int), velocity


def plot_snapshot(run: Path, path: Path) -> None:
    time, position, kind, phase, velocity = last_snapshot(run)
    wall = kind == 1
    fig, ax = plt.subplots(figsize=(6.0, 6.0))
    extent = np.ptp(position, axis=0)
    # squares about one lattice cell wide on the 6-inch figure
    size = max(1.0, 9e4 / max(len(position), 1))
    ax.scatter(*position[wall].T, s=size, c="0.6", marker="s", linewidths=0)
    fluid = ~wall
    scatter = ax.scatter(*position[fluid].T, s=size, c=phase[fluid], cmap="coolwarm", marker="s", linewidths=0)
    if len(np.unique(phase[fluid])) > 1:
        fig.colorbar(scatter, ax=ax, label="phase", shrink=0.7)
    if velocity is not None and np.any(velocity[fluid]):
        every = max(1, int(np.count_nonzero(fluid) / MAX_ARROWS))
        at = np.flatnonzero(fluid)[::every]
        ax.quiver(*position[at].T, *velocity[at].T, color="k", width=0.002)
    ax.set_aspect("equal")
    ax.set_xlim(position[:, 0].min() - 0.02 * extent[0], position[:, 0].max() + 0.02 * extent[0])
    ax.set_ylim(position[:, 1].min() - 0.02 * extent[1], position[:, 1].max() + 0.02 * extent[1])
    ax.set_title(f"t = {time:.6g} s: phase, velocity")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot(run: Path) -> list[str]:
    summary = json.loads((run / "summary.json").read_text())
    names = plot_series(summary, run / "series.png")
    plot_snapshot(run, run / "snapshot.png")
    return names


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print("usage: python -m pddo.plot RUN_DIR", file=sys.stderr)
        return 2
    run = Path(argv[0])
    if not (run / "summary.json").is_file():
        print(f"error: {run / 'summary.json'}: no such file (not a pddo run directory)", file=sys.stderr)
        return 2
    for name in plot(run):
        print(name)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
