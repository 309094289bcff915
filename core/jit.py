"""Whether the optional numba kernels are used, and the lazily imported kernel module.

The kernels of :mod:`core._mesh_kernels` (relations, validation, geometry reductions,
operator tables) and of :mod:`core._fast_kernels` (smoothing passes) are compiled once
into numba's disk cache. Importing numba costs ~0.2 s, so nothing imports it until a
kernel is first needed. ``AVAILABLE`` is False when numba is not installed or
``MESH_DUALITY_NO_JIT=1`` is set; every caller then takes its numpy/scipy path, which
computes the same arrays (the tests compare both).
"""

from __future__ import annotations

import importlib.util
import os
from types import ModuleType

AVAILABLE = os.environ.get("MESH_DUALITY_NO_JIT", "") not in ("1", "true", "yes") and (
    importlib.util.find_spec("numba") is not None
)
"""Whether the numba kernels can be used (numba is installed and not switched off)."""


def mesh_kernels() -> ModuleType | None:
    """:mod:`core._mesh_kernels` (imported on first use), or None without numba."""
    if not AVAILABLE:
        return None
    from core import _mesh_kernels

    return _mesh_kernels
