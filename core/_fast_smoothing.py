"""Optional numba kernels for the smoothing loops of :mod:`core.smoothing` (the fast path).

Each kernel is one fused pass over the rows of a sparse operator: it reads a row's
neighbours, forms their weighted average and writes the filtered value, with no
intermediate ``L @ X`` array. One pass of ``f_c(L) = I − c L`` (eq. 7; ``L'`` for eq. 8) is

    dst[i] = src[i] + c · (Σ_j w_ij src[j] − src[i])      if row i has a neighbour,
    dst[i] = src[i]                                        otherwise,

since ``L = I − N`` with ``N`` row-stochastic (rows of isolated elements are zero in L,
see :mod:`core.operators`). Indices are 0-based rows of the operator the caller passes
(the paper's are 1-based). Kernels are compiled on first use and cached on disk
(``cache=True``), so only the very first run on a machine pays the compile.

The kernels themselves live in :mod:`core._fast_kernels`, imported on the first access
to one of them (importing numba takes ~0.3 s, which neither ``import core`` nor the
window's start-up should pay). ``AVAILABLE`` is False when numba is not installed or
``MESH_DUALITY_NO_JIT=1`` is set; :mod:`core.smoothing` then uses its pure numpy/scipy
path and numba is never imported.
"""

from __future__ import annotations

from core.jit import AVAILABLE

KERNELS = (
    "step_pad3_uniform",
    "step_pad3_weighted",
    "step_csr",
    "step_csr_uniform",
    "face_means",
    "vertex_means",
    "gather_rows",
    "scatter_rows",
    "combine_states",
    "warm_up",
)
"""Names served from :mod:`core._fast_kernels`, which is imported on the first access."""


def __getattr__(name: str):
    """Load the kernels on first use (PEP 562): importing numba costs ~0.3 s."""
    if name in KERNELS:
        if not AVAILABLE:
            if name == "warm_up":
                return _no_warm_up
            raise AttributeError(f"numba kernel {name!r} requested but numba is not available")
        from core import _fast_kernels

        value = getattr(_fast_kernels, name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _no_warm_up(names: tuple[str, ...] | None = None) -> None:
    """Nothing to compile without numba."""
