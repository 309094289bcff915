"""core.io readers on the variants real files use: COFF/NOFF/CNOFF, per-face colours,
trimesh's ASCII STL, and STL's merging of coincident vertices (hand-written small files)."""

from __future__ import annotations

import re
import warnings

import numpy as np
import pytest

from mesh_duality.core import generators
from mesh_duality.core.errors import MeshFileError, NonManifoldVertexError
from mesh_duality.core.io import read_fields, read_mesh, read_polygons, write_mesh
from mesh_duality.core.io.off import FaceCountWarning
from mesh_duality.core.io.stl import CoincidentVerticesWarning, coincident_vertices

TETRA = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
TETRA_FACES = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
FACE_LINES = "".join(f"3 {a} {b} {c}\n" for a, b, c in TETRA_FACES)


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return path


def vertex_lines(extra):
    return "".join(f"{x} {y} {z} {e}\n" for (x, y, z), e in zip(TETRA, extra, strict=True))


@pytest.mark.parametrize(
    ("keyword", "extra", "fields"),
    [
        ("COFF", ["255 0 0 255"] * 4, {"red": 255, "green": 0, "blue": 0, "alpha": 255}),
        ("COFF", ["0.5 0.25 1"] * 4, {"red": 0.5, "green": 0.25, "blue": 1.0}),
        ("NOFF", ["0 0 1"] * 4, {"nx": 0.0, "ny": 0.0, "nz": 1.0}),
        # Open3D's CNOFF: normal, then RGBA as integers
        ("CNOFF", ["0 0 1 191 26 77 255"] * 4, {"nz": 1.0, "red": 191, "alpha": 255}),
        ("STOFF", ["0.5 0.75"] * 4, {"s": 0.5, "t": 0.75}),
    ],
)
def test_off_variants_read_with_their_vertex_data_as_fields(tmp_path, keyword, extra, fields):
    path = write(tmp_path, "t.off", f"{keyword}\n4 4 6\n{vertex_lines(extra)}{FACE_LINES}")
    mesh = read_mesh(path)
    np.testing.assert_array_equal(mesh.points, TETRA)
    np.testing.assert_array_equal(mesh.faces, TETRA_FACES)
    point_data, _ = read_fields(path)
    for name, value in fields.items():
        np.testing.assert_array_equal(point_data[name], np.full(4, value))


def test_an_off_variant_with_the_wrong_number_of_vertex_columns_is_named(tmp_path):
    path = write(tmp_path, "t.off", f"NOFF\n4 4 6\n{vertex_lines(['0 1'] * 4)}{FACE_LINES}")
    with pytest.raises(MeshFileError, match=r"NOFF vertex lines have 5 numbers, expected 6"):
        read_mesh(path)


@pytest.mark.parametrize("keyword", ["4OFF", "nOFF"])
def test_off_variants_of_other_dimensions_are_refused_by_name(tmp_path, keyword):
    path = write(tmp_path, "t.off", f"{keyword}\n4 4 6\n{vertex_lines([''] * 4)}{FACE_LINES}")
    with pytest.raises(MeshFileError, match=f"the OFF variant '{keyword}'"):
        read_mesh(path)


def test_off_face_lines_beyond_the_declared_count_are_read_with_a_warning(tmp_path):
    # CGAL's prim.off: the header declares one face fewer than the file has; the face
    # left out would leave its vertices unused
    head = f"OFF\n4 3 6\n{vertex_lines([''] * 4)}"
    path = write(tmp_path, "t.off", head + FACE_LINES)
    with pytest.warns(FaceCountWarning, match="^t.off: the header declares 3 faces but 4"):
        mesh = read_mesh(path)
    assert mesh.faces.tolist() == TETRA_FACES.tolist() and mesh.is_closed
    junk = write(tmp_path, "j.off", head + FACE_LINES[: -len("3 1 2 3\n")] + "end of file\n")
    with pytest.raises(MeshFileError, match="1 unexpected lines after the 3 declared faces"):
        read_mesh(junk)


def test_a_command_prints_a_warning_as_one_line(tmp_path):
    from tests.cli_process import run_cli  # (a fresh process: no pytest warning filters)

    path = write(tmp_path, "t.off", f"OFF\n4 3 6\n{vertex_lines([''] * 4)}{FACE_LINES}")
    done = run_cli("info", str(path))
    assert done.returncode == 0 and "faces           4" in done.stdout
    assert done.stderr.splitlines() == [
        "warning: t.off: the header declares 3 faces but 4 face lines follow: all 4 are read"
    ]


def test_off_faces_with_colours_read_and_keep_the_colours(tmp_path):
    # CGAL's quint_tris.off writes per-face colours as floats after the indices
    faces = "".join(f"3 {a} {b} {c} .7 0 {f / 4}\n" for f, (a, b, c) in enumerate(TETRA_FACES))
    path = write(tmp_path, "t.off", f"OFF\n4 4 6\n{vertex_lines([''] * 4)}{faces}")
    mesh = read_mesh(path)
    np.testing.assert_array_equal(mesh.faces, TETRA_FACES)
    _, face_data = read_fields(path)
    np.testing.assert_array_equal(face_data["red"], np.full(4, 0.7))
    np.testing.assert_array_equal(face_data["blue"], [0.0, 0.25, 0.5, 0.75])


def test_off_mixed_sizes_with_integer_colours_read(tmp_path):
    points = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 0.5 1\n"
    faces = "4 0 3 2 1 9 9 9\n3 0 1 4 1 2 3\n3 1 2 4 1 2 3\n3 2 3 4 1 2 3\n3 3 0 4 1 2 3\n"
    poly = read_polygons(write(tmp_path, "p.off", f"OFF\n5 5 0\n{points}{faces}"))
    assert poly.face_sizes.tolist() == [4, 3, 3, 3, 3]
    assert poly.face(0).tolist() == [0, 3, 2, 1] and poly.face(4).tolist() == [3, 0, 4]


@pytest.mark.parametrize(
    ("faces", "message"),
    [
        # face 2 (counted from 0) names the line; a single colour-map index is refused
        ("3 0 2 1\n3 0 1 3\n3 0 3 2 7\n3 1 2 3\n", r"1 OFF face line .* it lists .* \(line 2\)"),
        ("3 0 2 1\n3 0 1 3\n3 0 3 2\n4 1 2 3\n", r"1 OFF face line declares .* \(line 3\)"),
        ("3 0 2 1\n3 0 1 3\n3 0 3 x 1\n3 1 2 3\n", r"face 2\): 'x' is not a number"),
        (
            "3 0 2 1\n3 0 1.5 3\n3 0 3 2\n3 1 2 3\n",
            r"1 OFF face line has a vertex index that is not an integer \(line 1\)",
        ),
    ],
)
def test_off_face_errors_count_faces_from_zero(tmp_path, faces, message):
    path = write(tmp_path, "t.off", f"OFF\n4 4 6\n{vertex_lines([''] * 4)}{faces}")
    with pytest.raises(MeshFileError, match=message):
        read_polygons(path)


TRIMESH_ASCII_STL = """solid \nfacet normal 0.0 0.0 -1.0
outer loop
vertex 0.0 0.0 0.0
vertex 0.0 1.0 0.0
vertex 1.0 0.0 0.0
endloop
endfacet
facet normal 0.0 -1.0 0.0
outer loop
vertex 0.0 0.0 0.0
vertex 1.0 0.0 0.0
vertex 0.0 0.0 1.0
endloop
endfacet
facet normal -1.0 0.0 0.0
outer loop
vertex 0.0 0.0 0.0
vertex 0.0 0.0 1.0
vertex 0.0 1.0 0.0
endloop
endfacet
facet normal 0.57735 0.57735 0.57735
outer loop
vertex 1.0 0.0 0.0
vertex 0.0 1.0 0.0
vertex 0.0 0.0 1.0
endloop
endfacet

endsolid
"""


def test_trimesh_ascii_stl_with_a_blank_line_before_endsolid_reads(tmp_path):
    mesh = read_mesh(write(tmp_path, "t.stl", TRIMESH_ASCII_STL))
    assert (mesh.n_vertices, mesh.n_faces, mesh.euler_characteristic) == (4, 4, 2)
    # corners are merged by position: each face's corners are the hand-written ones
    corners = mesh.points[mesh.faces]
    np.testing.assert_array_equal(corners[0], [[0, 0, 0], [0, 1, 0], [1, 0, 0]])
    np.testing.assert_array_equal(corners[3], [[1, 0, 0], [0, 1, 0], [0, 0, 1]])


def test_an_ascii_stl_facet_with_two_vertices_is_refused(tmp_path):
    broken = TRIMESH_ASCII_STL.replace(
        "vertex 0.0 0.0 1.0\nendloop\nendfacet\n\n", "endloop\nendfacet\n"
    )
    assert broken != TRIMESH_ASCII_STL
    with pytest.raises(MeshFileError, match=r"4 'facet', 4 'endfacet' and 11 'vertex'"):
        read_mesh(write(tmp_path, "t.stl", broken))


def two_tetrahedra_sharing_a_position():
    """Two tetrahedra touching at one point through two distinct vertices (3 and 4)."""
    points = np.vstack([TETRA, TETRA[3:] + 0.0, TETRA[:3] + np.array([0.0, 0.0, 2.0])])
    second = np.array([[5, 6, 7], [5, 4, 6], [5, 7, 4], [6, 4, 7]])
    return points, np.vstack([TETRA_FACES, second])


def test_coincident_vertices_are_found_in_pairs():
    points, faces = two_tetrahedra_sharing_a_position()
    assert coincident_vertices(points, faces).tolist() == [[3, 4]]
    icosa = generators.icosahedron()
    assert coincident_vertices(icosa.points, icosa.faces).shape == (0, 2)


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_coincident_vertices_pair_each_later_vertex_with_the_first_at_its_place(dtype):
    # 0, 3 and 5 share a place; 1 and 6 differ only in the sign of a zero (the same place);
    # 4 shares 2's place but is in no face; 7 is 2 in float64 only (1e-12 apart)
    points = np.array(
        [[1, 2, 3], [0, 1, 0], [5, 5, 5], [1, 2, 3], [5, 5, 5], [1, 2, 3], [-0.0, 1, 0],
         [5, 5, 5 + 1e-12]],
        dtype=dtype,
    )  # fmt: skip
    faces = np.array([[0, 1, 2], [3, 5, 6], [7, 6, 5]])
    pairs = coincident_vertices(points, faces).tolist()
    expected = [[0, 3], [0, 5], [1, 6]] + ([[2, 7]] if dtype == np.float32 else [])
    assert pairs == expected


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("one_hash", [False, True])
def test_equal_rows_groups_equal_positions_in_order_of_first_appearance(
    monkeypatch, dtype, one_hash
):
    from mesh_duality.core.io import stl

    if one_hash:  # every row the same hash: the exact fallback must give the same groups
        monkeypatch.setattr(stl, "HASH_FACTORS", (np.uint64(0),) * 3)
    rng = np.random.default_rng(3)
    rows = rng.integers(-2, 3, (400, 3)).astype(dtype)
    rows[rng.random(rows.shape) < 0.3] *= -1  # zeros of both signs among them
    rows[rows == 0] = np.where(rng.random(int((rows == 0).sum())) < 0.5, -0.0, 0.0)
    first, inverse = stl.equal_rows(rows)
    seen: dict[tuple, int] = {}  # position -> its group, numbered as first met
    for row in rows.tolist():
        seen.setdefault(tuple(v + 0.0 for v in row), len(seen))
    expected = [seen[tuple(v + 0.0 for v in row)] for row in rows.tolist()]
    assert inverse.tolist() == expected
    assert first.tolist() == [expected.index(g) for g in range(len(seen))]


def test_binary_stl_numbers_vertices_in_order_of_first_appearance(tmp_path):
    import struct

    a, b, c, d = (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 1.0, 0.0), (0.0, 1.0, -0.0)
    triangles = [(c, a, b), (c, d, a)]  # d's -0 is the same place as +0
    body = b"".join(
        struct.pack("<3f", 0, 0, 1) + struct.pack("<9f", *sum(t, ())) + b"\0\0" for t in triangles
    )
    path = tmp_path / "two.stl"
    path.write_bytes(b"binary".ljust(80, b" ") + struct.pack("<I", 2) + body)
    mesh = read_mesh(path)
    assert mesh.points.tolist() == [list(c), list(a), list(b), [0.0, 1.0, 0.0]]
    assert mesh.faces.tolist() == [[0, 1, 2], [0, 3, 1]]


def test_writing_stl_with_coincident_vertices_warns_and_reading_it_back_says_why(tmp_path):
    points, faces = two_tetrahedra_sharing_a_position()
    read_mesh_ok = write_mesh(tmp_path / "ok.ply", points, faces)  # valid: two components
    assert read_mesh_ok is None and read_mesh(tmp_path / "ok.ply").n_vertices == 8
    with pytest.warns(CoincidentVerticesWarning, match="vertices 3 and 4 have the same"):
        write_mesh(tmp_path / "t.stl", points, faces)
    with pytest.raises(NonManifoldVertexError, match=re.escape("STL keeps no vertex indices")):
        read_mesh(tmp_path / "t.stl")


def test_writing_stl_without_coincident_vertices_does_not_warn(tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        write_mesh(tmp_path / "i.stl", generators.icosphere(1))
    assert read_mesh(tmp_path / "i.stl").n_vertices == 42


def test_an_off_file_saved_with_a_byte_order_mark_reads_as_without_it(tmp_path):
    text = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n"
    plain, marked = tmp_path / "plain.off", tmp_path / "marked.off"
    plain.write_text(text, encoding="utf-8")
    marked.write_text(text, encoding="utf-8-sig")  # what some Windows editors save
    assert marked.read_bytes()[:3] == b"\xef\xbb\xbf"
    a, b = read_mesh(plain), read_mesh(marked)
    assert b.n_faces == 4 and np.array_equal(a.points, b.points)
    assert np.array_equal(a.faces, b.faces)
