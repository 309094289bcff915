"""The dual mesh M' as pyvista objects (Figs. 1, 4a–b): faces by Table 1 class, dual edges."""

from __future__ import annotations

import numpy as np
import pyvista as pv

from ...core.dual import DualMesh
from .palette import PAPER_PALETTE, class_rgb


def _group_connectivity(dual: DualMesh, rows: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    """Offsets and connectivity (indices into the barycenters) of the dual faces ``rows``
    (all when ``None``; then ``dual.face_indices`` itself, not a copy: VTK only reads it)."""
    offsets, indices = dual.face_offsets, dual.face_indices
    if rows is None:
        return offsets, indices
    sizes = offsets[rows + 1] - offsets[rows]
    group_offsets = np.zeros(rows.shape[0] + 1, dtype=np.int64)
    np.cumsum(sizes, out=group_offsets[1:])
    # slot j of the group lies at offsets[row] + (j - group_offsets[row's place])
    place = np.repeat(np.arange(rows.shape[0]), sizes)
    slots = offsets[rows][place] + np.arange(group_offsets[-1]) - group_offsets[place]
    return group_offsets, indices[slots]


def dual_polydata(
    dual: DualMesh, palette: dict[str, str] = PAPER_PALETTE, corners: bool = False
) -> pv.PolyData:
    """Closed dual faces as polygons, open chains as polylines, single barycenters as verts.

    Cell data: ``primal_vertex`` (the vertex the dual face stands for), ``k`` (its number of
    vertices), ``table1_class`` (0 yellow … 4 black), ``closed`` and ``rgb`` (Table 1
    colour). VTK stores verts, lines, then polys: ``primal_vertex`` gives the fan order back.

    ``corners``: each cell gets points of its own (a copy of its barycenters, in its order:
    ``points == barycenters[connectivity]``) and the colour as point data ``rgb`` too, for
    a view to draw. VTK colours polygons by cell through a texture looked up per pixel;
    software OpenGL (llvmpipe) then took 330 ms a frame for the dual of a 1,485,824-face
    mesh against 165 ms with the colour on the corners, and 600 against 450 ms for the first
    frame (2-core Xeon, back faces culled). Otherwise the cells share the barycenters
    (what a file of the dual holds).
    """
    sizes = dual.dual_face_sizes
    closed = dual.face_closed
    if closed.all():  # a closed mesh: every dual face is a polygon, in fan order
        groups = {"faces": None}
        order = None
    else:
        groups = {
            "verts": np.flatnonzero(~closed & (sizes == 1)),
            "lines": np.flatnonzero(~closed & (sizes >= 2)),
            "faces": np.flatnonzero(closed),
        }
        groups = {name: rows for name, rows in groups.items() if rows.size}
        order = np.concatenate(list(groups.values()))
    connectivity = {name: _group_connectivity(dual, rows) for name, rows in groups.items()}
    if corners:  # VTK's cell order: verts, lines, polys (the order of ``groups``)
        ids = np.concatenate([conn for _, conn in connectivity.values()])
        points = np.take(dual.barycenters, ids, axis=0)  # new: views update it in place
        start = 0
        for name, (offsets, conn) in connectivity.items():
            connectivity[name] = (offsets, np.arange(start, start + conn.shape[0]))
            start += conn.shape[0]
    else:
        points = np.array(dual.barycenters, copy=True)  # views update points in place
    cells = {name: pv.CellArray.from_arrays(*arrays) for name, arrays in connectivity.items()}
    poly = pv.PolyData(points, **cells)
    if "verts" not in cells:
        poly.verts = np.zeros(0, dtype=np.int64)

    def in_order(values: np.ndarray) -> np.ndarray:
        return values if order is None else values[order]

    classes = in_order(dual.valence_classes)
    poly.cell_data["primal_vertex"] = in_order(dual.dual_face_vertex)
    poly.cell_data["k"] = in_order(sizes)
    poly.cell_data["table1_class"] = classes
    poly.cell_data["closed"] = in_order(closed).astype(np.uint8)
    poly.cell_data["rgb"] = rgb = class_rgb(classes, palette)
    if corners:
        poly.point_data["rgb"] = np.repeat(rgb, in_order(sizes), axis=0)
    poly.field_data["n_primal_vertices"] = np.array([dual.n_primal_vertices])
    return poly


def dual_edges_polydata(dual: DualMesh) -> pv.PolyData:
    """The dual graph of Fig. 1: a segment between the barycenters of faces sharing an edge."""
    edges = dual.dual_edges
    lines = np.column_stack([np.full(edges.shape[0], 2), edges]).ravel()
    return pv.PolyData(np.array(dual.barycenters, copy=True), lines=lines)
