"""OBJ through tinyobjloader (untriangulated), coordinates re-read exactly with numpy.

tinyobjloader resolves negative (relative) indices, keeps ``l`` polylines, polygons and
``v/vt/vn`` faces; meshio turned ``f -3 -2 -1`` into wrong indices, dropped ``l`` and failed
when there are fewer ``vn`` than ``v``; trimesh triangulates quads. Its float parser is not
correctly rounded (``0.75`` gave ``0.7500000000000001``) and reads ``abc`` as 0, so the ``v``
coordinates are re-read with numpy.loadtxt and cross-checked (count and values). OBJ declares
no counts: a file cut at a line break cannot be told from a shorter one by any reader.

Writing: ``%.17g`` text (exact round trip of float64).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import MeshFileError, describe_indices
from ..topology import CSR
from .files import require, write_text_mesh
from .polygons import Loaded, PolygonMesh

__all__ = ["obj_coordinates", "read_obj", "write_obj"]

_OBJ_FATAL_WARNINGS = ("Degenerated face", "invalid vertex index")


def read_obj(path: Path) -> Loaded:
    tinyobj = require("tinyobjloader", "OBJ")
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
    points = obj_coordinates(path, np.array(reader.GetAttrib().vertices).reshape(-1, 3))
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
    return Loaded(PolygonMesh.adopt(points, offsets, indices, lines), {}, {})


def obj_coordinates(path: Path, parsed: np.ndarray) -> np.ndarray:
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
        raise MeshFileError(describe_indices("vertices", bad, "were read inconsistently"))
    return points


def write_obj(
    path: Path, poly: PolygonMesh, point_data: dict, face_data: dict, triangles: bool
) -> None:
    header = (
        f"# written by mesh-duality (core.io): {poly.n_points} vertices, "
        f"{poly.n_faces} faces, {poly.n_lines} polylines\n"
    )
    rows = [
        ("f", poly.face_offsets, poly.face_indices + 1),
        ("l", poly.lines.offsets, poly.lines.indices + 1),
    ]
    write_text_mesh(path, header, poly.points, "v", rows)
