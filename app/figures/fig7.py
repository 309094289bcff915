"""Fig. 7: dual Laplacian smoothing on the cow (λ = 0.6, μ = −0.5640, k = 10).

(a) the input; (b) the dual mesh after k λ|μ iterations on L′ (eq. 8, "Laplacian smoothing
applied to the dual mesh"); (c) the average reconstruction N_VF B^(k); (d) Taubin's λ|μ
with the same λ, μ, k on the primal; (e) d_v and (f) d_n against the input, sorted. As in
the paper the input is the cow itself, without added noise (Figs. 9–10 add noise).
"""

from __future__ import annotations

from ...core.smoothing.methods import PAPER_ITERATIONS
from ..scene import figure_layout as fl
from . import smoothing_figure as sf

NAME = "fig7"
TITLE = "Dual smoothing on the cow"


def make(run) -> None:
    source = run.meshes.triangle(NAME)
    mesh = source.mesh
    run.status("smoothing")
    p = sf.run_pipeline(mesh, PAPER_ITERATIONS)
    fig = run.writer(NAME, source.info, sf.parameters(p))
    r = run.renderer
    camera = fl.principal_view(mesh.points, aspect=run.aspect)
    run.status("rendering (a)–(d)")
    fig.panel("a", "input", r.render(sf.surface(run, mesh), camera), "the input mesh")
    sf.result_panels(fig, run, mesh, p, camera, "bcd")
    run.status("plotting the errors")
    fig.plot(
        "e",
        "error on vertices d_v (sorted)",
        sf.sorted_plot(
            run,
            (NAME, "e"),
            p.d_v,
            "$d_v = \\|p_i - \\tilde p_i\\|$",
            "vertex error against the input",
        ),
        "sorted d_v of each result against the input",
    )
    fig.plot(
        "f",
        "error on normals d_n (sorted)",
        sf.sorted_plot(
            run,
            (NAME, "f"),
            p.d_n,
            "$d_n = \\|n_i - \\tilde n_i\\|$",
            "normal error against the input",
        ),
        "sorted d_n of each result against the input",
    )
    sf.error_csv(fig, p)
    fig.notes.update({n: c.__dict__ for n, c in p.comparisons.items()})
    caption = (
        f"(a) Input: {source.info.counts} (the paper: 2,904 vertices, 5,804 triangles), no noise "
        f"added. (b) Laplacian smoothing applied to the dual mesh, B ← f_μ(L′) f_λ(L′) B "
        f"k = {p.k} times, λ = {p.lam:g}, μ = {p.mu:g}; (c) average reconstruction "
        f"P = N_VF B (eq. 8); (d) Taubin's smoothing with the same λ, μ, k; (e) error on "
        f"vertices d_v and (f) on normals d_n against the input, sorted, log scale. Measured: "
        f"{sf.errors_text(p)}. {sf.claims_text(p)}. {source.info.sentence}"
    )
    fig.finish(caption)
