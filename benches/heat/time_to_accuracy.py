"""Time to accuracy of heat conduction: pddo against FiPy and scikit-fem.

Runs ``pddo crosscheck heat`` ``--repeats`` times on each scene and prints, per scene, the median
over the repeats of each solver's wall time and max error at each resolution, and of pddo's wall
time over each peer's at equal max and at equal l2 error (``time_to_accuracy.ratios`` and
``ratios_l2`` of the report: below 1, pddo reaches that error sooner). The runs of one repeat follow each other, so that the solvers
meet the same machine load.

    python benches/heat/time_to_accuracy.py [--repeats 5] [--pddo target/release/pddo]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SCENES = [
    ("cases/conduction_bar.toml", ["--cells=30,60,120"]),
    ("cases/conduction_inclusion.toml", ["--cells=16,32,64", "--reference-cells=256"]),
]


def report(pddo: Path, scene: str, extra: list[str], out: Path) -> dict:
    run = subprocess.run(
        [str(pddo), "crosscheck", "heat", str(REPO / scene), f"--out={out}", "--quiet", *extra],
        capture_output=True,
        text=True,
    )
    if run.returncode not in (0, 1):
        sys.exit(f"{scene}: pddo crosscheck exited {run.returncode}\n{run.stderr}")
    return json.loads((out / "report.json").read_text())["time_to_accuracy"]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--pddo", type=Path, default=REPO / "target/release/pddo")
    args = parser.parse_args()
    for scene, extra in SCENES:
        reports = []
        with tempfile.TemporaryDirectory() as tmp:
            for r in range(args.repeats):
                reports.append(report(args.pddo, scene, extra, Path(tmp) / str(r)))
        print(f"\n{scene} ({' '.join(extra)}), medians of {args.repeats} runs")
        print("| solver | cells | wall s | max error K |")
        print("|---|---|---|---|")
        for name in reports[0]["solvers"]:
            for k, point in enumerate(reports[0]["solvers"][name]):
                seconds = statistics.median(rep["solvers"][name][k]["seconds"] for rep in reports)
                error = statistics.median(rep["solvers"][name][k]["linf"] for rep in reports)
                print(f"| {name} | {point['cells'][0]} | {seconds:.3f} | {error:.3e} |")
        for key, norm in (("ratios", "max"), ("ratios_l2", "l2")):
            for peer in reports[0][key]:
                ratios = [rep[key][peer]["ratio"] for rep in reports]
                if any(r is None for r in ratios):
                    print(f"pddo / {peer} at equal {norm} error: n/a ({reports[0][key][peer]['reason']})")
                    continue
                error = reports[0][key][peer]["error"]
                print(
                    f"pddo / {peer} wall time at equal {norm} error ({error:.2e} K): median "
                    f"{statistics.median(ratios):.2f} (range {min(ratios):.2f}-{max(ratios):.2f})"
                )
    return 0


if __name__ == "__main__":
    sys.exit(main())
