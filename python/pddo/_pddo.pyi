"""Type stubs of the native module pddo._pddo (python/src)."""

from collections.abc import Iterator
from os import PathLike
from typing import Any, Optional, Sequence, Union, final, overload

import numpy as np
import numpy.typing as npt

from . import compare as compare

__all__ = [
    "SceneError",
    "NumericalFailure",
    "__version__",
    "Scene",
    "Snapshot",
    "Result",
    "SnapshotIter",
    "run",
    "open",
    "equilibrium",
    "fit_circle",
    "compare",
]
__version__: str

class SceneError(ValueError):
    """A problem in a scene or an override: ``FILE: KEY: MESSAGE``."""

    file: str
    key: str
    message: str

class NumericalFailure(RuntimeError):
    """A NaN or a blow-up during a run."""

@final
class Scene:
    """A validated pddo scene (the CLI's validation)."""

    @staticmethod
    def load(path: Union[str, PathLike[str]], overrides: Optional[Sequence[str]] = None) -> "Scene":
        """Read and validate a scene file; ``overrides`` are "KEY=VALUE" strings as ``--set``.
        FileNotFoundError when there is no such file."""
    @staticmethod
    def from_toml(text: str, source: str = "<string>") -> "Scene":
        """Parse and validate scene text; ``source`` names the file in errors."""
    def set(self, key: str, value: Any) -> None:
        """Set a dotted key (``domain.spacing``, ``fluids.right.density``) to a number, bool, str,
        list, dict, numpy scalar or array, and validate again; raises SceneError (the scene is
        then unchanged)."""
    def to_toml(self) -> str:
        """The resolved scene as TOML, defaults filled in."""
    def to_dict(self) -> dict[str, Any]:
        """The resolved scene as nested dicts and lists."""
    def output_times(self) -> list[float]:
        """Snapshot times: 0, every output_interval, end_time."""
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def domain(self) -> dict[str, Any]: ...
    @property
    def walls(self) -> dict[str, dict[str, Any]]: ...
    @property
    def fluids(self) -> list[dict[str, Any]]: ...
    @property
    def regions(self) -> list[dict[str, Any]]: ...
    @property
    def initial(self) -> dict[str, Any]: ...
    @property
    def effects(self) -> dict[str, dict[str, Any]]:
        """Enabled effects only: {name: settings}."""
    @property
    def numerics(self) -> dict[str, Any]: ...
    @property
    def run(self) -> dict[str, Any]: ...
    def __eq__(self, other: object, /) -> bool: ...

@final
class Snapshot:
    """All points at one output time."""

    spacing: float
    @property
    def time(self) -> float: ...
    @property
    def step(self) -> Optional[int]:
        """Steps taken to reach `time` (None in files written before pddo stored it)."""
    @property
    def position(self) -> npt.NDArray[np.float64]:
        """(N, 2) positions (m)."""
    @property
    def kind(self) -> npt.NDArray[np.uint8]:
        """(N,) 0 fluid, 1 fictitious wall point."""
    @property
    def phase(self) -> npt.NDArray[np.uint8]:
        """(N,) index into the scene's fluids."""
    @property
    def fields(self) -> dict[str, npt.NDArray[np.float64]]:
        """{name: (N,) or (N, 2)}."""
    @property
    def field_names(self) -> list[str]: ...
    def __getitem__(self, name: str, /) -> npt.NDArray[Any]: ...
    def __len__(self) -> int: ...

@final
class SnapshotIter:
    """Iterator over a Result's snapshots."""

    def __iter__(self) -> "SnapshotIter": ...
    def __next__(self) -> Snapshot: ...

@final
class Result:
    """A finished run: a sequence of its snapshots."""

    out: Optional[str]
    @property
    def scene(self) -> Scene: ...
    @property
    def summary(self) -> dict[str, Any]:
        """summary.json."""
    @property
    def times(self) -> npt.NDArray[np.float64]: ...
    def snapshot(self, i: int) -> Snapshot:
        """Snapshot i (negative from the end); IndexError out of range."""
    def __len__(self) -> int: ...
    @overload
    def __getitem__(self, index: int, /) -> Snapshot: ...
    @overload
    def __getitem__(self, index: slice, /) -> list[Snapshot]: ...
    def __iter__(self) -> Iterator[Snapshot]: ...
    def __reversed__(self) -> Iterator[Snapshot]: ...

def run(scene: Scene, out: Optional[Union[str, PathLike[str]]] = None, progress: bool = True) -> Result:
    """Run to the end time (GIL released); HDF5 is always written (a temporary directory without
    ``out``). Raises SceneError, NumericalFailure or OSError; Ctrl-C ends the run after its
    current step with a final snapshot (summary.json "status": "interrupted") and raises
    KeyboardInterrupt."""

def open(run: Union[str, PathLike[str]]) -> Result:
    """Read a finished run: its directory (NAME.h5, summary.json) or its ``.h5`` file;
    FileNotFoundError when there is no such path."""

def equilibrium(times: npt.NDArray[np.float64], values: npt.NDArray[np.float64]) -> Optional[dict[str, Any]]:
    """The equilibrium of a decaying oscillation (a damped-sinusoid fit after t_end / 4, else the
    mean over whole periods or the last quarter): {"value", "method", "window", and for the fit
    "period", "decay", "amplitude", "rms"}; None when no late sample is finite."""

def fit_circle(points: npt.ArrayLike) -> Optional[tuple[npt.NDArray[np.float64], float]]:
    """Kasa's algebraic least-squares circle through (K, 2) points (``src/contact_angle.rs``, the
    fit behind ``summary.json``'s contact angle): (centre (2,), radius); None for fewer than 3
    points, collinear points or no real circle. ValueError for another shape or a non-finite
    coordinate."""
