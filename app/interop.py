"""Meshes to and from other libraries: pyvista ``PolyData``, trimesh and Open3D.

:mod:`core` takes a :class:`~core.mesh.TriMesh` or a ``(points, faces)`` pair and never
imports these libraries; this module converts at the edge. pyvista is a dependency of the
app; trimesh and Open3D are only duck-typed (``.vertices`` with ``.faces`` or
``.triangles``), never imported here.

>>> import pyvista as pv
>>> from app.interop import from_pyvista, to_pyvista
>>> mesh = from_pyvista(pv.Icosphere(nsub=1))
>>> mesh.n_vertices, mesh.n_faces
(42, 80)
>>> to_pyvista(mesh).n_cells
80
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pyvista as pv

from ..core.coerce import MeshLike, as_mesh
from ..core.errors import NonTriangleFaceError
from ..core.mesh import TriMesh


def from_pyvista(poly: pv.PolyData) -> TriMesh:
    """A validated :class:`TriMesh` of a triangle ``PolyData`` (its points and ``faces``).

    Raises :class:`~core.errors.NonTriangleFaceError` when a cell is not a triangle (call
    ``poly.triangulate()`` first if that is what you want)."""
    if not isinstance(poly, pv.PolyData):
        raise TypeError(f"from_pyvista: expected a pyvista.PolyData, got {type(poly).__name__}")
    if poly.n_cells and not poly.is_all_triangles:
        raise NonTriangleFaceError(
            "the PolyData has cells that are not triangles; call poly.triangulate() first"
        )
    faces = np.asarray(poly.faces).reshape(-1, 4)[:, 1:]
    return TriMesh(np.asarray(poly.points), faces)


def to_pyvista(
    mesh: MeshLike,
    point_data: Mapping[str, np.ndarray] | None = None,
    cell_data: Mapping[str, np.ndarray] | None = None,
) -> pv.PolyData:
    """A ``PolyData`` of ``mesh`` with its own (writable) copies of the points and faces."""
    tri = as_mesh(mesh, "to_pyvista")
    faces = np.hstack([np.full((tri.n_faces, 1), 3, dtype=np.int64), tri.faces])
    poly = pv.PolyData(np.array(tri.points, dtype=np.float64), faces.ravel())
    for name, values in (point_data or {}).items():
        poly.point_data[name] = np.array(values)
    for name, values in (cell_data or {}).items():
        poly.cell_data[name] = np.array(values)
    return poly


def from_arrays_of(other: object) -> TriMesh:
    """A :class:`TriMesh` of a trimesh ``Trimesh`` or an Open3D ``TriangleMesh``.

    Anything with ``.vertices`` and ``.faces`` (trimesh) or ``.triangles`` (Open3D, whose
    ``Vector3dVector``/``Vector3iVector`` convert with :func:`numpy.asarray`)."""
    vertices = getattr(other, "vertices", None)
    faces = getattr(other, "faces", None)
    if faces is None:
        faces = getattr(other, "triangles", None)
    if vertices is None or faces is None:
        raise TypeError(
            "from_arrays_of: expected an object with .vertices and .faces (trimesh) or "
            f".triangles (Open3D), got {type(other).__name__}"
        )
    return TriMesh(np.asarray(vertices), np.asarray(faces))


def to_arrays(mesh: MeshLike) -> tuple[np.ndarray, np.ndarray]:
    """Writable ``(points (nV, 3) float64, faces (nF, 3) int64)`` copies of ``mesh``.

    For ``trimesh.Trimesh(*to_arrays(m), process=False)`` or Open3D's
    ``TriangleMesh(Vector3dVector(points), Vector3iVector(faces))`` (Open3D wants writable,
    contiguous arrays; these are)."""
    tri = as_mesh(mesh, "to_arrays")
    return np.array(tri.points, dtype=np.float64), np.array(tri.faces, dtype=np.int64)
