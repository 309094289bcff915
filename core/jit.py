"""Whether the optional numba kernels are used, and the lazily imported kernel module.

The kernels of :mod:`core._mesh_kernels` (relations, validation, geometry reductions,
operator tables) and of :mod:`core._fast_kernels` (smoothing passes) are compiled once
into numba's disk cache. Importing numba costs ~0.2 s, so nothing imports it until a
kernel is first needed. ``AVAILABLE`` is False when numba is not installed or
``MESH_DUALITY_NO_JIT=1`` is set; every caller then takes its numpy/scipy path, which
computes the same arrays (the tests compare both).
"""

from __future__ import annotations

import gc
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


FREEZE_AFTER_IMPORT = False
"""Whether the ~10⁵ objects numba's import makes are moved out of the garbage collector's
reach once it is imported (:func:`gc.freeze`), so that no later collection walks them
again (~0.03 s of a 10⁶-face command). The command line sets it (a short process); the
GUI leaves it off, as freezing would keep whatever cyclic garbage exists then alive."""


def import_numba() -> ModuleType:
    """``numba``, imported as :func:`_import_numba` says, with the garbage collector paused
    meanwhile (and the new objects frozen after it when :data:`FREEZE_AFTER_IMPORT`)."""
    pause = "numba" not in sys.modules and gc.isenabled()
    if pause:
        gc.disable()
    try:
        return _import_numba()
    finally:
        if pause:
            if FREEZE_AFTER_IMPORT:
                gc.freeze()
            gc.enable()


def one_thread_here(load: bool = True) -> None:
    """Run the numba loops the calling thread starts on that thread only (numba's setting
    is per thread; nothing happens without numba). ``load``: import numba if it is not
    imported yet (else leave it out, as nothing then needs the setting).

    A parallel loop that also needs a second core stalls, its OpenMP threads spinning,
    whenever the GUI thread or the software rasteriser holds that core: on two cores one
    thread per job keeps a pass at its single-core cost while the views render."""
    if AVAILABLE and (load or "numba" in sys.modules):
        import_numba().set_num_threads(1)


def _import_numba() -> ModuleType:
    """``numba``, imported without letting it import ``scipy.linalg``.

    When numba's compiler first initialises (a kernel compiled or loaded from the cache),
    ``numba.np.arraymath`` calls ``numba.np.linalg.ensure_blas``, which imports
    ``scipy.linalg.cython_blas`` only to learn whether ``np.dot`` may call BLAS inside
    kernels: 0.25 s of a process's start, for nothing, as no kernel of the core uses
    BLAS. So that module is imported here with the probe answering "no BLAS" (numba's
    other uses of ``ensure_blas`` keep the real one, and nothing else is hidden: a
    ``scipy.linalg`` import on another thread meanwhile works as usual). Also, numba's
    OpenMP threading layer is tried first.
    """
    import numba

    if not any(name in os.environ for name in _LAYER_SETTINGS):
        # OpenMP first: it runs parallel loops launched from several threads at once (the
        # GUI's jobs), and trying TBB first only warns here that its version is too old
        numba.config.THREADING_LAYER_PRIORITY = ["omp", "tbb", "workqueue"]  # type: ignore[attr-defined]
    if "numba.np.arraymath" not in sys.modules and "scipy.linalg" not in sys.modules:
        import numba.np.linalg as numba_linalg

        probe = numba_linalg.ensure_blas
        numba_linalg.ensure_blas = _no_blas
        try:
            import numba.np.arraymath  # (reads the probe once, at import)
        finally:
            numba_linalg.ensure_blas = probe
    _load_cached_kernels_without_refresh()
    return numba


def _load_cached_kernels_without_refresh() -> None:
    """Let numba load a cached kernel without first refreshing its compiler's registries.

    Before each load from the disk cache numba calls ``target_context.refresh()``, which
    imports and installs every typing and lowering registry (numba.cpython.*, numba.np.*,
    typed containers, jitclass…): 0.07–0.09 s of the first load, for machine code that is
    already compiled. A load needs only the runtime (NRT) that the code links to, so that
    is all it initialises now; a cache miss still compiles through numba's own path, which
    refreshes everything first. Left as numba has it when its cache class is not the one
    this was written against (numba 0.60–0.6x).
    """
    from numba.core import caching
    from numba.core.runtime import rtsys

    cache = caching.Cache
    if getattr(cache, "_loads_without_refresh", False) or not all(
        hasattr(cache, name)
        for name in ("load_overload", "_load_overload", "_guard_against_spurious_io_errors")
    ):
        return

    def load_overload(self: caching.Cache, sig: object, target_context: object) -> object:
        rtsys.initialize(target_context)
        with self._guard_against_spurious_io_errors():
            return self._load_overload(sig, target_context)

    cache.load_overload = load_overload  # type: ignore[method-assign]
    cache._loads_without_refresh = True  # type: ignore[attr-defined]


def _no_blas() -> None:
    raise ImportError("numba's BLAS probe is skipped (no kernel of the core uses BLAS)")
