"""``python -m app.warmup`` (run by scripts/setup.sh) leaves the numba kernels compiled."""

from __future__ import annotations

from mesh_duality.app.warmup import warm_up
from mesh_duality.core import kernels
from tests.jit import needs_jit


@needs_jit
def test_warm_up_compiles_the_smoothing_and_error_kernels():
    from mesh_duality.core import metrics

    steps = warm_up()
    assert set(steps) == {"matplotlib font cache", "numba kernels"}
    steps_kernels = (
        kernels.require("smoothing").step_pad3_uniform,
        kernels.require("smoothing").step_pad3_weighted,
    )
    for kernel in (
        *steps_kernels,
        kernels.require("smoothing").step_csr,
        kernels.require("smoothing").step_csr_uniform,
    ):
        assert kernel.signatures, kernel  # compiled for at least one signature
    compiled = metrics._numba_kernels()
    assert compiled and all(k.signatures for k in compiled)
