"""interThermocapillaryFoam runs of heat + Marangoni scenes (the solver of ``foam-cases/README.md``):
read its fields, the interface-averaged Marangoni traction (spec §6.4) and the migration velocity
U* against t* (spec §6.5). ``python -m pddo.checks.thermo SCENE`` runs one case and writes its
``report.json``; ``pddo.checks.migration`` compares the migration with pddo's.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import pddo

from ..foamrun import SolverFailure, cells_of, write_and_run
from ..openfoam import FoamProblem


@dataclass
class ThermoResult:
    """interThermocapillaryFoam fields at every written time."""

    times: np.ndarray  # (S,)
    centres: np.ndarray  # (M, 2)
    area: np.ndarray  # (M,) V / dz
    alpha: np.ndarray  # (S, M) the drop phase (alpha1)
    temperature: np.ndarray  # (S, M)
    velocity: np.ndarray  # (S, M, 2)
    force: np.ndarray  # (S, M, 2) F_t of Eq. 83 (Fmarangoni, N/m^3)
    delta: np.ndarray  # (S, M) |grad alpha1| (interfaceDelta, 1/m)
    seconds: float  # wall time of Allrun


def read_thermocapillary(directory: Path, problem: FoamProblem, seconds: float = float("nan")) -> ThermoResult:
    """C, V, alpha, T, U, Fmarangoni and interfaceDelta of every time directory (foamlib)."""
    from foamlib import FoamCase

    steps = list(FoamCase(directory))
    centres = np.asarray(steps[0]["C"].internal_field, dtype=float)[:, :2]
    n = len(centres)
    area = cells_of(steps[0]["V"].internal_field, n) / problem.spacing
    fields = {"alpha": [], "T": [], "U": [], "F": [], "delta": []}
    for step in steps:
        fields["alpha"].append(cells_of(step[f"alpha.{problem.drop}"].internal_field, n))
        fields["T"].append(cells_of(step["T"].internal_field, n))
        fields["U"].append(cells_of(step["U"].internal_field, n)[:, :2])
        # t = 0 has no force yet: the solver writes it from the first step on
        fields["F"].append(cells_of(step["Fmarangoni"].internal_field, n)[:, :2] if "Fmarangoni" in step else np.zeros((n, 2)))
        fields["delta"].append(cells_of(step["interfaceDelta"].internal_field, n) if "interfaceDelta" in step else np.zeros(n))
    return ThermoResult(
        times=np.array([s.time for s in steps]),
        centres=centres,
        area=area,
        alpha=np.array(fields["alpha"]),
        temperature=np.array(fields["T"]),
        velocity=np.array(fields["U"]),
        force=np.array(fields["F"]),
        delta=np.array(fields["delta"]),
        seconds=seconds,
    )


def imposed_gradient(problem: FoamProblem) -> np.ndarray:
    """Along each axis the Dirichlet wall pair's difference over the box length, else the linear
    initial field's gradient (the definition of src/effects/marangoni.rs)."""
    walls = problem.thermal["walls"]
    initial = problem.thermal["initial"]
    fallback = initial["gradient"] if isinstance(initial, dict) else [0.0, 0.0]
    g = []
    for (low, high), length, other in zip((("left", "right"), ("bottom", "top")), problem.size, fallback):
        a, b = walls[low], walls[high]
        g.append((b - a) / length if a is not None and b is not None else float(other))
    return np.array(g)


def marangoni_traction(result: ThermoResult, problem: FoamProblem, i: int = -1) -> dict:
    """The interface-averaged tangential traction at written time i, the FV form of pddo's
    t_M = sum F_t V / sum delta V (src/effects/marangoni.rs): sum F_t A / sum |grad alpha| A, the
    integral of F_t across the interface per unit interface length (sum |grad alpha| A is that
    length), against |dsigma/dT| |G| (spec §6.4: 0.4 N/m^2)."""
    a = result.area
    band = float(result.delta[i] @ a)
    traction = result.force[i].T @ a / band if band > 0 else np.zeros(2)
    reference = abs(problem.thermal["dsigma_dT"]) * float(np.linalg.norm(imposed_gradient(problem)))
    magnitude = float(np.linalg.norm(traction))
    return {
        "time": float(result.times[i]),
        "traction": traction.tolist(),
        "magnitude": magnitude,
        "interface_length": band,
        "reference": reference,
        "error": magnitude / reference - 1 if reference > 0 else float("nan"),
    }


def plateau(t_star, u_star) -> float:
    """Mean U* over 1 <= t* <= 2 (NaN when the run does not reach t* = 1)."""
    t, u = np.asarray(t_star, dtype=float), np.asarray(u_star, dtype=float)
    window = (t >= 1 - 1e-9) & (t <= 2 + 1e-9)
    return float(u[window].mean()) if window.any() else float("nan")


def migration(result: ThermoResult, problem: FoamProblem) -> dict:
    """U* = (u_drop . e_G) / U_r against t* = t / t_r (spec §6.5; src/effects/marangoni.rs):
    u_drop the alpha-weighted mean velocity, U_r = |dsigma/dT| |G| R / mu_outer with R the
    equivalent radius of the initial drop, t_r = R / U_r; the plateau is the mean U* over
    1 <= t* <= 2."""
    weight = result.alpha * result.area
    mass = weight.sum(axis=1)
    radius = float(np.sqrt(mass[0] / np.pi))
    gradient = imposed_gradient(problem)
    direction = gradient / np.linalg.norm(gradient)
    scale = abs(problem.thermal["dsigma_dT"]) * float(np.linalg.norm(gradient)) * radius / problem.fluids[0]["viscosity"]
    velocity = np.einsum("sm,smk->sk", weight, result.velocity) / mass[:, None]
    centroid = weight @ result.centres / mass[:, None]
    u_star = velocity @ direction / scale
    t_star = result.times * scale / radius
    return {
        "radius": radius,
        "velocity_scale": scale,
        "time_scale": radius / scale,
        "t_star": t_star.tolist(),
        "u_star": u_star.tolist(),
        "centroid": centroid.tolist(),
        "plateau": plateau(t_star, u_star),
        "area_change": float(mass[-1] / mass[0] - 1),
    }


def main(argv=None) -> int:
    """``python -m pddo.checks.thermo SCENE [--cells N] [--out DIR] [--set K=V]``: run a heat +
    Marangoni scene with interThermocapillaryFoam and write OUT/report.json with the traction
    (fixed interface, no [effects.flow]) or the migration velocity (with flow)."""
    parser = argparse.ArgumentParser(prog="python -m pddo.checks.thermo")
    parser.add_argument("scene", type=Path)
    parser.add_argument("--out", type=Path, help="case and report directory (default runs/foam-NAME-N)")
    parser.add_argument("--cells", type=int, help="cells across Lx (default Lx / the scene's spacing)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--quiet", action="store_true")
    args = parser.parse_args(argv)
    try:
        problem = FoamProblem.from_scene(pddo.Scene.load(args.scene, args.overrides), args.cells)
        if problem.thermal is None:
            raise ValueError(f"{args.scene}: effects.heat: the thermo-capillary run needs [effects.heat]")
    except (pddo.SceneError, ValueError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    out = args.out or Path("runs") / f"foam-{problem.name}-{problem.cells[0]}"
    try:
        seconds, _ = write_and_run(problem, out, not args.quiet)
    except SolverFailure as e:
        print(f"error: {e}", file=sys.stderr)
        return 3
    result = read_thermocapillary(out, problem, seconds)
    report = {"scene": problem.name, "cells": list(problem.cells), "solver": problem.solver, "seconds": seconds}
    if problem.flow:
        report["migration"] = migration(result, problem)
        summary = f"plateau U* = {report['migration']['plateau']:.4f} over t* in [1, 2]"
    else:
        report["traction"] = marangoni_traction(result, problem)
        summary = f"traction {report['traction']['magnitude']:.5g} N/m^2 ({100 * report['traction']['error']:+.3f} %)"
    (out / "report.json").write_text(json.dumps(report, indent=1) + "\n")
    print(f"{out}: {summary}, {seconds:.0f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
