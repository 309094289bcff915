"""Property-based tests (hypothesis) over random valid meshes.

Meshes: convex hulls of random points on a sphere (scipy's ConvexHull, faces turned outward
with the hull's own plane equations), uv tori of random sizes and jitter, either with
random edge flips, and with a random boundary cut (a BFS disc of faces removed, or a
vertex star when the disc would pinch). Each property is checked against an independent
computation: counts from the raw face array, a dense SVD of N_FV, translated and rotated
copies, scaled perturbations.
"""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from scipy.spatial import ConvexHull
from scipy.spatial.transform import Rotation

from mesh_duality.core import TriMesh, generators, validate
from mesh_duality.core.dual import dual_mesh
from mesh_duality.core.errors import NotReconstructibleError
from mesh_duality.core.reconstruction.methods import reconstruct
from mesh_duality.core.reconstruction.noise import noise_propagation
from mesh_duality.core.smoothing.methods import smooth
from mesh_duality.core.theorem import theorem1_residuals

PROPERTY_SETTINGS = settings(
    max_examples=100,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
    derandomize=False,
)


# ------------------------------------------------------------------------ meshes
def sphere_hull(n_points: int, seed: int) -> TriMesh:
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(n_points, 3))
    points /= np.linalg.norm(points, axis=1, keepdims=True)
    hull = ConvexHull(points)
    faces = hull.simplices.copy()
    p = points[faces]
    normal = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    inward = np.einsum("ij,ij->i", normal, hull.equations[:, :3]) < 0
    faces[inward] = faces[inward, ::-1]
    return TriMesh(points, faces)


def cut_disc(mesh: TriMesh, start: int, size: int) -> TriMesh:
    """Delete a BFS disc of ``size`` faces from ``start``; a vertex star if the disc pinches."""
    ff = mesh.face_faces
    removed = {start % mesh.n_faces}
    frontier = [start % mesh.n_faces]
    while frontier and len(removed) < size:
        nxt = []
        for f in frontier:
            for g in ff[f]:
                if g >= 0 and g not in removed and len(removed) < size:
                    removed.add(int(g))
                    nxt.append(int(g))
        frontier = nxt
    keep = np.ones(mesh.n_faces, dtype=bool)
    keep[list(removed)] = False
    faces = mesh.faces[keep]
    if keep.any() and not any(p.is_fatal for p in validate(mesh.points, faces)):
        return TriMesh(mesh.points, faces)
    v = int(mesh.faces[start % mesh.n_faces, 0])
    return TriMesh(mesh.points, mesh.faces[~np.any(mesh.faces == v, axis=1)])


@st.composite
def meshes(draw, allow_cut: bool = True) -> TriMesh:
    seed = draw(st.integers(0, 2**32 - 1))
    if draw(st.booleans()):
        mesh = sphere_hull(draw(st.integers(6, 150)), seed)
    else:
        n, m = draw(st.integers(3, 16)), draw(st.integers(3, 12))
        major = draw(st.floats(0.5, 3.0))
        minor = major * draw(st.floats(0.1, 0.8))
        mesh = generators.uv_torus(n, m, major, minor)
        mesh = generators.jitter(mesh, draw(st.floats(0.0, 0.1)), seed)
    if draw(st.booleans()):
        mesh = generators.random_edge_flips(mesh, draw(st.floats(0.0, 0.3)), seed)
    if allow_cut and draw(st.booleans()):
        mesh = cut_disc(mesh, draw(st.integers(0, 10**6)), draw(st.integers(1, 6)))
    return mesh


def independent_counts(faces: np.ndarray) -> tuple[int, int, int]:
    """V (referenced), E and F counted from the face array alone."""
    edges = np.sort(np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]]), 1)
    return np.unique(faces).shape[0], np.unique(edges, axis=0).shape[0], faces.shape[0]


def dense_kernel_dimension(mesh: TriMesh) -> int:
    """Nullity of N_FV restricted to referenced vertices, by a dense SVD."""
    used = np.unique(mesh.faces)
    column = np.full(mesh.n_vertices, -1)
    column[used] = np.arange(used.shape[0])
    n_fv = np.zeros((mesh.n_faces, used.shape[0]))
    np.add.at(n_fv, (np.repeat(np.arange(mesh.n_faces), 3), column[mesh.faces].ravel()), 1 / 3)
    return used.shape[0] - np.linalg.matrix_rank(n_fv, tol=1e-9)


# ------------------------------------------------------------------------ relations
@PROPERTY_SETTINGS
@given(meshes())
def test_euler_characteristic_is_v_minus_e_plus_f_counted_from_the_faces(mesh):
    v, e, f = independent_counts(mesh.faces)
    assert mesh.euler_characteristic == v - e + f
    assert (mesh.n_edges, mesh.n_faces) == (e, f)
    edges = np.sort(np.concatenate([mesh.faces[:, [0, 1]], mesh.faces[:, [1, 2]],
                                    mesh.faces[:, [2, 0]]]), 1)  # fmt: skip
    _, uses = np.unique(edges, axis=0, return_counts=True)
    b = int(np.count_nonzero(uses == 1))
    assert mesh.boundary_edges.shape[0] == b
    # χ = Σ (2 − 2g − b) over components: a genus count that is a whole number
    assert (2 * mesh.n_components - mesh.euler_characteristic - mesh.n_boundary_loops) % 2 == 0


@PROPERTY_SETTINGS
@given(meshes())
def test_face_faces_is_symmetric_and_shares_an_edge(mesh):
    ff = mesh.face_faces
    faces = mesh.faces
    f, c = np.nonzero(ff >= 0)
    g = ff[f, c]
    # g lists f back, across the same edge traversed the other way
    back = ff[g] == f[:, None]
    assert np.all(back.sum(axis=1) == 1)
    c_back = np.argmax(back, axis=1)
    assert np.array_equal(faces[f, c], faces[g, (c_back + 1) % 3])
    assert np.array_equal(faces[f, (c + 1) % 3], faces[g, c_back])
    assert np.count_nonzero(ff < 0) == mesh.boundary_edges.shape[0]


# ------------------------------------------------------------------------ duality
@PROPERTY_SETTINGS
@given(meshes())
def test_theorem1_holds_to_round_off(mesh):
    residuals = theorem1_residuals(mesh)
    assert residuals.vertices.shape[0] == mesh.internal_vertices.shape[0]
    assert residuals.max_relative < 1e-12


@PROPERTY_SETTINGS
@given(meshes())
def test_reconstruct_of_dual_is_the_identity_where_the_kernel_is_zero(mesh):
    result = reconstruct(dual_mesh(mesh))
    kernel = dense_kernel_dimension(mesh)
    assert result.kernel.dimension == kernel
    if kernel:
        assert not result.reconstructed
        return
    used = mesh.vertex_valence > 0
    error = np.linalg.norm(result.points[used] - mesh.points[used], axis=1).max()
    assert error < 1e-10 * mesh.bounding_box_diagonal
    assert result.reconstructed
    np.testing.assert_array_equal(np.sort(result.faces, axis=1), np.sort(mesh.faces, axis=1))


# ------------------------------------------------------------------------ smoothing
@PROPERTY_SETTINGS
@given(
    meshes(),
    st.sampled_from(["laplacian", "taubin", "dual"]),
    st.sampled_from(["uniform", "inverse-distance"]),
    st.booleans(),
    st.integers(0, 2**32 - 1),
)
def test_smoothing_commutes_with_translation_and_rotation(mesh, method, weights, fix, seed):
    rng = np.random.default_rng(seed)
    shift = rng.normal(scale=5.0, size=3)
    rotation = Rotation.random(random_state=seed).as_matrix()
    mu = None if method == "laplacian" else -0.6732

    def run(m: TriMesh) -> np.ndarray:
        return smooth(m, method, 0.6307, mu, 7, weights=weights, fix_boundary=fix).points

    base = run(mesh)
    scale = mesh.bounding_box_diagonal + np.abs(shift).max()
    moved = run(mesh.with_points(mesh.points + shift))
    np.testing.assert_allclose(moved, base + shift, atol=1e-10 * scale, rtol=0)
    turned = run(mesh.with_points(mesh.points @ rotation.T))
    np.testing.assert_allclose(turned, base @ rotation.T, atol=1e-10 * scale, rtol=0)


# ------------------------------------------------------------------------ noise
@PROPERTY_SETTINGS
@given(
    meshes(allow_cut=False),
    st.sampled_from(["seeds", "dual-vertex"]),
    st.floats(1e-9, 1e-3),
    st.floats(-50.0, 50.0).filter(lambda a: abs(a) > 1e-3),
)
def test_noise_deviation_d_v_is_linear_in_e(mesh, target, epsilon, factor):
    try:
        one = noise_propagation(mesh, target, epsilon=epsilon)
    except NotReconstructibleError:
        assume(False)  # no seed edge (e.g. an unflipped torus): nothing propagates
    scaled = noise_propagation(mesh, target, epsilon=factor * epsilon, dual_vertex=one.dual_vertex)
    # d_v = ‖(P + δ) − P‖ is measured on the perturbed coordinates, so it carries the
    # round-off of P (a few ulp of |P|) on top of the exactly linear δ
    ulp = 8 * np.finfo(float).eps * np.abs(mesh.points).max() * max(1.0, abs(factor))
    np.testing.assert_allclose(scaled.d_v, abs(factor) * one.d_v, rtol=1e-9, atol=ulp)
    assert one.c_v > 0  # the seeds (or the chosen dual vertex) always move something


def test_meshes_strategy_produces_both_kinds_closed_and_cut():
    """The strategy is not degenerate: it yields spheres, tori, closed and cut meshes."""
    seen = set()

    @settings(max_examples=40, deadline=None, derandomize=True)
    @given(meshes())
    def collect(mesh):
        seen.add((mesh.genus, mesh.is_closed))

    collect()
    assert {(0, True), (1, True)} <= seen
    assert any(not closed for _, closed in seen)
