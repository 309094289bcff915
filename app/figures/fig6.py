"""Fig. 6: noise on the input of the reconstruction (Sec. 4.3), e = 5.0·10⁻⁶.

(a) Both seed vertices perturbed, ṽ = v + e, w̃ = w + e; (b) one dual vertex b_j + e (the
first face the BFS visits after the seed face, which the propagation always uses). Each
panel is the Noise tab's chart (:func:`app.scene.charts.noise_figure`): sorted d_v and d_n
unnormalised (C_V = C_N = 1) as the paper plots them, and d_v against BFS depth with the
fitted growth per ring, computed by :func:`core.reconstruction.noise.noise_propagation`.
"""

from __future__ import annotations

import re

import numpy as np

from ...core.errors import NotReconstructibleError
from ...core.reconstruction.noise import (
    PAPER_EPSILON,
    NoiseResult,
    compare_methods,
    noise_propagation,
    sigma_sweep,
)
from ..scene.charts import (
    comparison_figure,
    noise_axes,
    noise_figure,
    update_comparison_figure,
    update_noise_figure,
)
from .base import plot_geometry
from .text import sci, sub

SWEEP = tuple(float(x) for x in np.logspace(-9, -2, 8))
"""σ of panel (c), as fractions of the bounding-box diagonal."""

COMPARISON_HEIGHT_INCHES = 2.5
"""Printed height of panel (c)."""

NAME = "fig6"
TITLE = "Noise propagation"


def _csv_columns(result: NoiseResult) -> dict[str, list]:
    depth = np.arange(result.depth_max.shape[0])
    return {
        "rank": np.arange(max(result.d_v.shape[0], result.d_n.shape[0])).tolist(),
        "d_v_sorted": result.d_v_sorted.tolist(),
        "d_n_sorted": result.d_n_sorted.tolist(),
        "depth": depth.tolist(),
        "d_v_max_at_depth": result.depth_max.tolist(),
        "d_v_mean_at_depth": result.depth_mean.tolist(),
    }


def _noise_figure(run, letter: str):
    """The Noise tab's chart at the printed width of panel ``letter`` (one column of two)."""
    figsize, dpi = plot_geometry(run, NAME, letter, height_ratio=1.5)
    return noise_figure(dpi=dpi, figsize=figsize)


def chart(run, letter: str, result: NoiseResult, linearity: float, title: str):
    fig = _noise_figure(run, letter)
    update_noise_figure(
        fig,
        result.d_v_sorted,
        result.d_n_sorted,
        result.depth_max,
        result.depth_mean,
        result.growth_per_ring,
        linearity=linearity,
        title=title,
    )
    # the panel letters of the composed figure are (a) and (b): drop the chart's own; the
    # sorted charts are half a column wide: their titles in two lines, or "(C_N = 1)" is cut
    for ax in noise_axes(fig):
        text = re.sub(r"^\([a-z]\)\s*", "", ax.get_title()).replace(", sorted (", ",\nsorted (")
        ax.set_title(text, fontsize=8)
    # the measured readout below the chart, where it hides no data; headroom for the legend
    depth_ax = noise_axes(fig)[2]
    for child in depth_ax.texts:
        if child.get_gid() == "readout" and child.get_text():
            fig.supxlabel(child.get_text(), fontsize=7, linespacing=1.3)
            child.set_visible(False)
    low, high = depth_ax.get_ylim()
    if depth_ax.get_yscale() == "log" and 0 < low < high:
        depth_ax.set_ylim(low, high * (high / low) ** 0.35)
    return fig


def no_seed(run, source, reason: str) -> None:
    """The figure when eq. (4) has no seed: both charts empty, saying why."""
    fig = run.writer(NAME, source.info, {"epsilon": PAPER_EPSILON, "seed_edge": None})
    for letter, what in (("a", "seed vertices"), ("b", "one dual vertex")):
        chart_fig = _noise_figure(run, letter)
        update_noise_figure(chart_fig, None, None, None, None, message="no seed for eq. (4)")
        fig.plot(letter, f"{what} perturbed: no experiment", chart_fig, reason)
    fig.notes["reason"] = reason
    caption = (
        f"Noise on the reconstruction needs eq. (4)'s seed, an edge joining two internal "
        f"vertices of odd valence; this mesh has none, so neither experiment can run "
        f"(PAPER-NOTES errata: Theorem 2's condition is not sufficient). {reason}. "
        f"{source.info.sentence}"
    )
    fig.finish(caption)


def make(run) -> None:
    source = run.meshes.triangle(NAME)
    mesh = source.mesh
    e = PAPER_EPSILON
    run.status("propagating the seed noise")
    try:
        seeds = noise_propagation(mesh, "seeds", epsilon=e)
    except NotReconstructibleError as exc:
        no_seed(run, source, str(exc))
        return
    seeds2 = noise_propagation(mesh, "seeds", epsilon=2 * e)
    run.status("propagating the dual-vertex noise")
    dual = noise_propagation(mesh, "dual-vertex", epsilon=e)
    dual2 = noise_propagation(mesh, "dual-vertex", epsilon=2 * e, dual_vertex=dual.dual_vertex)
    v, w = (int(x) for x in seeds.seed_edge)
    fig = run.writer(
        NAME,
        source.info,
        {
            "epsilon": e,
            "seed_edge": [v, w],
            "dual_vertex": dual.dual_vertex,
            "method": "paper (one seed, eq. 3 along the BFS)",
        },
    )
    lin_s = seeds2.c_v / seeds.c_v if seeds.c_v > 0 else float("nan")
    lin_d = dual2.c_v / dual.c_v if dual.c_v > 0 else float("nan")
    run.status("drawing the charts")
    fig.plot(
        "a",
        f"seed vertices v = {v}, w = {w} perturbed by e",
        chart(run, "a", seeds, lin_s, f"ṽ = v + e, w̃ = w + e, e = {e:g}"),
        "sorted d_v, d_n and d_v per BFS depth, seeds perturbed",
    )
    fig.csv(
        "fig6a",
        _csv_columns(seeds),
        "plotted data of (a): sorted d_v, d_n; d_v per depth",
        panel="a",
    )
    fig.plot(
        "b",
        f"dual vertex b{sub(dual.dual_vertex)} perturbed by e",
        chart(run, "b", dual, lin_d, rf"$\tilde b_j = b_j + e$, j = {dual.dual_vertex}, e = {e:g}"),
        "sorted d_v, d_n and d_v per BFS depth, one dual vertex perturbed",
    )
    fig.csv(
        "fig6b",
        _csv_columns(dual),
        "plotted data of (b): sorted d_v, d_n; d_v per depth",
        panel="b",
    )
    run.status("comparing the methods")
    sigma = 1e-9 * mesh.bounding_box_diagonal
    compared = compare_methods(mesh, target="all", sigma=sigma)
    sigmas = np.asarray(SWEEP) * mesh.bounding_box_diagonal
    reg = compared.get("regularized")
    run.status(f"sweeping σ over {len(SWEEP)} values for every method")
    sweep = sigma_sweep(mesh, sigmas, alpha=reg.alpha if reg else None)
    # (c) spans the page's width: three plots in a row, each about 57 mm square
    figsize, dpi = plot_geometry(run, NAME, "c", height_inches=COMPARISON_HEIGHT_INCHES)
    compare_fig = comparison_figure(dpi=dpi, figsize=figsize)
    update_comparison_figure(compare_fig, compared, sigmas, sweep)
    fig.plot(
        "c",
        f"every method, Gaussian σ = {sci(sigma)} on every dual vertex",
        compare_fig,
        "max d_v per BFS depth, sorted d_v and max d_v against σ for every method",
    )
    choice = (reg.alpha_choice or "") if reg else ""
    how_alpha = f" (α by the {choice.replace('l-curve', 'L-curve')})" if choice else ""
    amplifications = ", ".join(f"{m} ×{r.amplification:.3g}" for m, r in compared.items())
    fig.notes["methods"] = {
        m: {"amplification": r.amplification, "max_d_v": r.c_v, "alpha": r.alpha}
        for m, r in compared.items()
    }
    fig.notes.update(
        {
            "seeds": {
                "max_d_v": seeds.c_v,
                "max_d_n": seeds.c_n,
                "bfs_depth": seeds.max_bfs_depth,
                "growth_per_ring": seeds.growth_per_ring,
                "linearity_2e": lin_s,
            },
            "dual_vertex": {
                "max_d_v": dual.c_v,
                "max_d_n": dual.c_n,
                "bfs_depth": dual.max_bfs_depth,
                "growth_per_ring": dual.growth_per_ring,
                "linearity_2e": lin_d,
                "used_by_propagation": dual.used_by_propagation,
            },
        }
    )
    caption = (
        f"Noise influence on the reconstruction by eqs. (3)–(4) from the seed edge (v, w) = "
        f"({v}, {w}), e = {sci(e)} added to x, y and z: (a) of both seeds, (b) of the dual "
        f"vertex b{sub(dual.dual_vertex)} (the first face visited after the seed face). Sorted d_v "
        f"and d_n are unnormalised (C_V = C_N = 1) as in the paper. Measured: max d_v = "
        f"{sci(seeds.c_v)} (a) and {sci(dual.c_v)} (b) = {seeds.c_v / e:.3g} e and "
        f"{dual.c_v / e:.3g} e after {seeds.max_bfs_depth} BFS rings; max d_n = "
        f"{sci(seeds.c_n)} and {sci(dual.c_n)}. The error is linear in e (doubling e "
        f"multiplies max d_v by {lin_s:.6g} and {lin_d:.6g}) and its multiplier grows by "
        f"×{seeds.growth_per_ring:.3g} (a) and ×{dual.growth_per_ring:.3g} (b) per BFS ring: "
        f'geometric in the depth, not "proportional to e^k" as Sec. 4.3 says. (c) The same '
        f"Gaussian noise (σ = {sci(sigma)}) on every dual vertex through every method; "
        f"amplification (max d_v over the largest coordinate perturbation): {amplifications}"
        f"{how_alpha}. {source.info.sentence}"
    )
    fig.finish(caption)
