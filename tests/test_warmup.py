"""``python -m mesh_duality.app.warmup`` (scripts/setup.sh runs it) leaves the kernels compiled."""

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


@needs_jit
def test_the_first_command_after_an_install_compiles_the_kernels_once_and_says_so(
    tmp_path, monkeypatch
):
    """No stamp in the user's cache folder (a fresh install): the kernels are compiled
    with a line before and after; the stamp then makes the next run skip it."""
    from mesh_duality.app import warmup

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    lines: list[str] = []
    assert warmup.stamp_path().parent == tmp_path / "mesh-duality"
    assert warmup.ensure_kernels(lines.append)
    assert lines[0].startswith("mesh-duality: compiling the numba kernels once")
    assert lines[1].startswith("mesh-duality: kernels ready in ")
    assert warmup.stamp_path().exists()
    assert not warmup.ensure_kernels(lines.append) and len(lines) == 2
