"""The one-pass topology build: hand-computed small cases, invariants on real meshes, and the
numba backend equal to the numpy one on valid and hostile inputs (``core.topology``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mesh_duality.core import kernels
from mesh_duality.core import topology as T
from mesh_duality.core.generators import grid, icosphere, uv_torus
from mesh_duality.core.io import read_polygons
from tests.jit import needs_jit

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(autouse=True)
def _kernels_at_every_size(monkeypatch):
    """The kernels serve meshes of 10^5+ faces; here they run on small ones too."""
    monkeypatch.setattr("mesh_duality.core.kernels.MIN_FACES", 0)


ASSETS = sorted((ROOT / "assets").glob("*.off"))
BAD = sorted((ROOT / "tests" / "data" / "bad").glob("*.off"))

KERNELS = kernels.load("mesh")

TETRAHEDRON = np.array([[0, 2, 1], [0, 3, 2], [0, 1, 3], [1, 2, 3]])


def _face_arrays():
    """Triangle face arrays of every shipped asset, of generated meshes and of the hostile
    OFF files whose faces are triangles with in-range indices (manifold or not)."""
    cases = {}
    for path in ASSETS + BAD:
        try:
            poly = read_polygons(path)
        except Exception:
            continue
        sizes = np.diff(poly.face_offsets)
        if poly.n_faces == 0 or np.any(sizes != 3):
            continue
        cases[path.name] = (np.asarray(poly.face_indices).reshape(-1, 3), poly.n_points)
    for name, mesh in (
        ("icosphere3", icosphere(3)),
        ("torus", uv_torus(12, 9)),
        ("grid", grid(7, 5)),
    ):
        cases[name] = (np.asarray(mesh.faces), mesh.n_vertices)
    # a random permutation of faces and vertices: no locality to lean on
    rng = np.random.default_rng(7)
    faces, n = cases["icosphere3"]
    relabel = rng.permutation(n)
    cases["icosphere3-permuted"] = (relabel[faces][rng.permutation(faces.shape[0])], n)
    return cases


CASES = _face_arrays()


def test_tetrahedron_by_hand():
    topo = T.Topology(TETRAHEDRON, 4)
    assert topo.n_edges == 6 and topo.is_closed and topo.euler_characteristic == 2
    np.testing.assert_array_equal(topo.edges, [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]])
    # face 0 = (0, 2, 1): across (0,2) lies face 1, across (2,1) face 3, across (1,0) face 2
    np.testing.assert_array_equal(topo.face_faces[0], [1, 3, 2])
    assert topo.problems() == []
    # every twin pair runs in opposite directions
    twin = topo.half_edges.twin
    origin = TETRAHEDRON.ravel()
    dest = TETRAHEDRON[:, [1, 2, 0]].ravel()
    assert np.all(twin >= 0)
    np.testing.assert_array_equal(origin[twin], dest)
    # fan of vertex 0 starts at its face of smallest index and turns counter-clockwise
    np.testing.assert_array_equal(topo.vertex_faces.row(0), [0, 2, 1])
    np.testing.assert_array_equal(topo.vertex_vertices.row(0), [2, 1, 3])


def test_flipped_face_is_an_orientation_problem():
    faces = TETRAHEDRON.copy()
    faces[3] = faces[3, ::-1]
    kinds = [p.kind for p in T.Topology(faces, 4).problems()]
    assert kinds == ["inconsistent_orientation"]


def test_bowtie_vertex_has_two_fans():
    # two triangles meeting only at vertex 0
    faces = np.array([[0, 1, 2], [0, 3, 4]])
    topo = T.Topology(faces, 5)
    assert [p.kind for p in topo.problems()] == ["non_manifold_vertex"]
    assert topo.problems()[0].first[:1] == (0,)


def test_three_faces_on_an_edge_and_a_repeated_face():
    faces = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4], [2, 1, 0]])
    kinds = {p.kind: p for p in T.Topology(faces, 5).problems()}
    assert kinds["duplicate_face"].first == (3,)
    assert kinds["non_manifold_edge"].count == 1


@pytest.mark.parametrize("name", sorted(CASES))
def test_half_edges_invariants(name):
    faces, n = CASES[name]
    he = T.build_half_edges(faces, n)
    # every half-edge's edge holds its two ends, edges are sorted and distinct
    low = np.minimum(faces.ravel(), faces[:, [1, 2, 0]].ravel())
    high = np.maximum(faces.ravel(), faces[:, [1, 2, 0]].ravel())
    np.testing.assert_array_equal(he.edges[he.edge_of], np.stack([low, high], axis=1))
    key = he.edges[:, 0] * n + he.edges[:, 1]
    assert np.all(np.diff(key) > 0)
    assert he.edge_counts.sum() == 3 * faces.shape[0]
    np.testing.assert_array_equal(np.diff(he.edge_starts), he.edge_counts)


@needs_jit
@pytest.mark.parametrize("name", sorted(CASES))
def test_numba_backend_equals_numpy_backend(name, monkeypatch):
    faces, n = CASES[name]
    faces = np.ascontiguousarray(faces, dtype=np.int64)
    topo = T.Topology(faces, n)
    assert topo._one_pass is not None
    fast = topo.half_edges
    slow = T.build_half_edges_numpy(faces, n)
    for field in fast.__dataclass_fields__:
        np.testing.assert_array_equal(getattr(fast, field), getattr(slow, field), err_msg=field)
    valence = np.bincount(faces.ravel(), minlength=n)
    np.testing.assert_array_equal(topo.vertex_valence, valence)
    fan_faces, fan_corners, fans = topo._fans
    order = 3 * fan_faces + fan_corners
    order_np, fans_np = T._fans_numpy(faces, slow.twin, valence)
    np.testing.assert_array_equal(fans, fans_np)
    manifold = np.repeat(fans_np <= 1, valence)  # the order of a split vertex is unspecified
    np.testing.assert_array_equal(order[manifold], order_np[manifold])
    np.testing.assert_array_equal(topo.duplicate_faces, T.duplicate_faces_numpy(faces))
    twin = slow.twin
    np.testing.assert_array_equal(
        topo.face_faces, np.where(twin >= 0, twin // 3, -1).reshape(-1, 3)
    )
    if np.all(fans_np <= 1):  # VV is defined for manifold vertices
        ring = topo.vertex_vertices
        monkeypatch.setattr("mesh_duality.core.kernels.MIN_FACES", 10**12)  # the numpy path
        slow_topo = T.Topology(faces, n)
        np.testing.assert_array_equal(ring.offsets, slow_topo.vertex_vertices.offsets)
        np.testing.assert_array_equal(ring.indices, slow_topo.vertex_vertices.indices)


@needs_jit
@pytest.mark.parametrize("name", ["icosphere3-permuted", "grid", "torus"])
def test_components_match_scipy_numbering(name):
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components

    faces, n = CASES[name]
    # three disjoint copies, interleaved so that component labels follow the smallest face
    m = faces.shape[0]
    stacked = np.concatenate([faces, faces + n, faces + 2 * n])
    order = np.argsort(np.arange(3 * m) % m, kind="stable")
    topo = T.Topology(stacked[order], 3 * n)
    ff = topo.face_faces
    rows = np.repeat(np.arange(3 * m), 3)
    keep = ff.ravel() >= 0
    graph = csr_matrix((np.ones(int(keep.sum())), (rows[keep], ff.ravel()[keep])))
    count, labels = connected_components(graph, directed=False)
    assert count == 3 == topo.n_components
    np.testing.assert_array_equal(topo.face_components, labels)


def test_cached_relations_are_read_only():
    topo = T.Topology(np.asarray(icosphere(1).faces), 42)
    for array in (
        topo.half_edges.twin,
        topo.half_edges.edges,
        topo.face_components,
        topo._fans[0],
        topo.vertex_vertices.indices,
    ):
        with pytest.raises(ValueError):
            array[0] = 1


@pytest.mark.parametrize("compiled", [True, False])
@pytest.mark.parametrize("name", ["icosphere3", "torus", "grid", "icosphere3-permuted"])
def test_first_ring_vertices_are_the_first_entries_of_vv(name, compiled, monkeypatch):
    """a_1 read from the fans (Theorem 1's w) is VV's first entry of every referenced
    vertex, and the vertex after v in f_1 (convention 2), on both paths."""
    if compiled and KERNELS is None:
        pytest.skip("numba is not installed")
    if not compiled:
        monkeypatch.setattr("mesh_duality.core.kernels.MIN_FACES", 10**12)
    faces, n = CASES[name]
    topo = T.Topology(np.ascontiguousarray(faces, dtype=np.int64), n)
    vertices = np.flatnonzero(topo.is_referenced)
    w = topo.first_ring_vertices(vertices)
    vv, vf = topo.vertex_vertices, topo.vertex_faces
    np.testing.assert_array_equal(w, vv.indices[vv.offsets[vertices]])
    f1 = faces[vf.indices[vf.offsets[vertices]]]
    after_v = f1[np.arange(len(vertices)), (np.argmax(f1 == vertices[:, None], axis=1) + 1) % 3]
    np.testing.assert_array_equal(w, after_v)
