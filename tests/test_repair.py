"""Repair on request (core.mesh_repair, ``mesh-duality repair``): fixes what TriMesh refuses.

Expectations are independent of the code: the corpus files are made from meshes whose
repaired form is known (the icosahedron before its faces were flipped, its vertex
duplicated, …), and CORPUS.json lists the counts each repair must report.
"""

from __future__ import annotations

import importlib.util
import json
import time
from pathlib import Path

import numpy as np
import pytest

from mesh_duality.app.cli import main
from mesh_duality.core import TriMesh, errors
from mesh_duality.core.errors import (
    CoordinateTooLargeError,
    EmptyMeshError,
    IndexOutOfRangeError,
    MeshError,
    NonFiniteError,
    ParameterError,
)
from mesh_duality.core.io import read_mesh, read_polygons
from mesh_duality.core.mesh_repair import ACTIONS, RepairReport, repair, repair_polygons
from tests.meshes import canonical_faces

BAD = Path(__file__).resolve().parent / "data" / "bad"
CORPUS = json.loads((BAD / "CORPUS.json").read_text(encoding="utf-8"))
REPAIRABLE = [e for e in CORPUS if e["repairable"]]
_spec = importlib.util.spec_from_file_location("make_corpus", BAD / "make_corpus.py")
make_corpus = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(make_corpus)
ICO_P, ICO_F = make_corpus.ICO_POINTS, make_corpus.ICO_FACES


def _face_set(faces) -> set[tuple[int, ...]]:
    return {tuple(f) for f in canonical_faces(np.asarray(faces)).tolist()}


def _signed_volume(points, faces) -> float:
    p = np.asarray(points)[np.asarray(faces)]
    return float(np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6.0)


# ------------------------------------------------------------------------ the corpus
def _param(entry):
    issue = entry.get("known_issue")
    marks = [pytest.mark.xfail(strict=True, reason=issue)] if issue else []
    return pytest.param(entry, id=entry["file"], marks=marks)


@pytest.mark.parametrize("entry", [_param(e) for e in REPAIRABLE])
def test_repair_command_fixes_each_repairable_file_and_reports_the_counts(entry, tmp_path, capsys):
    refused = main(["info", str(BAD / entry["file"])])
    line = capsys.readouterr().err.strip()
    if refused == 3:  # a file `info` refuses points to the command that fixes it
        assert f"; `mesh-duality repair {BAD / entry['file']} -o OUT.ply` " in line, line
    out = tmp_path / "repaired.ply"
    code = main(["repair", str(BAD / entry["file"]), "-o", str(out), "--json"])
    captured = capsys.readouterr()
    assert code == 0, captured.err
    report = json.loads(captured.out)
    expected = {name: entry["repair"].get(name, 0) for name in ACTIONS}
    assert report["changes"] == expected
    assert report["changed"] == any(expected.values())
    mesh = read_mesh(out)  # validated on reading: the repaired file is a valid TriMesh
    want = entry["repaired"]
    assert (mesh.n_vertices, mesh.n_faces, mesh.euler_characteristic) == (
        want["vertices"],
        want["faces"],
        want["euler"],
    )
    assert report["output"]["n_faces"] == want["faces"]


@pytest.mark.parametrize("entry", REPAIRABLE[:3], ids=[e["file"] for e in REPAIRABLE[:3]])
def test_repair_text_output_lists_every_action_with_its_count(entry, tmp_path, capsys):
    out = tmp_path / "repaired.obj"
    assert main(["repair", str(BAD / entry["file"]), "-o", str(out)]) == 0
    text = capsys.readouterr().out
    for name in ACTIONS:
        count = entry["repair"].get(name, 0)
        assert any(line.split() == [str(count), f"{name}:", *ACTIONS[name].split()]
                   for line in text.splitlines()), name  # fmt: skip
    assert f"{entry['repaired']['faces']} faces" in text


def test_repair_of_a_valid_file_says_there_was_nothing_to_repair(tmp_path, capsys):
    out = tmp_path / "same.off"
    assert main(["repair", str(BAD / "single_triangle.obj"), "-o", str(out)]) == 0
    assert "nothing to repair" in capsys.readouterr().out
    assert read_mesh(out).faces.tolist() == [[0, 1, 2]]


@pytest.mark.parametrize(
    "name,keyword",
    [
        ("nan_coordinates.ply", "NaN or inf"),
        ("billion_faces.ply", "claims"),
        ("zero_bytes.stl", "empty"),
        ("out_of_range_index.obj", "outside"),
        ("all_coincident.off", "nothing left"),
        ("huge_coordinates.off", "too large"),
    ],
)
def test_repair_refuses_what_it_cannot_know_in_one_line(name, keyword, tmp_path, capsys):
    out = tmp_path / "never.ply"
    assert main(["repair", str(BAD / name), "-o", str(out)]) == 3
    captured = capsys.readouterr()
    lines = captured.err.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {name}: ") and keyword in lines[0]
    assert not out.exists()


UNREPAIRABLE = [e for e in CORPUS if not e["repairable"]]


@pytest.mark.parametrize("entry", UNREPAIRABLE, ids=[e["file"] for e in UNREPAIRABLE])
def test_every_unrepairable_file_raises_its_repair_error_in_one_line(entry, tmp_path, capsys):
    """CORPUS.json's ``repair_error``: what repair raises for a file it cannot fix."""
    expected = getattr(errors, entry["repair_error"])
    with pytest.raises(MeshError) as info:
        repair_polygons(read_polygons(BAD / entry["file"]))
    assert type(info.value) is expected, f"{type(info.value).__name__}: {info.value}"
    out = tmp_path / "never.ply"
    assert main(["repair", str(BAD / entry["file"]), "-o", str(out)]) == 3
    captured = capsys.readouterr()
    lines = captured.err.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {entry['file']}: "), captured.err
    assert captured.out == "" and not out.exists()


# ------------------------------------------------------------------------ restoring known meshes
def test_flipped_faces_are_flipped_back_to_the_original_outward_faces():
    faces = ICO_F.copy()
    faces[[3, 7, 12]] = faces[[3, 7, 12], ::-1]
    result = repair(ICO_P, faces)
    assert result.report == RepairReport(flipped_faces=3)
    assert _face_set(result.faces) == _face_set(ICO_F)
    assert result.faces.tolist()[:3] == ICO_F[:3].tolist()  # untouched faces kept as they were


def test_an_inside_out_closed_mesh_is_turned_outward_by_its_signed_volume():
    result = repair(ICO_P, ICO_F[:, ::-1])
    assert result.report.flipped_faces == 20
    assert _signed_volume(result.points, result.faces) > 0
    assert _face_set(result.faces) == _face_set(ICO_F)


def test_an_open_mesh_keeps_the_orientation_most_of_its_faces_had():
    # a fan of 6 triangles around vertex 0 (a disc), two of them reversed
    ring = np.array([[np.cos(a), np.sin(a), 0.0] for a in np.linspace(0, 2 * np.pi, 7)[:-1]])
    points = np.vstack([[0.0, 0, 0], ring])
    faces = np.array([[0, 1 + i, 1 + (i + 1) % 6] for i in range(6)])
    broken = faces.copy()
    broken[[1, 4]] = broken[[1, 4], ::-1]
    result = repair(points, broken)
    assert result.report.flipped_faces == 2
    assert result.faces.tolist() == faces.tolist()


def test_duplicate_vertices_are_merged_and_the_output_keeps_the_input_order():
    points = np.vstack([ICO_P, ICO_P[[0, 5]]])  # 12 duplicates 0, 13 duplicates 5
    faces = ICO_F.copy()
    faces[faces == 5] = 13
    faces[2:5][faces[2:5] == 0] = 12
    result = repair(points, faces)
    assert result.report == RepairReport(merged_vertices=2)
    np.testing.assert_array_equal(result.points, ICO_P)
    assert result.faces.tolist() == ICO_F.tolist()
    assert result.vertex_map.tolist() == [*range(12), 0, 5]


def test_minus_zero_equals_zero_when_merging_exactly():
    points = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [-0.0, 0, -0.0]])
    result = repair(points, [[0, 1, 2], [3, 2, 1]])
    assert result.report.merged_vertices == 1
    assert result.report.dropped_duplicate_faces == 1


def test_tolerance_merges_near_vertices_and_zero_tolerance_does_not():
    rng = np.random.default_rng(1)
    points = np.vstack([ICO_P, ICO_P[:1] + rng.normal(scale=1e-9, size=(1, 3))])
    faces = ICO_F.copy()
    faces[2:5][faces[2:5] == 0] = 12
    exact = repair(points, faces)
    assert exact.report.merged_vertices == 0
    assert TriMesh(exact.points, exact.faces).n_boundary_loops == 1  # the slit stays
    near = repair(points, faces, tolerance=1e-6)
    assert near.report.merged_vertices == 1
    assert near.faces.tolist() == ICO_F.tolist()
    np.testing.assert_array_equal(near.points, ICO_P)  # the first vertex's position is kept


def test_tolerance_merges_chains_of_close_points():
    points = np.array([[0.0, 0, 0], [0.4, 0, 0], [0.8, 0, 0], [0, 1, 0], [2, 0, 0]])
    result = repair(points, [[0, 3, 4], [1, 3, 4], [2, 4, 3]], tolerance=0.5)
    assert result.report.merged_vertices == 2  # 0-1 and 1-2 are close, so 0, 1, 2 merge
    assert result.points.shape[0] == 3


def test_polygons_become_triangle_fans_with_their_orientation():
    square = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 1.5, 0]])
    result = repair(square, [[0, 1, 2, 3], [3, 2, 4]])
    assert result.report == RepairReport(triangulated_polygons=1)
    assert result.faces.tolist() == [[0, 1, 2], [0, 2, 3], [3, 2, 4]]
    assert result.face_origin.tolist() == [0, 0, 1]


def _signed_areas(points: np.ndarray, faces: np.ndarray, normal) -> np.ndarray:
    a, b, c = (points[faces[:, i]] for i in range(3))
    return np.cross(b - a, c - a) @ np.asarray(normal, dtype=float) / 2


@pytest.mark.parametrize("offset", [0.0, 1e9])  # far from the origin: no cancellation
def test_a_non_convex_quad_is_cut_along_the_diagonal_from_its_reflex_corner(offset):
    # a chevron (area 4, counter-clockwise seen from +z) listed from (4, 0): the fan from
    # there would cover the notch and turn its second triangle over
    chevron = np.array([[4.0, 0, 0], [2, 3, 0], [0, 0, 0], [2, 1, 0]]) + offset
    result = repair(chevron, [[0, 1, 2, 3]])
    assert result.report == RepairReport(triangulated_polygons=1)
    assert {frozenset(f) for f in result.faces.tolist()} == {
        frozenset({3, 0, 1}),  # the only diagonal inside: (2, 1)-(2, 3)
        frozenset({3, 1, 2}),
    }
    areas = _signed_areas(result.points, result.faces, [0, 0, 1])
    assert np.all(areas > 0) and np.isclose(areas.sum(), 4.0)  # the polygon's orientation


def test_a_non_convex_polygon_in_a_tilted_plane_is_ear_clipped_into_its_own_area():
    # an L of six corners (area 3), first corner at the far end of a leg, turned in 3D
    ell = np.array([[2.0, 1, 0], [1, 1, 0], [1, 2, 0], [0, 2, 0], [0, 0, 0], [2, 0, 0]])
    angle = 0.7
    turn = np.array(
        [[1, 0, 0], [0, np.cos(angle), -np.sin(angle)], [0, np.sin(angle), np.cos(angle)]]
    )
    points = ell @ turn.T + [5.0, -3.0, 2.0]
    normal = turn @ [0.0, 0.0, 1.0]
    fan = np.array([[0, j, j + 1] for j in range(1, 5)])
    assert (_signed_areas(points, fan, normal) < 0).any()  # the fan would fold
    result = repair(points, [list(range(6))])
    assert result.faces.shape == (4, 3) and result.face_origin.tolist() == [0, 0, 0, 0]
    areas = _signed_areas(result.points, result.faces, normal)
    assert np.all(areas > 0) and np.isclose(areas.sum(), 3.0)
    mesh = result.mesh()  # one disc: a valid mesh with one boundary loop of the 6 corners
    assert mesh.n_faces == 4 and len(mesh.boundary_loops) == 1
    assert len(mesh.boundary_loops[0]) == 6


def _star_polygons(sizes: list[int], seed: int = 7):
    """Simple non-convex polygons, each in a plane of its own far from the others: corners
    at increasing angles around a centre, less than pi apart, with random radii (the
    centre sees the whole boundary: star-shaped, so simple), then turned and moved. Their
    points, faces, normals and areas (the shoelace formula in the polygon's plane)."""
    rng = np.random.default_rng(seed)
    points, faces, normals, areas = [], [], [], []
    start = 0
    for k in sizes:
        angle = 2 * np.pi * (np.arange(k) + rng.uniform(0, 0.8, k)) / k  # gaps < pi
        radius = rng.uniform(0.05, 1.0, k)
        x, y = radius * np.cos(angle), radius * np.sin(angle)
        areas.append(0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
        turn, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        turn *= np.sign(np.linalg.det(turn))  # a rotation: counter-clockwise about turn·z
        points.append(np.stack([x, y, np.zeros(k)], axis=1) @ turn.T + rng.uniform(-500, 500, 3))
        normals.append(turn[:, 2])
        faces.append(list(range(start, start + k)))
        start += k
    return np.vstack(points), faces, np.array(normals), np.array(areas)


@pytest.mark.parametrize("sizes", [[4] * 300 + [5, 6, 7, 8] * 50, [9, 40, 41, 120]])
def test_non_convex_polygons_of_every_size_are_cut_into_their_own_area(sizes):
    # many small polygons are clipped together, large ones one at a time; in every case:
    # k - 2 triangles of the polygon's own corners, each turned as the polygon, whose
    # areas sum to the polygon's (so none lies outside it or over another)
    points, faces, normals, areas = _star_polygons(sizes)
    folds = [
        (
            _signed_areas(
                points, np.array([[f[0], f[j], f[j + 1]] for j in range(1, len(f) - 1)]), n
            )
            < 0
        ).any()
        for f, n in zip(faces, normals, strict=True)
    ]
    folded_sizes = {k for k, fold in zip(sizes, folds, strict=True) if fold}
    assert sum(folds) >= len(sizes) / 6  # these are ear-clipped: fans would fold
    assert folded_sizes >= set(sizes) - {9}
    result = repair(points, faces)
    assert result.report.triangulated_polygons == len(sizes)
    origin = result.face_origin
    assert np.bincount(origin, minlength=len(sizes)).tolist() == [k - 2 for k in sizes]
    for polygon, corners in enumerate(faces):
        triangles = result.faces[origin == polygon]
        assert set(triangles.ravel()) <= set(corners)
        triangle_areas = _signed_areas(result.points, triangles, normals[polygon])
        assert np.all(triangle_areas > 0), polygon
        assert np.isclose(triangle_areas.sum(), areas[polygon], rtol=1e-9), polygon


def test_degenerate_and_duplicate_faces_are_dropped_keeping_the_first():
    faces = np.vstack([ICO_F, [[5, 5, 9]], ICO_F[[10]], ICO_F[[4], ::-1]])
    result = repair(ICO_P, faces)
    assert result.report == RepairReport(dropped_degenerate_faces=1, dropped_duplicate_faces=2)
    assert result.faces.tolist() == ICO_F.tolist()
    assert result.face_origin.tolist() == list(range(20))


def test_a_fin_is_dropped_from_a_three_face_edge_even_when_it_comes_first():
    tet_p, tet_f = make_corpus.TET_POINTS, make_corpus.TET_FACES
    points = np.vstack([tet_p, [[0.5, -0.5, -0.5]]])
    faces = np.vstack([[[0, 1, 4]], tet_f])  # the fin is face 0
    result = repair(points, faces)
    assert result.report == RepairReport(dropped_non_manifold_faces=1)
    assert _face_set(result.faces) == _face_set(tet_f)
    mesh = result.mesh()
    assert mesh.is_closed and mesh.warnings()[0].kind == "unreferenced_vertices"
    dropped = repair(points, faces, drop_unreferenced=True)
    assert dropped.report.dropped_unreferenced_vertices == 1
    assert dropped.points.shape[0] == 4 and dropped.vertex_map[4] == -1


def test_a_bowtie_vertex_is_split_into_one_vertex_per_fan():
    points = np.array([[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [-1, 0, 0], [-1, -1, 0]])
    result = repair(points, [[0, 1, 2], [0, 3, 4]])
    assert result.report == RepairReport(split_vertices=1)
    mesh = result.mesh()
    assert mesh.n_vertices == 6 and mesh.n_components == 2
    np.testing.assert_array_equal(result.points[5], points[0])  # the copy sits at vertex 0
    assert sorted(result.faces[:, 0].tolist()) == [0, 5]


def test_a_moebius_strip_is_cut_open_into_an_orientable_disc():
    points, faces = make_corpus.moebius(8)
    with pytest.raises(MeshError, match="orientation"):
        TriMesh(points, faces)
    result = repair(points, faces)
    assert result.report.cut_edges == 1 and result.report.split_vertices == 2
    assert result.report.flipped_faces == 0  # the cut falls on the twisted edge
    mesh = result.mesh()
    assert (mesh.euler_characteristic, mesh.n_boundary_loops, mesh.n_components) == (1, 1, 1)


def test_the_projective_plane_is_made_orientable():
    """RP² as the icosahedron with antipodal vertices identified: 6 vertices, 10 faces, χ = 1."""
    antipode = np.array([int(np.argmin(np.linalg.norm(ICO_P + p, axis=1))) for p in ICO_P])
    label = np.minimum(np.arange(12), antipode)
    _, vertex = np.unique(label, return_inverse=True)
    faces = vertex[ICO_F]
    _, first = np.unique(np.sort(faces, axis=1), axis=0, return_index=True)
    faces = faces[np.sort(first)]
    points = ICO_P[np.unique(label)]
    assert faces.shape == (10, 3) and points.shape == (6, 3)
    with pytest.raises(MeshError):
        TriMesh(points, faces)
    result = repair(points, faces)
    mesh = result.mesh()  # valid, hence consistently oriented and manifold
    assert mesh.n_faces == 10 and result.report.cut_edges >= 1


def test_repair_does_not_modify_its_input():
    points = ICO_P.copy()
    faces = ICO_F[:, ::-1].copy()
    repair(points, faces)
    np.testing.assert_array_equal(points, ICO_P)
    np.testing.assert_array_equal(faces, ICO_F[:, ::-1])


def test_a_valid_mesh_comes_back_unchanged():
    result = repair(ICO_P, ICO_F)
    assert not result.report.changed
    assert result.faces.tolist() == ICO_F.tolist()
    np.testing.assert_array_equal(result.points, ICO_P)


def test_repair_polygons_reads_raw_arrays_trimesh_refuses():
    poly = read_polygons(BAD / "quads.ply")
    with pytest.raises(MeshError):
        poly.to_trimesh()
    result = repair_polygons(poly)
    assert _signed_volume(result.points, result.faces) == pytest.approx(1.0)  # unit cube


@pytest.mark.parametrize(
    "points,faces,error",
    [
        ([[0, 0, np.nan], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]], NonFiniteError),
        ([[0, 0, 0], [1e151, 0, 0], [0, 1, 0]], [[0, 1, 2]], CoordinateTooLargeError),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 3]], IndexOutOfRangeError),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, -1]], IndexOutOfRangeError),
        ([[0, 0, 0], [0, 0, 0], [0, 0, 0]], [[0, 1, 2]], EmptyMeshError),
        (np.zeros((0, 3)), np.zeros((0, 3), dtype=int), EmptyMeshError),
    ],
)
def test_repair_refuses_what_it_cannot_repair(points, faces, error):
    with pytest.raises(error):
        repair(points, faces)


@pytest.mark.parametrize("tolerance", [-1.0, float("nan"), float("inf"), "0.1"])
def test_tolerance_must_be_a_finite_non_negative_number(tolerance):
    with pytest.raises(ParameterError):
        repair(ICO_P, ICO_F, tolerance=tolerance)


def test_repair_is_vectorized_on_a_large_broken_mesh():
    """80k faces with 10 % flipped faces and every vertex stored twice: one pass, seconds."""
    from mesh_duality.core import generators

    sphere = generators.icosphere(6)
    rng = np.random.default_rng(0)
    faces = sphere.faces.copy()
    flip = rng.random(faces.shape[0]) < 0.1
    faces[flip] = faces[flip, ::-1]
    n = sphere.n_vertices
    copy = rng.random(faces.shape) < 0.5  # half the corners use a duplicate vertex
    faces = np.where(copy, faces + n, faces)
    points = np.vstack([sphere.points, sphere.points])

    def floor() -> float:  # one sort of the faces' rows: the least a repair must do
        start = time.perf_counter()
        np.unique(np.sort(faces, axis=1), axis=0)
        return time.perf_counter() - start

    before = floor()
    start = time.perf_counter()
    result = repair(points, faces)
    seconds = time.perf_counter() - start
    assert result.report.merged_vertices == n
    assert result.report.flipped_faces == int(flip.sum())
    assert _face_set(result.faces) == _face_set(sphere.faces)
    # against a floor measured beside it (the slower of two, so that a busy moment during
    # the repair alone does not fail it): ~3x here; a loop over faces in Python is far more
    assert seconds < 25 * max(before, floor()), (seconds, before)
