"""``mesh-duality dual MESH [-o DUAL]``: the barycentric dual, its counts and Table 1 (Sec. 3)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from ...core.dual import DualMesh, dual_mesh
from ...core.io.dual import DUAL_SUFFIXES, save_dual
from ...core.mesh import TriMesh
from ...core.theorem import theorem1_residuals
from ..loading import load_mesh
from . import options
from .output import emit_json, print_fields, print_table1, warn_problems

NAME = "dual"
HELP = "build the barycentric dual, report its counts and Table 1 classes, save it"
DESCRIPTION = (
    "Build the barycentric dual M' = (B, G) of MESH (Sec. 3): one dual vertex per "
    "face (its barycenter), one dual face per vertex (its fan, in order). With -o, "
    "save it so it can be reconstructed from alone (reconstruct --from-dual)."
)

FIELD_WIDTH = 15
"""Width of the label column of the plain-text output."""
COUNTING = (
    "convention 6: n'_V = faces, n'_E = interior edges, n'_F = closed dual faces "
    "(internal vertices); open chains of boundary vertices are not counted as faces"
)


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = options.command_parser(sub, NAME, run, HELP, DESCRIPTION)
    options.add_mesh_argument(p, "a triangle mesh")
    options.add_output_option(p, f"save the dual ({', '.join(DUAL_SUFFIXES)})", metavar="DUAL")
    options.add_json_option(p)


def dual_report(mesh: TriMesh, dual: DualMesh) -> dict[str, Any]:
    theorem = theorem1_residuals(mesh)
    return {
        "n_dual_vertices": dual.n_dual_vertices,
        "n_dual_edges": dual.n_dual_edges,
        "n_dual_faces": dual.n_closed_dual_faces,
        "n_open_chains": dual.n_dual_faces - dual.n_closed_dual_faces,
        "euler_characteristic": dual.euler_characteristic,
        "primal_euler_characteristic": mesh.euler_characteristic,
        "counting": COUNTING,
        "valence_classes": dual.class_counts,
        "theorem1_max_relative_residual": theorem.max_relative,
        "internal_vertices_checked": int(theorem.vertices.shape[0]),
    }


def run(args: argparse.Namespace) -> int:
    mesh = load_mesh(args.mesh)
    warn_problems(mesh)
    dual = dual_mesh(mesh)
    report = dual_report(mesh, dual)
    if args.output:
        if Path(args.output).suffix.lower() == ".vtp":
            from .. import dual_vtp  # noqa: F401  (registers .vtp duals)
        save_dual(args.output, dual)
        report["output"] = args.output
    if args.json:
        emit_json(report)
        return 0
    chi, chi_primal = report["euler_characteristic"], report["primal_euler_characteristic"]
    print_fields(
        (
            ("dual of", args.mesh),
            ("dual vertices", f"{report['n_dual_vertices']}  (= faces)"),
            ("dual edges", f"{report['n_dual_edges']}  (= interior edges)"),
            (
                "dual faces",
                f"{report['n_dual_faces']} closed + {report['n_open_chains']} open chains",
            ),
            ("chi(M')", f"{chi}  (chi(M) = {chi_primal}; {COUNTING})"),
        ),
        FIELD_WIDTH,
    )
    print_table1("Table 1 classes of the dual faces:", report["valence_classes"])
    theorem = (
        f"max relative residual {report['theorem1_max_relative_residual']:.2e} "
        f"over {report['internal_vertices_checked']} internal vertices"
    )
    rows = [("Theorem 1", theorem)]
    if args.output:
        rows.append(("saved", args.output))
    print_fields(rows, FIELD_WIDTH)
    return 0
