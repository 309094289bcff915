"""Caches are read-only (a caller cannot poison them); results handed out are writable."""

from __future__ import annotations

from functools import cached_property

import numpy as np
import pytest
import scipy.sparse as sp

from mesh_duality.core import generators, operators
from mesh_duality.core.dual import DualMesh, dual_mesh
from mesh_duality.core.mesh import TriMesh
from mesh_duality.core.reconstruction.methods import reconstruct
from mesh_duality.core.smoothing.methods import (
    dual_smooth,
    laplacian_smooth,
    smooth,
    taubin_smooth,
)
from mesh_duality.core.topology import Topology

OPERATORS = ("incidence_vf", "average_vf", "average_fv")
WEIGHTED = ("average_vv", "average_ff", "laplacian", "dual_laplacian")


@pytest.fixture(scope="module")
def disc() -> TriMesh:
    """A mesh with boundary, so that every relation (boundary loops too) is non-empty."""
    return generators.grid(6, 5, pattern="alternating")


def arrays_in(value, label):
    if isinstance(value, np.ndarray):
        yield label, value
    elif sp.issparse(value):
        for name in ("data", "indices", "indptr"):
            yield f"{label}.{name}", getattr(value, name)
    elif isinstance(value, tuple | list):
        for i, item in enumerate(value):
            yield from arrays_in(item, f"{label}[{i}]")
    elif hasattr(value, "__dataclass_fields__"):
        for name in value.__dataclass_fields__:
            yield from arrays_in(getattr(value, name), f"{label}.{name}")


def cached_arrays(owner):
    names = [n for n, a in vars(type(owner)).items() if isinstance(a, cached_property)]
    assert names, type(owner)
    for name in names:
        yield from arrays_in(getattr(owner, name), f"{type(owner).__name__}.{name}")


def assert_unwritable(label, array):
    assert array.size, f"{label} is empty: the write would prove nothing"
    before = array.copy()
    with pytest.raises(ValueError, match="read-only"):
        array.flat[0] = array.flat[0] + 1
    np.testing.assert_array_equal(array, before, err_msg=label)


def test_every_cached_relation_and_geometry_array_is_read_only(disc):
    seen = []
    for owner in (disc, disc.topology, dual_mesh(disc)):
        for label, array in cached_arrays(owner):
            if array.size:
                assert_unwritable(label, array)
                seen.append(label)
    # the relations of Sec. 3 are among them (not a vacuous loop)
    for name in ("Topology.edges", "Topology.face_faces", "TriMesh.face_barycenters"):
        assert name in seen
    assert any(s.startswith("Topology.vertex_faces.") for s in seen)
    assert any(s.startswith("Topology.boundary_loops[") for s in seen)
    assert isinstance(disc.topology, Topology) and DualMesh


@pytest.mark.parametrize("name", OPERATORS + WEIGHTED)
def test_cached_operators_refuse_writes_to_data_indices_and_indptr(disc, name):
    weights = ("uniform", "inverse-distance") if name in WEIGHTED else ("uniform",)
    for w in weights:
        matrix = getattr(operators, name)(disc, w) if name in WEIGHTED else None
        matrix = matrix if matrix is not None else getattr(operators, name)(disc)
        for label, array in arrays_in(matrix, f"{name}({w})"):
            assert_unwritable(label, array)


@pytest.mark.parametrize("name", OPERATORS + WEIGHTED)
def test_operators_of_a_pair_are_read_only_and_leave_the_callers_arrays_alone(disc, name):
    points, faces = disc.points.copy(), disc.faces.copy()
    matrix = getattr(operators, name)((points, faces))
    for label, array in arrays_in(matrix, f"{name}(pair)"):
        assert_unwritable(label, array)
    points[0] += 1.0  # the caller's arrays stay theirs: writable, not frozen by the call
    faces[0] = faces[0, ::-1]
    np.testing.assert_array_equal(getattr(operators, name)(disc).toarray(), matrix.toarray())


def test_write_mesh_of_a_pair_leaves_the_callers_arrays_writable(disc, tmp_path):
    from mesh_duality.core.io import read_mesh, write_mesh

    points, faces = disc.points.copy(), disc.faces.copy()
    write_mesh(tmp_path / "disc.npz", (points, faces))
    points[:] = 0.0
    faces[:] = 0
    np.testing.assert_array_equal(read_mesh(tmp_path / "disc.npz").points, disc.points)


def test_writing_the_laplacian_raises_and_leaves_the_cache_right(disc):
    lap = operators.laplacian(disc)
    with pytest.raises(ValueError):
        lap.data[:] = 0
    # L = I − N_VV: rows sum to 0 and the diagonal is 1 at every referenced vertex
    again = operators.laplacian(disc.with_points(disc.points * 2.0))  # shares the topology
    assert again is lap
    np.testing.assert_allclose(np.asarray(again.sum(axis=1)).ravel(), 0.0, atol=1e-15)
    np.testing.assert_array_equal(again.diagonal(), 1.0)


@pytest.mark.parametrize(
    "run",
    [
        lambda m: taubin_smooth(m, 0.5, -0.53, 3).points,
        lambda m: laplacian_smooth(m, 0.5, 3).points,
        lambda m: dual_smooth(m, 0.5, -0.53, 3).points,
        lambda m: smooth(m, "dual", 0.5, -0.53, 3, backend="numpy").points,
    ],
)
def test_smoothed_points_are_fresh_writable_arrays(disc, run):
    first = run(disc)
    expected = first.copy()
    first += 1.0  # the issue's own example: in-place arithmetic on a result
    np.testing.assert_array_equal(run(disc), expected)  # caches and input untouched
    assert not np.shares_memory(first, disc.points)


def test_reconstruction_arrays_are_the_callers_own():
    mesh = generators.icosphere(2)
    dual = dual_mesh(mesh)  # the recovered F is cached on it
    result = reconstruct(dual, "least-squares")
    faces = result.faces.copy()
    np.testing.assert_allclose(result.points, mesh.points, atol=1e-12)
    result.points[:] = 0.0
    result.faces[:] = 0
    again = reconstruct(dual, "least-squares")
    np.testing.assert_allclose(again.points, mesh.points, atol=1e-12)
    np.testing.assert_array_equal(again.faces, faces)


def test_open3d_takes_a_result_as_it_is(disc):
    o3d = pytest.importorskip("open3d")
    vectors = o3d.utility.Vector3dVector(taubin_smooth(disc, 0.5, -0.53, 2).points)
    assert len(vectors) == disc.n_vertices
