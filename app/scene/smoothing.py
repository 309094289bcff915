"""Smoothing (Sec. 5, eq. 8; Figs. 7, 9, 10) as pyvista objects and matplotlib charts.

Pure builders, no widgets: the GUI's Smoothing tab shows them and off-screen figures can
save the same objects.

- :func:`smoothing_polydata` / :func:`update_smoothing_polydata`: a smoothed mesh with its
  errors against the clean input, ``d_v`` per vertex (point data) and ``d_n`` per face
  (cell data) — Figs. 7(e–f), 9(f–g), 10(f–g) — updated in place on a slider move.
- :func:`error_lookup_table` / :func:`colour_by_error`: ONE lookup table and ONE colour
  range for every compared view, so equal colours mean equal errors.
- :func:`transfer_figure` / :func:`update_transfer`: ``f_{λ,μ}^k(t) = [(1 − λt)(1 − μt)]^k``
  on ``t ∈ [0, 2]`` (the spectrum of L and L′), with k_PB = 1/λ + 1/μ and
  ``g(λ, μ) = f_{λ,μ}(t̄)``, the maximum of the parabola (not its minimum, PAPER-NOTES).
- :func:`gap_series` / :func:`gap_figure` / :func:`update_gap`: the measured
  ``‖P_dual^(k) − P_Taubin^(k)‖_F / ‖P‖_F`` for k = 1..K beside Sec. 5's bound
  ``‖N_FV‖₂ ‖N_VF‖₂ g^k(λ, μ) + g^k(λ̄, μ̄)`` (the numbers of
  :func:`core.transfer.dual_taubin_gap`, computed from cached norms and cancellable).
- :func:`sparsity_image` / :func:`draw_sparsity`: Fig. 9(h), where ``L = I − N_VV`` and
  ``L′ = I − N_FF`` have non-zeros, binned to pixels.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pyvista as pv
import scipy.sparse as sp
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from app.scene.palette import ERROR_CMAP
from core import metrics, numeric
from core.mesh import ZERO_AREA_RELATIVE, TriMesh
from core.operators import Weights
from core.smoothing import SmoothingRun
from core.transfer import g as g_value
from core.transfer import transfer_function

ERROR_MODES: tuple[str, ...] = ("vertex", "normal")
ERROR_ARRAYS = {"vertex": "d_v", "normal": "d_n"}
"""Array holding each error: ``d_v`` in point data, ``d_n`` in cell data."""
ERROR_TITLES = {"vertex": "d_v", "normal": "d_n"}
"""Scalar-bar titles (plain text: VTK's font lacks ‖ and ˜)."""
CLIP_PERCENTILE = 99.0
"""Default top of the shared colour range: this percentile of the errors of every compared
mesh (a few outliers would otherwise paint everything else in the bottom colour)."""
ABOVE_COLOUR = "#ff4fa0"
"""Errors above the colour range (clipped)."""
NAN_COLOUR = "#d9d9d9"
"""Faces with no normal (zero area) in either mesh: no d_n."""
TRANSFER_SAMPLES = 401
TRANSFER_YLIM = (-1.05, 1.55)
"""Fixed y range of the transfer chart (f(0) = 1; f_{λ,μ}(2) = (1 − 2λ)(1 − 2μ))."""
SPARSITY_BINS = 300
"""Sparsity pictures are binned to at most this many pixels a side."""

DUAL_COLOUR = "#0072b2"
TAUBIN_COLOUR = "#d55e00"
BOUND_COLOUR = "#444444"
_BOX = {"boxstyle": "round,pad=0.35", "facecolor": "#f7f7f7", "edgecolor": "#999999"}


# --------------------------------------------------------------------------- errors
@dataclass(frozen=True)
class ErrorArrays:
    """Errors of one mesh against a reference with the same faces (Figs. 7e–f).

    ``d_v[i] = ‖p_i − p̃_i‖₂`` for every vertex; ``d_n[f] = ‖n_f − ñ_f‖₂`` for every face,
    NaN where either mesh has no normal (zero area, :func:`core.metrics.compared_faces`).
    ``comparison`` is :func:`core.metrics.compare` on the same pair (RMS, angles, volume).
    """

    d_v: np.ndarray
    d_n: np.ndarray
    comparison: metrics.MeshComparison
    _uppers: dict = field(default_factory=dict, compare=False, repr=False)

    def values(self, mode: str) -> np.ndarray:
        return self.d_v if mode == "vertex" else self.d_n

    def maximum(self, mode: str) -> float:
        return self.upper(mode, None)

    def upper(self, mode: str, percentile: float | None = CLIP_PERCENTILE) -> float:
        """The ``percentile``-th percentile of the finite values (None: their maximum).

        Cached: a job computes it off the GUI thread, the GUI reads it.
        """
        key = (mode, percentile)
        if key not in self._uppers:
            values = self.values(mode)
            finite = values if mode == "vertex" else values[np.isfinite(values)]
            if finite.size == 0:
                self._uppers[key] = 0.0
            elif percentile is None:
                self._uppers[key] = float(finite.max())
            else:
                rank = min(finite.size - 1, int(np.ceil(percentile / 100.0 * finite.size)) - 1)
                self._uppers[key] = float(np.partition(finite, max(rank, 0))[max(rank, 0)])
        return self._uppers[key]


def error_arrays(mesh: TriMesh, reference: TriMesh) -> ErrorArrays:
    """:class:`ErrorArrays` of ``mesh`` against ``reference`` (same faces, unnormalised)."""
    comparison = metrics.compare(mesh, reference)
    d_v = metrics.vertex_errors(mesh.points, reference.points)
    d_n = np.full(mesh.n_faces, np.nan)
    faces = metrics.compared_faces(mesh, reference)
    d_n[faces] = metrics.normal_errors(mesh, reference)
    return ErrorArrays(d_v, d_n, comparison)


class ErrorReference:
    """What every comparison with one clean mesh needs, computed once (normals, volume…).

    ``scale`` is the reference's :attr:`TriMesh.coordinate_scale` (a power of two, 1 for
    every ordinary mesh): :func:`fast_error_arrays` computes cross products, the zero-area
    test, the diagonal and the volume on ``points / scale``, as ``TriMesh`` and
    :func:`core.metrics.volume_ratio` do, so a mesh at 1e-300 or 1e149 gets the numbers of
    the same mesh at 1 instead of zero areas, a zero diagonal or an infinite volume.
    ``scaled_volume`` is the enclosed volume of ``P / scale`` (None for an open mesh).
    """

    def __init__(self, reference: TriMesh) -> None:
        self.mesh = reference
        faces = np.asarray(reference.faces)
        self.faces = np.ascontiguousarray(faces, dtype=np.int64)
        self.corners = tuple(np.ascontiguousarray(faces[:, c]) for c in range(3))
        self.reference_points = np.ascontiguousarray(reference.points, dtype=np.float64)
        self.normals = np.ascontiguousarray(reference.face_normals)
        self.has_normal = np.ones(reference.n_faces, dtype=bool)
        self.has_normal[reference.zero_area_faces] = False
        self.referenced = reference.topology.is_referenced
        self.all_referenced = bool(self.referenced.all())
        self.closed = reference.is_closed
        self.scale = reference.coordinate_scale
        self.scaled_volume = (
            _scaled_volume(*(_scaled(self.reference_points, self.scale)[c] for c in self.corners))
            if self.closed
            else None
        )
        self.diagonal = reference.bounding_box_diagonal


def _scaled(points: np.ndarray, scale: float) -> np.ndarray:
    """``points / scale`` (``scale`` a power of two: exact); ``points`` itself for 1."""
    return points if scale == 1.0 else points / scale


def _scaled_volume(q0: np.ndarray, q1: np.ndarray, q2: np.ndarray) -> float:
    """``Σ_f q_a · (q_b × q_c) / 6`` (rows: the corners of each face): the divergence-theorem
    volume of the points ``q`` (``P / scale``)."""
    return float(np.einsum("ij,ij->i", q0, _cross(q1, q2)).sum() / 6.0)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a × b for (n, 3) arrays with the products of ``numpy.cross`` (same bits)."""
    out = np.empty_like(a)
    np.multiply(a[:, 1], b[:, 2], out=out[:, 0])
    out[:, 0] -= a[:, 2] * b[:, 1]
    np.multiply(a[:, 2], b[:, 0], out=out[:, 1])
    out[:, 1] -= a[:, 0] * b[:, 2]
    np.multiply(a[:, 0], b[:, 1], out=out[:, 2])
    out[:, 2] -= a[:, 1] * b[:, 0]
    return out


def _row_norms(rows: np.ndarray) -> np.ndarray:
    """‖row‖₂ of each row of an (n, 3) array."""
    return np.sqrt(np.einsum("ij,ij->i", rows, rows))


def _numba_kernels():
    """The one-pass kernels of :func:`fast_error_arrays`, compiled on first use (or None).

    Same formulas and operation order as the numpy path, except that sums (volume, mean
    angle) accumulate sequentially instead of pairwise (differences of ~1e-15 relative).
    """
    global _KERNELS
    if _KERNELS is not None:
        return _KERNELS or None
    try:
        import numba
    except ImportError:  # pragma: no cover - numpy path below
        _KERNELS = ()
        return None
    jit = numba.njit(cache=True, nogil=True, boundscheck=False)

    @jit
    def vertex_pass(points, reference, referenced, inv, d_v, bounds):  # pragma: no cover
        # on P / s (inv = 1 / s, a power of two): d_v = s ‖·‖, total and top of ‖·‖ / s,
        # bounds of P / s; inv = 1 for ordinary meshes (the same bits as unscaled)
        s = 1.0 / inv
        total = 0.0
        top = 0.0
        for i in range(points.shape[0]):
            dx = (points[i, 0] - reference[i, 0]) * inv
            dy = (points[i, 1] - reference[i, 1]) * inv
            dz = (points[i, 2] - reference[i, 2]) * inv
            d = np.sqrt(dx * dx + dy * dy + dz * dz)
            d_v[i] = d * s
            total += d * d
            top = max(top, d)
            if referenced[i]:
                for c in range(3):
                    q = points[i, c] * inv
                    bounds[0, c] = min(bounds[0, c], q)
                    bounds[1, c] = max(bounds[1, c], q)
        return total, top

    @jit
    def face_pass(
        points, corners, ref_normals, ref_has, threshold, closed, inv, d_n
    ):  # pragma: no cover
        # on P / s (inv = 1 / s): cross products, threshold and volume of the scaled points
        angle_sum = 0.0
        angle_max = -1.0
        count = 0
        volume = 0.0
        for f in range(corners.shape[0]):
            a, b, c = corners[f, 0], corners[f, 1], corners[f, 2]
            pa0, pa1, pa2 = points[a, 0] * inv, points[a, 1] * inv, points[a, 2] * inv
            pb0, pb1, pb2 = points[b, 0] * inv, points[b, 1] * inv, points[b, 2] * inv
            pc0, pc1, pc2 = points[c, 0] * inv, points[c, 1] * inv, points[c, 2] * inv
            e10 = pb0 - pa0
            e11 = pb1 - pa1
            e12 = pb2 - pa2
            e20 = pc0 - pa0
            e21 = pc1 - pa1
            e22 = pc2 - pa2
            c0 = e11 * e22 - e12 * e21
            c1 = e12 * e20 - e10 * e22
            c2 = e10 * e21 - e11 * e20
            length = np.sqrt(c0 * c0 + c1 * c1 + c2 * c2)
            if 0.5 * length > threshold and ref_has[f]:
                n0 = c0 / length - ref_normals[f, 0]
                n1 = c1 / length - ref_normals[f, 1]
                n2 = c2 / length - ref_normals[f, 2]
                d = np.sqrt(n0 * n0 + n1 * n1 + n2 * n2)
                d_n[f] = d
                angle = np.degrees(2.0 * np.arcsin(min(max(d / 2.0, 0.0), 1.0)))
                angle_sum += angle
                angle_max = max(angle_max, angle)
                count += 1
            else:
                d_n[f] = np.nan
            if closed:
                volume += pa0 * (pb1 * pc2 - pb2 * pc1)
                volume += pa1 * (pb2 * pc0 - pb0 * pc2)
                volume += pa2 * (pb0 * pc1 - pb1 * pc0)
        return angle_sum, angle_max, count, volume / 6.0

    _KERNELS = (vertex_pass, face_pass)
    return _KERNELS


_KERNELS: tuple | None = None


def _fast_error_arrays_numba(points: np.ndarray, reference: ErrorReference, kernels):
    vertex_pass, face_pass = kernels
    s = reference.scale
    inv = 1.0 / s
    p = np.ascontiguousarray(points, dtype=np.float64)
    d_v = np.empty(p.shape[0])
    bounds = np.empty((2, 3))
    bounds[0], bounds[1] = np.inf, -np.inf
    total, top = vertex_pass(p, reference.reference_points, reference.referenced, inv, d_v, bounds)
    used = bool(np.all(np.isfinite(bounds)))
    scaled_diagonal = float(np.linalg.norm(bounds[1] - bounds[0])) if used else 0.0
    threshold = ZERO_AREA_RELATIVE * max(scaled_diagonal, np.finfo(float).tiny) ** 2
    d_n = np.empty(reference.faces.shape[0])
    closed = bool(reference.closed and reference.scaled_volume)
    angle_sum, angle_max, count, volume = face_pass(
        p, reference.faces, reference.normals, reference.has_normal, threshold, closed, inv, d_n
    )
    diagonal = scaled_diagonal * s
    comparison = metrics.MeshComparison(
        rms_vertex_error=float(np.sqrt(total / p.shape[0])) * s if p.shape[0] else 0.0,
        max_vertex_error=float(top) * s,
        mean_normal_angle_deg=angle_sum / count if count else float("nan"),
        max_normal_angle_deg=float(angle_max) if count else float("nan"),
        n_faces_compared=int(count),
        n_faces_skipped=int(reference.faces.shape[0] - count),
        volume_ratio=volume / reference.scaled_volume if closed else None,
        bounding_box_diagonal_ratio=diagonal / reference.diagonal if reference.diagonal else None,
    )
    return ErrorArrays(d_v, d_n, comparison)


def fast_error_arrays(
    points: np.ndarray, reference: ErrorReference, backend: str = "auto"
) -> ErrorArrays:
    """:func:`error_arrays` of ``points`` (the reference's faces), fast.

    The same definitions as :mod:`core.metrics` and ``TriMesh`` (unit normals of the faces
    whose area exceeds ``ZERO_AREA_RELATIVE`` × bbox diagonal², divergence-theorem volume),
    computed without building a TriMesh and reusing the reference's normals and volume.
    ``backend="auto"`` uses one numba pass over the vertices and one over the faces when
    numba is installed (~1 ms at 10⁵ faces, ~20× the TriMesh route), ``"numpy"`` the
    vectorised path. Both agree with :func:`error_arrays` to round-off, at every scale:
    the geometry is computed on ``points / reference.scale`` (see :class:`ErrorReference`),
    so the volume ratio of a mesh at 1e149 is finite and its faces at 1e-300 have normals.
    """
    kernels = _numba_kernels() if backend in ("auto", "numba") else None
    if kernels is not None:
        return _fast_error_arrays_numba(points, reference, kernels)
    return _fast_error_arrays_numpy(points, reference)


def _fast_error_arrays_numpy(points: np.ndarray, reference: ErrorReference) -> ErrorArrays:
    """:func:`error_arrays` of ``points`` (the reference's faces) in one pass over the faces.

    The same definitions as :mod:`core.metrics` and ``TriMesh`` (unit normals of the faces
    whose area exceeds ``ZERO_AREA_RELATIVE`` × bbox diagonal², divergence-theorem volume),
    computed without building a TriMesh and reusing the reference's normals and volume:
    ~5× faster at 10⁵ faces, which keeps a slider move within its frame budget.
    """
    p = np.asarray(points, dtype=np.float64)
    s = reference.scale
    q = _scaled(p, s)  # geometry on P / s: no underflow at 1e-300, no inf volume at 1e149
    q0, q1, q2 = (q[c] for c in reference.corners)
    cross = _cross(q1 - q0, q2 - q0)
    length = _row_norms(cross)
    used = q if reference.all_referenced else q[reference.referenced]
    scaled_diagonal = (
        float(np.linalg.norm(used.max(axis=0) - used.min(axis=0))) if used.size else 0.0
    )
    diagonal = scaled_diagonal * s
    area_scale = max(scaled_diagonal, np.finfo(float).tiny) ** 2
    has_normal = 0.5 * length > ZERO_AREA_RELATIVE * area_scale
    both = has_normal & reference.has_normal
    d_n = np.full(q0.shape[0], np.nan)
    if both.all():  # the usual case: no fancy indexing
        compared = None
        d_n[:] = _row_norms(cross / length[:, None] - reference.normals)
        compared_d_n = d_n
    else:
        compared = np.flatnonzero(both)
        normals = cross[compared] / length[compared, None]
        compared_d_n = _row_norms(normals - reference.normals[compared])
        d_n[compared] = compared_d_n
    d_v = metrics.vertex_errors(p, reference.mesh.points)
    angles = np.degrees(2.0 * np.arcsin(np.clip(compared_d_n / 2.0, 0.0, 1.0)))
    volume_ratio = None
    if reference.closed and reference.scaled_volume:
        volume_ratio = _scaled_volume(q0, q1, q2) / reference.scaled_volume
    n_compared = int(angles.shape[0])
    comparison = metrics.MeshComparison(
        rms_vertex_error=numeric.rms(d_v),
        max_vertex_error=float(d_v.max(initial=0.0)),
        mean_normal_angle_deg=float(angles.mean()) if n_compared else float("nan"),
        max_normal_angle_deg=float(angles.max()) if n_compared else float("nan"),
        n_faces_compared=n_compared,
        n_faces_skipped=q0.shape[0] - n_compared,
        volume_ratio=volume_ratio,
        bounding_box_diagonal_ratio=diagonal / reference.diagonal if reference.diagonal else None,
    )
    return ErrorArrays(d_v, d_n, comparison)


# --------------------------------------------------------------------------- pyvista
def smoothing_polydata(mesh: TriMesh) -> pv.PolyData:
    """The triangles of ``mesh`` with zero ``d_v`` (point data) and ``d_n`` (cell data).

    The points are a copy: pyvista would otherwise wrap ``mesh.points`` itself, and the
    in-place updates of :func:`update_smoothing_polydata` would write into the mesh.
    """
    points = np.array(mesh.points, dtype=np.float64, copy=True)
    poly = pv.PolyData.from_regular_faces(points, np.asarray(mesh.faces))
    poly.point_data["d_v"] = np.zeros(mesh.n_vertices)
    poly.cell_data["d_n"] = np.zeros(mesh.n_faces)
    return poly


def update_smoothing_polydata(
    poly: pv.PolyData, points: np.ndarray, errors: ErrorArrays | None = None
) -> None:
    """Write ``points`` (and the errors) into ``poly`` in place: no new cells, no new actor."""
    poly.points[:] = points
    if errors is not None:
        poly.point_data["d_v"][:] = errors.d_v
        poly.cell_data["d_n"][:] = errors.d_n
    poly.Modified()


def error_lookup_table(cmap: str = ERROR_CMAP, nan_colour: str = NAN_COLOUR) -> pv.LookupTable:
    """The one lookup table shared by every compared view (and its one scalar bar)."""
    lut = pv.LookupTable(cmap=cmap, n_values=256)
    lut.nan_color = nan_colour
    lut.above_range_color = ABOVE_COLOUR
    lut.scalar_range = (0.0, 1.0)
    return lut


def nice_ceiling(value: float) -> float:
    """The smallest of 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 × 10^n that is ≥ ``value``.

    A colour range ends there, so a slider move rarely changes it (and the bar's labels
    stay round). Non-positive or non-finite values give 1.
    """
    if not math.isfinite(value) or value <= 0:
        return 1.0
    exponent = math.floor(math.log10(value))
    for mantissa in (1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0):
        candidate = mantissa * 10.0**exponent
        if candidate >= value * (1 - 1e-12):
            return candidate
    return 10.0 ** (exponent + 1)  # pragma: no cover - the loop ends at 10


def shared_range(
    errors: list[ErrorArrays], mode: str, percentile: float | None = CLIP_PERCENTILE
) -> tuple[float, float]:
    """``(0, nice_ceiling(top))``, top = the largest ``percentile``-th percentile (None: the
    largest maximum) over every compared mesh: one range for all views."""
    top = max((e.upper(mode, percentile) for e in errors), default=0.0)
    return 0.0, nice_ceiling(top)


def colour_by_error(
    mappers: list, lut: pv.LookupTable, mode: str, clim: tuple[float, float]
) -> None:
    """Colour every mapper by ``d_v`` (point data) or ``d_n`` (cell data) through ``lut``.

    All mappers get the same lookup table and the same scalar range, so a colour means the
    same error in every view.
    """
    lo, hi = float(clim[0]), float(clim[1])
    for mapper in mappers:
        if mapper.GetLookupTable() is not lut:
            mapper.SetLookupTable(lut)
        if mode == "vertex":
            mapper.SetScalarModeToUsePointFieldData()
        else:
            mapper.SetScalarModeToUseCellFieldData()
        mapper.SelectColorArray(ERROR_ARRAYS[mode])
        mapper.SetScalarVisibility(True)
        if tuple(mapper.GetScalarRange()) != (lo, hi):
            mapper.SetScalarRange(lo, hi)
    if tuple(lut.GetRange()) != (lo, hi):
        lut.SetRange(lo, hi)


# --------------------------------------------------------------------------- transfer
def transfer_figure(fig: Figure | None = None, readout: bool = True) -> Figure:
    """An empty transfer-function chart: ``f^k`` (gid ``f_k``), ``f^1`` (``f_1``), the
    pass-band line k_PB (``k_pb``) and the parabola's vertex t̄ (``t_bar``).

    ``readout`` adds a text box with k_PB and g (a GUI that shows them elsewhere leaves it
    out: text is the slow part of a redraw)."""
    fig = Figure(figsize=(3.6, 2.8), dpi=100) if fig is None else fig
    ax = fig.add_subplot()
    ax.axhline(0.0, color="#bbbbbb", linewidth=0.8)
    ax.axhline(1.0, color="#bbbbbb", linewidth=0.8, linestyle=":")
    ax.plot([], [], color="#999999", linewidth=1.0, linestyle="--", gid="f_1",
            label=r"$f_{\lambda,\mu}$ ($k = 1$)")  # fmt: skip
    ax.plot([], [], color=DUAL_COLOUR, linewidth=1.8, gid="f_k", label=r"$f_{\lambda,\mu}^k$")
    ax.axvline(0.0, color="#009e73", linewidth=1.0, linestyle="-.", gid="k_pb", visible=False)
    ax.text(0.0, TRANSFER_YLIM[1] - 0.12, " k_PB", color="#009e73", fontsize=7, va="top",
            gid="k_pb_label", visible=False)  # fmt: skip
    ax.plot([], [], "o", color=TAUBIN_COLOUR, markersize=4, gid="t_bar",
            label=r"$\bar t$: $g^k$ (max)")  # fmt: skip
    ax.set_xlim(0.0, 2.0)
    ax.set_ylim(*TRANSFER_YLIM)
    ax.legend(loc="lower left", fontsize=7, framealpha=0.9)
    ax.set_xlabel("frequency $t$ (eigenvalue of $L$, $L'$)", fontsize=8)
    ax.set_title(r"transfer $f_{\lambda,\mu}^k(t) = [(1-\lambda t)(1-\mu t)]^k$", fontsize=9)
    ax.tick_params(labelsize=7)
    ax.grid(True, color="#eeeeee", linewidth=0.6)
    if readout:
        ax.text(0.98, 0.96, "", transform=ax.transAxes, ha="right", va="top", fontsize=7,
                bbox=_BOX, gid="readout")  # fmt: skip
    return fig


def transfer_lines(fig: Figure) -> dict[str, Line2D]:
    """The lines of a :func:`transfer_figure` by gid."""
    ax = fig.axes[0]
    return {line.get_gid(): line for line in ax.lines if line.get_gid()}


def update_transfer(
    fig: Figure, lam: float, mu: float, k: int, samples: int = TRANSFER_SAMPLES
) -> None:
    """Plot ``f_{λ,μ}^k`` and ``f_{λ,μ}`` (``μ = 0``: the Laplacian's ``(1 − λt)^k``).

    Only line data and texts change (the axes stay put, so a GUI can blit): the y range is
    :data:`TRANSFER_YLIM`, and a note gives the extreme values when a curve leaves it.
    k_PB = 1/λ + 1/μ is drawn when it lies in [0, 2]; t̄ = k_PB/2 is marked at
    ``f^k(t̄) = g^k`` when λμ < 0 (the maximum, PAPER-NOTES errata).
    """
    ax = fig.axes[0]
    lines = transfer_lines(fig)
    t, f_k = transfer_function(lam, mu, int(k), samples=samples)
    _, f_1 = transfer_function(lam, mu, 1, samples=samples)
    lines["f_k"].set_data(t, f_k)
    lines["f_1"].set_data(t, f_1)
    lo = min(float(np.min(f_k)), float(np.min(f_1)))
    hi = max(float(np.max(f_k)), float(np.max(f_1)))
    clipped = lo < TRANSFER_YLIM[0] or hi > TRANSFER_YLIM[1]
    pb_line = next(a for a in ax.lines if a.get_gid() == "k_pb")
    pb_label = next(a for a in ax.texts if a.get_gid() == "k_pb_label")
    notes = []
    if mu != 0.0:
        k_pb = 1.0 / lam + 1.0 / mu
        t_bar = 0.5 * k_pb
        pb_line.set_xdata([k_pb, k_pb])
        pb_line.set_visible(0.0 <= k_pb <= 2.0)
        pb_label.set_x(k_pb)
        pb_label.set_visible(0.0 <= k_pb <= 2.0)
        g = g_value(lam, mu)
        if 0.0 <= t_bar <= 2.0 and lam * mu < 0:
            lines["t_bar"].set_data([t_bar], [g ** int(k)])
        else:
            lines["t_bar"].set_data([], [])
        notes.append(f"k_PB = {k_pb:+.4g}" + ("" if 0 <= k_pb <= 2 else " (off the axis)"))
        notes.append(f"g = f(t̄) = {g:.6g} (max)")
    else:
        pb_line.set_visible(False)
        pb_label.set_visible(False)
        lines["t_bar"].set_data([], [])
        notes.append("μ = 0: (1 − λt)^k")
    notes.append(f"k = {int(k)}")
    if clipped:
        notes.append(f"off the axis: f from {lo:.3g} to {hi:.3g}")
    for text in ax.texts:
        if text.get_gid() == "readout":
            text.set_text("\n".join(notes))


TRANSFER_ANIMATED = ("f_k", "f_1", "k_pb", "k_pb_label", "t_bar", "readout")
"""gids of the artists :func:`update_transfer` changes (a GUI may blit just these)."""


# --------------------------------------------------------------------------- gap
@dataclass(frozen=True)
class GapSeries:
    """Measured ‖P_dual^(k) − P_primal^(k)‖_F / ‖P‖_F for k = 1..K and Sec. 5's bound.

    ``bound`` is ``‖N_FV‖₂ ‖N_VF‖₂ g^k(λ, μ) + g^k(λ, μ)`` (λ̄, μ̄ = λ, μ as in the paper),
    or None when μ = 0 (g is undefined).
    """

    iterations: np.ndarray
    gap: np.ndarray
    bound: np.ndarray | None
    g: float | None


def gap_series(
    mesh: TriMesh,
    lam: float,
    mu: float,
    iterations: int,
    norms: tuple[float, float],
    *,
    primal_method: str = "taubin",
    weights: Weights = "uniform",
    fix_boundary: bool = False,
    progress: Callable[[float], None] | None = None,
) -> GapSeries:
    """The numbers of :func:`core.transfer.dual_taubin_gap`, with precomputed norms.

    ``norms`` = (‖N_FV‖₂, ‖N_VF‖₂) (:func:`core.transfer.spectral_norm`; they depend on
    the connectivity only, so a caller caches them per mesh). ``primal_method`` is
    ``"taubin"`` (dual λ|μ against Taubin λ|μ) or ``"laplacian"`` (dual with μ = 0 against
    eq. (7)). ``progress(fraction)`` is called every few k (it may raise to cancel).
    """
    dual_mu = 0.0 if primal_method == "laplacian" else mu
    primal_mu = None if primal_method == "laplacian" else mu
    dual = SmoothingRun(mesh, "dual", lam, dual_mu, weights=weights, fix_boundary=fix_boundary)
    primal = SmoothingRun(
        mesh, primal_method, lam, primal_mu, weights=weights, fix_boundary=fix_boundary
    )  # type: ignore[arg-type]
    # scale-safe Frobenius norms (np.linalg.norm is 0 at 1e-300 and its ratio NaN)
    scale = max(numeric.norm(mesh.points), np.finfo(float).tiny)
    ks = np.arange(1, int(iterations) + 1)
    gap = np.empty(ks.shape[0])
    for i, k in enumerate(ks):
        gap[i] = numeric.norm(dual.points(int(k)) - primal.points(int(k))) / scale
        if progress is not None and (i % 4 == 3 or i == ks.shape[0] - 1):
            progress((i + 1) / ks.shape[0])
    if dual_mu == 0.0:
        return GapSeries(ks, gap, None, None)
    g = g_value(lam, mu)
    bound = norms[0] * norms[1] * g**ks + g**ks
    return GapSeries(ks, gap, bound, g)


def gap_figure(fig: Figure | None = None) -> Figure:
    """An empty gap chart: measured gap (gid ``gap``), bound (``bound``), current k (``k``)."""
    fig = Figure(figsize=(3.6, 2.8), dpi=100) if fig is None else fig
    ax = fig.add_subplot()
    ax.plot([], [], "-", color="#009e73", linewidth=1.6, gid="gap",
            label=r"measured $\|P_{dual}-P_{Taubin}\|_F/\|P\|_F$")  # fmt: skip
    ax.plot([], [], "--", color=BOUND_COLOUR, linewidth=1.4, gid="bound",
            label=r"bound $\|N_{FV}\|\|N_{VF}\|g^k+g^k$")  # fmt: skip
    ax.axvline(1.0, color=DUAL_COLOUR, linewidth=1.3, linestyle=(0, (3, 2)), gid="k",
               label="current $k$")  # fmt: skip
    ax.set_yscale("log")
    ax.set_ylim(1e-4, 10.0)
    ax.set_xlim(1, 2)
    ax.set_xlabel("iterations $k$", fontsize=8)
    ax.set_title("dual (eq. 8) vs Taubin: Sec. 5 bound", fontsize=9)
    ax.tick_params(labelsize=7)
    ax.grid(True, which="major", color="#eeeeee", linewidth=0.6)
    ax.legend(loc="center right", fontsize=6.5, framealpha=0.9)
    ax.text(0.5, 0.75, "", transform=ax.transAxes, ha="center", va="center", fontsize=8,
            color="#555555", bbox=_BOX, gid="message", visible=False)  # fmt: skip
    ax.text(0.98, 0.96, "", transform=ax.transAxes, ha="right", va="top", fontsize=7,
            bbox=_BOX, gid="readout", visible=False)  # fmt: skip
    return fig


def gap_lines(fig: Figure) -> dict[str, Line2D]:
    """The lines of a :func:`gap_figure` by gid."""
    return {line.get_gid(): line for line in fig.axes[0].lines if line.get_gid()}


def _text(ax: Axes, gid: str):
    return next(t for t in ax.texts if t.get_gid() == gid)


def update_gap(fig: Figure, series: GapSeries | None, message: str = "") -> None:
    """Put ``series`` into a :func:`gap_figure` (None: empty chart showing ``message``)."""
    ax = fig.axes[0]
    lines = gap_lines(fig)
    note = _text(ax, "message")
    readout = _text(ax, "readout")
    if series is None:
        lines["gap"].set_data([], [])
        lines["bound"].set_data([], [])
        note.set_text(message)
        note.set_visible(bool(message))
        readout.set_visible(False)
        return
    ks = series.iterations
    lines["gap"].set_data(ks, np.where(series.gap > 0, series.gap, np.nan))
    values = [series.gap[series.gap > 0]]
    if series.bound is not None:
        lines["bound"].set_data(ks, series.bound)
        values.append(series.bound[np.isfinite(series.bound) & (series.bound > 0)])
        readout.set_text(
            f"g = {series.g:.6g} ≥ 1: the bound grows\n"
            f"gap k=1: {series.gap[0]:.3g}, k={int(ks[-1])}: {series.gap[-1]:.3g}"
        )
    else:
        lines["bound"].set_data([], [])
        readout.set_text("μ = 0: no bound (g undefined)")
    readout.set_visible(True)
    positive = np.concatenate(values)
    if positive.size:
        lo = max(float(positive.min()), 1e-300)
        hi = min(float(positive.max()), 1e300)
        ax.set_ylim(lo / 3.0, hi * 3.0)
    ax.set_xlim(1, max(2, int(ks[-1])))
    note.set_text(message)
    note.set_visible(bool(message))


GAP_ANIMATED = ("k",)
"""gids of the artists :func:`set_gap_marker` changes."""


def artists_by_gid(fig: Figure, gids: tuple[str, ...]) -> list:
    """The lines and texts of ``fig`` whose gid is in ``gids``."""
    found = []
    for ax in fig.axes:
        found += [a for a in (*ax.lines, *ax.texts) if a.get_gid() in gids]
    return found


def set_gap_marker(fig: Figure, k: int) -> None:
    """Move the vertical marker of the current k."""
    gap_lines(fig)["k"].set_xdata([k, k])


# --------------------------------------------------------------------------- sparsity
def sparsity_image(matrix: sp.spmatrix, bins: int = SPARSITY_BINS) -> np.ndarray:
    """(b, b) bool: pixel (r, c) is True iff some entry of that block of ``matrix`` is
    non-zero (``b = min(n, bins)``; the whole pattern, nothing sampled away)."""
    coo = sp.coo_matrix(matrix)
    n_rows, n_cols = coo.shape
    b_rows, b_cols = min(n_rows, bins), min(n_cols, bins)
    image = np.zeros((b_rows, b_cols), dtype=bool)
    nonzero = coo.data != 0
    rows = coo.row[nonzero].astype(np.int64) * b_rows // max(n_rows, 1)
    cols = coo.col[nonzero].astype(np.int64) * b_cols // max(n_cols, 1)
    image[rows, cols] = True
    return image


def draw_sparsity(
    fig: Figure,
    laplacian: sp.spmatrix,
    dual_laplacian: sp.spmatrix,
    images: tuple[np.ndarray, np.ndarray] | None = None,
) -> None:
    """Fig. 9(h): the patterns of L = I − N_VV and L′ = I − N_FF side by side.

    ``images`` are their :func:`sparsity_image` (computed off the GUI thread); each title
    gives the size, the non-zeros and the non-zeros per row.
    """
    fig.clear()
    if images is None:
        images = (sparsity_image(laplacian), sparsity_image(dual_laplacian))
    axes = fig.subplots(1, 2)
    for ax, matrix, image, name in (
        (axes[0], laplacian, images[0], "$L = I - N_{VV}$"),
        (axes[1], dual_laplacian, images[1], "$L' = I - N_{FF}$"),
    ):
        n = matrix.shape[0]
        ax.imshow(image, cmap="Greys", interpolation="nearest", extent=(0, n, n, 0),
                  vmin=0, vmax=1)  # fmt: skip
        ax.set_title(
            f"{name}\n{n:,}², nnz {matrix.nnz:,}\n{matrix.nnz / max(n, 1):.2f} per row",
            fontsize=7.5,
        )
        ax.tick_params(labelsize=6)
        ax.locator_params(nbins=3)
