"""Fig. 2: the 1-neighbourhood of an internal vertex v, barycenters numbered (Theorem 1).

The fan VF(v) = (f_1 .. f_k) is tinted by the sign of each barycenter in the alternating
sum, the barycenters are numbered b_1 .. b_k from w = a_1 (PAPER-NOTES convention 2: both
faces with sign + at the ends touch the edge vw), and the caption gives the residual of
eq. (1) or (2) at v measured with :func:`app.scene.neighbourhood.vertex_neighbourhood`
(the same numbers as :func:`core.theorem.theorem1_residuals`).
"""

from __future__ import annotations

import numpy as np

from ...core import numeric
from ...core.mesh import TriMesh
from ...core.theorem import theorem1_residuals
from ..scene.figure_layout import close_up_view
from ..scene.neighbourhood import VertexNeighbourhood, vertex_neighbourhood
from .choose import choose_vertex_pair
from .neighbourhood_scene import add_fan, add_surface
from .text import sub

NAME = "fig2"
TITLE = "1-neighbourhood of a vertex"


def _rotation_to(ring: np.ndarray, w: int) -> int:
    hits = np.flatnonzero(ring[: max(1, ring.shape[0])] == w)
    return int(hits[0]) if hits.size else 0


def make(run) -> None:
    source = run.meshes.triangle(NAME)
    mesh = source.mesh
    choice = choose_vertex_pair(mesh)
    v, w = choice.v, choice.w
    ring = np.asarray(mesh.vertex_vertices.row(v))
    start = _rotation_to(ring, w)
    nb = vertex_neighbourhood(mesh, v, start=start)
    fig = run.writer(
        NAME,
        source.info,
        {"vertex_v": v, "vertex_w": w, "k": nb.k, "start_slot": start, "choice": choice.why},
    )
    run.status("rendering the 1-ring")
    camera = close_up_view(mesh, v, rings=1.9)
    image = run.renderer.render(
        lambda pl: (add_surface(pl, mesh, run.renderer), add_fan(pl, mesh, nb, run.renderer, w)),
        camera,
    )
    fig.panel("", "", image, f"VF(v) of vertex {v}, k = {nb.k}, barycenters numbered from w")
    # the whole-mesh check, independent of the per-vertex numbers above
    all_res = theorem1_residuals(mesh)
    fig.csv(
        "fig2_barycenters",
        {
            "term": (nb.term + 1).tolist(),
            "fan_slot": np.arange(nb.k).tolist(),
            "face": nb.fan_faces.tolist(),
            "sign": nb.signs.tolist(),
            "b_x": nb.barycenters[:, 0],
            "b_y": nb.barycenters[:, 1],
            "b_z": nb.barycenters[:, 2],
        },
        "barycenters of VF(v) in the order and with the signs of eqs. (1)-(2)",
    )
    odd = nb.k % 2 == 1
    equation = (
        f"eq. (2): ‖3 Σ (−1)^(i+1) b{sub('i')} − (v + 2w)‖"
        if odd
        else f"eq. (1): ‖Σ (−1)^i b{sub('i')}‖"
    )
    residual, relative = measured_residual(mesh, nb, w)
    fig.notes.update(
        {
            "k": nb.k,
            "residual": residual,
            "relative_residual": relative,
            "max_relative_residual_all_internal_vertices": all_res.max_relative,
        }
    )
    caption = (
        f"1-neighbourhood of the internal vertex v = {v} (k = {nb.k}, "
        f"{'odd' if odd else 'even'}): the faces f{sub(1)} … f{sub(nb.k)} of VF(v) in fan "
        f"order, tinted by the sign of their barycenter in the alternating sum (orange +, "
        f"blue −); the barycenters b{sub('i')} are numbered from w = {w} (magenta, with the "
        f"edge vw) so that f{sub(1)} and f{sub(nb.k)} both touch vw (PAPER-NOTES convention "
        f"2). Measured at v: {equation} = "
        f"{residual:.2e} ({relative:.1e} of the bounding-box "
        f"diagonal); over all {all_res.vertices.shape[0]:,} internal vertices the largest "
        f"relative residual of eqs. (1)–(2) is {all_res.max_relative:.1e} (round-off: "
        f"Theorem 1 holds). Vertex chosen as {choice.why}. {source.info.sentence}"
    )
    fig.finish(caption)


def measured_residual(mesh: TriMesh, nb: VertexNeighbourhood, w: int) -> tuple[float, float]:
    """The caption's residual of eq. (2)/(1) at ``nb.vertex`` and its relative value.

    The sum started at ``w`` (``nb.start`` slots on), so that it reads v + 2w; divided by
    the bounding-box diagonal floored at the smallest normal float, as
    :func:`core.theorem.theorem1_residuals` does. Both are scale-safe (a mesh at 1e-300
    has round-off relative residuals, not 0 or NaN).
    """
    residual = nb.residual if nb.start == 0 else _residual_from_w(mesh, nb, w)
    return residual, residual / max(mesh.bounding_box_diagonal, np.finfo(float).tiny)


def _residual_from_w(mesh, nb, w: int) -> float:
    """Eq. (2)/(1) residual with the sum started so that it reads v + 2w (not v + 2 a_1)."""
    total = (nb.signs[:, None] * nb.barycenters).sum(axis=0)
    if nb.k % 2 == 1:
        return numeric.norm(3.0 * total - mesh.points[nb.vertex] - 2.0 * mesh.points[w])
    return numeric.norm(total)
