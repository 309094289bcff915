"""When the tests of the numba kernels are skipped: only when ``MESH_DUALITY_NO_JIT``
switches the kernels off on purpose. numba is a dependency, so a missing or broken numba
fails (at the import below, or in the tests), it does not turn them into skips."""

from __future__ import annotations

import os

import pytest

SWITCHED_OFF = os.environ.get("MESH_DUALITY_NO_JIT", "") in ("1", "true", "yes")
"""The switch of :data:`core.kernels.AVAILABLE`, without its "numba is installed" half."""

if not SWITCHED_OFF:
    import numba  # noqa: F401  (a broken install fails here)

needs_jit = pytest.mark.skipif(
    SWITCHED_OFF, reason="numba kernels switched off (MESH_DUALITY_NO_JIT)"
)
