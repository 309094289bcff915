"""OFF and its variants COFF, NOFF, CNOFF, STOFF, read with numpy.

numpy.loadtxt (its C reader checks every line's number of columns) reads the vertices and
faces of one size; faces of mixed sizes or with per-face colours are split into numbers
once and checked line by line with array operations (count, indices, colour). meshio's OFF
reader rejects quads; trimesh triangulates them and accepted a file with fewer faces than
declared. Per-vertex normals, colours and texture coordinates and per-face colours are
returned as fields (``nx ny nz``, ``red green blue [alpha]``, ``s t``), as PLY names them.
More face lines than the header declares (CGAL's ``prim.off`` declares 7 of its 8) are all
read, with a :class:`FaceCountWarning`, when each is a face line; fewer are refused.

Writing: ``%.17g`` text.
"""

from __future__ import annotations

import itertools
import re
import warnings
from pathlib import Path

import numpy as np

from ..errors import MeshFileError, describe_indices, describe_rows
from .files import check_claims, write_text_mesh
from .polygons import Loaded, PolygonMesh

__all__ = ["FaceCountWarning", "read_off", "write_off"]


_VARIANT = re.compile(r"(ST)?(C)?(N)?(4)?(n)?OFF")
_COLOUR_NAMES = ("red", "green", "blue", "alpha")
_COMMENT = re.compile(r"#[^\r\n]*")
"""A comment: from ``#`` to the end of its line."""


def read_off(path: Path) -> Loaded:
    """Read OFF and its variants ``[ST][C][N]OFF`` (texture, colour, normal per vertex).

    A vertex line is ``x y z [nx ny nz] [colour] [s t]`` (Geomview's order), the colour 3 or
    4 numbers; a face line is ``k i_0 … i_{k-1} [colour]``, the colour 0, 3 or 4 numbers (a
    single colour-map index is refused: ``3 0 1 2 3`` may as well be a miscounted quad).
    Normals (``nx ny nz``), colours (``red green blue [alpha]``) and texture coordinates
    (``s t``) are returned as point or face fields. ``4OFF``, ``nOFF`` and binary OFF are
    refused. Faces are counted from 0 in every message.
    """
    try:
        text = path.read_bytes().decode("utf-8-sig")  # (a leading byte-order mark is dropped)
    except UnicodeDecodeError:
        raise MeshFileError("not an OFF file (not text)") from None
    if "#" in text:
        text = _COMMENT.sub("", text)
    # the lines stripped, blank ones left out: C iterations (map, filter), no Python step
    # per line (0.57 s → 0.3 s for 2.2·10⁶ lines)
    lines = list(filter(None, map(str.strip, text.splitlines())))
    keyword = lines[0].split()[0] if lines else ""
    variant = _VARIANT.fullmatch(keyword)
    if variant is None:
        raise MeshFileError("not an OFF file (it does not start with 'OFF')")
    texture, colour, normal, four, n_dim = (bool(g) for g in variant.groups())
    if four or n_dim:
        raise MeshFileError(
            f"the OFF variant {keyword!r} (vertices of 4 or n dimensions) is not supported; "
            "OFF, COFF, NOFF, CNOFF and STOFF are"
        )
    head = lines[0].split()[1:]
    body_start = 1
    if head[:1] == ["BINARY"]:
        raise MeshFileError(f"binary {keyword} is not supported, only text (ASCII) OFF")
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
    body_bytes = sum(map(len, body)) + len(body)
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
    points, point_data = _vertices(body[:n_vertices], keyword, texture, colour, normal)
    if len(body) > expected:  # more face lines than declared: read them if they are faces
        extra = len(body) - expected
        try:
            offsets, indices, face_data = _faces(body[n_vertices:])
        except MeshFileError:
            raise MeshFileError(
                f"{extra} unexpected lines after the {n_faces} declared faces"
            ) from None
        read = n_faces + extra
        warnings.warn(
            FaceCountWarning(
                f"{path.name}: the header declares {n_faces} faces but {read} face lines "
                f"follow: all {read} are read"
            ),
            stacklevel=2,
        )
        return Loaded(PolygonMesh.adopt(points, offsets, indices), point_data, face_data)
    if not n_faces:
        empty = PolygonMesh.adopt(points, np.zeros(1, np.int64), np.zeros(0, np.int64))
        return Loaded(empty, point_data, {})
    offsets, indices, face_data = _faces(body[n_vertices:])
    return Loaded(PolygonMesh.adopt(points, offsets, indices), point_data, face_data)


class FaceCountWarning(UserWarning):
    """An OFF file has more face lines than its header declares (all of them are read, as
    faces, when every one of them is a face line; otherwise the file is refused)."""


def _vertices(
    rows: list[str], keyword: str, texture: bool, colour: bool, normal: bool
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    if not rows:
        return np.zeros((0, 3)), {}
    try:
        table = np.loadtxt(rows, dtype=np.float64, comments=None, ndmin=2)
    except ValueError as exc:
        raise MeshFileError(f"malformed OFF vertex line: {exc}") from None
    fixed = 3 + 3 * normal + 2 * texture
    allowed = [fixed + c for c in ((3, 4) if colour else (0,))]
    if table.shape[1] not in allowed:
        parts = ["x y z"] + ["nx ny nz"] * normal + ["r g b [a]"] * colour + ["s t"] * texture
        raise MeshFileError(
            f"{keyword} vertex lines have {table.shape[1]} numbers, expected "
            f"{' or '.join(map(str, allowed))} ({' '.join(parts)})"
        )
    fields: dict[str, np.ndarray] = {}
    column = 3
    if normal:
        fields.update(zip(("nx", "ny", "nz"), table[:, 3:6].T.copy(), strict=True))
        column = 6
    if colour:
        n_colour = table.shape[1] - fixed
        names = _COLOUR_NAMES[:n_colour]
        fields.update(zip(names, table[:, column : column + n_colour].T.copy(), strict=True))
        column += n_colour
    if texture:
        fields.update(zip(("s", "t"), table[:, column : column + 2].T.copy(), strict=True))
    return np.ascontiguousarray(table[:, :3]), fields


def _faces(rows: list[str]) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]:
    """CSR faces (and per-face colours) from the face lines, vectorised over all lines."""
    n_faces = len(rows)
    try:
        # the common case, faces of one size k without colours: numpy checks every line
        table = np.loadtxt(rows, dtype=np.int64, comments=None, ndmin=2)
    except ValueError:
        table = None
    if table is not None and np.all(table[:, 0] == table.shape[1] - 1):
        k = table.shape[1] - 1
        return np.arange(0, n_faces * k + 1, k, dtype=np.int64), table[:, 1:].ravel(), {}
    tokens = list(map(str.split, rows))
    counts = np.fromiter(map(len, tokens), dtype=np.int64, count=n_faces)
    flat = np.array(list(itertools.chain.from_iterable(tokens)))
    try:
        values = flat.astype(np.float64)
    except ValueError:
        face, word = next(
            (f, w) for f, words in enumerate(tokens) for w in words if not _is_number(w)
        )
        raise MeshFileError(
            f"malformed OFF face line (face {face}): {word[:20]!r} is not a number"
        ) from None
    starts = np.zeros(n_faces, dtype=np.int64)
    np.cumsum(counts[:-1], out=starts[1:])
    sizes_float = values[starts]
    if not np.all(sizes_float == np.floor(sizes_float)) or np.any(sizes_float < 0):
        bad = np.flatnonzero((sizes_float != np.floor(sizes_float)) | (sizes_float < 0))
        raise MeshFileError(describe_indices("OFF face lines", bad, "start with no count"))
    sizes = sizes_float.astype(np.int64)
    extra = counts - 1 - sizes
    short = np.flatnonzero(extra < 0)
    if short.size:
        raise MeshFileError(
            describe_indices(
                "OFF face lines",
                short,
                "declare a vertex count different from the indices they list (more)",
                "declares a vertex count different from the indices it lists (more)",
            )
        )
    odd = np.flatnonzero(~np.isin(extra, (0, 3, 4)))
    if odd.size:
        raise MeshFileError(
            describe_indices(
                "OFF face lines",
                odd,
                "declare a vertex count different from the indices they list "
                "(the numbers after the indices are no colour of 3 or 4 values)",
                "declares a vertex count different from the indices it lists "
                "(the numbers after the indices are no colour of 3 or 4 values)",
            )
        )
    offsets = np.zeros(n_faces + 1, dtype=np.int64)
    np.cumsum(sizes, out=offsets[1:])
    within = np.arange(offsets[-1], dtype=np.int64) - np.repeat(offsets[:-1], sizes)
    index_values = values[np.repeat(starts + 1, sizes) + within]
    fractional = np.flatnonzero(index_values != np.floor(index_values))
    if fractional.size:
        raise MeshFileError(
            describe_rows(
                "OFF face lines", offsets, fractional, "have a vertex index that is not an integer"
            )
        )
    face_data: dict[str, np.ndarray] = {}
    if extra[0] in (3, 4) and np.all(extra == extra[0]):
        colour_start = starts + 1 + sizes
        for j, name in enumerate(_COLOUR_NAMES[: int(extra[0])]):
            face_data[name] = values[colour_start + j]
    return offsets, index_values.astype(np.int64), face_data


def _is_number(word: str) -> bool:
    try:
        float(word)
    except ValueError:
        return False
    return True


def write_off(
    path: Path, poly: PolygonMesh, point_data: dict, face_data: dict, triangles: bool
) -> None:
    counted = np.insert(poly.face_indices, poly.face_offsets[:-1], poly.face_sizes)
    rows = ("", poly.face_offsets + np.arange(poly.n_faces + 1), counted)
    write_text_mesh(path, f"OFF\n{poly.n_points} {poly.n_faces} 0\n", poly.points, "", [rows])
