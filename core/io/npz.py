"""NPZ with numpy (``allow_pickle=False``), each member's ``.npy`` header checked first.

Schema: ``points`` (n, 3); ``faces`` (m, 3) for triangle meshes, or ``face_offsets`` and
``face_indices`` (CSR) for polygons, ``line_offsets``/``line_indices`` for polylines;
``point_data.<name>`` and ``face_data.<name>`` for fields.
"""

from __future__ import annotations

import math
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import MeshFileError
from ..topology import CSR
from .polygons import Loaded, PolygonMesh, empty_csr

__all__ = ["check_npz_members", "read_npz", "write_npz"]

DEFLATE_MAX_RATIO = 1100
"""Upper bound of DEFLATE's compression ratio (≈1032:1), used to bound NPZ member sizes."""


def check_npz_members(path: Path) -> None:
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
                1 if info.compress_type == zipfile.ZIP_STORED else DEFLATE_MAX_RATIO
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


def read_npz(path: Path) -> Loaded:
    check_npz_members(path)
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
        lines = empty_csr()
        if {"line_offsets", "line_indices"} <= keys:
            lines = CSR(_int_array(archive, "line_offsets"), _int_array(archive, "line_indices"))
        point_data = {
            k[len("point_data.") :]: archive[k] for k in keys if k.startswith("point_data.")
        }
        face_data = {k[len("face_data.") :]: archive[k] for k in keys if k.startswith("face_data.")}
    poly = PolygonMesh.adopt(points, offsets, indices, lines)
    for what, data, n in (
        ("point_data", point_data, poly.n_points),
        ("face_data", face_data, poly.n_faces),
    ):
        for name, values in data.items():
            if values.ndim == 0 or values.shape[0] != n:
                raise MeshFileError(f"{what}.{name} has shape {values.shape}, expected ({n}, …)")
    return Loaded(poly, point_data, face_data)


def write_npz(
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
    arrays = {name: np.asarray(value) for name, value in arrays.items()}
    pickled = sorted(name for name, value in arrays.items() if value.dtype.hasobject)
    if pickled:  # (np.savez would pickle them; numpy < 2.1 has no allow_pickle to refuse it)
        raise TypeError(f"write_npz: arrays of Python objects cannot be written: {pickled}")
    with open(path, "wb") as fh:  # a file object: numpy would append '.npz' to a name
        np.savez(fh, **arrays)  # type: ignore[arg-type]  # (numpy >= 2.1 stubs: allow_pickle)
