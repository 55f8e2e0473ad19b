"""The heat problem of a scene without flow, shared by the FiPy and scikit-fem adapters.

A scene with ``[effects.heat]`` and no ``[effects.flow]`` (surface tension and Marangoni may be on:
on fixed points they are evaluated from T and do not change it) describes

    rho(x) cp(x) dT/dt = div(k(x) grad T)   in the box [0, Lx] x [0, Ly],

with k, rho, cp piecewise constant (the first fluid fills the box, each region repaints what it
covers, in order: the painting of ``src/points.rs``), T = T_wall on Dirichlet walls, zero flux on
insulated ones, a uniform or linear initial T, and snapshots at 0, every ``run.output_interval``
and ``run.end_time``. ``HeatProblem`` holds that description; ``HeatSolution`` is what an adapter
returns: the temperature at its own points (FiPy cell centres, scikit-fem nodes) at each output
time.

Time stepping of both adapters: the theta scheme with theta = 1/2 (Crank-Nicolson), after
``startup`` backward-Euler steps that damp the initial discontinuity between a uniform start and
a Dirichlet wall (Rannacher 1984); ``steps_per_output`` equal steps between output times.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

SIDES = ("bottom", "top", "left", "right")


def paint(regions: list[dict], fluid_names: list[str], x, y) -> np.ndarray:
    """Index of the fluid painted at (x, y): the first fluid everywhere, then each region
    (rectangle or circle, boundaries inside) repaints what it covers, in order (``src/points.rs``)."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    index = {name: i for i, name in enumerate(fluid_names)}
    phase = np.zeros(np.broadcast(x, y).shape, dtype=np.uint8)
    for region in regions:
        if "rectangle" in region:
            lo, hi = region["rectangle"]["min"], region["rectangle"]["max"]
            inside = (x >= lo[0]) & (x <= hi[0]) & (y >= lo[1]) & (y <= hi[1])
        else:
            c, r = region["circle"]["center"], region["circle"]["radius"]
            inside = (x - c[0]) ** 2 + (y - c[1]) ** 2 <= r * r
        phase[inside] = index[region["fluid"]]
    return phase


@dataclass
class HeatProblem:
    """Box, materials, walls, initial field and output times of a heat-only scene."""

    size: tuple[float, float]
    spacing: float
    conductivity: np.ndarray  # per fluid, W/(m K)
    heat_capacity: np.ndarray  # per fluid rho cp, J/(m^3 K)
    fluid_names: list[str]
    regions: list[dict]
    walls: dict[str, float | None]  # side -> Dirichlet T, or None (insulated)
    initial: float | dict
    output_times: np.ndarray
    name: str = ""
    source: str = ""

    @staticmethod
    def from_scene(scene) -> "HeatProblem":
        """Read a ``pddo.Scene``; ``ValueError`` if it has flow, no heat, or a periodic box."""
        effects = sorted(scene.effects)
        if "heat" not in effects or "flow" in effects:
            raise ValueError(
                f"{scene.source}: effects: the heat cross-check needs heat on fixed points "
                f"(heat without flow), this one enables {', '.join(effects) or 'nothing'}"
            )
        domain = scene.domain
        if domain.get("periodic"):
            raise ValueError(f"{scene.source}: domain.periodic: periodic boxes are not supported by the adapters")
        fluids = scene.fluids
        walls = {}
        for side in SIDES:
            value = scene.walls[side]["temperature"]
            walls[side] = None if value == "insulated" else float(value)
        lx, ly = (float(v) for v in domain["size"])
        return HeatProblem(
            size=(lx, ly),
            spacing=float(domain["spacing"]),
            conductivity=np.array([f["conductivity"] for f in fluids], dtype=float),
            heat_capacity=np.array([f["density"] * f["heat_capacity"] for f in fluids], dtype=float),
            fluid_names=[f["name"] for f in fluids],
            regions=[dict(r) for r in scene.regions],
            walls=walls,
            initial=scene.initial["temperature"],
            output_times=np.array(scene.output_times()),
            name=scene.name,
            source=str(scene.source),
        )

    @property
    def cells(self) -> tuple[int, int]:
        """Lattice cells per direction, round(L / dx)."""
        return tuple(int(round(length / self.spacing)) for length in self.size)

    def phase_at(self, x, y) -> np.ndarray:
        """Index of the fluid painted at (x, y) (boundaries inside, regions in order)."""
        return paint(self.regions, self.fluid_names, x, y)

    def initial_at(self, x, y) -> np.ndarray:
        """The initial temperature at (x, y)."""
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        if isinstance(self.initial, dict):
            at, g = self.initial["at"], self.initial["gradient"]
            return self.initial["value"] + g[0] * (x - at[0]) + g[1] * (y - at[1])
        return np.full(np.broadcast(x, y).shape, float(self.initial))

    def cell_centres(self) -> np.ndarray:
        """(nx ny, 2) centres of the lattice cells, x fastest: the pddo lattice points."""
        nx, ny = self.cells
        dx = self.spacing
        xs = (np.arange(nx) + 0.5) * dx
        ys = (np.arange(ny) + 0.5) * dx
        gx, gy = np.meshgrid(xs, ys)
        return np.column_stack([gx.ravel(), gy.ravel()])

    def schedule(self, steps_per_output: int) -> list[tuple[float, int]]:
        """(dt, steps) for each interval between consecutive output times."""
        times = self.output_times
        return [(float(b - a) / steps_per_output, steps_per_output) for a, b in zip(times[:-1], times[1:])]


@dataclass
class HeatSolution:
    """Temperature of an external solver at its points at each output time."""

    solver: str
    points: np.ndarray  # (M, 2)
    times: np.ndarray  # (S,)
    temperature: np.ndarray  # (S, M)
    phase: np.ndarray  # (M,) fluid index at each point
    seconds: float = 0.0  # wall time of the time loop
    probe: object = field(default=None, repr=False)  # callable (points (P, 2), snapshot index) -> (P,)

    def at(self, points, index: int = -1) -> np.ndarray:
        """The solution at other points (the adapter's own interpolation), snapshot ``index``."""
        return self.probe(np.asarray(points, dtype=float), index)


def theta_steps(problem: HeatProblem, steps_per_output: int, startup: int):
    """Yield (dt, theta, reached_output) for every step of the run."""
    taken = 0
    for dt, steps in problem.schedule(steps_per_output):
        for s in range(steps):
            theta = 1.0 if taken < startup else 0.5
            taken += 1
            yield dt, theta, s == steps - 1


def check_steps(steps_per_output: int, startup: int) -> None:
    if not (isinstance(steps_per_output, int) and steps_per_output >= 1):
        raise ValueError(f"steps_per_output must be a positive integer, got {steps_per_output!r}")
    if not (isinstance(startup, int) and startup >= 0):
        raise ValueError(f"startup must be a non-negative integer, got {startup!r}")


def finite(name: str, values: np.ndarray) -> None:
    if not np.all(np.isfinite(values)):
        raise FloatingPointError(f"{name}: the temperature became non-finite")


__all__ = ["HeatProblem", "HeatSolution", "SIDES", "theta_steps"]
