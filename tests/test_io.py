"""core.io: exact round trips, polygon files, refusal of every broken file, atomic writes.

The broken and tricky files are in ``tests/data/io`` (made by ``make_files.py`` there).
"""

from __future__ import annotations

import dataclasses
import importlib.util
import os
import re
import stat
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

from mesh_duality.core import generators, io
from mesh_duality.core.errors import (
    IndexOutOfRangeError,
    MeshError,
    MeshFileError,
    NonFiniteError,
    NonTriangleFaceError,
    ParameterError,
)
from mesh_duality.core.io import (
    PolygonMesh,
    read_fields,
    read_mesh,
    read_polygons,
    write_mesh,
    write_polygons,
)
from mesh_duality.core.mesh import TriMesh
from mesh_duality.core.topology import CSR

DATA = Path(__file__).resolve().parent / "data" / "io"
PYRAMID = np.array(
    [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.5, 0.5, 0.75]]
)
PYRAMID_FACES = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4], [0, 2, 1], [0, 3, 2]])
MIXED_SIZES = [4, 3, 3, 3, 3]


@pytest.fixture(scope="module")
def meshes() -> dict[str, TriMesh]:
    return {
        "icosphere": generators.icosphere(2),
        "torus": generators.uv_torus(12, 6),
        "grid": generators.grid(5, 4, pattern="alternating"),
    }


def prism() -> PolygonMesh:
    """A hexagonal prism: 2 hexagons, 5 quads and 2 triangles (one quad split)."""
    angle = np.arange(6) * np.pi / 3
    ring = np.column_stack([np.cos(angle), np.sin(angle), np.zeros(6)])
    points = np.vstack([ring, ring + np.array([0.0, 0.0, 1.0])]) + 0.1  # not round numbers
    points[:, 0] *= np.pi
    faces = [[5, 4, 3, 2, 1, 0], [6, 7, 8, 9, 10, 11]]
    for i in range(6):
        j = (i + 1) % 6
        if i == 0:
            faces += [[i, j, j + 6], [i, j + 6, i + 6]]
        else:
            faces.append([i, j, j + 6, i + 6])
    return PolygonMesh.from_faces(points, faces, lines=[[0, 6], [1, 7, 8, 2]])


def no_temp_files(directory: Path) -> bool:
    return not [p for p in directory.iterdir() if ".tmp" in p.name]


# ============================================================================ round trips
@pytest.mark.parametrize("suffix", [".npz", ".ply", ".obj", ".off"])
@pytest.mark.parametrize("name", ["icosphere", "torus", "grid"])
def test_npz_ply_obj_and_off_round_trips_are_exact(tmp_path, meshes, name, suffix):
    """npz and ply store float64 bytes; obj and off write %.17g, which numpy.loadtxt reads
    back correctly rounded: every format gives the same points and faces back."""
    mesh = meshes[name]
    path = tmp_path / f"{name}{suffix}"
    write_mesh(path, mesh)
    back = read_mesh(path)
    assert back.points.dtype == np.float64
    assert np.array_equal(back.points, mesh.points)
    assert np.array_equal(back.faces, mesh.faces)
    assert back.genus == mesh.genus and back.n_boundary_loops == mesh.n_boundary_loops


def test_ply_is_binary_little_endian_float64(tmp_path, meshes):
    path = tmp_path / "m.ply"
    write_mesh(path, meshes["torus"])
    header = path.read_bytes().split(b"end_header\n", 1)[0].decode()
    assert "format binary_little_endian 1.0" in header
    assert "property double x" in header
    assert "property list uchar int vertex_indices" in header


def test_packed_ply_is_byte_identical_to_plyfiles_own_writer(tmp_path, meshes):
    import plyfile  # a dependency: a broken install fails here, it is not skipped

    mesh = meshes["icosphere"]
    ours = tmp_path / "ours.ply"
    write_mesh(ours, mesh, point_data={"h": mesh.points[:, 2]}, face_data={"a": mesh.face_areas})
    vertex = np.empty(mesh.n_vertices, [("x", "<f8"), ("y", "<f8"), ("z", "<f8"), ("h", "<f8")])
    vertex["x"], vertex["y"], vertex["z"] = mesh.points.T
    vertex["h"] = mesh.points[:, 2]
    face = np.empty(mesh.n_faces, [("vertex_indices", object), ("a", "<f8")])
    for f, row in enumerate(mesh.faces.astype("<i4")):
        face[f]["vertex_indices"] = row
    face["a"] = mesh.face_areas
    theirs = tmp_path / "theirs.ply"
    plyfile.PlyData(
        [plyfile.PlyElement.describe(vertex, "vertex"), plyfile.PlyElement.describe(face, "face")],
        byte_order="<",
        comments=["written by mesh-duality (core.io)"],
    ).write(str(theirs))
    assert ours.read_bytes() == theirs.read_bytes()


def _plyfile_polygons(path: Path, poly: PolygonMesh, face_data: dict, len_type: str) -> None:
    """``poly`` written by plyfile's own writer (one row at a time), as core.io's header."""
    import plyfile

    vertex = np.empty(poly.n_points, [("x", "<f8"), ("y", "<f8"), ("z", "<f8")])
    vertex["x"], vertex["y"], vertex["z"] = poly.points.T
    face = np.empty(poly.n_faces, [("vertex_indices", object), *[(n, "<f8") for n in face_data]])
    for f in range(poly.n_faces):
        face[f]["vertex_indices"] = poly.face(f).astype("<i4")
    for name, values in face_data.items():
        face[name] = values
    plyfile.PlyData(
        [
            plyfile.PlyElement.describe(vertex, "vertex"),
            plyfile.PlyElement.describe(face, "face", len_types={"vertex_indices": len_type}),
        ],
        byte_order="<",
        comments=["written by mesh-duality (core.io)"],
    ).write(str(path))


def test_polygons_of_mixed_sizes_are_packed_as_plyfile_writes_them(tmp_path):
    import plyfile  # noqa: F401  (a dependency: _plyfile_polygons writes with it)

    with_lines = prism()
    poly = PolygonMesh.from_faces(with_lines.points, [with_lines.face(f) for f in range(9)])
    sizes = poly.face_sizes
    assert len(set(sizes.tolist())) == 3  # hexagons, quads, triangles, interleaved
    ours, theirs = tmp_path / "ours.ply", tmp_path / "theirs.ply"
    data = {"w": np.arange(poly.n_faces) * 0.5}
    write_polygons(ours, poly, face_data=data)
    _plyfile_polygons(theirs, poly, data, "u1")
    assert ours.read_bytes() == theirs.read_bytes()


@pytest.mark.parametrize("chunk_rows", [1, 2, 4])
def test_faces_written_in_chunks_are_plyfiles_bytes(tmp_path, monkeypatch, chunk_rows):
    """The writer packs a few rows at a time (chunks that cut runs of one face size and
    the faces' fields): the file is still plyfile's own, byte for byte."""
    import plyfile  # noqa: F401  (a dependency: _plyfile_polygons writes with it)

    monkeypatch.setattr("mesh_duality.core.io.ply.CHUNK_ROWS", chunk_rows)
    with_lines = prism()
    poly = PolygonMesh.from_faces(with_lines.points, [with_lines.face(f) for f in range(9)])
    ours, theirs = tmp_path / "ours.ply", tmp_path / "theirs.ply"
    data = {"w": np.arange(poly.n_faces) * 0.25}
    write_polygons(ours, poly, face_data=data)
    _plyfile_polygons(theirs, poly, data, "u1")
    assert ours.read_bytes() == theirs.read_bytes()


def test_a_polygon_of_more_than_255_corners_is_written_with_int_counts(tmp_path):
    import plyfile  # noqa: F401  (a dependency: _plyfile_polygons writes with it)

    k = 300  # a uchar count cannot hold it
    angle = np.linspace(0, 2 * np.pi, k, endpoint=False)
    points = np.vstack([np.column_stack([np.cos(angle), np.sin(angle), np.zeros(k)]), [0, 0, 1]])
    poly = PolygonMesh.from_faces(points, [list(range(k)), [0, 1, k], [1, 2, k]])
    ours, theirs = tmp_path / "ours.ply", tmp_path / "theirs.ply"
    write_polygons(ours, poly)
    assert "property list int int vertex_indices" in ours.read_bytes()[:400].decode(
        "ascii", "replace"
    )
    _plyfile_polygons(theirs, poly, {}, "i4")
    assert ours.read_bytes() == theirs.read_bytes()
    back = read_polygons(ours)
    assert back.face_sizes.tolist() == [k, 3, 3]
    assert np.array_equal(back.face_indices, poly.face_indices)


@pytest.mark.parametrize("rows_per_write", [2, 3, 1 << 16])
def test_text_rows_of_mixed_sizes_and_tags_keep_their_order(monkeypatch, rows_per_write):
    import io as text_io

    from mesh_duality.core.io import files

    monkeypatch.setattr(files, "TEXT_ROWS_PER_WRITE", rows_per_write)  # chunk edges too
    rows = [[1, 2, 3], [4, 5], [6], [7, 8, 9, 10], [11, 12], [13, 14, 15]]
    tags = np.array([0, 1, 2, 0, 1, 0])
    offsets = np.cumsum([0] + [len(r) for r in rows])
    indices = np.concatenate(rows)
    out = text_io.StringIO()
    files.write_index_rows(out, ("f", "l", "p"), offsets, indices, tags)
    expected = "f 1 2 3\nl 4 5\np 6\nf 7 8 9 10\nl 11 12\nf 13 14 15\n"
    assert out.getvalue() == expected
    out = text_io.StringIO()
    points = np.array([[0.1, -2.0, 1e-300], [np.pi, 0.0, -0.0], [1 / 3, 2e300, 5e-324]])
    files.write_point_rows(out, "v", points)
    lines = [line.split() for line in out.getvalue().splitlines()]
    assert [line[0] for line in lines] == ["v"] * 3
    back = np.array([[float(word) for word in line[1:]] for line in lines])
    assert np.array_equal(back, points) and np.array_equal(np.signbit(back), np.signbit(points))


def test_stl_merges_the_triangle_soup_back_to_the_closed_mesh(tmp_path, meshes):
    mesh = meshes["icosphere"]
    path = tmp_path / "sphere.stl"
    write_mesh(path, mesh)
    assert path.stat().st_size == 84 + 50 * mesh.n_faces  # binary STL
    back = read_mesh(path)
    assert back.n_vertices == mesh.n_vertices
    assert back.n_faces == mesh.n_faces and back.is_closed and back.genus == 0
    # same triangles in the same order, at float32 precision
    expected = mesh.points[mesh.faces].astype(np.float32).astype(np.float64)
    assert np.array_equal(back.points[back.faces], expected)


def test_written_stl_reads_in_meshio_as_the_triangles_with_unit_normals(tmp_path, meshes):
    import meshio  # a dependency: a broken install fails here, it is not skipped

    mesh = meshes["torus"]
    path = tmp_path / "torus.stl"
    write_mesh(path, mesh)
    assert not path.read_bytes()[:80].lstrip().lower().startswith(b"solid")  # binary
    theirs = meshio.read(path)
    corners = mesh.points[mesh.faces].astype(np.float32)
    assert np.array_equal(theirs.points[theirs.cells_dict["triangle"]], corners)
    import struct

    records = list(struct.iter_unpack("<12fH", path.read_bytes()[84:]))  # 50 bytes each
    assert len(records) == mesh.n_faces and {r[12] for r in records} == {0}
    normals = np.array([r[:3] for r in records])
    np.testing.assert_allclose(normals, mesh.face_normals, atol=1e-6)


def test_fields_round_trip_through_ply_and_npz(tmp_path, meshes):
    mesh = meshes["torus"]
    point_data = {
        "height": mesh.points[:, 2],
        "label": np.arange(mesh.n_vertices) % 7,
        "flag": np.arange(mesh.n_vertices) % 2 == 0,
    }
    face_data = {"area": mesh.face_areas, "valence32": np.full(mesh.n_faces, 6, np.float32)}
    for suffix in (".ply", ".npz"):
        path = tmp_path / f"fields{suffix}"
        write_mesh(path, mesh, point_data=point_data, face_data=face_data)
        points_back, faces_back = read_fields(path)
        assert set(points_back) == set(point_data) and set(faces_back) == set(face_data)
        for name, values in {**point_data, **face_data}.items():
            got = points_back.get(name, faces_back.get(name))
            assert np.array_equal(got, values), (suffix, name)
        assert faces_back["valence32"].dtype == np.float32
        assert np.array_equal(read_mesh(path).points, mesh.points)
    header = (tmp_path / "fields.ply").read_bytes().split(b"end_header", 1)[0]
    assert b"property double height" in header and b"property int label" in header
    assert b"property double area" in header and b"property float valence32" in header


def test_npz_holds_plain_arrays(tmp_path, meshes):
    mesh = meshes["grid"]
    write_mesh(tmp_path / "m.npz", mesh, face_data={"area": mesh.face_areas})
    with np.load(tmp_path / "m.npz", allow_pickle=False) as archive:
        assert sorted(archive.files) == ["face_data.area", "faces", "points"]
        assert archive["points"].dtype == np.float64 and archive["faces"].dtype == np.int64
        assert archive["faces"].shape == (mesh.n_faces, 3)


def test_write_mesh_accepts_points_and_faces(tmp_path):
    write_mesh(tmp_path / "p.ply", PYRAMID, PYRAMID_FACES)
    assert np.array_equal(read_mesh(tmp_path / "p.ply").faces, PYRAMID_FACES)
    with pytest.raises(NonTriangleFaceError, match=r"q\.ply.*write_polygons"):
        write_mesh(tmp_path / "q.ply", PYRAMID, [[0, 1, 2, 3]])
    assert not (tmp_path / "q.ply").exists()


# ============================================================================ polygons
@pytest.mark.parametrize(
    "name",
    ["quad_pyramid_ascii.ply", "quad_pyramid_binary.ply", "quad_pyramid.obj", "quad_pyramid.off"],
)
def test_quads_are_read_as_polygons_and_refused_as_a_triangle_mesh(name):
    poly = read_polygons(DATA / name)
    assert poly.face_sizes.tolist() == MIXED_SIZES
    assert poly.face(0).tolist() == [0, 3, 2, 1] and poly.face(4).tolist() == [3, 0, 4]
    assert np.array_equal(poly.points, PYRAMID)
    assert not poly.is_triangle_mesh
    with pytest.raises(NonTriangleFaceError) as info:
        read_mesh(DATA / name)
    message = str(info.value)
    assert message.startswith(name)
    assert (
        "1 face of 5 is not a triangle (size 4) (face 0)" in message and "read_polygons" in message
    )
    with pytest.raises(NonTriangleFaceError):
        poly.to_trimesh()


@pytest.mark.parametrize("suffix", [".ply", ".obj", ".off", ".npz"])
def test_polygon_round_trips(tmp_path, suffix):
    poly = prism()
    path = tmp_path / f"prism{suffix}"
    if suffix in (".ply", ".off"):  # these formats have no polylines
        with pytest.raises(MeshFileError, match="polylines"):
            write_polygons(path, poly)
        poly = PolygonMesh(poly.points, poly.face_offsets, poly.face_indices)
    fields = {"k": np.arange(9), "w": np.linspace(0, 1, 9)} if suffix in (".ply", ".npz") else {}
    write_polygons(path, poly, face_data=fields)
    back = read_polygons(path)
    for name, values in fields.items():
        assert np.array_equal(read_fields(path)[1][name], values)
    assert back.face_sizes.tolist() == [6, 6, 3, 3, 4, 4, 4, 4, 4]
    assert np.array_equal(back.face_offsets, poly.face_offsets)
    assert np.array_equal(back.face_indices, poly.face_indices)
    assert np.array_equal(back.lines.offsets, poly.lines.offsets)
    assert np.array_equal(back.lines.indices, poly.lines.indices)
    assert np.array_equal(back.points, poly.points)


def test_npz_polygons_use_csr_arrays(tmp_path):
    write_polygons(tmp_path / "p.npz", prism(), face_data={"k": np.arange(9)})
    with np.load(tmp_path / "p.npz") as archive:
        assert sorted(archive.files) == [
            "face_data.k", "face_indices", "face_offsets", "line_indices", "line_offsets", "points",
        ]  # fmt: skip


def test_obj_relative_indices_lines_and_texture_faces():
    relative = read_mesh(DATA / "pyramid_relative.obj")
    assert np.array_equal(relative.faces, PYRAMID_FACES)
    assert np.array_equal(relative.points, PYRAMID)
    assert np.array_equal(read_mesh(DATA / "pyramid_vt_vn.obj").faces, PYRAMID_FACES)
    lines = read_polygons(DATA / "pyramid_lines.obj")
    assert lines.n_faces == 6 and lines.n_lines == 2
    assert lines.lines.row(0).tolist() == [0, 1, 2, 3, 0] and lines.lines.row(1).tolist() == [4, 2]
    assert read_mesh(DATA / "pyramid_lines.obj").n_faces == 6  # polylines are not faces


@pytest.mark.parametrize(
    "name",
    [
        "pyramid_ascii.ply",
        "pyramid_binary.ply",
        "pyramid_float.ply",
        "pyramid_ascii.stl",
        "pyramid_binary.stl",
        "solid_header_binary.stl",
        "pyramid.off",
    ],
)
def test_valid_files_written_by_others(name):
    mesh = read_mesh(DATA / name)
    assert mesh.n_vertices == 5 and mesh.n_faces == 6 and mesh.is_closed
    # the same triangles (every coordinate here is exact in float32 too); STL vertices are
    # numbered in order of first appearance in the triangle soup
    assert np.array_equal(mesh.points[mesh.faces], PYRAMID[PYRAMID_FACES])
    if not name.endswith(".stl"):
        assert np.array_equal(mesh.points, PYRAMID) and np.array_equal(mesh.faces, PYRAMID_FACES)


def test_polygon_mesh_checks_its_arrays():
    poly = prism()
    assert poly.n_faces == 9 and poly.n_points == 12 and poly.n_lines == 2
    assert not poly.points.flags.writeable and not poly.face_indices.flags.writeable
    tri = PolygonMesh.from_trimesh(generators.icosahedron())
    assert tri.is_triangle_mesh and tri.to_trimesh().n_faces == 20
    with pytest.raises(
        IndexOutOfRangeError, match=r"1 face uses a vertex index outside 0\.\.4 .* \(face 0\)"
    ):
        PolygonMesh.from_faces(PYRAMID, [[0, 1, 5]])
    with pytest.raises(MeshError, match="fewer than 3 vertices"):
        PolygonMesh.from_faces(PYRAMID, [[0, 1, 2], [0, 1]])
    with pytest.raises(MeshError, match="offsets must start at 0"):
        PolygonMesh(PYRAMID, [0, 3], [0, 1, 2, 3])
    with pytest.raises(MeshError, match=r"shape \(n, 3\)"):
        PolygonMesh(PYRAMID[:, :2], [0, 3], [0, 1, 2])


# ============================================================================ broken files
BAD_FILES = [
    ("empty.ply", MeshFileError, "empty"),
    ("empty.obj", MeshFileError, "empty"),
    ("empty.stl", MeshFileError, "empty"),
    ("empty.off", MeshFileError, "empty"),
    ("empty.npz", MeshFileError, "empty"),
    ("truncated_binary.ply", MeshFileError, "early end-of-file"),
    ("truncated_ascii.ply", MeshFileError, "early end-of-line"),
    ("short_faces_binary.ply", MeshFileError, "early end-of-file"),
    ("short_faces_ascii.ply", MeshFileError, "early end-of-file"),
    ("many_faces_binary.ply", MeshFileError, "claims 5 'vertex' elements and 100 'face'"),
    ("huge_faces.ply", MeshFileError, "1000000000 'face' elements"),
    ("huge_vertices_ascii.ply", MeshFileError, "1000000000 'vertex' elements"),
    ("not_a_mesh.ply", MeshFileError, "not a PLY file"),
    ("out_of_range.obj", IndexOutOfRangeError, "outside 0..4"),
    ("zero_index.obj", MeshFileError, "not a valid OBJ file"),
    ("bad_number.obj", MeshFileError, "could not convert string 'abc'"),
    ("nan.obj", NonFiniteError, "NaN or inf"),
    ("two_index_face.obj", MeshFileError, "Degenerated face"),
    ("truncated_binary.stl", MeshFileError, "claims 6 triangles = 384 bytes"),
    ("huge_binary.stl", MeshFileError, "claims 1000000000 triangles"),
    ("text_renamed.stl", MeshFileError, "not an STL file"),
    ("ascii_no_endsolid.stl", MeshFileError, "truncated"),
    ("truncated.off", MeshFileError, "only 11 data lines"),
    ("huge_faces.off", MeshFileError, "1000000000 faces"),
    ("bad_count.off", MeshFileError, "declares a vertex count different"),
    ("huge_faces.npz", MeshFileError, r"claims shape \(1000000000, 3\)"),
    ("not_a_zip.npz", MeshFileError, "not a zip archive"),
    ("mesh.xyz", MeshFileError, "unknown mesh file format '.xyz'"),
    ("missing.ply", MeshFileError, "no such file"),
]


@pytest.mark.parametrize(("name", "error", "detail"), BAD_FILES)
def test_broken_files_raise_an_error_naming_the_file(name, error, detail):
    for reader in (read_mesh, read_polygons):
        with pytest.raises(error, match=detail) as info:
            reader(DATA / name)
        assert type(info.value) is error
        assert str(info.value).startswith(f"{name}: ")
        assert info.value.path == str(DATA / name)


@pytest.mark.parametrize(
    "name", ["huge_faces.ply", "huge_vertices_ascii.ply", "huge_faces.off", "huge_faces.npz"]
)
def test_a_header_claiming_1e9_elements_is_refused_without_allocating(name):
    read_mesh(DATA / "pyramid.off")  # imports and caches outside the measurement
    tracemalloc.start()
    start = time.perf_counter()
    try:
        with pytest.raises(MeshFileError, match="1000000000"):
            read_mesh(DATA / name)
        elapsed = time.perf_counter() - start
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < 4 * 2**20, f"peak {peak / 2**20:.1f} MiB"
    assert elapsed < 60.0  # a hang guard (allocating 10⁹ faces takes minutes), not a speed check


# ============================================================================ atomic writes
def failing_writer(tmp_paths: list[Path]):
    def write(path, *args):
        tmp_paths.append(Path(path))
        Path(path).write_bytes(b"half a file")
        raise OSError(28, "No space left on device")

    return write


@pytest.mark.parametrize("suffix", [".ply", ".obj", ".npz"])
def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch, suffix):
    path = tmp_path / f"mesh{suffix}"
    write_mesh(path, PYRAMID, PYRAMID_FACES)
    before = path.read_bytes()
    seen: list[Path] = []
    fmt = io._FORMATS[suffix]
    monkeypatch.setitem(io._FORMATS, suffix, dataclasses.replace(fmt, write=failing_writer(seen)))
    # the target as given and the reason only, never the temporary file's name
    expected = f"{path}: cannot write: No space left on device"
    with pytest.raises(MeshFileError, match=f"^{re.escape(expected)}$") as info:
        write_mesh(path, generators.icosahedron())
    assert isinstance(info.value.__cause__, OSError)
    assert seen and seen[0].parent == tmp_path and seen[0].suffix == suffix
    assert path.read_bytes() == before
    assert no_temp_files(tmp_path) and sorted(tmp_path.iterdir()) == [path]


def test_a_failed_rename_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch):
    path = tmp_path / "mesh.off"
    write_mesh(path, PYRAMID, PYRAMID_FACES)
    before = path.read_bytes()

    def refuse(*_):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(io.os, "replace", refuse)
    expected = f"{path}: cannot write: Permission denied"
    with pytest.raises(MeshFileError, match=f"^{re.escape(expected)}$"):
        write_mesh(path, generators.icosahedron())
    assert path.read_bytes() == before and no_temp_files(tmp_path)


def test_a_refused_write_touches_nothing(tmp_path):
    path = tmp_path / "m.stl"
    path.write_bytes(b"old")
    poly = prism()
    without_lines = PolygonMesh(poly.points, poly.face_offsets, poly.face_indices)
    with pytest.raises(NonTriangleFaceError, match=r"^m\.stl: STL files hold triangles only"):
        write_polygons(path, without_lines)
    with pytest.raises(MeshFileError, match="cannot store per-vertex"):
        write_mesh(tmp_path / "m.obj", PYRAMID, PYRAMID_FACES, point_data={"h": np.ones(5)})
    with pytest.raises(ParameterError, match=r"first dimension must be 5"):
        write_mesh(tmp_path / "m.ply", PYRAMID, PYRAMID_FACES, point_data={"h": np.ones(4)})
    missing = tmp_path / "no" / "dir.ply"
    with pytest.raises(MeshFileError, match=f"^{re.escape(str(missing))}: cannot write: No such"):
        write_mesh(missing, PYRAMID, PYRAMID_FACES)
    with pytest.raises(MeshFileError, match="unknown mesh file format"):
        write_mesh(tmp_path / "m.xyz", PYRAMID, PYRAMID_FACES)
    assert path.read_bytes() == b"old" and sorted(tmp_path.iterdir()) == [path]


@pytest.mark.skipif(os.name != "posix", reason="POSIX permissions")
def test_a_write_keeps_the_permissions_of_the_file_it_replaces(tmp_path):
    path = tmp_path / "m.ply"
    write_mesh(path, PYRAMID, PYRAMID_FACES)
    os.chmod(path, 0o640)
    write_mesh(path, generators.icosahedron())
    assert stat.S_IMODE(path.stat().st_mode) == 0o640
    assert read_mesh(path).n_faces == 20


# ============================================================================ registration
@pytest.fixture
def registry(monkeypatch):
    """An isolated copy of the format table (without the app's VTK formats)."""
    table = {k: v for k, v in io._FORMATS.items() if k not in (".vtk", ".vtp")}
    monkeypatch.setattr(io, "_FORMATS", table)
    return table


def test_core_alone_refuses_vtk_formats_with_a_pointer_to_the_app(registry, tmp_path):
    for name in ("mesh.vtp", "mesh.vtk"):
        with pytest.raises(MeshFileError, match=r"needs? the app package") as info:
            read_mesh(tmp_path / name)
        assert str(info.value).startswith(name)
        with pytest.raises(MeshFileError, match=r"app\.meshio_vtk"):
            write_mesh(tmp_path / name, PYRAMID, PYRAMID_FACES)
    assert ".vtp" not in io.SUPPORTED_READ and ".ply" in io.SUPPORTED_WRITE


def test_register_format_plugs_a_reader_and_a_writer_in(registry, tmp_path):
    def write(path, polygons, point_data, face_data):
        with open(path, "wb") as fh:
            np.save(fh, polygons.points, allow_pickle=False)

    def read(path):
        return PolygonMesh(np.load(path), [0, 3, 6, 9, 12, 15, 18], PYRAMID_FACES.ravel())

    io.register_format(".toy", read, write, name="Toy")
    assert ".toy" in io.SUPPORTED_READ and ".toy" in io.SUPPORTED_WRITE
    write_mesh(tmp_path / "a.toy", PYRAMID, PYRAMID_FACES)
    assert np.array_equal(read_mesh(tmp_path / "a.toy").faces, PYRAMID_FACES)
    with pytest.raises(ParameterError, match="built-in"):
        io.register_format(".ply", read, write)
    io.register_format("bad", None, write)  # write-only, suffix without dot
    assert ".bad" in io.SUPPORTED_WRITE and ".bad" not in io.SUPPORTED_READ
    with pytest.raises(MeshFileError, match="cannot read BAD files"):
        read_mesh(tmp_path / "a.bad")


# ============================================================================ VTK (app side)
# (pyvista is a dependency: these tests run, or fail on a broken install; never skipped)


@pytest.mark.parametrize("suffix", [".vtp", ".vtk"])
def test_vtk_formats_through_the_app(tmp_path, meshes, suffix):
    import mesh_duality.app.meshio_vtk  # noqa: F401  (registers .vtk and .vtp)

    assert suffix in io.SUPPORTED_READ and suffix in io.SUPPORTED_WRITE
    mesh = meshes["torus"]
    path = tmp_path / f"torus{suffix}"
    write_mesh(path, mesh, point_data={"h": mesh.points[:, 2]}, face_data={"a": mesh.face_areas})
    back = read_mesh(path)
    assert np.array_equal(back.points, mesh.points) and np.array_equal(back.faces, mesh.faces)
    point_data, face_data = read_fields(path)
    assert np.array_equal(point_data["h"], mesh.points[:, 2])
    assert np.array_equal(face_data["a"], mesh.face_areas)
    poly = prism()
    write_polygons(tmp_path / f"prism{suffix}", poly)
    back_poly = read_polygons(tmp_path / f"prism{suffix}")
    assert np.array_equal(back_poly.face_indices, poly.face_indices)
    assert np.array_equal(back_poly.lines.indices, poly.lines.indices)
    assert np.array_equal(back_poly.points, poly.points)
    # a truncated file is refused, not read partly; so is garbage
    content = path.read_bytes()
    (tmp_path / f"cut{suffix}").write_bytes(content[: len(content) // 2])
    (tmp_path / f"junk{suffix}").write_bytes(b"not a VTK file\n")
    for name in (f"cut{suffix}", f"junk{suffix}"):
        # (VTK 9.4's legacy reader reads a cut file without an error: its cells then point
        # past its points, which the mesh check refuses, naming the file all the same)
        with pytest.raises(MeshError) as info:
            read_mesh(tmp_path / name)
        assert str(info.value).startswith(f"{name}: ")
    assert no_temp_files(tmp_path)


def test_vtk_unstructured_grid_of_polygons(tmp_path):
    import meshio

    import mesh_duality.app.meshio_vtk  # noqa: F401

    path = tmp_path / "grid.vtk"
    meshio.write(
        str(path),
        meshio.Mesh(PYRAMID, [("triangle", PYRAMID_FACES)]),
        file_format="vtk",
        binary=True,
    )
    mesh = read_mesh(path)
    assert np.array_equal(mesh.points, PYRAMID) and np.array_equal(mesh.faces, PYRAMID_FACES)


# ============================================================================ test data
def test_committed_test_files_match_their_generator():
    spec = importlib.util.spec_from_file_location("make_files", DATA / "make_files.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    for name, content in module.build().items():
        assert (DATA / name).read_bytes() == content, name


def test_lines_may_be_given_as_a_csr_or_an_offsets_indices_pair():
    for lines in (CSR(np.array([0, 2]), np.array([3, 4])), ([0, 2], [3, 4])):
        poly = PolygonMesh(PYRAMID, [0, 3], [0, 1, 2], lines)  # type: ignore[arg-type]
        assert poly.lines.row(0).tolist() == [3, 4] and poly.n_lines == 1


@pytest.mark.parametrize(
    ("largest", "listed"),
    [(10, "sizes 4, 5, 6, 7, 8, 9, 10)"), (13, "sizes 4, 5, 6, 7, 8, 9, …, 13)")],
)
def test_the_refusal_of_polygons_names_every_size_or_says_it_leaves_some_out(largest, listed):
    # one polygon of each size 4 … largest around a circle, plus one triangle
    faces, points = [[0, 1, 2]], [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    for k in range(4, largest + 1):
        start = len(points)
        angles = np.linspace(0.0, 2.0 * np.pi, k, endpoint=False)
        points += [[np.cos(a), np.sin(a), float(k)] for a in angles]
        faces.append(list(range(start, start + k)))
    poly = PolygonMesh.from_faces(np.array(points), faces)
    with pytest.raises(NonTriangleFaceError) as info:
        poly.to_trimesh()
    assert f"{largest - 3} faces of {largest - 2} are not triangles ({listed}" in str(info.value)


@pytest.mark.parametrize("action", ["read", "write"])
def test_an_unknown_suffix_lists_every_format_the_command_handles(tmp_path, action):
    path = tmp_path / "mesh.xyz"
    path.write_text("")
    with pytest.raises(MeshFileError) as info:
        read_mesh(path) if action == "read" else write_mesh(path, generators.octahedron())
    listed = str(info.value).split(f"can {action} ")[1]
    assert set(listed.split(", ")) == {".ply", ".obj", ".stl", ".off", ".npz", ".vtk", ".vtp"}


def test_the_claimed_face_count_is_read_from_the_header_alone(tmp_path):
    """PLY, OFF and binary STL headers give the face count without reading the file; a
    format without one, a missing file or a garbled header give None."""
    from mesh_duality.core import generators
    from mesh_duality.core.io import claimed_face_count, write_mesh

    mesh = generators.icosphere(1)  # 80 faces
    for suffix in ("ply", "off", "stl"):
        write_mesh(tmp_path / f"m.{suffix}", mesh)
        assert claimed_face_count(tmp_path / f"m.{suffix}") == 80
    write_mesh(tmp_path / "m.obj", mesh)
    assert claimed_face_count(tmp_path / "m.obj") is None
    assert claimed_face_count(tmp_path / "none.ply") is None
    (tmp_path / "bad.off").write_text("OFF\nnot numbers\n")
    assert claimed_face_count(tmp_path / "bad.off") is None
