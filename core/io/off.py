"""OFF with numpy (one face size) or plyfile's strict ASCII list reader (mixed sizes).

numpy.loadtxt (its C reader checks every line's number of columns) reads the vertices and
faces of one size; faces of mixed sizes go to plyfile's strict ASCII list reader under a PLY
header made from the OFF counts (an OFF face line is a PLY face line). meshio's OFF reader
rejects quads; trimesh triangulates them and accepted a file with fewer faces than declared.

Writing: ``%.17g`` text.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from core.errors import MeshFileError, describe, first_indices
from core.io.files import check_claims, require, write_index_rows
from core.io.polygons import Loaded, PolygonMesh

__all__ = ["read_off", "write_off"]


def read_off(path: Path) -> Loaded:
    plyfile = require("plyfile", "OFF")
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
    check_claims(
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
        return Loaded(PolygonMesh(points, np.zeros(1, np.int64), np.zeros(0, np.int64)), {}, {})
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
        return Loaded(PolygonMesh(points, offsets, rows[:, 1:].ravel()), {}, {})
    # mixed face sizes: plyfile's ASCII list reader (an OFF face line is a PLY face line)
    header = (
        f"ply\nformat ascii 1.0\nelement face {n_faces}\n"
        "property list int int vertex_indices\nend_header\n"
    )
    try:
        data = plyfile.PlyData.read(io.StringIO(header + "\n".join(face_lines) + "\n"))
    except plyfile.PlyElementParseError as exc:
        row = exc.row + 1 if exc.row is not None else "?"
        raise MeshFileError(f"malformed OFF face line (face {row}): {exc.message}") from None
    lists = data["face"].data["vertex_indices"]
    sizes = np.fromiter((len(r) for r in lists), dtype=np.int64, count=len(lists))
    offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
    indices = np.concatenate(list(lists)).astype(np.int64) if len(lists) else np.zeros(0, int)
    return Loaded(PolygonMesh(points, offsets, indices), {}, {})


def write_off(
    path: Path, poly: PolygonMesh, point_data: dict, face_data: dict, triangles: bool
) -> None:
    with open(path, "w", encoding="ascii", newline="\n") as fh:
        fh.write(f"OFF\n{poly.n_points} {poly.n_faces} 0\n")
        if poly.n_points:
            np.savetxt(fh, poly.points, fmt="%.17g %.17g %.17g")
        if poly.n_faces:
            sizes = poly.face_sizes
            counted = np.insert(poly.face_indices, poly.face_offsets[:-1], sizes)
            write_index_rows(fh, "", poly.face_offsets + np.arange(poly.n_faces + 1), counted)
