"""The masks of Fig. 8 at vertices without neighbours (issue 32, defect 1): an isolated
triangle and an unreferenced vertex give datasets whose cell data fit their cells."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from mesh_duality.core.io import read_mesh
from mesh_duality.core.mesh import TriMesh

BAD = Path(__file__).parent / "data" / "bad"


def test_the_dual_mask_of_an_isolated_triangle_has_its_barycenter_and_no_edge():
    from mesh_duality.app.scene.neighbourhood import dual_mask_polydata

    mesh = read_mesh(BAD / "single_triangle.obj")
    for v in range(3):
        poly = dual_mask_polydata(mesh, v, lift=0.0)
        assert poly.n_points == 1 and poly.n_cells == 0 and poly.n_lines == 0
        np.testing.assert_allclose(poly.points[0], mesh.points.mean(axis=0))
        assert list(poly.point_data["face_index"]) == [0]
        assert list(poly.point_data["role"]) == [0]
        assert poly.cell_data["from_face"].size == 0


def test_the_primal_mask_of_a_vertex_without_neighbours_is_that_vertex_alone():
    from mesh_duality.app.scene.neighbourhood import primal_mask_polydata

    points = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [5, 5, 5]], dtype=float)
    mesh = TriMesh(points, np.array([[0, 1, 2]]))
    poly = primal_mask_polydata(mesh, 3)
    assert poly.n_points == 1 and poly.n_cells == 0
    assert list(poly.point_data["vertex"]) == [3]
    assert poly.cell_data["neighbour"].size == 0
    # a vertex with neighbours still gets one segment per neighbour
    assert primal_mask_polydata(mesh, 0).n_lines == 2
