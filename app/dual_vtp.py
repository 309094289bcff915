"""Dual meshes as VTK XML PolyData (``.vtp``), for ParaView: the app side of core.io.dual.

The file holds exactly what the dual view shows (:func:`app.scene.dual.dual_polydata`):
closed dual faces as polygons, open chains as polylines, single barycenters as vertex
cells, with cell data ``primal_vertex`` restoring the order of the dual faces.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyvista as pv

from ..core.dual import DualMesh
from ..core.errors import MeshFileError
from ..core.io.dual import dual_from_lists, register_dual_format
from .scene.dual import dual_polydata


def _write(tmp: Path, dual: DualMesh) -> None:
    """VTP as ParaView reads it: see :func:`app.scene.dual.dual_polydata` for the cell data."""
    dual_polydata(dual).save(str(tmp), binary=True)


def _read(path: Path) -> DualMesh:
    poly = pv.read(str(path))
    if not isinstance(poly, pv.PolyData):
        raise MeshFileError(f"{path}: not VTK PolyData")
    faces, closed = [], []
    for cells, kind in ((poly.verts, False), (poly.lines, False), (poly.faces, True)):
        i = 0
        while i < cells.shape[0]:
            n = int(cells[i])
            faces.append(np.asarray(cells[i + 1 : i + 1 + n], dtype=np.int64))
            closed.append(kind)
            i += n + 1
    labels = poly.cell_data.get("primal_vertex")
    n_primal = poly.field_data.get("n_primal_vertices")
    if labels is not None:
        order = np.argsort(labels, kind="stable")
        faces = [faces[i] for i in order]
        closed = [closed[i] for i in order]
        labels = np.asarray(labels)[order]
    return dual_from_lists(
        np.asarray(poly.points, dtype=np.float64),
        faces,
        np.array(closed, dtype=bool),
        labels,
        int(n_primal[0]) if n_primal is not None else None,
    )


register_dual_format(".vtp", _read, _write)
