"""Reconstruction of the mesh from its dual alone (Sec. 4.2, eqs. 3, 4, 6)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mesh_duality.core import NotReconstructibleError
from mesh_duality.core import generators as g
from mesh_duality.core.dual import dual_mesh
from mesh_duality.core.reconstruction.methods import (
    dual_topology,
    odd_odd_edges,
    reconstruct,
    rotated_alternating_sum,
    seed_vertices,
)
from tests.meshes import canonical_faces

WITH_SEEDS = {
    "icosahedron": lambda: g.icosahedron(),
    "jittered flipped sphere": lambda: g.jitter(g.random_edge_flips(g.icosphere(3), 0.1, 1), 0.2),
    "flipped grid with boundary": lambda: g.jitter(
        g.random_edge_flips(g.grid(12, 10, "alternating"), 0.2, 3), 0.1
    ),
    "flipped torus": lambda: g.random_edge_flips(g.uv_torus(30, 12), 0.1, 4),
}


def _error(result, mesh) -> float:
    return float(np.abs(result.points - mesh.points).max() / mesh.bounding_box_diagonal)


def _assert_same_dual_other_mesh(result, mesh, atol: float) -> None:
    """Not reconstructed because of the kernel, and the input differs from the result by a
    kernel vector of N_FV: the same dual, another mesh."""
    assert not result.reconstructed and "kernel" in result.reason
    diff = mesh.points - result.points
    basis = result.kernel.basis
    coeffs, *_ = np.linalg.lstsq(basis, diff, rcond=None)
    np.testing.assert_allclose(basis @ coeffs, diff, atol=atol)


@pytest.mark.parametrize("name", list(WITH_SEEDS))
@pytest.mark.parametrize("method", ["paper", "stable", "least-squares", "auto"])
def test_reconstruct_of_dual_is_the_mesh(name, method):
    mesh = WITH_SEEDS[name]()
    result = reconstruct(dual_mesh(mesh), method)
    assert result.reconstructed, result.reason
    assert _error(result, mesh) < 1e-11
    np.testing.assert_array_equal(canonical_faces(result.faces), canonical_faces(mesh.faces))
    if method == "paper":
        assert result.steps == mesh.n_faces
        assert result.seed_edges.shape == (1, 2)
        np.testing.assert_array_equal(np.sort(result.visiting_order), np.arange(mesh.n_faces))


def test_paper_seed_is_the_smallest_odd_odd_edge_and_runs_agree():
    mesh = WITH_SEEDS["jittered flipped sphere"]()
    d = dual_mesh(mesh)
    first, second = reconstruct(d, "paper"), reconstruct(d, "paper")
    odd = mesh.vertex_valence % 2 == 1
    candidates = [tuple(e) for e in mesh.edges if odd[e[0]] and odd[e[1]]]
    assert tuple(first.seed_edges[0]) == min(candidates)
    np.testing.assert_array_equal(first.visiting_order, second.visiting_order)
    np.testing.assert_array_equal(first.points, second.points)


def test_bfs_layers_are_breadth_first():
    mesh = WITH_SEEDS["flipped torus"]()
    r = reconstruct(dual_mesh(mesh), "paper")
    depth = r.face_depth
    ff = mesh.face_faces
    neighbour_depth = np.where(ff >= 0, depth[np.maximum(ff, 0)], np.iinfo(np.int64).max)
    later = depth > 0
    assert np.all(neighbour_depth[later].min(axis=1) == depth[later] - 1)
    assert np.all(np.diff(depth[r.visiting_order]) >= 0)
    # every vertex but the two seeds is determined by exactly one face's eq. (3)
    assert (r.determining_face >= 0).sum() == mesh.n_vertices - 2
    unused = r.unused_residuals[~np.isnan(r.unused_residuals)]
    assert unused.size == mesh.n_faces - (mesh.n_vertices - 2)
    assert unused.max() < 1e-10 * mesh.bounding_box_diagonal


def test_eq4_assignment_and_its_swap():
    mesh = g.jitter(g.random_edge_flips(g.icosphere(2), 0.2, 5), 0.2)
    d = dual_mesh(mesh)
    topo = dual_topology(d)
    seeds = odd_odd_edges(topo)[:5]
    v, w = seed_vertices(topo, d.barycenters, seeds)
    np.testing.assert_allclose(v, mesh.points[seeds[:, 0]], atol=1e-14)
    np.testing.assert_allclose(w, mesh.points[seeds[:, 1]], atol=1e-14)
    alpha = rotated_alternating_sum(topo, d.barycenters, seeds[:, 0], seeds[:, 1])
    beta = rotated_alternating_sum(topo, d.barycenters, seeds[:, 1], seeds[:, 0])
    np.testing.assert_allclose(3 * alpha, mesh.points[seeds[:, 0]] + 2 * mesh.points[seeds[:, 1]])
    swapped_v = 2 * alpha - beta  # the wrong assignment gives w, not v
    assert np.linalg.norm(swapped_v - mesh.points[seeds[:, 0]], axis=1).min() > 1e-3


NO_SEED = {
    "icosphere 2": (lambda: g.icosphere(2), 0),
    "octahedron": (lambda: g.octahedron(), 2),
    "regular grid": (lambda: g.grid(8, 6), 2),
    "regular torus 9x6": (lambda: g.uv_torus(9, 6), 2),
    "split sphere": (lambda: g.split_faces(g.icosphere(1)), 1),
}


@pytest.mark.parametrize("name", list(NO_SEED))
def test_meshes_without_seed_are_reported_with_their_kernel(name):
    make, kernel_dim = NO_SEED[name]
    mesh = g.jitter(make(), 0.15, seed=2)
    d = dual_mesh(mesh)
    paper = reconstruct(d, "paper")
    assert not paper.reconstructed and "odd valence" in paper.reason
    assert paper.kernel.dimension == kernel_dim
    lsq = reconstruct(d, "least-squares")
    assert lsq.relative_residual < 1e-13  # some mesh with this dual is always found
    if kernel_dim == 0:
        assert lsq.reconstructed and _error(lsq, mesh) < 1e-12
        assert reconstruct(d, "auto").method == "least-squares"
    else:
        _assert_same_dual_other_mesh(lsq, mesh, atol=1e-12)
        assert np.abs(mesh.points - lsq.points).max() > 1e-3


def test_a_named_seed_must_be_an_odd_odd_edge():
    mesh = WITH_SEEDS["icosahedron"]()
    d = dual_mesh(mesh)
    r = reconstruct(d, "paper", seed_edge=(0, 5))
    assert r.reconstructed and tuple(r.seed_edges[0]) == (0, 5)
    mesh2 = g.icosphere(1)
    even = next(e for e in mesh2.edges if mesh2.vertex_valence[e[0]] == 6)
    with pytest.raises(NotReconstructibleError, match="odd-valence"):
        reconstruct(dual_mesh(mesh2), "paper", seed_edge=tuple(even))


def test_paper_method_is_unstable_on_a_long_mesh_and_says_so():
    mesh = g.random_edge_flips(g.uv_torus(900, 6), 0.05, seed=1)
    d = dual_mesh(mesh)
    paper = reconstruct(d, "paper")
    stable = reconstruct(d, "stable")
    assert paper.face_depth.max() > 300
    assert not paper.reconstructed and paper.reason.startswith("unstable")
    assert _error(paper, mesh) > 1e-3
    # the residual is measured against the dual's own size (B's bounding-box diagonal),
    # not the diverged result's: a residual far beyond the mesh's size reads as such
    b_diagonal = np.linalg.norm(np.ptp(d.barycenters, axis=0))
    assert paper.relative_residual == pytest.approx(paper.residual / b_diagonal, rel=1e-12)
    assert paper.residual > 1e6 * mesh.bounding_box_diagonal
    assert paper.relative_residual > 1e6 and f"{paper.relative_residual:.3g}" in paper.reason
    assert stable.reconstructed and _error(stable, mesh) < 1e-12
    assert stable.face_depth.max() < paper.face_depth.max() / 5


@settings(max_examples=20, deadline=None)
@given(
    seed=st.integers(0, 10_000),
    fraction=st.floats(0.05, 0.3),
    genus=st.sampled_from([0, 1]),
    split=st.booleans(),
)
def test_property_reconstruct_after_dual_is_identity_up_to_the_kernel(seed, fraction, genus, split):
    base = g.icosphere(2) if genus == 0 else g.uv_torus(15, 8)
    mesh = g.jitter(g.random_edge_flips(base, fraction, seed), 0.2, seed)
    if split:  # a centre vertex in every face: N_FV gains a kernel (generators docstring)
        mesh = g.split_faces(mesh)
    result = reconstruct(dual_mesh(mesh), "auto")
    if result.kernel.dimension == 0:
        assert result.reconstructed and _error(result, mesh) < 1e-11
    else:
        _assert_same_dual_other_mesh(result, mesh, atol=1e-10)
    assert result.relative_residual < 1e-12  # a mesh with exactly this dual, either way
