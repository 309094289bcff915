"""The numba kernels of core._mesh_kernels return what their numpy paths return: F from G
(valid and broken duals, same errors), eq. (4)'s rotated alternating sums, the operator
tables, the signed volume and the face cross products."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import numpy as np
import pytest

from core import dual as dual_module
from core import metrics
from core.dual import DualMesh, dual_mesh
from core.errors import MeshError
from core.generators import grid, icosphere, jitter, random_edge_flips, uv_torus
from core.io import read_mesh
from core.jit import mesh_kernels
from core.reconstruct import dual_topology, rotated_alternating_sum
from tests.cli_process import python_output

KERNELS = mesh_kernels()
pytestmark = pytest.mark.skipif(KERNELS is None, reason="numba not installed or switched off")

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(autouse=True)
def _kernels_at_every_size(monkeypatch):
    """The kernels serve meshes of 10^5+ faces; here they run on small ones too."""
    monkeypatch.setattr("core.jit.MIN_FACES", 0)


def _meshes():
    return {
        "cow": read_mesh(ROOT / "assets" / "cow.off"),
        "flipped": random_edge_flips(icosphere(3), 0.05, seed=3),
        "grid": jitter(grid(6, 4), 0.01),
        "torus": uv_torus(10, 7),
    }


MESHES = _meshes()


@pytest.mark.parametrize("name", sorted(MESHES))
def test_faces_from_fans_equals_numpy_path(name):
    d = dual_mesh(MESHES[name])
    fast = dual_module._faces_from_fans(d)
    slow = dual_module._faces_from_fans_numpy(d)
    np.testing.assert_array_equal(fast, slow)
    # and it is F up to a rotation of each face's corners
    f = np.asarray(MESHES[name].faces)
    rotations = np.stack([np.roll(f, -r, axis=1) for r in range(3)])
    assert np.all((rotations == fast[None]).all(axis=2).any(axis=0))


def test_broken_duals_give_the_same_errors():
    d = dual_mesh(MESHES["cow"])
    broken = d.face_indices.copy()
    broken[0] = broken[1]  # a dual vertex twice in one dual face, another in two only
    for variant in (broken, np.roll(d.face_indices, 1)):
        fans = (d.face_offsets, variant, d.face_closed, d.dual_face_vertex)
        messages = []
        for solver in (dual_module._faces_from_fans, dual_module._faces_from_fans_numpy):
            with pytest.raises(MeshError) as info:
                solver(DualMesh(d.barycenters, *fans, d.n_primal_vertices))
            messages.append(str(info.value))
        assert messages[0] == messages[1]


@pytest.mark.parametrize("name", ["cow", "flipped"])
def test_rotated_alternating_sums_equal_numpy_path(name, monkeypatch):
    topology = dual_topology(dual_mesh(MESHES[name]))
    internal = ~topology.is_boundary_vertex
    e = topology.edges[internal[topology.edges[:, 0]] & internal[topology.edges[:, 1]]]
    b = MESHES[name].face_barycenters
    fast = rotated_alternating_sum(topology, b, e[:, 0], e[:, 1])
    # (core.reconstruct is also the front door's function: patch the module itself)
    monkeypatch.setattr(sys.modules["core.reconstruct"], "mesh_kernels", lambda *_: None)
    slow = rotated_alternating_sum(topology, b, e[:, 0], e[:, 1])
    np.testing.assert_array_equal(fast, slow)


@pytest.mark.parametrize("name", sorted(MESHES))
def test_geometry_kernels_equal_numpy(name, monkeypatch):
    mesh = MESHES[name]
    volume = metrics._scaled_volume(mesh, 1.0)
    cross, area = KERNELS.face_cross(mesh.points, mesh.faces, 1.0, True)
    monkeypatch.setattr("core.metrics.mesh_kernels", lambda *_: None)
    np.testing.assert_allclose(metrics._scaled_volume(mesh, 1.0), volume, rtol=1e-13, atol=1e-15)
    p = mesh.points[mesh.faces]
    expected = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    np.testing.assert_array_equal(cross, expected)
    np.testing.assert_array_equal(area, 0.5 * np.linalg.norm(expected, axis=1))


def test_a_whole_reconstruction_is_the_same_with_and_without_kernels(monkeypatch):
    from core.io import read_mesh as read
    from core.reconstruct import reconstruct

    results = []
    for minimum in (0, 10**12):
        monkeypatch.setattr("core.jit.MIN_FACES", minimum)
        mesh = read(ROOT / "assets" / "cow.off")
        assert (mesh.topology._one_pass is None) == (minimum > 0)
        results.append(reconstruct(dual_mesh(mesh), "stable"))
    np.testing.assert_array_equal(results[0].points, results[1].points)
    np.testing.assert_array_equal(results[0].faces, results[1].faces)


@pytest.mark.slow
def test_loading_kernels_does_not_import_scipy_linalg_and_leaves_numba_whole():
    """numba's BLAS probe would import scipy.linalg (0.25 s) on its first kernel; the core
    skips that probe alone: BLAS stays usable from numba and scipy.linalg imports later."""
    code = (
        "import sys, numpy as np\n"
        "from core import _mesh_kernels as mk\n"
        "mk.topology_pass(np.array([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]]), 4)\n"
        "assert 'scipy.linalg' not in sys.modules, 'scipy.linalg imported'\n"
        "import numba.np.linalg\n"
        "numba.np.linalg.ensure_blas()  # the real probe, put back: imports scipy.linalg\n"
        "assert 'scipy.linalg' in sys.modules\n"
        "print('ok')\n"
    )
    assert python_output(code) == "ok"


@pytest.mark.slow
def test_a_cached_parallel_kernel_loads_without_the_registries_and_a_miss_still_compiles(
    tmp_path,
):
    """The first process compiles a new cached kernel (a miss: numba's own path), the
    second loads it from the disk cache without importing numba's lowering registries;
    both compute the independent sum of squares."""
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
        "from core.jit import import_numba\n"
        "import_numba()\n"
        "import squares\n"
        "value = squares.squares(np.arange(1000.0))\n"
        "hits = sum(squares.squares.stats.cache_hits.values())\n"
        "print(value, hits, 'numba.typed.typeddict' in sys.modules)\n"
    )
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    env["PYTHONPATH"] = os.pathsep.join((str(ROOT), str(tmp_path)))
    runs = [python_output(code, env).split() for _ in range(2)]
    expected = str(float(sum(i * i for i in range(1000))))
    assert runs[0] == [expected, "0", "True"]  # compiled: numba refreshed everything
    assert runs[1] == [expected, "1", "False"]  # loaded: no registry imported


@pytest.mark.slow
@pytest.mark.parametrize("freeze", [False, True])
def test_numba_is_imported_with_the_collector_paused_and_frozen_only_when_asked(freeze):
    """The collector is back on after numba's import either way; numba's objects are out
    of its reach (frozen) only when the command line asked for it."""
    code = (
        "import gc, sys\n"
        "import core.jit as jit\n"
        f"jit.FREEZE_AFTER_IMPORT = {freeze}\n"
        "before = gc.get_freeze_count()\n"
        "jit.import_numba()\n"
        "print(gc.isenabled(), before, gc.get_freeze_count() > 10_000, 'numba' in sys.modules)\n"
    )
    assert python_output(code).split() == ["True", "0", str(freeze), "True"]


def test_one_thread_here_is_per_thread_and_imports_numba_only_when_asked():
    import threading

    from core import jit

    numba = jit.import_numba()
    seen = []

    def job():
        jit.one_thread_here()
        seen.append(numba.get_num_threads())

    before = numba.get_num_threads()
    worker = threading.Thread(target=job)
    worker.start()
    worker.join()
    assert seen == [1] and numba.get_num_threads() == before  # this thread keeps its own
    code = (
        "import sys; from core import jit; jit.one_thread_here(load=False); "
        "print('numba' in sys.modules)"
    )
    assert python_output(code).strip() == "False"  # a small mesh's start-up: no numba import
