"""STL through meshio (ASCII and binary), with the checks meshio does not make.

meshio merges exactly equal vertices with ``np.unique``. Its binary/ASCII guess falls back to
ASCII on a size mismatch and then returned an empty mesh for a truncated binary file, so the
size (84 + 50 n bytes) or the ``solid`` keyword is checked here first.

Writing: binary, float32 (by meshio); coordinates float32 cannot hold, beyond ±3.4e38 or
below 1.2e-38, are refused rather than written as inf or 0.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from core.errors import MeshFileError, describe, first_indices
from core.io.files import require
from core.io.polygons import Loaded, PolygonMesh
from core.numeric import power_of_two_scale

__all__ = ["read_stl", "write_stl"]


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
    with np.errstate(over="ignore"):  # meshio's size test multiplies a uint32
        mesh = meshio.stl.read(str(path))
    points = np.asarray(mesh.points, dtype=np.float64).reshape(-1, 3)
    blocks = [np.asarray(c.data) for c in mesh.cells if c.type == "triangle"]
    tri = np.concatenate(blocks) if blocks else np.zeros((0, 3), dtype=np.int64)
    m = tri.shape[0]
    return Loaded(PolygonMesh(points, np.arange(0, 3 * m + 1, 3), tri.ravel()), {}, {})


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


def write_stl(
    path: Path, poly: PolygonMesh, point_data: dict, face_data: dict, triangles: bool
) -> None:
    meshio = require("meshio", "STL")
    _check_float32_range(poly.points, "STL")
    tri = poly.face_indices.reshape(-1, 3)
    p = poly.points[tri]
    p /= power_of_two_scale(p)  # unit normals only: no overflow at 1e150, no underflow at 1e-300
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    length = np.linalg.norm(cross, axis=1, keepdims=True)
    normals = np.divide(cross, length, out=np.zeros_like(cross), where=length > 0)
    mesh = meshio.Mesh(poly.points, [("triangle", tri)], cell_data={"facet_normals": [normals]})
    meshio.stl.write(str(path), mesh, binary=True)
