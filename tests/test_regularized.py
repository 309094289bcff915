"""Regularized least squares (eq. 6 + α‖LP‖²) against dense solves on small meshes."""

from __future__ import annotations

import numpy as np
import pytest

from mesh_duality.core import TriMesh
from mesh_duality.core import generators as g
from mesh_duality.core.dual import dual_mesh
from mesh_duality.core.reconstruction.methods import dual_topology
from mesh_duality.core.reconstruction.regularized import (
    _corner,
    l_curve,
    regularized_points,
    smallest_singular_value,
)


def dense_n_fv(faces: np.ndarray, n_vertices: int) -> np.ndarray:
    """N_FV by hand: 1/3 at the three corners of each face."""
    n = np.zeros((faces.shape[0], n_vertices))
    for f, (i, j, k) in enumerate(faces):
        n[f, [i, j, k]] = 1.0 / 3.0
    return n


def dense_laplacian(faces: np.ndarray, n_vertices: int) -> np.ndarray:
    """L = I − D⁻¹A of the edge graph by hand (zero rows for unreferenced vertices)."""
    adjacency = np.zeros((n_vertices, n_vertices))
    for i, j, k in faces:
        for a, b in ((i, j), (j, k), (k, i)):
            adjacency[a, b] = adjacency[b, a] = 1.0
    degree = adjacency.sum(axis=1)
    lap = np.zeros_like(adjacency)
    used = degree > 0
    lap[used] = np.eye(n_vertices)[used] - adjacency[used] / degree[used, None]
    return lap


@pytest.fixture(scope="module")
def mesh():
    return g.jitter(g.random_edge_flips(g.icosphere(2), 0.1, seed=3), 0.1, seed=3)


def _topology(mesh):
    return dual_topology(dual_mesh(mesh))


@pytest.mark.parametrize("solver", ["direct", "cg"])
@pytest.mark.parametrize("alpha", [0.0, 1e-3, 0.5])
def test_regularized_solution_equals_the_dense_normal_equations(mesh, solver, alpha):
    n = dense_n_fv(mesh.faces, mesh.n_vertices)
    lap = dense_laplacian(mesh.faces, mesh.n_vertices)
    noisy = mesh.face_barycenters + np.random.default_rng(1).normal(
        scale=1e-2, size=(mesh.n_faces, 3)
    )
    expected = np.linalg.solve(n.T @ n + alpha * lap.T @ lap, n.T @ noisy)
    points, info = regularized_points(_topology(mesh), noisy, alpha, solver=solver)
    np.testing.assert_allclose(points, expected, rtol=0, atol=1e-10)
    assert info["solver"].startswith("direct" if solver == "direct" else "conjugate")


@pytest.mark.parametrize("solver", ["direct", "cg"])
def test_alpha_zero_rebuilds_the_mesh_from_its_exact_dual(mesh, solver):
    points, _ = regularized_points(_topology(mesh), mesh.face_barycenters, 0.0, solver=solver)
    assert np.abs(points - mesh.points).max() <= 1e-9 * mesh.bounding_box_diagonal


def test_an_unreferenced_vertex_gets_zero_and_changes_no_other(mesh):
    extra = TriMesh(np.vstack([mesh.points, [[5.0, 5.0, 5.0]]]), mesh.faces)
    noisy = mesh.face_barycenters + 1e-3
    with_extra, _ = regularized_points(_topology(extra), noisy, 0.1)
    without, _ = regularized_points(_topology(mesh), noisy, 0.1)
    assert np.all(with_extra[-1] == 0.0)
    np.testing.assert_allclose(with_extra[:-1], without, rtol=0, atol=1e-12)


def test_smallest_singular_value_matches_a_dense_svd(mesh):
    n = dense_n_fv(mesh.faces, mesh.n_vertices)
    expected = np.linalg.svd(n, compute_uv=False).min()
    assert smallest_singular_value(_topology(mesh)) == pytest.approx(expected, rel=1e-8)


def test_a_three_colourable_mesh_has_sigma_min_zero():
    octahedron = g.octahedron()
    assert smallest_singular_value(_topology(octahedron)) == 0.0


def test_the_l_curve_corner_of_a_symmetric_l_is_at_its_middle():
    """(log(1 + α), log(1 + 1/α)) is symmetric about α = 1, where it bends most."""
    alphas = np.logspace(-4, 4, 33)
    _, chosen = _corner(alphas, 1.0 + alphas, 1.0 + 1.0 / alphas)
    assert chosen == pytest.approx(1.0)


def test_the_l_curve_trades_residual_for_smoothness(mesh):
    noisy = mesh.face_barycenters + np.random.default_rng(2).normal(
        scale=1e-2, size=(mesh.n_faces, 3)
    )
    curve = l_curve(_topology(mesh), noisy)
    assert np.all(np.diff(curve.residual_norms) >= -1e-12)  # ρ(α) non-decreasing
    assert np.all(np.diff(curve.smoothness_norms) <= 1e-12)  # η(α) non-increasing
    assert curve.alpha in curve.alphas


def test_the_l_curve_above_its_size_rule_is_traced_on_a_patch_with_its_own_data(monkeypatch):
    """Above L_CURVE_MAX_FACES the curve is that of a face-connected piece of at most that
    many faces, fed the piece's own entries of B: checked against dense solves on the
    sub-mesh of exactly those faces (vertices re-indexed by hand)."""
    from scipy.sparse.csgraph import connected_components

    from mesh_duality.core.reconstruction import regularized

    mesh = g.random_edge_flips(g.icosphere(2), 0.1, seed=3)  # 320 faces
    noisy = mesh.face_barycenters + np.random.default_rng(4).normal(
        scale=1e-3, size=(mesh.n_faces, 3)
    )
    topology = _topology(mesh)
    whole = l_curve(topology, noisy)
    assert (whole.patch, whole.n_faces) == (False, 320)
    monkeypatch.setattr(regularized, "L_CURVE_MAX_FACES", 60)
    curve = l_curve(topology, noisy)
    assert curve.patch and 10 <= curve.n_faces <= 60
    _, chosen = regularized.face_patch(topology, 60)
    assert chosen.shape[0] == curve.n_faces and 0 in chosen
    sub = mesh.faces[chosen]
    used = np.unique(sub)
    local = np.searchsorted(used, sub)
    # one piece: the faces' edge adjacency has a single component
    pairs = [
        (a, b)
        for a in range(len(sub))
        for b in range(len(sub))
        if a != b and len(set(sub[a]) & set(sub[b])) == 2
    ]
    adjacency = np.zeros((len(sub), len(sub)))
    for a, b in pairs:
        adjacency[a, b] = 1
    assert connected_components(adjacency, directed=False)[0] == 1
    n_fv = dense_n_fv(local, used.shape[0])
    lap = dense_laplacian(local, used.shape[0])
    b = noisy[chosen]
    for alpha, rho, eta in zip(
        curve.alphas, curve.residual_norms, curve.smoothness_norms, strict=True
    ):
        p = np.linalg.solve(n_fv.T @ n_fv + alpha * lap.T @ lap, n_fv.T @ b)
        assert rho == pytest.approx(np.linalg.norm(n_fv @ p - b), rel=1e-6, abs=1e-12)
        assert eta == pytest.approx(np.linalg.norm(lap @ p), rel=1e-6, abs=1e-12)
