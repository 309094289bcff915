"""Polygon meshes as files hold them: :class:`PolygonMesh` (CSR faces and polylines).

Every reader of :mod:`core.io` returns one (with the fields it found, as :class:`Loaded`);
:meth:`PolygonMesh.to_trimesh` is the step to a validated triangle mesh.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import NamedTuple, cast

import numpy as np

from ..errors import (
    IndexOutOfRangeError,
    NonFiniteError,
    NonTriangleFaceError,
    ShapeError,
    describe_indices,
    describe_rows,
)
from ..mesh import TriMesh, points_array
from ..topology import CSR

__all__ = ["Loaded", "PolygonMesh", "empty_csr", "to_csr"]


def empty_csr() -> CSR:
    return CSR(np.zeros(1, dtype=np.int64), np.zeros(0, dtype=np.int64))


def _readonly(array: np.ndarray) -> np.ndarray:
    array.flags.writeable = False
    return array


def _check_csr(
    offsets: object, indices: object, n_points: int, what: str, min_size: int, copy: bool = True
) -> CSR:
    """Offsets and indices as read-only int64 arrays (copies unless ``copy`` is False and
    they already are int64), or the error that names what is wrong with them."""
    off = np.array(offsets, copy=copy) if copy else np.asarray(offsets)
    idx = np.array(indices, copy=copy) if copy else np.asarray(indices)
    for name, arr in (("offsets", off), ("indices", idx)):
        if arr.ndim != 1:
            raise ShapeError(f"{what} {name} must be one-dimensional, got shape {arr.shape}")
        if arr.size and not np.issubdtype(arr.dtype, np.integer):
            raise ShapeError(f"{what} {name} must be integers, got dtype {arr.dtype}")
    off = off.astype(np.int64, copy=False)
    idx = idx.astype(np.int64, copy=False)
    if off.size == 0 or off[0] != 0 or off[-1] != idx.size:
        raise ShapeError(
            f"{what} offsets must start at 0 and end at the number of indices ({idx.size})"
        )
    sizes = np.diff(off)
    if sizes.size and sizes.min() < min_size:
        bad = np.flatnonzero(sizes < min_size)
        raise ShapeError(describe_indices(what, bad, f"have fewer than {min_size} vertices"))
    # two reductions decide the common case; the mask is built only to name the rows
    if idx.size and (idx.min() < 0 or idx.max() >= n_points):
        outside = np.flatnonzero((idx < 0) | (idx >= n_points))
        raise IndexOutOfRangeError(
            describe_rows(
                what,
                off,
                outside,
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
    lines: CSR = field(default_factory=empty_csr)

    def __post_init__(self) -> None:
        self._check(copy=True)

    def _check(self, copy: bool) -> None:
        pts = points_array(self.points, copy)
        # NaN and inf propagate through min and max: two reductions, no (n, 3) temporary
        if pts.size and not (np.isfinite(pts.min()) and np.isfinite(pts.max())):
            bad = np.flatnonzero(~np.all(np.isfinite(pts), axis=1))
            raise NonFiniteError(describe_indices("vertices", bad, "have NaN or inf"))
        faces = _check_csr(self.face_offsets, self.face_indices, pts.shape[0], "faces", 3, copy)
        lines = self.lines if self.lines is not None else empty_csr()
        if not isinstance(lines, CSR):
            lines = CSR(*lines)
        lines = _check_csr(lines.offsets, lines.indices, pts.shape[0], "lines", 2, copy)
        object.__setattr__(self, "points", _readonly(pts))
        object.__setattr__(self, "face_offsets", faces.offsets)
        object.__setattr__(self, "face_indices", faces.indices)
        object.__setattr__(self, "lines", lines)

    # ------------------------------------------------------------------ construction
    @classmethod
    def adopt(
        cls,
        points: np.ndarray,
        face_offsets: np.ndarray,
        face_indices: np.ndarray,
        lines: CSR | None = None,
    ) -> PolygonMesh:
        """A reader's own, freshly made arrays, checked as the constructor checks them but
        kept without a copy (they become read-only): at 10⁶ faces the copies cost ~0.1 s
        and 60 MB. Nothing else may hold a reference to them."""
        poly = object.__new__(cls)
        object.__setattr__(poly, "points", points)
        object.__setattr__(poly, "face_offsets", face_offsets)
        object.__setattr__(poly, "face_indices", face_indices)
        object.__setattr__(poly, "lines", empty_csr() if lines is None else lines)
        poly._check(copy=False)
        return poly

    @classmethod
    def from_faces(
        cls,
        points: object,
        faces: object,
        lines: object | None = None,
    ) -> PolygonMesh:
        """From an ``(m, k)`` index array or a sequence of index sequences (any sizes)."""
        offsets, indices = to_csr(faces)
        line_csr = empty_csr() if lines is None else CSR(*to_csr(lines))
        # any array-like: __post_init__ converts it to (n, 3) float64 or raises ShapeError
        return cls(cast(np.ndarray, points), offsets, indices, line_csr)

    @classmethod
    def from_trimesh(cls, mesh: TriMesh) -> PolygonMesh:
        """The same points and faces, shared, not copied (a TriMesh is validated and its
        arrays are read-only, so no check of :meth:`__post_init__` can fail)."""
        m = mesh.n_faces
        offsets = np.arange(0, 3 * m + 1, 3, dtype=np.int64)
        offsets.flags.writeable = False
        poly = object.__new__(cls)
        object.__setattr__(poly, "points", mesh.points)
        object.__setattr__(poly, "face_offsets", offsets)
        object.__setattr__(poly, "face_indices", mesh.faces.ravel())
        object.__setattr__(poly, "lines", empty_csr())
        return poly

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
            distinct = [str(int(s)) for s in np.unique(sizes[bad])]
            found = ", ".join(
                distinct if len(distinct) <= 8 else [*distinct[:6], "…", distinct[-1]]
            )
            raise NonTriangleFaceError(
                describe_indices(
                    "faces",
                    bad,
                    f"of {self.n_faces} are not triangles (sizes {found})",
                    f"of {self.n_faces} is not a triangle (size {found})",
                )
                + "; a triangle mesh is required (read polygon meshes with core.io.read_polygons)"
            )
        # the arrays are read-only and this PolygonMesh's own: the mesh keeps them uncopied
        return TriMesh(self.points, self.face_indices.reshape(-1, 3), _share=True)

    def __repr__(self) -> str:
        sizes = np.unique(self.face_sizes).tolist() if self.n_faces else []
        return (
            f"PolygonMesh(n_points={self.n_points}, n_faces={self.n_faces}, "
            f"face_sizes={sizes}, n_lines={self.n_lines})"
        )


def to_csr(rows: object) -> tuple[np.ndarray, np.ndarray]:
    if isinstance(rows, CSR):
        return rows.offsets, rows.indices
    if isinstance(rows, np.ndarray) and rows.dtype != object:
        if rows.ndim != 2:
            raise ShapeError(f"index array must have shape (m, k), got {rows.shape}")
        m, k = rows.shape
        offsets = np.arange(0, m * k + 1, k, dtype=np.int64) if k else np.zeros(m + 1, np.int64)
        return offsets, rows.ravel()
    not_rows = "faces must be an (m, k) array or a sequence of index sequences"
    if not isinstance(rows, Iterable):
        raise ShapeError(not_rows)
    try:
        seqs = [np.asarray(r).ravel() for r in rows]
    except TypeError:  # a 0-d array is Iterable by type but cannot be iterated
        raise ShapeError(not_rows) from None
    sizes = np.array([s.size for s in seqs], dtype=np.int64)
    offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
    indices = np.concatenate(seqs) if seqs else np.zeros(0, dtype=np.int64)
    return offsets, indices


class Loaded(NamedTuple):
    """What a reader found: the polygons and the per-point and per-face fields."""

    polygons: PolygonMesh
    point_data: dict[str, np.ndarray]
    face_data: dict[str, np.ndarray]
