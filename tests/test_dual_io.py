"""core.io.dual: dual meshes as files (.npz, .ply, .obj), checked against hand counts.

The 2 × 2 regular grid (9 vertices, 8 triangles) has one internal vertex (valence 6: a
closed dual face of 6 barycenters), four edge-midpoint vertices with 3 faces each (open
chains of 3), two corners with 2 faces (chains of 2) and two corners with 1 face (single
barycenters): 9 dual faces, counted by hand from :func:`core.generators.grid`.
"""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from mesh_duality.core import generators
from mesh_duality.core.dual import dual_mesh
from mesh_duality.core.errors import MeshFileError
from mesh_duality.core.io.dual import DUAL_SUFFIXES, dual_from_lists, load_dual, save_dual


def grid_dual():
    return dual_mesh(generators.grid(2, 2))


def test_the_grid_dual_has_the_hand_counted_faces():
    dual = grid_dual()
    sizes = np.diff(dual.face_offsets)
    assert sorted(sizes.tolist()) == [1, 1, 2, 2, 3, 3, 3, 3, 6]
    assert dual.face_closed.tolist().count(True) == 1
    assert sizes[dual.face_closed].tolist() == [6]


@pytest.mark.parametrize("suffix", [".npz", ".ply"])
def test_npz_and_ply_keep_every_array(tmp_path, suffix):
    dual = grid_dual()
    path = tmp_path / f"d{suffix}"
    save_dual(path, dual)
    back = load_dual(path)
    np.testing.assert_array_equal(back.barycenters, dual.barycenters)
    np.testing.assert_array_equal(back.face_offsets, dual.face_offsets)
    np.testing.assert_array_equal(back.face_indices, dual.face_indices)
    np.testing.assert_array_equal(back.face_closed, dual.face_closed)
    np.testing.assert_array_equal(back.dual_face_vertex, dual.dual_face_vertex)
    assert back.n_primal_vertices == 9


def test_obj_writes_faces_chains_and_points_with_their_own_keywords(tmp_path):
    path = tmp_path / "d.obj"
    save_dual(path, grid_dual())
    lines = path.read_text("utf-8").splitlines()
    tags = [line.split()[0] for line in lines if line and not line.startswith("#")]
    assert tags.count("v") == 8  # one barycenter per primal triangle
    assert tags.count("f") == 1 and tags.count("l") == 6 and tags.count("p") == 2
    face = next(line for line in lines if line.startswith("f "))
    assert len(face.split()) == 7  # f + the six barycenters around the internal vertex
    back = load_dual(path)
    assert sorted(np.diff(back.face_offsets).tolist()) == [1, 1, 2, 2, 3, 3, 3, 3, 6]
    assert back.face_closed.sum() == 1


def test_dual_from_lists_numbers_faces_in_order_without_labels():
    dual = dual_from_lists(np.eye(3), [np.array([0, 1, 2]), np.array([1, 2])], [True, False])
    assert dual.face_offsets.tolist() == [0, 3, 5]
    assert dual.dual_face_vertex.tolist() == [0, 1] and dual.n_primal_vertices == 2


@pytest.mark.parametrize("name", ["d.stl", "d"])
def test_an_unknown_dual_suffix_is_refused_naming_the_choices(tmp_path, name):
    with pytest.raises(MeshFileError, match=re.escape(", ".join(DUAL_SUFFIXES))):
        save_dual(tmp_path / name, grid_dual())
    assert list(tmp_path.iterdir()) == []


def test_a_missing_or_empty_dual_file_is_named(tmp_path):
    with pytest.raises(MeshFileError, match="no such file"):
        load_dual(tmp_path / "none.npz")
    (tmp_path / "e.ply").write_bytes(b"")
    with pytest.raises(MeshFileError, match="empty"):
        load_dual(tmp_path / "e.ply")


def test_obj_reads_barycenters_back_bit_exactly(tmp_path):
    rng = np.random.default_rng(7)
    grid = generators.grid(6, 5)
    dual = dual_mesh(grid)
    # random float64 barycenters (many digits) and the 0.75 0.1 0.3
    points = rng.standard_normal(dual.barycenters.shape) * 10.0 ** rng.integers(-8, 8)
    points[0] = [0.75, 0.1, 0.3]
    noisy = dual_from_lists(
        points,
        [dual.dual_face(i) for i in range(len(dual.face_closed))],
        dual.face_closed,
        dual.dual_face_vertex,
        dual.n_primal_vertices,
    )
    save_dual(tmp_path / "d.obj", noisy)
    back = load_dual(tmp_path / "d.obj")
    assert back.barycenters.tobytes() == points.tobytes()
    assert back.barycenters[0].tolist() == [0.75, 0.1, 0.3]


def test_the_dual_ply_is_read_by_meshio_and_vtk_as_b_and_the_closed_faces(tmp_path):
    import meshio  # dependencies: a broken install fails here, it is not skipped
    import pyvista as pv

    dual = grid_dual()
    path = tmp_path / "d.ply"
    save_dual(path, dual)
    hexagon = dual.dual_face(int(np.flatnonzero(dual.face_closed)[0])).tolist()
    read = meshio.read(path)
    np.testing.assert_array_equal(read.points, dual.barycenters)
    assert [c.data.tolist() for c in read.cells] == [[hexagon]]
    poly = pv.read(path)
    # VTK's PLY reader keeps float32 points: B to float32 round-off
    np.testing.assert_array_equal(np.asarray(poly.points), dual.barycenters.astype(np.float32))
    assert poly.n_cells == 1 and poly.n_lines == 0
    assert np.asarray(poly.faces).tolist() == [6, *hexagon]
    # and ours gets the chains back from the comments, in the primal vertex order
    back = load_dual(path)
    np.testing.assert_array_equal(back.face_closed, dual.face_closed)
    np.testing.assert_array_equal(back.face_indices, dual.face_indices)


def test_a_dual_with_an_unreferenced_primal_vertex_round_trips_through_ply(tmp_path):
    grid = generators.grid(2, 2)
    from mesh_duality.core.mesh import TriMesh

    mesh = TriMesh(np.vstack([grid.points, [[5.0, 5.0, 5.0]]]), grid.faces)
    dual = dual_mesh(mesh)
    save_dual(tmp_path / "d.ply", dual)
    back = load_dual(tmp_path / "d.ply")
    assert back.n_primal_vertices == 10
    np.testing.assert_array_equal(back.dual_face_vertex, np.arange(9))


@pytest.mark.parametrize("suffix", [".npz", ".ply", ".obj"])
def test_a_dual_file_given_as_a_mesh_is_named_a_dual_with_the_command_that_reads_it(
    tmp_path, capsys, suffix
):
    from mesh_duality.app.cli import main
    from mesh_duality.core import TriMesh
    from mesh_duality.core.io import write_mesh
    from mesh_duality.core.io.dual import is_dual_file

    # the tetrahedron's dual is four triangles: it would read as a triangle mesh unnoticed
    points = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]])
    mesh = TriMesh(points, [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    dual_path = tmp_path / f"dual{suffix}"
    save_dual(dual_path, dual_mesh(mesh))
    primal_path = tmp_path / f"primal{suffix}"
    write_mesh(primal_path, mesh)
    assert is_dual_file(dual_path) and not is_dual_file(primal_path)
    code = main(["info", str(dual_path)])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 3 and len(err) == 1
    assert err[0] == (
        f"error: {dual_path}: a dual mesh (as `mesh-duality dual -o` writes it), not a "
        f"triangle mesh; `mesh-duality reconstruct --from-dual {dual_path}` rebuilds the "
        "mesh from it"
    )
    # reconstruct recognises the dual file and reads it as one, with or without the flag
    for flags in ([], ["--from-dual"]):
        assert main(["reconstruct", *flags, str(dual_path), "--json"]) == 0
        report = json.loads(capsys.readouterr().out)
        assert report["reconstructed"] and report["max_error"] is None  # no primal given
    assert main(["info", str(primal_path)]) == 0
