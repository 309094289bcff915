"""core.numeric.unique: np.unique's answer by sorting (numpy 2.4's hash path is slow)."""

from __future__ import annotations

import numpy as np
import pytest

from mesh_duality.core.numeric import unique


@pytest.mark.parametrize("dtype", [np.int32, np.int64, np.float64])
@pytest.mark.parametrize("size", [0, 1, 2, 1000])
def test_unique_equals_numpy(dtype, size):
    rng = np.random.default_rng(size)
    values = rng.integers(0, max(size // 3, 1), size).astype(dtype)
    got = unique(values)
    np.testing.assert_array_equal(got, np.unique(values))
    assert got.dtype == np.dtype(dtype)


def test_unique_of_a_2d_array_is_of_its_flattened_values():
    values = np.array([[3, 1], [1, 2]])
    np.testing.assert_array_equal(unique(values), [1, 2, 3])


def test_dual_edges_are_each_interior_edge_once():
    """The dual graph of a closed mesh has one arc per primal edge (convention 6)."""
    from mesh_duality.core.dual import dual_mesh
    from mesh_duality.core.generators import icosphere

    mesh = icosphere(3)
    edges = dual_mesh(mesh).dual_edges
    assert edges.shape == (mesh.n_edges, 2)
    assert np.all(edges[:, 0] < edges[:, 1])
    assert np.unique(edges, axis=0).shape[0] == mesh.n_edges
    # each arc joins two faces that share an edge of the mesh
    shared = [len(set(mesh.faces[a]) & set(mesh.faces[b])) for a, b in edges[:200]]
    assert shared == [2] * 200
