"""Write the corpus of hostile mesh files in ``tests/data/bad`` and its index ``CORPUS.json``.

Run ``python tests/data/bad/make_corpus.py`` to regenerate; ``tests/test_corpus.py`` checks
that the committed files and index are exactly what :func:`build` produces. Every file is
written byte by byte here (no reader or writer of the project is used), from three small
meshes whose answers are known by construction: the regular icosahedron (12 vertices, 20
outward triangles, every valence 5), a tetrahedron and a cube.

``CORPUS.json`` lists, for every file:

``file``, ``description``
    what it is;
``valid``
    False: ``core.io.read_mesh`` must raise ``error`` (a class of ``core.errors``) with
    ``keyword`` in its message and the CLI must exit 3 with one line; True: a
    valid-but-unusual mesh every command must handle (or refuse in one line) without NaN;
``warning``
    for valid files, a word of the warning ``TriMesh.warnings()`` must give (or null);
``repairable``
    whether ``mesh-duality repair`` must turn it into a valid mesh; then ``repair`` gives the
    counts it must report (keys of ``core.repair.RepairReport``; unlisted counts are 0) and
    ``repaired`` the expected vertex and face counts and Euler characteristic;
    ``repair_error`` names the error repair must raise instead (a valid file with nothing
    left after merging, say; for an invalid file that repair cannot fix, its ``error``:
    repair does not invent coordinates, indices or data it cannot read).
``known_issue``
    set while a bug in existing code makes the file fail its checks (see the test marks).
"""

from __future__ import annotations

import io
import json
import struct
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

HERE = Path(__file__).resolve().parent

_T = (1.0 + 5.0**0.5) / 2.0
ICO_POINTS = np.array(
    [
        [-1, _T, 0], [1, _T, 0], [-1, -_T, 0], [1, -_T, 0],
        [0, -1, _T], [0, 1, _T], [0, -1, -_T], [0, 1, -_T],
        [_T, 0, -1], [_T, 0, 1], [-_T, 0, -1], [-_T, 0, 1],
    ]
)  # fmt: skip
ICO_FACES = np.array(
    [
        [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11],
        [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
        [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9],
        [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
    ]
)  # fmt: skip
"""The regular icosahedron, every face counter-clockwise seen from outside."""

TET_POINTS = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
TET_FACES = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
"""A tetrahedron, outward."""

CUBE_POINTS = np.array(
    [[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]]
)
CUBE_QUADS = [
    [0, 3, 2, 1], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7],
]  # fmt: skip
"""A unit cube as six outward quads."""


# ------------------------------------------------------------------------ writers
def _num(x: float) -> str:
    return repr(float(x))


def _rows(faces: Any) -> list[list[int]]:
    return [[int(i) for i in f] for f in faces]


def off_text(points: Any, faces: Any, claim_faces: int | None = None) -> bytes:
    faces = _rows(faces)
    n = len(faces) if claim_faces is None else claim_faces
    out = ["OFF", f"{len(points)} {n} 0"]
    out += [" ".join(_num(c) for c in p) for p in points]
    out += [f"{len(f)} {' '.join(map(str, f))}" for f in faces]
    return ("\n".join(out) + "\n").encode("ascii")


def obj_text(points: Any, faces: Any, one_based: bool = True) -> bytes:
    out = ["# mesh-duality hostile corpus"]
    out += ["v " + " ".join(_num(c) for c in p) for p in points]
    shift = 1 if one_based else 0
    out += ["f " + " ".join(str(i + shift) for i in f) for f in _rows(faces)]
    return ("\n".join(out) + "\n").encode("ascii")


def _ply_header(fmt: str, n_vertices: int, n_faces: int) -> bytes:
    return (
        f"ply\nformat {fmt} 1.0\ncomment mesh-duality hostile corpus\n"
        f"element vertex {n_vertices}\nproperty double x\nproperty double y\nproperty double z\n"
        f"element face {n_faces}\nproperty list uchar int vertex_indices\nend_header\n"
    ).encode("ascii")


def ply_ascii(points: Any, faces: Any, claim_faces: int | None = None) -> bytes:
    faces = _rows(faces)
    body = "".join(" ".join(_num(c) for c in p) + "\n" for p in points)
    body += "".join(f"{len(f)} {' '.join(map(str, f))}\n" for f in faces)
    n = len(faces) if claim_faces is None else claim_faces
    return _ply_header("ascii", len(points), n) + body.encode("ascii")


def ply_binary(points: Any, faces: Any, claim_faces: int | None = None) -> bytes:
    faces = _rows(faces)
    body = np.asarray(points, dtype="<f8").tobytes()
    for f in faces:
        body += struct.pack("<B", len(f)) + np.asarray(f, dtype="<i4").tobytes()
    n = len(faces) if claim_faces is None else claim_faces
    return _ply_header("binary_little_endian", len(points), n) + body


def stl_binary(points: Any, faces: Any, claim: int | None = None) -> bytes:
    faces = _rows(faces)
    header = b"mesh-duality hostile corpus".ljust(80, b" ")
    n = len(faces) if claim is None else claim
    rows = b"".join(
        struct.pack("<3f", 0, 0, 0) + np.asarray(points)[f].astype("<f4").tobytes() + b"\0\0"
        for f in faces
    )
    return header + struct.pack("<I", n) + rows


def npz_bytes(arrays: dict[str, np.ndarray], shapes: dict[str, tuple] | None = None) -> bytes:
    """An uncompressed NPZ, member headers written by hand (``shapes`` may lie)."""
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", compression=zipfile.ZIP_STORED) as archive:
        for name, array in arrays.items():
            array = np.ascontiguousarray(array)
            shape = (shapes or {}).get(name, array.shape)
            member = io.BytesIO()
            header = {"descr": array.dtype.str, "fortran_order": False, "shape": shape}
            np.lib.format.write_array_header_1_0(member, header)
            member.write(array.tobytes())
            info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            archive.writestr(info, member.getvalue())
    return buffer.getvalue()


# ------------------------------------------------------------------------ meshes
def moebius(n: int = 6) -> tuple[np.ndarray, np.ndarray]:
    """A Möbius strip: 2n vertices on two rails, n quads split into 2n triangles.

    Quad i joins rail points i and i+1; the last quad joins the end of the strip to its
    start with the rails swapped (the half twist), so no orientation of the faces agrees
    on every edge.
    """
    u = 2 * np.pi * np.arange(n) / n
    points = []
    for s in (-0.3, 0.3):
        r = 1 + s * np.cos(u / 2)
        points.append(np.stack([r * np.cos(u), r * np.sin(u), s * np.sin(u / 2)], axis=1))
    pts = np.vstack(points)  # top rail 0..n-1, bottom rail n..2n-1
    faces = []
    for i in range(n):
        a, b = i, n + i
        if i < n - 1:
            c, d = n + i + 1, i + 1
        else:  # the twist: the top rail continues as the bottom one
            c, d = 0, n
        faces += [[a, b, c], [a, c, d]]
    return pts, np.array(faces)


def with_entry(array: np.ndarray, index: Any, value: Any) -> np.ndarray:
    """A copy of ``array`` with ``array[index] = value``: one broken index or coordinate."""
    changed = array.copy()
    changed[index] = value
    return changed


def seam_icosahedron() -> tuple[np.ndarray, np.ndarray]:
    """The icosahedron with vertex 0 stored twice (the copy is vertex 12) and faces 2-4 on
    the copy: a slit that merging vertices closes."""
    points = np.vstack([ICO_POINTS, ICO_POINTS[:1]])
    faces = ICO_FACES.copy()
    faces[2:5][faces[2:5] == 0] = 12
    return points, faces


def _cube_triangles() -> np.ndarray:
    return np.array([t for q in CUBE_QUADS for t in ([q[0], q[1], q[2]], [q[0], q[2], q[3]])])


# ------------------------------------------------------------------------ the corpus
def build() -> tuple[dict[str, bytes], list[dict[str, Any]]]:
    """``(file name -> exact content, CORPUS.json entries)``."""
    files: dict[str, bytes] = {}
    corpus: list[dict[str, Any]] = []

    def bad(
        name: str,
        content: bytes,
        error: str,
        keyword: str,
        description: str,
        repair: dict[str, int] | None = None,
        repaired: dict[str, int] | None = None,
    ) -> None:
        files[name] = content
        corpus.append(
            {
                "file": name,
                "valid": False,
                "error": error,
                "keyword": keyword,
                "description": description,
                "repairable": repair is not None,
                "repair": repair,
                "repaired": repaired,
                "repair_error": None if repair is not None else error,
            }
        )

    def valid(
        name: str,
        content: bytes,
        warning: str | None,
        description: str,
        repair: dict[str, int] | None = None,
        repaired: dict[str, int] | None = None,
        repair_error: str | None = None,
        known_issue: str | None = None,
    ) -> None:
        files[name] = content
        corpus.append(
            {
                "file": name,
                "valid": True,
                "warning": warning,
                "description": description,
                "repairable": repair_error is None,
                "repair": repair or {},
                "repaired": repaired,
                "repair_error": repair_error,
                "known_issue": known_issue,
            }
        )

    ico_p, ico_f = ICO_POINTS, ICO_FACES
    ico = {"vertices": 12, "faces": 20, "euler": 2}

    # ---- files that cannot be read at all
    for suffix in (".ply", ".obj", ".stl", ".off", ".npz"):
        bad(f"zero_bytes{suffix}", b"", "MeshFileError", "empty", f"a zero-byte {suffix} file")
    bad(
        "truncated_binary.ply",
        ply_binary(ico_p, ico_f)[:-30],
        "MeshFileError",
        "truncated",
        "binary PLY cut in the middle of the face data",
    )
    bad(
        "truncated_ascii.ply",
        ply_ascii(ico_p, ico_f)[:-25],
        "MeshFileError",
        "truncated",
        "ASCII PLY cut in the middle of a face line",
    )
    bad(
        "face_count_too_large_ascii.ply",
        ply_ascii(ico_p, ico_f, claim_faces=25),
        "MeshFileError",
        "truncated",
        "ASCII PLY whose header claims 25 faces; 20 follow",
    )
    bad(
        "face_count_too_large_binary.ply",
        ply_binary(ico_p, ico_f, claim_faces=25),
        "MeshFileError",
        "truncated",
        "binary PLY whose header claims 25 faces; 20 follow",
    )
    bad(
        "billion_faces.ply",
        ply_binary(ico_p, ico_f, claim_faces=10**9),
        "MeshFileError",
        "claims",
        "binary PLY header claiming 10^9 faces (must be refused before allocating)",
    )
    bad(
        "billion_faces.off",
        off_text(ico_p, ico_f, claim_faces=10**9),
        "MeshFileError",
        "claims",
        "OFF header claiming 10^9 faces",
    )
    bad(
        "billion_faces.stl",
        stl_binary(ico_p, ico_f, claim=10**9),
        "MeshFileError",
        "claims",
        "binary STL whose triangle count says 10^9",
    )
    bad(
        "billion_faces.npz",
        npz_bytes(
            {"points": ico_p, "faces": ico_f[:2].astype("<i8")}, shapes={"faces": (10**9, 3)}
        ),
        "MeshFileError",
        "claims",
        "NPZ whose 'faces' member header claims shape (10^9, 3)",
    )
    bad(
        "text_renamed.stl",
        b"This is a plain text file that somebody renamed to .stl.\n" * 3,
        "MeshFileError",
        "not an STL",
        "a text file renamed .stl",
    )
    bad(
        "garbage.ply",
        bytes(range(256)) * 2,
        "MeshFileError",
        "not a PLY",
        "512 bytes of binary garbage named .ply",
    )
    bad(
        "not_a_zip.npz",
        b"PK\x03\x04 but then nothing of a zip archive\n",
        "MeshFileError",
        "not a zip",
        "an .npz that is not a zip archive",
    )

    # ---- bad indices
    neg_obj = obj_text(ico_p, ico_f).replace(b"f 1 12 6\n", b"f 1 12 -20\n")
    bad(
        "negative_index.obj",
        neg_obj,
        "MeshFileError",
        "relative vertex index",
        "OBJ face 'f 1 12 -20' (relative index before the first vertex)",
    )
    bad(
        "out_of_range_index.obj",
        obj_text(ico_p, ico_f).replace(b"f 1 12 6\n", b"f 1 12 99\n"),
        "IndexOutOfRangeError",
        "outside 0..11",
        "OBJ face 'f 1 12 99' with 12 vertices",
    )
    bad(
        "out_of_range_index.ply",
        ply_binary(ico_p, with_entry(ico_f, (4, 2), 99)),
        "IndexOutOfRangeError",
        "outside 0..11",
        "binary PLY face using vertex 99 of 12",
    )
    faces = with_entry(ico_f, (7, 1), -1)
    bad(
        "negative_index.ply",
        ply_binary(ico_p, faces),
        "IndexOutOfRangeError",
        "negative",
        "binary PLY face using vertex -1",
    )
    bad(
        "negative_index.off",
        off_text(ico_p, faces),
        "IndexOutOfRangeError",
        "negative",
        "OFF face using vertex -1",
    )

    # ---- polygons
    mixed = [*CUBE_QUADS[:5], [3, 0, 4], [3, 4, 7]]
    cube = {"vertices": 8, "faces": 12, "euler": 2}
    for name, content, description, quads in (
        (
            "mixed_polygons.obj",
            obj_text(CUBE_POINTS, mixed),
            "a cube as 5 quads and 2 triangles",
            5,
        ),
        (
            "quads.ply",
            ply_binary(CUBE_POINTS, CUBE_QUADS),
            "a cube as 6 quads (binary PLY): Open3D reads it as a mesh without triangles",
            6,
        ),
    ):
        bad(
            name,
            content,
            "NonTriangleFaceError",
            "not triangles",
            description,
            repair={"triangulated_polygons": quads},
            repaired=cube,
        )

    # ---- coordinates
    points = with_entry(ico_p, (3, 1), np.nan)
    bad(
        "nan_coordinates.ply",
        ply_binary(points, ico_f),
        "NonFiniteError",
        "NaN or inf",
        "binary PLY with a NaN coordinate at vertex 3",
    )
    bad(
        "nan_coordinates.obj",
        obj_text(points, ico_f),
        "NonFiniteError",
        "NaN or inf",
        "OBJ with 'nan' as a coordinate of vertex 3",
    )
    bad(
        "inf_coordinates.off",
        off_text(with_entry(ico_p, (8, 2), np.inf), ico_f),
        "NonFiniteError",
        "NaN or inf",
        "OFF with 'inf' as a coordinate of vertex 8",
    )
    points = ico_p * 1e200
    bad(
        "huge_coordinates.off",
        off_text(points, ico_f),
        "CoordinateTooLargeError",
        "too large",
        "icosahedron scaled by 1e200: finite, but its squared lengths overflow float64",
    )
    bad(
        "huge_coordinate_vertex.ply",
        ply_binary(with_entry(ico_p, (7, 0), -3e151), ico_f),
        "CoordinateTooLargeError",
        "too large",
        "binary PLY icosahedron whose vertex 7 has x = -3e151 (beyond the ±1e150 bound)",
    )
    bad(
        "no_faces.off",
        off_text(ico_p, []),
        "EmptyMeshError",
        "empty",
        "12 vertices and no face",
    )

    # ---- topology
    # the second tetrahedron is the first reflected through vertex 0, its faces reversed
    # to stay outward (a point reflection reverses orientation)
    two_tets_p = np.vstack([TET_POINTS, -TET_POINTS[1:]])
    mirrored = TET_FACES[:, ::-1]
    two_tets_f = np.vstack([TET_FACES, np.where(mirrored == 0, 0, mirrored + 3)])
    bad(
        "bowtie.off",
        off_text(two_tets_p, two_tets_f),
        "NonManifoldVertexError",
        "bow-tie",
        "two closed tetrahedra sharing only vertex 0 (a non-manifold vertex)",
        repair={"split_vertices": 1},
        repaired={"vertices": 8, "faces": 8, "euler": 4},
    )
    fin_p = np.vstack([TET_POINTS, [[0.5, -0.5, -0.5]]])
    fin_f = np.vstack([TET_FACES, [[0, 1, 4]]])
    bad(
        "three_faces_on_edge.off",
        off_text(fin_p, fin_f),
        "NonManifoldEdgeError",
        "3 or more faces",
        "a tetrahedron with a fin triangle on its edge 0-1 (three faces on one edge)",
        repair={"dropped_non_manifold_faces": 1},
        repaired={"vertices": 5, "faces": 4, "euler": 2},
    )
    faces = ico_f.copy()
    faces[[3, 7, 12]] = faces[[3, 7, 12]][:, ::-1]
    bad(
        "flipped_faces.off",
        off_text(ico_p, faces),
        "InconsistentOrientationError",
        "orientation",
        "icosahedron with faces 3, 7 and 12 reversed",
        repair={"flipped_faces": 3},
        repaired=ico,
    )
    mob_p, mob_f = moebius(6)
    bad(
        "moebius.off",
        off_text(mob_p, mob_f),
        "InconsistentOrientationError",
        "orientation",
        "a Möbius strip (non-orientable: repair cuts it open along the twisted edge)",
        repair={"cut_edges": 1, "split_vertices": 2},
        repaired={"vertices": 14, "faces": 12, "euler": 1},
    )
    points, faces = seam_icosahedron()
    faces = np.vstack([faces, faces[10][::-1]])  # face 10 again, reversed
    bad(
        "duplicate_vertices_and_faces.ply",
        ply_binary(points, faces),
        "DuplicateFaceError",
        "repeats an earlier face",
        "icosahedron with vertex 0 stored twice (faces 2-4 use the copy) and face 10 repeated",
        repair={"merged_vertices": 1, "dropped_duplicate_faces": 1},
        repaired=ico,
    )
    bad(
        "repeated_index_face.off",
        off_text(ico_p, np.vstack([ico_f, [[5, 5, 9]]])),
        "DegenerateFaceError",
        "repeats a vertex index",
        "icosahedron plus the face (5, 5, 9)",
        repair={"dropped_degenerate_faces": 1},
        repaired=ico,
    )

    # ---- valid but unusual
    valid(
        "single_triangle.obj",
        obj_text([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]]),
        None,
        "one triangle: no internal vertex, an isolated face (empty N_FF row)",
        repaired={"vertices": 3, "faces": 1, "euler": 1},
    )
    two_p = np.vstack([ico_p, 0.5 * ico_p + [4.0, 0, 0]])
    two_f = np.vstack([ico_f, ico_f + 12])
    valid(
        "two_components.off",
        off_text(two_p, two_f),
        "components",
        "two disjoint icosahedra",
        repaired={"vertices": 24, "faces": 40, "euler": 4},
    )
    unref_p = np.vstack([[[9.0, 9, 9]], ico_p, [[7.0, 0, 0], [0, 7.0, 0]]])
    valid(
        "unreferenced_vertices.off",
        off_text(unref_p, ico_f + 1),
        "belong to no face",
        "icosahedron with unreferenced vertices 0, 13 and 14",
        repaired={"vertices": 15, "faces": 20, "euler": 2},
    )
    # edge 0-5 collapses: faces 0 and 1 have zero area
    valid(
        "zero_area_faces.off",
        off_text(with_entry(ico_p, 5, ico_p[0]), ico_f),
        "zero area",
        "icosahedron with vertex 5 moved onto vertex 0 (two zero-area faces, coincident points)",
        repair={"merged_vertices": 1, "dropped_degenerate_faces": 2},
        repaired={"vertices": 11, "faces": 18, "euler": 2},
    )
    valid(
        "duplicate_vertices_seam.off",
        off_text(*seam_icosahedron()),
        None,
        "icosahedron with vertex 0 stored twice, faces 2-4 on the copy (a slit)",
        repair={"merged_vertices": 1},
        repaired=ico,
    )
    valid(
        "all_coincident.off",
        off_text(np.full((4, 3), 0.5), TET_FACES),
        "zero area",
        "a tetrahedron whose four vertices are one point",
        repair_error="EmptyMeshError",
    )
    valid(
        "large_coordinates.off",
        off_text(ico_p * 1e100, ico_f),
        None,
        "icosahedron scaled by 1e100 (within the ±1e150 bound: squares up to 1e200 are safe)",
        repaired=ico,
    )
    valid(
        "tiny_coordinates.off",
        off_text(ico_p * 1e-300, ico_f),
        None,
        "icosahedron scaled by 1e-300 (squared lengths underflow: computed on scaled points)",
        repaired=ico,
    )
    valid(
        "inside_out.off",
        off_text(ico_p, ico_f[:, ::-1]),
        None,
        "icosahedron with every face reversed (consistent, but inward normals)",
        repair={"flipped_faces": 20},
        repaired=ico,
    )
    valid(
        "cube_triangles.stl",
        stl_binary(CUBE_POINTS, _cube_triangles()),
        None,
        "a triangulated cube as binary STL (vertices merged by the reader)",
        repaired=cube,
    )
    return files, corpus


def corpus_json(corpus: list[dict[str, Any]]) -> str:
    return json.dumps(corpus, indent=1, ensure_ascii=False) + "\n"


def main() -> None:
    files, corpus = build()
    for name, content in files.items():
        (HERE / name).write_bytes(content)
    (HERE / "CORPUS.json").write_text(corpus_json(corpus), encoding="utf-8")


if __name__ == "__main__":
    main()
