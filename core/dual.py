"""The barycentric dual mesh M' = (B, G) of a triangle mesh (Sec. 3, Figs. 1 and 4).

A :class:`DualMesh` holds only what the paper calls the dual: the barycenters ``B`` (one
dual vertex per primal face) and the connectivity ``G`` (one dual face per referenced
primal vertex: the cyclic list of its incident faces in fan order, PAPER-NOTES convention
2 and 4). It keeps no primal position and no reference to the primal mesh, so
reconstructing from it (:mod:`core.reconstruct`) uses nothing but the dual.

Dual face ``i`` belongs to primal vertex ``dual_face_vertex[i]``; it is *closed* (a cycle
of ``k ≥ 3`` barycenters) for an internal vertex and an *open chain* (``k ≥ 1``
barycenters, starting at the boundary) for a boundary vertex.

Counting (convention 6): n'_V = n_F dual vertices, n'_E = the interior primal edges (the
dual edges join faces sharing an edge), n'_F = the closed dual faces (internal vertices).
With this counting χ(M') = n'_V − n'_E + n'_F equals χ(M) for meshes with boundary too;
the paper's n'_E = n_E and n'_F = n_V hold on closed meshes only.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import kernels
from .coerce import MeshLike, as_mesh
from .errors import CoordinateTooLargeError, MeshError, ShapeError, describe_indices
from .frozen import frozen_cached_property as cached_property  # caches are read-only
from .mesh import MAX_COORDINATE, TOO_LARGE, all_representable
from .numeric import unique
from .table1 import class_counts, valence_class


@dataclass(frozen=True, eq=False)
class DualMesh:
    """The barycentric dual ``M' = (B, G)``: barycenters and cyclic dual faces only.

    Attributes
    ----------
    barycenters : (nF, 3) float64
        ``B``; row ``f`` is ``b_f`` (0-based face index).
    face_offsets, face_indices : int64 arrays
        ``G`` in CSR form: dual face ``i`` is ``face_indices[face_offsets[i]:face_offsets[i+1]]``,
        the primal faces around one primal vertex in fan order ``f_1 .. f_k``.
    face_closed : (n'_F,) bool
        True for the cycle of an internal vertex, False for the open chain of a boundary one.
    dual_face_vertex : (n'_F,) int64
        The primal vertex index each dual face stands for (its label; only used to number
        the reconstructed vertices like the original).
    n_primal_vertices : int
        Number of primal vertex slots (unreferenced vertices have no dual face).
    """

    barycenters: np.ndarray
    face_offsets: np.ndarray
    face_indices: np.ndarray
    face_closed: np.ndarray
    dual_face_vertex: np.ndarray
    n_primal_vertices: int
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        b = np.asarray(self.barycenters)
        if b.ndim != 2 or b.shape[1] != 3:
            raise ShapeError(f"dual vertices (barycenters) must be (n, 3), got {b.shape}")
        if self.face_offsets.shape[0] != self.face_closed.shape[0] + 1:
            raise ShapeError("dual face offsets and closed flags disagree in length")
        if self.face_indices.size and (
            self.face_indices.min() < 0 or self.face_indices.max() >= b.shape[0]
        ):
            raise MeshError("a dual face refers to a dual vertex that does not exist")
        if not all_representable(b):  # (two reductions; the masks only to name the rows)
            if not np.all(np.isfinite(b)):
                bad = np.flatnonzero(~np.all(np.isfinite(b), axis=1))
                raise MeshError(describe_indices("dual vertices", bad, "have NaN or inf"))
            huge = np.flatnonzero(np.any(np.abs(b) > MAX_COORDINATE, axis=1))
            # a dual read from a file: the same bound as a mesh's points
            raise CoordinateTooLargeError(describe_indices("dual vertices", huge, TOO_LARGE))
        for name in ("barycenters", "face_offsets", "face_indices", "face_closed"):
            getattr(self, name).flags.writeable = False

    # ------------------------------------------------------------------ counts
    @property
    def n_dual_vertices(self) -> int:
        """n'_V = n_F."""
        return int(self.barycenters.shape[0])

    @property
    def n_dual_faces(self) -> int:
        """All dual faces, closed and open (one per referenced primal vertex)."""
        return int(self.face_closed.shape[0])

    @property
    def n_closed_dual_faces(self) -> int:
        """n'_F of convention 6: closed dual faces (internal primal vertices)."""
        return int(self.face_closed.sum())

    @cached_property
    def dual_face_sizes(self) -> np.ndarray:
        """``k`` of each dual face: its number of vertices (Table 1)."""
        return np.diff(self.face_offsets)

    def dual_face(self, i: int) -> np.ndarray:
        return self.face_indices[self.face_offsets[i] : self.face_offsets[i + 1]]

    @cached_property
    def dual_edges(self) -> np.ndarray:
        """(n'_E, 2) pairs of dual vertices (faces) that are consecutive in a dual face.

        Each interior primal edge (v, a) appears as the consecutive pair of faces around v
        sharing it, and again around a; the set of pairs is the dual graph of Fig. 1.
        """
        succ, pred_ok = _successors(self.face_offsets, self.face_closed)
        a = np.asarray(self.face_indices[pred_ok], dtype=np.int64)
        b = np.asarray(self.face_indices[succ[pred_ok]], dtype=np.int64)
        del succ, pred_ok
        n = np.int64(max(int(self.n_dual_vertices), 1))
        low = np.minimum(a, b)
        high = np.maximum(a, b, out=b)  # (in place: a 3m-long array fewer at once)
        del a
        low *= n
        low += high
        del high
        keys = unique(low)  # 1-D keys, sorted
        del low
        return np.stack([keys // n, keys % n], axis=1).astype(self.face_indices.dtype)

    @property
    def n_dual_edges(self) -> int:
        """n'_E of convention 6 (= interior primal edges)."""
        return int(self.dual_edges.shape[0])

    @property
    def euler_characteristic(self) -> int:
        """χ(M') = n'_V − n'_E + n'_F with the counting of convention 6."""
        return self.n_dual_vertices - self.n_dual_edges + self.n_closed_dual_faces

    # ------------------------------------------------------------------ Table 1
    @cached_property
    def valence_classes(self) -> np.ndarray:
        """Table 1 class index (0 yellow … 4 black) of every dual face."""
        return valence_class(self.dual_face_sizes)

    @property
    def class_counts(self) -> dict[str, int]:
        return class_counts(self.dual_face_sizes)

    # ------------------------------------------------------------------ primal faces
    @cached_property
    def primal_faces(self) -> np.ndarray:
        """F recovered from G alone: (n_F, 3) oriented triangles of primal vertex labels.

        A dual vertex f lies in exactly three dual faces, those of the three vertices of
        face f. The orientation follows from the fan order: around vertex v,
        f_l = (v, a_l, a_{l+1}) and the next face f_{l+1} shares the edge (v, a_{l+1}).
        """
        return _faces_from_fans(self)


def dual_mesh(mesh: MeshLike) -> DualMesh:
    """The barycentric dual of ``mesh`` (Sec. 3): B = N_FV P and G from VF in fan order.

    Parameters
    ----------
    mesh : TriMesh or (points, faces)
        The primal mesh M = (P, F); a pair of (nV, 3) points and (nF, 3) faces is
        validated first.

    Returns
    -------
    DualMesh
        ``barycenters`` B (nF, 3), one per face, and one dual face per referenced vertex:
        VF(v) in fan order (PAPER-NOTES conv. 2), open at boundary vertices.

    Examples
    --------
    >>> from mesh_duality.core import dual_mesh, icosahedron
    >>> dual = dual_mesh(icosahedron())
    >>> dual.n_dual_vertices, dual.n_dual_faces, dual.class_counts["cyan"]  # 12 pentagons
    (20, 12, 12)
    """
    mesh = as_mesh(mesh, "dual_mesh")
    vf = mesh.topology.compact_vertex_faces  # (int32 from the compiled pass: one copy below)
    referenced = np.flatnonzero(mesh.vertex_valence > 0)
    counts = mesh.vertex_valence[referenced]
    offsets = np.zeros(referenced.shape[0] + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    # VF rows of unreferenced vertices are empty, so the concatenation is VF.indices itself.
    indices = vf.indices.astype(np.int64)  # (a copy)
    closed = ~mesh.topology.is_boundary_vertex[referenced]
    return DualMesh(
        barycenters=np.array(mesh.face_barycenters, copy=True),
        face_offsets=offsets,
        face_indices=indices,
        face_closed=closed,
        dual_face_vertex=referenced.astype(np.int64),
        n_primal_vertices=mesh.n_vertices,
    )


def _successors(offsets: np.ndarray, closed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Slot of the next element in each dual face (cyclic for closed faces) and a validity mask."""
    n = int(offsets[-1])
    filled = np.flatnonzero(np.diff(offsets) > 0)
    last = offsets[filled + 1] - 1  # the last slot of each non-empty face
    succ = np.arange(1, n + 1, dtype=np.int64)  # the next slot, but after the last one
    succ[last] = offsets[filled]
    ok = np.ones(n, dtype=bool)
    ok[last] = closed[filled]
    return succ, ok


_FAN_ERRORS = {
    2: "a dual vertex appears twice in one dual face: G is not a fan",
    3: "consecutive dual vertices do not share a primal edge: G is not a fan",
}


def _not_in_three_faces(count: np.ndarray, first: int) -> MeshError:
    """The error for dual vertices in other than three dual faces (``count`` of each)."""
    return MeshError(
        f"{int(np.count_nonzero(count != 3))} dual vertices are not in exactly three dual "
        f"faces (first: {first} is in {count[first]}); this is not the dual of a triangle mesh"
    )


def _faces_from_fans(dual: DualMesh) -> np.ndarray:
    """F from G in one linear pass (numba) where available, else vectorized numpy; both
    return the same faces and raise the same errors."""
    n_faces = dual.n_dual_vertices
    compiled = kernels.load("mesh", n_faces)
    if compiled is None:
        return _faces_from_fans_numpy(dual)
    faces, error, where = compiled.faces_from_fans(
        np.asarray(dual.face_offsets, dtype=np.int64),
        np.asarray(dual.face_indices, dtype=np.int64),
        np.asarray(dual.face_closed, dtype=np.bool_),
        np.asarray(dual.dual_face_vertex, dtype=np.int64),
        n_faces,
    )
    if error == 1:
        raise _not_in_three_faces(np.bincount(dual.face_indices, minlength=n_faces), where)
    if error:
        raise MeshError(_FAN_ERRORS[int(error)])
    return faces


def _faces_from_fans_numpy(dual: DualMesh) -> np.ndarray:
    offsets, indices, closed = dual.face_offsets, dual.face_indices, dual.face_closed
    labels, n_faces = dual.dual_face_vertex, dual.n_dual_vertices
    row = np.repeat(np.arange(closed.shape[0]), np.diff(offsets))
    vertex = labels[row]
    count = np.bincount(indices, minlength=n_faces)
    if np.any(count != 3):
        raise _not_in_three_faces(count, int(np.flatnonzero(count != 3)[0]))
    # the three vertices of each face, unordered: group (face, vertex) pairs by face with
    # scipy's O(n) COO -> CSR conversion instead of a sort
    import scipy.sparse as sp  # only this numpy path needs it (~0.3 s to import)

    grouped = sp.csr_matrix(
        (np.ones(indices.shape[0], dtype=np.int8), (indices, vertex)),
        shape=(n_faces, int(labels.max(initial=0)) + 1),
    )
    if grouped.indices.shape[0] != 3 * n_faces:
        raise MeshError(_FAN_ERRORS[2])
    triple = grouped.indices.astype(np.int64).reshape(n_faces, 3)
    succ, succ_ok = _successors(offsets, closed)
    pred = np.empty_like(succ)
    pred[succ] = np.arange(succ.shape[0])
    pred_ok = np.zeros_like(succ_ok)
    pred_ok[succ[succ_ok]] = True

    faces = np.sort(triple, axis=1)
    decided = np.zeros(n_faces, dtype=bool)
    # Around v, the face g after f = (v, a, b) shares the edge (v, b); the face before f
    # shares (v, a). Either neighbour fixes the orientation of f; for a valid G every
    # slot of f gives the same answer, so all slots are scattered at once.
    for use_successor in (True, False):
        ok = succ_ok if use_successor else pred_ok
        other = succ if use_successor else pred
        slots = np.flatnonzero(ok)
        if not use_successor:
            slots = slots[~decided[indices[slots]]]
        f = indices[slots]
        g = indices[other[slots]]
        v = vertex[slots]
        tf = triple[f]
        # the two vertices of f other than v, and which of them also has g in its fan
        is_v = tf == v[:, None]
        rest = tf[~is_v].reshape(-1, 2) if np.all(is_v.sum(axis=1) == 1) else None
        if rest is None:
            raise MeshError("a dual face lists a dual vertex twice: G is not a fan")
        tg = triple[g]
        first_in_g = (tg == rest[:, :1]).any(axis=1)
        second_in_g = (tg == rest[:, 1:]).any(axis=1)
        if np.any(first_in_g == second_in_g):
            raise MeshError("consecutive dual vertices do not share a primal edge: G is not a fan")
        q = np.where(first_in_g, rest[:, 0], rest[:, 1])  # the other end of the shared edge
        r = np.where(first_in_g, rest[:, 1], rest[:, 0])
        faces[f] = np.stack([v, r, q], axis=1) if use_successor else np.stack([v, q, r], axis=1)
        decided[f] = True
    return faces
