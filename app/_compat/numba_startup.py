"""numba's start-up, made cheaper for the application's own processes.

Two costs of numba's first kernel call in a process that only loads cached machine code:

* ``numba.np.arraymath`` calls ``numba.np.linalg.ensure_blas`` at import, which imports
  ``scipy.linalg.cython_blas`` only to learn whether ``np.dot`` may call BLAS inside
  kernels (~0.25 s); no kernel of the core uses BLAS. The probe answers "no BLAS" during
  that one import (numba's other uses of ``ensure_blas`` keep the real one).
* Before each load from the disk cache numba calls ``target_context.refresh()``, which
  installs every typing and lowering registry (0.07–0.09 s of the first load) for code
  that is already compiled. A load needs only the runtime (NRT) the code links to, so
  ``Cache.load_overload`` initialises only that; a cache miss still compiles through
  numba's own path, which refreshes everything first.

Also numba's OpenMP threading layer is put first: it runs parallel loops launched from
several threads at once (the GUI's jobs), where trying TBB first only warns that the
installed TBB is too old. A user's ``NUMBA_THREADING_LAYER`` setting wins.

Upstream: numba does both at every start (its import cost: numba/numba#808).
Written against numba 0.60–0.68; outside that range, or when an attribute is missing,
nothing is patched. Applied by :func:`install` when numba is first imported in a process
of the command line or the window, never by the library.
"""

from __future__ import annotations

import importlib.abc
import importlib.machinery
import importlib.util
import os
import sys
from types import ModuleType

from . import enabled, within

TESTED = ((0, 60), (0, 69))
"""The numba versions ``[low, high)`` these patches were written and tested against."""
_LAYER_SETTINGS = ("NUMBA_THREADING_LAYER", "NUMBA_THREADING_LAYER_PRIORITY")


def install() -> bool:
    """Tune numba when it is imported (now, if it already is); returns whether anything
    will be done (False: switched off, numba absent)."""
    if not enabled("numba_startup") or importlib.util.find_spec("numba") is None:
        return False
    if "numba" in sys.modules:
        tune(sys.modules["numba"])
    elif not any(isinstance(f, _NumbaHook) for f in sys.meta_path):
        sys.meta_path.insert(0, _NumbaHook())
    return True


def tune(numba: ModuleType) -> bool:
    """Apply the patches to an imported ``numba``; returns whether they were applied."""
    if not within(getattr(numba, "__version__", "0"), *TESTED):
        return False
    if not any(name in os.environ for name in _LAYER_SETTINGS):
        numba.config.THREADING_LAYER_PRIORITY = ["omp", "tbb", "workqueue"]
    _import_arraymath_without_blas_probe()
    _load_cached_kernels_without_refresh()
    return True


class _NumbaHook(importlib.abc.MetaPathFinder):
    """Finds nothing itself: when ``numba`` is looked for it lets the other finders find it
    and wraps the loader, which runs :func:`tune` once the module has run, and only then
    steps out of ``sys.meta_path``. A probe (``importlib.util.find_spec("numba")``, as
    ``core.kernels`` asks whether numba is installed) executes nothing and leaves the hook
    in place for the import that follows."""

    def find_spec(self, fullname, path=None, target=None):
        if fullname != "numba":
            return None
        spec = None
        for finder in sys.meta_path:
            if finder is self or not hasattr(finder, "find_spec"):
                continue
            spec = finder.find_spec(fullname, path, target)
            if spec is not None:
                break
        if spec is None or spec.loader is None:
            return spec
        loader, hook = spec.loader, self

        class _Tuned(importlib.abc.Loader):
            def create_module(self, spec):
                return loader.create_module(spec)

            def exec_module(self, module):
                if hook in sys.meta_path:
                    sys.meta_path.remove(hook)
                loader.exec_module(module)
                tune(module)

        spec.loader = _Tuned()
        return spec


def _import_arraymath_without_blas_probe() -> None:
    if "numba.np.arraymath" in sys.modules or "scipy.linalg" in sys.modules:
        return
    import numba.np.linalg as numba_linalg

    probe = getattr(numba_linalg, "ensure_blas", None)
    if probe is None:
        return
    numba_linalg.ensure_blas = _no_blas
    try:
        import numba.np.arraymath  # noqa: F401  (reads the probe once, at import)
    finally:
        numba_linalg.ensure_blas = probe


def _no_blas() -> None:
    raise ImportError("numba's BLAS probe is skipped (no kernel of mesh-duality uses BLAS)")


def _load_cached_kernels_without_refresh() -> None:
    from numba.core import caching
    from numba.core.runtime import rtsys

    cache = caching.Cache
    if getattr(cache, "_loads_without_refresh", False) or not all(
        hasattr(cache, name)
        for name in ("load_overload", "_load_overload", "_guard_against_spurious_io_errors")
    ):
        return

    def load_overload(self, sig, target_context):
        rtsys.initialize(target_context)
        with self._guard_against_spurious_io_errors():
            return self._load_overload(sig, target_context)

    cache.load_overload = load_overload
    cache._loads_without_refresh = True
