"""Fig. 3: the 1-neighbourhoods of v and w that eq. (4) reads to find v and w.

(a) VF(v) with its barycenters numbered from w: α = Σ (−1)^(i+1) b_i, 3α = v + 2w;
(b) VF(w) numbered from v: β = Σ (−1)^(i+1) b'_i, 3β = w + 2v (PAPER-NOTES convention 3).
Eq. (4) gives w = 2α − β and v = 2β − α from barycenters alone; the caption compares them
with the mesh's own v and w (:func:`core.reconstruction.methods.seed_vertices`, the dual-only code).
"""

from __future__ import annotations

import numpy as np

from ...core import numeric
from ...core.dual import dual_mesh
from ...core.reconstruction.methods import dual_topology, seed_vertices
from ..scene.neighbourhood import CameraPose, camera_pose, vertex_neighbourhood
from .choose import choose_vertex_pair
from .fig2 import _rotation_to
from .neighbourhood_scene import add_fan, add_surface
from .text import sub

NAME = "fig3"
TITLE = "Neighbourhoods of v and w (eq. 4)"


def pair_camera(mesh, v: int, w: int, up) -> CameraPose:
    """Look at the midpoint of vw along the mean normal, both fans in the frame."""
    base = camera_pose(mesh, v, up=up, half_height=2.3)
    shift = 0.5 * (mesh.points[w] - mesh.points[v])
    return CameraPose(
        tuple(float(x) for x in np.asarray(base.position) + shift),
        tuple(float(x) for x in np.asarray(base.focal_point) + shift),
        base.up,
        base.parallel_scale,
    )


def make(run) -> None:
    from ..scene.figure_layout import principal_view

    source = run.meshes.triangle(NAME)
    mesh = source.mesh
    choice = choose_vertex_pair(mesh)
    v, w = choice.v, choice.w
    nb_v = vertex_neighbourhood(
        mesh, v, start=_rotation_to(np.asarray(mesh.vertex_vertices.row(v)), w)
    )
    nb_w = vertex_neighbourhood(
        mesh, w, start=_rotation_to(np.asarray(mesh.vertex_vertices.row(w)), v)
    )
    fig = run.writer(
        NAME, source.info, {"vertex_v": v, "vertex_w": w, "k_v": nb_v.k, "k_w": nb_w.k}
    )
    camera = pair_camera(mesh, v, w, principal_view(mesh.points).up)
    r = run.renderer
    run.status("rendering VF(v)")

    def scene_v(pl):
        add_surface(pl, mesh, r)
        add_fan(pl, mesh, nb_w, r, v, faded=True)
        add_fan(pl, mesh, nb_v, r, w, label_prefix="b")

    def scene_w(pl):
        add_surface(pl, mesh, r)
        add_fan(pl, mesh, nb_v, r, w, faded=True)
        add_fan(pl, mesh, nb_w, r, v, label_prefix="b'", v_label="w", w_label="v")

    fig.panel(
        "a",
        f"VF(v), k = {nb_v.k}, numbered from w: α",
        r.render(scene_v, camera),
        "fan of v numbered from w (alpha of eq. 4)",
    )
    run.status("rendering VF(w)")
    fig.panel(
        "b",
        f"VF(w), k = {nb_w.k}, numbered from v: β",
        r.render(scene_w, camera),
        "fan of w numbered from v (beta of eq. 4)",
    )

    alpha = (nb_v.signs[:, None] * nb_v.barycenters).sum(axis=0)
    beta = (nb_w.signs[:, None] * nb_w.barycenters).sum(axis=0)
    p = mesh.points
    diag = max(mesh.bounding_box_diagonal, np.finfo(float).tiny)  # scale-safe, never 0
    if choice.odd_odd:
        dual = dual_mesh(mesh)
        sv, sw = seed_vertices(dual_topology(dual), dual.barycenters, np.array([[v, w]]))
        err_v = numeric.norm(sv[0] - p[v])
        err_w = numeric.norm(sw[0] - p[w])
        result = (
            f"From the barycenters alone, eq. (4) gives w = 2α − β and v = 2β − α "
            f"(core.reconstruction.methods.seed_vertices): ‖v − v_mesh‖ = {err_v:.1e}, "
            f"‖w − w_mesh‖ = {err_w:.1e} ({max(err_v, err_w) / diag:.1e} of the bounding-box "
            f"diagonal). Both valences are odd, as eq. (4) needs."
        )
        fig.notes.update({"error_v": err_v, "error_w": err_w})
    else:
        result = (
            f"This mesh has no edge joining two internal vertices of odd valence, so eq. (4) "
            f"has no seed (PAPER-NOTES errata: Theorem 2's condition is not sufficient); shown "
            f"is v with w = a{sub(1)}, k = {nb_v.k} and {nb_w.k}."
        )
    fig.csv(
        "fig3_sums",
        {
            "quantity": ["alpha", "beta", "v", "w"],
            "x": [alpha[0], beta[0], p[v, 0], p[w, 0]],
            "y": [alpha[1], beta[1], p[v, 1], p[w, 1]],
            "z": [alpha[2], beta[2], p[v, 2], p[w, 2]],
        },
        "alternating sums alpha (over VF(v) from w) and beta (over VF(w) from v), and v, w",
    )
    if nb_v.k % 2 and nb_w.k % 2:
        sums = (
            f"α = Σ (−1)^(i+1) b{sub('i')} satisfies 3α = v + 2w and β = Σ (−1)^(i+1) "
            f"b'{sub('i')} satisfies 3β = w + 2v (PAPER-NOTES convention 3)."
        )
    else:
        sums = (
            "An even valence (k = "
            + " and ".join(str(k) for k in (nb_v.k, nb_w.k) if k % 2 == 0)
            + ") gives eq. (1), Σ (−1)^i bᵢ = 0, which says nothing about v or w."
        )
    caption = (
        f"The 1-neighbourhoods of v = {v} and w = {w} used for the reconstruction: "
        f"(a) VF(v) = (f{sub(1)} … f{sub(nb_v.k)}) with barycenters b{sub('i')} numbered from "
        f"w, the other fan faded; (b) VF(w) = (f'{sub(1)} … f'{sub(nb_w.k)}) with b'{sub('i')} "
        f"numbered from v. {sums} {result} Edge chosen as {choice.why}. "
        f"{source.info.sentence}"
    )
    fig.finish(caption)
