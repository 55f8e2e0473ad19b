"""The pddo Python package (python/, built by maturin into .venv by scripts/setup.sh): scene
round trip and overrides, SceneError messages (the CLI's, key included), run / open and the
numpy shapes of the snapshots, the comparison interpolator and norms."""

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import pddo

REPO = Path(__file__).resolve().parents[2]
BAD = sorted((REPO / "tests/scenes/bad").glob("*.toml"))
PDDO_BIN = Path(os.environ.get("PDDO_BIN", REPO / "target/release/pddo"))


def small_scene():
    scene = pddo.Scene.load(REPO / "cases/conduction_inclusion.toml")
    scene.set("domain.spacing", 5.76e-3 / 16)
    scene.set("run.end_time", 0.02)
    return scene


def test_scene_round_trip_and_overrides():
    scene = pddo.Scene.load(REPO / "cases/marangoni_layer.toml")
    again = pddo.Scene.from_toml(scene.to_toml(), str(scene.source))
    assert again == scene
    assert again.to_toml() == scene.to_toml()
    scene.set("domain.spacing", 4.5e-5)
    scene.set("fluids.right.density", 500)
    scene.set("walls.top.temperature", "insulated")
    scene.set("run.outputs", ["hdf5"])
    assert scene.domain["spacing"] == 4.5e-5
    assert [f["density"] for f in scene.fluids] == [250.0, 500.0]
    assert scene.walls["top"]["temperature"] == "insulated"
    assert scene.run["outputs"] == ["hdf5"]
    assert "\nspacing = 0.000045\n" in scene.to_toml()
    assert pddo.Scene.from_toml(scene.to_toml(), str(scene.source)) == scene


def test_effects_fluids_and_regions_are_readable():
    scene = pddo.Scene.load(REPO / "cases/conduction_inclusion.toml")
    assert scene.name == "conduction_inclusion"
    assert scene.effects == {"heat": {}}
    assert [f["name"] for f in scene.fluids] == ["matrix", "inclusion"]
    assert scene.fluids[1]["conductivity"] == pytest.approx(2.4e-5)
    assert scene.regions[0]["circle"]["radius"] == pytest.approx(1.44e-3)
    assert scene.initial["temperature"]["gradient"] == [0.0, 200.0]
    assert scene.output_times() == pytest.approx(np.linspace(0, 0.1, 11).tolist())
    assert scene.to_dict()["domain"]["horizon"] == 3.0


@pytest.mark.parametrize("path", BAD, ids=[p.stem for p in BAD])
def test_bad_scenes_raise_the_cli_message(path):
    expected = path.read_text().splitlines()[0].removeprefix("# error: ")
    with pytest.raises(pddo.SceneError) as raised:
        pddo.Scene.load(path)
    error = raised.value
    assert str(error) == f"{path}: {expected}"
    assert str(error).startswith(f"{error.file}: {error.key}: ")
    assert expected == f"{error.key}: {error.message}"
    if PDDO_BIN.exists():
        cli = subprocess.run([str(PDDO_BIN), "check", str(path)], capture_output=True, text=True)
        assert cli.returncode == 2
        assert cli.stderr.strip() == f"error: {error}"


def test_bad_overrides_name_the_key_and_leave_the_scene_unchanged():
    scene = pddo.Scene.load(REPO / "cases/marangoni_layer.toml")
    before = scene.to_toml()
    cases = [
        ("domain.spacing", -1.0, "domain.spacing", "must be > 0"),
        ("domain.spacingg", 1.0, "domain.spacingg", "unknown key"),
        ("fluids.nobody.density", 1.0, "fluids.nobody.density", "nobody"),
        ("walls.top.temperature", "hot", "walls.top.temperature", "insulated"),
    ]
    for key, value, error_key, fragment in cases:
        with pytest.raises(pddo.SceneError) as raised:
            scene.set(key, value)
        assert raised.value.key == error_key, str(raised.value)
        assert fragment in str(raised.value)
        assert str(raised.value).startswith(f"{REPO / 'cases/marangoni_layer.toml'}: {error_key}: ")
        assert "--set" not in raised.value.key
    assert scene.to_toml() == before


def test_run_returns_numpy_snapshots(tmp_path):
    scene = small_scene()
    result = pddo.run(scene, out=tmp_path / "run", progress=False)
    summary = result.summary
    assert summary["status"] == "ok" and summary["name"] == "conduction_inclusion"
    n = summary["points"]["fluid"] + summary["points"]["wall"]
    assert summary["points"]["fluid"] == 16 * 16
    np.testing.assert_allclose(result.times, [0.0, 0.01, 0.02], atol=1e-15)
    assert len(result) == 3
    snap = result.snapshot(-1)
    assert snap.time == pytest.approx(0.02)
    assert result.snapshot(0).step == 0 and snap.step == summary["steps"]
    assert snap.position.shape == (n, 2) and snap.position.dtype == np.float64
    assert snap.kind.shape == (n,) and snap.kind.dtype == np.uint8
    assert snap.phase.shape == (n,) and snap.phase.dtype == np.uint8
    assert snap["temperature"].shape == (n,) and snap.field_names == ["temperature"]
    assert int((snap.kind == 0).sum()) == 256
    assert set(np.unique(snap.phase[snap.kind == 0])) == {0, 1}
    with pytest.raises(IndexError):
        result.snapshot(3)
    with pytest.raises(KeyError):
        snap["velocity"]
    # the same data read back from the HDF5 file
    opened = pddo.open(tmp_path / "run")
    assert opened.scene == result.scene
    np.testing.assert_array_equal(opened.times, result.times)
    for i in range(len(result)):
        a, b = result.snapshot(i), opened.snapshot(i)
        np.testing.assert_array_equal(a.position, b.position)
        np.testing.assert_array_equal(a["temperature"], b["temperature"])
    assert opened.summary["steps"] == summary["steps"]
    assert (tmp_path / "run/conduction_inclusion.pvd").exists()


def test_run_without_out_and_open_errors(tmp_path):
    result = pddo.run(small_scene(), progress=False)
    assert result.out is None and len(result) == 3
    with pytest.raises(OSError, match="no .h5 file"):
        pddo.open(tmp_path)


def test_open_names_the_lock_of_a_file_being_written(tmp_path):
    import h5py

    pddo.run(small_scene(), out=tmp_path / "run", progress=False)
    path = tmp_path / "run/conduction_inclusion.h5"
    with h5py.File(path, "a"):
        with pytest.raises(OSError, match=r"conduction_inclusion\.h5: locked by the process writing it"):
            pddo.open(tmp_path / "run")
    assert len(pddo.open(tmp_path / "run")) == 3


def test_open_skips_a_half_written_snapshot(tmp_path):
    import shutil

    import h5py

    result = pddo.run(small_scene(), out=tmp_path / "run", progress=False)
    stopped = tmp_path / "stopped"
    stopped.mkdir()
    partial = stopped / ".conduction_inclusion.h5.partial"
    shutil.copy(tmp_path / "run/conduction_inclusion.h5", partial)
    with h5py.File(partial, "a") as f:
        # a group without its `time` attribute, as a failed write leaves it
        half = f["snapshots"].create_group("000003")
        half["position"] = f["snapshots/000002/position"][()]
    opened = pddo.open(stopped)
    assert len(opened) == 3
    np.testing.assert_array_equal(opened.times, result.times)


def test_interpolate_is_exact_for_a_linear_field():
    scene = pddo.Scene.load(REPO / "cases/conduction_inclusion.toml")
    scene.set("domain.spacing", 5.76e-3 / 24)
    scene.set("run.end_time", 0.0)
    snap = pddo.run(scene, progress=False).snapshot(0)
    rng = np.random.default_rng(5)
    points = rng.uniform(0.0, 5.76e-3, size=(300, 2))
    values = pddo.compare.interpolate(snap, points, "temperature")
    assert values.shape == (300,)
    np.testing.assert_allclose(values, 290.0 + 200.0 * (points[:, 1] - 2.88e-3), rtol=0, atol=1e-9)
    every = pddo.compare.interpolate(snap, points)
    assert list(every) == ["temperature"]
    np.testing.assert_array_equal(every["temperature"], values)


def test_interpolator_phase_aware_and_norms():
    g = (np.arange(20) + 0.5) / 20
    x, y = (a.ravel() for a in np.meshgrid(g, g))
    positions = np.column_stack([x, y])
    phases = (x > 0.5).astype(np.uint8)
    values = np.where(phases == 0, 1 + x + y, 10 + 3 * x - 2 * y)
    interpolator = pddo.compare.Interpolator(positions, phases, 0.05)
    q = np.array([[0.45, 0.3], [0.55, 0.3]])
    stencil = interpolator.weights(q, np.array([0, 1], dtype=np.uint8))
    np.testing.assert_allclose(stencil.apply(values), [1.75, 11.05], atol=1e-10)
    assert len(stencil) == 2 and stencil.fallbacks == 0
    with pytest.raises(ValueError):
        stencil.apply(values[:-1])
    with pytest.raises(ValueError):
        pddo.compare.Interpolator(positions[:, :1])
    n = pddo.compare.norms(np.array([1.0, 2.0, 3.0, 4.0]), np.array([1.0, 1.0, 3.0, 1.0]))
    assert n == pytest.approx({"l1": 1.0, "l2": np.sqrt(2.5), "linf": 3.0})
    with pytest.raises(ValueError, match="different lengths"):
        pddo.compare.norms(np.zeros(2), np.zeros(3))
