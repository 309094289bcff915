"""PLY through plyfile: polygons in file order, extra scalar properties as fields.

plyfile reports truncated or short element data in ASCII and binary files and keeps mixed
polygons in file order; meshio silently returned 6 of 100 claimed faces of a binary PLY and
regroups mixed faces by size, trimesh triangulates and accepts truncated ASCII. The header's
element counts are checked against the file size first (:func:`read_ply_header`).

Writing: binary little-endian, float64 coordinates, extra scalar properties (plyfile writes
the header; uniform faces are packed with numpy since plyfile loops over list rows in Python).
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from ..errors import MeshFileError, ParameterError
from .files import check_claims, require
from .polygons import Loaded, PolygonMesh

__all__ = ["PlyHeader", "read_ply", "read_ply_header", "write_ply"]

HEADER_PEEK = 1 << 20
"""Bytes read to find the end of a PLY header."""

_PLY_SIZES = {
    "char": 1, "int8": 1, "uchar": 1, "uint8": 1,
    "short": 2, "int16": 2, "ushort": 2, "uint16": 2,
    "int": 4, "int32": 4, "uint": 4, "uint32": 4,
    "float": 4, "float32": 4, "double": 8, "float64": 8,
}  # fmt: skip
_PLY_INDEX_NAMES = ("vertex_indices", "vertex_index")


class PlyHeader(NamedTuple):
    binary: bool
    counts: dict[str, int]
    face_list: str | None


def read_ply_header(path: Path, size: int) -> PlyHeader:
    """Peek at the header: element counts against the file size, list property of faces."""
    with open(path, "rb") as fh:
        head = fh.read(HEADER_PEEK)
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
                return PlyHeader(binary, {}, None)  # let plyfile report it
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
    check_claims(size, claims, start)
    return PlyHeader(binary, {e[0]: e[1] for e in elements}, face_list)


def read_ply(path: Path) -> Loaded:
    plyfile = require("plyfile", "PLY")
    header = read_ply_header(path, os.stat(path).st_size)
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
    return Loaded(PolygonMesh.adopt(points, offsets, indices), point_data, face_data)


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


def write_ply(
    path: Path, poly: PolygonMesh, point_data: dict, face_data: dict, triangles: bool
) -> None:
    if poly.n_points > np.iinfo(np.int32).max:
        raise MeshFileError("PLY indices are 32-bit; too many vertices")
    vdtype: list[tuple[str, str | np.dtype]] = [("x", "<f8"), ("y", "<f8"), ("z", "<f8")]
    vdtype += [(n, _ply_field_dtype(n, a)) for n, a in point_data.items()]
    if point_data:
        vertex = np.empty(poly.n_points, dtype=vdtype)
        for c, column in zip("xyz", poly.points.T, strict=True):
            vertex[c] = column
        for name, values in point_data.items():
            vertex[name] = values
    else:  # x, y, z doubles alone: the point array's own bytes, no copy
        vertex = np.ascontiguousarray(poly.points, dtype="<f8").view(vdtype).ravel()
    fields = [(n, _ply_field_dtype(n, a)) for n, a in face_data.items()]
    len_type = "u1" if _largest_face(poly.face_offsets) <= 255 else "<i4"
    rows = packed_list_chunks(poly.face_offsets, poly.face_indices, len_type, fields, face_data)
    comments = ["written by mesh-duality (core.io)"]
    write_binary_ply(path, vertex, rows, poly.n_faces, len_type, fields, comments)


def _largest_face(offsets: np.ndarray) -> int:
    """The largest face size (0 without faces), from ``CHUNK_ROWS`` offsets at a time."""
    n_rows = offsets.shape[0] - 1
    return max(
        (int(np.diff(offsets[s : s + CHUNK_ROWS + 1]).max()) for s in range(0, n_rows, CHUNK_ROWS)),
        default=0,
    )


def pack_list_rows(
    offsets: np.ndarray,
    indices: np.ndarray,
    len_type: str,
    fields: Sequence[tuple[str, Any]] | None = None,
    values: dict | None = None,
) -> np.ndarray:
    """The bytes of binary little-endian PLY ``face`` rows: each row's count
    (``len_type``), its ``indices[offsets[r]:offsets[r + 1]]`` as ``<i4``, then its
    ``fields`` (name, dtype) taken from ``values``. Rows of one size are packed together
    by numpy (plyfile writes list rows one at a time in Python); rows of several sizes are
    then placed at their byte offsets, in row order."""
    fields = fields or []
    values = values or {}
    sizes = np.diff(offsets)
    kinds = np.flatnonzero(np.bincount(sizes))

    def packed(rows: np.ndarray | None, k: int) -> np.ndarray:
        n_rows = sizes.shape[0] if rows is None else rows.shape[0]
        row = np.empty(n_rows, dtype=[("count", len_type), ("i", "<i4", (k,)), *fields])
        row["count"] = k
        if rows is None:  # rows of one size: the indices in order, cast in place
            row["i"] = indices[offsets[0] : offsets[-1]].reshape(n_rows, k)
        else:
            row["i"] = indices[offsets[rows][:, None] + np.arange(k)]
        for name, _ in fields:
            column = np.asarray(values[name])
            row[name] = column if rows is None else column[rows]
        return row

    if kinds.size <= 1:
        return packed(None, int(kinds[0]) if kinds.size else 0)
    extra = np.dtype([("count", len_type), *fields]).itemsize
    starts = np.zeros(sizes.shape[0] + 1, dtype=np.int64)
    np.cumsum(extra + 4 * sizes, out=starts[1:])
    data = np.empty(int(starts[-1]), dtype=np.uint8)
    for k in kinds.tolist():
        rows = np.flatnonzero(sizes == k)
        row_bytes = packed(rows, k).view(np.uint8).reshape(rows.shape[0], -1)
        data[starts[rows][:, None] + np.arange(row_bytes.shape[1])] = row_bytes
    return data


CHUNK_ROWS = 1 << 17
"""Rows packed at a time by :func:`packed_list_chunks` (1.7 MB of triangle rows)."""


def packed_list_chunks(
    offsets: np.ndarray,
    indices: np.ndarray,
    len_type: str,
    fields: Sequence[tuple[str, Any]] | None = None,
    values: dict | None = None,
    chunk_rows: int | None = None,
) -> Iterator[np.ndarray]:
    """The bytes of :func:`pack_list_rows`, ``chunk_rows`` rows at a time (their
    concatenation is its array), so that a writer holds one chunk, not a copy of every
    face (``chunk_rows``: :data:`CHUNK_ROWS` unless given)."""
    values = values or {}
    n_rows = offsets.shape[0] - 1
    step = chunk_rows or CHUNK_ROWS
    for start in range(0, max(n_rows, 1), step):
        stop = min(start + step, n_rows)
        part = offsets[start : stop + 1]
        yield pack_list_rows(
            part - part[0],
            indices[part[0] : part[-1]],
            len_type,
            fields,
            {name: np.asarray(values[name])[start:stop] for name, _ in fields or []},
        )


def write_binary_ply(
    path: Path,
    vertex: np.ndarray,
    face_rows: np.ndarray | Iterable[np.ndarray],
    n_faces: int,
    len_type: str,
    fields: Sequence[tuple[str, Any]],
    comments: list[str],
) -> None:
    """A binary little-endian PLY file of ``vertex`` (a structured array) and ``n_faces``
    rows packed by :func:`pack_list_rows` (one array, or its chunks in order: see
    :func:`packed_list_chunks`), under plyfile's header for them."""
    plyfile = require("plyfile", "PLY")
    face = np.empty(0, dtype=[("vertex_indices", object), *fields])  # the header's types
    elements = [
        plyfile.PlyElement.describe(vertex, "vertex"),
        # (plyfile names types without a byte order: the file's is given below)
        plyfile.PlyElement.describe(face, "face", len_types={"vertex_indices": len_type[-2:]}),
    ]
    ply = plyfile.PlyData(elements, text=False, byte_order="<", comments=comments)
    # the face element was described with no rows (they are packed already): its count
    # line is set to the real count
    header = ply.header.replace("\nelement face 0\n", f"\nelement face {n_faces}\n", 1)
    if f"\nelement face {n_faces}\n" not in header:  # pragma: no cover - plyfile changed
        raise MeshFileError("cannot write the PLY header (unexpected plyfile header)")
    with open(path, "wb") as fh:
        fh.write(header.encode("ascii") + b"\n")
        np.ascontiguousarray(vertex).tofile(fh)  # (the array's bytes, no copy)
        for rows in [face_rows] if isinstance(face_rows, np.ndarray) else face_rows:
            rows.tofile(fh)
