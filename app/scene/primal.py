"""The primal mesh M = (P, F) as pyvista objects: surface, boundary, normals.

Points are copied: VTK wraps a numpy array without honouring its read-only flag, and views
update datasets in place, which would otherwise write into the immutable mesh.
"""

from __future__ import annotations

import numpy as np
import pyvista as pv

from ...core.mesh import TriMesh


def primal_polydata(mesh: TriMesh) -> pv.PolyData:
    """The triangles, with point data ``valence`` (Table 1's k) and cell data ``face_index``."""
    poly = pv.PolyData.from_regular_faces(np.array(mesh.points, copy=True), np.asarray(mesh.faces))
    poly.point_data["valence"] = np.asarray(mesh.vertex_valence)
    poly.cell_data["face_index"] = np.arange(mesh.n_faces)
    return poly


def boundary_polydata(mesh: TriMesh) -> pv.PolyData:
    """The boundary edges as line segments (empty for a closed mesh)."""
    edges = mesh.edges[mesh.boundary_edges]
    if edges.shape[0] == 0:
        return pv.PolyData()
    lines = np.column_stack([np.full(edges.shape[0], 2), edges]).ravel()
    return pv.PolyData(np.array(mesh.points, copy=True), lines=lines)


def normals_polydata(mesh: TriMesh, scale: float | None = None) -> pv.PolyData:
    """Face normals as segments from each barycenter (zero-area faces have none)."""
    scale = 0.5 * mesh.mean_edge_length if scale is None else scale
    start = mesh.face_barycenters
    end = start + scale * mesh.face_normals
    points = np.vstack([start, end])
    n = start.shape[0]
    lines = np.column_stack([np.full(n, 2), np.arange(n), np.arange(n) + n]).ravel()
    return pv.PolyData(points, lines=lines)


def vertices_polydata(mesh: TriMesh) -> pv.PolyData:
    """The referenced vertices as points."""
    return pv.PolyData(np.array(mesh.points, copy=True)[mesh.vertex_valence > 0])


def point_polydata(point: np.ndarray) -> pv.PolyData:
    """One point (a marker: the vertex being moved, a picked position)."""
    return pv.PolyData(np.array(point, dtype=np.float64).reshape(1, 3))
