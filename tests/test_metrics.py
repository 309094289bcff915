"""d_v, d_n, normal angles, volume and bounding-box ratios against hand-computed values."""

from __future__ import annotations

import numpy as np
import pytest

from mesh_duality.core import TriMesh, generators, metrics
from mesh_duality.core.errors import ShapeError
from mesh_duality.core.metrics import (
    ErrorReference,
    bounding_box_diagonal_ratio,
    compare,
    compared_faces,
    fast_error_arrays,
    normal_angles_deg,
    normal_errors,
    signed_volume,
    vertex_errors,
    volume_ratio,
)
from mesh_duality.core.smoothing import perturbation


def unit_cube() -> TriMesh:
    points = np.array(
        [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]],
        dtype=float,
    )
    quads = [[0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]]
    faces = [tri for a, b, c, d in quads for tri in ([a, b, c], [a, c, d])]
    return TriMesh(points, faces)


def test_vertex_errors_are_euclidean_distances():
    p = np.array([[0.0, 0, 0], [1, 1, 1], [2, 0, 0]])
    q = np.array([[3.0, 4, 0], [1, 1, 1], [2, 0, -2]])
    np.testing.assert_allclose(vertex_errors(p, q), [5.0, 0.0, 2.0])
    with pytest.raises(ShapeError):
        vertex_errors(p, q[:2])


def test_normal_errors_of_a_tilted_face_by_hand():
    flat = TriMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    angle = np.radians(30)
    tilted = flat.with_points([[0, 0, 0], [1, 0, 0], [0, np.cos(angle), np.sin(angle)]])
    # normals (0, 0, 1) and (0, -sin a, cos a): ‖n − ñ‖ = 2 sin(a/2)
    np.testing.assert_allclose(normal_errors(flat, tilted), [2 * np.sin(angle / 2)])
    np.testing.assert_allclose(normal_angles_deg(flat, tilted), [30.0])
    np.testing.assert_allclose(normal_errors(flat, flat), [0.0])


def test_zero_area_faces_are_skipped_and_counted_without_nan():
    sphere = generators.icosphere(1)
    points = sphere.points.copy()
    a, b, c = sphere.faces[5]
    points[c] = 0.5 * (points[a] + points[b])  # face 5 collapses onto a segment
    squashed = sphere.with_points(points)
    assert 5 in squashed.zero_area_faces
    faces = compared_faces(sphere, squashed)
    assert 5 not in faces and faces.shape[0] == sphere.n_faces - squashed.zero_area_faces.size
    d_n = normal_errors(sphere, squashed)
    assert d_n.shape == faces.shape and np.all(np.isfinite(d_n))
    summary = compare(squashed, sphere)
    assert summary.n_faces_skipped == squashed.zero_area_faces.size
    assert summary.n_faces_compared + summary.n_faces_skipped == sphere.n_faces
    assert np.isfinite(summary.mean_normal_angle_deg)


def test_meshes_with_different_faces_are_not_compared():
    a = generators.icosphere(1)
    b = generators.random_edge_flips(a, 0.2, seed=1)
    with pytest.raises(ShapeError):
        normal_errors(a, b)


def test_signed_volume_of_cube_and_tetrahedron():
    assert signed_volume(unit_cube()) == pytest.approx(1.0)
    tet = TriMesh(
        [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]]
    )
    assert signed_volume(tet) == pytest.approx(1 / 6)
    sphere = generators.icosphere(4)
    assert 0.99 * 4 / 3 * np.pi < signed_volume(sphere) < 4 / 3 * np.pi


def test_ratios_of_a_scaled_closed_mesh():
    cube = unit_cube()
    shift = np.array([1.0, 2.0, 3.0])
    bigger = cube.with_points(2.0 * cube.points + shift)
    assert volume_ratio(bigger, cube) == pytest.approx(8.0)
    assert bounding_box_diagonal_ratio(bigger, cube) == pytest.approx(2.0)
    summary = compare(bigger, cube)
    assert summary.volume_ratio == pytest.approx(8.0)
    assert summary.mean_normal_angle_deg == pytest.approx(0.0, abs=1e-6)
    d = np.linalg.norm(cube.points + shift, axis=1)
    assert summary.rms_vertex_error == pytest.approx(np.sqrt(np.mean(d**2)))
    assert summary.max_vertex_error == pytest.approx(d.max())


def test_volume_ratio_is_none_for_open_meshes():
    grid = generators.grid(3, 3)
    assert volume_ratio(grid, grid) is None
    assert compare(grid, grid).volume_ratio is None
    assert compare(grid, grid).bounding_box_diagonal_ratio == pytest.approx(1.0)


@pytest.mark.parametrize("backend", ["auto", "numpy"])
def test_fast_error_arrays_agree_with_the_trimesh_route(backend):
    closed = generators.icosphere(3)
    noisy = perturbation.normal_noise(closed, 0.4, 1)
    fast = fast_error_arrays(noisy.points, ErrorReference(closed), backend)
    expected = metrics.compare(noisy, closed)
    np.testing.assert_allclose(fast.d_v, metrics.vertex_errors(noisy.points, closed.points))
    np.testing.assert_allclose(fast.d_n, metrics.normal_errors(noisy, closed), atol=1e-14)
    got = fast.comparison
    assert got.volume_ratio == pytest.approx(expected.volume_ratio, rel=1e-12)
    assert got.rms_vertex_error == pytest.approx(expected.rms_vertex_error, rel=1e-12)
    assert got.mean_normal_angle_deg == pytest.approx(expected.mean_normal_angle_deg, rel=1e-12)
    assert got.max_normal_angle_deg == pytest.approx(expected.max_normal_angle_deg, rel=1e-12)

    # an open mesh where one face collapses to a segment: no normal, skipped, NaN in d_n
    flat = generators.grid(6, 6)
    bumps = flat.points.copy()
    bumps[:, 2] = 0.1 * np.sin(7.0 * bumps[:, 0]) * np.cos(5.0 * bumps[:, 1])
    clean = flat.with_points(bumps)
    points = np.array(clean.points)
    a, b, c = clean.faces[7]
    points[c] = 0.5 * (points[a] + points[b])
    moved = clean.with_points(points)
    fast = fast_error_arrays(points, ErrorReference(clean), backend)
    skipped = set(moved.zero_area_faces.tolist())
    assert 7 in skipped
    assert set(np.flatnonzero(np.isnan(fast.d_n)).tolist()) == skipped
    faces = metrics.compared_faces(moved, clean)
    np.testing.assert_allclose(fast.d_n[faces], metrics.normal_errors(moved, clean), atol=1e-14)
    expected = metrics.compare(moved, clean)
    assert fast.comparison.volume_ratio is None and expected.volume_ratio is None
    assert fast.comparison.n_faces_skipped == expected.n_faces_skipped == len(skipped)
    assert fast.comparison.mean_normal_angle_deg == pytest.approx(
        expected.mean_normal_angle_deg, rel=1e-12
    )


def _union(*meshes: TriMesh) -> TriMesh:
    """The meshes as the components of one mesh, in order."""
    points, faces, offset = [], [], 0
    for mesh in meshes:
        points.append(mesh.points)
        faces.append(mesh.faces + offset)
        offset += mesh.n_vertices
    return TriMesh(np.vstack(points), np.vstack(faces))


def test_component_volumes_of_a_cube_and_an_inverted_tetrahedron():
    tet = TriMesh(
        [[3, 0, 0], [4, 0, 0], [3, 1, 0], [3, 0, 1]], [[0, 1, 2], [0, 3, 1], [1, 3, 2], [0, 2, 3]]
    )  # the tetrahedron of the test above, moved and turned inside out: -1/6
    pair = _union(unit_cube(), tet)
    assert pair.n_components == 2
    assert pair.component_volumes == pytest.approx([1.0, -1 / 6])
    assert pair.component_volumes.sum() == pytest.approx(signed_volume(pair))


def test_component_volumes_compiled_and_numpy_agree_on_a_large_mesh(monkeypatch):
    from mesh_duality.core import kernels as jit

    big, small = generators.icosphere(6), generators.icosphere(2, radius=0.5)  # 81,920 + 320
    shifted = small.with_points(small.points + 3.0)
    mesh = _union(generators.subdivide(big), shifted)  # 327,680 faces: the compiled pass
    assert jit.load("mesh", mesh.n_faces) is not None or not jit.AVAILABLE
    compiled = mesh.component_volumes
    monkeypatch.setattr(jit, "AVAILABLE", False)
    plain = _union(generators.subdivide(big), shifted).component_volumes
    assert compiled == pytest.approx(plain, rel=1e-10)
    assert 0.99 * 4 / 3 * np.pi < compiled[0] < 4 / 3 * np.pi  # inscribed in the unit sphere
    assert 0.95 * np.pi / 6 < compiled[1] < np.pi / 6  # radius 0.5


@pytest.mark.parametrize("backend", ["auto", "numpy"])
def test_the_vertex_pass_alone_gives_d_v_and_its_colour_range(backend):
    from mesh_duality.core.metrics import finish_error_arrays, vertex_error_pass

    closed = generators.icosphere(3)
    noisy = perturbation.normal_noise(closed, 0.4, 1)
    first = vertex_error_pass(noisy.points, ErrorReference(closed), backend)
    d_v = metrics.vertex_errors(noisy.points, closed.points)
    np.testing.assert_allclose(first.d_v, d_v, rtol=0, atol=1e-15)
    assert first.upper("vertex") == np.percentile(d_v, 99, method="inverted_cdf")
    assert first.upper("vertex", None) == d_v.max()
    with pytest.raises(ValueError, match="normal errors"):
        first.upper("normal")
    done = finish_error_arrays(first, backend)
    assert done.d_v is first.d_v  # the pass over the faces adds d_n and the comparison
    assert done.upper("vertex") == first.upper("vertex")
