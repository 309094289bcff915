"""core.normals: area-weighted vertex normals of every vertex or of a chosen few."""

from __future__ import annotations

import numpy as np

from mesh_duality.core import generators
from mesh_duality.core.mesh import TriMesh
from mesh_duality.core.normals import vertex_normals

# Around vertex 0: a face in z = 0 (normal +z, area 2), one in x = 0 (normal +x, area 1)
# and a zero-area face along the z axis that must not contribute; vertex 5 is in no face.
POINTS = np.array([[0, 0, 0], [2, 0, 0], [0, 2, 0], [0, 0, 1], [0, 0, 2], [5, 5, 5]], float)
FACES = [[0, 1, 2], [0, 2, 3], [0, 3, 4]]


def test_a_few_vertices_get_the_hand_computed_normals_and_the_fallback():
    mesh = TriMesh(POINTS, FACES)
    normals = vertex_normals(mesh, [5, 0, 4], fallback=(0.0, 0.0, 1.0))
    np.testing.assert_allclose(normals[1], np.array([1.0, 0.0, 2.0]) / np.sqrt(5.0))
    # vertex 4 is only in the zero-area face, vertex 5 in no face: both get the fallback
    np.testing.assert_array_equal(normals[[0, 2]], [[0.0, 0.0, 1.0], [0.0, 0.0, 1.0]])
    np.testing.assert_array_equal(vertex_normals(mesh, [5, 4]), 0.0)  # no fallback: zero


def test_a_subset_agrees_with_the_whole_mesh_in_any_order_and_with_repeats():
    mesh = generators.random_edge_flips(generators.icosphere(3), 0.08, seed=3)
    chosen = np.array([7, 0, 641, 7, 300])
    np.testing.assert_allclose(vertex_normals(mesh, chosen), vertex_normals(mesh)[chosen],
                               atol=1e-15)  # fmt: skip
    sphere = generators.icosphere(3)
    radial = sphere.points / np.linalg.norm(sphere.points, axis=1, keepdims=True)
    assert np.all(np.einsum("ij,ij->i", vertex_normals(sphere, np.arange(642)), radial) > 0.999)
    assert vertex_normals(mesh, np.array([], dtype=np.int64)).shape == (0, 3)
