"""One self-contained HTML page of the primal and its dual, rotatable offline (vtk.js).

The scene is the Mesh & dual tab's (:mod:`app.scene.primal`, :mod:`app.scene.dual`): the
primal in light grey with its edges, the dual's faces in their Table 1 colours (Figs. 1,
4a–b) with the class legend and counts. It is put on an off-screen VTK render window and
serialized by trame-vtk's serializers into the "vtksz" state that vtk.js's
``OfflineLocalView`` reads; trame-vtk's ``static_viewer.html`` (vtk.js and its loader,
about 1 MB) then embeds it as base64, and a legend is added. No server, no network: the
page opens from a file in any browser with WebGL.

Why not ``pyvista.Plotter.export_html``: up to pyvista 0.48 it starts a trame server
(trame, wslink, aiohttp) to ask that same serializer for the state, and from 0.49 it is a
deprecated proxy to the separate ``trame-pyvista`` package. Calling the serializer
directly works over the whole pyvista range the project declares (pyvista is used only
to build the actors) and needs trame-vtk alone.

Above :data:`MAX_FACES` faces the page is refused with a message giving its estimated size:
the browser must decode every array from base64 text in memory (measured sizes:
``docs/benchmarks.md``).
"""

from __future__ import annotations

import html
import io
import json
import zipfile
from pathlib import Path

import pyvista as pv

from ...core.dual import DualMesh, dual_mesh
from ...core.io.files import atomic_write
from ...core.mesh import TriMesh
from ...core.table1 import CLASS_NAMES, CLASS_RANGES
from ..figures.render import _egl_window
from ..scene.dual import dual_polydata
from ..scene.palette import OUTLINE_ON_DARK, PAPER_PALETTE
from ..scene.primal import primal_polydata

VIEWS = ("mesh", "dual", "both")
MAX_FACES = 500_000
"""Largest primal face count a page is written for (about 56 MB for ``both``)."""
BYTES_PER_FACE = 110
"""Page bytes per primal face beyond the viewer, measured for ``both`` (11.2 MB at 92,864
faces, 1.5 MB at 5,804); an upper bound for one view. Used only in the refusal message."""
WINDOW = (1200, 700)
PRIMAL_COLOUR = "lightgray"
PRIMAL_EDGES = "#555555"


class WebPageError(ValueError):
    """A page that cannot be written as asked (an unknown view, a mesh too large)."""


def estimated_bytes(n_faces: int, view: str) -> int:
    return 1_050_000 + BYTES_PER_FACE * int(n_faces)


def _scene(mesh: TriMesh, dual: DualMesh, view: str) -> pv.Plotter:
    """The off-screen plotter holding the views (side by side for ``both``)."""
    shape = (1, 2) if view == "both" else (1, 1)
    with _egl_window():
        pl = pv.Plotter(off_screen=True, window_size=list(WINDOW), shape=shape, border=False)
    edges = mesh.n_faces <= 20_000  # the GUI's rule: denser edges would hide the surface
    index = 0
    if view in ("mesh", "both"):
        pl.subplot(0, 0)
        pl.set_background("white")
        pl.add_mesh(
            primal_polydata(mesh),
            color=PRIMAL_COLOUR,
            show_edges=edges,
            edge_color=PRIMAL_EDGES,
            smooth_shading=False,
            show_scalar_bar=False,
        )
        pl.reset_camera()
        index = 1
    if view in ("dual", "both"):
        pl.subplot(0, index if view == "both" else 0)
        pl.set_background("white")
        pl.add_mesh(
            dual_polydata(dual, PAPER_PALETTE, corners=True),
            scalars="rgb",
            rgb=True,
            show_edges=edges,
            edge_color=OUTLINE_ON_DARK,
            line_width=2,
            point_size=9,
            show_scalar_bar=False,
        )
        pl.reset_camera()
    if view == "both":
        pl.link_views()
    pl.render()
    return pl


def _state(pl: pv.Plotter) -> bytes:
    """The vtksz archive (index.json: the scene and its arrays) of ``pl``'s window."""
    from trame_vtk.modules.vtk.serializers import (
        SynchronizationContext,
        extract_array_hash,
        initialize_serializers,
        serialize,
    )
    from vtkmodules.vtkWebCore import vtkWebApplication

    initialize_serializers()
    context = SynchronizationContext()
    window = pl.ren_win
    app = vtkWebApplication()
    window_id = app.GetObjectIdMap().GetGlobalId(window)
    context.set_ignore_last_dependencies(True)
    scene = serialize(None, window, window_id, context, 1)
    camera = pl.renderers[0].GetActiveCamera()
    scene["extra"] = {"vtkRefId": str(window_id), "centerOfRotation": camera.GetFocalPoint()}
    hashes = {
        entry["hash"]: dict(**entry, content=context.get_cached_data_array(entry["hash"]))
        for entry in extract_array_hash(scene)
    }
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        archive.writestr(
            "index.json",
            json.dumps({"hashes": hashes, "scene": scene}),
            compress_type=zipfile.ZIP_DEFLATED,
        )
    return buffer.getvalue()


def legend(mesh: TriMesh, dual: DualMesh, view: str, title: str) -> str:
    """The page's overlay: the title, what each view is, and Table 1's classes with counts."""
    counts = dual.class_counts
    rows = "".join(
        f'<div><span style="display:inline-block;width:1.1em;height:1.1em;'
        f'vertical-align:middle;border:1px solid #888;background:{PAPER_PALETTE[name]}">'
        f"</span> {name}: {html.escape(CLASS_RANGES[name])} "
        f"<b>{counts.get(name, 0)}</b></div>"
        for name in CLASS_NAMES
    )
    views = {
        "mesh": "the mesh M = (P, F)",
        "dual": "the dual M′ = (B, G), faces by Table 1 class of their primal vertex",
        "both": "left: the mesh M = (P, F); right: its dual M′ = (B, G) by Table 1 class",
    }[view]
    table = rows if view != "mesh" else ""
    return (
        '<div id="mesh-duality-legend" style="position:fixed;top:8px;left:8px;z-index:1000;'
        "font:14px sans-serif;color:#111;background:rgba(255,255,255,.85);padding:6px 9px;"
        'border:1px solid #bbb;border-radius:4px;pointer-events:none">'
        f"<div><b>{html.escape(title)}</b>: {mesh.n_vertices} vertices, {mesh.n_faces} "
        f"faces</div><div>{views}</div>{table}"
        '<div style="color:#555">drag: rotate · wheel: zoom · shift-drag: pan</div></div>\n'
    )


def page_html(mesh: TriMesh, view: str = "both", title: str = "mesh") -> str:
    """The whole page as text (see the module docstring)."""
    if view not in VIEWS:
        raise WebPageError(f"unknown view {view!r}: use one of {', '.join(VIEWS)}")
    if mesh.n_faces > MAX_FACES:
        raise WebPageError(
            f"{mesh.n_faces} faces is above the web page's limit of {MAX_FACES} (the page "
            f"would be about {estimated_bytes(mesh.n_faces, view) / 1e6:.0f} MB, decoded in "
            "the browser's memory); decimate the mesh first"
        )
    from trame_vtk.tools.vtksz2html import write_html

    dual = dual_mesh(mesh)
    pl = _scene(mesh, dual, view)
    try:
        data = _state(pl)
    finally:
        pl.close()
    out = io.StringIO()
    write_html(data, out)
    text = out.getvalue()
    head = (
        f"<title>{html.escape(title)}: mesh and dual (mesh-duality)</title>\n"
        "<style>html, body { overflow: hidden; }</style>"
    )
    text = text.replace("<head>", "<head>\n" + head, 1) if "<head>" in text else head + text
    # the viewer empties its container (the body) when it loads the scene: the legend is
    # added to the document's root element instead, above the canvas
    overlay = (
        "<script>\ndocument.documentElement.insertAdjacentHTML('beforeend', "
        f"{json.dumps(legend(mesh, dual, view, title))});\n</script>\n"
    )
    cut = text.rfind("</html>")
    return text[:cut] + overlay + text[cut:] if cut >= 0 else text + overlay


def write_page(
    mesh: TriMesh, path: str | Path, view: str = "both", title: str | None = None
) -> Path:
    """Write :func:`page_html` to ``path`` atomically; returns ``path``."""
    path = Path(path)
    text = page_html(mesh, view, title or path.stem)
    atomic_write(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))
    return path
