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
import sys
from types import ModuleType

AVAILABLE = os.environ.get("MESH_DUALITY_NO_JIT", "") not in ("1", "true", "yes") and (
    importlib.util.find_spec("numba") is not None
)
"""Whether the numba kernels can be used (numba is installed and not switched off)."""


MIN_FACES = 100_000
"""Below this many faces the relation and geometry passes take their numpy path: it needs
milliseconds there, less than importing numba and loading a cached kernel (~0.3 s), so a
small mesh (the window's default cow) never imports numba for them."""


def mesh_kernels(n_faces: int | None = None) -> ModuleType | None:
    """:mod:`core._mesh_kernels` (imported on first use) for a job on ``n_faces`` faces, or
    None without numba or below :data:`MIN_FACES` (``None``: whatever the size)."""
    if not AVAILABLE or (n_faces is not None and n_faces < MIN_FACES):
        return None
    from core import _mesh_kernels

    return _mesh_kernels


_LAYER_SETTINGS = ("NUMBA_THREADING_LAYER", "NUMBA_THREADING_LAYER_PRIORITY")


def import_numba() -> ModuleType:
    """``numba``, imported without letting it import ``scipy.linalg``.

    When numba's compiler first initialises (a kernel compiled or loaded from the cache),
    ``numba.np.arraymath`` imports ``scipy.linalg.cython_blas`` only to learn whether
    ``np.dot`` can call BLAS inside kernels: 0.25 s of a process's start, for nothing, as
    no kernel of the core uses BLAS. So the module is imported here with ``scipy.linalg``
    hidden (numba then records "no BLAS" for ``np.dot`` in kernels), and put back at
    once; a ``scipy.linalg`` that is already imported is left as it is.
    """
    import numba

    if not any(name in os.environ for name in _LAYER_SETTINGS):
        # OpenMP first: it runs parallel loops launched from several threads at once (the
        # GUI's jobs), and trying TBB first only warns here that its version is too old
        numba.config.THREADING_LAYER_PRIORITY = ["omp", "tbb", "workqueue"]  # type: ignore[attr-defined]
    if "numba.np.arraymath" not in sys.modules and "scipy.linalg" not in sys.modules:
        sys.modules["scipy.linalg"] = None  # type: ignore[assignment]  # import -> ImportError
        try:
            import numba.np.arraymath
        finally:
            del sys.modules["scipy.linalg"]
    return numba
