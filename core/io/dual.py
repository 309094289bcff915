"""Dual meshes as files, so a dual can be handed on and reconstructed from alone (Sec. 3).

A dual file stores B as its vertices and every dual face (the fan of one primal vertex,
PAPER-NOTES conventions 2 and 4) as a polygon in fan order — or, for a boundary vertex,
as an open chain. It stores no primal position. A dual cannot be told from a primal mesh
by its shape, so readers of dual files are only used when asked (``--from-dual``).

Schemas
-------
``.npz``
    ``points`` (n'_V, 3) float64 = B; ``face_offsets`` (n'_F + 1,) int64 and
    ``face_indices`` int64 (CSR, every dual face in fan order); ``face_closed`` (n'_F,)
    bool (False for an open chain); ``face_vertex`` (n'_F,) int64 (the primal vertex of each
    dual face); ``n_primal_vertices`` () int64; ``kind`` = ``"mesh-duality dual"``. Lossless.
``.ply``
    binary little-endian; ``vertex`` with float64 ``x y z`` = B; ``face`` with the one list
    ``vertex_indices`` (fan order) for the closed dual faces only, in primal-vertex order;
    the open chains, the primal vertex count and any unreferenced primal vertices are
    header ``comment`` lines (``chain <primal vertex> : <barycenters>``,
    ``n_primal_vertices <n>``, ``unreferenced <vertices>``), which PLY readers skip.
    Lossless. What other readers see (meshio 5.3.5, VTK 9.7 through pyvista, trimesh
    5.2.5, Open3D 0.20, measured on the cow's dual, 5,804 barycenters, 2,904 closed faces):
    meshio and VTK read every closed dual face exactly and B (VTK rounds it to float32;
    meshio accepts no element but ``vertex`` and ``face`` and no face property but the
    list, hence the comments);
    trimesh refuses binary PLY with faces of mixed sizes ("PLY is unexpected length") and
    triangulates uniform ones; Open3D stops at the first face of more than 3 vertices it
    cannot triangulate (103 triangles of the cow). Files of the earlier layout (face
    properties ``closed`` and ``primal_vertex``) are still read; a PLY from another tool
    has every face of 3+ vertices taken as closed.
``.obj``
    ``v`` lines (``%.17g``, read back exactly by numpy), then ``f`` for closed dual faces,
    ``l`` for open chains of 2+ and ``p`` for single points (k = 1). OBJ keeps faces,
    lines and points apart, so the primal vertex numbering is not kept (the mesh is the
    same up to renumbering).
``.vtp``
    written by the app (VTK): polys, lines and verts with cell data ``primal_vertex`` and
    ``closed``.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ..dual import DualMesh
from ..errors import MeshError, MeshFileError
from .files import atomic_write, write_index_rows, write_point_rows
from .obj import obj_coordinates
from .ply import packed_list_chunks, read_ply_header, write_binary_ply

DUAL_KIND = "mesh-duality dual"
DUAL_SUFFIXES = (".npz", ".ply", ".obj", ".vtp")

DualReader = Callable[[Path], DualMesh]
"""Reads the dual stored at a path (raises :class:`core.MeshError` for bad content)."""
DualWriter = Callable[[Path, DualMesh], None]
"""Writes a dual to a path (the temporary file of an atomic write)."""

_extra_writers: dict[str, DualWriter] = {}
_extra_readers: dict[str, DualReader] = {}


def register_dual_format(suffix: str, reader: DualReader, writer: DualWriter) -> None:
    """Plug in a dual format the core cannot handle itself (the app's ``.vtp``)."""
    _extra_readers[suffix] = reader
    _extra_writers[suffix] = writer


def _dual_suffix(path: Path, formats: dict, doing: str) -> str:
    """``path``'s suffix if ``formats`` has it, else the one-line error naming the choices."""
    suffix = path.suffix.lower()
    if suffix not in formats:
        raise MeshFileError(
            f"{path}: cannot {doing} {suffix or 'a file without suffix'}; "
            f"use one of {', '.join(DUAL_SUFFIXES)}"
        )
    return suffix


def save_dual(path: str | os.PathLike[str], dual: DualMesh) -> None:
    """Write ``dual`` atomically in the format given by the suffix (see module docstring)."""
    path = Path(path)
    writers = {".npz": _write_npz, ".ply": _write_ply, ".obj": _write_obj, **_extra_writers}
    write = writers[_dual_suffix(path, writers, "write a dual as")]
    try:
        atomic_write(path, lambda tmp: write(tmp, dual))
    except MeshError:
        raise
    except OSError as exc:
        raise MeshFileError(f"{path}: cannot write: {exc.strerror or exc}") from None


def load_dual(path: str | os.PathLike[str]) -> DualMesh:
    """Read a dual file written by :func:`save_dual` (or a compatible polygon file)."""
    path = Path(path)
    readers = {".npz": _read_npz, ".ply": _read_ply, ".obj": _read_obj, **_extra_readers}
    suffix = _dual_suffix(path, readers, "read a dual from")
    if not path.is_file():
        raise MeshFileError(f"{path}: no such file")
    if path.stat().st_size == 0:
        raise MeshFileError(f"{path}: the file is empty")
    try:
        return readers[suffix](path)
    except MeshError as exc:
        if str(exc).startswith(str(path)):
            raise
        raise type(exc)(f"{path}: {exc}") from None
    except Exception as exc:  # plyfile, zipfile, numpy: any failure is a file error
        raise MeshFileError(f"{path}: not a readable dual file ({exc})") from None


def is_dual_file(path: str | os.PathLike[str]) -> bool:
    """Whether ``path`` is a dual written by :func:`save_dual` (``.ply``: its ``comment``
    line, ``.obj``: its first line, ``.npz``: its ``kind`` entry), read from the file's
    start only. Any other file, or one that cannot be read, is not."""
    path = Path(path)
    suffix = path.suffix.lower()
    try:
        with open(path, "rb") as fh:
            if suffix == ".npz":
                with np.load(fh, allow_pickle=False) as data:
                    return "kind" in data.files and str(data["kind"]) == DUAL_KIND
            head = fh.read(4096)
    except Exception:  # (not a zip, say): the reader of the format names what is wrong
        return False
    if suffix == ".ply":
        header = head.split(b"end_header", 1)[0]
        return f"comment {DUAL_KIND}".encode() in header.splitlines()
    if suffix == ".obj":
        return head.startswith(f"# {DUAL_KIND}:".encode())
    return False


def dual_from_lists(
    points: np.ndarray,
    faces: list[np.ndarray],
    closed: np.ndarray,
    labels: np.ndarray | None = None,
    n_primal_vertices: int | None = None,
) -> DualMesh:
    """Assemble a DualMesh from a list of dual faces (fan order) and their closed flags."""
    sizes = np.array([len(f) for f in faces], dtype=np.int64)
    offsets = np.zeros(sizes.shape[0] + 1, dtype=np.int64)
    np.cumsum(sizes, out=offsets[1:])
    indices = np.concatenate(faces).astype(np.int64) if faces else np.zeros(0, np.int64)
    labels = np.arange(sizes.shape[0]) if labels is None else np.asarray(labels, np.int64)
    n_primal = int(labels.max(initial=-1) + 1) if n_primal_vertices is None else n_primal_vertices
    return DualMesh(
        barycenters=np.asarray(points, dtype=np.float64),
        face_offsets=offsets,
        face_indices=indices,
        face_closed=np.asarray(closed, dtype=bool),
        dual_face_vertex=labels,
        n_primal_vertices=n_primal,
    )


# ------------------------------------------------------------------------------ npz
def _write_npz(tmp: Path, dual: DualMesh) -> None:
    with open(tmp, "wb") as fh:
        np.savez(
            fh,
            points=dual.barycenters,
            face_offsets=dual.face_offsets,
            face_indices=dual.face_indices,
            face_closed=dual.face_closed,
            face_vertex=dual.dual_face_vertex,
            n_primal_vertices=np.int64(dual.n_primal_vertices),
            kind=np.array(DUAL_KIND),
        )


def _read_npz(path: Path) -> DualMesh:
    with open(path, "rb") as fh, np.load(fh, allow_pickle=False) as data:
        missing = {"points", "face_offsets", "face_indices"} - set(data.files)
        if missing:
            raise MeshFileError(f"{path}: not a dual file (missing {', '.join(sorted(missing))})")
        offsets = np.asarray(data["face_offsets"], dtype=np.int64)
        n = offsets.shape[0] - 1
        if n < 0 or offsets[0] != 0 or np.any(np.diff(offsets) < 1):
            raise MeshFileError(f"{path}: face_offsets must start at 0 and increase")
        closed = np.asarray(data["face_closed"], bool) if "face_closed" in data else None
        labels = np.asarray(data["face_vertex"], np.int64) if "face_vertex" in data else None
        n_primal = int(data["n_primal_vertices"]) if "n_primal_vertices" in data else None
        points = np.asarray(data["points"], dtype=np.float64)
        indices = np.asarray(data["face_indices"], dtype=np.int64)
    if indices.shape[0] != offsets[-1]:
        raise MeshFileError(
            f"{path}: face_indices has {indices.shape[0]} entries, expected {offsets[-1]}"
        )
    if closed is None:
        closed = np.diff(offsets) >= 3
    if labels is None:
        labels = np.arange(n, dtype=np.int64)
    return DualMesh(
        barycenters=points,
        face_offsets=offsets,
        face_indices=indices,
        face_closed=closed,
        dual_face_vertex=labels,
        n_primal_vertices=int(labels.max(initial=-1) + 1) if n_primal is None else n_primal,
    )


# ------------------------------------------------------------------------------ ply
_PLY_CHAIN = "chain"
_PLY_PRIMAL = "n_primal_vertices"
_PLY_UNREFERENCED = "unreferenced"


def _write_ply(tmp: Path, dual: DualMesh) -> None:
    """Vertices B, closed dual faces as ``face``, open chains as header comments.

    meshio reads only ``vertex`` and ``face`` elements whose only face property is the
    index list, so nothing else goes into the data: the open chains (and the primal
    vertex count, and any unreferenced primal vertices) are ``comment`` lines, which
    every PLY reader skips. Faces are written in the order of their primal vertex.
    """
    b = dual.barycenters
    vertex = np.empty(b.shape[0], dtype=[("x", "<f8"), ("y", "<f8"), ("z", "<f8")])
    vertex["x"], vertex["y"], vertex["z"] = b[:, 0], b[:, 1], b[:, 2]
    order = np.argsort(dual.dual_face_vertex, kind="stable")
    closed, chains = order[dual.face_closed[order]], order[~dual.face_closed[order]]
    sizes = np.diff(dual.face_offsets)
    kept = sizes[closed]
    offsets = np.zeros(kept.shape[0] + 1, dtype=np.int64)
    np.cumsum(kept, out=offsets[1:])
    corner = np.arange(offsets[-1]) - np.repeat(offsets[:-1], kept)
    indices = dual.face_indices[np.repeat(dual.face_offsets[closed], kept) + corner]
    # meshio reads a uchar count as a signed byte: a larger count is an int
    count = "u1" if sizes.size == 0 or sizes.max() <= 127 else "<i4"
    labels = dual.dual_face_vertex
    comments = [DUAL_KIND, f"{_PLY_PRIMAL} {dual.n_primal_vertices}"]
    unreferenced = np.ones(dual.n_primal_vertices, dtype=bool)
    unreferenced[labels] = False
    unreferenced = np.flatnonzero(unreferenced)
    if unreferenced.size:
        comments.append(f"{_PLY_UNREFERENCED} " + " ".join(map(str, unreferenced.tolist())))
    comments += [
        f"{_PLY_CHAIN} {labels[i]} : " + " ".join(map(str, dual.dual_face(i).tolist()))
        for i in chains.tolist()
    ]
    rows = packed_list_chunks(offsets, indices, count)
    write_binary_ply(tmp, vertex, rows, closed.shape[0], count, [], comments)


def _read_ply(path: Path) -> DualMesh:
    from plyfile import PlyData

    read_ply_header(path, path.stat().st_size)  # refuse impossible counts before allocating
    data = PlyData.read(str(path))
    vertex = data["vertex"].data
    points = np.stack([vertex["x"], vertex["y"], vertex["z"]], axis=1).astype(np.float64)
    face = data["face"].data
    names = face.dtype.names
    key = "vertex_indices" if "vertex_indices" in names else "vertex_index"
    faces = [np.asarray(f, dtype=np.int64) for f in face[key]]
    if "closed" in names:  # the layout written before chains moved to comments
        closed = face["closed"].astype(bool)
        labels = face["primal_vertex"].astype(np.int64) if "primal_vertex" in names else None
        return dual_from_lists(points, faces, closed, labels)
    if DUAL_KIND not in data.comments:  # a polygon file from another tool: all closed
        return dual_from_lists(points, faces, np.array([len(f) >= 3 for f in faces]))
    n_primal, unreferenced, chains, chain_labels = None, [], [], []
    for comment in data.comments:
        word, _, rest = comment.partition(" ")
        if word == _PLY_PRIMAL:
            n_primal = int(rest)
        elif word == _PLY_UNREFERENCED:
            unreferenced = [int(v) for v in rest.split()]
        elif word == _PLY_CHAIN:
            label, _, indices = rest.partition(":")
            chain_labels.append(int(label))
            chains.append(np.array(indices.split(), dtype=np.int64))
    if n_primal is None:
        raise MeshFileError(f"{path}: the dual PLY has no '{_PLY_PRIMAL}' comment")
    closed_labels = np.setdiff1d(np.arange(n_primal), np.concatenate([unreferenced, chain_labels]))
    if closed_labels.size != len(faces):
        raise MeshFileError(
            f"{path}: {len(faces)} closed dual faces, but the comments leave "
            f"{closed_labels.size} primal vertices for them"
        )
    labels = np.concatenate([closed_labels, np.array(chain_labels, dtype=np.int64)])
    order = np.argsort(labels, kind="stable")
    every = faces + chains
    is_closed = np.arange(labels.size) < len(faces)
    return dual_from_lists(
        points, [every[i] for i in order], is_closed[order], labels[order], n_primal
    )


# ------------------------------------------------------------------------------ obj
def _write_obj(tmp: Path, dual: DualMesh) -> None:
    sizes = np.diff(dual.face_offsets)
    tag = np.where(dual.face_closed, 0, np.where(sizes >= 2, 1, 2))  # f, l, p
    with open(tmp, "w", encoding="ascii") as fh:
        fh.write(f"# {DUAL_KIND}: v = barycenters B, f = closed dual faces, l/p = open chains\n")
        write_point_rows(fh, "v", dual.barycenters)
        write_index_rows(fh, ("f", "l", "p"), dual.face_offsets, dual.face_indices + 1, tag)


def _read_obj(path: Path) -> DualMesh:
    import tinyobjloader

    reader = tinyobjloader.ObjReader()
    config = tinyobjloader.ObjReaderConfig()
    config.triangulate = False
    if not reader.ParseFromFile(str(path), config):
        raise MeshFileError(f"{path}: {reader.Error().strip() or 'not a readable OBJ file'}")
    # tinyobjloader's numpy_* accessors return garbage with NumPy 2: use the lists; its
    # floats are not correctly rounded, so the coordinates are re-read exactly by numpy
    parsed = np.array(reader.GetAttrib().vertices, dtype=np.float64).reshape(-1, 3)
    points = obj_coordinates(path, parsed)
    faces: list[np.ndarray] = []
    closed: list[bool] = []
    for shape in reader.GetShapes():
        for kind, sizes, idx in (
            (True, shape.mesh.num_face_vertices, shape.mesh.vertex_indices()),
            (False, shape.lines.num_line_vertices, [i.vertex_index for i in shape.lines.indices]),
            (
                False,
                [1] * len(shape.points.indices),
                [i.vertex_index for i in shape.points.indices],
            ),
        ):
            sizes = np.asarray(sizes, dtype=np.int64)
            if sizes.size:
                faces += np.split(np.asarray(idx, dtype=np.int64), np.cumsum(sizes)[:-1])
                closed += [kind] * sizes.size
    return dual_from_lists(points, faces, np.array(closed, dtype=bool))
