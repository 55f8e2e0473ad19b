"""pddo: the PDDO particle solver from Python.

Scenes (``Scene.load``, ``scene.set``, ``scene.to_toml``), runs (``run`` -> ``Result`` with
``summary``, ``times`` and ``snapshot(i)`` as numpy arrays; ``open(out_dir)`` reads a finished run
back from its HDF5 file), the comparison interpolator and norms (``pddo.compare``), the
equilibrium of an oscillating series (``equilibrium``) and the circle fit of the contact-angle
measurement (``fit_circle``), both the Rust code. The models of the cross-checks:
``pddo.fipy.setup(scene)`` (finite volumes) and ``pddo.skfem.setup(scene)`` (finite elements) of
heat conduction, ``pddo.openfoam`` (interFoam cases from scenes) and ``pddo.foamrun`` (running
and reading them); the checks themselves are ``pddo.checks`` (``python -m pddo.checks``, what
``pddo crosscheck`` runs).

Errors in scenes raise ``SceneError`` (a ``ValueError``) with the message of the command line,
``FILE: KEY: MESSAGE``; a missing file raises ``FileNotFoundError``; a NaN or blow-up during a
run raises ``NumericalFailure``. A ``Result`` is a sequence of its ``Snapshot`` objects.
"""

import collections.abc as _abc

from ._pddo import (
    NumericalFailure,
    Result,
    Scene,
    SceneError,
    Snapshot,
    __version__,
    equilibrium,
    fit_circle,
    open,
    run,
)
from . import compare

# a Result is a sequence of its snapshots (len, [i], [a:b], iteration, in, reversed)
_abc.Sequence.register(Result)

__all__ = [
    "NumericalFailure",
    "Result",
    "Scene",
    "SceneError",
    "Snapshot",
    "__version__",
    "compare",
    "equilibrium",
    "fit_circle",
    "open",
    "run",
]
