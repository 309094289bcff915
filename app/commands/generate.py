"""``mesh-duality generate``: meshes with known answers, and 10^6+ faces from a real mesh.

Subdivision alone leaves no edge whose two ends have odd valence (new vertices have
valence 6, old ones are never adjacent), so the paper's seed of eq. (4) disappears;
``--flip`` then flips a small fraction of random edges to bring odd–odd edges back.

    mesh-duality generate assets/cow.off --subdivide 4 --flip 0.01 -o cow-1.5M.npz
    mesh-duality generate icosphere:5 --subdivide 2 -o sphere-327k.npz
    mesh-duality generate torus:30x12 --jitter 0.1 -o torus.ply
"""

from __future__ import annotations

import argparse

from ...core import generators
from ...core.io import check_write_format, write_mesh
from ...core.mesh import TriMesh
from ..loading import ensure_vtk_formats, load_mesh
from . import options
from .info import mesh_info
from .output import emit_json

NAME = "generate"
HELP = "make a test mesh, or a big one from a real mesh (subdivide, flip, jitter)"


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = options.command_parser(sub, NAME, run, HELP, __doc__, keep_line_breaks=True)
    options.add_mesh_argument(
        p,
        f"a mesh file, or one of: {options.GENERATOR_SPECS}",
        dest="source",
        metavar="SOURCE",
    )
    p.add_argument("--subdivide", type=int, default=0, metavar="N", help="midpoint levels (×4^N)")
    p.add_argument("--flip", type=float, default=0.0, metavar="F", help="fraction of edges flipped")
    p.add_argument("--jitter", type=float, default=0.0, metavar="S", help="noise × mean edge")
    p.add_argument("--seed", type=int, default=0, help="seed of --flip and --jitter")
    options.add_output_option(
        p, "the mesh file to write (its suffix names the format)", required=True
    )
    options.add_json_option(p)


def source_mesh(source: str) -> TriMesh:
    """The mesh of a generator spec (:data:`core.generators.SPECS`) or of a mesh file."""
    if generators.is_spec(source):
        return generators.mesh_from_spec(source)
    return load_mesh(source)


def run(args: argparse.Namespace) -> int:
    ensure_vtk_formats(args.output)
    check_write_format(args.output)  # a bad suffix is refused before the work
    generators.check_spec_size(args.source, args.subdivide)
    mesh = source_mesh(args.source)
    mesh = generators.subdivide(mesh, args.subdivide)
    if args.flip:
        mesh = generators.random_edge_flips(mesh, args.flip, seed=args.seed)
    if args.jitter:
        mesh = generators.jitter(mesh, args.jitter, seed=args.seed)
    write_mesh(args.output, mesh)
    facts = mesh_info(mesh)
    if args.json:
        emit_json({**facts, "output": args.output})
    else:
        print(
            f"wrote {args.output}: {mesh.n_vertices} vertices, {mesh.n_faces} faces, "
            f"χ = {mesh.euler_characteristic}, genus {mesh.genus}"
        )
    return 0
