"""STL (ASCII and binary) read and written (binary) by numpy.

Reading joins triangle corners at equal positions into vertices, numbered in order of first
appearance (:func:`equal_rows`). meshio's reader joined them with ``np.unique`` on the
corner rows, 5.8 s of its 7 s for 1.5·10⁶ triangles; its binary/ASCII guess fell back to
ASCII on a size mismatch and then returned an empty mesh for a truncated binary file, so
the size (84 + 50 n bytes) or the ``solid`` keyword is checked here first.

Writing: binary, float32 (the facet records of :data:`FACET` in one array; meshio's writer
took 0.76 s of 1.2 s at 1.5·10⁶ triangles); coordinates float32 cannot hold, beyond ±3.4e38
or below 1.2e-38, are refused rather than written as inf or 0.
"""

from __future__ import annotations

import os
import warnings
from pathlib import Path

import numpy as np

from ..errors import MeshFileError, describe_indices
from ..numeric import power_of_two_scale
from .polygons import Loaded, PolygonMesh

__all__ = [
    "MERGE_NOTE",
    "CoincidentVerticesWarning",
    "coincident_vertices",
    "equal_rows",
    "read_stl",
    "write_stl",
]


FACET = np.dtype([("normal", "<f4", (3,)), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
"""A binary STL facet record (50 bytes)."""
HEADER = b"binary STL written by mesh-duality (core.io)".ljust(80, b" ")
"""The 80 header bytes of a written file (never starting with ``solid``, which readers
take for ASCII STL)."""


def read_stl(path: Path) -> Loaded:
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
    if binary:  # 50-byte records after the 84-byte header: float32 corners at 12..48
        facets = np.fromfile(path, dtype=FACET, count=claimed, offset=84)
        corners = facets["corners"].reshape(-1, 3)
        first, inverse = equal_rows(corners)
        points = corners[first].astype(np.float64)
        tri = inverse.reshape(-1, 3)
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
    first, inverse = equal_rows(corners)
    return corners[first], inverse.reshape(-1, 3)


def coincident_vertices(points: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(p, 2) pairs of distinct used vertices at the same position (first of each group).

    STL stores only the corners of each triangle, so a reader joins corners at equal
    positions: each pair here would come back as one vertex.
    """
    used = np.zeros(points.shape[0], dtype=bool)
    used[np.asarray(faces).ravel()] = True
    used = np.flatnonzero(used)
    first, inverse = equal_rows(points[used])
    repeated = np.flatnonzero(first[inverse] != np.arange(used.size))
    return np.column_stack([used[first[inverse[repeated]]], used[repeated]]).astype(np.int64)


HASH_FACTORS = tuple(
    np.uint64(factor) for factor in (0x9E3779B97F4A7C15, 0xC2B2AE3D27D4EB4F, 0x165667B19E3779F9)
)
"""Odd 64-bit multipliers mixing a row's three coordinate bit patterns into one hash."""


def equal_rows(rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The groups of equal rows of a float (n, 3) array (−0 equals +0; no NaN expected):
    ``first``, the index of each group's first row, ascending, and ``inverse``, the group
    of each row, so that ``rows[first][inverse]`` equals ``rows``: what an STL reader
    joins, numbered in order of first appearance.

    One stable sort of a 64-bit hash of each row's bit patterns (np.unique on the rows
    sorted them as records: 5.8 s for 4.5·10⁶ corners, this 0.5 s); should two different
    rows share a hash, np.unique's exact sort instead."""
    n = rows.shape[0]
    if n == 0:
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
    same = np.ascontiguousarray(rows + rows.dtype.type(0))  # -0 -> +0
    words = same.view(np.uint32 if same.dtype.itemsize == 4 else np.uint64).astype(np.uint64)
    mixed = words[:, 0] * HASH_FACTORS[0]
    mixed ^= words[:, 1] * HASH_FACTORS[1]
    mixed ^= words[:, 2] * HASH_FACTORS[2]
    mixed ^= mixed >> np.uint64(29)
    order = np.argsort(mixed, kind="stable")
    ranked = words[order]
    starts = np.ones(n, dtype=bool)
    starts[1:] = np.any(ranked[1:] != ranked[:-1], axis=1)
    hashed = mixed[order]
    if np.any(starts[1:] & (hashed[1:] == hashed[:-1])):  # two rows, one hash: exact sort
        _, group_first, group = np.unique(same, axis=0, return_index=True, return_inverse=True)
        group = group.ravel()
    else:
        group_first = order[starts]  # (stable: each group's smallest index comes first)
        group = np.empty(n, dtype=np.int64)
        group[order] = np.cumsum(starts) - 1
    by_appearance = np.argsort(group_first)
    renumbered = np.empty_like(by_appearance)
    renumbered[by_appearance] = np.arange(by_appearance.size)
    return group_first[by_appearance].astype(np.int64), renumbered[group].astype(np.int64)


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
    facets = np.zeros(tri.shape[0], dtype=FACET)  # (attribute bytes 0)
    facets["corners"] = p
    p /= power_of_two_scale(p)  # unit normals only: no overflow at 1e150, no underflow at 1e-300
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    length = np.linalg.norm(cross, axis=1, keepdims=True)
    facets["normal"] = np.divide(cross, length, out=np.zeros_like(cross), where=length > 0)
    with open(path, "wb") as fh:
        fh.write(HEADER)
        fh.write(np.array(tri.shape[0], dtype="<u4").tobytes())
        facets.tofile(fh)
