"""Plot thermo-capillary migration curves U*(t*) from pddo runs (spec §6.5).

Each run directory holds the ``summary.json`` that ``pddo run`` writes; its series carry
``t_star`` and ``U_star`` (see ``src/effects/marangoni.rs``). The plot overlays the runs with the
plausibility band of the confined Stokes estimate (spec App. C: 0.14-0.16 for L/R = 4, 0.153 at
the centre) and the unbounded 2D value 2/9 (App. B).

    python -m pddo.migration OUT.png LABEL=RUN_DIR [LABEL=RUN_DIR ...]

prints, for every run, the plateau (mean U* over 1 <= t* <= 2), the final rise of the drop and
the wall time, as a Markdown table.
"""

from __future__ import annotations

import json
import sys
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

#: App. C, L/R = 4, drop at the centre; App. B, unbounded 2D drop.
CONFINED_BAND = (0.14, 0.16)
CONFINED_CENTRE = 0.153
UNBOUNDED_2D = 2.0 / 9.0


@dataclass
class MigrationRun:
    label: str
    t_star: list[float]
    u_star: list[float]
    wall_seconds: float
    points: int
    steps: int

    @staticmethod
    def load(label: str, directory: Path) -> "MigrationRun":
        path = Path(directory) / "summary.json"
        summary = json.loads(path.read_text())
        series = summary["series"]
        if "U_star" not in series:
            raise ValueError(f"{path}: series has no U_star (not a one-drop Marangoni scene with flow)")
        return MigrationRun(
            label,
            series["t_star"],
            series["U_star"],
            summary["wall_seconds"],
            summary["points"]["fluid"],
            summary["steps"],
        )

    def plateau(self, start: float = 1.0, end: float = 2.0) -> float:
        """Mean U* over start <= t* <= end."""
        kept = [u for t, u in zip(self.t_star, self.u_star) if start - 1e-9 <= t <= end + 1e-9]
        if not kept:
            raise ValueError(f"{self.label}: no samples with {start} <= t* <= {end}")
        return sum(kept) / len(kept)


def plot(runs: list[MigrationRun], out: Path) -> None:
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    ax.axhspan(*CONFINED_BAND, color="0.9", label="App. C band, L/R = 4")
    ax.axhline(CONFINED_CENTRE, color="0.6", ls=":", lw=1, label="App. C, L/R = 4 (0.153)")
    ax.axhline(UNBOUNDED_2D, color="0.4", ls="--", lw=1, label="unbounded 2D (2/9)")
    for run in runs:
        ax.plot(run.t_star, run.u_star, label=f"{run.label} (plateau {run.plateau():.3f})")
    ax.set_xlabel("t* = t / t_r")
    ax.set_ylabel("U* = U / U_r")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title("Thermo-capillary migration (spec §6.5)")
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def table(runs: list[MigrationRun]) -> str:
    rows = ["| run | fluid points | steps | plateau U* (t* 1-2) | wall time (s) |", "|---|---|---|---|---|"]
    for run in runs:
        rows.append(f"| {run.label} | {run.points} | {run.steps} | {run.plateau():.4f} | {run.wall_seconds:.0f} |")
    return "\n".join(rows)


def main(argv: list[str]) -> int:
    if len(argv) < 2 or any("=" not in a for a in argv[1:]):
        print("usage: python -m pddo.migration OUT.png LABEL=RUN_DIR [LABEL=RUN_DIR ...]", file=sys.stderr)
        return 2
    runs = [MigrationRun.load(*arg.split("=", 1)) for arg in argv[1:]]
    plot(runs, Path(argv[0]))
    print(table(runs))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
