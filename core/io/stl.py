"""STL through meshio (ASCII and binary), with the checks meshio does not make.

meshio merges exactly equal vertices with ``np.unique``. Its binary/ASCII guess falls back to
ASCII on a size mismatch and then returned an empty mesh for a truncated binary file, so the
size (84 + 50 n bytes) or the ``solid`` keyword is checked here first.

Writing: binary, float32 (by meshio); coordinates float32 cannot hold, beyond ±3.4e38 or
below 1.2e-38, are refused rather than written as inf or 0.
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path

import numpy as np

from core.errors import MeshFileError, describe_indices
from core.io.files import require
from core.io.polygons import Loaded, PolygonMesh
from core.numeric import power_of_two_scale

__all__ = [
    "MERGE_NOTE",
    "CoincidentVerticesWarning",
    "coincident_vertices",
    "read_stl",
    "write_stl",
]


def read_stl(path: Path) -> Loaded:
    meshio = require("meshio", "STL")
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
    if binary:
        with np.errstate(over="ignore"):  # meshio's size test multiplies a uint32
            mesh = meshio.stl.read(str(path))
        points = np.asarray(mesh.points, dtype=np.float64).reshape(-1, 3)
        blocks = [np.asarray(c.data) for c in mesh.cells if c.type == "triangle"]
        tri = np.concatenate(blocks) if blocks else np.zeros((0, 3), dtype=np.int64)
    else:
        points, tri = _read_ascii(path)
    m = tri.shape[0]
    return Loaded(PolygonMesh.adopt(points, np.arange(0, 3 * m + 1, 3), tri.ravel()), {}, {})


def _read_ascii(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Corners of ASCII STL facets, merged where they are equal (like meshio's binary read).

    The file is split into words at any whitespace, so blank lines (trimesh writes one
    before ``endsolid``) and indentation do not matter; every ``facet`` must have one
    ``endfacet`` and three ``vertex`` lines of three numbers.
    """
    words = np.array(path.read_bytes().lower().split())
    n_facets = int(np.count_nonzero(words == b"facet"))
    n_ends = int(np.count_nonzero(words == b"endfacet"))
    where = np.flatnonzero(words == b"vertex")
    if n_ends != n_facets or where.size != 3 * n_facets:
        raise MeshFileError(
            f"malformed ASCII STL: {n_facets} 'facet', {n_ends} 'endfacet' and "
            f"{where.size} 'vertex' lines (every facet is a triangle: 3 vertex lines)"
        )
    if where.size and where[-1] + 3 >= words.size:
        raise MeshFileError("malformed ASCII STL: the last 'vertex' line has fewer than 3 numbers")
    try:
        corners = words[where[:, None] + np.arange(1, 4)].astype(np.float64)
    except ValueError as exc:
        raise MeshFileError(f"malformed ASCII STL vertex line: {exc}") from None
    points, inverse = np.unique(corners, axis=0, return_inverse=True)
    return points, inverse.reshape(-1, 3).astype(np.int64)


def coincident_vertices(points: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(p, 2) pairs of distinct used vertices at the same position (first of each group).

    STL stores only the corners of each triangle, so a reader joins corners at equal
    positions: each pair here would come back as one vertex.
    """
    used = np.zeros(points.shape[0], dtype=bool)
    used[np.asarray(faces).ravel()] = True
    used = np.flatnonzero(used)
    if used.size < 2:
        return np.zeros((0, 2), dtype=np.int64)
    # equal positions are equal bit patterns once -0 is +0 (a mesh has no NaN): sort the
    # (x, y) bits packed into one integer, then z; a stable sort keeps each group's first
    # vertex (the smallest index) first
    same = np.ascontiguousarray(points[used] + points.dtype.type(0))
    keys: list[np.ndarray]
    if same.dtype.itemsize == 4:
        bits = same.view(np.uint32).astype(np.uint64)
        keys = [np.bitwise_or(np.left_shift(bits[:, 0], np.uint64(32)), bits[:, 1]), bits[:, 2]]
    else:
        bits = same.view(np.uint64)
        keys = [bits[:, 0], bits[:, 1], bits[:, 2]]
    order = np.lexsort(keys[::-1])
    equal = np.ones(order.size - 1, dtype=bool)
    for key in keys:
        ranked = key[order]
        equal &= ranked[1:] == ranked[:-1]
    repeated = np.flatnonzero(equal) + 1  # positions in ``order`` of a group's later vertex
    if repeated.size == 0:
        return np.zeros((0, 2), dtype=np.int64)
    first = np.maximum.accumulate(np.where(np.append(True, ~equal), np.arange(order.size), 0))
    pairs = np.column_stack([used[order[first[repeated]]], used[order[repeated]]])
    return pairs[np.argsort(pairs[:, 1], kind="stable")].astype(np.int64)


class CoincidentVerticesWarning(UserWarning):
    """A mesh written to STL has distinct vertices at one position (they will merge)."""


MERGE_NOTE = (
    "STL keeps no vertex indices: its reader joins triangle corners at equal positions, so "
    "distinct vertices that share a position become one (write .ply, .obj, .off or .npz "
    "to keep them apart)"
)


def _check_float32_range(points: np.ndarray, fmt: str) -> None:
    """Refuse a mesh a float32 file would turn into inf or 0 (silently, otherwise)."""
    f32 = np.finfo(np.float32)
    instead = "; write .ply, .obj, .off or .npz (float64) instead"
    magnitude = np.abs(points)
    beyond = np.flatnonzero(np.any(magnitude > f32.max, axis=1))
    if beyond.size:
        raise MeshFileError(
            describe_indices(
                "vertices",
                beyond,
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


def write_stl(
    path: Path, poly: PolygonMesh, point_data: dict, face_data: dict, triangles: bool
) -> None:
    meshio = require("meshio", "STL")
    _check_float32_range(poly.points, "STL")
    tri = poly.face_indices.reshape(-1, 3)
    pairs = coincident_vertices(poly.points.astype(np.float32), tri)
    if pairs.size:
        a, b = pairs[0]
        more = f" (and {pairs.shape[0] - 1} more)" if pairs.shape[0] > 1 else ""
        warnings.warn(
            CoincidentVerticesWarning(
                f"STL keeps no vertex indices: vertices {a} and {b}{more} have the same "
                "float32 position and will be read back as one vertex (write .ply, .obj, "
                ".off or .npz to keep them apart)"
            ),
            stacklevel=2,
        )
    p = poly.points[tri]
    p /= power_of_two_scale(p)  # unit normals only: no overflow at 1e150, no underflow at 1e-300
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    length = np.linalg.norm(cross, axis=1, keepdims=True)
    normals = np.divide(cross, length, out=np.zeros_like(cross), where=length > 0)
    mesh = meshio.Mesh(poly.points, [("triangle", tri)], cell_data={"facet_normals": [normals]})
    meshio.stl.write(str(path), mesh, binary=True)
