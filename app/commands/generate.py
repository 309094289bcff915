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

from app.commands.info import mesh_info
from app.commands.output import emit_json
from app.loading import ensure_vtk_formats, load_mesh
from core import generators
from core.errors import ParameterError
from core.io import check_write_format, write_mesh
from core.mesh import TriMesh

NAME = "generate"

SPECS = {
    "icosahedron": lambda: generators.icosahedron(),
    "octahedron": lambda: generators.octahedron(),
    "icosphere": lambda level="2": generators.icosphere(int(level)),
    "octasphere": lambda level="1": generators.subdivided_octahedron(int(level)),
    "torus": lambda size="24x12": generators.uv_torus(*map(int, size.split("x"))),
    "grid": lambda size="10x10", pattern="regular": generators.grid(
        *map(int, size.split("x")), pattern=pattern
    ),
}


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        NAME,
        help="make a test mesh, or a big one from a real mesh (subdivide, flip, jitter)",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "source",
        metavar="SOURCE",
        help="a mesh file, or one of: icosahedron, octahedron, icosphere:LEVEL, "
        "octasphere:LEVEL, torus:NxM, grid:NxM[:regular|alternating|union-jack]",
    )
    p.add_argument("--subdivide", type=int, default=0, metavar="N", help="midpoint levels (×4^N)")
    p.add_argument("--flip", type=float, default=0.0, metavar="F", help="fraction of edges flipped")
    p.add_argument("--jitter", type=float, default=0.0, metavar="S", help="noise × mean edge")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("-o", "--output", required=True, metavar="OUT")
    p.add_argument("--json", action="store_true")
    p.set_defaults(run=run)


SPEC_FACES = {
    "icosahedron": lambda: 20,
    "octahedron": lambda: 8,
    "icosphere": lambda level="2": (20, int(level)),
    "octasphere": lambda level="1": (8, int(level)),
    "torus": lambda size="24x12": 2 * _product(size),
    "grid": lambda size="10x10", pattern="regular": 2 * _product(size),
}
"""Faces of every spec, from its parameters alone: a count, or (base faces, levels)."""


def _product(size: str) -> int:
    n, m = map(int, size.split("x"))
    return n * m


def check_spec_size(source: str, subdivide: int = 0) -> None:
    """Refuse a spec (with ``--subdivide``) beyond ``generators.MAX_FACES`` before building
    anything; files are checked by ``generators.subdivide`` once read."""
    name, *params = source.split(":")
    if name not in SPEC_FACES:
        return
    try:
        count = SPEC_FACES[name](*params)
    except (TypeError, ValueError):
        return  # the spec itself is malformed: source_mesh says how
    base, levels = count if isinstance(count, tuple) else (count, 0)
    if levels < 0 or subdivide < 0:
        return  # the generator names the negative level
    what = source if not subdivide else f"{source} with --subdivide {subdivide}"
    generators.check_subdivided_face_count(base, levels + subdivide, what)


def source_mesh(source: str) -> TriMesh:
    name, *params = source.split(":")
    if name in SPECS:
        check_spec_size(source)
        try:
            return SPECS[name](*params)
        except (TypeError, ValueError) as exc:
            raise ParameterError(f"cannot make {source!r}: {exc}") from None
    return load_mesh(source)


def run(args: argparse.Namespace) -> int:
    ensure_vtk_formats(args.output)
    check_write_format(args.output)  # a bad suffix is refused before the work
    check_spec_size(args.source, args.subdivide)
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
