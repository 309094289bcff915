"""Fig. 4: (a) the dual mesh, (b) the dual coloured by Table 1, (c) the reconstruction.

(a) M' = (B, G) drawn as polygons (:func:`app.scene.dual.dual_polydata`); (b) the same,
each dual face in its Table 1 colour, unlit so the colours are exactly the palette's, with
a legend beside it (black text on white, class, k range, count on this mesh); (c) the mesh
rebuilt from the dual alone by :func:`core.reconstruction.methods.reconstruct` (method ``auto``),
coloured by log10 of the distance of each vertex to the input
(:mod:`app.scene.reconstruction`). The caption gives the error, and that of the paper's
own method (one seed, eq. (3) along the BFS) for comparison.
"""

from __future__ import annotations

import numpy as np
import pyvista as pv

from ...core.dual import dual_mesh
from ...core.reconstruction.methods import reconstruct
from ...core.table1 import CLASS_NAMES, CLASS_RANGES
from ..scene import figure_layout as fl
from ..scene.dual import dual_polydata
from ..scene.palette import ERROR_CMAP, PAPER_PALETTE, hex_to_rgb
from ..scene.reconstruction import reconstruction_polydata, vertex_errors
from . import compose
from .text import sci

NAME = "fig4"
TITLE = "Dual mesh, Table 1, reconstruction"
DUAL_EDGE = "#707070"
"""Outline of dual faces in (a) and (b): grey, so black (k ≥ 10) faces stay visible."""


def table1_legend(counts: dict[str, int], width: int, size: float) -> compose.Image.Image:
    """The Table 1 classes with their counts, in rows ``width`` pixels wide."""
    entries = [
        (
            f"{name}: {CLASS_RANGES[name]}  ({counts.get(name, 0):,})",
            hex_to_rgb(PAPER_PALETTE[name]),
        )
        for name in CLASS_NAMES
    ]
    return compose.flow_legend(entries, "Table 1 (dual faces):", width, size)


def split_dual(poly: pv.PolyData) -> tuple[pv.PolyData, pv.PolyData]:
    """The closed dual faces (polygons) and the open chains (lines, single points) apart.

    :func:`app.scene.dual.dual_polydata` stores verts, then lines, then polygons; each part
    keeps its ``rgb`` cell colours, so boundary chains can be drawn thick.
    """
    rgb = np.array(poly.cell_data["rgb"])  # a plain copy: slices of a VTK array stay whole
    n_verts, n_lines = poly.n_verts, poly.n_lines
    points = np.asarray(poly.points)
    closed = pv.PolyData(points, faces=poly.faces) if poly.GetNumberOfPolys() else pv.PolyData()
    if closed.n_cells:
        closed.cell_data["rgb"] = rgb[n_verts + n_lines :]
    open_kwargs = {}
    if n_verts:
        open_kwargs["verts"] = poly.verts
    if n_lines:
        open_kwargs["lines"] = poly.lines
    chains = pv.PolyData(points, **open_kwargs) if open_kwargs else pv.PolyData()
    if chains.n_cells:
        chains.cell_data["rgb"] = rgb[: n_verts + n_lines]
    return closed, chains


def make(run) -> None:
    source = run.meshes.triangle(NAME)
    mesh = source.mesh
    dual = dual_mesh(mesh)
    r = run.renderer
    camera = fl.principal_view(mesh.points, aspect=run.aspect)
    poly = dual_polydata(dual)
    closed, chains = split_dual(poly)
    counts = dual.class_counts
    run.status("reconstructing from the dual")
    rec = reconstruct(dual, "auto")
    paper = reconstruct(dual, "paper") if rec.seed_edges.shape[0] else None
    errors = vertex_errors(rec.points, mesh.points, rec.determined)
    rec_poly, display = reconstruction_polydata(rec.points, rec.faces, errors)
    fig = run.writer(NAME, source.info, {"method": "auto", "palette": "paper"})

    def dual_scene(coloured: bool):
        def build(pl):
            kwargs = (
                {"scalars": "rgb", "rgb": True, "lighting": False}
                if coloured
                else {"color": "#c9d6e3", "lighting": True}
            )
            if closed.n_cells:
                pl.add_mesh(
                    closed, show_edges=True, edge_color=DUAL_EDGE, line_width=r.px(0.8), **kwargs
                )
            if chains.n_cells:
                # open chains of boundary vertices: thick lines, k = 1 as a dot
                pl.add_mesh(
                    chains,
                    line_width=r.px(4),
                    point_size=r.px(12),
                    render_points_as_spheres=True,
                    **kwargs,
                )

        return build

    def rec_scene(pl):
        pl.add_mesh(
            rec_poly,
            scalars="display",
            cmap=ERROR_CMAP,
            clim=display.clim,
            nan_color="#ff00ff",
            show_edges=False,
            lighting=True,
            smooth_shading=False,
            show_scalar_bar=False,
        )

    run.status("rendering the dual")
    n_chains = dual.n_dual_faces - dual.n_closed_dual_faces  # (convention 6: not faces)
    fig.panel(
        "a",
        f"dual mesh M′: {dual.n_dual_vertices:,} vertices, {dual.n_closed_dual_faces:,} faces"
        + (f" + {n_chains:,} open chains" if n_chains else ""),
        r.render(dual_scene(False), camera),
        "the dual mesh M' as polygons",
    )
    run.status("rendering the Table 1 colours")
    coloured = r.render(dual_scene(True), camera)
    width = coloured.shape[1]
    legend = table1_legend(counts, width, fig.text_px("b", width))
    fig.panel(
        "b",
        "dual faces coloured by Table 1",
        coloured,
        "dual faces in their Table 1 colour (unlit); the legend is under it in fig4.png",
        compose_image=compose.below(compose.as_image(coloured), legend),
    )
    fig.extra_image("fig4b_legend", legend, "the Table 1 legend of fig4b")
    run.status("rendering the reconstruction")
    lo, hi = display.clim
    bar = compose.colorbar_below(
        ERROR_CMAP,
        display.clim,
        "log10 error",
        run.panel_size[0],
        fig.text_px("c", run.panel_size[0]),
        ticks=np.arange(np.ceil(lo), np.floor(hi) + 1, max(1, np.ceil((hi - lo) / 6))),
        tick_format="{:.0f}",
    )
    # a failed reconstruction lies partly off the input: its view takes in both
    rec_camera = (
        camera
        if rec.reconstructed
        else fl.principal_view(np.vstack([mesh.points, rec_poly.points]), aspect=run.aspect)
    )
    with_bar = compose.below(compose.as_image(r.render(rec_scene, rec_camera)), bar)
    fig.panel(
        "c",
        f"reconstruction ({rec.method}), coloured by log10 error",
        with_bar,
        "the mesh rebuilt from its dual, log10 vertex error, with its colour bar",
    )
    fig.csv(
        "fig4_vertices",
        {
            "vertex": np.arange(mesh.n_vertices),
            "k": mesh.vertex_valence,
            "table1_class": [
                CLASS_NAMES[c] if c >= 0 else ""
                for c in np.searchsorted([1, 2, 6, 7, 10], mesh.vertex_valence, "right") - 1
            ],
            "determined": rec.determined.astype(int),
            "error": errors,
        },
        f"per vertex: k, Table 1 class, determined by {rec.method}, distance to the input",
    )
    finite = errors[np.isfinite(errors)]
    max_error = float(finite.max()) if finite.size else float("nan")
    diag = max(mesh.bounding_box_diagonal, np.finfo(float).tiny)  # scale-safe, never 0
    fig.notes.update(
        {
            "method": rec.method,
            "reconstructed": rec.reconstructed,
            "max_error": max_error,
            "relative_max_error": max_error / diag,
            "class_counts": counts,
            "n_seed_edges": int(rec.seed_edges.shape[0]),
            "kernel_dimension": rec.kernel.dimension,
        }
    )
    if paper is not None:
        paper_err = vertex_errors(paper.points, mesh.points, paper.determined)
        paper_max = float(np.nanmax(np.where(np.isfinite(paper_err), paper_err, np.inf)))
        depth = int(paper.face_depth.max(initial=0))
        fig.notes["paper_method_max_error"] = paper_max
        paper_text = (
            f"The paper's method as written (one seed edge, eq. (3) over {paper.steps:,} faces "
            f"in {depth} BFS layers) reaches a max error of {sci(paper_max)} here."
        )
    else:
        paper_text = "The paper's method has no seed on this mesh (no odd–odd internal edge)."
    if rec.reconstructed:
        verdict = (
            f"Max vertex error {sci(max_error)} ({sci(max_error / diag)} of the bounding-box "
            f"diagonal): the mesh is recovered from its dual alone"
        )
    else:
        undetermined = int((~rec.determined).sum())
        verdict = f"Not recovered: {rec.reason}; max error {sci(max_error)}" + (
            f"; {undetermined:,} vertices undetermined (magenta)" if undetermined else ""
        )
    present = ", ".join(f"{n} {counts[n]:,}" for n in CLASS_NAMES if counts[n])
    caption = (
        f"(a) The dual mesh M′ with {dual.n_dual_vertices:,} vertices (one per face of M), "
        f"{dual.n_closed_dual_faces:,} faces (one per internal vertex of M)"
        + (
            f" and {n_chains:,} open chains (one per boundary vertex, not counted as faces)"
            if n_chains
            else ""
        )
        + f", {dual.n_dual_edges:,} edges; χ(M′) = {dual.euler_characteristic} = χ(M). "
        f"(b) Dual faces coloured by their number of vertices k (Table 1, paper palette, unlit): "
        f"{present}. (c) The mesh reconstructed from (B, G) alone by core.reconstruct, method "
        f"auto → {rec.method} ({rec.seed_edges.shape[0]:,} seed edges), coloured by log10 of "
        f"‖p_rec − p‖. {verdict}. {paper_text} {source.info.sentence}"
    )
    fig.finish(caption)
