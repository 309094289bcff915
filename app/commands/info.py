"""``mesh-duality info MESH``: counts, topology and the Table 1 histogram of a mesh."""

from __future__ import annotations

import argparse
from typing import Any

from ...core.mesh import TriMesh
from ...core.table1 import class_counts
from ..loading import load_mesh
from . import options
from .output import emit_json, print_fields, print_table1, warn_problems

NAME = "info"
HELP = "counts, Euler characteristic, genus, boundary and Table 1 classes of a mesh"
DESCRIPTION = "Print counts, topology and the Table 1 colour-class histogram of MESH."


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = options.command_parser(sub, NAME, run, HELP, DESCRIPTION)
    options.add_mesh_argument(p)
    options.add_json_option(p)


def mesh_info(mesh: TriMesh) -> dict[str, Any]:
    """The facts ``info`` reports; Table 1's k is the number of faces at each vertex."""
    valence = mesh.vertex_valence
    return {
        "n_vertices": mesh.n_vertices,
        "n_edges": mesh.n_edges,
        "n_faces": mesh.n_faces,
        "n_boundary_edges": int(mesh.boundary_edges.shape[0]),
        "boundary_loops": mesh.n_boundary_loops,
        "components": mesh.n_components,
        "euler_characteristic": mesh.euler_characteristic,
        "genus": mesh.genus,
        "is_closed": mesh.is_closed,
        "valence_classes": class_counts(valence[valence > 0]),
    }


def run(args: argparse.Namespace) -> int:
    mesh = load_mesh(args.mesh)
    warn_problems(mesh)
    facts = mesh_info(mesh)
    if args.json:
        emit_json(facts)
        return 0
    print_fields(
        (
            ("mesh", args.mesh),
            ("vertices", facts["n_vertices"]),
            ("edges", f"{facts['n_edges']} ({facts['n_boundary_edges']} on the boundary)"),
            ("faces", facts["n_faces"]),
            ("boundary loops", facts["boundary_loops"]),
            ("components", facts["components"]),
            ("Euler char.", f"{facts['euler_characteristic']}  (V - E + F, referenced vertices)"),
            ("genus", facts["genus"]),
            ("closed", "yes" if facts["is_closed"] else "no"),
        ),
        width=16,
    )
    print_table1("Table 1 classes (k = faces at a vertex):", facts["valence_classes"])
    return 0
