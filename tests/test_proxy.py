"""The coarse proxy drawn while the camera moves over a large mesh (app.scene.proxy)."""

from __future__ import annotations

import numpy as np
import pytest

from mesh_duality.app.scene.dual import dual_polydata
from mesh_duality.app.scene.primal import primal_polydata
from mesh_duality.app.scene.proxy import interaction_proxy
from mesh_duality.core.dual import dual_mesh
from mesh_duality.core.generators import icosphere, uv_torus


@pytest.fixture(scope="module")
def sphere():
    return icosphere(6)  # 81,920 faces on the unit sphere


def test_proxy_has_about_the_target_faces_and_stays_on_the_surface(sphere):
    poly = primal_polydata(sphere)
    proxy = interaction_proxy(poly, target_faces=10_000)
    assert 5_000 <= proxy.n_cells <= 20_000
    assert proxy.is_all_triangles
    # cluster means of points on the unit sphere lie just inside it, within a cell's size
    radius = np.linalg.norm(proxy.points, axis=1)
    assert np.all(radius <= 1.0 + 1e-12)
    assert np.all(radius > 0.98)
    # and every proxy vertex is near the mesh: the sphere's points fill the same bounds
    np.testing.assert_allclose(proxy.bounds, poly.bounds, atol=0.05)


def test_proxy_of_a_torus_stays_near_its_tube():
    """Vertex clustering does not promise topology (it may pinch a thin part), but
    every proxy vertex and triangle centre stays within a grid cell of the tube."""
    torus = uv_torus(400, 200)  # 160,000 faces, tube radius 0.35 around the circle r = 1
    proxy = interaction_proxy(primal_polydata(torus), target_faces=8_000)
    centres = proxy.points[proxy.regular_faces].mean(axis=1)
    for xyz in (proxy.points, centres):
        ring = np.hypot(np.linalg.norm(xyz[:, :2], axis=1) - 1.0, xyz[:, 2])
        assert np.all(np.abs(ring - 0.35) < 0.06)
    assert 4_000 <= proxy.n_cells <= 16_000


def test_point_fields_are_averaged_and_cell_fields_follow_their_faces(sphere):
    poly = primal_polydata(sphere)
    poly.point_data["height"] = poly.points[:, 2].copy()  # linear: the mean of z is z of the mean
    poly.point_data["ones"] = np.ones(poly.n_points, dtype=np.float32)
    poly.cell_data["face_id"] = np.arange(poly.n_cells)
    poly.point_data.active_scalars_name = "height"
    proxy = interaction_proxy(poly, target_faces=10_000)
    np.testing.assert_allclose(proxy.point_data["height"], proxy.points[:, 2], atol=1e-12)
    assert proxy.point_data["ones"].dtype == np.float32
    np.testing.assert_array_equal(proxy.point_data["ones"], 1.0)
    assert proxy.point_data.active_scalars_name == "height"
    # integer point arrays keep a value of their cluster: valences of an icosphere are 5 or 6
    assert set(np.unique(proxy.point_data["valence"])) <= {5, 6}
    # each kept triangle carries the id of a distinct original face
    ids = proxy.cell_data["face_id"]
    assert ids.shape[0] == proxy.n_cells
    assert np.unique(ids).shape[0] == ids.shape[0]


def test_dual_polygons_are_triangulated_and_their_chains_left_out():
    mesh = icosphere(5)  # 10,242 dual faces (pentagons and hexagons)
    poly = dual_polydata(dual_mesh(mesh))
    proxy = interaction_proxy(poly, target_faces=4_000)
    assert proxy.is_all_triangles and proxy.n_lines == 0
    assert 2_000 <= proxy.n_cells <= 8_000
    assert set(np.unique(proxy.cell_data["table1_class"])) <= set(
        np.unique(poly.cell_data["table1_class"])
    )
    assert proxy.point_data.keys() == poly.point_data.keys()


def test_small_or_broken_inputs_are_returned_unchanged(sphere):
    poly = primal_polydata(icosphere(2))
    assert interaction_proxy(poly, target_faces=10_000) is poly
    broken = primal_polydata(sphere)
    broken.points[0] = np.nan
    assert interaction_proxy(broken, target_faces=1_000) is broken
    with pytest.raises(ValueError, match="target_faces"):
        interaction_proxy(poly, target_faces=0)


@pytest.mark.parametrize("scale", [1e-300, 1e149])
def test_proxy_of_a_mesh_at_extreme_scales_matches_the_unit_one(sphere, scale):
    unit = interaction_proxy(primal_polydata(sphere), target_faces=10_000)
    scaled = interaction_proxy(primal_polydata(sphere.with_points(sphere.points * scale)), 10_000)
    assert scaled.n_cells == unit.n_cells
    np.testing.assert_allclose(scaled.points / scale, unit.points, rtol=1e-12, atol=1e-12)


def test_a_cell_colour_on_corners_stays_each_proxy_triangles_own():
    """The dual view draws each face's colour on corners of its own: the proxy's triangles
    get corners of their own too, each in its own cell's colour, and the proxy's share of
    each colour follows the original's (a cluster's first corner would spread a rare
    colour over every triangle meeting there)."""
    mesh = icosphere(5)
    poly = dual_polydata(dual_mesh(mesh), corners=True)
    poly.point_data.active_scalars_name = "rgb"
    proxy = interaction_proxy(poly, target_faces=4_000)
    assert proxy.point_data.active_scalars_name == "rgb"
    faces = proxy.regular_faces
    assert np.array_equal(faces.ravel(), np.arange(proxy.n_points))
    corners = np.asarray(proxy.point_data["rgb"]).reshape(-1, 3, 3)
    assert np.all(corners == corners[:, :1])
    np.testing.assert_array_equal(corners[:, 0], proxy.cell_data["rgb"])
    # 12 pentagons (cyan) among 10,242 dual faces: at most a few of the ~3,000 triangles
    cyan = np.all(
        corners[:, 0] == np.asarray(poly.cell_data["rgb"])[poly.cell_data["k"] == 5][0], 1
    )
    assert cyan.sum() < 0.02 * proxy.n_cells
