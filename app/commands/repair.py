"""``mesh-duality repair MESH -o OUT``: fix what ``TriMesh`` refuses, on request, and say what.

Every other command refuses a broken mesh with one line naming the problem; this one reads
the file without validation (:func:`core.io.read_polygons`), applies the steps of
:mod:`core.mesh_repair` (triangulate, merge vertices, drop degenerate/duplicate/extra faces,
orient, cut non-orientable strips, split non-manifold vertices) and prints how many elements
each step changed. Nothing is changed silently: the counts are printed (or in ``--json``)
even when they are all 0.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np

from ...core.errors import MeshError, counted
from ...core.io import check_write_format, read_polygons, write_mesh
from ...core.mesh_repair import ACTIONS, repair_polygons
from ..loading import ensure_vtk_formats
from . import options
from .output import emit_json, warn_problems

NAME = "repair"
HELP = "repair a mesh the other commands refuse and report every change"
DESCRIPTION = (
    "Read MESH without validation, triangulate polygons, merge duplicate vertices, "
    "drop degenerate, duplicate and extra non-manifold faces, orient every component "
    "consistently (outward when closed), cut non-orientable strips and split "
    "non-manifold vertices; write the valid triangle mesh to OUT and print the "
    "count of every change."
)


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = options.command_parser(sub, NAME, run, HELP, DESCRIPTION)
    options.add_mesh_argument(p, "a mesh (PLY, OBJ, STL, OFF, VTK, VTP, NPZ)")
    options.add_output_option(p, "the repaired mesh", required=True)
    p.add_argument(
        "--tolerance",
        type=float,
        default=0.0,
        metavar="T",
        help="merge vertices closer than T (absolute units; default 0: exactly equal only)",
    )
    p.add_argument(
        "--drop-unreferenced",
        action="store_true",
        help="also drop vertices that are in no face (kept by default: they are valid)",
    )
    options.add_json_option(p)


def run(args: argparse.Namespace) -> int:
    ensure_vtk_formats(args.mesh)
    ensure_vtk_formats(args.output)
    check_write_format(args.output)  # a suffix that cannot be written: refused first
    polygons = read_polygons(args.mesh)
    try:
        result = repair_polygons(
            polygons, tolerance=args.tolerance, drop_unreferenced=args.drop_unreferenced
        )
    except MeshError as exc:  # name the file, as the readers do
        raise type(exc)(f"{Path(args.mesh).name}: {exc}", exc.problems) from None
    mesh = result.mesh()
    write_mesh(args.output, mesh)
    sizes = np.unique(polygons.face_sizes).tolist()
    report: dict[str, Any] = {
        "input": {
            "n_vertices": polygons.n_vertices,
            "n_faces": polygons.n_faces,
            "face_sizes": sizes,
        },
        "changes": result.report.as_dict(),
        "changed": result.report.changed,
        "tolerance": args.tolerance,
        "output": {
            "n_vertices": mesh.n_vertices,
            "n_faces": mesh.n_faces,
            "euler_characteristic": mesh.euler_characteristic,
            "components": mesh.n_components,
            "boundary_loops": mesh.n_boundary_loops,
            "is_closed": mesh.is_closed,
        },
        "output_file": str(args.output),
    }
    warn_problems(mesh, "repaired mesh: ")
    if args.json:
        emit_json(report)
        return 0
    out = report["output"]
    print(f"repaired        {args.mesh} -> {args.output}")
    print(
        f"input           {polygons.n_vertices} vertices, {polygons.n_faces} faces "
        f"(sizes {', '.join(map(str, sizes))})"
    )
    for name, phrase in ACTIONS.items():
        print(f"{report['changes'][name]:>14}  {name}: {phrase}")
    if not result.report.changed:
        print("nothing to repair: the mesh was already valid (written unchanged)")
    closed = "closed" if out["is_closed"] else counted(out["boundary_loops"], "boundary loops")
    print(
        f"output          {out['n_vertices']} vertices, {out['n_faces']} faces, "
        f"chi = {out['euler_characteristic']}, {counted(out['components'], 'components')}, {closed}"
    )
    print(f"wrote           {Path(args.output)}")
    return 0
