"""Generators produce the Euler characteristic, genus and valences theory predicts."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mesh_duality.core import generators as g
from mesh_duality.core.io import read_mesh
from tests.jit import needs_jit

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.parametrize(
    ("make", "chi", "genus", "loops", "nv", "nf"),
    [
        (g.icosahedron, 2, 0, 0, 12, 20),
        (g.octahedron, 2, 0, 0, 6, 8),
        (lambda: g.icosphere(2), 2, 0, 0, 162, 320),
        (lambda: g.icosphere(3), 2, 0, 0, 642, 1280),
        (lambda: g.subdivided_octahedron(2), 2, 0, 0, 66, 128),
        (lambda: g.uv_torus(12, 9), 0, 1, 0, 108, 216),
        (lambda: g.grid(5, 4), 1, 0, 1, 30, 40),
        (lambda: g.grid(5, 4, "union-jack"), 1, 0, 1, 30, 40),
        (lambda: g.random_edge_flips(g.uv_torus(20, 10), 0.1, 4), 0, 1, 0, 200, 400),
        (lambda: g.jitter(g.icosphere(1), 0.1, 2), 2, 0, 0, 42, 80),
    ],
)
def test_topology_of_generators(make, chi, genus, loops, nv, nf):
    m = make()
    assert (m.euler_characteristic, m.genus, m.n_boundary_loops) == (chi, genus, loops)
    assert (m.n_vertices, m.n_faces) == (nv, nf)
    assert m.n_components == 1


def test_generators_face_outward():
    for m in (g.icosahedron(), g.octahedron(), g.icosphere(2), g.subdivided_octahedron(1)):
        assert np.all(np.einsum("ij,ij->i", m.face_normals, m.face_barycenters) > 0)
    torus = g.uv_torus(16, 8)
    axis_point = torus.face_barycenters * [1, 1, 0]
    axis_point /= np.linalg.norm(axis_point, axis=1, keepdims=True)
    out = torus.face_barycenters - axis_point  # from the tube's centre line
    assert np.all(np.einsum("ij,ij->i", torus.face_normals, out) > 0)
    assert np.all(g.grid(3, 3).face_normals[:, 2] > 0)


def test_valences_of_regular_meshes():
    assert set(g.icosahedron().vertex_valence) == {5}
    assert set(g.octahedron().vertex_valence) == {4}
    assert set(g.uv_torus(9, 6).vertex_valence) == {6}
    ico2 = g.icosphere(2)
    assert np.bincount(ico2.vertex_valence).tolist()[5:] == [12, 150]


def test_subdivision_leaves_no_odd_odd_edge():
    m = g.subdivide(g.random_edge_flips(g.icosphere(2), 0.2, 7), 1)
    odd = m.vertex_valence % 2 == 1
    assert not np.any(odd[m.edges[:, 0]] & odd[m.edges[:, 1]])
    assert m.n_faces == 4 * 320 and m.euler_characteristic == 2


def test_random_edge_flips_change_connectivity_not_topology():
    base = g.icosphere(3)
    flipped = g.random_edge_flips(base, 0.05, seed=11)
    again = g.random_edge_flips(base, 0.05, seed=11)
    np.testing.assert_array_equal(flipped.faces, again.faces)  # seeded
    changed = len(set(map(tuple, np.sort(base.edges, 1))) - set(map(tuple, flipped.edges)))
    assert changed == round(0.05 * base.n_edges)
    assert flipped.euler_characteristic == 2 and flipped.vertex_valence.min() >= 3
    odd = flipped.vertex_valence % 2 == 1
    assert np.any(odd[flipped.edges[:, 0]] & odd[flipped.edges[:, 1]])


@needs_jit
def test_flips_are_the_same_with_the_compiled_passs_int32_edges(monkeypatch):
    """With more than 46,341 vertices an edge key ``i * n + j`` does not fit in int32; the
    compiled topology pass keeps its edges in int32, the flips must not overflow there
    (keys in int32 gave other flips on the cow ×4³, 185,730 vertices)."""
    cow = g.subdivide(read_mesh(ROOT / "assets" / "cow.off"), 3)
    assert cow.n_vertices**2 > 2**34
    monkeypatch.setattr("mesh_duality.core.kernels.MIN_FACES", 10**12)  # the numpy path
    slow = g.random_edge_flips(cow, 0.01, seed=0)
    monkeypatch.setattr("mesh_duality.core.kernels.MIN_FACES", 0)  # the compiled pass
    cow = g.subdivide(read_mesh(ROOT / "assets" / "cow.off"), 3)  # (relations not cached)
    fast = g.random_edge_flips(cow, 0.01, seed=0)
    assert not np.array_equal(fast.faces, cow.faces)  # it flipped
    np.testing.assert_array_equal(fast.faces, slow.faces)
