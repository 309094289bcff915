"""Builders the off-screen figures need beyond the GUI's: polygon meshes, dashed lines, views.

Pure builders, no widgets (docs/architecture.md: app/scene is shared by the GUI and app/figures):

* :func:`polygon_polydata` and :func:`polygon_face_pairs` draw a polygon mesh (Fig. 5's quad
  mesh, read with :func:`core.io.read_polygons`) and its dual graph;
* :func:`dashed_polydata` cuts segments into dashes (VTK's OpenGL2 back end has no line
  stipple), for the "dotted line" of the dual in Figs. 1 and 5;
* :func:`principal_view` and :func:`close_up_view` are camera poses: a whole mesh seen
  across its thinnest principal axis, and a vertex's neighbourhood seen along its normal.

The colours of Figs. 2, 3 and 8 are the Inspector tab's (app/gui/panels/inspector_panel.py),
repeated here because app/scene must not import the GUI.
"""

from __future__ import annotations

import numpy as np
import pyvista as pv

from ...core import numeric
from ...core.io import PolygonMesh
from ...core.mesh import TriMesh
from .neighbourhood import CameraPose, camera_pose

PLUS_FACE, MINUS_FACE = "#f6c66b", "#8fc6ec"
"""Fan faces whose barycenter has sign + / − in the alternating sum (eqs. 1–2)."""
PLUS_POINT, MINUS_POINT = "#e69f00", "#0072b2"
W_COLOUR = "#cc0066"
"""w and the edge vw."""
PRIMAL_MASK_COLOUR = "#009e73"
DUAL_MASK_COLOUR = "#0072b2"
OUTER_FACE, FAN_FACE = "#d9c2ef", "#b9def5"
SURFACE = "#e2ddd0"
"""Neutral surface colour of the meshes."""
EDGE = "#6b6b6b"
DUAL_GRAPH = "#c0392b"
"""The dual graph of Fig. 1 and the dual of Fig. 5."""


def hex_rgb(colour: str) -> np.ndarray:
    """``"#rrggbb"`` as a (3,) uint8 array."""
    colour = colour.lstrip("#")
    return np.array([int(colour[i : i + 2], 16) for i in (0, 2, 4)], dtype=np.uint8)


# ---------------------------------------------------------------------- polygon meshes
def _cell_array(offsets: np.ndarray, indices: np.ndarray) -> np.ndarray:
    sizes = np.diff(offsets)
    out = np.empty(sizes.shape[0] + indices.shape[0], dtype=np.int64)
    starts = offsets[:-1] + np.arange(sizes.shape[0])
    out[starts] = sizes
    mask = np.ones(out.shape[0], dtype=bool)
    mask[starts] = False
    out[mask] = indices
    return out


def polygon_polydata(mesh: PolygonMesh) -> pv.PolyData:
    """The faces of a polygon mesh (any sizes); cell data ``face_index`` and ``size``."""
    poly = pv.PolyData(
        np.asarray(mesh.points, dtype=np.float64),
        faces=_cell_array(np.asarray(mesh.face_offsets), np.asarray(mesh.face_indices)),
    )
    poly.cell_data["face_index"] = np.arange(mesh.n_faces)
    poly.cell_data["size"] = mesh.face_sizes
    return poly


def polygon_face_pairs(mesh: PolygonMesh) -> np.ndarray:
    """(e, 2) pairs of faces sharing an edge (the arcs of the dual graph, Sec. 3), sorted."""
    offsets = np.asarray(mesh.face_offsets)
    idx = np.asarray(mesh.face_indices)
    sizes = np.diff(offsets)
    face = np.repeat(np.arange(sizes.shape[0]), sizes)
    slot = np.arange(idx.shape[0])
    nxt = np.where(slot + 1 == offsets[face + 1], offsets[face], slot + 1)
    a, b = idx, idx[nxt]
    key = np.minimum(a, b) * (mesh.n_points + 1) + np.maximum(a, b)
    order = np.argsort(key, kind="stable")
    key_sorted, face_sorted = key[order], face[order]
    same = np.flatnonzero(key_sorted[1:] == key_sorted[:-1])
    pairs = np.stack([face_sorted[same], face_sorted[same + 1]], axis=1)
    return np.unique(np.sort(pairs, axis=1), axis=0)


def lines_polydata(points: np.ndarray, pairs: np.ndarray) -> pv.PolyData:
    """Segments between ``points[pairs[:, 0]]`` and ``points[pairs[:, 1]]``."""
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    poly = pv.PolyData()
    poly.points = np.asarray(points, dtype=np.float64)
    if pairs.shape[0]:
        poly.lines = np.column_stack([np.full(pairs.shape[0], 2), pairs]).ravel()
    return poly


def dashed_polydata(
    points: np.ndarray, pairs: np.ndarray, dash: float, gap_ratio: float = 0.8
) -> pv.PolyData:
    """Segments cut into dashes about ``dash`` long, with gaps ``gap_ratio`` × a dash.

    Every segment gets a whole number of dash periods (at least one), so the dashes end
    at both end points; vectorized over all segments.
    """
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    if pairs.shape[0] == 0:
        return pv.PolyData()
    p = np.asarray(points, dtype=np.float64)
    start, end = p[pairs[:, 0]], p[pairs[:, 1]]
    length = numeric.row_norms(end - start)
    period = dash * (1.0 + gap_ratio)
    n = np.maximum(1, np.round(length / period).astype(np.int64))
    seg = np.repeat(np.arange(pairs.shape[0]), n)
    j = np.arange(seg.shape[0]) - np.repeat(np.cumsum(n) - n, n)
    # dash j of a segment covers [j, j + 1/(1+gap)] of its n periods; the last one ends at 1
    on = 1.0 / (1.0 + gap_ratio)
    t0 = j / n[seg]
    t1 = np.minimum((j + on) / n[seg], 1.0)
    t1 = np.where(j == n[seg] - 1, 1.0, t1)
    direction = (end - start)[seg]
    a = start[seg] + t0[:, None] * direction
    b = start[seg] + t1[:, None] * direction
    m = a.shape[0]
    dashes = np.empty((2 * m, 3))
    dashes[0::2], dashes[1::2] = a, b
    lines = np.column_stack([np.full(m, 2), 2 * np.arange(m), 2 * np.arange(m) + 1]).ravel()
    return pv.PolyData(dashes, lines=lines)


# ---------------------------------------------------------------------- views
def principal_frame(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Centre and principal axes (rows, by decreasing extent) of a point set."""
    p = np.asarray(points, dtype=np.float64)
    centre = 0.5 * (p.min(axis=0) + p.max(axis=0))
    spread = p - p.mean(axis=0)
    spread /= numeric.power_of_two_scale(spread)  # exact: the axes of a mesh at 1e-300 too
    _, _, vt = np.linalg.svd(spread, full_matrices=False)
    axes = vt.copy()
    # a deterministic sign: each axis points to where most of the extent is
    for i in range(3):
        proj = (p - centre) @ axes[i]
        if abs(proj.max()) < abs(proj.min()):
            axes[i] = -axes[i]
    return centre, axes


def principal_view(
    points: np.ndarray,
    azimuth: float = 25.0,
    elevation: float = 18.0,
    up: np.ndarray | None = None,
    view_angle: float = 30.0,
    fill: float = 0.92,
    aspect: float = 4.0 / 3.0,
) -> CameraPose:
    """A camera that sees the whole point set across its thinnest principal axis.

    The view direction is the thinnest principal direction across ``up``, turned by
    ``azimuth`` about the up axis and raised by ``elevation`` (degrees). ``up`` defaults to
    +y when the y extent is the second largest (real models are usually modelled y-up, like
    the paper's cow), else to the second principal axis. The camera is centred on the
    projected extent and backed off until it fills ``fill`` of an image of width/height
    ``aspect`` (perspective, vertical view angle ``view_angle``).
    """
    p = np.asarray(points, dtype=np.float64)
    centre, axes = principal_frame(p)
    extent = p.max(axis=0) - p.min(axis=0)
    if up is None:
        order = np.argsort(extent)[::-1]
        up_vec = np.eye(3)[order[1]] if order[1] == 1 else axes[1]
    else:
        up_vec = np.asarray(up, dtype=np.float64)
    up_vec = up_vec / np.linalg.norm(up_vec)
    # view direction: the principal direction most orthogonal to up, among the two others
    candidates = [a for a in axes if abs(np.dot(a, up_vec)) < 0.9]
    view = min(candidates, key=lambda a: np.ptp((p - centre) @ a)) if candidates else axes[2]
    view = view - np.dot(view, up_vec) * up_vec
    view /= np.linalg.norm(view)
    if np.dot(view, np.array([0.0, 0.0, 1.0])) < 0 and abs(view[2]) > 0.5:
        view = -view
    side = np.cross(up_vec, view)
    az, el = np.radians(azimuth), np.radians(elevation)
    direction = np.cos(el) * (np.cos(az) * view + np.sin(az) * side) + np.sin(el) * up_vec
    camera_up = up_vec - np.dot(up_vec, direction) * direction
    camera_up /= np.linalg.norm(camera_up)
    right = np.cross(direction, camera_up)
    # fit the projected extent: centre on it, then back off until both sides fit
    rel = p - centre
    x, y, depth = rel @ right, rel @ camera_up, rel @ direction
    centre = centre + 0.5 * (x.max() + x.min()) * right + 0.5 * (y.max() + y.min()) * camera_up
    x = x - 0.5 * (x.max() + x.min())
    y = y - 0.5 * (y.max() + y.min())
    tan_half = np.tan(np.radians(view_angle) / 2.0)
    # a point at depth z (towards the camera) fits when |y| <= fill (d - z) tan(angle / 2)
    need = np.maximum(np.abs(y) / tan_half, np.abs(x) / (tan_half * aspect)) / fill + depth
    distance = float(need.max())
    half_w = 0.5 * float(np.ptp(x)) / fill
    half_h = 0.5 * float(np.ptp(y)) / fill
    return CameraPose(
        tuple(float(c) for c in centre + distance * direction),
        tuple(float(c) for c in centre),
        tuple(float(c) for c in camera_up),
        float(max(half_h, half_w / aspect)),
    )


def close_up_view(mesh: TriMesh, vertex: int, rings: float = 2.6, up: object = None) -> CameraPose:
    """Look at ``vertex`` along its normal, ``rings`` ring radii filling half the view.

    :func:`app.scene.neighbourhood.camera_pose` with the up vector of :func:`principal_view`
    so that close-ups keep the orientation of the whole-mesh panels.
    """
    if up is None:
        whole = principal_view(mesh.points)
        up = whole.up
    return camera_pose(mesh, vertex, up=up, half_height=rings)


def fan_rgb(signs: np.ndarray) -> np.ndarray:
    """(k, 3) uint8 face colours of a fan by the sign of its barycenter (Fig. 2)."""
    return np.where(
        np.asarray(signs)[:, None] > 0, hex_rgb(PLUS_FACE)[None], hex_rgb(MINUS_FACE)[None]
    )


def point_rgb(signs: np.ndarray) -> np.ndarray:
    return np.where(
        np.asarray(signs)[:, None] > 0, hex_rgb(PLUS_POINT)[None], hex_rgb(MINUS_POINT)[None]
    )
