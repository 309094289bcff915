"""TriMesh validation and relations, against hand-made cases and invariants."""

from __future__ import annotations

import numpy as np
import pytest

from mesh_duality import core
from mesh_duality.core import TriMesh, generators

TETRA_POINTS = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
TETRA_FACES = np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]])


def test_tetrahedron_counts_by_hand():
    m = TriMesh(TETRA_POINTS, TETRA_FACES)
    assert (m.n_vertices, m.n_edges, m.n_faces) == (4, 6, 4)
    assert m.euler_characteristic == 2 and m.genus == 0 and m.is_closed
    assert m.boundary_loops == []
    # outward orientation: every normal points away from the centroid
    centroid = TETRA_POINTS.mean(axis=0)
    assert np.all(np.einsum("ij,ij->i", m.face_normals, m.face_barycenters - centroid) > 0)


def test_arrays_are_read_only_and_copied():
    pts = TETRA_POINTS.copy()
    m = TriMesh(pts, TETRA_FACES)
    pts[0] = 99.0
    assert m.points[0, 0] == 0.0
    with pytest.raises(ValueError):
        m.points[0, 0] = 1.0
    with pytest.raises(ValueError):
        m.faces[0, 0] = 1


def test_with_points_shares_topology_and_checks_input():
    m = generators.icosphere(2)
    moved = m.with_points(m.points * 2.0)
    _ = m.vertex_faces
    assert moved.topology is m.topology
    assert moved.vertex_faces is m.vertex_faces
    np.testing.assert_allclose(moved.face_barycenters, 2.0 * m.face_barycenters)
    bad = m.points.copy()
    bad[7, 1] = np.nan
    with pytest.raises(core.NonFiniteError, match="7"):
        m.with_points(bad)
    with pytest.raises(core.ShapeError):
        m.with_points(m.points[:-1])


# ---------------------------------------------------------------- bad input, one error each
def _square():
    pts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 1]], dtype=float)
    return pts


@pytest.mark.parametrize(
    ("points", "faces", "error", "keyword"),
    [
        (np.zeros((0, 3)), np.zeros((0, 3), int), core.EmptyMeshError, "empty"),
        (TETRA_POINTS, np.zeros((0, 3), int), core.EmptyMeshError, "empty"),
        (np.zeros((4, 2)), TETRA_FACES, core.ShapeError, "shape"),
        (TETRA_POINTS, np.array([[0, 1, 2, 3]]), core.NonTriangleFaceError, "triangle"),
        (TETRA_POINTS, [[0, 1, 2], [0, 1]], core.NonTriangleFaceError, "triangle"),
        (TETRA_POINTS, np.array([[0, 1, 4]]), core.IndexOutOfRangeError, "outside"),
        (TETRA_POINTS, np.array([[0, -1, 2]]), core.IndexOutOfRangeError, "negative"),
        (TETRA_POINTS, np.array([[0.5, 1, 2]]), core.ShapeError, "integer"),
        (np.where(np.eye(4, 3) > 0, np.inf, 0.0), TETRA_FACES, core.NonFiniteError, "NaN or inf"),
        (TETRA_POINTS, np.array([[0, 1, 1], [0, 1, 2]]), core.DegenerateFaceError, "repeat"),
        (TETRA_POINTS, np.vstack([TETRA_FACES, [[1, 0, 2]]]), core.DuplicateFaceError, "repeat"),
    ],
)
def test_bad_input_raises_its_own_error(points, faces, error, keyword):
    with pytest.raises(error, match=keyword) as info:
        TriMesh(points, faces)
    assert isinstance(info.value, core.MeshError)


def test_three_faces_on_one_edge_is_non_manifold_edge():
    pts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]], dtype=float)
    faces = [[0, 1, 2], [1, 0, 3], [0, 1, 4]]
    with pytest.raises(
        core.NonManifoldEdgeError,
        match=r"1 non-manifold edge is shared by 3 or more faces \(vertex pairs\) \(edge 0-1\)",
    ) as info:
        TriMesh(pts, faces)
    assert "0-1" in str(info.value)


def test_bow_tie_is_non_manifold_vertex():
    pts = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [-1, 0, 0], [-1, -1, 0]], dtype=float)
    with pytest.raises(
        core.NonManifoldVertexError,
        match=r"1 non-manifold vertex has faces forming more than one fan \(bow-tie\) \(vertex 0\)",
    ):
        TriMesh(pts, [[0, 1, 2], [0, 3, 4]])


def test_flipped_face_is_inconsistent_orientation():
    faces = TETRA_FACES.copy()
    faces[2] = faces[2, ::-1]
    with pytest.raises(core.InconsistentOrientationError, match="3 face pairs") as info:
        TriMesh(TETRA_POINTS, faces)
    # what is listed are pairs of faces (each with the flipped face 2), not edges
    listed = str(info.value).split("(pairs ")[1].split(")")[0].split(", ")
    assert len(listed) == 3 and all("2" in pair.split("/") for pair in listed)


def test_every_failure_is_listed_not_only_the_first():
    pts = TETRA_POINTS.copy()
    pts[3] = np.nan
    faces = np.array([[0, 1, 1], [0, 2, 1], [0, 1, 3]])
    problems = core.validate(pts, faces)
    kinds = [p.kind for p in problems]
    assert kinds[:2] == ["non_finite", "degenerate_face"]
    with pytest.raises(core.NonFiniteError) as info:
        TriMesh(pts, faces)
    assert "also:" in str(info.value) and len(info.value.problems) >= 2


def test_unusual_but_valid_meshes_are_accepted_and_reported():
    pts = np.vstack([TETRA_POINTS, TETRA_POINTS + 5.0, [[9, 9, 9]]])
    faces = np.vstack([TETRA_FACES, TETRA_FACES + 4])
    m = TriMesh(pts, faces)
    kinds = {p.kind: p for p in m.warnings()}
    assert kinds["components"].count == 2
    assert kinds["unreferenced_vertices"].first == (8,)
    assert m.n_components == 2 and m.euler_characteristic == 4 and m.genus == 0
    flat = TriMesh([[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]], [[0, 1, 2], [0, 3, 1]])
    assert [p.kind for p in flat.warnings()] == ["zero_area_faces"]
    np.testing.assert_array_equal(flat.face_normals[0], 0.0)
    assert np.isfinite(flat.face_normals).all()


def test_single_triangle():
    m = TriMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    assert m.n_edges == 3 and m.euler_characteristic == 1 and m.genus == 0
    np.testing.assert_array_equal(m.face_faces, [[-1, -1, -1]])
    assert m.internal_vertices.size == 0
    np.testing.assert_array_equal(m.boundary_loops[0], [0, 1, 2])


# ---------------------------------------------------------------- relations as invariants
MESHES = {
    "icosahedron": lambda: generators.icosahedron(),
    "flipped icosphere": lambda: generators.random_edge_flips(generators.icosphere(2), 0.1, 1),
    "flipped torus": lambda: generators.random_edge_flips(generators.uv_torus(18, 9), 0.1, 2),
    "alternating grid": lambda: generators.grid(6, 5, "alternating"),
    "union-jack grid": lambda: generators.grid(4, 4, "union-jack"),
}


@pytest.fixture(params=list(MESHES), scope="module")
def mesh(request):
    return MESHES[request.param]()


def test_face_faces_is_symmetric_and_matches_edges(mesh):
    ff = mesh.face_faces
    f, c = np.nonzero(ff >= 0)
    g = ff[f, c]
    # g lists f back across the same undirected edge
    back = ff[g] == f[:, None]
    assert back.any(axis=1).all()
    edge_here = np.sort(np.stack([mesh.faces[f, c], mesh.faces[f, (c + 1) % 3]], 1), axis=1)
    cg = np.argmax(back, axis=1)
    edge_there = np.sort(np.stack([mesh.faces[g, cg], mesh.faces[g, (cg + 1) % 3]], 1), axis=1)
    np.testing.assert_array_equal(edge_here, edge_there)
    # every -1 is a boundary edge and vice versa
    n_minus = int((ff < 0).sum())
    assert n_minus == mesh.boundary_edges.shape[0]
    assert 2 * mesh.n_edges - n_minus == 3 * mesh.n_faces


def test_edge_faces_contain_the_edge(mesh):
    for (a, b), (f0, f1) in zip(mesh.edges, mesh.edge_faces, strict=True):
        assert {a, b} <= set(mesh.faces[f0])
        if f1 >= 0:
            assert {a, b} <= set(mesh.faces[f1])


def test_vertex_fans_are_ordered_counter_clockwise(mesh):
    """Convention 2: f_l = (v, a_l, a_{l+1}), consecutive faces share the edge (v, a_{l+1})."""
    vf, vv = mesh.vertex_faces, mesh.vertex_vertices
    internal = set(mesh.internal_vertices.tolist())
    for v in range(mesh.n_vertices):
        fan = vf.row(v)
        ring = vv.row(v)
        k = fan.size
        assert k == mesh.vertex_valence[v]
        assert ring.size == (k if v in internal else k + 1)
        for slot, f in enumerate(fan):
            tri = list(mesh.faces[f])
            c = tri.index(v)
            # the oriented face read from v is (v, a_l, a_{l+1})
            assert tri[(c + 1) % 3] == ring[slot]
            assert tri[(c + 2) % 3] == ring[(slot + 1) % ring.size]
        if v in internal:
            assert fan[0] == fan.min()  # deterministic start: smallest face index


def test_boundary_vertices_start_their_fan_on_the_boundary(grid_disc):
    m = grid_disc
    bnd = {tuple(sorted(e)) for e in m.edges[m.boundary_edges]}
    for v in m.boundary_vertices:
        ring = m.vertex_vertices.row(v)
        assert tuple(sorted((v, ring[0]))) in bnd
        assert tuple(sorted((v, ring[-1]))) in bnd


def test_boundary_loop_of_grid_is_ordered_along_the_boundary(grid_disc):
    (loop,) = grid_disc.boundary_loops
    nx, ny = 8, 6
    assert loop.size == 2 * (nx + ny)
    step = grid_disc.points[np.roll(loop, -1)] - grid_disc.points[loop]
    lengths = np.linalg.norm(step, axis=1)
    np.testing.assert_allclose(lengths, 1.0 / nx)  # consecutive loop vertices are neighbours
    # the loop runs counter-clockwise around the +z normal (positive signed area)
    x, y = grid_disc.points[loop, 0], grid_disc.points[loop, 1]
    assert 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) > 0


def test_grid_with_holes_has_one_loop_per_hole():
    g = generators.grid(9, 9, "alternating")
    centre = np.array([[0.25, 0.25], [0.75, 0.75]])
    bary = g.face_barycenters[:, :2]
    drop = np.zeros(g.n_faces, bool)
    for c in centre:
        drop |= np.all(np.abs(bary - c) < 0.08, axis=1)
    m = TriMesh(g.points, g.faces[~drop])
    assert m.n_boundary_loops == 3
    assert m.euler_characteristic == -1 and m.genus == 0


def test_without_relations_shares_the_arrays_and_none_of_the_caches():
    mesh = TriMesh(TETRA_POINTS, [[0, 2, 1], [0, 3, 2], [0, 1, 3], [1, 2, 3]])
    assert mesh.n_edges == 6 and mesh.face_barycenters.shape == (4, 3)  # (cached now)
    bare = mesh.without_relations()
    assert bare.points is mesh.points and bare.faces is mesh.faces
    assert bare.topology is not mesh.topology
    assert "half_edges" in mesh.topology.__dict__ and "half_edges" not in bare.topology.__dict__
    assert "face_barycenters" in mesh.__dict__ and "face_barycenters" not in bare.__dict__
    assert bare.n_edges == 6 and bare.genus == 0  # built again on demand
