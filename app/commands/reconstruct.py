"""``mesh-duality reconstruct``: rebuild a mesh from its dual alone (Sec. 4.2, eqs. 3, 4, 6)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

import numpy as np

from ...core.dual import DualMesh, dual_mesh
from ...core.errors import ParameterError
from ...core.io import check_write_format, write_mesh
from ...core.io.dual import DUAL_SUFFIXES, is_dual_file, load_dual
from ...core.mesh import TriMesh
from ...core.metrics import vertex_errors
from ...core.reconstruction.corner_order import match_corner_order
from ...core.reconstruction.methods import METHODS, Reconstruction, dual_topology, reconstruct
from ...core.reconstruction.null_space import component_kernels
from ...core.topology import Topology
from ..loading import ensure_vtk_formats, load_mesh
from . import options
from .output import emit_json

NAME = "reconstruct"
HELP = "rebuild a mesh from its dual alone and say whether it worked"
DESCRIPTION = (
    "Rebuild (P, F) from a dual (B, G). Given a primal mesh, its dual is built first "
    "and the result compared with the input. A dual file written by 'dual -o' is "
    "recognised and read as a dual; --from-dual says so for a file that is not "
    "recognised (a dual cannot always be told from a primal by its shape)."
)


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = options.command_parser(sub, NAME, run, HELP, DESCRIPTION)
    options.add_mesh_argument(p, help=None, dest="input", metavar="DUAL_OR_MESH")
    p.add_argument(
        "--from-dual",
        action="store_true",
        help=f"the input is a dual file written by 'dual -o' ({', '.join(DUAL_SUFFIXES)})",
    )
    p.add_argument(
        "--method",
        choices=METHODS,
        default="auto",
        help="paper: eqs. (3)-(4) as written; stable: seeds at every odd-odd edge plus a "
        "polish; least-squares: eq. (6) with sparse solvers; auto (default): stable where "
        "seeds exist, else least-squares",
    )
    p.add_argument(
        "--seed-edge", nargs=2, type=int, metavar=("V", "W"), help="seed edge for eq. (4)"
    )
    options.add_output_option(p, "write the reconstructed mesh")
    options.add_json_option(p)


def _check_seed_edge(seed_edge: list[int] | None, n_vertices: int) -> None:
    """Refuse a ``--seed-edge`` naming a vertex the mesh does not have, before any work."""
    for v in seed_edge or ():
        if not 0 <= v < n_vertices:
            raise ParameterError(
                f"--seed-edge: vertex {v} is out of range "
                f"(the mesh has vertices 0..{n_vertices - 1})"
            )


def run(args: argparse.Namespace) -> int:
    if args.output:  # a suffix that cannot be written is refused before the work
        ensure_vtk_formats(args.output)
        check_write_format(args.output)
    reference = None
    if Path(args.input).suffix.lower() == ".vtp":
        from .. import dual_vtp  # noqa: F401  (registers .vtp duals)
    if args.from_dual or is_dual_file(args.input):  # a dual file is read as one, flag or not
        dual = load_dual(args.input)
    else:
        reference = load_mesh(args.input)
        dual = dual_mesh(reference)
        # the reference's relations are not read again: freed before the dual's are built
        reference = reference.without_relations()
    _check_seed_edge(args.seed_edge, dual.n_primal_vertices)
    result, faces, report = reconstruct_report(dual, args.method, args.seed_edge, reference)
    refused = None
    if args.output:
        referenced = np.bincount(result.faces.ravel(), minlength=result.points.shape[0]) > 0
        undetermined = int(np.count_nonzero(~result.determined[referenced]))
        if undetermined:
            refused = (
                f"not writing {args.output}: the method left {undetermined} vertices "
                "undetermined (see the report)"
            )
        elif not result.reconstructed:  # e.g. least squares' answer in a kernel of N_FV
            refused = (
                f"not writing {args.output}: not reconstructed ({result.reason}; see the report)"
            )
        else:
            _write_result(args.output, result, faces, reference)
            report["output"] = args.output
    if args.json:
        emit_json(report)
    else:
        _print(report)
    if refused is not None:  # the file asked for was not made: a script must not go on
        from ..cli import EXIT_REFUSED

        print(f"error: {refused}", file=sys.stderr)
        return EXIT_REFUSED
    return 0


def reconstruct_report(
    dual: DualMesh, method: str, seed_edge=None, reference: TriMesh | None = None
) -> tuple[Reconstruction, np.ndarray, dict[str, Any]]:
    """Reconstruct ``dual`` by ``method``: the result, its faces (in ``reference``'s corner
    order when there is one) and the JSON of ``reconstruct --json`` (without ``output``).
    One implementation for the command and ``mesh-duality study`` (:mod:`app.study`)."""
    result = reconstruct(dual, method, seed_edge=seed_edge)
    report = reconstruction_report(result, reference)
    report.update(component_report(result, dual_topology(dual), reference))
    faces = result.faces
    if reference is not None:
        faces, corners = corner_report(result.faces, reference.faces)
        report.update(corners)
    else:  # the dual alone: corners stay as G's fans give them
        report.update(dict.fromkeys(CORNER_KEYS), corner_order="dual")
    return result, faces, report


def reconstruction_report(result: Reconstruction, reference=None) -> dict[str, Any]:
    """The JSON of ``reconstruct``; errors against ``reference`` when there is one."""
    max_error = relative_error = error_vertices = None
    determined = result.determined.any()
    if reference is not None and determined:
        err = vertex_errors(result.points, reference.points)
        referenced = np.bincount(reference.faces.ravel(), minlength=reference.n_vertices) > 0
        err = err[referenced & result.determined]
        error_vertices = int(err.shape[0])
        max_error = float(err.max(initial=0.0)) if np.isfinite(err).all() else float("inf")
        relative_error = max_error / max(reference.bounding_box_diagonal, np.finfo(float).tiny)
    seed = result.seed_edges[0].tolist() if result.seed_edges.shape[0] else None
    return {
        "method": result.method,
        "reconstructed": result.reconstructed,
        "reason": result.reason,
        "seed_edge": seed,
        "n_seeds": int(result.seed_edges.shape[0]),
        "steps": result.steps,
        "max_bfs_depth": int(result.face_depth.max(initial=-1)) if result.steps else None,
        "kernel_dim": result.kernel.dimension,
        "residual": result.residual if determined else None,
        "relative_residual": result.relative_residual if determined else None,
        "max_error": max_error,
        "relative_error": relative_error,
        "error_vertices": error_vertices,
        "seconds": result.seconds,
    }


def component_report(result: Reconstruction, topology: Topology, reference=None) -> dict[str, Any]:
    """Kernel dimension and verdict per face-connected component (PAPER-NOTES errata).

    ``determined`` says whether the dual fixes the component (kernel 0, whatever the
    method); ``vertices_assigned`` whether the method gave every vertex of it a position
    (with a non-zero kernel, one member of the family); ``max_error`` is measured against
    ``reference`` when there is one.
    """
    entries = component_kernels(topology, result.kernel)
    labels = topology.face_components
    n_c = topology.n_components
    open_faces = ~np.all(result.determined[topology.faces], axis=1)
    unassigned = np.bincount(labels[open_faces], minlength=n_c)
    errors = None
    if reference is not None:
        err = vertex_errors(result.points, reference.points)
        corner_error = np.where(result.determined[topology.faces], err[topology.faces], 0.0)
        errors = np.zeros(n_c)
        np.maximum.at(errors, labels, corner_error.max(axis=1))
    components = []
    for entry in entries:
        fields = entry.as_dict()
        assigned = bool(unassigned[entry.component] == 0)
        fields["vertices_assigned"] = assigned
        fields["max_error"] = (
            float(errors[entry.component]) if errors is not None and assigned else None
        )
        components.append(fields)
    return {
        "n_components": len(entries),
        "n_determined_components": sum(e.determined for e in entries),
        "kernel_dim_per_component": [e.kernel_dim for e in entries],
        "components": components,
    }


CORNER_KEYS = ("faces_match_input", "faces_differing", "faces_rotated", "faces_rotated_back")


def corner_report(faces: np.ndarray, reference: np.ndarray) -> tuple[np.ndarray, dict[str, Any]]:
    """The recovered faces in the input's corner order, and how many had to be rotated.

    The dual does not store which corner of a face came first (see
    :mod:`core.reconstruction.corner_order`),
    so recovered faces may start at another corner than the input's; they are the same
    oriented triangles and are rotated back.
    """
    rotated, shifts = match_corner_order(faces, reference)
    n_rotated = int(np.count_nonzero(shifts > 0))
    return rotated, {
        "faces_match_input": bool(np.all(shifts >= 0)),
        "faces_differing": int(np.count_nonzero(shifts < 0)),
        "faces_rotated": n_rotated,
        "faces_rotated_back": n_rotated,
        "corner_order": "input",
    }


def _write_result(path: str, result: Reconstruction, faces: np.ndarray, reference) -> None:
    point_data = {"vertex_bfs_depth": result.vertex_depth}
    if reference is not None:
        point_data["error"] = vertex_errors(result.points, reference.points)
    face_data = {"face_bfs_depth": result.face_depth}
    if Path(path).suffix.lower() in (".obj", ".off", ".stl"):
        write_mesh(path, result.points, faces)
    else:
        write_mesh(path, result.points, faces, point_data=point_data, face_data=face_data)


def _print(report: dict[str, Any]) -> None:
    verdict = "reconstructed" if report["reconstructed"] else "NOT reconstructed"
    print(f"method          {report['method']}")
    print(f"verdict         {verdict}" + (f": {report['reason']}" if report["reason"] else ""))
    if report["seed_edge"] is not None:
        print(f"seed edge       {report['seed_edge']} ({report['n_seeds']} seeds)")
    if report["steps"] is not None:
        print(f"steps           {report['steps']} faces, BFS depth {report['max_bfs_depth']}")
    _print_components(report)
    if report["residual"] is not None:
        print(
            f"residual        {report['residual']:.3e} (max |N_FV P - B|, "
            f"{report['relative_residual']:.2e} of the diagonal)"
        )
    if report["max_error"] is not None:
        over = ""
        if not report["reconstructed"]:  # the vertices it did not determine have no error
            over = f"; over the {report['error_vertices']} vertices it determined"
        print(
            f"error           {report['max_error']:.3e} "
            f"({report['relative_error']:.2e} of the diagonal{over})"
        )
    if report["corner_order"] == "dual":
        print("corners         as G's fans give them (a dual does not store first corners)")
    else:
        n_faces = sum(c["n_faces"] for c in report["components"])
        print(
            f"corners         {report['faces_rotated']} of {n_faces} faces came back starting at "
            "another corner (the dual does not store the first one); rotated back to the "
            "input's corner order"
        )
        if not report["faces_match_input"]:
            print(
                f"                {report['faces_differing']} faces differ from the input's "
                "beyond a rotation"
            )
    print(f"seconds         {report['seconds']:.3f}")
    if "output" in report:
        print(f"saved           {report['output']}")


LISTED_COMPONENTS = 10
"""Text output lists at most this many components (not determined first, largest first);
JSON has all."""


def _print_components(report: dict[str, Any]) -> None:
    components = report["components"]
    if len(components) == 1:
        c = components[0]
        verdict = "determined" if c["determined"] else "NOT determined"
        print(f"kernel of N_FV  dimension {report['kernel_dim']} per coordinate: {verdict}")
        print(f"                ({c['why']})")
        return
    dims = np.bincount(report["kernel_dim_per_component"], minlength=3)
    split = ", ".join(f"{dims[d]} × {d}" for d in (2, 1, 0) if dims[d])
    print(
        f"kernel of N_FV  dimension {report['kernel_dim']} per coordinate, summed over "
        f"{len(components)} face-connected components ({split})"
    )
    print(
        f"components      {report['n_determined_components']} determined by the dual, "
        f"{len(components) - report['n_determined_components']} not"
    )
    ordered = sorted(components, key=lambda c: (c["determined"], -c["n_faces"], c["component"]))
    for c in ordered[:LISTED_COMPONENTS]:
        verdict = "determined" if c["determined"] else "NOT determined"
        if not c["vertices_assigned"]:
            verdict += " (not reached by this method)"
        error = "" if c["max_error"] is None else f", error {c['max_error']:.1e}"
        print(
            f"  component {c['component']}: {c['n_faces']} faces, {c['n_vertices']} vertices, "
            f"kernel {c['kernel_dim']}{error}, {verdict}: {c['why']}"
        )
    if len(ordered) > LISTED_COMPONENTS:
        print(f"  … {len(ordered) - LISTED_COMPONENTS} more components (all in --json)")
