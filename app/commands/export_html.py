"""``mesh-duality export-html MESH -o OUT.html [--view mesh|dual|both]``: one self-contained
web page of the mesh and its dual, rotatable in any current browser, offline.

The dual's faces are coloured by Table 1 with its legend and counts (Figs. 1, 4a–b), as the
Mesh & dual tab shows them; vtk.js and the data are embedded in the file (about 1 MB for
vtk.js, then roughly 130 bytes a face for --view both). Meshes above 500,000 faces are
refused with the page's estimated size.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

from ...core.errors import ParameterError
from ..loading import load_mesh
from . import options
from .output import emit_json

NAME = "export-html"
HELP = "write one self-contained HTML page (vtk.js) of the mesh and its dual, offline"
DESCRIPTION = __doc__.split("\n\n", 1)[1] if __doc__ else ""


def add_parser(sub: argparse._SubParsersAction) -> None:
    from ..share.web_page import VIEWS

    p = options.command_parser(sub, NAME, run, HELP, DESCRIPTION)
    options.add_mesh_argument(p)
    options.add_output_option(p, "the page (.html)", required=True)
    p.add_argument(
        "--view",
        choices=VIEWS,
        default="both",
        help="the mesh, its dual, or both side by side (both)",
    )
    options.add_json_option(p)


def run(args: argparse.Namespace) -> int:
    from ..share import web_page

    if Path(args.output).suffix.lower() not in (".html", ".htm"):
        raise ParameterError(f"-o must end in .html, got {args.output!r}")
    mesh = load_mesh(args.mesh)
    start = time.perf_counter()
    try:
        web_page.write_page(mesh, args.output, args.view, Path(str(args.mesh)).stem)
    except web_page.WebPageError as exc:
        raise ParameterError(str(exc)) from None
    seconds = time.perf_counter() - start
    size = os.path.getsize(args.output)
    if args.json:
        emit_json(
            {
                "output": args.output,
                "view": args.view,
                "faces": mesh.n_faces,
                "bytes": size,
                "seconds": round(seconds, 3),
            }
        )
    else:
        print(f"wrote {args.output}: {size / 1e6:.1f} MB ({args.view}) in {seconds:.1f} s")
    return 0
