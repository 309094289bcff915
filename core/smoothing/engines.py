"""The engines behind :mod:`core.smoothing.methods`: one implementation of one domain each.

An engine holds what one method needs on one mesh, built once and cached (on the
:class:`~core.topology.Topology` for uniform weights, which depend on connectivity only; on
the mesh for inverse-distance weights): the primal engines iterate ``X ← X − c L X`` on
the vertices (eq. 7, Taubin), the dual ones ``B ← B − c L' B`` on the barycenters and
average back with N_VF (eq. 8). Two implementations compute the same numbers (to
round-off, checked to 1e-12 in the tests):

* ``numpy``: scipy sparse products with the operators of :mod:`core.operators`;
* ``numba``: fused passes of :mod:`core.kernels.smoothing` over tables permuted once into a
  breadth-first locality order; the uniform dual tables are built straight from the
  relations, without the sparse matrices (at 10⁶ faces those would double the peak memory).

Rows are 0-based (the paper numbers them from 1).
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from types import ModuleType
from typing import TYPE_CHECKING, TypeVar

import numpy as np

from .. import kernels, operators
from ..concurrency import side_by_side
from ..mesh import TriMesh
from ..operators import Weights

if TYPE_CHECKING:  # (the numba dual engine never needs scipy.sparse itself)
    import scipy.sparse as sp


T = TypeVar("T")
ResetRule = tuple[np.ndarray, np.ndarray] | None
"""Rows of the state to put back after every iteration, and their values."""


class _Workspace:
    """Two reusable (rows, 3) buffers for one-shot calls, so a call does not page in fresh
    memory; a caller that finds them in use (another thread) allocates its own."""

    def __init__(self, rows: int) -> None:
        self.rows = rows
        self._lock = threading.Lock()
        self._buffers: tuple[np.ndarray, np.ndarray] | None = None

    @contextmanager
    def borrow(self) -> Iterator[tuple[np.ndarray | None, np.ndarray | None]]:
        if not self._lock.acquire(blocking=False):
            yield None, None
            return
        try:
            if self._buffers is None:
                self._buffers = (np.empty((self.rows, 3)), np.empty((self.rows, 3)))
            yield self._buffers
        finally:
            self._lock.release()


@contextmanager
def no_workspace() -> Iterator[tuple[None, None]]:
    yield None, None


def _index_dtype(limit: int) -> type[np.integer]:
    return np.int32 if limit < np.iinfo(np.int32).max else np.int64


def _cache_owner(mesh: TriMesh, weights: str) -> object:
    """Uniform structures depend on connectivity only (Topology); weighted ones on P."""
    return mesh.topology if weights == "uniform" else mesh


def _store(owner: object) -> dict:
    """What the engines keep on ``owner`` (a mesh's topology) between builds."""
    return owner.__dict__.setdefault("_smoothing_cache", {})


def release(mesh: TriMesh) -> None:
    """Forget the engines cached on ``mesh`` and on its topology (their tables and
    workspaces: ~90 bytes per face for the dual), so that a one-shot caller frees them
    before it writes its result; the next smoothing of the mesh builds them again."""
    for owner in (mesh, mesh.topology):
        store = owner.__dict__.get("_smoothing_cache", {})
        for key in [k for k in store if isinstance(k, tuple) and k[:1] == ("engine",)]:
            del store[key]


def _cached(owner: object, key: tuple, build: Callable[[], T]) -> T:
    store = _store(owner)
    if key not in store:
        store[key] = build()
    return store[key]


def _inverse(order: np.ndarray) -> np.ndarray:
    inverse = np.empty_like(order)
    inverse[order] = np.arange(order.shape[0], dtype=order.dtype)
    return inverse


def _read_only(points: np.ndarray) -> np.ndarray:
    """A C-contiguous float64 read-only view (one compiled kernel signature for inputs)."""
    view = np.ascontiguousarray(points, dtype=np.float64).view()
    view.flags.writeable = False
    return view


class Engine:
    """One implementation of one domain (primal or dual): state in, state out.

    Every engine iterates the same way: one pass per factor ``c`` of ``I − c L`` (or
    ``L'``, :meth:`advance`), the reset rows put back after each iteration (primal only).
    """

    is_dual: bool
    boundary: np.ndarray
    workspace: _Workspace | None = None

    def initial(self, points: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """The state of P (the points, or B = N_FV P for the dual) in the engine's order."""
        raise NotImplementedError

    def advance(
        self, state: np.ndarray, scratch: np.ndarray | None, c: float
    ) -> tuple[np.ndarray, np.ndarray | None]:
        """One pass ``state ← (I − c L) state``; returns the new state and a spare buffer."""
        raise NotImplementedError

    def output(self, state: np.ndarray, points: np.ndarray, fix_boundary: bool) -> np.ndarray:
        """The (nV, 3) points of a state, in the input's vertex order."""
        raise NotImplementedError

    def kept_rows(self, fix_boundary: bool) -> np.ndarray:
        """The vertices whose :meth:`output` rows are the input points, not the state's
        (the dual's unreferenced vertices, and its boundary when fixed); elsewhere
        :meth:`output` is linear in the state."""
        return np.zeros(0, dtype=np.int64)

    def _keep_input_rows(
        self, result: np.ndarray, points: np.ndarray, fix_boundary: bool
    ) -> np.ndarray:
        """``result`` (an (nV, 3) output) with the rows :meth:`kept_rows` set back to the
        input points."""
        kept = self.kept_rows(fix_boundary)
        result[kept] = points[kept]
        return result

    def shed(self) -> None:
        """Free what only :meth:`initial` reads, for an engine used once and not kept (the
        dual's N_FV table: 12 bytes per face); :meth:`initial` then no longer works."""

    def iterate(
        self,
        state: np.ndarray,
        scratch: np.ndarray | None,
        factors: tuple[float, ...],
        n: int,
        reset: ResetRule,
    ) -> tuple[np.ndarray, np.ndarray | None]:
        for _ in range(n):
            for c in factors:
                state, scratch = self.advance(state, scratch, c)
            if reset is not None:
                state[reset[0]] = reset[1]
        return state, scratch


class _SparseProducts(Engine):
    """The numpy/scipy engines' pass: ``X ← X − c (L @ X)``."""

    laplacian: sp.csr_matrix

    def advance(
        self, state: np.ndarray, scratch: np.ndarray | None, c: float
    ) -> tuple[np.ndarray, np.ndarray | None]:
        return state - c * (self.laplacian @ state), scratch


class _PrimalScipy(_SparseProducts):
    """Eq. (7) and Taubin with ``X ← X − c (L @ X)`` on the cached L (numpy/scipy path)."""

    is_dual = False

    workspace = None

    def __init__(self, mesh: TriMesh, weights: Weights) -> None:
        self.laplacian = operators.laplacian(mesh, weights)
        self.boundary = mesh.boundary_vertices

    def initial(self, points: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        return np.array(points, dtype=np.float64, copy=True)

    def output(self, state: np.ndarray, points: np.ndarray, fix_boundary: bool) -> np.ndarray:
        return state.copy()


class _DualScipy(_SparseProducts):
    """Eq. (8): B = N_FV P, B ← B − c (L' @ B), P = N_VF B (numpy/scipy path)."""

    is_dual = True
    workspace = None

    def __init__(self, mesh: TriMesh, weights: Weights) -> None:
        self.average_fv = operators.average_fv(mesh)
        self.average_vf = operators.average_vf(mesh)
        self.laplacian = operators.dual_laplacian(mesh, weights)
        self.boundary = mesh.boundary_vertices
        self.unreferenced = np.flatnonzero(~mesh.topology.is_referenced)

    def initial(self, points: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        return np.asarray(self.average_fv @ points)

    def output(self, state: np.ndarray, points: np.ndarray, fix_boundary: bool) -> np.ndarray:
        return self._keep_input_rows(np.asarray(self.average_vf @ state), points, fix_boundary)

    def kept_rows(self, fix_boundary: bool) -> np.ndarray:
        return _kept_rows(self.unreferenced, self.boundary, fix_boundary)


def _tables() -> ModuleType:
    """The table kernels (only the numba engines call this, so numba is there)."""
    return kernels.require("engines")


def _passes() -> ModuleType:
    """The smoothing passes (likewise)."""
    return kernels.require("smoothing")


def _locality_order(indptr: np.ndarray, indices: np.ndarray) -> np.ndarray:
    """Breadth-first order of a graph (Cuthill–McKee without its degree sort, one linear
    pass): neighbours get nearby rows, so a smoothing pass reads memory almost in order."""
    return _tables().bfs_order(
        np.ascontiguousarray(indptr, dtype=np.int64), np.ascontiguousarray(indices, dtype=np.int64)
    )


def _vertex_order(mesh: TriMesh) -> np.ndarray:
    """Vertices in breadth-first order of VV (the primal engine's row order)."""

    def build() -> np.ndarray:
        return _locality_order(*operators.vertex_neighbours(mesh))

    return _cached(mesh.topology, ("vertex_order",), build)


_FACE_ORDER = ("face_order",)
"""Key of the faces' breadth-first order of FF (:func:`core.kernels.engines.bfs_dual_face_rows`)."""


def _rows_in_order(
    matrix: sp.csr_matrix, order: np.ndarray, column_rank: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """CSR arrays of ``matrix[order]`` with columns renumbered by ``column_rank``, each row
    keeping its entries' order: one linear gather, no sparse indexing."""
    return _tables().rows_in_order(
        matrix.indptr.astype(np.int64, copy=False),
        matrix.indices.astype(np.int64, copy=False),
        matrix.data,
        order.astype(np.int64, copy=False),
        column_rank.astype(np.int64, copy=False),
    )


class _FusedPasses(Engine):
    """The numba engines' pass: one fused kernel (``step``) into the spare buffer, then the
    two buffers swap."""

    def step(self, src: np.ndarray, dst: np.ndarray, c: float) -> None:
        raise NotImplementedError

    def advance(
        self, state: np.ndarray, scratch: np.ndarray | None, c: float
    ) -> tuple[np.ndarray, np.ndarray | None]:
        spare = np.empty_like(state) if scratch is None else scratch
        self.step(state, spare, c)
        return spare, state


class _PrimalNumba(_FusedPasses):
    """Eq. (7) and Taubin with one fused numba pass per factor, vertices in BFS order."""

    is_dual = False

    def __init__(self, mesh: TriMesh, weights: Weights) -> None:
        order = _vertex_order(mesh)
        rank = _inverse(order)
        indptr, indices, data = _rows_in_order(operators.average_vv(mesh, weights), order, rank)
        index = _index_dtype(max(indices.shape[0], mesh.n_vertices) + 1)
        self.indptr = indptr.astype(index)
        self.indices = indices.astype(index)
        # uniform weights (1/row length) are recomputed in the pass instead of loaded
        self.data = None if weights == "uniform" else np.ascontiguousarray(data, dtype=np.float64)
        self.order = order.astype(index)
        self.rank = rank
        self.boundary = self.rank[mesh.boundary_vertices]
        self.workspace = _Workspace(mesh.n_vertices)
        step = "step_csr" if self.data is not None else "step_csr_uniform"
        _passes().warm_up((step, "gather_rows", "scatter_rows"))

    def initial(self, points: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        state = np.empty((self.order.shape[0], 3)) if out is None else out
        _passes().gather_rows(_read_only(points), self.order, state)
        return state

    def step(self, src: np.ndarray, dst: np.ndarray, c: float) -> None:
        if self.data is None:
            _passes().step_csr_uniform(self.indptr, self.indices, src, dst, c)
        else:
            _passes().step_csr(self.indptr, self.indices, self.data, src, dst, c)

    def output(self, state: np.ndarray, points: np.ndarray, fix_boundary: bool) -> np.ndarray:
        result = np.empty_like(state)
        _passes().scatter_rows(state, self.order, result)
        return result


class _DualNumba(_FusedPasses):
    """Eq. (8) with fused numba passes; faces in BFS order of N_FF, vertices by first face.

    The tables are the rows of N_FV, N_FF and N_VF of :mod:`core.operators`, permuted
    once and built from the relations without the sparse matrices: N_FV's three columns,
    N_FF's ≤ 3 neighbours per row (its weights for
    ``"inverse-distance"``; uniform weights 1/#FF(f) are recomputed in the kernel, which
    keeps a pass at ~120 bytes per face) and N_VF's faces per vertex (weights 1/m_i).
    """

    is_dual = True

    def __init__(self, mesh: TriMesh, weights: Weights) -> None:
        index_f = _index_dtype(3 * mesh.n_faces + 1)
        self.uniform = weights == "uniform"
        # the rows of N_FV, N_FF and N_VF permuted, straight from the relations (no sparse
        # matrix is built: at 10^6 faces those would double the peak memory)
        self.corners: np.ndarray | None = np.empty((mesh.n_faces, 3), dtype=index_f)
        self.neighbours = np.empty((mesh.n_faces, 3), dtype=index_f)
        vertex_order = np.empty(mesh.n_vertices, dtype=np.int64)
        self.vf_indptr = np.empty(mesh.n_vertices + 1, dtype=index_f)
        self.vf_indices = np.empty(3 * mesh.n_faces, dtype=index_f)
        face_order, rank = self._face_rows(mesh)
        tables = _tables()
        tables.dual_vertex_rows(self.corners, vertex_order, self.vf_indptr, self.vf_indices)
        self.weights = None
        if not self.uniform:
            ff = _rows_in_order(operators.average_ff(mesh, weights), face_order, rank)
            neighbours, self.weights = _tables().padded3(*ff)
            self.neighbours = neighbours.astype(index_f)
        referenced = np.diff(self.vf_indptr) > 0
        self.vf_rows = vertex_order.astype(index_f)
        self.boundary = mesh.boundary_vertices
        self.unreferenced = vertex_order[~referenced]
        self.workspace = _Workspace(mesh.n_faces)
        step = "step_pad3_uniform" if self.uniform else "step_pad3_weighted"
        _passes().warm_up(("face_means", step, "vertex_means"))

    def _face_rows(self, mesh: TriMesh) -> tuple[np.ndarray, np.ndarray]:
        """Fill the face tables (``corners``, ``neighbours``) in the faces' BFS order;
        returns that order and its inverse. The order comes with the relations when the
        compiled topology pass made them (:attr:`Topology.face_bfs_order`, the same
        traversal), and the rows are then written in two halves at once; else the first
        engine of a mesh finds the order and writes the rows in one pass."""
        tables = _tables()
        faces, face_faces, m = mesh.faces, mesh.topology.compact_face_faces, mesh.n_faces
        store = _store(mesh.topology)
        if _FACE_ORDER not in store and mesh.topology.face_bfs_order is not None:
            store[_FACE_ORDER] = mesh.topology.face_bfs_order  # (the same traversal)
        if _FACE_ORDER not in store:
            # (int32, as the topology pass's order: one signature of the table kernels)
            order, rank = np.empty(m, dtype=np.int32), np.empty(m, dtype=np.int32)
            tables.bfs_dual_face_rows(faces, face_faces, order, rank, self.corners, self.neighbours)
            store[_FACE_ORDER] = order
            return order, rank
        order = store[_FACE_ORDER]
        rank, half = _inverse(order), m // 2
        side_by_side(
            lambda: tables.dual_face_rows(
                faces, face_faces, order, rank, 0, half, self.corners, self.neighbours
            ),
            lambda: tables.dual_face_rows(
                faces, face_faces, order, rank, half, m, self.corners, self.neighbours
            ),
        )
        return order, rank

    def initial(self, points: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        if self.corners is None:
            raise RuntimeError("this engine was used once and shed its N_FV table")
        state = np.empty((self.corners.shape[0], 3)) if out is None else out
        _passes().face_means(self.corners, _read_only(points), state)
        return state

    def shed(self) -> None:
        self.corners = None

    def step(self, src: np.ndarray, dst: np.ndarray, c: float) -> None:
        if self.weights is None:
            _passes().step_pad3_uniform(self.neighbours, src, dst, c)
        else:
            _passes().step_pad3_weighted(self.neighbours, self.weights, src, dst, c)

    def output(self, state: np.ndarray, points: np.ndarray, fix_boundary: bool) -> np.ndarray:
        result = np.empty((points.shape[0], 3))
        _passes().vertex_means(self.vf_indptr, self.vf_indices, state, self.vf_rows, result)
        return self._keep_input_rows(result, points, fix_boundary)

    def kept_rows(self, fix_boundary: bool) -> np.ndarray:
        return _kept_rows(self.unreferenced, self.boundary, fix_boundary)


def _kept_rows(unreferenced: np.ndarray, boundary: np.ndarray, fix_boundary: bool) -> np.ndarray:
    """The dual's output rows that are input points (:meth:`Engine.kept_rows`)."""
    rows = np.concatenate([unreferenced, boundary]) if fix_boundary else unreferenced
    return np.asarray(rows, dtype=np.int64)


_ENGINES = {
    ("primal", "numpy"): _PrimalScipy,
    ("dual", "numpy"): _DualScipy,
    ("primal", "numba"): _PrimalNumba,
    ("dual", "numba"): _DualNumba,
}


def engine(mesh: TriMesh, dual: bool, weights: Weights, backend: str) -> Engine:
    """The cached engine of ``dual`` (eq. 8) or primal smoothing on ``mesh``."""
    domain = "dual" if dual else "primal"
    cls = _ENGINES[(domain, backend)]
    return _cached(
        _cache_owner(mesh, weights),
        ("engine", domain, weights, backend),
        lambda: cls(mesh, weights),
    )
