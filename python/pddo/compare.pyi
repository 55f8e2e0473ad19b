from typing import Any, Optional, final

import numpy as np
import numpy.typing as npt

from ._pddo import Snapshot

__all__ = ["Interpolator", "Stencil", "interpolate", "norms"]

@final
class Stencil:
    fallbacks: int
    def apply(self, values: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
    def __len__(self) -> int: ...

@final
class Interpolator:
    spacing: float
    def __new__(
        cls,
        positions: npt.NDArray[np.float64],
        phases: Optional[npt.NDArray[np.uint8]] = None,
        spacing: Optional[float] = None,
    ) -> "Interpolator": ...
    def weights(self, points: npt.NDArray[np.float64], phases: Optional[npt.NDArray[np.uint8]] = None) -> Stencil: ...

def interpolate(
    snapshot: Snapshot,
    points: npt.NDArray[np.float64],
    field: Optional[str] = None,
    phases: Optional[npt.NDArray[np.uint8]] = None,
) -> Any: ...
def norms(
    a: npt.NDArray[np.float64], b: npt.NDArray[np.float64], weights: Optional[npt.NDArray[np.float64]] = None
) -> dict[str, float]: ...
