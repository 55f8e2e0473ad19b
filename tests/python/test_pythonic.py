"""The bindings follow Python's conventions: numpy values in Scene.set, a Result that is a
sequence of snapshots, pddo.open on a directory or a .h5 file, ValueError and
FileNotFoundError, readable reprs, any input refused with SceneError (never a crash), and
stubs that stubtest finds exact.
"""

import collections.abc
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import pddo

REPO = Path(__file__).resolve().parents[2]


def small_scene():
    scene = pddo.Scene.load(REPO / "cases/conduction_inclusion.toml")
    scene.set("domain.spacing", 5.76e-3 / 16)
    scene.set("run.end_time", 0.02)
    return scene


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    return pddo.run(small_scene(), out=tmp_path_factory.mktemp("run") / "run", progress=False)


def test_set_takes_numpy_scalars_and_arrays():
    scene = pddo.Scene.load(REPO / "cases/static_drop.toml")
    scene.set("domain.wall_layers", np.int64(4))
    assert scene.domain["wall_layers"] == 4
    scene.set("domain.spacing", np.float32(0.03125))
    assert scene.domain["spacing"] == pytest.approx(0.03125)
    scene.set("regions.0.circle.center", np.array([0.5, 0.4]))
    assert scene.regions[0]["circle"]["center"] == [0.5, 0.4]
    scene.set("effects.gravity", {"acceleration": np.array([0.0, -9.81])})
    assert scene.effects["gravity"]["acceleration"] == [0.0, -9.81]


@pytest.mark.parametrize(
    "value, fragment",
    [
        (None, "cannot write a NoneType"),
        (object(), "cannot write a object"),
        (2**70, "does not fit in 64 bits"),
        ({1: 2.0}, "dict key must be a str"),
    ],
)
def test_a_value_that_is_no_scene_value_raises_scene_error(value, fragment):
    scene = pddo.Scene.load(REPO / "cases/static_drop.toml")
    with pytest.raises(pddo.SceneError) as raised:
        scene.set("domain.spacing", value)
    assert raised.value.key == "domain.spacing"
    assert fragment in str(raised.value)


def test_a_value_nested_ten_thousand_deep_is_refused():
    deep = 1.0
    for _ in range(10_000):
        deep = [deep]
    scene = pddo.Scene.load(REPO / "cases/static_drop.toml")
    with pytest.raises(pddo.SceneError, match="nests deeper than"):
        scene.set("domain.size", deep)


def test_scene_error_is_a_value_error_and_a_missing_file_is_not_found(tmp_path):
    assert issubclass(pddo.SceneError, ValueError)
    with pytest.raises(FileNotFoundError) as raised:
        pddo.Scene.load(tmp_path / "nothing.toml")
    assert raised.value.filename == str(tmp_path / "nothing.toml")
    with pytest.raises(FileNotFoundError):
        pddo.open(tmp_path / "no-run")


def test_a_result_is_a_sequence_of_snapshots(result):
    assert isinstance(result, collections.abc.Sequence)
    snapshots = list(result)
    assert len(snapshots) == len(result) == 3
    assert [s.time for s in snapshots] == list(result.times)
    assert result[-1].time == result.snapshot(2).time
    assert [s.time for s in result[::2]] == [result.times[0], result.times[2]]
    assert [s.time for s in reversed(result)] == list(result.times[::-1])
    with pytest.raises(IndexError):
        result[3]
    with pytest.raises(TypeError):
        result["temperature"]


def test_open_takes_the_directory_or_the_h5_file(result):
    by_dir = pddo.open(result.out)
    by_file = pddo.open(Path(result.out) / "conduction_inclusion.h5")
    assert len(by_dir) == len(by_file) == len(result)
    assert by_file.summary["steps"] == result.summary["steps"]
    np.testing.assert_array_equal(by_file[-1]["temperature"], result[-1]["temperature"])


def test_reprs_read_as_python(result):
    assert repr(result) == f"<pddo.Result conduction_inclusion: 3 snapshots from '{result.out}'>"
    assert repr(result[0]).startswith("<pddo.Snapshot t=0 s, ")
    assert "Some(" not in repr(result) and "e0" not in repr(result[0])
    assert repr(result.scene).startswith("<pddo.Scene conduction_inclusion from '")
    assert "effects ['heat']" in repr(result.scene)


def test_stubtest_finds_the_stubs_exact(tmp_path):
    check = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "pddo._pddo", "pddo.compare"],
        capture_output=True, text=True, cwd=tmp_path, timeout=600,
    )
    assert check.returncode == 0, check.stdout + check.stderr
