"""The library leaves numba as it found it; the command line's start-up tuning is its own.

``core`` loads its kernels through :func:`core.kernels.load` and changes nothing of numba's
(no configuration, no patched class); only the application's entry points install
:mod:`app._compat.numba_startup`, which is checked here on its own: it still computes
what plain numba computes, and it steps aside outside the numba versions it was written for.
"""

from __future__ import annotations

import os

import pytest

from mesh_duality.core import kernels
from tests.cli_process import python_output
from tests.jit import needs_jit

pytestmark = [
    pytest.mark.slow,
    needs_jit,
]

NUMBA_STATE = """
import sys
import numba, numba.np.linalg
from numba.core import caching
print(repr(numba.config.THREADING_LAYER_PRIORITY))
print(caching.Cache.load_overload.__qualname__, caching.Cache.load_overload.__module__)
print(numba.np.linalg.ensure_blas.__module__)
print(hasattr(caching.Cache, "_loads_without_refresh"))
print(sorted(type(f).__name__ for f in sys.meta_path))
"""


def test_smoothing_a_large_mesh_leaves_numbas_state_untouched():
    """core.smooth on 10⁵+ faces (numba's kernels, loaded or compiled) leaves numba's
    threading-layer priority, its Cache.load_overload and its BLAS probe as a plain
    ``import numba`` has them, and adds no import hook."""
    plain = python_output(NUMBA_STATE)
    after_core = python_output(
        "from mesh_duality import core\n"
        "mesh = core.subdivide(core.icosphere(5), 1)\n"  # 20,480 x 4 = 81,920 faces ...
        "mesh = core.subdivide(mesh, 1)\n"  # ... x 4 = 327,680: the kernels' size
        "assert mesh.n_faces >= core.kernels.MIN_FACES\n"
        "core.smooth(mesh, 'dual', iterations=2)\n"
        "import numba\n" + NUMBA_STATE
    )
    assert after_core == plain
    assert "Cache.load_overload numba.core.caching" in plain


def test_the_command_lines_tuning_computes_what_plain_numba_computes(tmp_path):
    """With :func:`numba_startup.install`: a new cached parallel kernel is compiled (numba's
    own path, a cache miss), then loaded from the disk cache in a second process without
    numba's lowering registries; both give the sum of squares computed here."""
    (tmp_path / "squares.py").write_text(
        "import numba\n"
        "@numba.njit(parallel=True, cache=True)\n"
        "def squares(x):\n"
        "    total = 0.0\n"
        "    for i in numba.prange(x.shape[0]):\n"
        "        total += x[i] * x[i]\n"
        "    return total\n"
    )
    code = (
        "import sys, numpy as np\n"
        "from mesh_duality.app._compat import numba_startup\n"
        "assert numba_startup.install()\n"
        "import squares\n"  # imports numba: the hook tunes it
        "value = squares.squares(np.arange(1000.0))\n"
        "hits = sum(squares.squares.stats.cache_hits.values())\n"
        "print(value, hits, 'numba.typed.typeddict' in sys.modules,\n"
        "      'scipy.linalg' in sys.modules)\n"
    )
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache"), "PYTHONPATH": str(tmp_path)}
    runs = [python_output(code, env).split() for _ in range(2)]
    expected = str(float(sum(i * i for i in range(1000))))
    assert runs[0] == [expected, "0", "True", "False"]  # compiled: numba refreshed everything
    assert runs[1] == [expected, "1", "False", "False"]  # loaded: no registry, no scipy.linalg


def test_the_tuning_steps_aside_when_switched_off_or_outside_its_versions():
    """MESH_DUALITY_NO_COMPAT=1: nothing installed; a numba version outside the tested
    range: :func:`numba_startup.tune` patches nothing (the plain path)."""
    off = python_output(
        "from mesh_duality.app._compat import numba_startup\nprint(numba_startup.install())",
        {**os.environ, "MESH_DUALITY_NO_COMPAT": "1"},
    )
    assert off == "False"
    outside = python_output(
        "import numba\nfrom numba.core import caching\n"
        "from mesh_duality.app._compat import numba_startup\n"
        "numba.__version__ = '9.0.0'\n"
        "print(numba_startup.tune(numba), hasattr(caching.Cache, '_loads_without_refresh'))"
    )
    assert outside.split() == ["False", "False"]


def test_one_thread_here_is_per_thread_and_imports_numba_only_when_asked():
    """The window's jobs ask for one numba thread each: the setting holds for the thread
    that asks, not for the others; with ``load=False`` numba is not imported for it."""
    import threading

    import numba

    seen = []

    def job():
        kernels.one_thread_here()
        seen.append(numba.get_num_threads())

    before = numba.get_num_threads()
    worker = threading.Thread(target=job)
    worker.start()
    worker.join()
    assert seen == [1] and numba.get_num_threads() == before  # this thread keeps its own
    code = (
        "import sys; from mesh_duality.core import kernels; "
        "kernels.one_thread_here(load=False); print('numba' in sys.modules)"
    )
    assert python_output(code) == "False"  # a small mesh's start-up: no numba import
