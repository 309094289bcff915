"""Figs. 9 and 10: the smoothing pipeline on a larger genus-1 mesh with normal-direction noise.

(a) the clean input, (b) with normal error, (c) the dual smoothed (eq. 8), (d) the
average reconstruction N_VF B, (e) Taubin with the same λ, μ, k, (f) d_v and (g) d_n
against the clean input, sorted, and (h) the sparsity of L and L′ (Fig. 9(h); Fig. 10 of
the paper has no (h), it is added here). See :mod:`app.figures.smoothing_figure`.
"""

from __future__ import annotations

from ...core import operators
from ..scene import figure_layout as fl
from . import page
from . import smoothing_figure as sf

NOISE_SIGMA = 0.3
"""Standard deviation of the normal error, in mean edge lengths (the paper gives none)."""

PAPER_COUNTS = {
    "fig9": "7,308 vertices, 14,616 triangles",
    "fig10": "22,813 vertices, 45,626 triangles",
}


def make_noisy(run, name: str, k: int) -> None:
    source = run.meshes.triangle(name)
    mesh = source.mesh
    run.status("noise and smoothing")
    p = sf.run_pipeline(mesh, k, sigma=NOISE_SIGMA, seed=run.seed)
    fig = run.writer(name, source.info, sf.parameters(p))
    r = run.renderer
    camera = fl.principal_view(mesh.points, aspect=run.aspect)
    run.status("rendering (a)–(e)")
    fig.panel("a", "input", r.render(sf.surface(run, mesh), camera), "the clean input mesh")
    fig.panel(
        "b",
        f"normal error, σ = {NOISE_SIGMA:g} mean edge length",
        r.render(sf.surface(run, p.input), camera),
        "the input with normal noise",
    )
    sf.result_panels(fig, run, mesh, p, camera, "cde")
    run.status("plotting")
    # (g) and (h), which spans two cells, share the last row: both a cell's width tall, so
    # the two sparsity patterns are printed ~40 mm square
    row_height = page.cell_inches(name, "g")
    fig.plot(
        "f",
        "error on vertices d_v (sorted)",
        sf.sorted_plot(
            run,
            (name, "f"),
            p.d_v,
            "$d_v = \\|p_i - \\tilde p_i\\|$",
            "vertex error against the clean input",
        ),
        "sorted d_v of each mesh against the clean input",
    )
    fig.plot(
        "g",
        "error on normals d_n (sorted)",
        sf.sorted_plot(
            run,
            (name, "g"),
            p.d_n,
            "$d_n = \\|n_i - \\tilde n_i\\|$",
            "normal error against the clean input",
            height_inches=row_height,
        ),
        "sorted d_n of each mesh against the clean input",
    )
    fig.plot(
        "h",
        "sparsity of L and L′",
        sf.sparsity_plot(run, (name, "h"), mesh, height_inches=row_height),
        "where L and L' have non-zeros (binned to pixels)",
    )
    sf.error_csv(fig, p)
    nnz_l = int(operators.laplacian(mesh).nnz)
    nnz_d = int(operators.dual_laplacian(mesh).nnz)
    fig.csv(
        f"{name}_sparsity",
        {"matrix": ["L", "L'"], "rows": [mesh.n_vertices, mesh.n_faces], "nnz": [nnz_l, nnz_d]},
        "size and non-zeros of L and L'",
        panel="h",
    )
    fig.notes.update({n: c.__dict__ for n, c in p.comparisons.items()})
    fig.notes.update({"nnz_L": nnz_l, "nnz_L_dual": nnz_d})
    default = run.settings.mesh_path is None
    paper = (
        f" (the paper's mesh: {PAPER_COUNTS[name]}; ours is {source.info.label})" if default else ""
    )
    caption = (
        f"(a) Input: {source.info.counts}{paper}. (b) Noised with normal error: each vertex "
        f"moved along its normal by N(0, σ²), σ = {NOISE_SIGMA:g} mean edge length, seed "
        f"{p.seed}. (c) Laplacian smoothing applied to the dual mesh, λ = {p.lam:g}, "
        f"μ = {p.mu:g}, k = {k}; (d) average reconstruction N_VF B (eq. 8); (e) Taubin's "
        f"smoothing with the same λ, μ, k; (f) error on vertices and (g) on normals against "
        f"the clean input, sorted, log scale; (h) sparsity of L = I − N_VV ({nnz_l:,} "
        f"non-zeros) and L′ = I − N_FF ({nnz_d:,}); off the diagonal N_VV has "
        f"{nnz_l - mesh.n_vertices:,} and N_FF {nnz_d - mesh.n_faces:,} (PAPER-NOTES errata: "
        f"no storage saving). "
        f"Measured: {sf.errors_text(p)}. {sf.claims_text(p)}. {source.info.sentence}"
    )
    fig.finish(caption)
