"""Reading meshes in the app: core.io plus the VTK formats only the app may touch."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from ..core.dual import DualMesh, dual_mesh
from ..core.errors import (
    DegenerateFaceError,
    DuplicateFaceError,
    InconsistentOrientationError,
    MeshFileError,
    NonManifoldEdgeError,
    NonManifoldVertexError,
    NonTriangleFaceError,
    ParameterError,
)
from ..core.io import read_mesh
from ..core.io.dual import is_dual_file
from ..core.mesh import TriMesh
from .sizes import LARGE_MESH_FACES, window_face_limit

VTK_SUFFIXES = (".vtk", ".vtp")
REPAIR_DOES = {
    NonTriangleFaceError: "splits the polygons into triangles",
    InconsistentOrientationError: "orients the faces (a non-orientable surface is cut open)",
    NonManifoldVertexError: "splits the non-manifold vertices",
    NonManifoldEdgeError: "drops the faces beyond two on an edge",
    DuplicateFaceError: "drops the repeated faces",
    DegenerateFaceError: "drops the faces that repeat a vertex",
}
"""The load failures ``mesh-duality repair`` fixes, and what it does about each (for the
command line's pointer to it)."""
REPAIRABLE = tuple(REPAIR_DOES)
"""Those failures: the command line points to ``repair``, the GUI offers it (Repair…)."""


def ensure_vtk_formats(path: str | Path) -> None:
    """Register the VTK readers with core.io when ``path`` needs them (imports VTK lazily)."""
    if Path(path).suffix.lower() in VTK_SUFFIXES:
        from . import meshio_vtk  # noqa: F401  (registers .vtk and .vtp with core.io)


def load_mesh(path: str | Path) -> TriMesh:
    """Read and validate a triangle mesh from any supported file, or make one from a
    generator spec such as ``icosphere:2`` when no such file exists (core errors propagate;
    a mesh that ``mesh-duality repair`` fixes, such as a polygon mesh, is refused with a
    pointer to it, a dual file written by this program with one to ``reconstruct
    --from-dual``)."""
    text = str(path)
    if not Path(text).exists():
        from ..core import generators

        if generators.is_spec(text):
            return generators.mesh_from_spec(text)
        if not Path(text).suffix:  # "cube", "foo:3": neither a file nor a generator
            raise MeshFileError(
                f"{text}: no such file, and no generator of that name "
                f"(generators: {generators.spec_forms()})"
            )
    ensure_vtk_formats(path)
    if is_dual_file(path):  # (its faces are polygons, or triangles where valences are 3)
        raise MeshFileError(
            f"{text}: a dual mesh (as `mesh-duality dual -o` writes it), not a triangle mesh; "
            f"`mesh-duality reconstruct --from-dual {text}` rebuilds the mesh from it"
        )
    try:
        return read_mesh(path)
    except REPAIRABLE as exc:
        does = next(v for k, v in REPAIR_DOES.items() if isinstance(exc, k))
        message = (
            f"{without_library_hints(str(exc))}; `mesh-duality repair {text} -o OUT.ply` {does}"
        )
        raise type(exc)(message, exc.problems) from None


def generator_spec(path: str | Path) -> str | None:
    """``path`` as a generator spec (``icosphere:6``) when it names a generator and no file
    (as :func:`load_mesh` reads it), else None."""
    from ..core.generators import is_spec

    text = str(path)
    return text if is_spec(text) and not Path(text).exists() else None


def check_window_size(path: str | Path) -> int | None:
    """The faces of the generator spec ``path`` (None for a file or a malformed spec);
    :class:`~core.errors.ParameterError` naming the limit when they are more than
    :func:`app.sizes.window_face_limit` (the window refuses such a spec before building
    anything)."""
    from ..core.generators import spec_faces

    spec = generator_spec(path)
    faces = spec_faces(spec) if spec is not None else None
    limit = window_face_limit()
    if faces is not None and faces > limit:
        raise ParameterError(
            f"{spec} would have {faces:,} faces, more than the limit of {limit:,} for a "
            "generated mesh in the window (a quarter of this machine's memory); "
            "`mesh-duality generate` writes larger ones to a file"
        )
    return faces


def without_library_hints(message: str) -> str:
    """``message`` without its clauses (``; …``) that point a library user to a function
    (``core.io.read_polygons``): the app's users get the command or the button instead."""
    kept = [c for c in message.split("; ") if "core.io." not in c]
    return "; ".join(kept) if kept else message


def prepare_mesh(
    path: str | Path, progress: Callable[[float], None] = lambda _: None
) -> tuple[TriMesh, DualMesh]:
    """Read and validate ``path``, build its relations and its dual: everything a newly
    opened mesh needs before it is shown, for a worker thread (no Qt, no VTK).

    ``progress(fraction)`` is called between the stages (read and validate, relations,
    dual); it may raise to stop the work there (the GUI's Cancel)."""
    mesh = prepare_primal(path, progress)
    return mesh, prepare_dual(mesh, progress)


def prepare_primal(path: str | Path, progress: Callable[[float], None] = lambda _: None) -> TriMesh:
    """The first part of :func:`prepare_mesh`: the mesh read, validated, with relations."""
    progress(0.0)
    mesh = load_mesh(path)
    progress(0.6)
    _ = (mesh.n_boundary_loops, mesh.genus, mesh.vertex_valence)  # relations (status bar)
    if mesh.is_closed:
        _ = mesh.component_volumes  # which faces the views may cull (app.gui.back_faces)
    progress(0.8)
    return mesh


def prepare_dual(mesh: TriMesh, progress: Callable[[float], None] = lambda _: None) -> DualMesh:
    """The second part of :func:`prepare_mesh`: the dual and what the first tab draws."""
    dual = dual_mesh(mesh)
    progress(0.95)
    # what the first tab draws, so the GUI thread only wraps arrays: the dual graph, and
    # the face normals and barycenters of the normals overlay; above LARGE_MESH_FACES
    # the window opens with those off (0.8 s at 1.5·10⁶ faces), built when switched on
    if mesh.n_faces <= LARGE_MESH_FACES:
        _ = (dual.dual_edges, mesh.face_normals, mesh.face_barycenters, mesh.mean_edge_length)
    _ = dual.valence_classes  # the dual view's colours (and its faces' sizes, the legend)
    _ = (mesh.zero_area_faces, mesh.bounding_box_diagonal)  # the information panel
    progress(1.0)
    return dual
