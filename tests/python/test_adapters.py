"""The FiPy and scikit-fem adapters against the analytic series of spec §6.4, exact steady
states of two materials (harmonic face means / element-wise coefficients), and energy
conservation in an insulated box with the 10x inclusion."""

from pathlib import Path

import numpy as np
import pytest

import pddo
import pddo.fipy
import pddo.skfem
from pddo.analytic import layer_solution
from pddo.heat import HeatProblem

REPO = Path(__file__).resolve().parents[2]
L = 5.76e-3
ADAPTERS = [pddo.fipy, pddo.skfem]


def scene(name, cells, *overrides):
    s = pddo.Scene.load(REPO / "cases" / name)
    s.set("domain.spacing", L / cells)
    for key, value in overrides:
        s.set(key, value)
    return s


def layer_error(adapter, cells):
    s = scene("marangoni_layer.toml", cells)
    exact = layer_solution(HeatProblem.from_scene(s))
    solution = adapter.setup(s, steps_per_output=20).run()
    assert solution.temperature.shape == (11, len(solution.points))
    return np.abs(solution.temperature[-1] - exact(solution.points, 0.1)).max()


@pytest.mark.parametrize("adapter", ADAPTERS, ids=["fipy", "skfem"])
def test_layer_matches_the_series_and_converges(adapter):
    errors = [layer_error(adapter, n) for n in (16, 32)]
    print(adapter.__name__, "max |T - series| (K) at L/16, L/32:", errors)
    # measured 4.6e-4 / 1.2e-4 (FiPy), 5.1e-4 / 1.2e-4 (scikit-fem): second order
    assert errors[1] < 2e-4
    assert errors[0] / errors[1] > 3.0


def test_series_matches_its_initial_and_steady_states():
    problem = HeatProblem.from_scene(scene("marangoni_layer.toml", 16))
    exact = layer_solution(problem)
    y = np.linspace(0.1, 0.9, 9) * L
    points = np.column_stack([np.full_like(y, L / 2), y])
    # at t = 0 the solution is the limit t -> 0+: the initial field inside the box
    np.testing.assert_allclose(exact(points[:5], 0.0), 289.424, atol=1e-12)
    np.testing.assert_allclose(exact(points, 100.0), 289.424 + 1.152 * y / L, atol=1e-12)
    assert layer_solution(HeatProblem.from_scene(scene("conduction_inclusion.toml", 16))) is None


@pytest.mark.parametrize("adapter", ADAPTERS, ids=["fipy", "skfem"])
def test_layered_materials_reach_the_exact_steady_state(adapter):
    # k 1.2e-6 below y = L/2, 4.8e-6 above: T piecewise linear with a continuous flux
    s = scene("conduction_layered.toml", 16, ("run.end_time", 50.0), ("run.output_interval", 50.0))
    solution = adapter.setup(s, steps_per_output=8, startup=8).run()
    k1, k2, tb, tt = 1.2e-6, 4.8e-6, 289.424, 290.576
    q = (tt - tb) / (L / 2 / k1 + L / 2 / k2)
    y = solution.points[:, 1]
    exact = np.where(y <= L / 2, tb + q * y / k1, tb + q * L / 2 / k1 + q * (y - L / 2) / k2)
    np.testing.assert_allclose(solution.temperature[-1], exact, rtol=0, atol=1e-9)


@pytest.mark.parametrize("adapter", ADAPTERS, ids=["fipy", "skfem"])
def test_insulated_inclusion_conserves_energy(adapter):
    s = scene(
        "conduction_inclusion.toml",
        16,
        ("walls.bottom.temperature", "insulated"),
        ("walls.top.temperature", "insulated"),
        ("run.end_time", 0.02),
    )
    model = adapter.setup(s, steps_per_output=10)
    solution = model.run()
    if adapter is pddo.fipy:
        capacity = np.asarray(model.heat_capacity.value) * (L / 16) ** 2
        energy = solution.temperature @ capacity
    else:
        energy = solution.temperature @ (model.M @ np.ones(model.M.shape[0]))
    assert np.abs(energy / energy[0] - 1).max() < 1e-12
    assert np.ptp(solution.temperature[-1]) < np.ptp(solution.temperature[0])


def test_material_maps_match_the_pddo_points():
    s = scene("conduction_inclusion.toml", 16, ("run.end_time", 0.0))
    snap = pddo.run(s, progress=False).snapshot(0)
    fluid = snap.kind == 0
    order = np.lexsort((snap.position[fluid, 0], snap.position[fluid, 1]))
    model = pddo.fipy.setup(s)
    np.testing.assert_array_equal(model.phase, snap.phase[fluid][order])
    np.testing.assert_array_equal(pddo.skfem.setup(s).element_phase, snap.phase[fluid][order])


def test_non_heat_scenes_are_refused():
    s = pddo.Scene.load(REPO / "cases/hydrostatic.toml")
    with pytest.raises(ValueError, match="heat without flow"):
        pddo.fipy.setup(s)
    with pytest.raises(ValueError, match="steps_per_output"):
        pddo.skfem.setup(scene("marangoni_layer.toml", 8), steps_per_output=0)
