"""The reconstruction of Sec. 4.2 as pyvista objects (Fig. 4c): error, propagation, seeds.

Shared by the GUI's Reconstruction tab and by off-screen figures. Every builder takes plain
arrays (the result of :func:`core.reconstruction.methods.reconstruct` and the input mesh) and never
mutates them. Errors span round-off (1e-16) to overflow (1e+100 and beyond, eq. (3) on a
big mesh), so they are shown as log10 by default, undetermined vertices as NaN and
non-finite ones above the colour range — none of them can break a view.

Lengths are scale-safe (:mod:`core.numeric`): a mesh at 1e-300 has the diagonal, errors and
residual of the same mesh at 1 times 1e-300 (``np.linalg.norm`` would square them to 0), so
an error divided by :func:`bounding_box_diagonal` is the same relative error at every scale.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pyvista as pv

from ...core import numeric

ERROR_FLOOR = 1e-17
"""Errors below this (exact zeros, seeds) are drawn as this value on the log10 scale."""

DISPLAY_CAP = 5.0
"""Displayed vertices stay within this many bounding-box diagonals of their input position."""

NEWEST_FRACTION = 0.01
"""Share of n_F highlighted as "newest" in the propagation replay (at least one face)."""


# ---------------------------------------------------------------------- errors
def vertex_errors(
    points: np.ndarray, reference: np.ndarray, determined: np.ndarray | None = None
) -> np.ndarray:
    """‖p_reconstructed − p_input‖ per vertex: NaN where undetermined, inf where non-finite.

    Each row is divided by its own largest component before squaring, so an error is
    neither squared to 0 (below ~1e-154, a mesh at 1e-300) nor to inf (above ~1e154, an
    exploding eq. (3)), and round-off errors keep their digits beside exploded vertices.

    Parameters
    ----------
    points, reference : (nV, 3) float
    determined : (nV,) bool or None
        Vertices the method determined (``Reconstruction.determined``); None means all.
    """
    with np.errstate(over="ignore", invalid="ignore"):
        diff = np.asarray(points, dtype=np.float64) - np.asarray(reference, dtype=np.float64)
        # scale before squaring so errors up to ~1e300 do not overflow in the norm
        scale = np.max(np.abs(diff), axis=1)
        safe = np.where(np.isfinite(scale) & (scale > 0), scale, 1.0)
        errors = safe * np.sqrt(np.sum((diff / safe[:, None]) ** 2, axis=1))
        errors = np.where(scale == 0, 0.0, errors)
    errors = np.where(np.isfinite(errors), errors, np.inf)
    if determined is not None:
        errors = np.where(np.asarray(determined, dtype=bool), errors, np.nan)
    return errors


@dataclass(frozen=True)
class ErrorDisplay:
    """Per-vertex values to colour by, their colour range and what they hide.

    ``values`` is log10(max(error, ERROR_FLOOR)) or the error itself; undetermined vertices
    are NaN (drawn in the NaN colour) and non-finite errors sit just above ``clim`` (drawn
    in the above-range colour).
    """

    values: np.ndarray
    clim: tuple[float, float]
    log: bool
    n_undetermined: int
    n_nonfinite: int
    max_error: float
    """Largest finite error (NaN when there is none)."""

    @property
    def title(self) -> str:
        # VTK's scalar-bar font has no '‖': plain ASCII
        return "log10 error" if self.log else "error"


def error_display(errors: np.ndarray, log: bool = True) -> ErrorDisplay:
    """Colour values for :func:`vertex_errors` output (log10 by default)."""
    errors = np.asarray(errors, dtype=np.float64)
    undetermined = np.isnan(errors)
    nonfinite = np.isinf(errors)
    finite = ~undetermined & ~nonfinite
    if log:
        with np.errstate(divide="ignore", invalid="ignore"):
            values = np.log10(np.maximum(errors, ERROR_FLOOR))
    else:
        values = errors.copy()
    if finite.any():
        lo, hi = float(values[finite].min()), float(values[finite].max())
        if log:
            lo, hi = float(np.floor(lo)), float(np.ceil(hi))
    else:
        lo, hi = (np.log10(ERROR_FLOOR), 0.0) if log else (0.0, 1.0)
    if not hi > lo:
        hi = lo + (1.0 if log else max(abs(lo), 1.0) * 1e-3 + ERROR_FLOOR)
    values = np.where(nonfinite, hi + (hi - lo), values)
    values = np.where(undetermined, np.nan, values)
    max_error = float(errors[finite].max()) if finite.any() else float("nan")
    return ErrorDisplay(
        values=values,
        clim=(lo, hi),
        log=log,
        n_undetermined=int(undetermined.sum()),
        n_nonfinite=int(nonfinite.sum()),
        max_error=max_error,
    )


def display_points(
    points: np.ndarray, reference: np.ndarray, determined: np.ndarray, cap: float
) -> tuple[np.ndarray, int]:
    """Where to draw each vertex, and how many had to be pulled in.

    A determined vertex is drawn where it was reconstructed unless it is more than ``cap``
    from its input position (an exploding eq. (3)); then it is drawn at distance ``cap`` in
    the same direction, so the spikes stay visible and the camera sensible. Undetermined and
    non-finite vertices are drawn at their input position (coloured as such by
    :func:`error_display`).
    """
    reference = np.asarray(reference, dtype=np.float64)
    with np.errstate(over="ignore", invalid="ignore"):
        diff = np.asarray(points, dtype=np.float64) - reference
        length = vertex_errors(points, reference)
        ok = np.asarray(determined, dtype=bool) & np.all(np.isfinite(diff), axis=1)
        far = ok & (length > cap)
        factor = np.where(far, cap / np.where(far, length, 1.0), 1.0)
        shown = np.where(ok[:, None], reference + diff * factor[:, None], reference)
    return shown, int(far.sum())


def bounding_box_diagonal(points: np.ndarray) -> float:
    """Diagonal of the axis-aligned box of ``points`` (0 for none), without underflow.

    :func:`core.numeric.norm` of the box's extent: 2.9e-300 for the icosahedron at 1e-300
    (``np.linalg.norm`` gives 0 there), the same bits as ``np.linalg.norm`` otherwise. For
    a mesh's own points it is :attr:`core.mesh.TriMesh.bounding_box_diagonal` (when every
    vertex is in a face).
    """
    points = np.asarray(points, dtype=np.float64)
    if points.shape[0] == 0:
        return 0.0
    lo, hi = numeric.column_bounds(points)
    return numeric.norm(hi - lo)


def relative_to_diagonal(value: float, diagonal: float) -> float:
    """``value / diagonal``, the diagonal floored at the smallest normal float.

    A relative error or residual (errors of a mesh at 1e-300 are ~1e-316, its diagonal
    ~1e-300: the ratio is round-off, as at scale 1). A zero diagonal (every vertex in one
    place) gives a huge but finite ratio for a non-zero value and 0 for a zero one, never
    NaN or a ZeroDivisionError.
    """
    return float(value) / max(float(diagonal), np.finfo(float).tiny)


# ---------------------------------------------------------------------- kernel family
def kernel_family_points(points: np.ndarray, basis: np.ndarray, offsets: np.ndarray) -> np.ndarray:
    """P + Σ_j basis[:, j] ⊗ offsets[j]: meshes with the same dual (Sec. 4.3, eq. 6 family).

    Parameters
    ----------
    points : (nV, 3) float
    basis : (nV, d) float
        ``KernelInfo.basis`` (N_FV @ basis = 0).
    offsets : (d, 3) float
        t_j per coordinate: column a moves coordinate a along basis column j.
    """
    basis = np.asarray(basis, dtype=np.float64)
    offsets = np.asarray(offsets, dtype=np.float64).reshape(basis.shape[1], 3)
    return np.asarray(points, dtype=np.float64) + basis @ offsets


def dual_residual(
    points: np.ndarray,
    faces: np.ndarray,
    barycenters: np.ndarray,
    determined: np.ndarray | None = None,
) -> float:
    """max_f ‖N_FV P − B‖ (eq. 6): how far P is from having the dual (B, G).

    With ``determined`` only faces whose three vertices are determined count; NaN when
    there is no such face (nothing to measure), inf when a residual is not finite.
    """
    p = np.asarray(points, dtype=np.float64)
    f = np.asarray(faces)
    b = np.asarray(barycenters, dtype=np.float64)
    if determined is not None:
        keep = np.all(np.asarray(determined, dtype=bool)[f], axis=1)
        f, b = f[keep], b[keep]
    if f.shape[0] == 0:
        return float("nan")
    with np.errstate(over="ignore", invalid="ignore"):
        centre = (p[f[:, 0]] + p[f[:, 1]] + p[f[:, 2]]) / 3.0
        residual = numeric.row_norms(centre - b)  # not 0 at 1e-300
    return float(np.max(np.where(np.isfinite(residual), residual, np.inf)))


# ---------------------------------------------------------------------- pyvista builders
def _bare_polydata(points: np.ndarray) -> pv.PolyData:
    """Points without the one-vertex cells ``pv.PolyData(points)`` would add."""
    poly = pv.PolyData()
    poly.points = np.asarray(points, dtype=np.float64)
    return poly


def reconstruction_polydata(
    points: np.ndarray, faces: np.ndarray, errors: np.ndarray, log: bool = True
) -> tuple[pv.PolyData, ErrorDisplay]:
    """The reconstructed mesh with point data ``error`` (raw, NaN = undetermined, inf =
    non-finite), ``log10_error`` and ``display`` (what the colour map shows)."""
    display = error_display(errors, log)
    poly = pv.PolyData.from_regular_faces(np.asarray(points, float), np.asarray(faces))
    errors = np.asarray(errors, dtype=np.float64)
    poly.point_data["error"] = errors
    with np.errstate(divide="ignore", invalid="ignore"):
        poly.point_data["log10_error"] = np.log10(np.maximum(errors, ERROR_FLOOR))
    poly.point_data["display"] = display.values
    return poly, display


def newest_count(n_faces: int) -> int:
    """How many of the most recently visited faces are highlighted (~1 % of n_F, ≥ 1)."""
    return max(1, int(np.ceil(NEWEST_FRACTION * n_faces)))


def propagation_cells(
    faces: np.ndarray, visiting_order: np.ndarray, face_depth: np.ndarray, step: int
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The first ``step`` faces of the BFS of eq. (3), as VTK cells and cell data.

    Cell i is face ``visiting_order[i]``. Cell data: ``face_index``, ``depth`` (BFS layer)
    and ``newest`` (1 for the last :func:`newest_count` faces visited so far).
    """
    faces = np.asarray(faces)
    step = int(np.clip(step, 0, visiting_order.shape[0]))
    shown = np.asarray(visiting_order[:step], dtype=np.int64)
    tri = faces[shown]
    cells = np.column_stack([np.full(step, 3, dtype=np.int64), tri]).ravel()
    newest = np.zeros(step, dtype=np.uint8)
    newest[max(0, step - newest_count(faces.shape[0])) :] = 1
    data = {
        "face_index": shown,
        "depth": np.asarray(face_depth, dtype=np.int64)[shown],
        "newest": newest,
    }
    return cells, data


def propagation_polydata(
    points: np.ndarray,
    faces: np.ndarray,
    visiting_order: np.ndarray,
    face_depth: np.ndarray,
    step: int,
) -> pv.PolyData:
    """The faces visited after ``step`` steps of eq. (3) (see :func:`propagation_cells`)."""
    cells, data = propagation_cells(faces, visiting_order, face_depth, step)
    poly = _bare_polydata(points)
    poly.faces = cells
    for name, values in data.items():
        poly.cell_data[name] = values
    return poly


def set_propagation_step(
    poly: pv.PolyData,
    faces: np.ndarray,
    visiting_order: np.ndarray,
    face_depth: np.ndarray,
    step: int,
) -> None:
    """Change the step of a :func:`propagation_polydata` in place (its actor is kept)."""
    cells, data = propagation_cells(faces, visiting_order, face_depth, step)
    poly.faces = cells
    for name, values in data.items():
        poly.cell_data[name] = values
    poly.Modified()


def seed_polydata(points: np.ndarray, seed_edges: np.ndarray) -> tuple[pv.PolyData, pv.PolyData]:
    """Seed edges (v, w) of eq. (4) as line segments, and their end points v, w.

    Both share the full point array, so moving the mesh moves them in place.
    """
    points = np.asarray(points, dtype=np.float64)
    seeds = np.asarray(seed_edges, dtype=np.int64).reshape(-1, 2)
    lines = _bare_polydata(points)
    if seeds.shape[0]:
        lines.lines = np.column_stack([np.full(seeds.shape[0], 2), seeds]).ravel()
    ends = _bare_polydata(points)
    unique = np.unique(seeds.ravel())
    if unique.size:
        ends.verts = np.column_stack([np.ones(unique.size, dtype=np.int64), unique]).ravel()
    return lines, ends
