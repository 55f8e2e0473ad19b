"""FiPy (finite volumes) model of a heat-only scene: ``setup(scene).run()``.

Cell-centred finite volumes on a uniform ``Grid2D`` whose cells are the pddo lattice cells
(spacing dx, centres at the pddo points), so every cell takes the fluid painted at its centre.

    rho cp dT/dt = div(k_f grad T),   k_f = 2 k_P k_A / (k_P + k_A) on a face between cells P, A

The face conductivity is the harmonic mean of the two cells (``CellVariable.harmonicFaceValue``):
the exact series resistance of two half cells, so the flux through a material interface is
continuous. Dirichlet walls fix the face value (``T.constrain``), insulated walls are FiPy's
default zero flux. Time: theta scheme (``TransientTerm == theta DiffusionTerm + (1 - theta)
ExplicitDiffusionTerm``), Crank-Nicolson after ``startup`` backward-Euler steps (see
``pddo.heat``).

Solver: scipy's sparse LU (``LinearLUSolver``) with the convergence criterion "initial" and a
tolerance of 1e-12. FiPy's default criterion ("RHS", tolerance 1e-5 of |b|) stops before the
first iteration when a step changes T by less than about 1e-5 of its magnitude (small time
steps at T ~ 290 K), which silently freezes the solution: measured here, 1000 steps of 1e-4 s
on the §6.4 layer left it far from the series while 100 steps of 1e-3 s came closer.
"""

from __future__ import annotations

import time

import numpy as np

from .heat import HeatProblem, HeatSolution, check_steps, finite, theta_steps


class FipyModel:
    """The FiPy mesh, variables and equation of a heat problem."""

    def __init__(self, problem: HeatProblem, steps_per_output: int = 50, startup: int = 2):
        import fipy

        check_steps(steps_per_output, startup)
        self.problem = problem
        self.steps_per_output = steps_per_output
        self.startup = startup
        nx, ny = problem.cells
        dx = problem.spacing
        self.mesh = fipy.Grid2D(dx=dx, dy=dx, nx=nx, ny=ny)
        x, y = (np.asarray(c) for c in self.mesh.cellCenters)
        self.phase = problem.phase_at(x, y)
        self.conductivity = fipy.CellVariable(mesh=self.mesh, value=problem.conductivity[self.phase])
        self.heat_capacity = fipy.CellVariable(mesh=self.mesh, value=problem.heat_capacity[self.phase])
        self.temperature = fipy.CellVariable(
            mesh=self.mesh, name="temperature", value=problem.initial_at(x, y), hasOld=True
        )
        faces = {
            "bottom": self.mesh.facesBottom,
            "top": self.mesh.facesTop,
            "left": self.mesh.facesLeft,
            "right": self.mesh.facesRight,
        }
        for side, value in problem.walls.items():
            if value is not None:
                self.temperature.constrain(value, faces[side])
                # the explicit half of the theta scheme reads T.old, a copy without constraints
                self.temperature.old.constrain(value, faces[side])
        k_face = self.conductivity.harmonicFaceValue
        self._fipy = fipy
        self._k_face = k_face
        self.solver = fipy.LinearLUSolver(tolerance=1e-12, criterion="initial", iterations=10)

    def equation(self, theta: float):
        f = self._fipy
        implicit = f.DiffusionTerm(coeff=theta * self._k_face)
        if theta == 1.0:
            return f.TransientTerm(coeff=self.heat_capacity) == implicit
        return f.TransientTerm(coeff=self.heat_capacity) == implicit + f.ExplicitDiffusionTerm(
            coeff=(1.0 - theta) * self._k_face
        )

    def run(self) -> HeatSolution:
        """Advance to the end time; the temperature at the cell centres at each output time."""
        equations = {}
        T = self.temperature
        frames = [np.array(T.value, dtype=float)]
        started = time.perf_counter()
        for dt, theta, reached in theta_steps(self.problem, self.steps_per_output, self.startup):
            eq = equations.setdefault(theta, self.equation(theta))
            T.updateOld()
            eq.solve(var=T, dt=dt, solver=self.solver)
            if reached:
                frames.append(np.array(T.value, dtype=float))
                finite("FiPy", frames[-1])
        seconds = time.perf_counter() - started
        points = np.column_stack([np.asarray(c) for c in self.mesh.cellCenters])
        nx, ny = self.problem.cells
        dx = self.problem.spacing

        def probe(where: np.ndarray, index: int) -> np.ndarray:
            grid = frames[index].reshape(ny, nx)
            return bilinear(grid, dx, self.problem, where)

        return HeatSolution(
            solver="fipy",
            points=points,
            times=self.problem.output_times.copy(),
            temperature=np.array(frames),
            phase=self.phase,
            seconds=seconds,
            probe=probe,
        )


def bilinear(grid: np.ndarray, dx: float, problem: HeatProblem, where: np.ndarray) -> np.ndarray:
    """Bilinear interpolation of cell-centre values (ny, nx) at points, with the Dirichlet wall
    values on the walls (insulated walls: constant extrapolation, the zero-gradient ghost)."""
    ny, nx = grid.shape
    padded = np.empty((ny + 2, nx + 2))
    padded[1:-1, 1:-1] = grid
    padded[0, 1:-1] = grid[0] if problem.walls["bottom"] is None else 2 * problem.walls["bottom"] - grid[0]
    padded[-1, 1:-1] = grid[-1] if problem.walls["top"] is None else 2 * problem.walls["top"] - grid[-1]
    padded[1:-1, 0] = grid[:, 0] if problem.walls["left"] is None else 2 * problem.walls["left"] - grid[:, 0]
    padded[1:-1, -1] = grid[:, -1] if problem.walls["right"] is None else 2 * problem.walls["right"] - grid[:, -1]
    for r, c, rr, cc in ((0, 0, 1, 1), (0, -1, 1, -2), (-1, 0, -2, 1), (-1, -1, -2, -2)):
        padded[r, c] = padded[rr, c] + padded[r, cc] - padded[rr, cc]
    u = np.clip(where[:, 0] / dx + 0.5, 0.0, nx + 1 - 1e-12)
    v = np.clip(where[:, 1] / dx + 0.5, 0.0, ny + 1 - 1e-12)
    i = np.minimum(u.astype(int), nx)
    j = np.minimum(v.astype(int), ny)
    fu, fv = u - i, v - j
    return (
        padded[j, i] * (1 - fu) * (1 - fv)
        + padded[j, i + 1] * fu * (1 - fv)
        + padded[j + 1, i] * (1 - fu) * fv
        + padded[j + 1, i + 1] * fu * fv
    )


def setup(scene, steps_per_output: int = 50, startup: int = 2) -> FipyModel:
    """The FiPy model of a heat-only ``pddo.Scene``; ``.run()`` gives a ``HeatSolution``."""
    return FipyModel(HeatProblem.from_scene(scene), steps_per_output, startup)
