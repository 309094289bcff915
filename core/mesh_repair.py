"""Repair a polygon soup into a valid :class:`core.TriMesh` — only when asked, and saying how.

:class:`core.TriMesh` refuses every defect of :mod:`core.errors`; :func:`repair` takes the raw
arrays it refuses (points and faces of any size, e.g. from :func:`core.io.read_polygons`)
and applies, in this order, each step counted in the :class:`RepairReport`:

1. ``triangulated_polygons`` — faces of 4+ vertices ``(v_0 … v_{s-1})`` become the fan
   ``(v_0, v_j, v_{j+1})``, j = 1 … s−2 (orientation kept; exact for convex planar
   polygons); a polygon whose fan would fold over itself (a fan triangle turned against
   the polygon's Newell normal: a non-convex polygon) is ear-clipped instead, in its plane.
2. ``merged_vertices`` — vertices with exactly equal coordinates (``tolerance = 0``; −0.0
   equals 0.0) or within ``tolerance`` (Euclidean, absolute units; clusters are the
   connected components of the "closer than tolerance" graph, so chains merge) become one
   vertex: the one of smallest index, at its own position. Output vertices keep the input
   order.
3. ``dropped_degenerate_faces`` — faces repeating a vertex index (after merging).
4. ``dropped_duplicate_faces`` — faces with the vertex set of an earlier face (either
   orientation); the earliest is kept.
5. ``dropped_non_manifold_faces`` — on an edge with 3+ faces the two faces with the fewest
   boundary edges are kept (ties: the smaller face index) and the others dropped, so a fin
   or a dangling triangle goes first. *Choice:* we drop rather than split the edge into
   separate sheets: at a junction of three or more sheets any pairing is a guess, dropping
   is visible in the count, and it does not invent vertices.
6. ``flipped_faces`` — per edge-connected component, a BFS over the faces fixes every face
   to agree with its BFS parent across their shared edge (the BFS runs over a spanning
   forest that prefers edges whose faces already agree; parities are accumulated by
   pointer jumping, no Python loop over faces). A closed component is then
   turned outward (positive signed volume about its centroid); an open one keeps the
   orientation most of its input faces had.
7. ``cut_edges`` — in a non-orientable component (a Möbius strip) no orientation agrees on
   every edge: the edges still traversed the same way by both faces after step 6 are cut
   open (they close no cycle of the BFS tree, and step 8 separates their vertices).
8. ``split_vertices`` — a vertex whose faces form several fans (a bow-tie, or the ends of a
   cut edge) gets one new vertex, at the same position, per fan after the first (the fan
   holding its lowest corner keeps the index).
9. ``dropped_unreferenced_vertices`` — only with ``drop_unreferenced=True`` (vertices in
   no face are valid; by default they are kept).

Not repaired: NaN/inf coordinates, coordinates beyond ±1e150 and out-of-range indices (a
repair cannot know the intended value or unit; :class:`core.errors.NonFiniteError`,
``CoordinateTooLargeError`` / ``IndexOutOfRangeError`` are raised). Faces of zero area
with three distinct vertices are valid and kept; merging coincident vertices turns those
into degenerate faces, which step 3 drops.

Every step is vectorized numpy/scipy (sorts, ``np.unique``, sparse BFS, connected
components), so a mesh of millions of faces repairs in seconds.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import breadth_first_order, connected_components, minimum_spanning_tree

from .errors import (
    EmptyMeshError,
    IndexOutOfRangeError,
    NonFiniteError,
    ParameterError,
    ShapeError,
    describe_indices,
    describe_rows,
)
from .mesh import TriMesh, coordinate_problems, points_array
from .numeric import power_of_two_scale, unique

__all__ = ["RepairReport", "RepairResult", "repair", "repair_polygons"]


@dataclass(frozen=True)
class RepairReport:
    """How many elements each repair step changed (see the module docstring, steps 1–9)."""

    triangulated_polygons: int = 0
    merged_vertices: int = 0
    dropped_degenerate_faces: int = 0
    dropped_duplicate_faces: int = 0
    dropped_non_manifold_faces: int = 0
    flipped_faces: int = 0
    cut_edges: int = 0
    split_vertices: int = 0
    dropped_unreferenced_vertices: int = 0

    @property
    def changed(self) -> bool:
        return any(getattr(self, f.name) for f in fields(self))

    def as_dict(self) -> dict[str, int]:
        return asdict(self)


ACTIONS: dict[str, str] = {
    "triangulated_polygons": "polygons of 4+ vertices split into triangles",
    "merged_vertices": "vertices merged into an equal (or close) earlier vertex",
    "dropped_degenerate_faces": "faces dropped for repeating a vertex",
    "dropped_duplicate_faces": "faces dropped for repeating an earlier face",
    "dropped_non_manifold_faces": "faces dropped from edges with 3+ faces",
    "flipped_faces": "faces flipped to agree with their neighbours (outward when closed)",
    "cut_edges": "edges cut open (non-orientable surface)",
    "split_vertices": "vertices added to split non-manifold vertices, one per extra fan",
    "dropped_unreferenced_vertices": "vertices in no face dropped",
}
"""One phrase per :class:`RepairReport` count, for reports."""


@dataclass(frozen=True, eq=False)
class RepairResult:
    """The repaired arrays and what was done.

    Attributes
    ----------
    points : (nV', 3) float64
    faces : (nF', 3) int64
        A valid, consistently oriented 2-manifold triangle mesh (see :meth:`mesh`).
    report : RepairReport
    vertex_map : (nV,) int64
        Output index of every input vertex (its first copy when split; −1 if dropped).
    face_origin : (nF',) int64
        The input face (polygon) each output triangle comes from.
    """

    points: np.ndarray
    faces: np.ndarray
    report: RepairReport
    vertex_map: np.ndarray
    face_origin: np.ndarray

    def mesh(self) -> TriMesh:
        """The repaired :class:`core.TriMesh` (validated again)."""
        return TriMesh(self.points, self.faces)


# ---------------------------------------------------------------------------- input
def _as_csr(faces: object) -> tuple[np.ndarray, np.ndarray]:
    offsets = getattr(faces, "offsets", None)
    indices = getattr(faces, "indices", None)
    if offsets is not None and indices is not None:
        return np.asarray(offsets, dtype=np.int64), np.asarray(indices)
    if isinstance(faces, np.ndarray) and faces.dtype != object:
        if faces.ndim != 2:
            raise ShapeError(f"faces must have shape (m, k), got {faces.shape}")
        m, k = faces.shape
        return np.arange(0, m * k + 1, k, dtype=np.int64) if k else np.zeros(m + 1, np.int64), (
            faces.ravel()
        )
    try:
        rows = [np.asarray(f).ravel() for f in faces]  # type: ignore[attr-defined]
    except TypeError:
        raise ShapeError("faces must be an (m, k) array or a sequence of index sequences") from None
    sizes = np.array([r.size for r in rows], dtype=np.int64)
    offsets = np.zeros(sizes.shape[0] + 1, dtype=np.int64)
    np.cumsum(sizes, out=offsets[1:])
    indices = np.concatenate(rows) if rows else np.zeros(0, dtype=np.int64)
    return offsets, indices


def _checked(points: object, faces: object) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    pts = points_array(points)
    offsets, indices = _as_csr(faces)
    if indices.size and not np.issubdtype(indices.dtype, np.integer):
        raise ShapeError(f"face indices must be integers, got dtype {indices.dtype}")
    indices = indices.astype(np.int64)
    if offsets.ndim != 1 or offsets.size == 0 or offsets[0] != 0 or offsets[-1] != indices.size:
        raise ShapeError("face offsets must start at 0 and end at the number of indices")
    sizes = np.diff(offsets)
    small = np.flatnonzero(sizes < 3)
    if small.size:
        raise ShapeError(describe_indices("faces", small, "have fewer than 3 vertices"))
    if pts.shape[0] == 0 or sizes.size == 0:
        raise EmptyMeshError(f"nothing to repair: {pts.shape[0]} vertices and {sizes.size} faces")
    for problem in coordinate_problems(pts):  # NaN/inf first, then |x| > MAX_COORDINATE
        assert problem.error is not None
        does_not = "invent" if problem.error is NonFiniteError else "rescale"
        raise problem.error(f"{problem.message}; repair does not {does_not} coordinates")
    outside = np.flatnonzero((indices < 0) | (indices >= pts.shape[0]))
    if outside.size:
        raise IndexOutOfRangeError(
            describe_rows(
                "faces",
                offsets,
                outside,
                f"use a vertex index outside 0..{pts.shape[0] - 1}; repair cannot guess it",
            )
        )
    return pts, offsets, indices


# ---------------------------------------------------------------------------- steps
def _triangulate(
    points: np.ndarray, offsets: np.ndarray, indices: np.ndarray
) -> tuple[np.ndarray, np.ndarray, int]:
    """Triangles of every face and the face each came from: the fan from the face's first
    vertex, or, where a fan triangle turns against the polygon's normal (a non-convex
    polygon, whose fan would fold over itself), the polygon's ear clipping."""
    sizes = np.diff(offsets)
    n_tri = sizes - 2
    origin = np.repeat(np.arange(sizes.shape[0], dtype=np.int64), n_tri)
    tri_start = np.zeros(sizes.shape[0] + 1, dtype=np.int64)
    np.cumsum(n_tri, out=tri_start[1:])
    j = np.arange(origin.shape[0], dtype=np.int64) - tri_start[origin] + 1
    base = offsets[origin]
    faces = np.stack([indices[base], indices[base + j], indices[base + j + 1]], axis=1)
    folded, normals = _folded_fans(points, offsets, indices, faces, origin)
    folded_sizes = sizes[folded]
    for k in np.unique(folded_sizes):
        of_size = folded_sizes == k
        polygons, normal = folded[of_size], normals[of_size]
        corners = indices[offsets[polygons][:, None] + np.arange(k)]  # (m, k)
        if k <= BATCH_SIZE_MAX:  # many small polygons at once
            slots = tri_start[polygons][:, None] + np.arange(k - 2)
            step = max(1, BATCH_ENTRIES // (k * k))
            for s in range(0, len(polygons), step):
                part = slice(s, s + step)
                xy = _in_plane(points[corners[part]], normal[part])
                clipped = _ear_clipping_many(xy)  # (m, k − 2, 3)
                local = clipped.reshape(len(xy), -1)
                faces[slots[part]] = np.take_along_axis(corners[part], local, 1).reshape(
                    clipped.shape
                )
            continue
        for polygon, row, n in zip(polygons, corners, normal, strict=True):  # few, large
            xy = _in_plane(points[row][None], n[None])[0]
            faces[tri_start[polygon] : tri_start[polygon + 1]] = row[_ear_clipping(xy)]
    return faces, origin, int(np.count_nonzero(sizes > 3))


def _folded_fans(
    points: np.ndarray,
    offsets: np.ndarray,
    indices: np.ndarray,
    fans: np.ndarray,
    origin: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """The polygons (4+ vertices) whose fan has a triangle turned against the polygon's
    Newell normal, and those normals: Σ (p_i − p_0) × (p_{i+1} − p_0) over its corners,
    twice its vector area (taken from its first corner, so far-off coordinates do not
    cancel)."""
    sizes = np.diff(offsets)
    many = sizes[origin] > 3
    if not many.any():
        return np.zeros(0, dtype=np.int64), np.zeros((0, 3))
    corner_face = np.repeat(np.arange(sizes.shape[0]), sizes)
    following = np.arange(indices.shape[0]) + 1
    following[offsets[1:] - 1] = offsets[:-1]  # a polygon's last corner is followed by its first
    first = points[indices[offsets[:-1]]][corner_face]
    edge_cross = np.cross(points[indices] - first, points[indices[following]] - first)
    normal = np.stack(
        [np.bincount(corner_face, edge_cross[:, a], minlength=sizes.shape[0]) for a in range(3)],
        axis=1,
    )
    a, b, c = (points[fans[many, i]] for i in range(3))
    turned = np.einsum("ij,ij->i", np.cross(b - a, c - a), normal[origin[many]]) < 0
    folded = np.unique(origin[many][turned])
    return folded, normal[folded]


BATCH_SIZE_MAX = 32
"""Non-convex polygons of up to this many corners are ear-clipped together, all those of
one size at once (:func:`_ear_clipping_many`); a larger one alone (:func:`_ear_clipping`),
whose cost grows with its own size rather than with the number of polygons."""
BATCH_ENTRIES = 1 << 21
"""Polygons × corners² held at once by :func:`_ear_clipping_many` (its arrays' size)."""


def _in_plane(corners: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """``(m, k, 2)`` coordinates of polygons ``corners`` (m × k × 3) in the planes across
    their Newell ``normal`` (m × 3), from each polygon's first corner, with axes (u, v)
    such that (u, v, normal) is right-handed: a polygon turning counter-clockwise about its
    normal turns counter-clockwise in (u, v). A polygon without a normal (length 0) gets
    all-zero coordinates: it has no ear, and is finished as a fan."""
    length = np.linalg.norm(normal, axis=1, keepdims=True)
    unit = np.divide(normal, length, out=np.zeros_like(normal), where=length > 0)
    u = np.cross(unit, [1.0, 0.0, 0.0])
    near_x = np.linalg.norm(u, axis=1) < 0.5
    u[near_x] = np.cross(unit[near_x], [0.0, 1.0, 0.0])
    u_length = np.linalg.norm(u, axis=1, keepdims=True)
    u = np.divide(u, u_length, out=np.zeros_like(u), where=u_length > 0)
    v = np.cross(unit, u)
    relative = corners - corners[:, :1]
    return np.stack([np.einsum("mkd,md->mk", relative, u), np.einsum("mkd,md->mk", relative, v)], 2)


def _ear_clipping_many(xy: np.ndarray) -> np.ndarray:
    """``(m, k − 2, 3)`` local indices triangulating ``m`` polygons of ``k`` corners each,
    given in their planes (``xy``: m × k × 2, counter-clockwise), all clipped in step: each
    round cuts off every polygon's first ear (in corner order: a convex corner whose
    triangle holds no other corner left) until three corners are left. A polygon without
    an ear (self-intersecting, or flat) is finished as a fan from its first corner left.
    The same triangles as :func:`_ear_clipping` gives each polygon alone."""
    m, k, _ = xy.shape
    rows = np.arange(m)
    order = np.arange(k)
    before = np.tile((order - 1) % k, (m, 1))  # the cyclic neighbours among corners left
    after = np.tile((order + 1) % k, (m, 1))
    left = np.ones((m, k), dtype=bool)
    clipping = np.ones(m, dtype=bool)  # not finished as a fan
    triangles = np.empty((m, k - 2, 3), dtype=np.int64)
    for n in range(k - 3):
        a = np.take_along_axis(xy, before[:, :, None], 1)  # each corner's triangle (a, b, c)
        b, c = xy, np.take_along_axis(xy, after[:, :, None], 1)
        convex = _side(a, b, c) > 0  # (a → b → c turns left)
        p = xy[:, None, :, :]  # every corner against every corner's triangle
        inside = (
            (_side(a[:, :, None], b[:, :, None], p) >= 0)
            & (_side(b[:, :, None], c[:, :, None], p) >= 0)
            & (_side(c[:, :, None], a[:, :, None], p) >= 0)
        )
        other = (
            left[:, None, :]
            & (order[None, None, :] != order[None, :, None])
            & (order[None, None, :] != before[:, :, None])
            & (order[None, None, :] != after[:, :, None])
        )
        ear = left & convex & ~(inside & other).any(axis=2)
        found = clipping & ear.any(axis=1)
        r, j = rows[found], ear[found].argmax(axis=1)
        i, following = before[r, j], after[r, j]
        triangles[r, n] = np.stack([i, j, following], axis=1)
        after[r, i], before[r, following], left[r, j] = following, i, False
        stuck = clipping & ~found  # k − n corners left: a fan of them fills the rest
        if stuck.any():
            triangles[stuck, n:] = _fan(order[None, :].repeat(stuck.sum(), 0)[left[stuck]], k - n)
            clipping &= ~stuck
    last = rows[clipping]
    triangles[last, k - 3] = order[None, :].repeat(len(last), 0)[left[last]].reshape(-1, 3)
    return triangles


def _fan(corners: np.ndarray, count: int) -> np.ndarray:
    """The fans ``(c0, c_j, c_j+1)`` of polygons whose ``count`` corners left are
    ``corners`` (flat, polygon after polygon, in order): ``(p, count − 2, 3)``."""
    ring = corners.reshape(-1, count)
    j = np.arange(1, count - 1)
    return np.stack([np.repeat(ring[:, :1], count - 2, 1), ring[:, j], ring[:, j + 1]], 2)


def _ear_clipping(xy: np.ndarray) -> np.ndarray:
    """``(k − 2, 3)`` local indices triangulating one polygon given in its plane (``xy``:
    k × 2, counter-clockwise, from :func:`_in_plane`): an ear (a convex corner whose
    triangle holds no other corner) is cut off until three are left, the first ear in
    corner order each time. A polygon without an ear (self-intersecting, or flat) is
    finished as a fan. For a large polygon: each round tests corners in order until an
    ear is found, so its cost follows the polygon's size, not the number of polygons."""
    left = list(range(len(xy)))
    triangles = []
    while len(left) > 3:
        for m in range(len(left)):
            i, j, k = left[m - 1], left[m], left[(m + 1) % len(left)]
            if _side(xy[i], xy[j], xy[k]) <= 0:
                continue  # a reflex (or straight) corner is no ear
            p = xy[[o for o in left if o not in (i, j, k)]]
            a, b, c = xy[i], xy[j], xy[k]
            if not ((_side(a, b, p) >= 0) & (_side(b, c, p) >= 0) & (_side(c, a, p) >= 0)).any():
                triangles.append((i, j, k))
                left.pop(m)
                break
        else:  # no ear: not a simple polygon; what is left becomes a fan
            triangles += [(left[0], left[n], left[n + 1]) for n in range(1, len(left) - 1)]
            left = []
    if left:
        triangles.append((left[0], left[1], left[2]))
    return np.asarray(triangles, dtype=np.int64)


def _side(s: np.ndarray, t: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Positive where ``p`` lies left of the line s → t (z of (t − s) × (p − s))."""
    return (t[..., 0] - s[..., 0]) * (p[..., 1] - s[..., 1]) - (t[..., 1] - s[..., 1]) * (
        p[..., 0] - s[..., 0]
    )


def _merge_vertices(points: np.ndarray, tolerance: float) -> np.ndarray:
    """Cluster label of each vertex: the smallest index of its cluster."""
    n = points.shape[0]
    if tolerance == 0.0:
        _, first, inverse = np.unique(points + 0.0, axis=0, return_index=True, return_inverse=True)
        return first[inverse.ravel()].astype(np.int64)
    from scipy.spatial import cKDTree

    pairs = cKDTree(points).query_pairs(tolerance, output_type="ndarray")
    if pairs.shape[0] == 0:
        return np.arange(n, dtype=np.int64)
    graph = sp.csr_matrix(
        (np.ones(pairs.shape[0], dtype=np.int8), (pairs[:, 0], pairs[:, 1])), shape=(n, n)
    )
    _, labels = connected_components(graph, directed=False)
    smallest = np.full(labels.max() + 1, n, dtype=np.int64)
    np.minimum.at(smallest, labels, np.arange(n, dtype=np.int64))
    return smallest[labels]


def _first_rows(keys: np.ndarray) -> np.ndarray:
    """Mask of the rows of ``keys`` (m, 3) that are the first occurrence of their value."""
    order = np.lexsort(keys.T[::-1])
    sorted_keys = keys[order]
    new = np.ones(keys.shape[0], dtype=bool)
    new[1:] = np.any(sorted_keys[1:] != sorted_keys[:-1], axis=1)
    # within a run of equal rows, order is by increasing row index (lexsort is stable)
    keep = np.zeros(keys.shape[0], dtype=bool)
    keep[order[new]] = True
    return keep


def _edge_groups(faces: np.ndarray, n_vertices: int):
    """Half-edges ``h = 3 f + c`` sorted by undirected edge, with group starts and sizes."""
    origin = faces.ravel()
    dest = faces[:, [1, 2, 0]].ravel()
    key = np.minimum(origin, dest) * np.int64(n_vertices) + np.maximum(origin, dest)
    return origin, dest, key


def _drop_non_manifold(faces: np.ndarray, n_vertices: int) -> np.ndarray:
    """Keep-mask: on each edge with 3+ faces keep the two with fewest boundary edges."""
    _, _, key = _edge_groups(faces, n_vertices)
    order = np.argsort(key, kind="stable")
    sk = key[order]
    start = np.ones(sk.shape[0], dtype=bool)
    start[1:] = sk[1:] != sk[:-1]
    group = np.cumsum(start) - 1
    size = np.bincount(group)
    if size.max(initial=0) < 3:
        return np.ones(faces.shape[0], dtype=bool)
    half_size = np.empty_like(key)
    half_size[order] = size[group]
    boundary_per_face = (half_size == 1).reshape(-1, 3).sum(axis=1)
    face_of_half = np.arange(key.shape[0]) // 3
    # order each edge's faces by (boundary edges of the face, face index)
    order = np.lexsort((face_of_half, boundary_per_face[face_of_half], key))
    sk = key[order]
    start = np.ones(sk.shape[0], dtype=bool)
    start[1:] = sk[1:] != sk[:-1]
    first_slot = np.maximum.accumulate(np.where(start, np.arange(sk.shape[0]), 0))
    rank = np.arange(sk.shape[0]) - first_slot
    keep = np.ones(faces.shape[0], dtype=bool)
    keep[face_of_half[order[rank >= 2]]] = False
    return keep


def _tree_flips(
    f: np.ndarray,
    g: np.ndarray,
    same_direction: np.ndarray,
    n_faces: int,
    comp: np.ndarray,
    roots: np.ndarray,
) -> np.ndarray:
    """Flips making every face agree with its parent in a spanning forest of the faces."""
    n_comp = roots.shape[0]
    # a spanning forest preferring edges the faces already agree on (weight 1, else 2), so
    # a non-orientable strip is cut where it already disagrees; then one BFS over the
    # forest from a virtual root joined to the first face of every component
    weight = sp.csr_matrix((np.where(same_direction, 2.0, 1.0), (f, g)), shape=(n_faces, n_faces))
    forest = minimum_spanning_tree(weight).tocoo()
    rows = np.concatenate([forest.row, np.full(n_comp, n_faces)])
    cols = np.concatenate([forest.col, roots])
    tree = sp.csr_matrix(
        (np.ones(rows.shape[0], dtype=np.int8), (rows, cols)), shape=(n_faces + 1, n_faces + 1)
    )
    _, parent = breadth_first_order(tree, n_faces, directed=False)
    parent = parent[:n_faces].astype(np.int64)
    # parity of each face relative to its parent: flip iff the shared edge runs the same way
    # (the forest's weight is 2 exactly there)
    flip = np.zeros(n_faces + 1, dtype=bool)
    child = np.flatnonzero(parent != n_faces)
    if child.size:
        both = sp.csr_matrix(forest + forest.T)
        flip[child] = np.asarray(both[parent[child], child]).ravel() == 2.0
    # accumulate parities to the root by pointer jumping (XOR along the tree path)
    pointer = np.append(parent, n_faces)
    pointer[pointer < 0] = n_faces
    while True:
        flip = flip ^ flip[pointer]
        nxt = pointer[pointer]
        if np.array_equal(nxt, pointer):
            break
        pointer = nxt
    return flip[:n_faces]


def _half_edge_pairs(
    faces: np.ndarray, n_vertices: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Origins and destinations of the half-edges, and the two half-edges of every edge
    with exactly two (in half-edge order): the manifold pairs steps 6–8 work on."""
    origin, dest, key = _edge_groups(faces, n_vertices)
    order = np.argsort(key, kind="stable")
    sk = key[order]
    start = np.ones(sk.shape[0], dtype=bool)
    start[1:] = sk[1:] != sk[:-1]
    starts = np.flatnonzero(start)
    size = np.diff(np.append(starts, sk.shape[0]))
    pair = starts[size == 2]
    return origin, dest, order[pair], order[pair + 1]


def _orient(points: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, int]:
    """Flip mask making each component consistent, outward when closed (steps 6 and 7)."""
    n_faces = faces.shape[0]
    origin, _, h1, h2 = _half_edge_pairs(faces, points.shape[0])
    f, g = h1 // 3, h2 // 3
    same_direction = origin[h1] == origin[h2]  # consistent faces traverse the edge oppositely
    graph = sp.csr_matrix((np.ones(f.shape[0], dtype=np.int8), (f, g)), shape=(n_faces, n_faces))
    n_comp, comp = connected_components(graph, directed=False)
    _, roots = np.unique(comp, return_index=True)  # the first face of every component
    flip = np.zeros(n_faces, dtype=bool)
    if same_direction.any():  # else every pair already agrees: nothing to propagate
        flip = _tree_flips(f, g, same_direction, n_faces, comp, roots)
    # edges still traversed the same way after flipping: non-orientable cuts
    cut = same_direction ^ flip[f] ^ flip[g]
    n_cut = int(np.count_nonzero(cut))
    # per component: outward (closed) or majority (open); complementing keeps consistency
    closed = np.bincount(comp, minlength=n_comp) * 3
    interior_halves = np.bincount(comp[f], minlength=n_comp) * 2
    cut_per_comp = np.bincount(comp[f[cut]], minlength=n_comp)
    is_closed = (closed == interior_halves) & (cut_per_comp == 0)
    oriented = np.where(flip[:, None], faces[:, ::-1], faces)
    # signed volume about a point of each component (its first face's first vertex)
    reference = points[faces[roots, 0]]
    p = points[oriented] - reference[comp][:, None, :]
    p /= power_of_two_scale(p)  # only the sign matters: no underflow at 1e-300
    with np.errstate(over="ignore", invalid="ignore"):
        det = np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2]))
        volume = np.bincount(comp, weights=det, minlength=n_comp)
    flipped = np.bincount(comp, weights=flip.astype(float), minlength=n_comp)
    size_c = np.bincount(comp, minlength=n_comp)
    use_volume = is_closed & np.isfinite(volume) & (volume != 0.0)
    complement = np.where(use_volume, volume < 0.0, flipped * 2 > size_c)
    flip ^= complement[comp]
    return flip, n_cut


def _split_fans(faces: np.ndarray, n_vertices: int) -> tuple[np.ndarray, np.ndarray]:
    """New index of every corner (step 8) and the input vertex of every output vertex."""
    n_corners = faces.size
    origin, dest, h1, h2 = _half_edge_pairs(faces, n_vertices)
    consistent = origin[h1] == dest[h2]
    h1, h2 = h1[consistent], h2[consistent]
    twin = np.full(n_corners, -1, dtype=np.int64)
    twin[h1], twin[h2] = h2, h1
    # around vertex v, corner c of face f continues across the edge entering v in f: the
    # twin of that half-edge leaves v in the next face, i.e. it is v's corner there
    corner = np.arange(n_corners, dtype=np.int64)
    entering = corner - corner % 3 + (corner + 2) % 3
    nxt = twin[entering]
    ok = nxt >= 0
    graph = sp.csr_matrix(
        (np.ones(int(ok.sum()), dtype=np.int8), (corner[ok], nxt[ok])),
        shape=(n_corners, n_corners),
    )
    n_fans, fan = connected_components(graph, directed=False)
    fan_vertex = np.empty(n_fans, dtype=np.int64)
    fan_vertex[fan] = origin
    _, fan_first = np.unique(fan, return_index=True)  # the lowest corner of every fan
    # per vertex, the fan with the lowest corner keeps the index; the others are new
    by_vertex = np.lexsort((fan_first, fan_vertex))
    first_of_vertex = np.ones(n_fans, dtype=bool)
    first_of_vertex[1:] = fan_vertex[by_vertex[1:]] != fan_vertex[by_vertex[:-1]]
    new_index = np.empty(n_fans, dtype=np.int64)
    extra = by_vertex[~first_of_vertex]
    new_index[by_vertex[first_of_vertex]] = fan_vertex[by_vertex[first_of_vertex]]
    new_index[extra] = n_vertices + np.arange(extra.shape[0])
    source = np.concatenate([np.arange(n_vertices), fan_vertex[extra]])
    return new_index[fan].reshape(-1, 3), source


# ---------------------------------------------------------------------------- API
def repair(
    points: object,
    faces: object = None,
    *,
    tolerance: float = 0.0,
    drop_unreferenced: bool = False,
) -> RepairResult:
    """Turn ``(points, faces)`` into a valid, consistently oriented 2-manifold triangle mesh.

    As every function of the front door, it takes the pair as one argument too:
    ``repair((points, faces))``, or anything with ``points`` and ``faces`` (a
    :class:`~core.io.polygons.PolygonMesh` as :func:`core.io.read_polygons` returns it).

    Parameters
    ----------
    points : (n, 3) array_like of float, or a ``(points, faces)`` pair
        Finite coordinates (NaN/inf raise :class:`~core.errors.NonFiniteError`, magnitudes
        beyond ``core.mesh.MAX_COORDINATE`` :class:`~core.errors.CoordinateTooLargeError`).
    faces : (m, k) array_like of int, a sequence of index sequences, or a CSR
        Polygons of 3+ vertices, 0-based (anything with ``offsets``/``indices``, such as
        ``PolygonMesh.faces``, is read as CSR).
    tolerance : float
        Merge vertices closer than this (absolute units); 0 merges exactly equal ones.
    drop_unreferenced : bool
        Also drop vertices that are in no face.

    Returns
    -------
    RepairResult
        Arrays that :class:`core.TriMesh` accepts, and the counts of every change.

    Raises
    ------
    EmptyMeshError
        Nothing is left (every face degenerate), or there was nothing to begin with.

    Examples
    --------
    >>> from mesh_duality.core.mesh_repair import repair
    >>> square = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]
    >>> result = repair(square, [[0, 1, 2, 3], [0, 1, 2, 3]])  # the same quad twice
    >>> result.faces.tolist()  # quads are split into triangles (fans) first
    [[0, 1, 2], [0, 2, 3]]
    >>> result.report.dropped_duplicate_faces  # so the repeated quad's two triangles go
    2
    """
    if not isinstance(tolerance, int | float | np.integer | np.floating) or not (
        np.isfinite(tolerance) and tolerance >= 0
    ):
        raise ParameterError(f"tolerance must be a finite number >= 0, got {tolerance!r}")
    if faces is None:
        points, faces = _pair(points)
    pts, offsets, indices = _checked(points, faces)
    n_in = pts.shape[0]
    counts: dict[str, int] = {}

    tri, origin, counts["triangulated_polygons"] = _triangulate(pts, offsets, indices)

    label = _merge_vertices(pts, float(tolerance))
    counts["merged_vertices"] = int(n_in - unique(label).shape[0])
    tri = label[tri]

    repeated = (tri[:, 0] == tri[:, 1]) | (tri[:, 1] == tri[:, 2]) | (tri[:, 2] == tri[:, 0])
    counts["dropped_degenerate_faces"] = int(np.count_nonzero(repeated))
    tri, origin = tri[~repeated], origin[~repeated]

    keep = _first_rows(np.sort(tri, axis=1))
    counts["dropped_duplicate_faces"] = int(np.count_nonzero(~keep))
    tri, origin = tri[keep], origin[keep]
    if tri.shape[0] == 0:
        raise EmptyMeshError(
            "nothing left to repair: every face repeats a vertex once equal vertices are merged"
        )

    keep = _drop_non_manifold(tri, n_in)
    counts["dropped_non_manifold_faces"] = int(np.count_nonzero(~keep))
    tri, origin = tri[keep], origin[keep]

    flip, counts["cut_edges"] = _orient(pts, tri)
    counts["flipped_faces"] = int(np.count_nonzero(flip))
    tri = np.where(flip[:, None], tri[:, ::-1], tri)

    tri, source = _split_fans(tri, n_in)
    counts["split_vertices"] = int(source.shape[0] - n_in)
    out_points = pts[source]

    # compact: merged-away vertices go, and unreferenced ones when asked
    used = np.zeros(source.shape[0], dtype=bool)
    used[tri.ravel()] = True
    representative = label == np.arange(n_in)
    keep_vertex = used.copy()
    if drop_unreferenced:
        counts["dropped_unreferenced_vertices"] = int(
            np.count_nonzero(representative & ~used[:n_in])
        )
    else:
        keep_vertex[:n_in] |= representative
        counts["dropped_unreferenced_vertices"] = 0
    new_of_old = np.full(source.shape[0], -1, dtype=np.int64)
    new_of_old[keep_vertex] = np.arange(int(keep_vertex.sum()))
    faces_out = new_of_old[tri]
    vertex_map = new_of_old[label]
    report = RepairReport(**counts)
    points_out = out_points[keep_vertex]
    faces_out.flags.writeable = False
    points_out.flags.writeable = False
    return RepairResult(points_out, faces_out, report, vertex_map, origin)


def _pair(mesh: object) -> tuple[object, object]:
    """``(points, faces)`` of a pair, or of anything with those two attributes."""
    if isinstance(mesh, tuple | list) and len(mesh) == 2:
        return mesh[0], mesh[1]
    if hasattr(mesh, "points") and hasattr(mesh, "faces"):
        return mesh.points, mesh.faces
    raise TypeError(
        "repair takes points and faces, a (points, faces) pair, or a mesh with points and "
        f"faces; got {type(mesh).__name__}"
    )


def repair_polygons(polygons: object, **options: object) -> RepairResult:
    """:func:`repair` of a :class:`core.io.PolygonMesh` (``read_polygons`` output)."""
    return repair(polygons.points, polygons.faces, **options)  # type: ignore[attr-defined, arg-type]
