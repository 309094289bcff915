"""Combinatorial relations of a triangle mesh: edges, FF, FV, VF, VV, boundary, components.

The relations of Sec. 3 of the paper (VV, VF, FF, FV), built once from the face array with
vectorized numpy and cached. Nothing here depends on vertex positions, so a mesh whose
points move (``TriMesh.with_points``) shares its ``Topology``.

Index conventions (PAPER-NOTES convention 1 and 2)
--------------------------------------------------
* Half-edge ``h = 3 f + c`` runs from ``faces[f, c]`` to ``faces[f, (c + 1) % 3]``; it is
  also the *corner* of face ``f`` at vertex ``faces[f, c]``.
* ``face_faces[f, c]`` is the face across half-edge ``3 f + c`` (``-1`` on the boundary).
* Around vertex ``v`` the incident faces are listed ``f_1 .. f_k`` (0-based slots
  ``0 .. k-1`` of the CSR row) with ``f_l = (v, a_l, a_{l+1})`` counter-clockwise about
  the outward normal, and ``vertex_vertices`` lists ``a_1 .. a_k`` (``a_{k+1}`` too for
  a boundary vertex, whose fan is an open chain starting at the boundary). For an
  internal vertex the fan starts at its incident face of smallest index; ``w = a_1`` is
  then the vertex shared by ``f_1`` and ``f_k``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import kernels
from .chains import order_chains
from .errors import (
    DuplicateFaceError,
    InconsistentOrientationError,
    NonManifoldEdgeError,
    NonManifoldVertexError,
    Problem,
    describe,
    first_indices,
)
from .frozen import frozen_cached_property as cached_property  # caches are read-only


@dataclass(frozen=True)
class CSR:
    """A variable-length relation: row ``i`` is ``indices[offsets[i]:offsets[i + 1]]``."""

    offsets: np.ndarray
    indices: np.ndarray

    def row(self, i: int) -> np.ndarray:
        return self.indices[self.offsets[i] : self.offsets[i + 1]]

    @property
    def counts(self) -> np.ndarray:
        return np.diff(self.offsets)

    def __len__(self) -> int:
        return self.offsets.shape[0] - 1


@dataclass(frozen=True)
class HalfEdges:
    """Half-edges grouped into undirected edges.

    ``edge_of[h]`` is the edge of half-edge ``h``; ``twin[h]`` the opposite half-edge of a
    consistently oriented interior edge, else ``-1``. The index arrays are int32 when the
    compiled pass made them (fewer than 2**31 half-edges), int64 from the numpy path: use
    :class:`Topology`'s int64 relations for arithmetic such as ``i * n + j``.
    """

    edges: np.ndarray  # (nE, 2) sorted vertex pairs, lexicographic order
    edge_of: np.ndarray  # (3m,)
    edge_counts: np.ndarray  # (nE,) half-edges per edge: 1 boundary, 2 interior, 3+ non-manifold
    twin: np.ndarray  # (3m,)
    misoriented_edges: np.ndarray  # edges whose two half-edges point the same way
    sorted_half_edges: np.ndarray  # half-edges ordered by edge
    edge_starts: np.ndarray  # (nE + 1,) offsets into sorted_half_edges


def build_half_edges(faces: np.ndarray, n_vertices: int) -> HalfEdges:
    """Group the ``3 m`` half-edges of ``faces`` into edges (lexicographic) with twins.

    Part of the one linear pass of :class:`Topology` (numba) where available, else one
    stable sort (:func:`build_half_edges_numpy`); both give the same values (in int32
    from the pass, int64 from the sort).
    """
    return Topology(np.asarray(faces, dtype=np.int64), n_vertices).half_edges


def _frozen_half_edges(*arrays: np.ndarray) -> HalfEdges:
    for array in arrays:
        array.flags.writeable = False
    return HalfEdges(*arrays)


def build_half_edges_numpy(faces: np.ndarray, n_vertices: int) -> HalfEdges:
    """:func:`build_half_edges` with one stable int64 argsort (no numba)."""
    origin = faces.ravel()
    dest = faces[:, [1, 2, 0]].ravel()
    low = np.minimum(origin, dest)
    high = np.maximum(origin, dest)
    key = low * np.int64(n_vertices) + high
    order = np.argsort(key, kind="stable")
    sorted_key = key[order]
    is_first = np.empty(sorted_key.shape[0], dtype=bool)
    is_first[:1] = True
    np.not_equal(sorted_key[1:], sorted_key[:-1], out=is_first[1:])
    edge_of_sorted = np.cumsum(is_first) - 1
    edge_of = np.empty_like(edge_of_sorted)
    edge_of[order] = edge_of_sorted
    starts = np.flatnonzero(is_first)
    n_edges = starts.shape[0]
    edge_starts = np.append(starts, sorted_key.shape[0]).astype(np.int64)
    edge_counts = np.diff(edge_starts)
    first_he = order[starts]
    edges = np.stack([low[first_he], high[first_he]], axis=1)

    twin = np.full(origin.shape[0], -1, dtype=np.int64)
    pair = np.flatnonzero(edge_counts == 2)
    a = order[edge_starts[pair]]
    b = order[edge_starts[pair] + 1]
    consistent = origin[a] == dest[b]
    twin[a[consistent]] = b[consistent]
    twin[b[consistent]] = a[consistent]
    misoriented = pair[~consistent]
    del n_edges
    return _frozen_half_edges(edges, edge_of, edge_counts, twin, misoriented, order, edge_starts)


_PASS_FIELDS = (
    *HalfEdges.__dataclass_fields__,
    "fan_faces",
    "fan_corners",
    "fans",
    "valence",
    "duplicates",
    "face_faces",
    "face_components",
    "face_bfs_order",
)
"""Names of the arrays :func:`core.kernels.mesh.topology_pass` returns, in order."""


class Topology:
    """Cached relations of a face array over ``n_vertices`` vertices.

    Build through :class:`core.TriMesh`; every attribute is computed on first use.
    """

    def __init__(self, faces: np.ndarray, n_vertices: int) -> None:
        self.faces = faces
        self.n_vertices = int(n_vertices)
        self.n_faces = int(faces.shape[0])

    # ------------------------------------------------------------------ edges
    @cached_property
    def _one_pass(self) -> dict[str, np.ndarray] | None:
        """The numba topology pass (:func:`core.kernels.mesh.topology_pass`): half-edges,
        fans, duplicates, FF and components at once, read-only; None without numba."""
        compiled = kernels.load("mesh", self.n_faces)
        if compiled is None or max(self.n_vertices, 3 * self.n_faces) >= 2**31:
            return None  # (the pass keeps int32 vertices and half-edges)
        arrays = compiled.topology_pass(self.faces, self.n_vertices)
        for array in arrays:
            array.flags.writeable = False
        return dict(zip(_PASS_FIELDS, arrays, strict=True))

    @cached_property
    def half_edges(self) -> HalfEdges:
        """The half-edge fields: int32 from the compiled pass (half the bytes of the
        largest arrays of a mesh), int64 from the numpy path; the public relations below
        are int64 either way."""
        one = self._one_pass
        if one is None:
            return build_half_edges_numpy(self.faces, self.n_vertices)
        return HalfEdges(*(one[name] for name in HalfEdges.__dataclass_fields__))

    @cached_property
    def edges(self) -> np.ndarray:
        """(nE, 2) int64 vertex pairs ``(i, j)`` with ``i < j``, sorted."""
        return _int64(self.half_edges.edges)

    @property
    def n_edges(self) -> int:
        return int(self.edges.shape[0])

    @cached_property
    def edge_faces(self) -> np.ndarray:
        """(nE, 2) int64: the faces on each edge, ``-1`` in the second column on the boundary."""
        he = self.half_edges
        first = _int64(he.sorted_half_edges[he.edge_starts[:-1]])
        second_slot = np.minimum(he.edge_starts[:-1] + 1, he.edge_starts[1:] - 1)
        second = _int64(he.sorted_half_edges[second_slot])
        result = np.stack([first // 3, second // 3], axis=1)
        result[he.edge_counts == 1, 1] = -1
        return result

    @cached_property
    def face_edges(self) -> np.ndarray:
        """(nF, 3) int64: ``face_edges[f, c]`` is the edge of half-edge ``3 f + c``."""
        return _int64(self.half_edges.edge_of).reshape(-1, 3)

    @cached_property
    def face_faces(self) -> np.ndarray:
        """FF relation (nF, 3) int64: the face across edge ``(faces[f,c], faces[f,c+1])``,
        or -1."""
        one = self._one_pass
        if one is not None:
            return _int64(one["face_faces"])
        twin = self.half_edges.twin
        ff = np.where(twin >= 0, twin // 3, -1).reshape(-1, 3)
        ff.flags.writeable = False
        return ff

    @cached_property
    def compact_face_faces(self) -> np.ndarray:
        """:attr:`face_faces` in int32, for the kernels that read FF (the dual smoothing
        engine): the compiled pass's own array (not copied), else a copy of the numpy
        path's (small meshes), so that those kernels have one signature."""
        one = self._one_pass
        return one["face_faces"] if one is not None else _int32(self.face_faces)

    @cached_property
    def duplicate_faces(self) -> np.ndarray:
        """Faces that repeat an earlier face (the same vertices in any order), ascending."""
        one = self._one_pass
        if one is None:
            return duplicate_faces_numpy(self.faces)
        return one["duplicates"]

    @cached_property
    def boundary_half_edges(self) -> np.ndarray:
        """Half-edges on the boundary (their edge has one face), oriented as in their face."""
        he = self.half_edges
        if not np.any(he.edge_counts == 1):  # a closed mesh: no pass over the half-edges
            return np.zeros(0, dtype=np.int64)
        return np.flatnonzero(he.edge_counts[he.edge_of] == 1)

    @cached_property
    def boundary_edges(self) -> np.ndarray:
        """Indices into :attr:`edges` of the edges with exactly one incident face."""
        return np.flatnonzero(self.half_edges.edge_counts == 1)

    # ------------------------------------------------------------------ vertices
    @cached_property
    def vertex_valence(self) -> np.ndarray:
        """(nV,) number of faces incident to each vertex (``k`` of Table 1)."""
        one = self._one_pass
        if one is not None:
            return _int64(one["valence"])
        return np.bincount(self.faces.ravel(), minlength=self.n_vertices).astype(np.int64)

    @property
    def _valence(self) -> np.ndarray:
        """:attr:`vertex_valence` as the compiled pass keeps it (int32), else the int64 one."""
        one = self._one_pass
        return self.vertex_valence if one is None else one["valence"]

    @cached_property
    def is_referenced(self) -> np.ndarray:
        return self._valence > 0

    @cached_property
    def is_boundary_vertex(self) -> np.ndarray:
        """(nV,) bool: the vertex lies on a boundary edge."""
        mask = np.zeros(self.n_vertices, dtype=bool)
        mask[self.faces.ravel()[self.boundary_half_edges]] = True
        return mask

    @cached_property
    def boundary_vertices(self) -> np.ndarray:
        return np.flatnonzero(self.is_boundary_vertex)

    @cached_property
    def internal_vertices(self) -> np.ndarray:
        """Referenced vertices whose 1-neighbourhood is closed (Sec. 3: "internal")."""
        return np.flatnonzero(self.is_referenced & ~self.is_boundary_vertex)

    @cached_property
    def _fans(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The corners grouped by vertex in fan order, as their faces (int64) and their
        corner 0..2 in each face (int8), and how many fans each vertex has."""
        one = self._one_pass
        if one is None:
            order, fans = _fans_numpy(self.faces, self.half_edges.twin, self.vertex_valence)
            return order // 3, (order % 3).astype(np.int8), fans
        return one["fan_faces"], one["fan_corners"], one["fans"]

    @cached_property
    def vertex_faces(self) -> CSR:
        """VF relation in fan order (convention 2): row ``v`` lists ``f_1 .. f_k``."""
        fan_faces, _, _ = self._fans
        return CSR(offsets=self._vf_offsets, indices=_int64(fan_faces))

    @cached_property
    def _vf_offsets(self) -> np.ndarray:
        offsets = np.zeros(self.n_vertices + 1, dtype=np.int64)
        np.cumsum(self._valence, out=offsets[1:])
        return offsets

    @property
    def compact_vertex_faces(self) -> CSR:
        """:attr:`vertex_faces` with int32 face indices, for the kernels that read VF: the
        compiled pass's own (not copied), else a copy of the numpy path's."""
        one = self._one_pass
        fan_faces = one["fan_faces"] if one is not None else _int32(self._fans[0])
        return CSR(offsets=self._vf_offsets, indices=fan_faces)

    def first_ring_vertices(self, vertices: np.ndarray) -> np.ndarray:
        """``a_1`` of each of ``vertices`` (referenced ones): the first entry of its
        :attr:`vertex_vertices` row, the vertex after ``v`` in ``f_1``, read from the fans
        without building VV (8 bytes per corner)."""
        fan_faces, fan_corners, _ = self._fans
        first = self._vf_offsets[vertices]
        return self.faces[fan_faces[first], (fan_corners[first].astype(np.int64) + 1) % 3]

    @cached_property
    def vertex_vertices(self) -> CSR:
        """VV relation in fan order: ``a_1 .. a_k`` (``a_{k+1}`` too on the boundary)."""
        fan_faces, fan_corners, _ = self._fans
        is_bnd = self.is_boundary_vertex & self.is_referenced
        vf_offsets = self.vertex_faces.offsets
        compiled = kernels.load("mesh", self.n_faces)
        if compiled is not None:
            offsets, indices = compiled.vertex_ring(
                self.faces, fan_faces, fan_corners, vf_offsets, is_bnd
            )
            return CSR(offsets=offsets, indices=indices)
        order = 3 * fan_faces + fan_corners
        faces_flat = self.faces.ravel()
        n_vf = order.shape[0]
        corner_next = order - order % 3 + (order + 1) % 3
        ring = faces_flat[corner_next]  # a_l for each fan slot
        counts = self.vertex_valence + is_bnd
        offsets = np.zeros(self.n_vertices + 1, dtype=np.int64)
        np.cumsum(counts, out=offsets[1:])
        vertex_of_slot = np.repeat(np.arange(self.n_vertices), self.vertex_valence)
        slot_in_row = np.arange(n_vf) - vf_offsets[vertex_of_slot]
        indices = np.empty(offsets[-1], dtype=np.int64)
        indices[offsets[vertex_of_slot] + slot_in_row] = ring
        boundary = np.flatnonzero(is_bnd)
        last_corner = order[vf_offsets[boundary + 1] - 1]
        corner_prev = last_corner - last_corner % 3 + (last_corner + 2) % 3
        indices[offsets[boundary + 1] - 1] = faces_flat[corner_prev]
        return CSR(offsets=offsets, indices=indices)

    # ------------------------------------------------------------------ global
    @cached_property
    def boundary_loops(self) -> list[np.ndarray]:
        """Boundary loops as ordered vertex arrays, each following its faces' orientation."""
        bhe = self.boundary_half_edges
        if bhe.shape[0] == 0:
            return []
        faces_flat = self.faces.ravel()
        origin = faces_flat[bhe]
        dest = faces_flat[bhe - bhe % 3 + (bhe + 1) % 3]
        slot_of_origin = np.full(self.n_vertices, -1, dtype=np.int64)
        slot_of_origin[origin] = np.arange(bhe.shape[0])
        successor = slot_of_origin[dest]
        chains = order_chains(successor, max_length=bhe.shape[0])
        order = np.lexsort((-chains.distance_to_end, chains.chain))
        labels = chains.chain[order]
        cuts = np.flatnonzero(np.diff(labels)) + 1
        loops = np.split(origin[order], cuts)
        first = [int(loop.min()) for loop in loops]
        return [loops[i] for i in np.argsort(first)]

    @cached_property
    def face_components(self) -> np.ndarray:
        """(nF,) label of the edge-connected component of each face, numbered from 0 in the
        order of each component's smallest face."""
        one = self._one_pass
        if one is not None:
            return _int64(one["face_components"])
        labels = components_numpy(self.face_faces)
        labels.flags.writeable = False
        return labels

    @property
    def face_bfs_order(self) -> np.ndarray | None:
        """(nF,) int32: the faces in breadth-first order through FF (each component from
        its smallest face, a face's neighbours in FF's column order), when the compiled
        pass computed the relations (it comes with the components there); None otherwise."""
        one = self._one_pass
        return None if one is None else one["face_bfs_order"]

    @cached_property
    def n_components(self) -> int:
        one = self._one_pass  # (the pass's int32 labels: no int64 copy for a count)
        labels = self.face_components if one is None else one["face_components"]
        return int(labels.max(initial=-1) + 1)

    @property
    def n_boundary_loops(self) -> int:
        return len(self.boundary_loops)

    @property
    def n_referenced_vertices(self) -> int:
        return int(self.is_referenced.sum())

    @property
    def euler_characteristic(self) -> int:
        """χ = V − E + F, counting referenced vertices only."""
        return self.n_referenced_vertices - self.n_edges + self.n_faces

    @property
    def genus(self) -> int:
        """Total genus over components: χ = Σ (2 − 2 g_i − b_i)."""
        twice = 2 * self.n_components - self.euler_characteristic - self.n_boundary_loops
        return twice // 2

    @property
    def is_closed(self) -> bool:
        return self.boundary_edges.shape[0] == 0

    # ------------------------------------------------------------------ validation
    def problems(self) -> list[Problem]:
        """Every combinatorial defect: duplicates, non-manifold edges/vertices, orientation."""
        found: list[Problem] = []
        found += _duplicate_faces(self.duplicate_faces)
        he = self.half_edges
        heavy = np.flatnonzero(he.edge_counts >= 3)
        if heavy.size:
            found.append(
                Problem(
                    "non_manifold_edge",
                    int(heavy.size),
                    first_indices(heavy),
                    describe(
                        "non-manifold edges",
                        int(heavy.size),
                        tuple(f"{a}-{b}" for a, b in he.edges[heavy[:5]]),
                        "are shared by 3 or more faces (vertex pairs)",
                    ),
                    NonManifoldEdgeError,
                )
            )
        bad = he.misoriented_edges
        if bad.size:
            faces_on = self.edge_faces[bad[:5]]
            found.append(
                Problem(
                    "inconsistent_orientation",
                    int(bad.size),
                    first_indices(bad),
                    describe(
                        "face pairs",
                        int(bad.size),
                        tuple(f"{a}/{b}" for a, b in faces_on),
                        "traverse their shared edge in the same direction: orientation is "
                        "inconsistent",
                        "traverses its shared edge in the same direction: orientation is "
                        "inconsistent",
                    ),
                    InconsistentOrientationError,
                )
            )
        if not found:
            _, _, fans = self._fans
            split = np.flatnonzero(fans > 1)
            if split.size:
                found.append(
                    Problem(
                        "non_manifold_vertex",
                        int(split.size),
                        first_indices(split),
                        describe(
                            "non-manifold vertices",
                            int(split.size),
                            first_indices(split),
                            "have faces forming more than one fan (bow-tie)",
                        ),
                        NonManifoldVertexError,
                    )
                )
        return found


def _int64(array: np.ndarray) -> np.ndarray:
    """``array`` as int64: itself when it is, else a read-only copy (the compiled pass
    keeps its indices in int32; the relations are int64 at the public API)."""
    if array.dtype == np.int64:
        return array
    wide = array.astype(np.int64)
    wide.flags.writeable = False
    return wide


def _int32(array: np.ndarray) -> np.ndarray:
    """``array`` as a read-only int32 copy (indices below 2**31), or itself when larger
    values would not fit."""
    if array.size and int(array.max()) >= 2**31:
        return array
    narrow = array.astype(np.int32)
    narrow.flags.writeable = False
    return narrow


def components_numpy(neighbours: np.ndarray) -> np.ndarray:
    """Connected components of a graph given as an (n, k) neighbour table (−1: none),
    numbered by their smallest node, by min-label hooking and pointer jumping (O(log n)
    vectorized rounds; no scipy import, which alone costs ~0.3 s)."""
    n = neighbours.shape[0]
    rows = np.repeat(np.arange(n, dtype=np.int64), neighbours.shape[1])
    cols = neighbours.ravel()
    keep = cols >= 0
    u, v = rows[keep], cols[keep]
    label = np.arange(n, dtype=np.int64)
    while True:
        lu, lv = label[u], label[v]
        low = np.minimum(lu, lv)
        hooked = label.copy()
        np.minimum.at(hooked, lu, low)
        np.minimum.at(hooked, lv, low)
        while True:  # every label points to a smaller or equal node: jumping ends
            jumped = hooked[hooked]
            if np.array_equal(jumped, hooked):
                break
            hooked = jumped
        if np.array_equal(hooked, label):
            break
        label = hooked
    return np.unique(label, return_inverse=True)[1].astype(np.int64)


def _fans_numpy(
    faces: np.ndarray, twin: np.ndarray, valence: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """:attr:`Topology._fans` by pointer jumping and one argsort (no numba)."""
    n_vertices = valence.shape[0]
    n_corners = twin.shape[0]
    corner = np.arange(n_corners, dtype=np.int64)
    prev_in_face = corner - corner % 3 + (corner + 2) % 3
    next_in_face = corner - corner % 3 + (corner + 1) % 3
    fan_next = twin[prev_in_face]
    fan_prev = np.where(twin >= 0, next_in_face[np.maximum(twin, 0)], -1)
    chains = order_chains(fan_next, max_length=int(valence.max(initial=1)))
    vertex = faces.ravel()
    # A vertex is manifold iff its corners form exactly one chain or one cycle.
    starts = (fan_prev < 0) | (chains.in_cycle & (corner == _cycle_root(chains, fan_next)))
    fans_per_vertex = np.bincount(vertex[starts], minlength=n_vertices)
    key = vertex * np.int64(n_corners + 1) + (n_corners - chains.distance_to_end)
    order = np.argsort(key, kind="stable")
    return order, fans_per_vertex


def _cycle_root(chains, fan_next: np.ndarray) -> np.ndarray:
    """For cycle elements, the element right after the cut (the cycle's first element)."""
    # The cut element is the chain end of a cycle; its original successor is the root.
    root = np.full(fan_next.shape[0], -1, dtype=np.int64)
    ends = chains.chain
    root[:] = np.where(chains.in_cycle, fan_next[ends], -1)
    return root


def _duplicate_faces(dup: np.ndarray) -> list[Problem]:
    if not dup.size:
        return []
    return [
        Problem(
            "duplicate_face",
            int(dup.size),
            first_indices(dup),
            describe("faces", int(dup.size), first_indices(dup), "repeat an earlier face"),
            DuplicateFaceError,
        )
    ]


def duplicate_faces_numpy(faces: np.ndarray) -> np.ndarray:
    """Faces that repeat an earlier face (any vertex order), ascending, by one lexsort."""
    ordered = np.sort(faces, axis=1)
    order = np.lexsort((ordered[:, 2], ordered[:, 1], ordered[:, 0]))
    sorted_rows = ordered[order]
    same = np.all(sorted_rows[1:] == sorted_rows[:-1], axis=1)
    return np.sort(order[1:][same])
