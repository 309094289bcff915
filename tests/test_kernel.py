"""The kernel of N_FV: combinatorial dimension against a dense SVD, and its basis."""

from __future__ import annotations

import numpy as np
import pytest

from mesh_duality.core import generators as g
from mesh_duality.core.operators import average_fv
from mesh_duality.core.reconstruction.null_space import kernel_info, solve_from_dual


def _dense_nullity(mesh) -> int:
    n = average_fv(mesh).toarray()[:, mesh.vertex_valence > 0]
    s = np.linalg.svd(n, compute_uv=False)
    return int((s < 1e-10 * s.max()).sum()) + max(0, n.shape[1] - n.shape[0])


CASES = {
    "icosahedron": (lambda: g.icosahedron(), 0),
    "icosphere 2": (lambda: g.icosphere(2), 0),
    "octahedron": (lambda: g.octahedron(), 2),
    "subdivided octahedron": (lambda: g.subdivided_octahedron(2), 2),
    "regular grid": (lambda: g.grid(6, 5), 2),
    "alternating grid": (lambda: g.grid(6, 5, "alternating"), 2),
    "torus 9x6": (lambda: g.uv_torus(9, 6), 2),
    "torus 10x6": (lambda: g.uv_torus(10, 6), 0),
    "split icosphere": (lambda: g.split_faces(g.icosphere(1)), 1),
    "flipped torus": (lambda: g.random_edge_flips(g.uv_torus(12, 9), 0.1, 2), 0),
}


@pytest.mark.parametrize("name", list(CASES))
def test_kernel_dimension_matches_dense_svd_on_jittered_geometry(name):
    make, expected = CASES[name]
    mesh = g.jitter(make(), 0.15, seed=1)
    info = kernel_info(mesh.topology)
    assert info.dimension == expected == _dense_nullity(mesh)
    n_fv = average_fv(mesh)
    if expected:
        np.testing.assert_allclose(n_fv @ info.basis, 0.0, atol=1e-14)
        np.testing.assert_allclose(info.basis.T @ info.basis, np.eye(expected), atol=1e-12)


def test_two_components_add_their_kernels():
    a = g.octahedron()
    b = g.icosahedron()
    from mesh_duality.core import TriMesh

    both = TriMesh(np.vstack([a.points, b.points + 3]), np.vstack([a.faces, b.faces + 6]))
    info = kernel_info(both.topology)
    assert info.dimension == 2 and sorted(info.per_component.tolist()) == [0, 2]


def test_three_colouring_pattern_of_the_octahedron():
    # opposite vertices of the octahedron share a colour: kernel vectors are constant on
    # the pairs {0,1}, {2,3}, {4,5} and sum to zero over a face
    info = kernel_info(g.octahedron().topology)
    for column in info.basis.T:
        assert np.allclose(column[0], column[1]) and np.allclose(column[2], column[3])
        assert abs(column[0] + column[2] + column[4]) < 1e-14


@pytest.mark.parametrize("name", ["icosphere 2", "torus 10x6", "flipped torus"])
def test_solver_recovers_meshes_with_zero_kernel(name):
    mesh = g.jitter(CASES[name][0](), 0.2, seed=5)
    p = solve_from_dual(mesh.topology, mesh.face_barycenters)
    assert np.abs(p - mesh.points).max() < 1e-12 * mesh.bounding_box_diagonal
