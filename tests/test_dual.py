"""The barycentric dual (Sec. 3): counts, χ with convention 6, Table 1, F recovered from G."""

from __future__ import annotations

import numpy as np
import pytest

from mesh_duality.core import generators as g
from mesh_duality.core.dual import dual_mesh
from mesh_duality.core.table1 import CLASS_NAMES, CLASS_RANGES, valence_class
from tests.meshes import bipyramid, canonical_faces


@pytest.mark.parametrize(
    "mesh",
    [
        g.icosahedron(),
        g.random_edge_flips(g.icosphere(2), 0.1, 3),
        g.random_edge_flips(g.uv_torus(16, 8), 0.1, 3),
        g.grid(5, 4, "alternating"),
        g.grid(6, 3, "union-jack"),
    ],
    ids=["icosahedron", "flipped sphere", "flipped torus", "grid", "union-jack grid"],
)
def test_dual_counts_follow_convention_6(mesh):
    d = dual_mesh(mesh)
    n_bnd_edges = mesh.boundary_edges.shape[0]
    assert d.n_dual_vertices == mesh.n_faces
    assert d.n_dual_edges == mesh.n_edges - n_bnd_edges
    assert d.n_closed_dual_faces == mesh.internal_vertices.shape[0]
    assert d.n_dual_faces == mesh.n_vertices
    assert d.euler_characteristic == mesh.euler_characteristic
    if mesh.is_closed:  # the paper's own counting holds only here
        assert (d.n_dual_edges, d.n_closed_dual_faces) == (mesh.n_edges, mesh.n_vertices)
    # every dual edge joins two faces sharing a primal edge
    shared = [len(set(mesh.faces[a]) & set(mesh.faces[b])) for a, b in d.dual_edges]
    assert set(shared) == {2}


def test_dual_holds_no_primal_positions():
    mesh = g.jitter(g.icosphere(1), 0.1, 4)
    d = dual_mesh(mesh)
    np.testing.assert_allclose(d.barycenters, mesh.points[mesh.faces].mean(axis=1), atol=1e-15)
    arrays = [v for v in vars(d).values() if isinstance(v, np.ndarray)]
    for array in arrays:  # nothing the size of P that is not the barycenters
        assert not (array.ndim == 2 and array.shape == mesh.points.shape)


@pytest.mark.parametrize(
    "mesh",
    [g.icosahedron(), g.random_edge_flips(g.uv_torus(12, 9), 0.15, 1), g.grid(4, 4, "union-jack")],
)
def test_faces_recovered_from_g_alone_match_the_primal(mesh):
    d = dual_mesh(mesh)
    np.testing.assert_array_equal(canonical_faces(d.primal_faces), canonical_faces(mesh.faces))


def test_table1_classes_on_a_hand_counted_grid():
    # 3 x 2 cells, all diagonals the same way: corners (0,0),(3,2) have 2 faces, (3,0),(0,2)
    # have 1, the 6 other boundary vertices 3 and the 2 interior vertices 6.
    d = dual_mesh(g.grid(3, 2, "regular"))
    assert d.class_counts == {"yellow": 2, "cyan": 8, "blue": 2, "red": 0, "black": 0}
    assert sorted(d.dual_face_sizes.tolist()) == [1, 1, 2, 2, 3, 3, 3, 3, 3, 3, 6, 6]


@pytest.mark.parametrize(("n", "apex_class"), [(5, "cyan"), (6, "blue"), (7, "red"), (10, "black")])
def test_table1_class_of_bipyramid_apexes(n, apex_class):
    d = dual_mesh(bipyramid(n))
    expected = dict.fromkeys(CLASS_NAMES, 0)
    expected["cyan"] += n  # equator vertices have 4 faces
    expected[apex_class] += 2
    assert d.class_counts == expected


def test_table1_ranges_read_as_the_papers_table_and_agree_with_the_classes():
    assert CLASS_RANGES == {  # Table 1 of the paper, k an integer
        "yellow": "k = 1",
        "cyan": "2 ≤ k ≤ 5",
        "blue": "k = 6",
        "red": "7 ≤ k ≤ 9",
        "black": "k ≥ 10",
    }
    k = np.arange(0, 14)
    expected = [-1, 0, 1, 1, 1, 1, 2, 3, 3, 3, 4, 4, 4, 4]
    assert valence_class(k).tolist() == expected


def test_boundary_vertices_have_open_chains():
    mesh = g.grid(3, 3, "alternating")
    d = dual_mesh(mesh)
    closed = d.face_closed
    boundary = mesh.topology.is_boundary_vertex[d.dual_face_vertex]
    np.testing.assert_array_equal(closed, ~boundary)
    # an open chain starts and ends at faces with a boundary edge at that vertex
    for i in np.flatnonzero(~closed):
        chain = d.dual_face(i)
        ends = {int(chain[0]), int(chain[-1])}
        assert all((mesh.face_faces[f] < 0).any() for f in ends)


@pytest.mark.parametrize(
    ("value", "error", "words"),
    [
        (np.nan, "MeshError", "2 dual vertices have NaN or inf (vertices 3, 7)"),
        (np.inf, "MeshError", "2 dual vertices have NaN or inf (vertices 3, 7)"),
        (1e200, "CoordinateTooLargeError", "dual vertices"),
    ],
)
def test_a_dual_with_nan_inf_or_huge_vertices_is_refused_naming_them(value, error, words):
    """Dual vertices (from a file, say) bad in two rows: refused with the rows named."""
    from mesh_duality.core import errors
    from mesh_duality.core.dual import DualMesh

    d = dual_mesh(g.icosphere(1))
    bad = d.barycenters.copy()
    bad[[3, 7], 1] = value
    fans = (d.face_offsets, d.face_indices, d.face_closed, d.dual_face_vertex)
    with pytest.raises(getattr(errors, error)) as caught:
        DualMesh(bad, *fans, d.n_primal_vertices)
    assert words in str(caught.value)
    if error == "CoordinateTooLargeError":
        assert "3" in str(caught.value) and "7" in str(caught.value)
