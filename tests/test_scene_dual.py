"""The dual's VTK dataset: one cell per dual face, with the barycenters of the faces around
its vertex, polygons for interior vertices and chains or single points on the boundary."""

from __future__ import annotations

import numpy as np
import pytest

from mesh_duality.app.scene.dual import dual_polydata
from mesh_duality.core.dual import dual_mesh
from mesh_duality.core.generators import grid, octahedron


def _cells(poly) -> list[list[int]]:
    """Every cell's point ids, in VTK's order (verts, lines, polys)."""
    return [list(poly.get_cell(i).point_ids) for i in range(poly.n_cells)]


def _faces_around(faces: np.ndarray, v: int) -> set[int]:
    return set(np.flatnonzero((faces == v).any(axis=1)).tolist())


def test_octahedron_dual_is_six_squares_of_the_faces_around_each_vertex():
    mesh = octahedron()
    poly = dual_polydata(dual_mesh(mesh))
    assert poly.n_cells == 6 and poly.n_points == 8
    assert poly.n_verts == 0 and poly.n_lines == 0
    faces = np.asarray(mesh.faces)
    for cell, v in zip(_cells(poly), poly.cell_data["primal_vertex"], strict=True):
        assert len(cell) == 4 and set(cell) == _faces_around(faces, v)
    assert list(poly.cell_data["k"]) == [4] * 6


def test_boundary_grid_dual_has_polygons_inside_and_chains_and_points_on_the_boundary():
    mesh = grid(3, 3)  # 4 × 4 vertices, 18 triangles
    faces = np.asarray(mesh.faces)
    valence = np.bincount(faces.ravel(), minlength=mesh.n_vertices)
    poly = dual_polydata(dual_mesh(mesh))
    n_single = int((valence == 1).sum())  # corners with one triangle
    assert poly.n_cells == mesh.n_vertices
    assert poly.n_verts == n_single
    assert poly.GetNumberOfPolys() == 4  # the 2 × 2 interior vertices (0.45: n_faces = n_cells)
    assert poly.n_lines == mesh.n_vertices - 4 - n_single
    closed = poly.cell_data["closed"]
    for i, (cell, v) in enumerate(zip(_cells(poly), poly.cell_data["primal_vertex"], strict=True)):
        assert set(cell) == _faces_around(faces, v)
        assert bool(closed[i]) == (i >= poly.n_cells - 4)  # verts, lines, then polygons
    assert sorted(poly.cell_data["primal_vertex"]) == list(range(mesh.n_vertices))


def test_the_dual_dataset_never_writes_into_the_dual():
    dual = dual_mesh(octahedron())
    before = np.array(dual.barycenters, copy=True)
    poly = dual_polydata(dual)
    poly.points[:] += 1.0  # what an in-place view update does
    assert np.array_equal(dual.barycenters, before)


@pytest.mark.parametrize("make", [octahedron, lambda: grid(3, 3)], ids=["closed", "open"])
def test_corners_give_every_cell_copies_of_its_barycenters_and_its_colour(make):
    mesh = make()
    dual = dual_mesh(mesh)
    shared, own = dual_polydata(dual), dual_polydata(dual, corners=True)
    faces = np.asarray(mesh.faces)
    barycenters = np.asarray(mesh.points)[faces].mean(axis=1)  # by hand
    assert own.n_cells == shared.n_cells == mesh.n_vertices
    assert (own.n_verts, own.n_lines, own.GetNumberOfPolys()) == (
        shared.n_verts,
        shared.n_lines,
        shared.GetNumberOfPolys(),
    )
    # a triangle's barycenter is a corner of the dual faces of its 3 vertices: 3F corners
    assert own.n_points == 3 * mesh.n_faces
    ids = _cells(own)
    assert sorted(i for cell in ids for i in cell) == list(range(own.n_points))  # no sharing
    points = np.asarray(own.points)
    for cell, twin, v in zip(ids, _cells(shared), own.cell_data["primal_vertex"], strict=True):
        around = sorted(_faces_around(faces, v))
        assert len(cell) == len(around)
        np.testing.assert_allclose(points[cell], np.asarray(shared.points)[twin], rtol=0, atol=0)
        found = {int(np.argmin(np.linalg.norm(barycenters - p, axis=1))) for p in points[cell]}
        assert found == set(around)
    for name in ("primal_vertex", "k", "table1_class", "closed", "rgb"):
        np.testing.assert_array_equal(own.cell_data[name], shared.cell_data[name])
    sizes = [len(cell) for cell in ids]
    np.testing.assert_array_equal(own.point_data["rgb"], np.repeat(own.cell_data["rgb"], sizes, 0))
