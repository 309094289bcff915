"""Laplacian (eq. 7), Taubin λ|μ and dual Laplacian (eq. 8) smoothing, and their noise inputs.

Expected values are computed here by hand (closed forms on a tetrahedron and a 2-triangle
square) or with dense matrices built in the test from the face list, never by calling
the code under test. Both backends (numba kernels and numpy/scipy) are checked.
"""

from __future__ import annotations

import itertools
import os
import subprocess
import sys

import numpy as np
import pytest

from mesh_duality.core import TriMesh, generators, kernels, operators
from mesh_duality.core.errors import ParameterError
from mesh_duality.core.smoothing import perturbation
from mesh_duality.core.smoothing.methods import (
    BACKEND,
    METHODS,
    SmoothingRun,
    check_parameters,
    dual_smooth,
    laplacian_smooth,
    prepare,
    smooth,
    taubin_smooth,
)
from tests.jit import needs_jit

LAM, MU = 0.6, -0.5640
BACKENDS = [
    "numpy",
    pytest.param("numba", marks=needs_jit),
]
WEIGHTS = ["uniform", "inverse-distance"]


def tetrahedron() -> TriMesh:
    points = np.array([[0.1, 0.0, 0.0], [1.0, 0.2, 0.0], [0.3, 1.1, 0.0], [0.4, 0.3, 0.9]])
    faces = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])
    return TriMesh(points, faces)


def square() -> TriMesh:
    """Two triangles (0, 1, 2) and (0, 2, 3) on the unit square; every vertex on the boundary."""
    points = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.2], [1.0, 1.0, 0.0], [0.0, 1.0, -0.1]])
    return TriMesh(points, [[0, 1, 2], [0, 2, 3]])


@pytest.fixture(scope="module")
def noisy_sphere() -> TriMesh:
    return generators.jitter(generators.random_edge_flips(generators.icosphere(2), 0.1, 4), 0.1, 1)


@pytest.fixture(scope="module")
def noisy_torus() -> TriMesh:
    return generators.jitter(generators.random_edge_flips(generators.uv_torus(12, 9), 0.1, 5), 0.1)


@pytest.fixture(scope="module")
def noisy_grid() -> TriMesh:
    base = generators.grid(6, 5, pattern="alternating")
    rng = np.random.default_rng(7)
    return base.with_points(base.points + rng.normal(scale=0.03, size=base.points.shape))


# ------------------------------------------------------------------ dense references
def dense_vertex_average(faces: np.ndarray, points: np.ndarray, weights: str) -> np.ndarray:
    n = points.shape[0]
    adjacency = np.zeros((n, n))
    for a, b, c in faces:
        for i, j in ((a, b), (b, c), (c, a)):
            adjacency[i, j] = adjacency[j, i] = 1.0
    if weights == "inverse-distance":
        dist = np.linalg.norm(points[:, None] - points[None], axis=2)
        adjacency = np.where(adjacency > 0, 1.0 / np.where(dist > 0, dist, 1.0), 0.0)
    return adjacency / adjacency.sum(axis=1, keepdims=True)


def dense_dual_matrices(faces: np.ndarray, n_vertices: int, points: np.ndarray, weights: str):
    """N_VF, N_FV and N_FF from the face list (faces sharing two vertices are neighbours)."""
    m = faces.shape[0]
    incidence = np.zeros((n_vertices, m))
    for f, tri in enumerate(faces):
        incidence[tri, f] = 1.0
    n_vf = incidence / incidence.sum(axis=1, keepdims=True)
    n_fv = incidence.T / 3.0
    adjacency = np.zeros((m, m))
    faces_on_edge: dict[frozenset, list[int]] = {}
    for f, (a, b, c) in enumerate(faces):
        for edge in ((a, b), (b, c), (c, a)):
            faces_on_edge.setdefault(frozenset(edge), []).append(f)
    for pair in faces_on_edge.values():
        if len(pair) == 2:
            adjacency[pair[0], pair[1]] = adjacency[pair[1], pair[0]] = 1.0
    if weights == "inverse-distance":
        centres = points[faces].mean(axis=1)
        dist = np.linalg.norm(centres[:, None] - centres[None], axis=2)
        adjacency = np.where(adjacency > 0, 1.0 / np.where(dist > 0, dist, 1.0), 0.0)
    n_ff = adjacency / adjacency.sum(axis=1, keepdims=True)
    return n_vf, n_fv, n_ff


def dense_filter(average: np.ndarray, lam: float, mu: float | None, k: int) -> np.ndarray:
    lap = np.eye(average.shape[0]) - average
    step = np.eye(lap.shape[0]) - lam * lap
    if mu is not None:
        step = (np.eye(lap.shape[0]) - mu * lap) @ step
    return np.linalg.matrix_power(step, k)


# ------------------------------------------------------------------ hand-computed results
@pytest.mark.parametrize("backend", BACKENDS)
def test_tetrahedron_laplacian_and_taubin_contract_to_the_centroid_by_closed_form(backend):
    # Every vertex sees the three others: p' = (1 − 4λ/3) p + (4λ/3) c, c the centroid.
    mesh = tetrahedron()
    p = mesh.points
    c = p.mean(axis=0)
    k = 5
    lap = laplacian_smooth(mesh, LAM, k, backend=backend).points
    np.testing.assert_allclose(lap, c + (1 - 4 * LAM / 3) ** k * (p - c), atol=1e-14)
    tau = taubin_smooth(mesh, LAM, MU, k, backend=backend).points
    s = (1 - 4 * LAM / 3) * (1 - 4 * MU / 3)
    np.testing.assert_allclose(tau, c + s**k * (p - c), atol=1e-14)


@pytest.mark.parametrize("backend", BACKENDS)
def test_tetrahedron_dual_smoothing_is_centroid_plus_one_ninth_of_the_filter(backend):
    # b_f − c = (c − p_opposite)/3 and each vertex averages the 3 faces not opposite it,
    # so P_dual^(k) = c + s^k (P − c)/9; at k = 0 this is N_VF N_FV P ≠ P.
    mesh = tetrahedron()
    p = mesh.points
    c = p.mean(axis=0)
    s = (1 - 4 * LAM / 3) * (1 - 4 * MU / 3)
    for k in (0, 1, 4):
        got = dual_smooth(mesh, LAM, MU, k, backend=backend).points
        np.testing.assert_allclose(got, c + s**k * (p - c) / 9, atol=1e-14)
    assert not np.allclose(dual_smooth(mesh, LAM, MU, 0, backend=backend).points, p)


@pytest.mark.parametrize("backend", BACKENDS)
def test_tetrahedron_inverse_distance_laplacian_step_by_hand(backend):
    mesh = tetrahedron()
    p = mesh.points
    expected = np.empty_like(p)
    for i in range(4):
        others = [j for j in range(4) if j != i]
        w = np.array([1 / np.linalg.norm(p[i] - p[j]) for j in others])
        expected[i] = (1 - LAM) * p[i] + LAM * (w[:, None] * p[others]).sum(0) / w.sum()
    got = laplacian_smooth(mesh, LAM, 1, weights="inverse-distance", backend=backend).points
    np.testing.assert_allclose(got, expected, atol=1e-14)


@pytest.mark.parametrize("backend", BACKENDS)
def test_square_laplacian_step_by_hand(backend):
    mesh = square()
    p0, p1, p2, p3 = mesh.points
    lam = 0.5
    expected = np.array(
        [
            (1 - lam) * p0 + lam * (p1 + p2 + p3) / 3,  # 0 sees 1, 2, 3
            (1 - lam) * p1 + lam * (p0 + p2) / 2,
            (1 - lam) * p2 + lam * (p0 + p1 + p3) / 3,
            (1 - lam) * p3 + lam * (p0 + p2) / 2,
        ]
    )
    np.testing.assert_allclose(laplacian_smooth(mesh, lam, 1, backend=backend).points, expected)
    fixed = laplacian_smooth(mesh, lam, 3, fix_boundary=True, backend=backend).points
    np.testing.assert_array_equal(fixed, mesh.points)  # every vertex is on the boundary


@pytest.mark.parametrize("backend", BACKENDS)
def test_square_dual_smoothing_by_hand(backend):
    mesh = square()
    p0, p1, p2, p3 = mesh.points
    b0, b1 = (p0 + p1 + p2) / 3, (p0 + p2 + p3) / 3
    lam, mu, k = 0.5, -0.25, 2
    # Each face has one neighbour: (I − cL') swaps a fraction c of the difference.
    for _ in range(k):
        for c in (lam, mu):
            b0, b1 = (1 - c) * b0 + c * b1, (1 - c) * b1 + c * b0
    expected = np.array([(b0 + b1) / 2, b0, (b0 + b1) / 2, b1])
    got = dual_smooth(mesh, lam, mu, k, backend=backend).points
    np.testing.assert_allclose(got, expected, atol=1e-15)
    fixed = dual_smooth(mesh, lam, mu, k, fix_boundary=True, backend=backend).points
    np.testing.assert_array_equal(fixed, mesh.points)


# ------------------------------------------------------------------ dense matrices
@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("weights", WEIGHTS)
@pytest.mark.parametrize("mu", [MU, 0.0])
@pytest.mark.parametrize("mesh_name", ["noisy_sphere", "noisy_grid"])
def test_dual_smoothing_equals_eq8_with_dense_matrices(request, mesh_name, mu, weights, backend):
    mesh = request.getfixturevalue(mesh_name)
    n_vf, n_fv, n_ff = dense_dual_matrices(mesh.faces, mesh.n_vertices, mesh.points, weights)
    for k in (0, 3, 10):
        expected = n_vf @ dense_filter(n_ff, LAM, mu if mu != 0 else None, k) @ n_fv @ mesh.points
        got = dual_smooth(mesh, LAM, mu, k, weights=weights, backend=backend).points
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("weights", WEIGHTS)
def test_primal_smoothers_equal_dense_filters(noisy_sphere, weights, backend):
    mesh = noisy_sphere
    average = dense_vertex_average(mesh.faces, mesh.points, weights)
    k = 7
    lap = laplacian_smooth(mesh, LAM, k, weights=weights, backend=backend).points
    np.testing.assert_allclose(lap, dense_filter(average, LAM, None, k) @ mesh.points, atol=1e-12)
    tau = taubin_smooth(mesh, LAM, MU, k, weights=weights, backend=backend).points
    np.testing.assert_allclose(tau, dense_filter(average, LAM, MU, k) @ mesh.points, atol=1e-12)


# ------------------------------------------------------------------ the two backends
@needs_jit
@pytest.mark.parametrize(
    ("method", "weights", "fix_boundary"), list(itertools.product(METHODS, WEIGHTS, [False, True]))
)
def test_numba_and_numpy_backends_agree_to_1e12(
    noisy_grid, noisy_torus, method, weights, fix_boundary
):
    for mesh in (noisy_grid, noisy_torus):
        a = smooth(
            mesh, method, LAM, MU, 12, weights=weights, fix_boundary=fix_boundary, backend="numpy"
        )
        b = smooth(
            mesh, method, LAM, MU, 12, weights=weights, fix_boundary=fix_boundary, backend="numba"
        )
        assert (a.backend, b.backend) == ("numpy", "numba")
        np.testing.assert_allclose(a.points, b.points, rtol=0, atol=1e-12)


def test_backend_flag_names_the_default_path():
    assert BACKEND == ("numba" if kernels.AVAILABLE else "numpy")


def test_without_numba_the_numpy_path_is_used():
    env = {**os.environ, "MESH_DUALITY_NO_JIT": "1"}
    code = (
        "import sys, core.smoothing.methods as s, core.generators as g\n"
        "r = s.smooth(g.icosphere(1), 'dual')\n"
        "print(s.BACKEND, r.backend, 'numba' in sys.modules)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        encoding="utf-8",
        env=env,
        check=True,
    )
    assert out.stdout.split() == ["numpy", "numpy", "False"]


# ------------------------------------------------------------------ invariants
@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize(("method", "weights"), list(itertools.product(METHODS, WEIGHTS)))
def test_smoothing_commutes_with_translation(noisy_sphere, method, weights, backend):
    shift = np.array([3.0, -2.0, 0.5])
    moved = noisy_sphere.with_points(noisy_sphere.points + shift)
    a = smooth(noisy_sphere, method, LAM, MU, 6, weights=weights, backend=backend).points
    b = smooth(moved, method, LAM, MU, 6, weights=weights, backend=backend).points
    np.testing.assert_allclose(b, a + shift, atol=1e-12)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("method", METHODS)
def test_constant_field_is_preserved_by_uniform_smoothers(noisy_grid, method, backend):
    constant = noisy_grid.with_points(np.tile([0.25, -1.5, 2.0], (noisy_grid.n_vertices, 1)))
    got = smooth(constant, method, LAM, MU, 5, backend=backend).points
    np.testing.assert_allclose(got, constant.points, rtol=0, atol=1e-14)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize(
    ("method", "weights", "fix_boundary"), list(itertools.product(METHODS, WEIGHTS, [False, True]))
)
def test_planar_grid_stays_planar(method, weights, fix_boundary, backend):
    base = generators.grid(7, 5, pattern="union-jack")
    rng = np.random.default_rng(3)
    jitter = rng.normal(scale=0.02, size=base.points.shape) * [1, 1, 0]
    mesh = base.with_points(base.points + jitter)
    got = smooth(
        mesh, method, LAM, MU, 8, weights=weights, fix_boundary=fix_boundary, backend=backend
    ).points
    np.testing.assert_array_equal(got[:, 2], 0.0)


@pytest.mark.parametrize("backend", BACKENDS)
def test_fixed_boundary_laplacian_flattens_a_bumped_plane(backend):
    base = generators.grid(6, 6)
    inner = base.internal_vertices
    z = np.zeros(base.n_vertices)
    z[inner] = np.random.default_rng(5).uniform(-0.2, 0.2, inner.size)
    mesh = base.with_points(base.points + z[:, None] * [0, 0, 1])
    run = SmoothingRun(mesh, "laplacian", 0.8, fix_boundary=True, backend=backend)
    heights = [np.abs(run.points(k)[:, 2]).max() for k in range(0, 200, 25)]
    assert all(b < a for a, b in itertools.pairwise(heights))
    assert heights[-1] < 1e-3
    np.testing.assert_array_equal(
        run.points(199)[base.boundary_vertices], mesh.points[base.boundary_vertices]
    )


@pytest.mark.parametrize("backend", BACKENDS)
def test_laplacian_shrinks_a_sphere_monotonically(backend):
    sphere = generators.icosphere(3)
    run = SmoothingRun(sphere, "laplacian", LAM, backend=backend)
    diagonals, volumes = [], []
    for k in range(16):
        p = run.points(k)
        diagonals.append(np.linalg.norm(p.max(0) - p.min(0)))
        tri = p[sphere.faces]
        volumes.append(np.einsum("ij,ij->", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])) / 6)
    assert all(b < a for a, b in itertools.pairwise(diagonals))
    assert all(b < a for a, b in itertools.pairwise(volumes))


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("method", METHODS)
def test_vertices_in_no_face_stay_put(method, backend):
    grid = generators.grid(3, 3)
    points = np.vstack([grid.points, [[5.0, 5.0, 5.0]]])
    mesh = TriMesh(points, grid.faces)
    got = smooth(mesh, method, LAM, MU, 4, backend=backend).points
    np.testing.assert_array_equal(got[-1], [5.0, 5.0, 5.0])
    assert np.all(np.isfinite(got))


@pytest.mark.parametrize("backend", BACKENDS)
def test_dual_fix_boundary_resets_only_after_the_vertex_average(noisy_grid, backend):
    free = dual_smooth(noisy_grid, LAM, MU, 5, backend=backend).points
    fixed = dual_smooth(noisy_grid, LAM, MU, 5, fix_boundary=True, backend=backend).points
    boundary = noisy_grid.boundary_vertices
    inner = noisy_grid.internal_vertices
    np.testing.assert_array_equal(fixed[boundary], noisy_grid.points[boundary])
    np.testing.assert_array_equal(fixed[inner], free[inner])


@pytest.mark.parametrize("backend", BACKENDS)
def test_primal_fix_boundary_resets_after_every_iteration(noisy_grid, backend):
    boundary = noisy_grid.boundary_vertices
    p = noisy_grid.points.copy()
    average = dense_vertex_average(noisy_grid.faces, p, "uniform")
    lap = np.eye(p.shape[0]) - average
    for _ in range(4):
        p = p - LAM * (lap @ p)
        p = p - MU * (lap @ p)
        p[boundary] = noisy_grid.points[boundary]
    got = taubin_smooth(noisy_grid, LAM, MU, 4, fix_boundary=True, backend=backend).points
    np.testing.assert_allclose(got, p, atol=1e-13)


def test_smoothing_does_not_touch_its_input(noisy_sphere):
    before = noisy_sphere.points.copy()
    for method in METHODS:
        out = smooth(noisy_sphere, method, LAM, MU, 3).points
        again = smooth(noisy_sphere, method, LAM, MU, 3).points.copy()
        out += 1.0  # a fresh writable result: writing it changes neither input nor caches
        np.testing.assert_array_equal(smooth(noisy_sphere, method, LAM, MU, 3).points, again)
    np.testing.assert_array_equal(noisy_sphere.points, before)


def test_new_parameters_reuse_the_cached_operators():
    mesh = generators.icosphere(2)
    smooth(mesh, "dual", 0.5, -0.5, 3, backend="numpy")
    cached = operators.dual_laplacian(mesh)
    store = dict(mesh.topology.__dict__["_smoothing_cache"])
    smooth(mesh, "dual", 0.3, -0.2, 9, backend="numpy")
    assert operators.dual_laplacian(mesh) is cached
    assert mesh.topology.__dict__["_smoothing_cache"] == store
    prepare(mesh, "dual", backend="numpy")
    assert mesh.topology.__dict__["_smoothing_cache"] == store


# ------------------------------------------------------------------ SmoothingRun
@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("method", METHODS)
def test_run_matches_one_shot_smoothing_in_any_order(noisy_grid, method, backend):
    run = SmoothingRun(
        noisy_grid,
        method,
        LAM,
        MU,
        fix_boundary=True,
        checkpoint_every=3,
        max_checkpoints=4,
        backend=backend,
    )
    for k in (7, 0, 12, 11, 30, 2, 29, 30):
        expected = smooth(noisy_grid, method, LAM, MU, k, fix_boundary=True, backend=backend).points
        np.testing.assert_allclose(run.points(k), expected, rtol=0, atol=1e-13)


def test_run_keeps_a_bounded_number_of_checkpoints(noisy_sphere):
    run = SmoothingRun(noisy_sphere, "dual", checkpoint_every=2, max_checkpoints=5)
    run.points(500)
    kept = run.checkpoint_iterations
    assert kept[0] == 0 and len(kept) <= 5
    state_bytes = noisy_sphere.n_faces * 3 * 8
    assert run.nbytes <= (5 + 2) * state_bytes


def test_run_advances_from_the_nearest_iterate(noisy_sphere, monkeypatch):
    run = SmoothingRun(noisy_sphere, "taubin", checkpoint_every=10, backend="numpy")
    run.points(35)
    steps = []
    original = run._engine.iterate

    def counting(state, scratch, factors, n, reset):
        steps.append(n)
        return original(state, scratch, factors, n, reset)

    monkeypatch.setattr(run._engine, "iterate", counting)
    run.points(36)
    assert sum(steps) == 1
    steps.clear()
    run.points(21)  # back to checkpoint 20, then one step
    assert sum(steps) == 1
    zipped = [p for _, p in zip(range(3), run, strict=False)]
    np.testing.assert_array_equal(zipped[0], run.points(0))


# ------------------------------------------------------------------ parameters
@pytest.mark.parametrize(
    ("method", "lam", "mu", "k"),
    [
        ("dual", 0.0, MU, 10),
        ("dual", -0.5, MU, 10),
        ("taubin", float("nan"), MU, 10),
        ("taubin", LAM, float("nan"), 10),
        ("dual", LAM, 0.3, 10),
        ("laplacian", float("inf"), None, 10),
        ("dual", LAM, MU, -1),
        ("dual", LAM, MU, 2.5),
        ("spectral", LAM, MU, 10),
    ],
)
def test_invalid_parameters_are_refused(method, lam, mu, k):
    with pytest.raises(ParameterError):
        check_parameters(method, lam, mu, k)
    with pytest.raises(ParameterError):
        smooth(tetrahedron(), method, lam, mu, k)


def test_unknown_weights_and_backend_are_refused():
    with pytest.raises(ParameterError, match="weights"):
        smooth(tetrahedron(), "dual", weights="cotangent")
    with pytest.raises(ParameterError, match="backend"):
        smooth(tetrahedron(), "dual", backend="cuda")


def test_zero_iterations_leave_primal_points_unchanged(noisy_sphere):
    for method in ("laplacian", "taubin"):
        np.testing.assert_array_equal(
            smooth(noisy_sphere, method, iterations=0).points, noisy_sphere.points
        )


# ------------------------------------------------------------------ noise inputs
def test_vertex_normals_of_a_sphere_point_outwards():
    sphere = generators.icosphere(3)
    normals = perturbation.vertex_normals(sphere)
    radial = sphere.points / np.linalg.norm(sphere.points, axis=1, keepdims=True)
    assert np.all(np.einsum("ij,ij->i", normals, radial) > 0.999)


def test_vertex_normals_weight_faces_by_area_and_skip_zero_area_faces():
    # Around vertex 0: a face in z = 0 (normal +z, area 2), one in x = 0 (normal +x,
    # area 1) and a zero-area face along the z axis that must not contribute.
    points = np.array(
        [[0, 0, 0], [2, 0, 0], [0, 2, 0], [0, 0, 1], [0, 0, 2], [5, 5, 5]], dtype=float
    )
    mesh = TriMesh(points, [[0, 1, 2], [0, 2, 3], [0, 3, 4]])
    assert list(mesh.zero_area_faces) == [2]
    normals = perturbation.vertex_normals(mesh)
    np.testing.assert_allclose(normals[0], np.array([1.0, 0.0, 2.0]) / np.sqrt(5.0))
    np.testing.assert_array_equal(normals[4], 0.0)  # only in the zero-area face
    np.testing.assert_array_equal(normals[5], 0.0)  # in no face
    assert np.all(np.isfinite(normals))


def test_normal_noise_moves_vertices_along_their_normals_by_sigma_edges():
    sphere = generators.icosphere(4)
    noisy = perturbation.normal_noise(sphere, 0.2, seed=11)
    move = noisy.points - sphere.points
    normals = perturbation.vertex_normals(sphere)
    along = np.einsum("ij,ij->i", move, normals)
    np.testing.assert_allclose(move, along[:, None] * normals, atol=1e-15)
    assert abs(along.std() / (0.2 * sphere.mean_edge_length) - 1) < 0.05
    again = perturbation.perturb(sphere, "normal", 0.2, seed=11)
    np.testing.assert_array_equal(again.points, noisy.points)
    assert noisy.topology is sphere.topology


def test_isotropic_noise_is_seeded_and_scaled_by_mean_edge_length():
    sphere = generators.icosphere(4)
    a = perturbation.isotropic_noise(sphere, 0.1, seed=2)
    b = perturbation.perturb(sphere, "iso", 0.1, seed=2)
    c = perturbation.perturb(sphere, "iso", 0.1, seed=3)
    np.testing.assert_array_equal(a.points, b.points)
    assert not np.array_equal(a.points, c.points)
    std = (a.points - sphere.points).std(axis=0) / (0.1 * sphere.mean_edge_length)
    np.testing.assert_allclose(std, 1.0, atol=0.05)


@pytest.mark.parametrize("sigma", [-0.1, float("nan"), float("inf")])
def test_invalid_noise_is_refused(sigma):
    with pytest.raises(ParameterError):
        perturbation.normal_noise(tetrahedron(), sigma)
    with pytest.raises(ParameterError):
        perturbation.isotropic_noise(tetrahedron(), sigma)


def test_unknown_noise_kind_is_refused():
    with pytest.raises(ParameterError, match="noise kind"):
        perturbation.perturb(tetrahedron(), "uniform", 0.1)  # type: ignore[arg-type]


def _python_bfs(neighbours: list[list[int]]) -> list[int]:
    """Breadth-first order of a graph given as neighbour rows (−1: none): each component
    from its smallest node, a node's neighbours in row order (plain Python)."""
    from collections import deque

    order, seen = [], [False] * len(neighbours)
    for root in range(len(neighbours)):
        if seen[root]:
            continue
        seen[root], queue = True, deque([root])
        while queue:
            f = queue.popleft()
            order.append(f)
            for g in neighbours[f]:
                if g >= 0 and not seen[g]:
                    seen[g] = True
                    queue.append(g)
    return order


@needs_jit
def test_dual_engine_face_tables_are_a_bfs_of_ff_by_a_python_reference():
    """The dual engine's face tables, built with the BFS (first engine of a mesh) and from
    the kept order (a second engine), against a plain-Python BFS and the rows of N_FV and
    N_FF written out here: a grid (boundary) beside a sphere, faces shuffled."""

    from mesh_duality.core.smoothing.engines import _DualNumba

    grid, sphere = generators.grid(7, 5), generators.icosphere(2)
    faces = np.vstack([grid.faces, sphere.faces + grid.n_vertices])
    faces = faces[np.random.default_rng(3).permutation(len(faces))]
    mesh = TriMesh(np.vstack([grid.points, sphere.points]), faces)
    # FF by hand: faces sharing an edge (each edge here is in at most two faces)
    by_edge: dict[tuple[int, int], list[int]] = {}
    for f, (a, b, c) in enumerate(faces.tolist()):
        for u, v in ((a, b), (b, c), (c, a)):
            by_edge.setdefault((min(u, v), max(u, v)), []).append(f)
    across = [[-1] * 3 for _ in faces]
    for f, (a, b, c) in enumerate(faces.tolist()):
        for k, (u, v) in enumerate(((a, b), (b, c), (c, a))):
            others = [g for g in by_edge[(min(u, v), max(u, v))] if g != f]
            across[f][k] = others[0] if others else -1
    order = _python_bfs(across)
    rank = np.empty(len(order), dtype=np.int64)
    rank[order] = np.arange(len(order))
    corners = np.sort(faces[order], axis=1)
    neighbours = [sorted(g for g in across[f] if g >= 0) for f in order]
    neighbours = [[int(rank[g]) for g in row] + [-1] * (3 - len(row)) for row in neighbours]
    for _ in range(2):  # the first engine finds the order, the second reuses it
        engine = _DualNumba(mesh, "uniform")
        np.testing.assert_array_equal(engine.corners, corners)
        np.testing.assert_array_equal(engine.neighbours, neighbours)


@needs_jit
def test_at_scale_the_dual_engine_takes_its_bfs_order_from_the_topology_pass():
    """From 10⁵ faces the compiled topology pass gives the faces' BFS order with the
    components: the order of a plain-Python BFS of FF, and the engine's tables built from
    it are the ones the engine's own BFS pass writes (grid with a boundary, faces shuffled)."""

    from mesh_duality.core import kernels as jit
    from mesh_duality.core.kernels import engines as _engine_kernels
    from mesh_duality.core.smoothing.engines import _DualNumba
    from mesh_duality.core.topology import components_numpy

    grid = generators.grid(230, 230)
    faces = grid.faces[np.random.default_rng(5).permutation(grid.n_faces)]
    mesh = TriMesh(grid.points, faces)
    assert mesh.n_faces >= jit.MIN_FACES  # (the compiled pass's size)
    order = _python_bfs(mesh.face_faces.tolist())
    np.testing.assert_array_equal(mesh.topology.face_bfs_order, order)
    np.testing.assert_array_equal(mesh.topology.face_components, components_numpy(mesh.face_faces))
    engine = _DualNumba(mesh, "uniform")
    corners = np.empty_like(engine.corners)
    neighbours = np.empty_like(engine.neighbours)
    own_order, rank = np.empty(mesh.n_faces, np.int64), np.empty(mesh.n_faces, np.int64)
    _engine_kernels.bfs_dual_face_rows(mesh.faces, mesh.face_faces, own_order, rank, corners,
                                       neighbours)  # fmt: skip
    np.testing.assert_array_equal(own_order, order)
    np.testing.assert_array_equal(engine.corners, corners)
    np.testing.assert_array_equal(engine.neighbours, neighbours)


@needs_jit
@pytest.mark.parametrize("method", ["dual", "taubin"])
def test_a_one_shot_call_gives_the_same_points_and_keeps_no_engine(method):
    """``keep_engine=False`` (the CLI's call): the same points to the bit as a kept
    engine's, nothing left on the mesh, and the next call builds its engine again."""
    mesh = generators.jitter(generators.icosphere(3), 0.02, seed=4)
    kept = smooth(mesh, method, 0.6307, -0.6732, 7, backend="numba").points
    one_shot = generators.jitter(generators.icosphere(3), 0.02, seed=4)
    once = smooth(one_shot, method, 0.6307, -0.6732, 7, backend="numba", keep_engine=False)
    assert once.points.tobytes() == kept.tobytes()
    cached = [k for k in one_shot.topology.__dict__.get("_smoothing_cache", {}) if "engine" in k]
    assert cached == []
    again = smooth(one_shot, method, 0.6307, -0.6732, 7, backend="numba", keep_engine=False)
    assert again.points.tobytes() == kept.tobytes()
