"""The dual mesh M' as pyvista objects (Figs. 1, 4a–b): faces by Table 1 class, dual edges."""

from __future__ import annotations

import numpy as np
import pyvista as pv

from app.scene.palette import PAPER_PALETTE, class_rgb
from core.dual import DualMesh


def _group_cells(dual: DualMesh, rows: np.ndarray | None) -> pv.CellArray:
    """The dual faces ``rows`` (all when ``None``) as a VTK cell array made straight from
    offsets and connectivity (no legacy ``[n, i0 .. i_{n-1}, …]`` array to convert); all
    faces share ``dual.face_indices`` without a copy (VTK only reads the cells)."""
    offsets, indices = dual.face_offsets, dual.face_indices
    if rows is None:
        return pv.CellArray.from_arrays(offsets, indices)
    sizes = offsets[rows + 1] - offsets[rows]
    group_offsets = np.zeros(rows.shape[0] + 1, dtype=np.int64)
    np.cumsum(sizes, out=group_offsets[1:])
    # slot j of the group lies at offsets[row] + (j - group_offsets[row's place])
    place = np.repeat(np.arange(rows.shape[0]), sizes)
    slots = offsets[rows][place] + np.arange(group_offsets[-1]) - group_offsets[place]
    return pv.CellArray.from_arrays(group_offsets, indices[slots])


def dual_polydata(dual: DualMesh, palette: dict[str, str] = PAPER_PALETTE) -> pv.PolyData:
    """Closed dual faces as polygons, open chains as polylines, single barycenters as verts.

    Cell data: ``primal_vertex`` (the vertex the dual face stands for), ``k`` (its number of
    vertices), ``table1_class`` (0 yellow … 4 black), ``closed`` and ``rgb`` (Table 1
    colour). VTK stores verts, lines, then polys: ``primal_vertex`` gives the fan order back.
    """
    sizes = dual.dual_face_sizes
    closed = dual.face_closed
    points = np.array(dual.barycenters, copy=True)  # views update points in place
    if closed.all():  # a closed mesh: every dual face is a polygon, in fan order
        poly = pv.PolyData(points, faces=_group_cells(dual, None))
        poly.verts = np.zeros(0, dtype=np.int64)
        order = None
    else:
        groups = {
            "verts": np.flatnonzero(~closed & (sizes == 1)),
            "lines": np.flatnonzero(~closed & (sizes >= 2)),
            "faces": np.flatnonzero(closed),
        }
        cells = {name: _group_cells(dual, rows) for name, rows in groups.items() if rows.size}
        poly = pv.PolyData(points, **cells)
        if "verts" not in cells:
            poly.verts = np.zeros(0, dtype=np.int64)
        order = np.concatenate([groups["verts"], groups["lines"], groups["faces"]])

    def in_order(values: np.ndarray) -> np.ndarray:
        return values if order is None else values[order]

    classes = in_order(dual.valence_classes)
    poly.cell_data["primal_vertex"] = in_order(dual.dual_face_vertex)
    poly.cell_data["k"] = in_order(sizes)
    poly.cell_data["table1_class"] = classes
    poly.cell_data["closed"] = in_order(closed).astype(np.uint8)
    poly.cell_data["rgb"] = class_rgb(classes, palette)
    poly.field_data["n_primal_vertices"] = np.array([dual.n_primal_vertices])
    return poly


def dual_edges_polydata(dual: DualMesh) -> pv.PolyData:
    """The dual graph of Fig. 1: a segment between the barycenters of faces sharing an edge."""
    edges = dual.dual_edges
    lines = np.column_stack([np.full(edges.shape[0], 2), edges]).ravel()
    return pv.PolyData(np.array(dual.barycenters, copy=True), lines=lines)
