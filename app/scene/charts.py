"""Charts of the noise experiments (Sec. 4.3, Fig. 6): matplotlib figures and pyvista ChartMPL.

Pure builders, no widgets: the GUI shows :func:`noise_figure` through :func:`noise_chart`
and the off-screen figures save the same figure. A figure is made once and then updated in
place by :func:`update_noise_figure` (line data, limits, texts), so a new run never rebuilds
the axes.

The figure has three axes:

(a) d_v sorted increasingly against the vertex rank and (b) d_n against the face rank, both
    unnormalised (C_V = C_N = 1), as Fig. 6 plots them;
(c) max and mean d_v over the vertices determined at each BFS depth k (log scale) with the
    fitted line C·r^k, r = ``growth_per_ring``. Sec. 4.3 claims an error "proportional to
    e^k"; the measurement shows an error linear in e whose multiplier grows like r^k
    (PAPER-NOTES errata), and the text box says so.
"""

from __future__ import annotations

import warnings

import numpy as np
import pyvista as pv
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import FuncFormatter

NOISE_LINES = ("d_v", "d_n", "depth_max", "depth_mean", "fit")
"""gids of the lines of :func:`noise_figure`, looked up by :func:`noise_lines`."""

_EMPTY_LOG_LIMITS = (1e-12, 1.0)
_COMPACT = FuncFormatter(lambda value, _pos: "0" if value == 0 else f"{value:.3g}")
"""Tick labels without an offset text (which would collide with the axes title)."""
_BOX = {"boxstyle": "round,pad=0.4", "facecolor": "#f7f7f7", "edgecolor": "#999999"}


def noise_figure(dpi: float = 100.0, figsize: tuple[float, float] = (8.5, 7.0)) -> Figure:
    """An empty Fig. 6 figure: axes (a) sorted d_v, (b) sorted d_n, (c) d_v against BFS depth.

    Axis labels, titles and the legend are set here; :func:`update_noise_figure` fills it.
    Uses :class:`matplotlib.figure.Figure` directly (no pyplot state), so it can be built in
    any thread and shown by :class:`pyvista.ChartMPL`.
    """
    fig = Figure(figsize=figsize, dpi=dpi, layout="constrained")
    grid = fig.add_gridspec(2, 2, height_ratios=(1.0, 1.15))
    ax_v = fig.add_subplot(grid[0, 0])
    ax_n = fig.add_subplot(grid[0, 1])
    ax_d = fig.add_subplot(grid[1, :])
    for ax, gid, colour, xlabel, ylabel, title in (
        (
            ax_v,
            "d_v",
            "#1f77b4",
            "vertex rank (sorted)",
            r"$d_v = \|p_i - \tilde p_i\|$",
            "(a) vertex error $d_v$, sorted ($C_V = 1$)",
        ),
        (
            ax_n,
            "d_n",
            "#d62728",
            "face rank (sorted)",
            r"$d_n = \|n_i - \tilde n_i\|$",
            "(b) normal error $d_n$, sorted ($C_N = 1$)",
        ),
    ):
        ax.plot([], [], color=colour, linewidth=1.6, gid=gid)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=10)
        ax.grid(True, color="#dddddd", linewidth=0.6)
        ax.yaxis.set_major_formatter(_COMPACT)
        _axis_message(ax)
    ax_d.plot(
        [], [], "o-", color="#1f77b4", markersize=3, linewidth=1.2, gid="depth_max",
        label="max $d_v$ at depth $k$",
    )  # fmt: skip
    ax_d.plot(
        [], [], "s-", color="#2ca02c", markersize=2.5, linewidth=1.0, gid="depth_mean",
        label="mean $d_v$ at depth $k$",
    )  # fmt: skip
    ax_d.plot([], [], "--", color="#444444", linewidth=1.4, gid="fit", label="fit $C\\,r^k$")
    ax_d.set_yscale("log", nonpositive="mask")
    ax_d.set_ylim(*_EMPTY_LOG_LIMITS)
    ax_d.set_xlabel("BFS depth $k$ (ring of the reconstruction, eq. (3))")
    ax_d.set_ylabel("$d_v$ (log scale)")
    ax_d.set_title("(c) vertex error against BFS depth", fontsize=10)
    ax_d.grid(True, which="major", color="#dddddd", linewidth=0.6)
    ax_d.legend(loc="upper left", fontsize=8, framealpha=0.9)
    ax_d.text(
        0.99, 0.04, "", transform=ax_d.transAxes, ha="right", va="bottom", fontsize=8.5,
        bbox=_BOX, gid="readout",
    )  # fmt: skip
    _axis_message(ax_d)
    return fig


def noise_axes(fig: Figure) -> tuple[Axes, Axes, Axes]:
    """The axes (a), (b), (c) of a :func:`noise_figure`."""
    ax_v, ax_n, ax_d = fig.axes[:3]
    return ax_v, ax_n, ax_d


def noise_lines(fig: Figure) -> dict[str, Line2D]:
    """The lines of a :func:`noise_figure` by gid (see :data:`NOISE_LINES`)."""
    return {line.get_gid(): line for ax in noise_axes(fig) for line in ax.lines if line.get_gid()}


def ring_growth_fit(depth_max: np.ndarray, growth_per_ring: float) -> np.ndarray | None:
    """C·r^k at every depth k = 0..D for the measured r = ``growth_per_ring``.

    core.noise_propagation fits log(max d_v) = log C + k log r by least squares over the
    depths with a non-zero error; with the slope log r fixed, the least-squares log C is the mean of
    log(max d_v) − k log r over those depths (the same line). None when r is NaN.
    """
    depth_max = np.asarray(depth_max, dtype=float)
    if not np.isfinite(growth_per_ring) or growth_per_ring <= 0:
        return None
    depths = np.flatnonzero(depth_max > 0)
    if depths.shape[0] == 0:
        return None
    slope = np.log(growth_per_ring)
    log_c = float(np.mean(np.log(depth_max[depths]) - slope * depths))
    return np.exp(log_c + slope * np.arange(depth_max.shape[0]))


def update_noise_figure(
    fig: Figure,
    d_v_sorted: np.ndarray | None,
    d_n_sorted: np.ndarray | None,
    depth_max: np.ndarray | None,
    depth_mean: np.ndarray | None,
    growth_per_ring: float = float("nan"),
    *,
    linearity: float | None = None,
    title: str = "",
    log_sorted: bool = False,
    message: str | None = None,
) -> None:
    """Put a run's arrays into ``fig`` (made by :func:`noise_figure`) in place.

    ``None`` arrays (no result, or ``message`` set) empty the charts and print ``message``
    on them. ``linearity`` is max d_v(2e) / max d_v(e), shown beside r. ``log_sorted``
    switches (a) and (b) to a log y axis. The caller redraws (``fig.canvas.draw()``).
    """
    ax_v, ax_n, ax_d = noise_axes(fig)
    lines = noise_lines(fig)
    fig.suptitle(title, fontsize=11)
    empty = message is not None or d_v_sorted is None
    for ax, key, values in ((ax_v, "d_v", d_v_sorted), (ax_n, "d_n", d_n_sorted)):
        y = np.zeros(0) if empty or values is None else np.asarray(values, dtype=float)
        _set_sorted(ax, lines[key], y, log_sorted)
        if empty:  # (the message itself once, in the wide panel (c): it does not fit here)
            _set_message(ax, "no result" if message else "")
        else:
            _set_message(ax, "all zero" if y.size and not np.any(y > 0) else "")
    if empty or depth_max is None or depth_mean is None:
        for key in ("depth_max", "depth_mean", "fit"):
            lines[key].set_data([], [])
        ax_d.set_xlim(0, 1)
        ax_d.set_ylim(*_EMPTY_LOG_LIMITS)
        ax_d.get_legend().set_visible(False)
        _readout(ax_d).set_visible(False)
        _set_message(ax_d, message or "")
        return
    depth_max = np.asarray(depth_max, dtype=float)
    depth_mean = np.asarray(depth_mean, dtype=float)
    k = np.arange(depth_max.shape[0])
    lines["depth_max"].set_data(k, _positive_or_nan(depth_max))
    lines["depth_mean"].set_data(k, _positive_or_nan(depth_mean))
    fit = ring_growth_fit(depth_max, growth_per_ring)
    if fit is None:
        lines["fit"].set_data([], [])
        lines["fit"].set_label("fit $C\\,r^k$ (too few non-zero depths)")
    else:
        lines["fit"].set_data(k, fit)
        lines["fit"].set_label(f"fit $C\\,r^k$, r = {growth_per_ring:.4g}")
    ax_d.legend(loc="upper left", fontsize=8, framealpha=0.9)
    ax_d.set_xlim(-0.5, max(1.0, k[-1] + 0.5) if k.size else 1.0)
    positive = np.concatenate([depth_max[depth_max > 0], depth_mean[depth_mean > 0]])
    if positive.size:
        low, high = float(positive.min()), float(positive.max())
        ax_d.set_ylim(low / 3.0, high * 3.0)
        _set_message(ax_d, "")
    else:
        ax_d.set_ylim(*_EMPTY_LOG_LIMITS)
        ax_d.get_legend().set_visible(False)
        _set_message(ax_d, "all zero: the perturbation does not reach any vertex")
    readout = _readout(ax_d)
    readout.set_text(_readout_text(growth_per_ring, linearity))
    readout.set_visible(bool(positive.size))


def _readout_text(growth_per_ring: float, linearity: float | None) -> str:
    parts = []
    if np.isfinite(growth_per_ring):
        parts.append(f"measured: max $d_v$ grows ×{growth_per_ring:.4g} per BFS ring")
    if linearity is not None and np.isfinite(linearity):
        parts.append(f"linear in e: $d_v(2e)/d_v(e)$ = {linearity:.6g}")
    parts.append('Sec. 4.3 claims "proportional to $e^k$": not what is measured')
    return "\n".join(parts)


def _set_sorted(ax: Axes, line: Line2D, y: np.ndarray, log: bool) -> None:
    line.set_data(np.arange(y.shape[0]), _positive_or_nan(y) if log else y)
    positive = y[y > 0]
    if log:
        ax.set_yscale("log", nonpositive="mask")
        if positive.size:
            ax.set_ylim(positive.min() / 2.0, positive.max() * 2.0)
        else:
            ax.set_ylim(*_EMPTY_LOG_LIMITS)
    else:
        ax.set_yscale("linear")
        ax.yaxis.set_major_formatter(_COMPACT)
        top = float(y.max()) if y.size else 0.0
        ax.set_ylim(0.0, top * 1.05 if top > 0 else 1.0)
    ax.set_xlim(0, max(1, y.shape[0] - 1))


def _positive_or_nan(values: np.ndarray) -> np.ndarray:
    """Values for a log axis: non-positive ones become NaN (gaps, no warnings)."""
    return np.where(values > 0, values, np.nan)


def _axis_message(ax: Axes) -> None:
    ax.text(
        0.5, 0.5, "", transform=ax.transAxes, ha="center", va="center", fontsize=10,
        color="#8a1c1c", wrap=True, gid="message", bbox=_BOX, visible=False,
    )  # fmt: skip


def _set_message(ax: Axes, text: str) -> None:
    artist = next(t for t in ax.texts if t.get_gid() == "message")
    artist.set_text(text)
    artist.set_visible(bool(text))


def _readout(ax: Axes):
    return next(t for t in ax.texts if t.get_gid() == "readout")


def noise_chart(fig: Figure) -> pv.ChartMPL:
    """``fig`` as a pyvista chart filling its renderer, redrawn only on demand.

    Call ``chart.figure.canvas.draw()`` after :func:`update_noise_figure`; the chart also
    redraws itself when the view is resized.
    """
    return pv.ChartMPL(fig, size=(1.0, 1.0), loc=(0.0, 0.0), redraw_on_render=False)


# ---------------------------------------------------------------------- methods compared
METHOD_COLOURS = {
    "paper": "#d62728",
    "stable": "#ff7f0e",
    "least-squares": "#1f77b4",
    "regularized": "#2ca02c",
}
"""One colour per reconstruction method in :func:`comparison_figure`."""

METHOD_STYLES = {
    "paper": {"marker": "o", "linestyle": "-", "zorder": 2.0},
    "stable": {"marker": "s", "linestyle": "-", "zorder": 2.1},
    "regularized": {"marker": "^", "linestyle": "-", "zorder": 2.2},
    # drawn last, dashed with hollow markers: it stays visible where it meets regularized
    "least-squares": {"marker": "o", "linestyle": "--", "zorder": 2.3, "fillstyle": "none",
                      "markersize": 5},
}  # fmt: skip
"""Marker and line style per method in (f), so coinciding curves stay told apart."""

COINCIDE = 0.05
"""Two σ-sweep curves within this relative difference are said to coincide (from some σ on)."""


def comparison_figure(dpi: float = 100.0, figsize: tuple[float, float] = (8.5, 3.4)) -> Figure:
    """Every method on the same noise: (d) max d_v per BFS depth (paper, stable), (e) sorted
    d_v of every method (least squares has no BFS), (f) max d_v against σ, log–log.

    Lines are made by :func:`update_comparison_figure` with gids ``depth:M``, ``sorted:M``
    and ``sweep:M`` for method M; :func:`comparison_lines` returns them.
    """
    fig = Figure(figsize=figsize, dpi=dpi, layout="constrained")
    for title, xlabel, ylabel in (
        ("(d) max $d_v$ per BFS depth", "BFS depth $k$", "max $d_v$ at depth $k$"),
        ("(e) $d_v$ sorted, every method", "vertex rank / $n_V$", r"$d_v = \|p_i - \tilde p_i\|$"),
        ("(f) max $d_v$ against σ (all $b_j$)", "σ", "max $d_v$"),
    ):
        ax = fig.add_subplot(1, 3, len(fig.axes) + 1)
        ax.set_title(title, fontsize=9)
        ax.set_xlabel(xlabel, fontsize=8)
        ax.set_ylabel(ylabel, fontsize=8)
        ax.set_yscale("log", nonpositive="mask")
        ax.grid(True, color="#dddddd", linewidth=0.6)
        ax.tick_params(labelsize=7)
    fig.axes[2].set_xscale("log")
    return fig


def comparison_lines(fig: Figure) -> dict[str, Line2D]:
    """The lines of a :func:`comparison_figure` by gid (``depth:M``, ``sorted:M``, ``sweep:M``)."""
    return {line.get_gid(): line for ax in fig.axes[:3] for line in ax.lines if line.get_gid()}


def update_comparison_figure(
    fig: Figure,
    results: dict | None,
    sigmas: np.ndarray | None = None,
    sweep: dict[str, np.ndarray] | None = None,
) -> None:
    """Redraw ``fig`` from ``results`` (method → core.reconstruction.noise.NoiseResult on one
    perturbation) and ``sweep`` (method → max d_v at each of ``sigmas``); the legend states
    each method's amplification (max d_v over the largest entry of the perturbation)."""
    ax_d, ax_e, ax_f = fig.axes[:3]
    for ax in (ax_d, ax_e, ax_f):
        for line in list(ax.lines):
            line.remove()
        if ax.get_legend() is not None:
            ax.get_legend().remove()
    for method, result in (results or {}).items():
        colour = METHOD_COLOURS.get(method, "#444444")
        label = f"{method} (×{result.amplification:.3g})"
        if result.has_depth:
            depth = np.arange(result.depth_max.shape[0])
            ax_d.plot(depth, _positive_or_nan(result.depth_max), "o-", markersize=2,
                      linewidth=1.0, color=colour, gid=f"depth:{method}", label=method)  # fmt: skip
        rank = np.linspace(0.0, 1.0, result.d_v.shape[0])
        ax_e.plot(rank, _positive_or_nan(result.d_v_sorted), linewidth=1.2, color=colour,
                  gid=f"sorted:{method}", label=label)  # fmt: skip
    for method, values in sorted((sweep or {}).items(), key=lambda mv: _zorder(mv[0])):
        style = {"markersize": 3, **METHOD_STYLES.get(method, {"marker": "o"})}
        ax_f.plot(sigmas, _positive_or_nan(values), linewidth=1.0,
                  color=METHOD_COLOURS.get(method, "#444444"), gid=f"sweep:{method}",
                  label=method, **style)  # fmt: skip
    for child in list(ax_f.texts):
        if child.get_gid() == "coincide":
            child.remove()
    same = coinciding(sweep or {})
    if same and sigmas is not None:
        notes = [
            f"{a} ≈ {b}\n(within {COINCIDE:.0%})"
            + (f" for σ ≥ {float(sigmas[i]):.1e}" if i else "")
            for a, b, i in same
        ]
        ax_f.text(
            0.98, 0.03, "\n".join(notes), transform=ax_f.transAxes, ha="right", va="bottom",
            fontsize=6.5, gid="coincide",
        )  # fmt: skip
    for ax in (ax_d, ax_e, ax_f):
        ax.relim()
        ax.autoscale_view()
        if ax.lines:
            ax.legend(fontsize=6.5, loc="best", framealpha=0.9)


def _zorder(method: str) -> float:
    return float(METHOD_STYLES.get(method, {}).get("zorder", 2.0))


def coinciding(sweep: dict[str, np.ndarray]) -> list[tuple[str, str, int]]:
    """Pairs of methods whose max d_v agree within :data:`COINCIDE` from the ``i``-th σ of
    the sweep to its end (at least its last two): ``(a, b, i)``, ``i = 0`` at every σ."""
    names = list(sweep)
    pairs = []
    for n, a in enumerate(names):
        for b in names[n + 1 :]:
            x, y = np.asarray(sweep[a], dtype=float), np.asarray(sweep[b], dtype=float)
            if x.shape != y.shape or x.size < 2:
                continue
            scale = np.maximum(np.abs(x), np.abs(y))
            with np.errstate(invalid="ignore", divide="ignore"):
                close = (np.abs(x - y) <= COINCIDE * scale) & np.isfinite(x) & np.isfinite(y)
            # the longest run of agreement that ends at the largest σ
            apart = np.flatnonzero(~close)
            first = int(apart[-1]) + 1 if apart.size else 0
            if first <= x.size - 2:
                pairs.append((a, b, first))
    return pairs


def draw_figure(figure) -> None:
    """``figure.canvas.draw()`` without matplotlib's warning that constrained layout could
    not fit a view shrunk to a few pixels (a window resized small, a collapsed dock): the
    chart is drawn as it fits and drawn again when the view grows, nothing to tell a user."""
    with warnings.catch_warnings():
        # (matplotlib attributes it to its caller: no module filter)
        warnings.filterwarnings("ignore", "constrained_layout not applied", UserWarning)
        figure.canvas.draw()
