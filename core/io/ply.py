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
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from core.errors import MeshFileError, ParameterError
from core.io.files import check_claims, require
from core.io.polygons import Loaded, PolygonMesh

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
    plyfile = require("plyfile", "PLY")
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
    sizes = poly.face_sizes
    m = poly.n_faces
    len_type = "u1" if m == 0 or sizes.max() <= 255 else "<i4"
    uniform = m > 0 and bool(np.all(sizes == sizes[0]))
    if uniform:
        k = int(sizes[0])
        face = np.empty(0, dtype=[("vertex_indices", "<i4", (k,)), *fields])  # header only
    else:
        face = np.empty(m, dtype=[("vertex_indices", object), *fields])
        rows = np.split(poly.face_indices.astype("<i4"), poly.face_offsets[1:-1]) if m else []
        for f, row in enumerate(rows):
            face[f]["vertex_indices"] = row
    if not uniform:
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
    packed["vertex_indices"] = poly.face_indices.reshape(m, k)
    for name, values in face_data.items():
        packed[name] = values
    # the face element was described with no rows (the rows are packed above, not
    # copied into plyfile's array too): its count line is set to the real count
    header = ply.header.replace("\nelement face 0\n", f"\nelement face {m}\n", 1)
    if f"\nelement face {m}\n" not in header:  # pragma: no cover - plyfile's format changed
        raise MeshFileError("cannot write the PLY header (unexpected plyfile header)")
    with open(path, "wb") as fh:
        fh.write(header.encode("ascii") + b"\n")
        np.ascontiguousarray(vertex).tofile(fh)  # (the array's bytes, no copy)
        packed.tofile(fh)
