"""The smoothing pipeline of Figs. 7, 9 and 10 (Sec. 5, eq. 8), shared by their recipes.

Input P (Fig. 7: the cow as it is; Figs. 9–10: with "normal error", a Gaussian offset along
each vertex normal, :func:`core.smoothing.perturbation.normal_noise`); the dual smoothed k times,
B^(k) = f_{λ,μ}^k(L') N_FV P (:class:`core.smoothing.methods.SmoothingRun`, numpy backend so the
state is B in face order); the average reconstruction P^(k) = N_VF B^(k) (eq. 8); Taubin's
λ|μ with the same λ, μ, k on the primal (:func:`core.smoothing.methods.smooth`). Errors against
the clean mesh: d_v per vertex and d_n per face (:mod:`core.metrics`), plotted sorted like
Fig. 6 (log scale; the CSVs hold every value). The claims of :mod:`core.smoothing.transfer` about
(λ, μ) go in the caption.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ...core import metrics, operators
from ...core.dual import dual_mesh
from ...core.mesh import TriMesh
from ...core.smoothing.methods import PAPER_LAMBDA, PAPER_MU, SmoothingRun, smooth
from ...core.smoothing.perturbation import normal_noise
from ...core.smoothing.transfer import parameter_claims
from ..scene import figure_layout as fl
from ..scene.dual import dual_polydata
from ..scene.primal import primal_polydata
from .base import plot_figure
from .text import sci

CURVE_POINTS = 2500
"""Sorted curves are drawn through at most this many ranks (monotone: nothing is lost)."""

STYLE = {
    "noisy input": ("#7f7f7f", "-"),
    "dual smoothing (eq. 8)": ("#0072b2", "-"),
    "Taubin λ|μ": ("#d55e00", "-"),
    "dual vs Taubin": ("#009e73", "--"),
}

LEGEND_NAMES = {"dual smoothing (eq. 8)": "dual (eq. 8)"}
"""Shorter legend labels: two columns fit a plot printed a third of 178 mm wide."""


@dataclass(frozen=True)
class Pipeline:
    clean: TriMesh
    input: TriMesh
    noisy: bool
    sigma: float
    seed: int
    lam: float
    mu: float
    k: int
    dual_points: np.ndarray
    """B^(k), (nF, 3)."""
    smoothed: TriMesh
    """N_VF B^(k)."""
    taubin: TriMesh
    d_v: dict[str, np.ndarray]
    d_n: dict[str, np.ndarray]
    comparisons: dict[str, metrics.MeshComparison]


def run_pipeline(
    clean: TriMesh,
    k: int,
    sigma: float = 0.0,
    seed: int = 0,
    lam: float = PAPER_LAMBDA,
    mu: float = PAPER_MU,
) -> Pipeline:
    """Noise (if ``sigma``), dual smoothing with its B^(k), Taubin, and the errors."""
    noisy = sigma > 0
    data = normal_noise(clean, sigma, seed) if noisy else clean
    run = SmoothingRun(data, "dual", lam, mu, backend="numpy")
    b = np.array(run.state(k), copy=True)
    smoothed = data.with_points(run.points(k))
    taubin = data.with_points(smooth(data, "taubin", lam, mu, k).points)
    meshes = {"dual smoothing (eq. 8)": smoothed, "Taubin λ|μ": taubin}
    if noisy:
        meshes = {"noisy input": data, **meshes}
    d_v = {name: metrics.vertex_errors(m.points, clean.points) for name, m in meshes.items()}
    d_n = {name: metrics.normal_errors(clean, m) for name, m in meshes.items()}
    d_v["dual vs Taubin"] = metrics.vertex_errors(smoothed.points, taubin.points)
    d_n["dual vs Taubin"] = metrics.normal_errors(taubin, smoothed)
    comparisons = {name: metrics.compare(m, clean) for name, m in meshes.items()}
    return Pipeline(
        clean,
        data,
        noisy,
        float(sigma),
        int(seed),
        float(lam),
        float(mu),
        int(k),
        b,
        smoothed,
        taubin,
        d_v,
        d_n,
        comparisons,
    )


def _decimate(values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    y = np.sort(values)
    if y.shape[0] <= CURVE_POINTS:
        return np.arange(y.shape[0]), y
    x = np.unique(np.linspace(0, y.shape[0] - 1, CURVE_POINTS).round().astype(np.int64))
    return x, y[x]


def sorted_plot(
    run,
    where: tuple[str, str],
    curves: dict[str, np.ndarray],
    ylabel: str,
    title: str,
    height_inches: float | None = None,
):
    """Sorted error curves, log scale, for panel ``where`` = (figure, letter)."""
    fig = plot_figure(run, *where, height_ratio=1.2, height_inches=height_inches)
    ax = fig.add_subplot()
    for name, values in curves.items():
        colour, style = STYLE[name]
        x, y = _decimate(values)
        ax.plot(
            x,
            np.where(y > 0, y, np.nan),
            style,
            color=colour,
            linewidth=1.6,
            label=LEGEND_NAMES.get(name, name),
        )
    ax.set_yscale("log")
    ax.set_xlabel("rank (sorted increasingly)")
    ax.set_ylabel(ylabel)
    fig.suptitle(title, fontsize=7.5)
    ax.grid(True, which="major", color="#dddddd", linewidth=0.6)
    # under the axes, where it hides no curve (the maxima are in the CSVs and the caption)
    fig.legend(loc="outside lower center", ncols=2, fontsize=7, handlelength=1.4, columnspacing=0.9)
    return fig


def sparsity_plot(run, where: tuple[str, str], mesh: TriMesh, height_inches: float | None = None):
    """Fig. 9(h): where L = I − N_VV and L' = I − N_FF have non-zeros (binned to pixels)."""
    lap, dual_lap = operators.laplacian(mesh), operators.dual_laplacian(mesh)
    fig = plot_figure(run, *where, height_inches=height_inches)
    axes = fig.subplots(1, 2)
    for ax, matrix, name in ((axes[0], lap, "L = I − N_VV"), (axes[1], dual_lap, "L′ = I − N_FF")):
        coo = matrix.tocoo()
        n = matrix.shape[0]
        bins = min(n, 400)
        image = np.zeros((bins, bins))
        np.add.at(image, (coo.row * bins // n, coo.col * bins // n), 1.0)
        ax.imshow(image > 0, cmap="Greys", interpolation="nearest", extent=(0, n, n, 0))
        ax.set_title(f"{name}\n{n:,} × {n:,}\n{matrix.nnz:,} non-zeros", fontsize=8)
        ax.tick_params(labelsize=8)
    return fig


def surface(run, mesh: TriMesh, colour: str = fl.SURFACE):
    show_edges = mesh.n_faces <= 12000
    poly = primal_polydata(mesh)

    def build(pl):
        pl.add_mesh(
            poly,
            color=colour,
            show_edges=show_edges,
            edge_color="#8a8478",
            line_width=run.renderer.px(0.5),
            smooth_shading=False,
        )

    return build


def dual_surface(run, mesh: TriMesh, barycenters: np.ndarray):
    dual = dual_mesh(mesh)
    dual = dataclasses.replace(dual, barycenters=np.asarray(barycenters), _cache={})
    poly = dual_polydata(dual)
    show_edges = mesh.n_faces <= 60000

    def build(pl):
        pl.add_mesh(
            poly,
            color="#c9d6e3",
            show_edges=show_edges,
            edge_color="#5f7386",
            line_width=run.renderer.px(0.5 if mesh.n_faces > 12000 else 0.8),
        )

    return build


def result_panels(fig, run, mesh: TriMesh, p: Pipeline, camera, letters: str) -> None:
    """The three smoothed panels of Figs. 7, 9 and 10, labelled by ``letters``: the dual mesh
    after k λ|μ iterations on L′, the average reconstruction N_VF B^(k) (eq. 8) and Taubin
    with the same λ, μ, k."""
    r = run.renderer
    fig.panel(
        letters[0],
        f"dual mesh smoothed, k = {p.k}",
        r.render(dual_surface(run, mesh, p.dual_points), camera),
        "the dual mesh after k lambda|mu iterations on L'",
    )
    fig.panel(
        letters[1],
        "average reconstruction N_VF B",
        r.render(surface(run, p.smoothed), camera),
        "P = N_VF B^(k), eq. (8)",
    )
    fig.panel(
        letters[2],
        "Taubin, same λ, μ, k",
        r.render(surface(run, p.taubin), camera),
        "Taubin lambda|mu on the primal, same parameters",
    )


def parameters(p: Pipeline) -> dict:
    out = {
        "lambda": p.lam,
        "mu": p.mu,
        "k": p.k,
        "weights": "uniform",
        "taubin": "same lambda, mu, k on the primal",
    }
    if p.noisy:
        out.update(
            {
                "noise": "normal (along vertex normals)",
                "sigma_edge_lengths": p.sigma,
                "seed": p.seed,
            }
        )
    return out


def claims_text(p: Pipeline) -> str:
    c = parameter_claims(p.lam, p.mu)
    return (
        f"λ = {p.lam:g}, μ = {p.mu:g} break the paper's own rules: −μ > λ fails "
        f"(−μ − λ = {-p.mu - p.lam:+.3f}) and 1/λ + 1/μ = {c.k_pb:.3f} ≠ 0.1; "
        f"g(λ, μ) = {c.g:.4f} ≥ 1, so the bound of Sec. 5 does not shrink with k"
    )


def errors_text(p: Pipeline) -> str:
    parts = []
    for name, comp in p.comparisons.items():
        vol = f", volume ×{comp.volume_ratio:.4f}" if comp.volume_ratio is not None else ""
        parts.append(
            f"{name}: RMS d_v {sci(comp.rms_vertex_error)}, mean normal angle "
            f"{comp.mean_normal_angle_deg:.2f}°{vol}"
        )
    gap = p.d_v["dual vs Taubin"]
    return "; ".join(parts) + f"; dual vs Taubin: max d_v {sci(float(gap.max()))}"


def error_csv(fig, p: Pipeline) -> None:
    fig.csv(
        f"{fig.name}_vertex_errors",
        {"vertex": np.arange(p.clean.n_vertices), **{f"d_v {n}": v for n, v in p.d_v.items()}},
        "d_v per vertex against the clean mesh (and dual vs Taubin)",
    )
    fig.csv(
        f"{fig.name}_normal_errors",
        {f"d_n {n}": v for n, v in p.d_n.items()},
        "d_n per face against the clean mesh (and dual vs Taubin), faces with a normal in both",
    )
