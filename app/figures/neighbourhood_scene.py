"""Drawing a vertex's fan (Figs. 2 and 3) and its masks (Fig. 8) on an off-screen plotter.

Uses the builders of :mod:`app.scene.neighbourhood` (the GUI Inspector's) with the
Inspector's colours, so the figures look like the tab.
"""

from __future__ import annotations

import numpy as np
import pyvista as pv

from ...core.mesh import TriMesh
from ..scene import figure_layout as fl
from ..scene.neighbourhood import (
    VertexNeighbourhood,
    barycenters_polydata,
    markers_polydata,
    ring_edges_polydata,
    ring_polydata,
    ring_radius,
    segment_polydata,
)
from ..scene.primal import primal_polydata
from .render import OffscreenRenderer, coincident_offset


def add_surface(pl: pv.Plotter, mesh: TriMesh, r: OffscreenRenderer, light: bool = True) -> None:
    """The whole mesh as context: pale faces with thin edges."""
    pl.add_mesh(
        primal_polydata(mesh),
        color="#f2efe8" if light else fl.SURFACE,
        show_edges=True,
        edge_color="#b5b0a6" if light else fl.EDGE,
        line_width=r.px(1.0),
        lighting=True,
        ambient=0.55,
        diffuse=0.5,
        specular=0.0,
        smooth_shading=False,
    )


def add_labels(
    pl: pv.Plotter,
    points: np.ndarray,
    labels: list[str],
    r: OffscreenRenderer,
    colour: str,
    text_colour: str = "black",
    size: float = 23,
) -> None:
    """Boxed labels at ``points``; ``size`` is pixels of an 800-pixel panel (23: 7 pt once
    Fig. 2's or 3's panel is printed 85 mm wide)."""
    if len(labels) == 0:
        return
    pl.add_point_labels(
        np.asarray(points, dtype=float),
        labels,
        font_size=r.font(size),
        bold=True,
        text_color=text_colour,
        shape_color=colour,
        shape_opacity=0.92,
        show_points=False,
        always_visible=True,
        margin=round(3 * r.scale),
    )


def add_fan(
    pl: pv.Plotter,
    mesh: TriMesh,
    nb: VertexNeighbourhood,
    r: OffscreenRenderer,
    w: int,
    label_prefix: str = "b",
    faded: bool = False,
    w_label: str = "w",
    v_label: str = "v",
) -> None:
    """The fan of ``nb.vertex`` tinted by sign, its spokes and link, numbered barycenters,
    the markers v, w and the edge vw (Fig. 2)."""
    ring = ring_polydata(mesh, nb)
    if ring.n_cells:
        ring.cell_data["rgb"] = fl.fan_rgb(ring.cell_data["sign"])
        if faded:
            ring.cell_data["rgb"] = (
                0.45 * ring.cell_data["rgb"].astype(float) + 0.55 * 255
            ).astype(np.uint8)
        # unlit: the tints read exactly as in the legend and the Inspector tab
        actor = pl.add_mesh(ring, scalars="rgb", rgb=True, show_edges=False, lighting=False)
        coincident_offset(actor)
    edges = ring_edges_polydata(mesh, nb)
    if edges.n_cells:
        pl.add_mesh(
            edges, color="#9a9a9a" if faded else "#303030", line_width=r.px(1.5 if faded else 2.5)
        )
    p = mesh.points
    radius = ring_radius(mesh, nb.vertex)
    if not faded:
        bary = barycenters_polydata(mesh, nb, lift=0.03 * radius)
        if bary.n_points:
            bary.point_data["rgb"] = fl.point_rgb(bary.point_data["sign"])
            pl.add_mesh(
                bary,
                scalars="rgb",
                rgb=True,
                point_size=r.px(13),
                render_points_as_spheres=True,
            )
            terms = bary.point_data["term"]
            signs = bary.point_data["sign"]
            labels = [
                f"{label_prefix}{int(t) + 1} {'+' if s > 0 else '-'}"
                for t, s in zip(terms, signs, strict=True)
            ]
            plus = signs > 0
            pts = np.asarray(bary.points)
            text = np.array(labels)
            add_labels(pl, pts[plus], text[plus].tolist(), r, fl.PLUS_POINT)
            add_labels(pl, pts[~plus], text[~plus].tolist(), r, fl.MINUS_POINT, text_colour="white")
    if faded:
        return
    vw = segment_polydata(p[nb.vertex], p[w])
    pl.add_mesh(vw, color=fl.W_COLOUR, line_width=r.px(7), render_lines_as_tubes=True)
    markers = markers_polydata(mesh, [nb.vertex, w], 0.03 * radius)
    markers.point_data["rgb"] = np.array([[0, 0, 0], fl.hex_rgb(fl.W_COLOUR)], dtype=np.uint8)
    pl.add_mesh(
        markers, scalars="rgb", rgb=True, point_size=r.px(18), render_points_as_spheres=True
    )
    add_labels(
        pl,
        np.asarray(markers.points),
        [v_label, w_label],
        r,
        "#202020",
        text_colour="white",
        size=25,
    )
