"""Reading and writing triangle and polygon meshes: PLY, OBJ, STL, OFF, NPZ (+ app formats).

This package is the front door: :func:`read_mesh`, :func:`read_polygons`, :func:`read_fields`,
:func:`write_mesh`, :func:`write_polygons` choose a format by the file suffix from a registry
that other formats (the app's ``.vtk``/``.vtp``) join with :func:`register_format`. Each
built-in format lives in its own module, whose docstring says which library reads it and why
(chosen after running meshio, plyfile, trimesh and tinyobjloader on tricky files):

* :mod:`core.io.ply` — plyfile; :mod:`core.io.obj` — tinyobjloader + exact numpy
  coordinates; :mod:`core.io.stl` — meshio; :mod:`core.io.off` — numpy/plyfile;
  :mod:`core.io.npz` — numpy;
* :mod:`core.io.dual` — dual meshes as files (``save_dual``/``load_dual``);
* :mod:`core.io.files` — atomic writes and the header-size guards every reader uses: the
  element counts a header claims (PLY, OFF, binary STL, NPZ) are checked against the file
  size, so a corrupt header claiming 10⁹ faces is refused without allocating for them;
* :mod:`core.io.polygons` — :class:`PolygonMesh`, what every reader returns.

Every write goes to a temporary file in the target's directory, is fsynced and then renamed
over the target with :func:`os.replace`.
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import stat
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..coerce import as_mesh
from ..errors import (
    DegenerateFaceError,
    DependencyError,
    DuplicateFaceError,
    MeshError,
    MeshFileError,
    NonManifoldEdgeError,
    NonManifoldVertexError,
    NonTriangleFaceError,
    ParameterError,
)
from ..mesh import TriMesh
from . import npz as _npz
from . import obj as _obj
from . import off as _off
from . import ply as _ply
from . import stl as _stl
from .files import atomic_write, write_error
from .polygons import Loaded, PolygonMesh

if TYPE_CHECKING:
    from numpy.typing import ArrayLike

    from ..coerce import MeshLike

    SUPPORTED_READ: tuple[str, ...]
    SUPPORTED_WRITE: tuple[str, ...]

__all__ = [
    "SUPPORTED_READ",
    "SUPPORTED_WRITE",
    "PolygonMesh",
    "atomic_write",
    "check_write_format",
    "read_fields",
    "read_mesh",
    "read_polygons",
    "register_format",
    "write_error",
    "write_mesh",
    "write_polygons",
]

PathLike = str | os.PathLike[str]
Fields = Mapping[str, Any]

_APP_FORMATS = {".vtk": "VTK legacy", ".vtp": "VTK XML PolyData"}
"""Formats the app registers (core itself must not touch VTK)."""

_FIELD_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


# ============================================================================ registry

Reader = Callable[[Path], Any]
"""``reader(path) -> PolygonMesh | (PolygonMesh, point_data, face_data)``."""
Writer = Callable[[Path, PolygonMesh, dict, dict], None]
"""``writer(path, polygons, point_data, face_data)``; ``path`` is the temporary file."""


@dataclass(frozen=True)
class _Format:
    suffix: str
    name: str
    read: Callable[[Path], Loaded] | None
    write: Callable[..., None] | None
    fields: bool = True
    lines: bool = True
    triangles_only: bool = False
    builtin: bool = True
    merge_note: str = ""
    """Appended to a topology error of a file read in this format (STL merges corners)."""


_FORMATS: dict[str, _Format] = {}


def register_format(
    suffix: str,
    reader: Reader | None = None,
    writer: Writer | None = None,
    *,
    name: str | None = None,
    override: bool = False,
) -> None:
    """Plug a file format into :func:`read_mesh`/:func:`write_mesh` and friends.

    ``reader(path)`` returns a :class:`PolygonMesh`, or ``(PolygonMesh, point_data,
    face_data)``; ``writer(path, polygons, point_data, face_data)`` writes one (to the
    temporary file of the atomic write; fields are dicts of validated arrays). Either may be
    ``None``. Registering a suffix again replaces it; a built-in suffix needs ``override``.
    Raising :class:`core.errors.MeshError` (or anything else) inside them is reported as an
    error naming the file.
    """
    key = suffix.lower() if suffix.startswith(".") else "." + suffix.lower()
    if key == "." or not re.fullmatch(r"\.[a-z0-9_]+", key):
        raise ParameterError(f"invalid file suffix {suffix!r}")
    old = _FORMATS.get(key)
    if old is not None and old.builtin and not override:
        raise ParameterError(f"{key} is a built-in format; pass override=True to replace it")
    if reader is None and writer is None:
        raise ParameterError(f"register_format({key!r}) needs a reader or a writer")
    label = name or _APP_FORMATS.get(key) or key[1:].upper()

    def read(path: Path) -> Loaded:
        assert reader is not None
        result = reader(path)
        if isinstance(result, PolygonMesh):
            return Loaded(result, {}, {})
        poly, point_data, face_data = result
        return Loaded(poly, dict(point_data or {}), dict(face_data or {}))

    _FORMATS[key] = _Format(
        key,
        label,
        read if reader is not None else None,
        writer,
        builtin=False,
    )


def __getattr__(name: str) -> tuple[str, ...]:
    # SUPPORTED_READ / SUPPORTED_WRITE follow register_format.
    if name == "SUPPORTED_READ":
        return tuple(s for s, f in _FORMATS.items() if f.read is not None)
    if name == "SUPPORTED_WRITE":
        return tuple(s for s, f in _FORMATS.items() if f.write is not None)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _format_for(path: Path, action: str) -> _Format:
    suffix = path.suffix.lower()
    fmt = _FORMATS.get(suffix)
    if fmt is not None and (fmt.read if action == "read" else fmt.write) is not None:
        return fmt
    if suffix in _APP_FORMATS:
        raise MeshFileError(
            f"{path.name}: {suffix} ({_APP_FORMATS[suffix]}) files need the app package: "
            "import app.meshio_vtk to register the VTK formats (core does not use VTK)"
        )
    supported = __getattr__("SUPPORTED_READ" if action == "read" else "SUPPORTED_WRITE")
    supported += tuple(s for s in _APP_FORMATS if s not in supported)  # (with the app)
    what = f"format {suffix!r}" if suffix else "format (the file name has no suffix)"
    if fmt is not None:
        raise MeshFileError(f"{path.name}: cannot {action} {fmt.name} files")
    raise MeshFileError(
        f"{path.name}: unknown mesh file {what}; can {action} {', '.join(supported)}"
    )


# ============================================================================ error context
def _with_file(exc: MeshError, path: Path) -> MeshError:
    message = str(exc)
    if not message.startswith(f"{path.name}: "):
        message = f"{path.name}: {message}"
    new = type(exc)(message, exc.problems)
    new.path = str(path)  # type: ignore[attr-defined]
    return new


@contextlib.contextmanager
def _file_errors(path: Path, action: str, fmt: str = "") -> Iterator[None]:
    """Re-raise every failure as a MeshError whose message starts with the file name."""
    try:
        yield
    except MeshError as exc:
        raise _with_file(exc, path) from exc
    except DependencyError:  # a library's own failure: not the file's (core.errors)
        raise
    except MemoryError:
        raise _with_file(MeshFileError(f"not enough memory to {action} the file"), path) from None
    except OSError as exc:
        if action == "write":
            raise write_error(path, exc) from exc
        if isinstance(exc, FileNotFoundError):
            raise _with_file(
                MeshFileError(f"no such file or directory ({exc.filename})"), path
            ) from exc
        if isinstance(exc, IsADirectoryError):
            raise _with_file(MeshFileError("is a directory, not a mesh file"), path) from exc
        kind = f"{fmt} " if fmt else ""
        detail = str(exc).strip() or type(exc).__name__
        raise _with_file(MeshFileError(f"cannot {action} {kind}file: {detail}"), path) from exc
    except Exception as exc:
        kind = f"{fmt} " if fmt else ""
        detail = str(exc).strip() or type(exc).__name__
        raise _with_file(MeshFileError(f"cannot {action} {kind}file: {detail}"), path) from exc


def _load(path: Path) -> tuple[_Format, Loaded]:
    with _file_errors(path, "read"):
        if path.is_dir():
            readable = [*__getattr__("SUPPORTED_READ")]
            readable += [s for s in _APP_FORMATS if s not in readable]
            raise MeshFileError(
                f"is a folder, not a mesh file; give a file ending in {', '.join(readable)}"
            )
        fmt = _format_for(path, "read")
    with _file_errors(path, "read", fmt.name):
        info = os.stat(path)
        if stat.S_ISDIR(info.st_mode):
            raise MeshFileError("is a directory, not a mesh file")
        if info.st_size == 0:
            raise MeshFileError("the file is empty (0 bytes)")
        assert fmt.read is not None
        loaded = fmt.read(path)
        if loaded.polygons.n_points == 0:
            raise MeshFileError(f"no vertices found (not a valid {fmt.name} file, or an empty one)")
    return fmt, loaded


# ============================================================================ public reading
def read_polygons(path: PathLike) -> PolygonMesh:
    """The polygon mesh (faces of any size, plus polylines where the format has them)."""
    return _load(Path(path))[1].polygons


_MERGE_SENSITIVE = (
    DegenerateFaceError,
    DuplicateFaceError,
    NonManifoldEdgeError,
    NonManifoldVertexError,
)
"""Errors a reader that merges corners by position can cause on a valid mesh."""


def read_mesh(path: PathLike) -> TriMesh:
    """Read and validate a triangle mesh.

    Polygon faces raise :class:`NonTriangleFaceError` (use :func:`read_polygons`); TriMesh
    validation errors propagate with the file name prefixed; every other failure (missing,
    empty, truncated, garbage, unknown suffix) is a :class:`MeshFileError` whose message
    starts with the file name. Polylines and extra fields are ignored.
    """
    path = Path(path)
    fmt, loaded = _load(path)
    with _file_errors(path, "read"):
        try:
            return loaded.polygons.to_trimesh()
        except _MERGE_SENSITIVE as exc:
            if not fmt.merge_note:
                raise
            raise type(exc)(f"{exc}; {fmt.merge_note}", exc.problems) from None


def claimed_face_count(path: PathLike) -> int | None:
    """The number of faces a file's header claims, read without reading the file (PLY's
    ``element face``, OFF's counts line, binary STL's triangle count); None for other
    formats or a header that cannot be read (the reader then says what is wrong). For a
    size rule to refuse a large file at once: reading and validating 1.5·10⁶ faces takes
    seconds."""
    path = Path(path)
    suffix = path.suffix.lower()
    try:
        size = path.stat().st_size
        if suffix == ".ply":
            return _ply.read_ply_header(path, size).counts.get("face")
        with open(path, "rb") as fh:
            head = fh.read(4096)
        if suffix == ".stl" and not head.lstrip().startswith(b"solid") and size >= 84:
            return int(np.frombuffer(head[80:84], dtype="<u4")[0])
        if suffix == ".off":
            text = re.sub(rb"#[^\n]*", b"", head).split(b"\n")
            lines = [line.split() for line in text if line.strip()]
            counts = lines[0][1:] if len(lines[0]) > 1 else lines[1]
            return int(counts[1])
    except (OSError, MeshError, ValueError, IndexError):
        return None
    return None


def read_fields(path: PathLike) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """``(point_data, face_data)`` stored in the file (PLY extra properties, NPZ fields)."""
    _, loaded = _load(Path(path))
    return loaded.point_data, loaded.face_data


# ============================================================================ public writing
def check_write_format(path: PathLike) -> None:
    """Raise the :class:`MeshFileError` :func:`write_mesh` would for ``path``'s suffix
    (unknown, read-only, or an app format not registered) or for a folder that is missing or
    is a file, and for a target that is a folder — before any work is done."""
    path = Path(path)
    with _file_errors(path, "write"):
        _format_for(path, "write")
    parent = path.parent
    if not parent.is_dir():
        missing = not parent.exists()
        raise write_error(
            path,
            FileNotFoundError(errno.ENOENT, "No such file or directory")
            if missing
            else NotADirectoryError(errno.ENOTDIR, "Not a directory"),
        )
    if path.is_dir():
        raise write_error(path, IsADirectoryError(errno.EISDIR, "Is a directory"))


def write_mesh(
    path: PathLike,
    mesh: MeshLike | ArrayLike,
    faces: ArrayLike | None = None,
    point_data: Fields | None = None,
    face_data: Fields | None = None,
) -> None:
    """Write a triangle mesh atomically, in the format given by the suffix of ``path``.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write (``.ply``, ``.obj``, ``.stl``, ``.off``, ``.npz``, or a format the
        app registers); written to a temporary file in its folder, then renamed over it.
    mesh : TriMesh or (points, faces), or points
        A :class:`TriMesh` or a ``(points, faces)`` pair of plain arrays (any int/float
        dtype, lists included), validated like a :class:`TriMesh`. With ``faces`` given,
        ``mesh`` is the (n, 3) points alone and the faces are written as they are (only
        shapes and index ranges are checked).
    faces : array_like, optional
        (m, 3) vertex indices, when ``mesh`` holds the points alone.
    point_data, face_data : mapping of str to array_like, optional
        Numeric fields, one row per vertex / per face (PLY and NPZ store them).

    Raises
    ------
    TypeError
        ``mesh`` is neither a :class:`TriMesh` nor a pair (the message says what it got).
    core.errors.MeshError
        A pair that is not a valid mesh; a :class:`MeshFileError` starting with the file
        name when the format or the folder cannot take the mesh.

    Examples
    --------
    >>> import os, tempfile
    >>> from mesh_duality.core.io import read_mesh, write_mesh
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     path = os.path.join(folder, "triangle.off")
    ...     write_mesh(path, ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]))
    ...     read_mesh(path).n_faces
    1
    """
    path = Path(path)
    if faces is None and not isinstance(mesh, PolygonMesh):
        # outside _file_errors: a wrong argument is a TypeError, a bad pair names no file
        poly = PolygonMesh.from_trimesh(as_mesh(mesh, "write_mesh"))
    else:
        with _file_errors(path, "write"):
            if isinstance(mesh, PolygonMesh):
                raise ParameterError("write_mesh takes a TriMesh; use write_polygons for polygons")
            if isinstance(mesh, TriMesh):
                raise ParameterError("pass either a TriMesh or points and faces, not both")
            tri = np.asarray(faces)
            if tri.ndim != 2 or tri.shape[1] != 3:
                raise NonTriangleFaceError(
                    f"faces must have shape (m, 3), got {tri.shape}; "
                    "write polygon meshes with core.io.write_polygons"
                )
            poly = PolygonMesh.from_faces(mesh, tri)
    _write(path, poly, point_data, face_data, triangles=True)


def write_polygons(
    path: PathLike,
    polygon_mesh: PolygonMesh,
    point_data: Fields | None = None,
    face_data: Fields | None = None,
) -> None:
    """Write a :class:`PolygonMesh` (faces of any size, polylines for OBJ/NPZ) atomically."""
    path = Path(path)
    if isinstance(polygon_mesh, TriMesh):
        polygon_mesh = PolygonMesh.from_trimesh(polygon_mesh)
    if not isinstance(polygon_mesh, PolygonMesh):
        raise _with_file(
            ParameterError(
                f"write_polygons takes a PolygonMesh, got {type(polygon_mesh).__name__}"
            ),
            path,
        )
    _write(path, polygon_mesh, point_data, face_data, triangles=False)


def _write(
    path: Path,
    poly: PolygonMesh,
    point_data: Fields | None,
    face_data: Fields | None,
    *,
    triangles: bool,
) -> None:
    with _file_errors(path, "write"):
        fmt = _format_for(path, "write")
    with _file_errors(path, "write", fmt.name):
        pdata = _check_fields(point_data, poly.n_points, "point_data", ("x", "y", "z"))
        fdata = _check_fields(face_data, poly.n_faces, "face_data", ("vertex_indices",))
        if (pdata or fdata) and not fmt.fields:
            raise MeshFileError(
                f"{fmt.name} files cannot store per-vertex or per-face fields; "
                "write .ply or .npz to keep them"
            )
        if poly.n_lines and not fmt.lines:
            raise MeshFileError(
                f"{fmt.name} files cannot store polylines; write .obj or .npz to keep them"
            )
        if fmt.triangles_only and not poly.is_triangle_mesh:
            raise NonTriangleFaceError(
                f"{fmt.name} files hold triangles only; this mesh has "
                f"{int(np.count_nonzero(poly.face_sizes != 3))} other faces"
            )
        writer = fmt.write
        assert writer is not None
        if fmt.builtin:
            atomic_write(path, lambda tmp: writer(tmp, poly, pdata, fdata, triangles))
        else:
            atomic_write(path, lambda tmp: writer(tmp, poly, pdata, fdata))


def _check_fields(
    fields: Fields | None, n: int, what: str, reserved: tuple[str, ...]
) -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    for name, values in (fields or {}).items():
        if not isinstance(name, str) or not _FIELD_NAME.fullmatch(name):
            raise ParameterError(
                f"{what} name {name!r} must be letters, digits and '_' (not starting with a digit)"
            )
        if name in reserved:
            raise ParameterError(f"{what} name {name!r} is reserved")
        array = np.array(values, copy=True)
        if array.dtype == object or not (
            np.issubdtype(array.dtype, np.number) or array.dtype == np.bool_
        ):
            raise ParameterError(f"{what}[{name!r}] must be numeric, got dtype {array.dtype}")
        if array.ndim == 0 or array.shape[0] != n:
            raise ParameterError(
                f"{what}[{name!r}] has shape {array.shape}; its first dimension must be {n}"
            )
        out[name] = array
    return out


# ============================================================================ built-ins
for _fmt in (
    _Format(".ply", "PLY", _ply.read_ply, _ply.write_ply, lines=False),
    _Format(".obj", "OBJ", _obj.read_obj, _obj.write_obj, fields=False),
    _Format(
        ".stl",
        "STL",
        _stl.read_stl,
        _stl.write_stl,
        fields=False,
        lines=False,
        triangles_only=True,
        merge_note=_stl.MERGE_NOTE,
    ),
    _Format(".off", "OFF", _off.read_off, _off.write_off, fields=False, lines=False),
    _Format(".npz", "NPZ", _npz.read_npz, _npz.write_npz),
):
    _FORMATS[_fmt.suffix] = _fmt
del _fmt
