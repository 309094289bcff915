"""The paper's sparse operators (eq. 5 ff., Sec. 5) against hand-computed small cases and
invariants that hold on every mesh (core.operators)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mesh_duality.core import operators as ops
from mesh_duality.core.generators import grid, icosphere, jitter, random_edge_flips, uv_torus
from mesh_duality.core.io import read_mesh
from mesh_duality.core.mesh import TriMesh

ROOT = Path(__file__).resolve().parent.parent
TETRAHEDRON = TriMesh(
    [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 2, 1], [0, 3, 2], [0, 1, 3], [1, 2, 3]]
)
MESHES = {
    "cow": read_mesh(ROOT / "assets" / "cow.off"),
    "grid": jitter(grid(5, 4), 0.02),
    "torus": uv_torus(9, 6),
    "flipped": random_edge_flips(icosphere(2), 0.1, seed=1),
}


def test_tetrahedron_operators_by_hand():
    # every vertex touches 3 faces and has 3 neighbours; every face has 3 neighbours
    third = np.full((4, 4), 1 / 3) - np.eye(4) / 3
    np.testing.assert_allclose(ops.average_vv(TETRAHEDRON).toarray(), third)
    np.testing.assert_allclose(ops.average_ff(TETRAHEDRON).toarray(), third)
    incidence = np.array([[1, 1, 1, 0], [1, 0, 1, 1], [1, 1, 0, 1], [0, 1, 1, 1]])
    np.testing.assert_array_equal(ops.incidence_vf(TETRAHEDRON).toarray(), incidence)
    np.testing.assert_allclose(ops.average_vf(TETRAHEDRON).toarray(), incidence / 3)
    np.testing.assert_allclose(ops.average_fv(TETRAHEDRON).toarray(), incidence.T / 3)
    np.testing.assert_allclose(ops.laplacian(TETRAHEDRON).toarray(), np.eye(4) - third)


def test_inverse_distance_weights_of_a_tetrahedron_by_hand():
    # vertex 0 sees 1, 2, 3 at distance 1; vertex 1 sees 0 at 1 and 2, 3 at sqrt(2)
    n_vv = ops.average_vv(TETRAHEDRON, "inverse-distance").toarray()
    np.testing.assert_allclose(n_vv[0], [0, 1 / 3, 1 / 3, 1 / 3])
    w = np.array([1.0, 1 / np.sqrt(2), 1 / np.sqrt(2)])
    np.testing.assert_allclose(n_vv[1, [0, 2, 3]], w / w.sum())


def test_a_boundary_face_averages_its_one_or_two_neighbours():
    square = TriMesh([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], [[0, 1, 2], [0, 2, 3]])
    np.testing.assert_allclose(ops.average_ff(square).toarray(), [[0, 1], [1, 0]])
    # an isolated triangle: its rows in N_FF and L' are zero (it stays where it is)
    lone = TriMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    assert ops.average_ff(lone).nnz == 0
    assert ops.dual_laplacian(lone).nnz == 0


@pytest.mark.parametrize("name", sorted(MESHES))
@pytest.mark.parametrize("weights", ops.WEIGHTS)
def test_averages_are_row_stochastic_over_the_relations(name, weights):
    mesh = MESHES[name]
    for matrix, rows in (
        (ops.average_vv(mesh, weights), mesh.vertex_valence > 0),
        (ops.average_ff(mesh, weights), np.ones(mesh.n_faces, dtype=bool)),
    ):
        np.testing.assert_allclose(np.asarray(matrix.sum(axis=1)).ravel()[rows], 1.0)
        assert matrix.diagonal().max() == 0.0 and matrix.data.min() > 0
    # N_VV's pattern is the edges, N_FF's the interior edges (each twice)
    assert ops.average_vv(mesh, weights).nnz == 2 * mesh.n_edges
    interior = mesh.n_edges - mesh.boundary_edges.shape[0]
    assert ops.average_ff(mesh, weights).nnz == 2 * interior
    pattern = ops.average_vv(mesh, weights)
    e = np.asarray(mesh.edges)
    assert np.all(np.asarray(pattern[e[:, 0], e[:, 1]]).ravel() > 0)


@pytest.mark.parametrize("name", sorted(MESHES))
def test_barycenters_and_the_average_back(name):
    mesh = MESHES[name]
    np.testing.assert_allclose(ops.average_fv(mesh) @ mesh.points, mesh.face_barycenters)
    # columns of I_VF hold each face's three vertices; N_VF's rows are 1/m_i
    np.testing.assert_array_equal(np.asarray(ops.incidence_vf(mesh).sum(axis=0)).ravel(), 3)
    vf = ops.average_vf(mesh)
    np.testing.assert_allclose(vf.data, np.repeat(1.0 / mesh.vertex_valence, mesh.vertex_valence))
    # and every row of VF holds exactly the faces that contain the vertex
    dense = ops.incidence_vf(mesh).toarray().astype(bool)
    for v in (0, mesh.n_vertices // 2, mesh.n_vertices - 1):
        expected = np.flatnonzero((np.asarray(mesh.faces) == v).any(axis=1))
        np.testing.assert_array_equal(np.flatnonzero(dense[v]), expected)


def test_n_ff_has_as_many_non_zeros_as_n_vv_on_a_closed_mesh():
    mesh = MESHES["cow"]
    assert mesh.is_closed
    assert ops.average_ff(mesh).nnz == ops.average_vv(mesh).nnz == 3 * mesh.n_faces


def test_the_relations_keep_their_order_after_the_cache_sorts_rows():
    mesh = read_mesh(ROOT / "assets" / "cow.off")
    fan = mesh.vertex_faces.indices.copy()
    ring = mesh.vertex_vertices.indices.copy()
    ops.average_vf(mesh), ops.average_vv(mesh), ops.average_fv(mesh)
    np.testing.assert_array_equal(mesh.vertex_faces.indices, fan)
    np.testing.assert_array_equal(mesh.vertex_vertices.indices, ring)
