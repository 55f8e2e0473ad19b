"""Analytic conduction solutions for the scenes that have one.

Layer between Dirichlet bottom (T_b) and top (T_t) walls, insulated sides, one material
(diffusivity alpha = k / (rho cp)), uniform initial T_0 (spec §6.4 with T_0 = T_b):

    T(y, t) = T_b + (T_t - T_b) y / L
              + sum_{n >= 1} b_n sin(n pi y / L) exp(-n^2 pi^2 alpha t / L^2),
    b_n = 2 (T_0 - T_b) (1 - (-1)^n) / (n pi) + 2 (T_t - T_b) (-1)^n / (n pi).
"""

from __future__ import annotations

import numpy as np

from .heat import HeatProblem


def layer_solution(problem: HeatProblem, terms: int = 400):
    """``T(points (M, 2), t) -> (M,)`` for the layer case, or None if the scene is not one."""
    walls = problem.walls
    if walls["bottom"] is None or walls["top"] is None or walls["left"] is not None or walls["right"] is not None:
        return None
    if isinstance(problem.initial, dict):
        return None
    k, c = problem.conductivity, problem.heat_capacity
    if not (np.all(k == k[0]) and np.all(c == c[0])):
        return None
    alpha = k[0] / c[0]
    tb, tt, t0 = walls["bottom"], walls["top"], float(problem.initial)
    length = problem.size[1]
    n = np.arange(1, terms + 1, dtype=float)
    sign = np.where(n % 2 == 0, 1.0, -1.0)
    b = 2 * (t0 - tb) * (1 - sign) / (n * np.pi) + 2 * (tt - tb) * sign / (n * np.pi)

    def solution(points: np.ndarray, t: float) -> np.ndarray:
        y = np.asarray(points, dtype=float)[:, 1]
        decay = np.exp(-(n**2) * np.pi**2 * alpha * t / length**2)
        modes = np.sin(np.outer(y, n) * np.pi / length) @ (b * decay)
        return tb + (tt - tb) * y / length + modes

    return solution
