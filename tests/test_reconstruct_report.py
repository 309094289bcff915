"""What `reconstruct` reports per face-connected component and about corner order."""

from __future__ import annotations

import json

import numpy as np
import pytest

from mesh_duality.app.cli import main
from mesh_duality.core import TriMesh
from mesh_duality.core import generators as g
from mesh_duality.core.dual import dual_mesh
from mesh_duality.core.io import read_mesh, write_mesh
from mesh_duality.core.reconstruction.corner_order import corner_shifts, match_corner_order
from mesh_duality.core.reconstruction.methods import reconstruct
from mesh_duality.core.reconstruction.null_space import component_kernels
from tests.meshes import canonical_faces


def _dense_kernel_dim(faces: np.ndarray) -> int:
    """Nullity of the dense N_FV of one component (1/3 per corner), by numpy's rank."""
    used, local = np.unique(faces, return_inverse=True)
    n_fv = np.zeros((faces.shape[0], used.shape[0]))
    np.add.at(n_fv, (np.repeat(np.arange(faces.shape[0]), 3), local.ravel()), 1.0 / 3.0)
    return used.shape[0] - int(np.linalg.matrix_rank(n_fv))


def _disjoint(parts: list[TriMesh]) -> tuple[TriMesh, list[np.ndarray]]:
    """The parts side by side, one unreferenced vertex between the first two."""
    points, faces, offset = [], [], 0
    for i, part in enumerate(parts):
        points.append(part.points + 4.0 * i)
        faces.append(part.faces + offset)
        offset += part.n_vertices
        if i == 0:
            points.append(np.array([[9.0, 9.0, 9.0]]))
            offset += 1
    return TriMesh(np.vstack(points), np.vstack(faces)), faces


PARTS = {
    "octahedron": lambda: g.octahedron(),  # 3-colourable
    "icosahedron": lambda: g.icosahedron(),  # valence 5 everywhere: seeds
    "split icosphere": lambda: g.split_faces(g.icosphere(1)),  # valence-3 centres, no seed
    "icosphere 1": lambda: g.icosphere(1),  # no seed, yet no kernel
}


def test_kernel_dimension_of_each_component_matches_its_dense_nullity():
    mesh, part_faces = _disjoint([make() for make in PARTS.values()])
    expected = [_dense_kernel_dim(f) for f in part_faces]
    assert expected == [2, 0, 1, 0]  # the errata's three cases, and a seedless 0
    result = reconstruct(dual_mesh(mesh))
    entries = component_kernels(mesh.topology, result.kernel)
    # a component is found by its first face: the parts' face blocks start at these rows
    starts = np.cumsum([0] + [f.shape[0] for f in part_faces[:-1]]).tolist()
    by_start = {e.first_face: e for e in entries}
    assert sorted(by_start) == starts
    for start, faces, dim, name in zip(starts, part_faces, expected, PARTS, strict=True):
        entry = by_start[start]
        assert entry.kernel_dim == dim, name
        assert entry.determined == (dim == 0), name
        assert (entry.n_faces, entry.n_vertices) == (faces.shape[0], np.unique(faces).size)
    assert result.kernel.dimension == sum(expected) == 3
    assert not result.reconstructed
    assert "summed over 4 face-connected components (2 on 1, 1 on 1, 0 on 2)" in result.reason


def test_reasons_name_the_cause_of_each_kernel():
    mesh, _ = _disjoint([make() for make in PARTS.values()])
    result = reconstruct(dual_mesh(mesh))
    why = {e.first_face: e for e in component_kernels(mesh.topology, result.kernel)}
    octa, ico, split, ico1 = (why[s] for s in (0, 8, 28, 268))
    assert "3-coloured" in octa.why and octa.n_odd_internal == 0
    assert ico.n_seed_edges == 30 and "two internal odd-valence" in ico.why
    # the split centres have valence 3 and are never adjacent: odd, but no seed
    assert split.n_seed_edges == 0 and split.n_odd_internal == 80
    assert "two classes" in split.why and "no two of them are adjacent" in split.why
    assert ico1.n_seed_edges == 0 and ico1.kernel_dim == 0 and "least squares" in ico1.why


def _run_json(capsys, *argv) -> dict:
    assert main([*argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_cli_reports_each_component_in_json_and_text(tmp_path, capsys):
    mesh, part_faces = _disjoint([g.jitter(g.octahedron(), 0.1, 1), g.icosahedron()])
    path = tmp_path / "two.npz"
    write_mesh(path, mesh)
    report = _run_json(capsys, "reconstruct", str(path))
    assert report["kernel_dim"] == 2 and report["n_components"] == 2  # old key kept
    assert report["kernel_dim_per_component"] == [_dense_kernel_dim(f) for f in part_faces]
    assert report["n_determined_components"] == 1
    octa, ico = report["components"]
    assert (octa["first_face"], octa["determined"], octa["kernel_dim"]) == (0, False, 2)
    assert (ico["first_face"], ico["determined"], ico["kernel_dim"]) == (8, True, 0)
    # the icosahedron is rebuilt exactly although the octahedron beside it is not
    assert ico["max_error"] < 1e-12 < 1e-3 < octa["max_error"]
    assert main(["reconstruct", str(path)]) == 0
    text = capsys.readouterr().out
    assert "summed over 2 face-connected components (1 × 2, 1 × 0)" in text
    assert "1 determined by the dual, 1 not" in text
    lines = [line for line in text.splitlines() if line.startswith("  component")]
    assert "kernel 2" in lines[0] and "NOT determined" in lines[0] and "3-coloured" in lines[0]
    assert "kernel 0" in lines[1] and ", determined" in lines[1]


def test_a_method_that_skips_a_component_says_so(tmp_path, capsys):
    # the paper's method needs a seed per component: the icosphere has none, kernel 0
    mesh, _ = _disjoint([g.icosahedron(), g.jitter(g.icosphere(1), 0.1, 2)])
    path = tmp_path / "two.npz"
    write_mesh(path, mesh)
    report = _run_json(capsys, "reconstruct", str(path), "--method", "paper")
    ico, sphere = report["components"]
    assert ico["vertices_assigned"] and not sphere["vertices_assigned"]
    assert sphere["determined"] and sphere["max_error"] is None
    assert report["n_determined_components"] == 2 and report["kernel_dim_per_component"] == [0, 0]


def test_corner_shifts_of_hand_rotated_triangles():
    faces = np.array([[0, 1, 2], [1, 2, 0], [2, 0, 1], [0, 2, 1]])
    reference = np.array([[0, 1, 2]] * 4)
    shifts = corner_shifts(faces, reference)
    assert shifts.tolist() == [0, 2, 1, -1]  # the last is the flipped triangle
    rotated, _ = match_corner_order(faces, reference)
    assert rotated.tolist() == [[0, 1, 2]] * 3 + [[0, 2, 1]]


def _rotated(faces: np.ndarray, shifts: np.ndarray) -> np.ndarray:
    index = (shifts[:, None] + np.arange(3)) % 3
    return np.take_along_axis(faces, index, axis=1)


@pytest.mark.parametrize("suffix", [".off", ".ply", ".npz"])
def test_output_keeps_the_input_corner_order(tmp_path, capsys, suffix):
    mesh = g.jitter(g.random_edge_flips(g.icosphere(2), 0.1, 1), 0.1, 3)
    # faces as the dual gives them back, then a chosen set rotated by 1 or 2 corners
    recovered = dual_mesh(mesh).primal_faces
    shifts = np.random.default_rng(7).integers(0, 3, recovered.shape[0])
    expected_rotated = int(np.count_nonzero(shifts))
    assert 0 < expected_rotated < recovered.shape[0]
    faces = _rotated(recovered, shifts)
    path = tmp_path / "rotated.npz"
    write_mesh(path, mesh.points, faces)
    out = tmp_path / f"rebuilt{suffix}"
    report = _run_json(capsys, "reconstruct", str(path), "-o", str(out))
    assert report["reconstructed"] and report["faces_match_input"]
    assert report["faces_rotated"] == report["faces_rotated_back"] == expected_rotated
    assert report["corner_order"] == "input" and report["faces_differing"] == 0
    rebuilt = read_mesh(out)
    np.testing.assert_array_equal(rebuilt.faces, faces)
    np.testing.assert_allclose(rebuilt.points, mesh.points, atol=1e-12)


def test_output_keeps_a_canonical_corner_order_and_text_says_so(tmp_path, capsys):
    # every face starting at its smallest index: an order the dual cannot know
    mesh = g.jitter(g.icosahedron(), 0.1, 4)
    faces = canonical_faces(mesh.faces)
    path = tmp_path / "ico.off"
    write_mesh(path, mesh.points, faces)
    out = tmp_path / "rebuilt.off"
    assert main(["reconstruct", str(path), "-o", str(out)]) == 0
    text = capsys.readouterr().out
    n_rotated = int(np.count_nonzero(dual_mesh(mesh).primal_faces[:, 0] != faces[:, 0]))
    assert f"corners         {n_rotated} of 20 faces came back starting at another" in text
    np.testing.assert_array_equal(read_mesh(out).faces, faces)


def test_from_dual_keeps_the_fans_corner_order(tmp_path, capsys):
    mesh = g.jitter(g.icosahedron(), 0.1, 4)
    dual_path = tmp_path / "ico-dual.npz"
    assert main(["dual", str(write_mesh_path(tmp_path, mesh)), "-o", str(dual_path)]) == 0
    capsys.readouterr()
    out = tmp_path / "rebuilt.npz"
    report = _run_json(capsys, "reconstruct", str(dual_path), "--from-dual", "-o", str(out))
    assert report["corner_order"] == "dual" and report["faces_rotated"] is None
    rebuilt = read_mesh(out)
    # the same oriented triangles, each possibly starting at another corner
    np.testing.assert_array_equal(canonical_faces(rebuilt.faces), canonical_faces(mesh.faces))


def write_mesh_path(folder, mesh):
    path = folder / "mesh.npz"
    write_mesh(path, mesh)
    return path


def test_kernel_basis_spans_the_dense_null_space_component_by_component():
    mesh, part_faces = _disjoint([make() for make in PARTS.values()])
    kernel = reconstruct(dual_mesh(mesh)).kernel
    basis = kernel.basis
    assert basis.shape == (mesh.n_vertices, 3)
    np.testing.assert_allclose(basis.T @ basis, np.eye(3), atol=1e-12)
    n_fv = np.zeros((mesh.n_faces, mesh.n_vertices))
    np.add.at(n_fv, (np.repeat(np.arange(mesh.n_faces), 3), mesh.faces.ravel()), 1.0 / 3.0)
    np.testing.assert_allclose(n_fv @ basis, 0.0, atol=1e-14)
    # every column lives on one part; the unreferenced vertex (6) carries nothing
    support = [np.unique(f) for f in part_faces]
    for column in basis.T:
        nonzero = np.flatnonzero(np.abs(column) > 1e-14)
        assert sum(np.isin(nonzero, s).all() for s in support) == 1
    assert not basis[6].any()
