"""Running the OpenFOAM cases that ``pddo.openfoam`` writes and reading them back, for the
cross-checks of ``pddo.checks`` (openfoam, wetting, thermo, migration): ``write_and_run`` /
``run_case`` (the case's ``Allrun``, serially or with ``--processes P`` > 1 on P MPI processes,
``Allrun -parallel P``; progress lines from the solver's log; ``SolverFailure`` when it does not
reach End), ``read_case`` (cell centres C, volumes V, alpha, U, p at every written time, with
foamlib), and the interface points both solvers are measured by: ``contour`` (OpenFOAM's
alpha = 0.5 lines) and ``pddo_interface`` (the midpoints of pddo's drop-outer pairs).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .openfoam import FoamProblem, write_case

TIME_LINE = re.compile(r"^Time = ([0-9.eE+-]+)\s*$")
CLOCK_LINE = re.compile(r"ExecutionTime = ([0-9.eE+-]+) s\s+ClockTime = ([0-9.eE+-]+) s")


class SolverFailure(RuntimeError):
    """A solver run that did not finish."""


@dataclass
class FoamResult:
    """interFoam fields at every written time."""

    times: np.ndarray  # (S,)
    centres: np.ndarray  # (M, 2)
    area: np.ndarray  # (M,) V / dz
    alpha: np.ndarray  # (S, M)
    velocity: np.ndarray  # (S, M, 2)
    pressure: np.ndarray  # (S, M); NaN at t = 0 (interFoam writes p from the first step on)
    seconds: float  # wall time of Allrun
    execution: float  # interFoam's own ExecutionTime (CPU s)


def run_mode(processes: int) -> str:
    """How OpenFOAM runs on ``processes``, for reports and progress lines."""
    return "serial" if processes == 1 else f"mpirun -np {processes}"


def _processes(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a whole number >= 1, got {text!r}")
    return value


def add_processes_argument(parser: argparse.ArgumentParser) -> None:
    """``--processes P``: OpenFOAM on P MPI processes (``Allrun -parallel P``), default 1: serial."""
    parser.add_argument("--processes", type=_processes, default=1, help="MPI processes of OpenFOAM (default 1: serial)")


def write_and_run(
    problem: FoamProblem, directory: Path, progress: bool, label: str = "crosscheck", processes: int = 1
) -> tuple[float, float]:
    """Write ``problem`` into a fresh ``directory`` (the time directories of an earlier run would
    be read back) and run it: (wall seconds, ExecutionTime), see ``run_case``."""
    if directory.exists():
        shutil.rmtree(directory)
    write_case(problem, directory)
    if progress:
        print(f"{label}: openfoam {problem.cells[0]}x{problem.cells[1]} cells ({run_mode(processes)}) in {directory}", file=sys.stderr, flush=True)
    return run_case(directory, problem.end_time, progress, problem.solver, processes)


def run_case(
    directory: Path, end_time: float, progress: bool, solver: str = "interFoam", processes: int = 1
) -> tuple[float, float]:
    """Run ``directory/Allrun`` (``Allrun -parallel PROCESSES`` for more than one process); (wall
    seconds, the solver's ExecutionTime: the master's). Progress lines from log.SOLVER every 10 %
    of the end time."""
    started = time.perf_counter()
    command = ["sh", str(directory / "Allrun")] + (["-parallel", str(processes)] if processes > 1 else [])
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    log = directory / f"log.{solver}"
    reported = -1
    while process.poll() is None:
        time.sleep(0.5)
        if progress and log.exists():
            now = _last_time(log)
            if now is not None and int(10 * now / end_time) > reported:
                reported = int(10 * now / end_time)
                elapsed = time.perf_counter() - started
                print(f"crosscheck: openfoam t = {now:.4g} / {end_time:g} s ({elapsed:.0f} s)", file=sys.stderr, flush=True)
    output = process.stdout.read()
    if process.returncode != 0:
        raise SolverFailure(f"OpenFOAM case {directory}: {output.strip() or 'Allrun failed'}")
    text = log.read_text()
    clock = CLOCK_LINE.findall(text)
    if "\nEnd\n" not in text or not clock:
        raise SolverFailure(f"OpenFOAM case {directory}: {solver} did not reach End, see {log}")
    return time.perf_counter() - started, float(clock[-1][0])


def _last_time(log: Path) -> float | None:
    with open(log, "rb") as f:
        f.seek(0, os.SEEK_END)
        f.seek(max(0, f.tell() - 4096))
        lines = f.read().decode(errors="replace").splitlines()
    for line in reversed(lines):
        m = TIME_LINE.match(line)
        if m:
            return float(m.group(1))
    return None


def read_case(directory: Path, problem: FoamProblem, seconds: float, execution: float) -> FoamResult:
    """Cell centres, areas, alpha, U and p of every time directory (foamlib)."""
    from foamlib import FoamCase

    case = FoamCase(directory)
    steps = list(case)
    first = steps[0]
    centres = np.asarray(first["C"].internal_field, dtype=float)[:, :2]
    n = len(centres)
    area = cells_of(first["V"].internal_field, n) / problem.spacing
    name = f"alpha.{problem.drop}"
    alpha, velocity, pressure = [], [], []
    for step in steps:
        alpha.append(cells_of(step[name].internal_field, n))
        velocity.append(cells_of(step["U"].internal_field, n)[:, :2])
        pressure.append(cells_of(step["p"].internal_field, n) if "p" in step else np.full(n, np.nan))
    return FoamResult(
        times=np.array([s.time for s in steps]),
        centres=centres,
        area=area,
        alpha=np.array(alpha),
        velocity=np.array(velocity),
        pressure=np.array(pressure),
        seconds=seconds,
        execution=execution,
    )


def cells_of(field, n: int) -> np.ndarray:
    """An internal field per cell: (n,) scalars or (n, 3) vectors, a uniform value repeated."""
    a = np.asarray(field, dtype=float)
    if a.ndim == 0:
        return np.full(n, float(a))
    if a.ndim == 1 and len(a) == 3 and n != 3:
        return np.tile(a, (n, 1))
    return a


def pddo_interface(snapshot, spacing: float) -> np.ndarray:
    """(K, 2) midpoints of the drop-outer pairs of fluid points closer than 1.5 dx."""
    from scipy.spatial import cKDTree

    fluid = snapshot.kind == 0
    points = snapshot.position[fluid]
    phase = snapshot.phase[fluid]
    drop, outer = points[phase == 1], points[phase == 0]
    if len(drop) == 0 or len(outer) == 0:
        return np.zeros((0, 2))
    pairs = cKDTree(drop).query_ball_tree(cKDTree(outer), 1.5 * spacing)
    mids = [(drop[a] + outer[b]) / 2 for a, near in enumerate(pairs) for b in near]
    return np.array(mids) if mids else np.zeros((0, 2))


def contour(problem: FoamProblem, alpha: np.ndarray) -> list[np.ndarray]:
    """The alpha = 0.5 lines, each (K, 2), of a cell field (linear between centres)."""
    import contourpy

    nx, ny = problem.cells
    dx = problem.spacing
    gen = contourpy.contour_generator((np.arange(nx) + 0.5) * dx, (np.arange(ny) + 0.5) * dx, alpha.reshape(ny, nx))
    return [np.asarray(line) for line in gen.lines(0.5)]
