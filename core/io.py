"""Reading and writing triangle and polygon meshes: PLY, OBJ, STL, OFF, NPZ (+ app formats).

Readers, chosen after running meshio 5.3.5, plyfile 1.1.5, trimesh 5.2.4 and tinyobjloader
2.0.0rc13 on tricky files (truncated, over-claiming, mixed polygons, relative indices, …):

* PLY: plyfile. It reports truncated or short element data in ASCII and binary files and keeps
  mixed polygons in file order; meshio silently returned 6 of 100 claimed faces of a binary
  PLY and regroups mixed faces by size, trimesh triangulates and accepts truncated ASCII.
* OBJ: tinyobjloader (untriangulated). It resolves negative (relative) indices, keeps ``l``
  polylines, polygons and ``v/vt/vn`` faces; meshio turned ``f -3 -2 -1`` into wrong
  indices, dropped ``l`` and failed when there are fewer ``vn`` than ``v``; trimesh
  triangulates quads. Its float parser is not correctly rounded (``0.75`` gave
  ``0.7500000000000001``) and reads ``abc`` as 0, so the ``v`` coordinates are re-read with
  numpy.loadtxt and cross-checked (count and values). OBJ declares no counts: a file cut at
  a line break cannot be told from a shorter one by any reader.
* STL: meshio (ASCII and binary; merges exactly equal vertices with ``np.unique``). Its
  binary/ASCII guess falls back to ASCII on a size mismatch and then returned an empty mesh
  for a truncated binary file, so the size (84 + 50 n bytes) or the ``solid`` keyword is
  checked here first.
* OFF: numpy.loadtxt (its C reader checks every line's number of columns) for the vertices
  and for faces of one size; faces of mixed sizes go to plyfile's strict ASCII list reader
  under a PLY header made from the OFF counts (an OFF face line is a PLY face line). meshio's
  OFF reader rejects quads; trimesh triangulates them and accepted a file with fewer faces
  than declared.
* NPZ: numpy (``allow_pickle=False``), each member's ``.npy`` header checked first.

Before a file is handed to a reader, the element counts its header claims (PLY, OFF, binary
STL, NPZ) are checked against the file size, so a corrupt header claiming 10⁹ faces is
refused without allocating for them.

Writers: PLY binary little-endian with float64 coordinates and extra scalar properties
(plyfile writes the header; uniform faces are packed with numpy since plyfile loops over
list rows in Python), OBJ and OFF as ``%.17g`` text, STL binary (float32, by meshio;
coordinates float32 cannot hold, beyond ±3.4e38 or below 1.2e-38, are refused rather than
written as inf or 0), NPZ with numpy. Every write goes to a temporary file in the target's
directory, is fsynced and then renamed over the target with :func:`os.replace`.

Other formats (the app's ``.vtk``/``.vtp``) plug in with :func:`register_format`.
"""

from __future__ import annotations

import contextlib
import errno
import io as _io
import itertools
import math
import os
import re
import stat
import tempfile
import zipfile
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from core.errors import (
    IndexOutOfRangeError,
    MeshError,
    MeshFileError,
    NonFiniteError,
    NonTriangleFaceError,
    ParameterError,
    ShapeError,
    describe,
    first_indices,
)
from core.mesh import TriMesh
from core.numeric import power_of_two_scale
from core.topology import CSR

if TYPE_CHECKING:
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

_HEADER_PEEK = 1 << 20
"""Bytes read to find the end of a PLY header."""

_DEFLATE_MAX_RATIO = 1100
"""Upper bound of DEFLATE's compression ratio (≈1032:1), used to bound NPZ member sizes."""

_FIELD_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


# ============================================================================ PolygonMesh
def _empty_csr() -> CSR:
    return CSR(np.zeros(1, dtype=np.int64), np.zeros(0, dtype=np.int64))


def _readonly(array: np.ndarray) -> np.ndarray:
    array.flags.writeable = False
    return array


def _check_csr(offsets: object, indices: object, n_points: int, what: str, min_size: int) -> CSR:
    off = np.array(offsets, copy=True)
    idx = np.array(indices, copy=True)
    for name, arr in (("offsets", off), ("indices", idx)):
        if arr.ndim != 1:
            raise ShapeError(f"{what} {name} must be one-dimensional, got shape {arr.shape}")
        if arr.size and not np.issubdtype(arr.dtype, np.integer):
            raise ShapeError(f"{what} {name} must be integers, got dtype {arr.dtype}")
    off = off.astype(np.int64)
    idx = idx.astype(np.int64)
    if off.size == 0 or off[0] != 0 or off[-1] != idx.size:
        raise ShapeError(
            f"{what} offsets must start at 0 and end at the number of indices ({idx.size})"
        )
    sizes = np.diff(off)
    bad = np.flatnonzero(sizes < min_size)
    if bad.size:
        raise ShapeError(
            describe(
                what, int(bad.size), first_indices(bad), f"have fewer than {min_size} vertices"
            )
        )
    outside = np.flatnonzero((idx < 0) | (idx >= n_points))
    if outside.size:
        rows = np.unique(np.searchsorted(off, outside, side="right") - 1)
        raise IndexOutOfRangeError(
            describe(
                what,
                int(rows.size),
                first_indices(rows),
                f"use a vertex index outside 0..{n_points - 1} (negative or too large)",
            )
        )
    return CSR(_readonly(off), _readonly(idx))


@dataclass(frozen=True, eq=False)
class PolygonMesh:
    """Points with faces of any size (and optional polylines), as read from polygon files.

    Faces are stored CSR-style: face ``f`` is ``face_indices[face_offsets[f]:face_offsets[f+1]]``
    (at least three vertices each, 0-based). ``lines`` holds polylines (OBJ ``l``) the same way.
    All arrays are read-only; points must be finite and indices lie in ``0..n_points-1``.
    Faces are not checked further (repeated indices, orientation, manifoldness): that is
    :class:`core.TriMesh`'s job, see :meth:`to_trimesh`.
    """

    points: np.ndarray
    face_offsets: np.ndarray
    face_indices: np.ndarray
    lines: CSR = field(default_factory=_empty_csr)

    def __post_init__(self) -> None:
        try:
            pts = np.array(self.points, dtype=np.float64, copy=True)
        except (TypeError, ValueError) as exc:
            raise ShapeError(f"points cannot be read as numbers: {exc}") from None
        if pts.ndim != 2 or pts.shape[1] != 3:
            raise ShapeError(f"points must have shape (n, 3), got {pts.shape}")
        bad = np.flatnonzero(~np.all(np.isfinite(pts), axis=1))
        if bad.size:
            raise NonFiniteError(
                describe("vertices", int(bad.size), first_indices(bad), "have NaN or inf")
            )
        faces = _check_csr(self.face_offsets, self.face_indices, pts.shape[0], "faces", 3)
        lines = self.lines if self.lines is not None else _empty_csr()
        if not isinstance(lines, CSR):
            lines = CSR(*lines)
        lines = _check_csr(lines.offsets, lines.indices, pts.shape[0], "lines", 2)
        object.__setattr__(self, "points", _readonly(pts))
        object.__setattr__(self, "face_offsets", faces.offsets)
        object.__setattr__(self, "face_indices", faces.indices)
        object.__setattr__(self, "lines", lines)

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_faces(
        cls,
        points: object,
        faces: object,
        lines: object | None = None,
    ) -> PolygonMesh:
        """From an ``(m, k)`` index array or a sequence of index sequences (any sizes)."""
        offsets, indices = _to_csr(faces)
        line_csr = _empty_csr() if lines is None else CSR(*_to_csr(lines))
        return cls(points, offsets, indices, line_csr)

    @classmethod
    def from_trimesh(cls, mesh: TriMesh) -> PolygonMesh:
        m = mesh.n_faces
        return cls(mesh.points, np.arange(0, 3 * m + 1, 3), mesh.faces.ravel())

    # ------------------------------------------------------------------ queries
    @property
    def n_points(self) -> int:
        return int(self.points.shape[0])

    @property
    def n_vertices(self) -> int:
        return self.n_points

    @property
    def n_faces(self) -> int:
        return int(self.face_offsets.shape[0] - 1)

    @property
    def n_lines(self) -> int:
        return len(self.lines)

    @property
    def face_sizes(self) -> np.ndarray:
        """(m,) number of vertices of each face."""
        return np.diff(self.face_offsets)

    @property
    def faces(self) -> CSR:
        return CSR(self.face_offsets, self.face_indices)

    def face(self, f: int) -> np.ndarray:
        return self.face_indices[self.face_offsets[f] : self.face_offsets[f + 1]]

    @property
    def is_triangle_mesh(self) -> bool:
        """True when there is at least one face and every face is a triangle."""
        return self.n_faces > 0 and bool(np.all(self.face_sizes == 3))

    def to_trimesh(self) -> TriMesh:
        """The validated :class:`core.TriMesh`; raises NonTriangleFaceError for polygons."""
        sizes = self.face_sizes
        bad = np.flatnonzero(sizes != 3)
        if bad.size:
            found = ", ".join(str(int(s)) for s in np.unique(sizes[bad])[:6])
            raise NonTriangleFaceError(
                describe(
                    "faces",
                    int(bad.size),
                    first_indices(bad),
                    f"of {self.n_faces} are not triangles (sizes {found})",
                )
                + "; a triangle mesh is required (read polygon meshes with core.io.read_polygons)"
            )
        return TriMesh(self.points, self.face_indices.reshape(-1, 3))

    def __repr__(self) -> str:
        sizes = np.unique(self.face_sizes).tolist() if self.n_faces else []
        return (
            f"PolygonMesh(n_points={self.n_points}, n_faces={self.n_faces}, "
            f"face_sizes={sizes}, n_lines={self.n_lines})"
        )


def _to_csr(rows: object) -> tuple[np.ndarray, np.ndarray]:
    if isinstance(rows, CSR):
        return rows.offsets, rows.indices
    if isinstance(rows, np.ndarray) and rows.dtype != object:
        if rows.ndim != 2:
            raise ShapeError(f"index array must have shape (m, k), got {rows.shape}")
        m, k = rows.shape
        offsets = np.arange(0, m * k + 1, k, dtype=np.int64) if k else np.zeros(m + 1, np.int64)
        return offsets, rows.ravel()
    try:
        seqs = [np.asarray(r).ravel() for r in rows]  # type: ignore[union-attr]
    except TypeError:
        raise ShapeError("faces must be an (m, k) array or a sequence of index sequences") from None
    sizes = np.array([s.size for s in seqs], dtype=np.int64)
    offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
    indices = np.concatenate(seqs) if seqs else np.zeros(0, dtype=np.int64)
    return offsets, indices


# ============================================================================ registry
class _Loaded(NamedTuple):
    polygons: PolygonMesh
    point_data: dict[str, np.ndarray]
    face_data: dict[str, np.ndarray]


Reader = Callable[[Path], Any]
"""``reader(path) -> PolygonMesh | (PolygonMesh, point_data, face_data)``."""
Writer = Callable[[Path, PolygonMesh, dict, dict], None]
"""``writer(path, polygons, point_data, face_data)``; ``path`` is the temporary file."""


@dataclass(frozen=True)
class _Format:
    suffix: str
    name: str
    read: Callable[[Path], _Loaded] | None
    write: Callable[..., None] | None
    fields: bool = True
    lines: bool = True
    triangles_only: bool = False
    builtin: bool = True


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

    def read(path: Path) -> _Loaded:
        assert reader is not None
        result = reader(path)
        if isinstance(result, PolygonMesh):
            return _Loaded(result, {}, {})
        poly, point_data, face_data = result
        return _Loaded(poly, dict(point_data or {}), dict(face_data or {}))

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


def write_error(path: PathLike, exc: OSError) -> MeshFileError:
    """``"<path>: cannot write: <reason>"`` for an OSError met while writing ``path``.

    The message names the target as given, never the temporary file next to it, and only
    the reason (``exc.strerror``), e.g. ``out/x.ply: cannot write: Permission denied``."""
    reason = exc.strerror or str(exc).strip() or type(exc).__name__
    error = MeshFileError(f"{path}: cannot write: {reason}")
    error.path = str(path)  # type: ignore[attr-defined]
    return error


def _require(module: str, fmt: str) -> Any:
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise MeshFileError(f"{fmt} files need the Python package {module!r}") from None


def _load(path: Path) -> tuple[_Format, _Loaded]:
    with _file_errors(path, "read"):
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


def read_mesh(path: PathLike) -> TriMesh:
    """Read and validate a triangle mesh.

    Polygon faces raise :class:`NonTriangleFaceError` (use :func:`read_polygons`); TriMesh
    validation errors propagate with the file name prefixed; every other failure (missing,
    empty, truncated, garbage, unknown suffix) is a :class:`MeshFileError` whose message
    starts with the file name. Polylines and extra fields are ignored.
    """
    path = Path(path)
    _, loaded = _load(path)
    with _file_errors(path, "read"):
        return loaded.polygons.to_trimesh()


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
    mesh_or_points: TriMesh | object,
    faces: object | None = None,
    point_data: Fields | None = None,
    face_data: Fields | None = None,
) -> None:
    """Write a triangle mesh (a TriMesh, or points and (m, 3) faces) atomically."""
    path = Path(path)
    with _file_errors(path, "write"):
        if isinstance(mesh_or_points, TriMesh):
            if faces is not None:
                raise ParameterError("pass either a TriMesh or points and faces, not both")
            poly = PolygonMesh.from_trimesh(mesh_or_points)
        elif isinstance(mesh_or_points, PolygonMesh):
            raise ParameterError("write_mesh takes a TriMesh; use write_polygons for polygons")
        else:
            if faces is None:
                raise ParameterError("write_mesh needs faces when given points")
            tri = np.asarray(faces)
            if tri.ndim != 2 or tri.shape[1] != 3:
                raise NonTriangleFaceError(
                    f"faces must have shape (m, 3), got {tri.shape}; "
                    "write polygon meshes with core.io.write_polygons"
                )
            poly = PolygonMesh.from_faces(mesh_or_points, tri)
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


_UMASK: list[int] = []


def _new_file_mode(path: Path) -> int:
    try:
        return stat.S_IMODE(os.stat(path).st_mode)
    except OSError:
        pass
    if not _UMASK:  # the umask can only be read by setting it; done once
        mask = os.umask(0o022)
        os.umask(mask)
        _UMASK.append(mask)
    return 0o666 & ~_UMASK[0]


def atomic_write(path: PathLike, write: Callable[[Path], None]) -> None:
    """Call ``write(tmp)`` on a temporary file next to ``path``, fsync it, rename it over.

    On any error (or interrupt) the temporary file is removed and ``path`` is untouched; the
    exception propagates, except that an :class:`OSError` with an ``errno`` is raised again
    as the same OSError subclass naming ``path`` (as given), not the temporary file, so
    ``f"{exc.filename}: {exc.strerror}"`` describes the failure. A ``path`` that is a
    directory raises :class:`IsADirectoryError` before anything is created. A replaced
    file keeps its permission bits.
    """
    given = path
    path = Path(path)
    try:
        if path.is_dir():
            raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), str(path))
        if path.is_symlink():
            path = path.resolve()
        directory = path.parent
        fd, tmp_name = tempfile.mkstemp(
            prefix=f".{path.name}.", suffix=f".tmp{path.suffix}", dir=directory
        )
        os.close(fd)
    except OSError as exc:
        raise _naming(exc, given) from exc
    tmp = Path(tmp_name)
    try:
        write(tmp)
        with open(tmp, "rb+") as fh:
            os.fsync(fh.fileno())
        os.chmod(tmp, _new_file_mode(path))
        os.replace(tmp, path)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            tmp.unlink()
        if isinstance(exc, OSError):
            raise _naming(exc, given) from exc
        raise
    if hasattr(os, "O_DIRECTORY"):
        with contextlib.suppress(OSError):
            dir_fd = os.open(directory, os.O_RDONLY | os.O_DIRECTORY)
            try:
                os.fsync(dir_fd)
            finally:
                os.close(dir_fd)


def _naming(exc: OSError, path: PathLike) -> OSError:
    """``exc`` as the same OSError subclass naming ``path`` (unchanged without an errno)."""
    if exc.errno is None:
        return exc
    try:
        return type(exc)(exc.errno, exc.strerror or os.strerror(exc.errno), os.fspath(path))
    except TypeError:  # an OSError subclass with another signature: keep it as it is
        return exc


_atomic_write = atomic_write  # the name other modules used first


# ============================================================================ PLY
_PLY_SIZES = {
    "char": 1, "int8": 1, "uchar": 1, "uint8": 1,
    "short": 2, "int16": 2, "ushort": 2, "uint16": 2,
    "int": 4, "int32": 4, "uint": 4, "uint32": 4,
    "float": 4, "float32": 4, "double": 8, "float64": 8,
}  # fmt: skip
_PLY_INDEX_NAMES = ("vertex_indices", "vertex_index")


class _PlyHeader(NamedTuple):
    binary: bool
    counts: dict[str, int]
    face_list: str | None


def _check_claims(size: int, claims: list[tuple[str, int, int]], start: int) -> None:
    """Refuse a header whose counts need more bytes than the file has (before allocating)."""
    needed = start + sum(count * min_bytes for _, count, min_bytes in claims)
    if needed > size:
        listed = " and ".join(label for label, _, _ in claims)
        raise MeshFileError(
            f"the header claims {listed}, which need at least {needed} bytes, but the file "
            f"has only {size} bytes (truncated or corrupt)"
        )


def _ply_header(path: Path, size: int) -> _PlyHeader:
    """Peek at the header: element counts against the file size, list property of faces."""
    with open(path, "rb") as fh:
        head = fh.read(_HEADER_PEEK)
    if not head.startswith(b"ply"):
        raise MeshFileError("not a PLY file (it does not start with 'ply')")
    end = head.find(b"end_header")
    if end < 0:
        raise MeshFileError(f"no 'end_header' in the first {len(head)} bytes: not a valid PLY")
    newline = head.find(b"\n", end)
    start = newline + 1 if newline >= 0 else len(head)
    binary = True
    elements: list[list[Any]] = []  # name, count, binary row bytes, number of properties
    face_list = None
    for line in head[:end].decode("ascii", errors="replace").splitlines():
        tokens = line.split()
        if not tokens:
            continue
        if tokens[0] == "format" and len(tokens) > 1:
            binary = tokens[1] != "ascii"
        elif tokens[0] == "element" and len(tokens) == 3:
            try:
                count = int(tokens[2])
            except ValueError:
                return _PlyHeader(binary, {}, None)  # let plyfile report it
            elements.append([tokens[1], max(count, 0), 0, 0])
        elif tokens[0] == "property" and elements:
            element = elements[-1]
            element[3] += 1
            if len(tokens) >= 5 and tokens[1] == "list":
                element[2] += _PLY_SIZES.get(tokens[2], 1)
                if element[0] == "face" and tokens[4] in _PLY_INDEX_NAMES and face_list is None:
                    face_list = tokens[4]
            elif len(tokens) >= 3:
                element[2] += _PLY_SIZES.get(tokens[1], 1)
    # binary: scalar bytes + list-length bytes; ASCII: one character and a separator per value
    claims = [(f"{e[1]} '{e[0]}' elements", e[1], e[2] if binary else 2 * e[3]) for e in elements]
    _check_claims(size, claims, start)
    return _PlyHeader(binary, {e[0]: e[1] for e in elements}, face_list)


def _read_ply(path: Path) -> _Loaded:
    plyfile = _require("plyfile", "PLY")
    header = _ply_header(path, os.stat(path).st_size)
    extracted = None
    if header.binary and header.face_list and header.counts.get("vertex", 0) > 0:
        if header.counts.get("face", 0) > 0:
            # Fast path: memory-map fixed-size faces; plyfile checks every list length and
            # the file size. Any failure falls back to the general reader, which reports it.
            for k in (3, 4):
                try:
                    data = plyfile.PlyData.read(
                        str(path), mmap="c", known_list_len={"face": {header.face_list: k}}
                    )
                    extracted = _ply_arrays(data)
                    del data
                    break
                except plyfile.PlyParseError:
                    continue
    if extracted is None:
        try:
            data = plyfile.PlyData.read(str(path), mmap="c")
        except plyfile.PlyParseError as exc:
            raise MeshFileError(f"truncated or malformed PLY data: {exc}") from None
        extracted = _ply_arrays(data)
        del data
    points, offsets, indices, point_data, face_data = extracted
    return _Loaded(PolygonMesh(points, offsets, indices), point_data, face_data)


def _ply_arrays(data: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray, dict, dict]:
    if "vertex" not in data:
        raise MeshFileError("the PLY file has no 'vertex' element")
    vertex = data["vertex"].data
    names = vertex.dtype.names or ()
    if not {"x", "y", "z"} <= set(names):
        raise MeshFileError(f"the PLY vertex element has no x, y, z properties (has {names})")
    points = np.column_stack([np.asarray(vertex[c], dtype=np.float64) for c in "xyz"])
    point_data = _ply_scalars(vertex, ("x", "y", "z"))
    offsets = np.zeros(1, dtype=np.int64)
    indices = np.zeros(0, dtype=np.int64)
    face_data: dict[str, np.ndarray] = {}
    if "face" in data:
        face = data["face"].data
        fnames = face.dtype.names or ()
        prop = next((n for n in _PLY_INDEX_NAMES if n in fnames), None)
        if prop is None:
            raise MeshFileError(f"the PLY face element has no vertex_indices list (has {fnames})")
        lists = face[prop]
        if lists.dtype != object:  # memory-mapped fixed-size lists: (m, k)
            lists = np.asarray(lists)
            m, k = lists.shape
            offsets = np.arange(0, m * k + 1, k, dtype=np.int64)
            indices = lists.astype(np.int64).ravel()
        else:
            sizes = np.fromiter((len(r) for r in lists), dtype=np.int64, count=len(lists))
            offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
            indices = np.concatenate(list(lists)).astype(np.int64) if len(lists) else indices
        face_data = _ply_scalars(face, (prop,))
    return points, offsets, indices, point_data, face_data


def _ply_scalars(records: np.ndarray, skip: tuple[str, ...]) -> dict[str, np.ndarray]:
    out = {}
    for name in records.dtype.names or ():
        sub = records.dtype[name]
        if name in skip or sub.hasobject or sub.shape:
            continue
        out[name] = np.array(records[name], dtype=sub.newbyteorder("="))
    return out


def _ply_field_dtype(name: str, array: np.ndarray) -> np.dtype:
    if array.ndim != 1:
        raise ParameterError(f"PLY stores scalar fields only; {name!r} has shape {array.shape}")
    if array.dtype == np.bool_:
        return np.dtype("u1")
    if np.issubdtype(array.dtype, np.floating):
        return np.dtype("<f4" if array.dtype.itemsize <= 4 else "<f8")
    if np.issubdtype(array.dtype, np.integer):
        for candidate in ("<i4", "<u4"):
            info = np.iinfo(candidate)
            if array.size == 0 or (array.min() >= info.min and array.max() <= info.max):
                return np.dtype(candidate)
        raise ParameterError(f"PLY integers are 32-bit; {name!r} has values out of range")
    raise ParameterError(f"PLY cannot store {name!r} of dtype {array.dtype}")


def _write_ply(
    path: Path, poly: PolygonMesh, point_data: dict, face_data: dict, triangles: bool
) -> None:
    plyfile = _require("plyfile", "PLY")
    if poly.n_points > np.iinfo(np.int32).max:
        raise MeshFileError("PLY indices are 32-bit; too many vertices")
    vdtype = [("x", "<f8"), ("y", "<f8"), ("z", "<f8")]
    vdtype += [(n, _ply_field_dtype(n, a)) for n, a in point_data.items()]
    vertex = np.empty(poly.n_points, dtype=vdtype)
    for c, column in zip("xyz", poly.points.T, strict=True):
        vertex[c] = column
    for name, values in point_data.items():
        vertex[name] = values
    fields = [(n, _ply_field_dtype(n, a)) for n, a in face_data.items()]
    sizes = poly.face_sizes
    m = poly.n_faces
    len_type = "u1" if m == 0 or sizes.max() <= 255 else "<i4"
    uniform = m > 0 and bool(np.all(sizes == sizes[0]))
    if uniform:
        k = int(sizes[0])
        face = np.empty(m, dtype=[("vertex_indices", "<i4", (k,)), *fields])
        face["vertex_indices"] = poly.face_indices.reshape(m, k)
    else:
        face = np.empty(m, dtype=[("vertex_indices", object), *fields])
        rows = np.split(poly.face_indices.astype("<i4"), poly.face_offsets[1:-1]) if m else []
        for f, row in enumerate(rows):
            face[f]["vertex_indices"] = row
    for name, values in face_data.items():
        face[name] = values
    comments = ["written by mesh-duality (core.io)"]
    elements = [
        plyfile.PlyElement.describe(vertex, "vertex"),
        plyfile.PlyElement.describe(face, "face", len_types={"vertex_indices": len_type}),
    ]
    ply = plyfile.PlyData(elements, text=False, byte_order="<", comments=comments)
    if not uniform:
        ply.write(str(path))
        return
    # plyfile writes list rows one by one in Python; pack the fixed-size rows with numpy
    # instead (same bytes: count, then k indices, then the scalar properties).
    packed = np.empty(m, dtype=[("count", len_type), ("vertex_indices", "<i4", (k,)), *fields])
    packed["count"] = k
    packed["vertex_indices"] = face["vertex_indices"]
    for name, _ in fields:
        packed[name] = face[name]
    with open(path, "wb") as fh:
        fh.write(ply.header.encode("ascii") + b"\n")
        fh.write(vertex.tobytes())
        fh.write(packed.tobytes())


# ============================================================================ OBJ
_OBJ_FATAL_WARNINGS = ("Degenerated face", "invalid vertex index")


def _read_obj(path: Path) -> _Loaded:
    tinyobj = _require("tinyobjloader", "OBJ")
    reader = tinyobj.ObjReader()
    config = tinyobj.ObjReaderConfig()
    config.triangulate = False
    ok = reader.ParseFromFile(str(path), config)
    warning = reader.Warning().strip()
    if not ok:
        raise MeshFileError(f"not a valid OBJ file: {reader.Error().strip() or warning}")
    fatal = [w for w in warning.splitlines() if any(s in w for s in _OBJ_FATAL_WARNINGS)]
    if fatal:
        raise MeshFileError(f"invalid OBJ data (faces would be dropped): {fatal[0].strip()}")
    # The numpy_* accessors of tinyobjloader 2.0.0rc13 return garbage with NumPy 2; use lists.
    points = _obj_coordinates(path, np.array(reader.GetAttrib().vertices).reshape(-1, 3))
    face_sizes, face_indices, line_sizes, line_indices = [], [], [], []
    for shape in reader.GetShapes():
        face_sizes.append(np.array(shape.mesh.num_face_vertices, dtype=np.int64))
        face_indices.append(np.array(shape.mesh.vertex_indices(), dtype=np.int64))
        line_sizes.append(np.array(shape.lines.num_line_vertices, dtype=np.int64))
        line_indices.append(np.array([i.vertex_index for i in shape.lines.indices], dtype=np.int64))

    def csr(sizes: list[np.ndarray], indices: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        s = np.concatenate(sizes) if sizes else np.zeros(0, np.int64)
        i = np.concatenate(indices) if indices else np.zeros(0, np.int64)
        return np.concatenate([[0], np.cumsum(s)]).astype(np.int64), i

    offsets, indices = csr(face_sizes, face_indices)
    lines = CSR(*csr(line_sizes, line_indices))
    return _Loaded(PolygonMesh(points, offsets, indices, lines), {}, {})


def _obj_coordinates(path: Path, parsed: np.ndarray) -> np.ndarray:
    """The ``v`` coordinates re-read by numpy.loadtxt, checked against tinyobjloader's.

    tinyobjloader's float parser is not correctly rounded (``0.75`` becomes
    ``0.7500000000000001``) and turns a malformed number (``abc``) into 0; numpy's is exact
    and strict. The two must agree on the number of vertices and, to 1e-9, on every finite
    value, so the cross-check also catches syntax the line filter here does not know.
    """
    with open(path, "rb") as fh:
        rows = [line.lstrip()[2:] for line in fh if line.lstrip()[:2] in (b"v ", b"v\t")]
    if len(rows) != parsed.shape[0]:
        raise MeshFileError(
            f"found {len(rows)} 'v' lines but tinyobjloader read {parsed.shape[0]} vertices"
        )
    if not rows:
        return np.zeros((0, 3))
    try:
        points = np.loadtxt(rows, dtype=np.float64, usecols=(0, 1, 2), comments="#", ndmin=2)
    except ValueError as exc:
        raise MeshFileError(f"malformed OBJ vertex ('v') line: {exc}") from None
    both = np.isfinite(points)
    off = np.abs(points - parsed) > 1e-9 * (1.0 + np.abs(points))
    bad = np.flatnonzero(np.any(off & both, axis=1))
    if bad.size:
        raise MeshFileError(
            describe("vertices", int(bad.size), first_indices(bad), "were read inconsistently")
        )
    return points


def _write_rows(fh: Any, prefix: str, offsets: np.ndarray, indices: np.ndarray) -> None:
    m = offsets.shape[0] - 1
    if m == 0:
        return
    sizes = np.diff(offsets)
    lead = prefix + " " if prefix else ""
    if np.all(sizes == sizes[0]):
        k = int(sizes[0])
        np.savetxt(fh, indices.reshape(m, k), fmt=lead + " ".join(["%d"] * k))
        return
    flat = indices.tolist()
    bounds = offsets.tolist()
    fh.writelines(
        lead + " ".join(map(str, flat[a:b])) + "\n" for a, b in itertools.pairwise(bounds)
    )


def _write_obj(
    path: Path, poly: PolygonMesh, point_data: dict, face_data: dict, triangles: bool
) -> None:
    with open(path, "w", encoding="ascii", newline="\n") as fh:
        fh.write(f"# written by mesh-duality (core.io): {poly.n_points} vertices, ")
        fh.write(f"{poly.n_faces} faces, {poly.n_lines} polylines\n")
        if poly.n_points:
            np.savetxt(fh, poly.points, fmt="v %.17g %.17g %.17g")
        _write_rows(fh, "f", poly.face_offsets, poly.face_indices + 1)
        _write_rows(fh, "l", poly.lines.offsets, poly.lines.indices + 1)


# ============================================================================ STL
def _read_stl(path: Path) -> _Loaded:
    meshio = _require("meshio", "STL")
    size = os.stat(path).st_size
    with open(path, "rb") as fh:
        head = fh.read(84)
        if size >= 84:
            fh.seek(max(size - 4096, 0))
            tail = fh.read()
        else:
            tail = head
    binary = False
    if size >= 84:
        claimed = int(np.frombuffer(head[80:84], dtype="<u4")[0])
        binary = 84 + 50 * claimed == size
    if not binary:
        if not head.lstrip().lower().startswith(b"solid"):
            detail = ""
            if size >= 84:
                detail = (
                    f"as binary STL the header claims {claimed} triangles = "
                    f"{84 + 50 * claimed} bytes but the file has {size} bytes; "
                )
            raise MeshFileError(
                f"not an STL file: {detail}as ASCII STL it does not start with 'solid'"
            )
        if b"endsolid" not in tail.lower():
            raise MeshFileError("ASCII STL without 'endsolid': the file is truncated")
    with np.errstate(over="ignore"):  # meshio's size test multiplies a uint32
        mesh = meshio.stl.read(str(path))
    points = np.asarray(mesh.points, dtype=np.float64).reshape(-1, 3)
    blocks = [np.asarray(c.data) for c in mesh.cells if c.type == "triangle"]
    tri = np.concatenate(blocks) if blocks else np.zeros((0, 3), dtype=np.int64)
    m = tri.shape[0]
    return _Loaded(PolygonMesh(points, np.arange(0, 3 * m + 1, 3), tri.ravel()), {}, {})


def _check_float32_range(points: np.ndarray, fmt: str) -> None:
    """Refuse a mesh a float32 file would turn into inf or 0 (silently, otherwise)."""
    f32 = np.finfo(np.float32)
    instead = "; write .ply, .obj, .off or .npz (float64) instead"
    magnitude = np.abs(points)
    beyond = np.flatnonzero(np.any(magnitude > f32.max, axis=1))
    if beyond.size:
        raise MeshFileError(
            describe(
                "vertices",
                int(beyond.size),
                first_indices(beyond),
                f"have a coordinate beyond ±{float(f32.max):.3g}, the float32 range of {fmt}",
            )
            + instead
        )
    largest = float(magnitude.max(initial=0.0))
    if 0.0 < largest < f32.tiny:
        raise MeshFileError(
            f"every coordinate is below {float(f32.tiny):.3g} in magnitude (largest "
            f"{largest:.3g}): the float32 coordinates of {fmt} would flush the mesh to 0" + instead
        )


def _write_stl(
    path: Path, poly: PolygonMesh, point_data: dict, face_data: dict, triangles: bool
) -> None:
    meshio = _require("meshio", "STL")
    _check_float32_range(poly.points, "STL")
    tri = poly.face_indices.reshape(-1, 3)
    p = poly.points[tri]
    p /= power_of_two_scale(p)  # unit normals only: no overflow at 1e150, no underflow at 1e-300
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    length = np.linalg.norm(cross, axis=1, keepdims=True)
    normals = np.divide(cross, length, out=np.zeros_like(cross), where=length > 0)
    mesh = meshio.Mesh(poly.points, [("triangle", tri)], cell_data={"facet_normals": [normals]})
    meshio.stl.write(str(path), mesh, binary=True)


# ============================================================================ OFF
def _read_off(path: Path) -> _Loaded:
    plyfile = _require("plyfile", "OFF")
    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError:
        raise MeshFileError("not an OFF file (not text)") from None
    lines = []
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].strip()
        if line:
            lines.append(line)
    if not lines or lines[0].split()[0] != "OFF":
        first = lines[0].split()[0][:20] if lines else ""
        if first.endswith("OFF"):
            raise MeshFileError(f"the OFF variant {first!r} is not supported, only plain OFF")
        raise MeshFileError("not an OFF file (it does not start with 'OFF')")
    head = lines[0].split()[1:]
    body_start = 1
    if not head:
        if len(lines) < 2:
            raise MeshFileError("the OFF file has no vertex/face count line")
        head = lines[1].split()
        body_start = 2
    try:
        if len(head) not in (2, 3):
            raise ValueError
        n_vertices, n_faces = int(head[0]), int(head[1])
        if n_vertices < 0 or n_faces < 0:
            raise ValueError
    except ValueError:
        raise MeshFileError(
            f"malformed OFF count line {' '.join(head)!r} (expected 'vertices faces edges')"
        ) from None
    body = lines[body_start:]
    body_bytes = sum(len(b) + 1 for b in body)
    # each vertex line needs at least "0 0 0\n", each face line at least "0\n"
    _check_claims(
        body_bytes,
        [(f"{n_vertices} vertices", n_vertices, 6), (f"{n_faces} faces", n_faces, 2)],
        0,
    )
    expected = n_vertices + n_faces
    if len(body) < expected:
        raise MeshFileError(
            f"the header declares {n_vertices} vertices and {n_faces} faces "
            f"({expected} lines) but there are only {len(body)} data lines (truncated)"
        )
    if len(body) > expected:
        raise MeshFileError(
            f"{len(body) - expected} unexpected lines after the {n_faces} declared faces"
        )
    try:
        points = (
            np.loadtxt(body[:n_vertices], dtype=np.float64, comments=None, ndmin=2)
            if n_vertices
            else np.zeros((0, 3))
        )
    except ValueError as exc:
        raise MeshFileError(f"malformed OFF vertex line: {exc}") from None
    if points.shape[1] != 3:
        raise MeshFileError(f"OFF vertex lines have {points.shape[1]} numbers, expected x y z")
    face_lines = body[n_vertices:]
    if not n_faces:
        return _Loaded(PolygonMesh(points, np.zeros(1, np.int64), np.zeros(0, np.int64)), {}, {})
    try:
        # faces of one size k: k + 1 integer columns, every line checked by numpy
        rows = np.loadtxt(face_lines, dtype=np.int64, comments=None, ndmin=2)
    except ValueError:
        rows = None
    if rows is not None:
        bad = np.flatnonzero(rows[:, 0] != rows.shape[1] - 1)
        if bad.size:
            raise MeshFileError(
                describe(
                    "OFF face lines",
                    int(bad.size),
                    first_indices(bad),
                    "declare a vertex count different from the indices they list",
                )
            )
        k = rows.shape[1] - 1
        offsets = np.arange(0, n_faces * k + 1, k, dtype=np.int64)
        return _Loaded(PolygonMesh(points, offsets, rows[:, 1:].ravel()), {}, {})
    # mixed face sizes: plyfile's ASCII list reader (an OFF face line is a PLY face line)
    header = (
        f"ply\nformat ascii 1.0\nelement face {n_faces}\n"
        "property list int int vertex_indices\nend_header\n"
    )
    try:
        data = plyfile.PlyData.read(_io.StringIO(header + "\n".join(face_lines) + "\n"))
    except plyfile.PlyElementParseError as exc:
        row = exc.row + 1 if exc.row is not None else "?"
        raise MeshFileError(f"malformed OFF face line (face {row}): {exc.message}") from None
    lists = data["face"].data["vertex_indices"]
    sizes = np.fromiter((len(r) for r in lists), dtype=np.int64, count=len(lists))
    offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
    indices = np.concatenate(list(lists)).astype(np.int64) if len(lists) else np.zeros(0, int)
    return _Loaded(PolygonMesh(points, offsets, indices), {}, {})


def _write_off(
    path: Path, poly: PolygonMesh, point_data: dict, face_data: dict, triangles: bool
) -> None:
    with open(path, "w", encoding="ascii", newline="\n") as fh:
        fh.write(f"OFF\n{poly.n_points} {poly.n_faces} 0\n")
        if poly.n_points:
            np.savetxt(fh, poly.points, fmt="%.17g %.17g %.17g")
        if poly.n_faces:
            sizes = poly.face_sizes
            counted = np.insert(poly.face_indices, poly.face_offsets[:-1], sizes)
            _write_rows(fh, "", poly.face_offsets + np.arange(poly.n_faces + 1), counted)


# ============================================================================ NPZ
def _npz_check(path: Path) -> None:
    """Refuse members whose ``.npy`` header claims more data than the archive holds."""
    try:
        archive = zipfile.ZipFile(path)
    except zipfile.BadZipFile:
        raise MeshFileError("not an NPZ file (not a zip archive)") from None
    with archive:
        for info in archive.infolist():
            if info.compress_type not in (zipfile.ZIP_STORED, zipfile.ZIP_DEFLATED):
                raise MeshFileError(f"member {info.filename!r} uses an unsupported compression")
            bound = info.compress_size * (
                1 if info.compress_type == zipfile.ZIP_STORED else _DEFLATE_MAX_RATIO
            )
            if info.file_size > bound + 1024:
                raise MeshFileError(f"member {info.filename!r} claims an impossible size")
            if not info.filename.endswith(".npy"):
                continue
            with archive.open(info) as fh:
                version = np.lib.format.read_magic(fh)
                if version == (1, 0):
                    shape, _, dtype = np.lib.format.read_array_header_1_0(fh)
                elif version == (2, 0):
                    shape, _, dtype = np.lib.format.read_array_header_2_0(fh)
                else:
                    raise MeshFileError(f"member {info.filename!r}: .npy version {version}")
                start = fh.tell()
            if dtype.hasobject:
                raise MeshFileError(f"member {info.filename!r} holds Python objects")
            claimed = math.prod(shape) * dtype.itemsize
            if claimed > info.file_size - start:
                raise MeshFileError(
                    f"member {info.filename!r} claims shape {shape} ({claimed} bytes) but "
                    f"holds only {info.file_size - start} bytes (truncated or corrupt)"
                )


def _int_array(archive: Any, key: str) -> np.ndarray:
    array = archive[key]
    if array.size and not np.issubdtype(array.dtype, np.integer):
        raise MeshFileError(f"array {key!r} has dtype {array.dtype}; integer indices expected")
    return array.astype(np.int64)


def _read_npz(path: Path) -> _Loaded:
    _npz_check(path)
    with np.load(path, allow_pickle=False) as archive:
        keys = set(archive.files)
        if "points" not in keys:
            raise MeshFileError(f"no 'points' array in the NPZ file (has {sorted(keys)})")
        points = archive["points"]
        if points.dtype.kind not in "fiu":
            raise MeshFileError(f"'points' has dtype {points.dtype}; numbers expected")
        if "faces" in keys:
            faces = _int_array(archive, "faces")
            if faces.ndim != 2:
                raise MeshFileError(f"'faces' must have shape (m, k), got {faces.shape}")
            m, k = faces.shape
            offsets = np.arange(0, m * k + 1, k, dtype=np.int64) if k else np.zeros(m + 1, np.int64)
            indices = faces.ravel()
        elif {"face_offsets", "face_indices"} <= keys:
            offsets = _int_array(archive, "face_offsets")
            indices = _int_array(archive, "face_indices")
        else:
            raise MeshFileError(
                "no 'faces' (or 'face_offsets' and 'face_indices') array in the NPZ file"
            )
        lines = _empty_csr()
        if {"line_offsets", "line_indices"} <= keys:
            lines = CSR(_int_array(archive, "line_offsets"), _int_array(archive, "line_indices"))
        point_data = {
            k[len("point_data.") :]: archive[k] for k in keys if k.startswith("point_data.")
        }
        face_data = {k[len("face_data.") :]: archive[k] for k in keys if k.startswith("face_data.")}
    poly = PolygonMesh(points, offsets, indices, lines)
    for what, data, n in (
        ("point_data", point_data, poly.n_points),
        ("face_data", face_data, poly.n_faces),
    ):
        for name, values in data.items():
            if values.ndim == 0 or values.shape[0] != n:
                raise MeshFileError(f"{what}.{name} has shape {values.shape}, expected ({n}, …)")
    return _Loaded(poly, point_data, face_data)


def _write_npz(
    path: Path, poly: PolygonMesh, point_data: dict, face_data: dict, triangles: bool
) -> None:
    arrays: dict[str, np.ndarray] = {"points": poly.points}
    if triangles:
        arrays["faces"] = poly.face_indices.reshape(-1, 3)
    else:
        arrays["face_offsets"] = poly.face_offsets
        arrays["face_indices"] = poly.face_indices
        if poly.n_lines:
            arrays["line_offsets"] = poly.lines.offsets
            arrays["line_indices"] = poly.lines.indices
    arrays.update({f"point_data.{k}": v for k, v in point_data.items()})
    arrays.update({f"face_data.{k}": v for k, v in face_data.items()})
    with open(path, "wb") as fh:  # a file object: numpy would append '.npz' to a name
        np.savez(fh, **arrays)


# ============================================================================ built-ins
for _fmt in (
    _Format(".ply", "PLY", _read_ply, _write_ply, lines=False),
    _Format(".obj", "OBJ", _read_obj, _write_obj, fields=False),
    _Format(".stl", "STL", _read_stl, _write_stl, fields=False, lines=False, triangles_only=True),
    _Format(".off", "OFF", _read_off, _write_off, fields=False, lines=False),
    _Format(".npz", "NPZ", _read_npz, _write_npz),
):
    _FORMATS[_fmt.suffix] = _fmt
del _fmt
