"""The analytic conduction series of `pddo.analytic`: each kind of solution satisfies its wall
conditions, the heat equation (finite differences in space and time at interior points) and its
initial condition (at a small time, away from the walls); its truncation is below 1e-9 K; the
shipped scenes get the solution they are written for, and the scenes without one get None."""

import numpy as np
import pytest

import pddo
from pddo import analytic
from pddo.heat import HeatProblem

REPO = __import__("pathlib").Path(__file__).resolve().parents[2]
ALPHA = 1e-6
SIZE = (0.012, 0.004)


def problem(walls, initial=300.0, size=SIZE, conductivity=(1.0,), regions=()):
    """A one-fluid heat problem (rho cp = 1e6, alpha = 1e-6 for k = 1) with these walls."""
    sides = {side: None for side in ("bottom", "top", "left", "right")}
    sides.update(walls)
    k = np.array(conductivity, dtype=float)
    return HeatProblem(
        size=size,
        spacing=size[0] / 30,
        conductivity=k,
        heat_capacity=np.full(len(k), 1e6),
        fluid_names=[f"f{i}" for i in range(len(k))],
        regions=list(regions),
        walls=sides,
        initial=initial,
        output_times=np.array([0.0, 1.0, 2.0]),
    )


LINEAR_X = {"value": 305.0, "at": [0.006, 0.002], "gradient": [400.0, 0.0]}
LINEAR_Y = {"value": 302.0, "at": [0.006, 0.001], "gradient": [0.0, -900.0]}
CASES = {
    "bar along x": problem({"left": 300.0, "right": 310.0}),
    "layer along y": problem({"bottom": 289.0, "top": 291.0}, initial=289.0),
    "bar, linear start": problem({"left": 300.0, "right": 310.0}, initial=LINEAR_X),
    "left Dirichlet, uniform": problem({"left": 310.0}),
    "right Dirichlet, linear": problem({"right": 310.0}, initial=LINEAR_X),
    "bottom Dirichlet, linear": problem({"bottom": 290.0}, initial=LINEAR_Y),
    "top Dirichlet, uniform": problem({"top": 280.0}),
    "plate right-top": problem({"right": 310.0, "top": 310.0}),
    "plate left-bottom": problem({"left": 295.0, "bottom": 295.0}),
    "plate left-top": problem({"left": 320.0, "top": 320.0}),
}


def box_points(size, count=9, margin=0.0):
    lx, ly = size
    xs = np.linspace(margin * lx, (1 - margin) * lx, count)
    ys = np.linspace(margin * ly, (1 - margin) * ly, count)
    gx, gy = np.meshgrid(xs, ys)
    return np.column_stack([gx.ravel(), gy.ravel()])


def wall_points(side, size, count=11):
    lx, ly = size
    s = np.linspace(0.1, 0.9, count)
    return {
        "left": np.column_stack([np.zeros(count), s * ly]),
        "right": np.column_stack([np.full(count, lx), s * ly]),
        "bottom": np.column_stack([s * lx, np.zeros(count)]),
        "top": np.column_stack([s * lx, np.full(count, ly)]),
    }[side]


INWARD = {"left": (1, 0), "right": (-1, 0), "bottom": (0, 1), "top": (0, -1)}


@pytest.mark.parametrize("name", list(CASES))
def test_series_satisfies_its_wall_conditions(name):
    p = CASES[name]
    exact = analytic.solution(p)
    assert exact is not None, name
    spread = 10.0 / min(p.size)  # K/m: the scale of the gradients here
    for t in (0.5, 2.0, 8.0):
        for side, value in p.walls.items():
            on = wall_points(side, p.size)
            if value is not None:
                # Dirichlet: the wall value, to the truncation
                assert np.abs(exact(on, t) - value).max() < 1e-9, (name, side, t)
            else:
                # insulated: the one-sided second-order normal derivative vanishes
                h = 1e-6 * min(p.size)
                d = np.array(INWARD[side], dtype=float) * h
                derivative = (-3 * exact(on, t) + 4 * exact(on + d, t) - exact(on + 2 * d, t)) / (2 * h)
                assert np.abs(derivative).max() < 1e-4 * spread, (name, side, t, np.abs(derivative).max())


@pytest.mark.parametrize("name", list(CASES))
def test_series_satisfies_the_heat_equation(name):
    """dT/dt = alpha laplacian T at interior points: central differences with h = L / 1000 in
    space and dt = t / 1000 in time, residual below 1e-5 of max |alpha laplacian T|."""
    p = CASES[name]
    exact = analytic.solution(p)
    points = box_points(p.size, margin=0.05)
    h = min(p.size) / 1000
    for t in (0.5, 2.0, 8.0):
        dt = t / 1000
        rate = (exact(points, t + dt) - exact(points, t - dt)) / (2 * dt)
        centre = exact(points, t)
        laplacian = sum(
            exact(points + np.array(d) * h, t) + exact(points - np.array(d) * h, t) - 2 * centre for d in ((1, 0), (0, 1))
        ) / h**2
        scale = np.abs(ALPHA * laplacian).max()
        assert scale > 1e-6, (name, t)  # still evolving: the check is not trivial
        assert np.abs(rate - ALPHA * laplacian).max() < 1e-5 * scale, (name, t)


@pytest.mark.parametrize("name", list(CASES))
def test_series_starts_from_the_initial_field(name):
    """At t with sqrt(alpha t) = L / 1000, points 50 diffusion lengths from every wall hold the
    initial field (to 1e-8 K); at t = 0 the solution is the initial field inside and the wall
    value on the Dirichlet walls."""
    p = CASES[name]
    exact = analytic.solution(p)
    t = (min(p.size) / 1000) ** 2 / ALPHA
    points = box_points(p.size, margin=0.05)
    expected = p.initial_at(points[:, 0], points[:, 1])
    assert np.abs(exact(points, t) - expected).max() < 1e-8, name
    assert np.abs(exact(points, 0.0) - expected).max() < 1e-12, name
    for side, value in p.walls.items():
        if value is not None:
            assert np.abs(exact(wall_points(side, p.size), 0.0) - value).max() < 1e-12, (name, side)


@pytest.mark.parametrize("name", list(CASES))
def test_truncation_is_below_1e_9_kelvin(name):
    """The default truncation against a series with a 1e-15 K tail, at early and late times."""
    p = CASES[name]
    exact = analytic.solution(p)
    points = box_points(p.size, count=15)
    for t in (0.05, 1.0, 20.0):
        assert np.abs(exact(points, t) - exact(points, t, tolerance=1e-15)).max() < 1e-9, (name, t)


def test_layer_series_matches_the_spec_formula():
    """The y case is the §6.4 series: b_n = 2 (T_0 - T_b)(1 - (-1)^n) / (n pi) + 2 (T_t - T_b)(-1)^n / (n pi)."""
    p = CASES["layer along y"]
    tb, tt, t0, length = 289.0, 291.0, 289.0, p.size[1]
    n = np.arange(1, 4001, dtype=float)
    sign = np.where(n % 2 == 0, 1.0, -1.0)
    b = 2 * (t0 - tb) * (1 - sign) / (n * np.pi) + 2 * (tt - tb) * sign / (n * np.pi)
    points = box_points(p.size)
    for t in (0.2, 3.0):
        y = points[:, 1]
        spec = tb + (tt - tb) * y / length + np.sin(np.outer(y, n) * np.pi / length) @ (
            b * np.exp(-(n**2) * np.pi**2 * ALPHA * t / length**2)
        )
        assert np.abs(analytic.layer_solution(p)(points, t) - spec).max() < 1e-10


def test_plate_is_the_product_of_two_bars():
    """The 2D product against the 1D series of each direction for a unit start."""
    p = CASES["plate right-top"]
    exact = analytic.solution(p)
    x = analytic.solution(problem({"right": 0.0}, initial=1.0))
    y = analytic.solution(problem({"top": 0.0}, initial=1.0))
    points = box_points(p.size)
    for t in (0.3, 4.0):
        assert np.abs(exact(points, t) - (310.0 - 10.0 * x(points, t) * y(points, t))).max() < 1e-9


@pytest.mark.parametrize(
    "walls, initial, extra",
    [
        ({"left": 300.0, "top": 310.0}, 300.0, {}),  # adjacent walls at different temperatures
        ({"left": 310.0, "top": 310.0}, LINEAR_X, {}),  # the product with a linear start
        ({"left": 300.0, "right": 310.0, "top": 310.0}, 300.0, {}),  # three Dirichlet walls
        ({}, 300.0, {}),  # no Dirichlet wall
        ({"left": 300.0, "right": 310.0}, LINEAR_Y, {}),  # gradient across the bar
        ({"bottom": 300.0}, LINEAR_X, {}),  # gradient across the 1D direction
        (
            {"left": 300.0, "right": 310.0},
            300.0,
            {"conductivity": (1.0, 2.0), "regions": [{"fluid": "f1", "circle": {"center": [0.006, 0.002], "radius": 0.001}}]},
        ),  # two materials
    ],
)
def test_scenes_without_a_series_get_none(walls, initial, extra):
    assert analytic.solution(problem(walls, initial=initial, **extra)) is None


def test_an_unpainted_second_fluid_keeps_the_series():
    assert analytic.solution(problem({"left": 300.0, "right": 310.0}, conductivity=(1.0, 2.0))) is not None


@pytest.mark.parametrize(
    "case, kind",
    [
        ("marangoni_layer", "1D series, Dirichlet-Dirichlet along y"),
        ("conduction_bar", "1D series, Dirichlet-Dirichlet along x"),
        ("conduction_plate", "2D product"),
        ("conduction_inclusion", None),
    ],
)
def test_shipped_scenes(case, kind):
    p = HeatProblem.from_scene(pddo.Scene.load(REPO / f"cases/{case}.toml"))
    exact = analytic.solution(p)
    if kind is None:
        assert exact is None
        return
    assert exact.description.startswith(kind)
    centres = p.cell_centres()
    values = exact(centres, p.output_times[-1])
    low = min(v for v in p.walls.values() if v is not None)
    high = max(v for v in p.walls.values() if v is not None)
    start = float(p.initial)
    assert np.all(values >= min(low, start) - 1e-9) and np.all(values <= max(high, start) + 1e-9)
