"""Noise propagation (Sec. 4.3): linear in e, unused inputs have no effect, growth measured."""

from __future__ import annotations

import numpy as np
import pytest

from mesh_duality.core import NotReconstructibleError
from mesh_duality.core import generators as g
from mesh_duality.core.dual import dual_mesh
from mesh_duality.core.reconstruction.methods import reconstruct
from mesh_duality.core.reconstruction.noise import noise_propagation


@pytest.fixture(scope="module")
def mesh():
    return g.jitter(g.random_edge_flips(g.icosphere(3), 0.05, seed=2), 0.1, seed=2)


@pytest.mark.parametrize("target", ["seeds", "dual-vertex", "all"])
def test_error_is_linear_in_e(mesh, target):
    small = noise_propagation(mesh, target, epsilon=1e-6, seed=4)
    large = noise_propagation(mesh, target, epsilon=1e-5, seed=4)
    np.testing.assert_allclose(large.d_v, 10 * small.d_v, rtol=1e-9, atol=1e-18)
    assert small.c_v > 0


def test_seed_noise_matches_a_perturbed_reconstruction(mesh):
    """The linear propagation equals reconstructing with ṽ = v + e, w̃ = w + e directly."""
    e = 1e-4
    result = noise_propagation(mesh, "seeds", epsilon=e)
    v, w = result.seed_edge
    # independent: rebuild by eq. (3) from exact seeds shifted by e, face by face in BFS order
    clean = reconstruct(dual_mesh(mesh), "paper")
    p = np.full((mesh.n_vertices, 3), np.nan)
    p[v], p[w] = mesh.points[v] + e, mesh.points[w] + e
    b = mesh.face_barycenters
    for f in clean.visiting_order:
        tri = mesh.faces[f]
        missing = [i for i in tri if np.isnan(p[i, 0])]
        if missing:
            (u,) = missing
            p[u] = 3 * b[f] - sum(p[i] for i in tri if i != u)
    np.testing.assert_allclose(np.linalg.norm(p - mesh.points, axis=1), result.d_v, rtol=1e-6)


def test_an_unused_dual_vertex_has_no_effect(mesh):
    clean = reconstruct(dual_mesh(mesh), "paper")
    v, w = clean.seed_edges[0]
    fans = set(mesh.vertex_faces.row(v)) | set(mesh.vertex_faces.row(w))
    used = set(clean.determining_face[clean.determining_face >= 0])
    unused = next(f for f in range(mesh.n_faces) if f not in used and f not in fans)
    result = noise_propagation(mesh, "dual-vertex", dual_vertex=unused, epsilon=1e-3)
    assert not result.used_by_propagation
    assert result.c_v == 0.0 and result.c_n == 0.0
    used_face = next(iter(used - fans))
    hit = noise_propagation(mesh, "dual-vertex", dual_vertex=used_face, epsilon=1e-3)
    assert hit.used_by_propagation and hit.c_v > 0


def test_error_grows_with_depth_but_not_like_e_to_the_k(mesh):
    e = 5e-6
    result = noise_propagation(mesh, "seeds", epsilon=e)
    assert result.growth_per_ring > 1.0
    # e^k would shrink below e after one ring; the measured error grows instead
    assert result.depth_max[-1] > result.depth_max[0] >= e
    multipliers = result.depth_max / (e * np.sqrt(3))  # e on x, y, z: |(e, e, e)| = √3 e
    np.testing.assert_allclose(multipliers[:4], np.round(multipliers[:4]), atol=1e-6)


def test_meshes_without_seed_refuse_the_experiment():
    with pytest.raises(NotReconstructibleError, match="seed"):
        noise_propagation(g.icosphere(2), "seeds")


def test_d_v_is_the_norm_of_the_deviation_even_far_from_the_origin(mesh):
    """d_v = ‖δ‖ from δ itself: at 1e12 a position's ulp (1.2e-4) exceeds e, yet the seeds'
    d_v is e√3 exactly and the whole vector equals the one at the origin."""
    e = 5e-6
    near = noise_propagation(mesh, "seeds", epsilon=e)
    far = noise_propagation(mesh.with_points(mesh.points + 1e12), "seeds", epsilon=e)
    v, w = near.seed_edge
    assert far.d_v[v] == far.d_v[w] == pytest.approx(e * 3**0.5, rel=1e-15)
    np.testing.assert_array_equal(far.d_v, near.d_v)
