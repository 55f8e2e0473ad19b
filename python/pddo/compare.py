"""Comparison of particle fields with grid and mesh solutions (Rust: ``pddo::compare``).

``interpolate(snapshot, points, field=None, phases=None)`` evaluates the fluid points of a
snapshot at any points by phase-aware linear moving least squares (exact for linear fields,
second order for smooth ones, no smearing across a material interface); ``Interpolator`` and
``Stencil`` build the weights once and apply them to any number of fields; ``norms(a, b,
weights=None)`` gives the L1, L2 and Linf norms of a difference.
"""

from ._pddo import compare as _native

Interpolator = _native.Interpolator
Stencil = _native.Stencil
interpolate = _native.interpolate
norms = _native.norms

__all__ = ["Interpolator", "Stencil", "interpolate", "norms"]
