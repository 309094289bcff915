"""``python -m app.warmup`` (run by scripts/setup.sh) leaves the numba kernels compiled."""

from __future__ import annotations

import pytest

from app.warmup import warm_up
from core import _fast_smoothing as fast


@pytest.mark.skipif(not fast.AVAILABLE, reason="numba is not installed or MESH_DUALITY_NO_JIT")
def test_warm_up_compiles_the_smoothing_and_error_kernels():
    from core import metrics

    steps = warm_up()
    assert set(steps) == {"matplotlib font cache", "numba kernels"}
    steps_kernels = (fast.step_pad3_uniform, fast.step_pad3_weighted)
    for kernel in (*steps_kernels, fast.step_csr, fast.step_csr_uniform):
        assert kernel.signatures, kernel  # compiled for at least one signature
    kernels = metrics._numba_kernels()
    assert kernels and all(k.signatures for k in kernels)
