"""The dual's VTK dataset: one cell per dual face, with the barycenters of the faces around
its vertex, polygons for interior vertices and chains or single points on the boundary."""

from __future__ import annotations

import numpy as np
import pytest

pv = pytest.importorskip("pyvista")

from app.scene.dual import dual_polydata  # noqa: E402
from core.dual import dual_mesh  # noqa: E402
from core.generators import grid, octahedron  # noqa: E402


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
    assert poly.n_faces == 4  # the 2 × 2 interior vertices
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
