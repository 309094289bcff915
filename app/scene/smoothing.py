"""Smoothing (Sec. 5, eq. 8; Figs. 7, 9, 10) as pyvista objects and matplotlib charts.

Pure builders, no widgets: the GUI's Smoothing tab shows them and off-screen figures can
save the same objects.

- :func:`smoothing_polydata` / :func:`update_smoothing_polydata`: a smoothed mesh with its
  errors against the clean input, ``d_v`` per vertex (point data) and ``d_n`` per face
  (cell data) — Figs. 7(e–f), 9(f–g), 10(f–g) — updated in place on a slider move. The
  errors themselves are :class:`core.metrics.ErrorArrays` (computed by core.metrics).
- :func:`error_lookup_table` / :func:`colour_by_error`: ONE lookup table and ONE colour
  range for every compared view, so equal colours mean equal errors.
- :func:`transfer_figure` / :func:`update_transfer`: ``f_{λ,μ}^k(t) = [(1 − λt)(1 − μt)]^k``
  on ``t ∈ [0, 2]`` (the spectrum of L and L′), with k_PB = 1/λ + 1/μ and
  ``g(λ, μ) = f_{λ,μ}(t̄)``, the maximum of the parabola (not its minimum, PAPER-NOTES).
- :func:`gap_series` / :func:`gap_figure` / :func:`update_gap`: the measured
  ``‖P_dual^(k) − P_Taubin^(k)‖_F / ‖P‖_F`` for k = 1..K beside Sec. 5's bound
  ``‖N_FV‖₂ ‖N_VF‖₂ g^k(λ, μ) + g^k(λ̄, μ̄)`` (the numbers of
  :func:`core.smoothing.transfer.dual_taubin_gap`, computed from cached norms and cancellable).
- :func:`sparsity_image` / :func:`draw_sparsity`: Fig. 9(h), where ``L = I − N_VV`` and
  ``L′ = I − N_FF`` have non-zeros, binned to pixels.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import pyvista as pv
import scipy.sparse as sp
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ...core import metrics
from ...core.mesh import TriMesh
from ...core.operators import Weights
from ...core.smoothing.transfer import g as g_value
from ...core.smoothing.transfer import relative_gap, transfer_function
from .palette import ERROR_CMAP

ERROR_MODES: tuple[str, ...] = ("vertex", "normal")
ERROR_ARRAYS = {"vertex": "d_v", "normal": "d_n"}
"""Array holding each error: ``d_v`` in point data, ``d_n`` in cell data."""
ERROR_TITLES = {"vertex": "d_v", "normal": "d_n"}
"""Scalar-bar titles (plain text: VTK's font lacks ‖ and ˜)."""
CLIP_PERCENTILE = metrics.CLIP_PERCENTILE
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
    poly: pv.PolyData,
    points: np.ndarray,
    d_v: np.ndarray | None = None,
    d_n: np.ndarray | None = None,
) -> None:
    """Write ``points`` (and the errors given) into ``poly`` in place: no new cells, no new
    actor. A view coloured by d_v may leave d_n out (it is written when shown)."""
    poly.points[:] = points
    if d_v is not None:
        poly.point_data["d_v"][:] = d_v
    if d_n is not None:
        poly.cell_data["d_n"][:] = d_n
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
    errors: Sequence[metrics.ErrorArrays | metrics.VertexErrors],
    mode: str,
    percentile: float | None = CLIP_PERCENTILE,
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
    """:func:`core.smoothing.transfer.relative_gap` beside Sec. 5's bound from precomputed norms.

    ``norms`` = (‖N_FV‖₂, ‖N_VF‖₂) (:func:`core.smoothing.transfer.spectral_norm`; they depend on
    the connectivity only, so a caller caches them per mesh). ``primal_method`` is
    ``"taubin"`` (dual λ|μ against Taubin λ|μ) or ``"laplacian"`` (dual with μ = 0 against
    eq. (7)). ``progress(fraction)`` is called every few k (it may raise to cancel).
    """
    gap = relative_gap(mesh, lam, mu, iterations, primal_method=primal_method, weights=weights,
                       fix_boundary=fix_boundary, progress=progress)  # fmt: skip
    ks = np.arange(1, gap.shape[0] + 1)
    if primal_method == "laplacian" or mu == 0.0:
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
