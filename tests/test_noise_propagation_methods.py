"""Noise through every reconstruction method: linearity, dense references, odd meshes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mesh_duality.core import TriMesh
from mesh_duality.core import generators as g
from mesh_duality.core.io import read_mesh
from mesh_duality.core.reconstruction.noise import LINEAR_METHODS, NOISE_METHODS, noise_propagation
from tests.test_regularized import dense_n_fv

ASSETS = Path(__file__).resolve().parent.parent / "assets"


@pytest.fixture(scope="module")
def mesh():
    return g.jitter(g.random_edge_flips(g.icosphere(3), 0.05, seed=2), 0.1, seed=2)


@pytest.mark.parametrize("method", LINEAR_METHODS)
@pytest.mark.parametrize("target", ["seeds", "dual-vertex", "all"])
def test_error_is_exactly_linear_for_paper_stable_and_least_squares(mesh, method, target):
    """Doubling e (or σ, same random seed) doubles every d_v, to 1e-6 relative."""
    one = noise_propagation(mesh, target, epsilon=1e-6, seed=7, method=method)
    two = noise_propagation(
        mesh, target, epsilon=2e-6, seed=7, method=method, dual_vertex=one.dual_vertex
    )
    assert one.c_v > 0
    np.testing.assert_allclose(two.d_v, 2.0 * one.d_v, rtol=1e-6, atol=1e-6 * one.c_v)
    assert two.amplification == pytest.approx(one.amplification, rel=1e-6)


def test_least_squares_deviation_equals_a_dense_least_squares_solve(mesh):
    result = noise_propagation(mesh, "all", sigma=1e-5, seed=3, method="least-squares")
    delta_b = np.random.default_rng(3).normal(scale=1e-5, size=(mesh.n_faces, 3))
    expected = np.linalg.lstsq(dense_n_fv(mesh.faces, mesh.n_vertices), delta_b, rcond=None)[0]
    np.testing.assert_allclose(result.d_v, np.linalg.norm(expected, axis=1), rtol=1e-8)
    assert result.amplification == pytest.approx(result.c_v / np.abs(delta_b).max())
    assert not result.has_depth and result.alpha is None


def test_least_squares_seed_target_perturbs_the_fans_the_seeds_come_from(mesh):
    """Like for like: δB = e on every face at v or w; dense least squares of that δB."""
    e = 1e-6
    result = noise_propagation(mesh, "seeds", epsilon=e, method="least-squares")
    v, w = result.seed_edge
    delta_b = np.zeros((mesh.n_faces, 3))
    delta_b[np.any((mesh.faces == v) | (mesh.faces == w), axis=1)] = e
    expected = np.linalg.lstsq(dense_n_fv(mesh.faces, mesh.n_vertices), delta_b, rcond=None)[0]
    np.testing.assert_allclose(result.d_v, np.linalg.norm(expected, axis=1), rtol=1e-8)
    assert "VF(v) ∪ VF(w)" in result.perturbation


def test_regularized_at_alpha_zero_is_least_squares(mesh):
    lsq = noise_propagation(mesh, "all", sigma=1e-4, method="least-squares")
    reg = noise_propagation(mesh, "all", sigma=1e-4, method="regularized", alpha=0.0)
    np.testing.assert_allclose(reg.d_v, lsq.d_v, rtol=0, atol=1e-10)
    assert (reg.alpha, reg.alpha_choice) == (0.0, "given")


def test_regularized_without_alpha_reports_the_l_curve_choice(mesh):
    reg = noise_propagation(mesh, "all", sigma=1e-2, method="regularized")
    assert reg.alpha_choice == "l-curve" and 1e-8 <= reg.alpha <= 1e2


def test_on_the_cow_least_squares_amplifies_a_thousand_times_less_than_the_paper():
    cow = read_mesh(ASSETS / "cow.off")
    paper = noise_propagation(cow, "all", sigma=1e-9, method="paper")
    lsq = noise_propagation(cow, "all", sigma=1e-9, method="least-squares")
    assert paper.amplification >= 1e3 * lsq.amplification
    assert lsq.amplification < 8.1  # beside the operator bound 1/σ_min(N_FV) ≈ 8.01


def test_an_unreferenced_vertex_changes_no_error(mesh):
    extra = TriMesh(np.vstack([mesh.points, [[9.0, 9.0, 9.0]]]), mesh.faces)
    for method in NOISE_METHODS:
        a = noise_propagation(mesh, "all", sigma=1e-6, method=method, alpha=0.01)
        b = noise_propagation(extra, "all", sigma=1e-6, method=method, alpha=0.01)
        np.testing.assert_allclose(b.d_v[:-1], a.d_v, rtol=1e-9, atol=1e-18)
        assert b.d_v[-1] == 0.0 and b.components == 1


def two_spheres() -> TriMesh:
    one = g.jitter(g.random_edge_flips(g.icosphere(2), 0.1, seed=1), 0.1, seed=1)
    points = np.vstack([one.points, one.points + np.array([5.0, 0.0, 0.0])])
    return TriMesh(points, np.vstack([one.faces, one.faces + one.n_vertices]))


def test_the_paper_method_measures_only_the_seeds_component():
    mesh = two_spheres()
    paper = noise_propagation(mesh, "all", sigma=1e-6, method="paper")
    lsq = noise_propagation(mesh, "all", sigma=1e-6, method="least-squares")
    half = mesh.n_vertices // 2
    assert (paper.components, paper.components_measured) == (2, 1)
    assert paper.measured_vertices == half and np.all(paper.d_v[half:] == 0)
    assert (lsq.components, lsq.components_measured) == (2, 2)
    assert lsq.measured_vertices == mesh.n_vertices and np.all(lsq.d_v[half:] > 0)


def collinear_icosahedron() -> TriMesh:
    """Every face has zero area: the points lie on the x axis."""
    ico = g.icosahedron()
    points = np.zeros_like(ico.points)
    points[:, 0] = ico.points[:, 0] + np.arange(ico.n_vertices) * 1e-3
    return TriMesh(points, ico.faces)


def test_zero_area_faces_are_counted_and_max_d_n_is_nan_when_none_is_left():
    mesh = collinear_icosahedron()
    result = noise_propagation(mesh, "seeds", method="paper")
    assert result.skipped_faces == mesh.n_faces == 20
    assert result.d_n.shape == (0,) and np.isnan(result.c_n)
