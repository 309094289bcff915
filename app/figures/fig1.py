"""Fig. 1: a triangle mesh and its dual graph G (Sec. 3).

The dual graph has a node per face, at its barycenter b_f, and an arc between the nodes of
two faces sharing an edge (:attr:`core.dual.DualMesh.dual_edges`). (a) the whole mesh with
G overlaid; (b) a close-up where the arcs can be followed across the edges. The nodes are
lifted by a tenth of the mean edge length along their face normal so the surface does not
hide the arcs.
"""

from __future__ import annotations

from ...core.dual import dual_mesh
from ..scene import figure_layout as fl
from ..scene.primal import primal_polydata

NAME = "fig1"
TITLE = "Triangle mesh and dual graph"


def make(run) -> None:
    source = run.meshes.triangle(NAME)
    mesh = source.mesh
    dual = dual_mesh(mesh)
    r = run.renderer
    lift = 0.1 * mesh.mean_edge_length
    nodes = dual.barycenters + lift * mesh.face_normals
    arcs = dual.dual_edges
    graph = fl.lines_polydata(nodes, arcs)
    fig = run.writer(NAME, source.info, {"node_lift_edge_lengths": 0.1})
    from .choose import choose_vertex_pair

    v = choose_vertex_pair(mesh).v

    def scene(close: bool):
        def build(pl):
            pl.add_mesh(
                primal_polydata(mesh),
                color=fl.SURFACE,
                show_edges=True,
                edge_color="#8a8478",
                line_width=r.px(1.2 if close else 0.6),
            )
            pl.add_mesh(graph, color=fl.DUAL_GRAPH, line_width=r.px(2.5 if close else 0.9))
            if close:
                pl.add_mesh(
                    nodes,
                    color=fl.DUAL_GRAPH,
                    point_size=r.px(7),
                    render_points_as_spheres=True,
                )

        return build

    run.status("rendering the whole mesh")
    whole = fl.principal_view(mesh.points, aspect=run.aspect)
    fig.panel(
        "a",
        "mesh M with its dual graph G",
        r.render(scene(False), whole),
        "whole mesh with the dual graph overlaid",
    )
    run.status("rendering a close-up")
    fig.panel(
        "b",
        f"close-up around vertex {v}",
        r.render(scene(True), fl.close_up_view(mesh, v, 2.4)),
        "close-up: the arcs cross the shared edges",
    )
    fig.csv(
        "fig1_dual_graph",
        {"face_a": arcs[:, 0], "face_b": arcs[:, 1]},
        "the arcs of the dual graph: pairs of faces sharing an edge",
    )
    n_interior = mesh.n_edges - mesh.boundary_edges.shape[0]
    fig.notes.update({"dual_nodes": dual.n_dual_vertices, "dual_arcs": int(arcs.shape[0])})
    caption = (
        f"The mesh M and its dual graph G (red): one node per face at its barycenter "
        f"b_f = (p_i + p_j + p_k)/3, one arc per pair of faces sharing an edge — "
        f"{dual.n_dual_vertices:,} nodes = n_F and {arcs.shape[0]:,} arcs = the "
        f"{n_interior:,} interior edges. (a) The whole mesh; (b) a close-up around vertex "
        f"{v}. Nodes are drawn 0.1 mean edge length above their face. "
        f"{source.info.sentence}"
    )
    fig.finish(caption)
