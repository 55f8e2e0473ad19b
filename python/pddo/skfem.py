"""scikit-fem (finite elements) model of a heat-only scene: ``setup(scene).run()``.

Bilinear Q1 elements on the uniform quadrilateral mesh whose elements are the pddo lattice cells
(nodes on the cell corners), Galerkin weak form with consistent mass:

    (rho cp) M dT/dt + K T = 0,   M_ij = sum_e (rho cp)_e int_e phi_i phi_j,
                                  K_ij = sum_e k_e int_e grad phi_i . grad phi_j,

with element-wise constant coefficients k_e and (rho cp)_e: the fluid painted at the element
centre (a P0 field). Material interfaces follow element edges, where the Galerkin flux is
continuous without any averaging. Dirichlet walls fix their nodes (corner nodes of a Dirichlet
and an insulated wall take the Dirichlet value), insulated walls are the natural zero-flux
condition. Time: theta scheme (M + theta dt K) T^{n+1} = (M - (1 - theta) dt K) T^n, Crank-
Nicolson after ``startup`` backward-Euler steps (see ``pddo.heat``); one sparse LU per theta.
"""

from __future__ import annotations

import time

import numpy as np

from .heat import HeatProblem, HeatSolution, check_steps, finite, theta_steps


class SkfemModel:
    """The scikit-fem mesh, basis and assembled matrices of a heat problem."""

    def __init__(self, problem: HeatProblem, steps_per_output: int = 50, startup: int = 2):
        import skfem
        from skfem.helpers import dot, grad

        check_steps(steps_per_output, startup)
        self.problem = problem
        self.steps_per_output = steps_per_output
        self.startup = startup
        nx, ny = problem.cells
        lx, ly = problem.size
        self.mesh = skfem.MeshQuad.init_tensor(np.linspace(0.0, lx, nx + 1), np.linspace(0.0, ly, ny + 1))
        self.basis = skfem.Basis(self.mesh, skfem.ElementQuad1())
        centres = self.mesh.p[:, self.mesh.t].mean(axis=1)
        self.element_phase = problem.phase_at(centres[0], centres[1])
        constant = self.basis.with_element(skfem.ElementQuad0())
        k = constant.interpolate(problem.conductivity[self.element_phase])
        c = constant.interpolate(problem.heat_capacity[self.element_phase])

        @skfem.BilinearForm
        def stiffness(u, v, w):
            return w["k"] * dot(grad(u), grad(v))

        @skfem.BilinearForm
        def mass(u, v, w):
            return w["c"] * u * v

        self.K = stiffness.assemble(self.basis, k=k).tocsr()
        self.M = mass.assemble(self.basis, c=c).tocsr()
        nodes = self.mesh.p
        self.fixed = np.zeros(nodes.shape[1], dtype=bool)
        self.fixed_value = np.zeros(nodes.shape[1])
        tol = 1e-9 * problem.spacing
        on = {
            "bottom": np.abs(nodes[1]) < tol,
            "top": np.abs(nodes[1] - ly) < tol,
            "left": np.abs(nodes[0]) < tol,
            "right": np.abs(nodes[0] - lx) < tol,
        }
        for side, value in problem.walls.items():
            if value is not None:
                self.fixed |= on[side]
                self.fixed_value[on[side]] = value
        self.phase = problem.phase_at(nodes[0], nodes[1])

    def run(self) -> HeatSolution:
        """Advance to the end time; the temperature at the nodes at each output time."""
        from scipy.sparse.linalg import splu

        free = ~self.fixed
        T = self.problem.initial_at(self.mesh.p[0], self.mesh.p[1]).astype(float)
        T[self.fixed] = self.fixed_value[self.fixed]
        frames = [T.copy()]
        factors = {}
        started = time.perf_counter()
        for dt, theta, reached in theta_steps(self.problem, self.steps_per_output, self.startup):
            key = (dt, theta)
            if key not in factors:
                A = (self.M + theta * dt * self.K).tocsr()
                B = (self.M - (1.0 - theta) * dt * self.K).tocsr()
                lu = splu(A[free][:, free].tocsc())
                coupling = A[free][:, self.fixed] @ self.fixed_value[self.fixed]
                factors[key] = (lu, B, coupling)
            lu, B, coupling = factors[key]
            rhs = (B @ T)[free] - coupling
            T[free] = lu.solve(rhs)
            if reached:
                frames.append(T.copy())
                finite("scikit-fem", frames[-1])
        seconds = time.perf_counter() - started

        def probe(where: np.ndarray, index: int) -> np.ndarray:
            return self.basis.probes(where.T) @ frames[index]

        return HeatSolution(
            solver="skfem",
            points=self.mesh.p.T.copy(),
            times=self.problem.output_times.copy(),
            temperature=np.array(frames),
            phase=self.phase,
            seconds=seconds,
            probe=probe,
        )


def setup(scene, steps_per_output: int = 50, startup: int = 2) -> SkfemModel:
    """The scikit-fem model of a heat-only ``pddo.Scene``; ``.run()`` gives a ``HeatSolution``."""
    return SkfemModel(HeatProblem.from_scene(scene), steps_per_output, startup)
