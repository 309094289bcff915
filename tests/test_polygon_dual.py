"""Fig. 5: on a quad mesh the barycenter propagation stops after the seed face."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from mesh_duality.core import generators as g
from mesh_duality.core.io import read_polygons
from mesh_duality.core.polygon_dual import polygon_barycenters, polygon_propagation

ASSETS = Path(__file__).resolve().parent.parent / "assets"


def _quad_grid(n: int):
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    a = i * (n + 1) + j
    quads = np.stack([a, a + n + 1, a + n + 2, a + 1], axis=-1).reshape(-1, 4)
    xs, ys = np.meshgrid(np.arange(n + 1.0), np.arange(n + 1.0), indexing="ij")
    points = np.stack([xs.ravel(), ys.ravel(), np.zeros(xs.size)], axis=1)
    return points, np.arange(0, 4 * quads.shape[0] + 1, 4), quads.ravel()


def test_quads_stop_at_the_seed_face():
    points, offsets, indices = _quad_grid(5)
    result = polygon_propagation(offsets, indices, points.shape[0], [12])
    assert result.n_determined == 4 and result.rounds == 0
    assert set(result.blocked_faces.tolist()) >= {7, 11, 13, 17}  # the four edge neighbours
    assert "2 unknown" in result.reason


def test_triangles_propagate_everywhere():
    mesh = g.random_edge_flips(g.icosphere(2), 0.1, 1)
    offsets = np.arange(0, 3 * mesh.n_faces + 1, 3)
    result = polygon_propagation(offsets, mesh.faces.ravel(), mesh.n_vertices, [0])
    assert result.determined.all() and result.blocked_faces.size == 0


def test_the_quad_asset_and_its_barycenters():
    poly = read_polygons(ASSETS / "cross_quad.off")
    assert set(poly.face_sizes.tolist()) == {4}
    b = polygon_barycenters(poly.points, poly.face_offsets, poly.face_indices)
    first = poly.face_indices[: poly.face_offsets[1]]
    np.testing.assert_allclose(b[0], poly.points[first].mean(axis=0))
    result = polygon_propagation(poly.face_offsets, poly.face_indices, poly.n_points, [0])
    assert result.n_determined == 4 < poly.n_points
