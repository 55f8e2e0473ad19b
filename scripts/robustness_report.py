"""docs/robustness.md and its pass/fail map from the JSON lines of the robustness matrix.

Usage: robustness_report.py RESULTS.jsonl OUT.md OUT.png
"""

import json
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def spec_fields(text):
    """The fields of a `Spec { ... }` debug string."""
    return dict(re.findall(r"(\w+): ([\w.\-]+)", text))


def percent(x):
    return "–" if x is None else f"{100 * x:+.2f} %"


def degrees(x):
    return "–" if x is None else f"{x:+.2f}°"


def worst(rows, key):
    values = [r[key] for r in rows if r[key] is not None]
    return max(values, key=abs) if values else None


def main(results, markdown, figure):
    rows = [json.loads(line) for line in open(results) if line.strip()]
    for r in rows:
        r["fields"] = spec_fields(r["spec"])
    passed = sum(r["passed"] for r in rows)
    lines = [
        "# Robustness matrix",
        "",
        "Seeded scenes written from physical data only, run on the defaults "
        "(`tests/robustness`, `scripts/robustness.sh`). A scene passes with no failure, no "
        "fluid point outside the box, max |rho/rho0 - 1| <= 3 % at the end and, where its "
        "equilibrium is checked (Oh >= 0.1, no gravity, off the side walls), the angle within "
        "3° (5° at R/dx 8) and the cap height and Laplace jump within 3 % of the equilibrium "
        "cap of the painted area. Each scene runs 5 capillary or viscous times (t_c, t_v), "
        "whichever is shorter; a scene whose equilibrium is checked runs at least 1.25 t_v (5 "
        "damping times of the drop's first capillary mode) and 3 relaxation times of its contact "
        "line (Cox–Voinov, `Spec::contact_line_time` in `tests/robustness/generator.rs`).",
        "",
        f"**{passed} of {len(rows)} scenes pass.** Worst errors: angle "
        f"{degrees(worst(rows, 'angle_error_deg'))}, height {percent(worst(rows, 'height_error'))}, "
        f"jump {percent(worst(rows, 'jump_error'))}.",
        "",
        "![pass/fail map](robustness.png)",
        "",
        "| # | shape | angle | rho ratio | mu ratio | Oh | aspect | R/dx | wall | Bond | steps "
        "| s | density dev. | angle err. | height err. | jump err. | result |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        f = r["fields"]
        result = "pass" if r["passed"] else ("fail: " + (r["failure"] or "checks"))
        lines.append(
            f"| {r['index']} | {f['shape']} | {f['angle']} | {f['density_ratio']} | "
            f"{f['viscosity_ratio']} | {f['ohnesorge']} | {f['aspect']} | {f['r_over_dx']} | "
            f"{f['wall']} | {f['bond']} | {r['steps']} | {r['seconds']:.0f} | "
            f"{100 * r['density_deviation']:.2f} % | {degrees(r['angle_error_deg'])} | "
            f"{percent(r['height_error'])} | {percent(r['jump_error'])} | {result} |"
        )
    with open(markdown, "w") as out:
        out.write("\n".join(lines) + "\n")

    fig, ax = plt.subplots(figsize=(7, 4))
    for r in rows:
        f = r["fields"]
        free = f["shape"].startswith("Free")
        x = 190.0 if free else float(f["angle"])
        ax.scatter(
            x,
            float(f["density_ratio"]),
            marker="o" if r["passed"] else "x",
            color="tab:green" if r["passed"] else "tab:red",
            s=40,
            zorder=2 if r["passed"] else 3,
        )
    ax.set_yscale("log")
    ax.set_xticks([30, 45, 60, 75, 90, 120, 150, 165, 190])
    ax.set_xticklabels(["30", "45", "60", "75", "90", "120", "150", "165", "free"])
    ax.set_xlabel("contact angle (deg)")
    ax.set_ylabel("density ratio")
    ax.set_title(f"robustness matrix: {passed} of {len(rows)} pass (o pass, x fail)")
    fig.tight_layout()
    fig.savefig(figure, dpi=120)


if __name__ == "__main__":
    main(*sys.argv[1:4])
