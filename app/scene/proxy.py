"""A coarse stand-in for a large surface, drawn while the camera moves (interactive rotation of
large meshes).

Vertex clustering (Rossignac–Borrel): points are binned on a uniform grid, each occupied
cell becomes one vertex at the mean of its points, and a triangle survives when its three
corners fall in three different cells. It is one sort and a few ``bincount``s, O(n log n)
with no Python loop, so a proxy of a 10⁶-face mesh costs about a tenth of a second, and
it keeps the fields the views are coloured by: point arrays are averaged per cell (the
first point's value for integer arrays such as classes), cell arrays follow their
surviving triangles. VTK's ``vtkQuadricClustering`` is as fast but drops point data.
"""

from __future__ import annotations

import numpy as np
import pyvista as pv
from vtkmodules.util.numpy_support import vtk_to_numpy

PROXY_FACES = 25_000
"""Triangles a proxy aims at: drawn in a few milliseconds even with software OpenGL."""


def interaction_proxy(dataset: pv.PolyData, target_faces: int = PROXY_FACES) -> pv.PolyData:
    """A vertex-clustered copy of the surface ``dataset`` with about ``target_faces``
    triangles and the same point and cell arrays (same active scalars).

    When the active point scalars are also a cell array (a cell's colour copied onto
    corners of its own, :func:`app.scene.dual.dual_polydata` with ``corners``), each proxy
    triangle gets corners of its own with its cell's value, as the original is drawn.

    Polygons are triangulated first (cell arrays repeat on each triangle); lines and
    vertex cells (the dual's boundary chains) are left out. A dataset at or below
    ``target_faces`` triangles, or with non-finite points, is returned as is.
    """
    if target_faces < 1:
        raise ValueError(f"target_faces must be positive, got {target_faces}")
    surface = dataset if dataset.is_all_triangles else _triangles_only(dataset)
    if surface.n_cells <= target_faces or surface.n_points == 0:
        return dataset
    points = np.asarray(surface.points, dtype=np.float64)
    if not np.isfinite(points).all():
        return dataset
    faces = surface.regular_faces
    # the grid is laid on points scaled to about 1 (so 1e-300 or 1e149 meshes neither
    # underflow nor overflow); the proxy's points are means of the original ones
    scale = float(np.abs(points).max()) or 1.0
    unit = points / scale
    cell_size = _cell_size(unit, faces, target_faces)
    cells = np.floor((unit - unit.min(axis=0)) / cell_size).astype(np.int64)
    extent = cells.max(axis=0) + 1
    keys = (cells[:, 0] * extent[1] + cells[:, 1]) * extent[2] + cells[:, 2]
    _, first, cluster = np.unique(keys, return_index=True, return_inverse=True)
    n_clusters = first.shape[0]
    counts = np.bincount(cluster, minlength=n_clusters).astype(np.float64)

    corners = cluster[faces]
    keep = (
        (corners[:, 0] != corners[:, 1])
        & (corners[:, 1] != corners[:, 2])
        & (corners[:, 0] != corners[:, 2])
    )
    means = _cluster_mean(points, cluster, counts)
    triangles = corners[keep].astype(np.int64)
    coloured = surface.point_data.active_scalars_name
    if coloured is not None and coloured in surface.cell_data:
        # the points carry a copy of a cell array (each cell on corners of its own, as
        # the dual's faces are drawn): the proxy's triangles get corners of their own too,
        # coloured by their own cell, not by whichever point came first in a cluster
        corner_of = triangles.ravel()
        proxy = pv.PolyData.from_regular_faces(
            means[corner_of], np.arange(corner_of.shape[0]).reshape(-1, 3)
        )
    else:
        corner_of = None
        proxy = pv.PolyData.from_regular_faces(means, triangles)
    for name in surface.point_data.keys():
        values = np.asarray(surface.point_data[name])
        if values.shape[0] != surface.n_points:
            continue
        if name == coloured and corner_of is not None:
            values = np.asarray(surface.cell_data[name])[keep]
            proxy.point_data[name] = np.repeat(values, 3, axis=0)
            continue
        if np.issubdtype(values.dtype, np.floating):
            reduced = _cluster_mean(values, cluster, counts).astype(values.dtype)
        else:
            reduced = values[first]
        proxy.point_data[name] = reduced if corner_of is None else reduced[corner_of]
    for name in surface.cell_data.keys():
        values = np.asarray(surface.cell_data[name])
        if values.shape[0] == surface.n_cells:
            proxy.cell_data[name] = values[keep]
    _copy_active_scalars(surface, proxy)
    return proxy


def _triangles_only(dataset: pv.PolyData) -> pv.PolyData:
    """The polygons of ``dataset`` fanned into triangles (v₀, vᵢ, vᵢ₊₁), with their point
    arrays and the cell arrays of their polygons; lines and vertex cells dropped. In numpy:
    ``vtkTriangleFilter`` takes ~1 s on the 625,000 polygons of a 1.25·10⁶-face dual."""
    polys = dataset.GetPolys()
    if polys is None or polys.GetNumberOfCells() == 0:
        return pv.PolyData()
    offsets = vtk_to_numpy(polys.GetOffsetsArray()).astype(np.int64)
    connectivity = vtk_to_numpy(polys.GetConnectivityArray()).astype(np.int64)
    sizes = np.diff(offsets)
    n_triangles = np.maximum(sizes - 2, 0)
    polygon = np.repeat(np.arange(sizes.shape[0]), n_triangles)
    first = np.cumsum(n_triangles) - n_triangles
    local = np.arange(polygon.shape[0]) - np.repeat(first, n_triangles) + 1
    start = offsets[:-1][polygon]
    triangles = np.stack(
        [connectivity[start], connectivity[start + local], connectivity[start + local + 1]],
        axis=1,
    )
    surface = pv.PolyData.from_regular_faces(np.asarray(dataset.points), triangles)
    for name in dataset.point_data.keys():
        surface.point_data[name] = dataset.point_data[name]
    skip = dataset.n_verts + dataset.n_lines  # VTK orders cells: verts, lines, polys
    for name in dataset.cell_data.keys():
        values = np.asarray(dataset.cell_data[name])
        if values.shape[0] == dataset.n_cells:
            surface.cell_data[name] = values[skip + polygon]
    _copy_active_scalars(dataset, surface)
    return surface


def _cell_size(points: np.ndarray, faces: np.ndarray, target_faces: int) -> float:
    """Grid spacing that leaves about ``target_faces`` triangles: a surface of V vertices
    at mean spacing ℓ keeps about V·(ℓ/h)² of them, and F ≈ 2V for a closed mesh."""
    sample = faces[:: max(1, faces.shape[0] // 20_000)]
    lengths = np.linalg.norm(points[sample[:, 1]] - points[sample[:, 0]], axis=1)
    spacing = float(np.mean(lengths))
    diagonal = float(np.linalg.norm(np.ptp(points, axis=0)))
    if not spacing > 0.0:
        spacing = diagonal / np.sqrt(points.shape[0]) if diagonal > 0.0 else 1.0
    scale = np.sqrt(faces.shape[0] / target_faces)
    return max(spacing * scale, np.finfo(np.float64).tiny)


def _cluster_mean(values: np.ndarray, cluster: np.ndarray, counts: np.ndarray) -> np.ndarray:
    values = np.asarray(values, dtype=np.float64)
    flat = values.reshape(values.shape[0], -1)
    means = np.empty((counts.shape[0], flat.shape[1]))
    for column in range(flat.shape[1]):  # components (3 at most), not vertices
        means[:, column] = np.bincount(cluster, weights=flat[:, column], minlength=counts.size)
    means /= counts[:, None]
    return means.reshape((counts.shape[0], *values.shape[1:]))


def _copy_active_scalars(source: pv.PolyData, target: pv.PolyData) -> None:
    name = source.point_data.active_scalars_name
    if name is not None and name in target.point_data:
        target.point_data.active_scalars_name = name
    name = source.cell_data.active_scalars_name
    if name is not None and name in target.cell_data:
        target.cell_data.active_scalars_name = name
