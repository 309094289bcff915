"""Fig. 8: the topological masks of primal (eq. 7) and dual (eq. 8) Laplacian smoothing.

(a) Primal: one step of eq. (7) moves v towards the mean of its N_VV row, the 1-ring VV(v).
(b) Dual: eq. (8) moves v to the mean of the smoothed barycenters of VF(v), each of which
reads its N_FF row: the barycenters of FF(f) for f in VF(v). Builders and colours are the
Inspector tab's (:mod:`app.scene.neighbourhood`).
"""

from __future__ import annotations

import numpy as np

from ...core.operators import average_ff, average_vv
from ..scene import figure_layout as fl
from ..scene import neighbourhood
from .choose import choose_vertex_pair
from .neighbourhood_scene import add_surface
from .render import coincident_offset

NAME = "fig8"
TITLE = "Topological masks"


def make(run) -> None:
    source = run.meshes.triangle(NAME)
    mesh = source.mesh
    v = choose_vertex_pair(mesh).v
    nb = neighbourhood.vertex_neighbourhood(mesh, v)
    r = run.renderer
    camera = fl.close_up_view(mesh, v, rings=2.7)
    lift = 0.03 * neighbourhood.ring_radius(mesh, v)
    primal = neighbourhood.primal_mask_polydata(mesh, v)
    faces = neighbourhood.dual_mask_faces(mesh, v)
    role = (~np.isin(faces, nb.fan_faces)).astype(np.int64)
    dual = neighbourhood.dual_mask_polydata(mesh, v, lift=lift)
    centre = neighbourhood.markers_polydata(mesh, [v], lift)
    fig = run.writer(NAME, source.info, {"vertex_v": v, "k": nb.k, "weights": "uniform"})

    def primal_scene(pl):
        add_surface(pl, mesh, r)
        fan = neighbourhood.faces_polydata(mesh, nb.fan_faces)
        coincident_offset(pl.add_mesh(fan, color=fl.FAN_FACE, show_edges=False, lighting=False))
        pl.add_mesh(primal, color=fl.PRIMAL_MASK_COLOUR, line_width=r.px(5))
        if primal.n_points > 1:
            pl.add_mesh(
                primal.points[1:],
                color=fl.PRIMAL_MASK_COLOUR,
                point_size=r.px(15),
                render_points_as_spheres=True,
            )
        pl.add_mesh(centre, color="black", point_size=r.px(18), render_points_as_spheres=True)

    def dual_scene(pl):
        add_surface(pl, mesh, r)
        tinted = neighbourhood.faces_polydata(mesh, faces, role)
        tinted.cell_data["rgb"] = np.where(
            role[:, None] == 1, fl.hex_rgb(fl.OUTER_FACE)[None], fl.hex_rgb(fl.FAN_FACE)[None]
        )
        coincident_offset(
            pl.add_mesh(tinted, scalars="rgb", rgb=True, show_edges=False, lighting=False)
        )
        pl.add_mesh(dual, color=fl.DUAL_MASK_COLOUR, line_width=r.px(4))
        roles = dual.point_data["role"]
        pts = np.asarray(dual.points)
        pl.add_mesh(
            pts[roles == 0], color="#0072b2", point_size=r.px(13), render_points_as_spheres=True
        )
        if np.any(roles == 1):
            pl.add_mesh(
                pts[roles == 1], color="#6a3d9a", point_size=r.px(13), render_points_as_spheres=True
            )
        pl.add_mesh(
            neighbourhood.dual_face_polydata(mesh, nb, lift), color="#003f6b", line_width=r.px(2)
        )
        pl.add_mesh(centre, color="black", point_size=r.px(18), render_points_as_spheres=True)

    run.status("rendering the primal mask")
    n_vv = primal.n_points - 1
    fig.panel(
        "a",
        f"primal mask (eq. 7): N_VV row of v, {n_vv} vertices",
        r.render(primal_scene, camera),
        "N_VV row of v: the 1-ring VV(v)",
    )
    run.status("rendering the dual mask")
    n_outer = int(role.sum())
    reach = int(np.unique(mesh.faces[faces]).size)
    fig.panel(
        "b",
        f"dual mask (eq. 8): N_FF rows of VF(v), {faces.size} barycenters",
        r.render(dual_scene, camera),
        "N_FF rows of the faces of VF(v)",
    )
    row_vv = average_vv(mesh).getrow(v)
    rows_ff = average_ff(mesh)[nb.fan_faces].tocoo()
    fig.csv(
        "fig8_masks",
        {
            "mask": ["primal"] * row_vv.nnz + ["dual"] * rows_ff.nnz,
            "row": [v] * row_vv.nnz + nb.fan_faces[rows_ff.row].tolist(),
            "column": row_vv.indices.tolist() + rows_ff.col.tolist(),
            "weight": row_vv.data.tolist() + rows_ff.data.tolist(),
        },
        "non-zeros of the N_VV row of v and of the N_FF rows of VF(v) (uniform weights)",
    )
    fig.notes.update(
        {
            "primal_mask_vertices": n_vv,
            "dual_mask_barycenters": int(faces.size),
            "dual_mask_outside_fan": n_outer,
            "dual_mask_vertices_reached": reach,
        }
    )
    caption = (
        f"Topological masks at the vertex v = {v} (k = {nb.k}). (a) Laplacian smoothing, "
        f"eq. (7): v moves towards the mean of the N_VV row of v, its {n_vv} neighbours VV(v) "
        f"(green), weight 1/{n_vv} each. (b) Dual Laplacian smoothing, eq. (8): v becomes the "
        f"mean (N_VF) of the {nb.k} smoothed barycenters of VF(v) (blue, dark outline: the dual "
        f"face of v), each of which reads its N_FF row: the barycenters of FF(f) "
        f"(≤ 3 each, blue lines); {n_outer} of the {faces.size} barycenters read lie outside "
        f"VF(v) (violet, faces tinted lilac), and through B = N_FV P they depend on {reach} "
        f"primal vertices: v, its {n_vv} neighbours and {reach - 1 - n_vv} of the 2-ring. "
        f"Uniform weights; one step of each. {source.info.sentence}"
    )
    fig.finish(caption)
