"""The optional numba kernels: whether they are used, and the one loader of their modules.

=====================  =====================================================================
module                 what its kernels compute
=====================  =====================================================================
``kernels.mesh``       the one-pass relations (:mod:`core.topology`), validation, geometry
                       reductions of :class:`core.TriMesh`, F from G and eq. (4)'s sums
``kernels.engines``    the smoothing engines' tables (:mod:`core.smoothing.engines`)
``kernels.smoothing``  fused passes of f_c(L) = I − c L (eq. 7; L' for eq. 8)
``kernels.metrics``    the error vectors d_v, d_n of :func:`core.metrics.fast_error_arrays`
=====================  =====================================================================

Every kernel is compiled once into numba's disk cache (``cache=True``; the decorators are
set up in :mod:`core.kernels._compile` alone) and computes what the numpy/scipy path of its
caller computes (the tests compare both). Importing numba takes ~0.3 s, so nothing imports
it until :func:`load` is first asked for a module. ``AVAILABLE`` is False when numba is not
installed or ``MESH_DUALITY_NO_JIT=1`` is set; every caller then takes its numpy path.

Nothing here changes numba's own state: no configuration, no patched internals. The
command line and the window may tune numba's start-up for their own process
(:mod:`app._compat.numba_startup`); a program that imports the library does not get that.
"""

from __future__ import annotations

import importlib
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

MODULES = ("mesh", "engines", "smoothing", "metrics")
"""The kernel modules :func:`load` serves."""


def load(name: str, n_faces: int | None = None) -> ModuleType | None:
    """The kernel module ``core.kernels.<name>`` (imported on first use) for a job on
    ``n_faces`` faces, or None without numba or below :data:`MIN_FACES` (``None``: whatever
    the size)."""
    if name not in MODULES:
        raise ValueError(f"no kernel module {name!r} (one of {', '.join(MODULES)})")
    if not AVAILABLE or (n_faces is not None and n_faces < MIN_FACES):
        return None
    return importlib.import_module(f"{__name__}.{name}")


def require(name: str) -> ModuleType:
    """The kernel module ``core.kernels.<name>``, for a caller that chose the numba backend
    (raises :class:`RuntimeError` when numba is not available)."""
    module = load(name)
    if module is None:
        raise RuntimeError(f"numba kernels {name!r} requested but numba is not available")
    return module


def one_thread_here(load: bool = True) -> None:
    """Run the numba loops the calling thread starts on that thread only (numba's setting
    is per thread; nothing happens without numba). ``load``: import numba if it is not
    imported yet (else leave it out, as nothing then needs the setting).

    A parallel loop that also needs a second core stalls, its OpenMP threads spinning,
    whenever the GUI thread or the software rasteriser holds that core: on two cores one
    thread per job keeps a pass at its single-core cost while the views render."""
    if AVAILABLE and (load or "numba" in sys.modules):
        import numba

        numba.set_num_threads(1)
