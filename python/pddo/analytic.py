"""Analytic conduction solutions of the heat scenes that have one, by eigenfunction series.

A scene qualifies when the box holds one material (diffusivity alpha = k / (rho cp)) and its walls
and initial field are one of: a 1D problem with Dirichlet walls on both ends of one direction
and the other two insulated; a 1D problem with one Dirichlet wall and three insulated; the 2D
product of two adjacent Dirichlet walls at one T_w with a uniform start. Anything else has no
solution here: ``solution`` returns None.

At each t > 0 a series keeps the fewest terms whose neglected tail is below ``tolerance``
(default 1e-11 K), so the truncation error is below 1e-9 K; at t <= 0 the solution is the limit
t -> 0+. The series and their coefficients: ``docs/crosschecks.md``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .heat import HeatProblem

MAX_TERMS = 200_000
AXES = {"left": 0, "right": 0, "bottom": 1, "top": 1}
OPPOSITE = {"left": "right", "right": "left", "bottom": "top", "top": "bottom"}
_CHUNK = 4_000_000  # points x terms evaluated at once


@dataclass
class Series1D:
    """``steady(u) + sum_n c_n sin(k_n u) exp(-k_n^2 alpha t)`` on 0 <= u <= L along an axis.

    u = s (the coordinate along ``axis`` from the left / bottom wall) or, when ``flip``, L - s.
    ``offset + slope u`` is the steady part; ``wavenumber(n)`` and ``coefficient(n)`` give k_n
    and c_n for an integer array n >= 1; ``dirichlet`` lists the u (0 and / or L) where the series
    holds its wall value."""

    axis: int
    length: float
    alpha: float
    flip: bool
    offset: float
    slope: float
    wavenumber: Callable[[np.ndarray], np.ndarray]
    coefficient: Callable[[np.ndarray], np.ndarray]
    initial: Callable[[np.ndarray], np.ndarray]
    dirichlet: tuple[float, ...]
    kind: str

    def coordinate(self, points: np.ndarray) -> np.ndarray:
        s = np.asarray(points, dtype=float)[:, self.axis]
        return self.length - s if self.flip else s

    def terms(self, t: float, tolerance: float) -> int:
        """The fewest terms whose neglected tail is below ``tolerance`` at time t > 0."""
        rate = self.alpha * t
        exponent = 50.0 + np.log1p(abs(self.coefficient(np.array([1]))[0]) + 1.0 / tolerance)
        candidates = int(min(MAX_TERMS, np.ceil(np.sqrt(exponent / rate) * self.length / np.pi) + 2))
        n = np.arange(1, candidates + 1)
        size = np.abs(self.coefficient(n)) * np.exp(-self.wavenumber(n) ** 2 * rate)
        tail = np.cumsum(size[::-1])[::-1]  # tail[i] = sum of terms i + 1 .. candidates
        beyond = np.append(tail[1:], 0.0)  # what is dropped when keeping i + 1 terms
        keep = np.flatnonzero(beyond < tolerance)
        return int(keep[0] + 1) if len(keep) else candidates

    def __call__(self, points: np.ndarray, t: float, tolerance: float = 1e-11) -> np.ndarray:
        u = self.coordinate(points)
        if t <= 0:
            values = self.initial(u)
            for wall in self.dirichlet:
                on = np.abs(u - wall) <= 1e-12 * self.length
                values[on] = self.offset + self.slope * wall
            return values
        n = np.arange(1, self.terms(t, tolerance) + 1)
        k = self.wavenumber(n)
        weights = self.coefficient(n) * np.exp(-(k**2) * self.alpha * t)
        values = self.offset + self.slope * u
        step = max(1, _CHUNK // len(n))
        for start in range(0, len(u), step):
            part = u[start : start + step]
            values[start : start + step] += np.sin(np.outer(part, k)) @ weights
        return values


def dirichlet_dirichlet(axis: int, length: float, alpha: float, ta: float, tb: float, p0: float, g: float) -> Series1D:
    """Dirichlet T_a at s = 0 and T_b at s = L; initial p0 + g s."""
    p = p0 - ta
    q = g - (tb - ta) / length

    def wavenumber(n):
        return n * np.pi / length

    def coefficient(n):
        k = wavenumber(n)
        sign = np.where(n % 2 == 0, 1.0, -1.0)
        return (2.0 / length) * (p * (1.0 - sign) / k - q * length * sign / k)

    return Series1D(
        axis=axis,
        length=length,
        alpha=alpha,
        flip=False,
        offset=ta,
        slope=(tb - ta) / length,
        wavenumber=wavenumber,
        coefficient=coefficient,
        initial=lambda u: p0 + g * u,
        dirichlet=(0.0, length),
        kind="Dirichlet-Dirichlet",
    )


def dirichlet_insulated(axis: int, length: float, alpha: float, tw: float, p0: float, g: float, flip: bool) -> Series1D:
    """Dirichlet T_w at u = 0, insulated at u = L; initial p0 + g u (u from the Dirichlet wall)."""
    p = p0 - tw
    q = g

    def wavenumber(n):
        return (n - 0.5) * np.pi / length

    def coefficient(n):
        lam = wavenumber(n)
        sign = np.where(n % 2 == 0, -1.0, 1.0)  # (-1)^(n + 1) = sin(l_n L)
        return (2.0 / length) * (p / lam + q * sign / lam**2)

    return Series1D(
        axis=axis,
        length=length,
        alpha=alpha,
        flip=flip,
        offset=tw,
        slope=0.0,
        wavenumber=wavenumber,
        coefficient=coefficient,
        initial=lambda u: p0 + g * u,
        dirichlet=(0.0,),
        kind="Dirichlet-insulated",
    )


class Solution:
    """``T(points (M, 2), t) -> (M,)``: a 1D series, or the product T_w + (T_0 - T_w) X Y."""

    def __init__(self, factors: list[Series1D], wall: float | None = None, start: float | None = None):
        self.factors = factors
        self.wall = wall
        self.start = start

    @property
    def description(self) -> str:
        names = "xy"
        parts = [f"{f.kind} along {names[f.axis]}" for f in self.factors]
        if len(parts) == 1:
            return f"1D series, {parts[0]}"
        return f"2D product T_w + (T_0 - T_w) X Y of {parts[0]} and {parts[1]}"

    def terms(self, t: float, tolerance: float = 1e-11) -> list[int]:
        """The number of terms of each factor at time t > 0."""
        per = tolerance if len(self.factors) == 1 else tolerance / (2.0 * abs(self.start - self.wall) + 1e-300)
        return [f.terms(t, per) for f in self.factors]

    def __call__(self, points: np.ndarray, t: float, tolerance: float = 1e-11) -> np.ndarray:
        if len(self.factors) == 1:
            return self.factors[0](points, t, tolerance)
        per = tolerance / (2.0 * abs(self.start - self.wall) + 1e-300)
        x, y = (f(points, t, per) for f in self.factors)
        return self.wall + (self.start - self.wall) * x * y


def single_material(problem: HeatProblem) -> float | None:
    """alpha = k / (rho cp) when every fluid painted in the box has the same k and rho cp."""
    index = {name: i for i, name in enumerate(problem.fluid_names)}
    used = sorted({0, *(index[r["fluid"]] for r in problem.regions)})
    k, c = problem.conductivity[used], problem.heat_capacity[used]
    if not (np.all(k == k[0]) and np.all(c == c[0])):
        return None
    return float(k[0] / c[0])


def linear_along(problem: HeatProblem, axis: int) -> tuple[float, float] | None:
    """(T at s = 0, dT/ds) of the initial field when it depends on s along ``axis`` only."""
    initial = problem.initial
    if not isinstance(initial, dict):
        return float(initial), 0.0
    g, at = initial["gradient"], initial["at"]
    if g[1 - axis] != 0.0:
        return None
    return float(initial["value"] - g[axis] * at[axis]), float(g[axis])


def solution(problem: HeatProblem) -> Solution | None:
    """The analytic solution of a heat problem, or None when it has none here."""
    alpha = single_material(problem)
    if alpha is None:
        return None
    walls = problem.walls
    dirichlet = sorted(side for side, value in walls.items() if value is not None)
    if len(dirichlet) == 2 and dirichlet[1] == OPPOSITE[dirichlet[0]]:
        axis = AXES[dirichlet[0]]
        start = linear_along(problem, axis)
        if start is None:
            return None
        low, high = ("left", "right") if axis == 0 else ("bottom", "top")
        series = dirichlet_dirichlet(axis, problem.size[axis], alpha, walls[low], walls[high], *start)
        return Solution([series])
    if len(dirichlet) == 1:
        (side,) = dirichlet
        axis = AXES[side]
        start = linear_along(problem, axis)
        if start is None:
            return None
        return Solution([_towards(side, problem.size[axis], alpha, walls[side], *start)])
    if len(dirichlet) == 2:
        value = walls[dirichlet[0]]
        if walls[dirichlet[1]] != value or isinstance(problem.initial, dict):
            return None
        t0 = float(problem.initial)
        by_axis = sorted(dirichlet, key=lambda s: AXES[s])
        factors = [_towards(side, problem.size[AXES[side]], alpha, 0.0, 1.0, 0.0) for side in by_axis]
        return Solution(factors, wall=value, start=t0)
    return None


def _towards(side: str, length: float, alpha: float, tw: float, p0: float, g: float) -> Series1D:
    """The Dirichlet-insulated series with its Dirichlet wall on ``side``; the initial field
    p0 + g s in the box coordinate s, rewritten in u (the distance from that wall)."""
    axis = AXES[side]
    if side in ("left", "bottom"):
        return dirichlet_insulated(axis, length, alpha, tw, p0, g, flip=False)
    return dirichlet_insulated(axis, length, alpha, tw, p0 + g * length, -g, flip=True)


def layer_solution(problem: HeatProblem):
    """The solution of a layer between Dirichlet bottom and top walls (insulated sides), or
    None for any other scene: the y case of ``solution`` (spec §6.4)."""
    walls = problem.walls
    if walls["bottom"] is None or walls["top"] is None or walls["left"] is not None or walls["right"] is not None:
        return None
    return solution(problem)


__all__ = ["Series1D", "Solution", "dirichlet_dirichlet", "dirichlet_insulated", "layer_solution", "solution"]
