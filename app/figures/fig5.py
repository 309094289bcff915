"""Fig. 5: a quadrilateral mesh, its dual, and how far reconstruction from the dual gets.

(a) The quad mesh with its dual graph (dashed: barycenter to barycenter across each edge);
(b) the polygon rule of Sec. 4.3 (l − 1 known vertices of a face give the last) started
from one fully known face: determined vertices green, the others red, faces shaded by how
many of their vertices are known; (c) the same rule on the same surface split into
triangles, where it is eq. (3) and determines everything. Computed by
:func:`core.polygon_dual.polygon_propagation`.
"""

from __future__ import annotations

import numpy as np
import pyvista as pv

from ...core import numeric
from ...core.io import PolygonMesh
from ...core.polygon_dual import PolygonPropagation, polygon_barycenters, polygon_propagation
from ..scene import figure_layout as fl
from . import compose

NAME = "fig5"
TITLE = "Quadrilateral mesh"
KNOWN, UNKNOWN, START = "#1a9850", "#d73027", "#fdae61"
SHADES = ["#f2efe8", "#fee8c8", "#fdbb84", "#e34a33", "#b30000"]


def triangulate(mesh: PolygonMesh) -> PolygonMesh:
    """Each face (v_1 .. v_l) split into the fan (v_1, v_i, v_{i+1}), vectorized."""
    offsets = np.asarray(mesh.face_offsets, dtype=np.int64)
    idx = np.asarray(mesh.face_indices, dtype=np.int64)
    sizes = np.diff(offsets)
    n_tri = sizes - 2
    face = np.repeat(np.arange(sizes.shape[0]), n_tri)
    j = np.arange(face.shape[0]) - np.repeat(np.cumsum(n_tri) - n_tri, n_tri)
    base = offsets[face]
    tris = np.stack([idx[base], idx[base + j + 1], idx[base + j + 2]], axis=1)
    return PolygonMesh.from_faces(mesh.points, tris)


def propagate(mesh: PolygonMesh, start: int) -> PolygonPropagation:
    return polygon_propagation(mesh.face_offsets, mesh.face_indices, mesh.n_points, [start])


def known_per_face(mesh: PolygonMesh, determined: np.ndarray) -> np.ndarray:
    sizes = mesh.face_sizes
    row = np.repeat(np.arange(mesh.n_faces), sizes)
    return np.bincount(row, weights=determined[mesh.face_indices], minlength=mesh.n_faces)


def _state_rgb(known_per_face: np.ndarray, sizes: np.ndarray, start: int) -> np.ndarray:
    """Face colour: pale when no vertex is known, greener as more are, orange for the start."""
    fraction = known_per_face / sizes
    pale = fl.hex_rgb("#f2efe8").astype(float)
    green = fl.hex_rgb("#a6d96a").astype(float)
    rgb = pale[None] + fraction[:, None] * (green - pale)[None]
    rgb[start] = fl.hex_rgb(START)
    return rgb.round().astype(np.uint8)


def facing_face(mesh, barycenters: np.ndarray, camera) -> int:
    """The face most turned towards the camera, among those nearest the view centre."""
    offsets = np.asarray(mesh.face_offsets)
    idx = np.asarray(mesh.face_indices)
    p = np.asarray(mesh.points)
    p = p / numeric.power_of_two_scale(p)  # exact; the products neither underflow nor overflow
    # Newell normal of every face: Σ (p_i × p_{i+1}), vectorized over all corners
    sizes = np.diff(offsets)
    face = np.repeat(np.arange(sizes.shape[0]), sizes)
    slot = np.arange(idx.shape[0])
    nxt = np.where(slot + 1 == offsets[face + 1], offsets[face], slot + 1)
    cross = np.cross(p[idx], p[idx[nxt]])
    normal = np.stack(
        [np.bincount(face, cross[:, a], minlength=sizes.shape[0]) for a in range(3)], 1
    )
    normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-300)
    towards = np.asarray(camera.position) - barycenters
    towards /= np.linalg.norm(towards, axis=1, keepdims=True)
    facing = np.einsum("ij,ij->i", normal, towards)
    axis = np.asarray(camera.focal_point) - np.asarray(camera.position)
    axis /= np.linalg.norm(axis)
    rel = barycenters - np.asarray(camera.focal_point)
    off_axis = np.linalg.norm(rel - np.outer(rel @ axis, axis), axis=1)
    score = facing - off_axis / max(float(off_axis.max()), 1e-300)
    return int(np.argmax(score))


def make(run) -> None:
    source = run.meshes.polygons()
    mesh = source.mesh
    r = run.renderer
    b = polygon_barycenters(mesh.points, mesh.face_offsets, mesh.face_indices)
    pairs = fl.polygon_face_pairs(mesh)
    camera = fl.principal_view(mesh.points, azimuth=35, elevation=28, aspect=run.aspect)
    start = facing_face(mesh, b, camera)
    prop = propagate(mesh, start)
    tri = triangulate(mesh)
    # the triangle run starts on the first triangle of the same face's fan
    tri_start = int(np.sum(mesh.face_sizes[:start] - 2))
    tri_prop = propagate(tri, tri_start)
    poly = fl.polygon_polydata(mesh)
    poly.cell_data["rgb"] = _state_rgb(
        known_per_face(mesh, prop.determined), mesh.face_sizes, start
    )
    tri_poly = fl.polygon_polydata(tri)
    tri_poly.cell_data["rgb"] = _state_rgb(
        known_per_face(tri, tri_prop.determined), tri.face_sizes, tri_start
    )
    edge = float(np.median(np.linalg.norm(b[pairs[:, 0]] - b[pairs[:, 1]], axis=1)))
    fig = run.writer(
        NAME, source.info, {"start_face": start, "rule": "p_l = l b_f - sum of l-1 known"}
    )

    def dual_scene(pl):
        pl.add_mesh(
            poly.copy(),
            color=fl.SURFACE,
            show_edges=True,
            edge_color="#303030",
            line_width=r.px(2),
            lighting=True,
            opacity=0.45,
        )
        dashes = fl.dashed_polydata(b, pairs, dash=edge / 9.0)
        pl.add_mesh(dashes, color=fl.DUAL_GRAPH, line_width=r.px(2.5))
        pl.add_mesh(
            pv.PolyData(b), color=fl.DUAL_GRAPH, point_size=r.px(9), render_points_as_spheres=True
        )

    def state_scene(target, result):
        def build(pl):
            pl.add_mesh(
                target,
                scalars="rgb",
                rgb=True,
                show_edges=True,
                edge_color="#303030",
                line_width=r.px(1.5),
                lighting=True,
            )
            pts = np.asarray(target.points)
            if result.determined.any():
                pl.add_mesh(
                    pv.PolyData(pts[result.determined]),
                    color=KNOWN,
                    point_size=r.px(14),
                    render_points_as_spheres=True,
                )
            if (~result.determined).any():
                pl.add_mesh(
                    pv.PolyData(pts[~result.determined]),
                    color=UNKNOWN,
                    point_size=r.px(14),
                    render_points_as_spheres=True,
                )

        return build

    run.status("rendering the quad mesh and its dual")
    fig.panel(
        "a",
        f"quad mesh and its dual (dashed), {pairs.shape[0]} dual edges",
        r.render(dual_scene, camera),
        "the quad mesh with its dual graph",
    )
    run.status("rendering the propagation")
    entries = [
        ("start face (all vertices given)", fl.hex_rgb(START)),
        ("vertex determined", fl.hex_rgb(KNOWN)),
        ("vertex not determined", fl.hex_rgb(UNKNOWN)),
    ]
    legend = compose.flow_legend(
        entries, "", run.panel_size[0], fig.text_px("c", run.panel_size[0])
    )
    img_b = r.render(state_scene(poly, prop), camera)
    fig.panel(
        "b",
        f"quads: {prop.n_determined} of {mesh.n_points} vertices determined",
        img_b,
        "propagation on the quad mesh from one known face",
    )
    img_c = r.render(state_scene(tri_poly, tri_prop), camera)
    fig.panel(
        "c",
        f"same surface split into triangles: {tri_prop.n_determined} of {tri.n_points}",
        compose.below(compose.as_image(img_c), legend),
        "the same rule on the triangulated surface (eq. 3): everything determined",
    )
    fig.csv(
        "fig5_vertices",
        {
            "vertex": np.arange(mesh.n_points),
            "quad_determined": prop.determined.astype(int),
            "triangulated_determined": tri_prop.determined.astype(int),
        },
        "per vertex: determined on the quad mesh and on its triangulation",
    )
    fig.notes.update(
        {
            "start_face": start,
            "quad_determined": prop.n_determined,
            "quad_rounds": prop.rounds,
            "quad_reason": prop.reason,
            "quad_blocked_faces": int(prop.blocked_faces.size),
            "triangulated_determined": tri_prop.n_determined,
            "triangulated_rounds": tri_prop.rounds,
        }
    )
    caption = (
        f"(a) A quadrilateral mesh and its dual (dashed red: one node per face at its "
        f"barycenter b_f = (1/l) Σ p_i, one dual edge per shared edge). (b) Knowing l − 1 "
        f"vertices of a face gives the last, p_l = l b_f − Σ p_i (Sec. 4.3). Started from one "
        f"face whose {int(mesh.face_sizes[start])} vertices are given (orange), the rule "
        f"determines {prop.n_determined - int(mesh.face_sizes[start])} more vertices "
        f"({prop.n_determined} of {mesh.n_points} known, {prop.rounds} rounds) and stops: "
        f"{prop.reason}. A neighbour of a known quad shares only an edge, 2 of its 4 "
        f"vertices. (c) The same surface split into {tri.n_faces} triangles: the same rule "
        f"is eq. (3) and determines {tri_prop.n_determined} of {tri.n_points} vertices in "
        f"{tri_prop.rounds} rounds. Computed by core.polygon_dual.polygon_propagation. "
        f"{source.info.sentence}"
    )
    fig.finish(caption)
