"""core.io.dual: dual meshes as files (.npz, .ply, .obj), checked against hand counts.

The 2 × 2 regular grid (9 vertices, 8 triangles) has one internal vertex (valence 6: a
closed dual face of 6 barycenters), four edge-midpoint vertices with 3 faces each (open
chains of 3), two corners with 2 faces (chains of 2) and two corners with 1 face (single
barycenters): 9 dual faces, counted by hand from :func:`core.generators.grid`.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from core import generators
from core.dual import dual_mesh
from core.errors import MeshFileError
from core.io.dual import DUAL_SUFFIXES, dual_from_lists, load_dual, save_dual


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
    lines = path.read_text().splitlines()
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


def test_the_old_module_name_still_imports():
    import core.dual_io

    assert core.dual_io.save_dual is save_dual and core.dual_io.load_dual is load_dual
