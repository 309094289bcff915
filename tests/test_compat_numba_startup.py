"""app._compat.numba_startup tunes numba when numba is imported, even after a probe.

``core.kernels`` asks ``importlib.util.find_spec("numba")`` whether numba is installed
before anything imports it; that probe goes through the same finders as an import. A fresh
process each: the patches are process-wide."""

from __future__ import annotations

import pytest

from tests.cli_process import python_output

pytestmark = pytest.mark.slow

TUNED = """
import importlib.util, sys
from mesh_duality.app._compat import numba_startup
assert numba_startup.install()
{probe}
import numba
from numba.core import caching
print(getattr(caching.Cache, "_loads_without_refresh", False),
      numba.config.THREADING_LAYER_PRIORITY[0],
      any(isinstance(f, numba_startup._NumbaHook) for f in sys.meta_path))
"""


@pytest.mark.parametrize(
    "probe",
    [
        "",
        'assert importlib.util.find_spec("numba") is not None',
        "import mesh_duality.core.kernels",
    ],
    ids=["no probe", "a find_spec probe", "core.kernels' probe"],
)
def test_numba_is_tuned_when_imported_after_a_probe(probe):
    import os

    env = {
        k: v
        for k, v in os.environ.items()
        if k
        not in ("MESH_DUALITY_NO_COMPAT", "NUMBA_THREADING_LAYER", "NUMBA_THREADING_LAYER_PRIORITY")
    }
    out = python_output(TUNED.format(probe=probe), env=env)
    # patched loads, OpenMP first (numba's own order starts with TBB), the hook gone
    assert out == "True omp False"
