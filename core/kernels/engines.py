"""numba kernels that build the smoothing engines' tables (:mod:`core.smoothing.engines`):
a breadth-first locality order, rows of an operator gathered in that order, and the uniform
dual engine's tables straight from the relations. Imported by the numba engines only."""

from __future__ import annotations

import numpy as np

from ._compile import inline as _inline
from ._compile import kernel as _kernel
from ._compile import sort3


@_kernel
def bfs_order(indptr, indices):  # pragma: no cover - compiled
    """Breadth-first order of a graph given as CSR rows (each component from its smallest
    node): a Cuthill–McKee-like locality order in one linear pass. Negative entries are
    no neighbour, so a padded (n, k) table is its ravel with ``indptr = 0, k, 2k, …``."""
    n = indptr.shape[0] - 1
    order = np.empty(n, dtype=np.int64)
    seen = np.zeros(n, dtype=np.bool_)
    head = 0
    tail = 0
    for root in range(n):
        if seen[root]:
            continue
        seen[root] = True
        order[tail] = root
        tail += 1
        while head < tail:
            node = order[head]
            head += 1
            for e in range(indptr[node], indptr[node + 1]):
                j = indices[e]
                if j >= 0 and not seen[j]:
                    seen[j] = True
                    order[tail] = j
                    tail += 1
    return order


@_kernel
def rows_in_order(indptr, indices, data, order, rank):  # pragma: no cover - compiled
    """CSR arrays of the rows ``order`` of a matrix, columns renumbered by ``rank``
    (``rank[old] = new``), each row keeping its entries' order."""
    n = order.shape[0]
    new_indptr = np.empty(n + 1, dtype=np.int64)
    new_indptr[0] = 0
    for i in range(n):
        r = order[i]
        new_indptr[i + 1] = new_indptr[i] + indptr[r + 1] - indptr[r]
    nnz = new_indptr[n]
    new_indices = np.empty(nnz, dtype=np.int64)
    new_data = np.empty(nnz, dtype=np.float64)
    for i in range(n):
        r = order[i]
        out = new_indptr[i]
        for e in range(indptr[r], indptr[r + 1]):
            new_indices[out] = rank[indices[e]]
            new_data[out] = data[e]
            out += 1
    return new_indptr, new_indices, new_data


@_kernel
def padded3(indptr, indices, data):  # pragma: no cover - compiled
    """CSR rows with at most 3 entries as (n, 3) columns (−1 padded) and weights (0)."""
    n = indptr.shape[0] - 1
    columns = np.full((n, 3), -1, dtype=np.int64)
    weights = np.zeros((n, 3), dtype=np.float64)
    for i in range(n):
        slot = 0
        for e in range(indptr[i], indptr[i + 1]):
            columns[i, slot] = indices[e]
            weights[i, slot] = data[e]
            slot += 1
    return columns, weights


@_inline
def _face_row(faces, face_faces, f, i, rank, corners, neighbours):  # pragma: no cover
    """Row ``i`` of the face tables, for face ``f``: its three vertices ascending, and its
    FF neighbours ascending by original index, as their ranks (−1 padded, last)."""
    a, b, c = sort3(faces[f, 0], faces[f, 1], faces[f, 2])
    corners[i, 0] = a
    corners[i, 1] = b
    corners[i, 2] = c
    big = faces.shape[0]  # padding sorts last
    x = face_faces[f, 0]
    y = face_faces[f, 1]
    z = face_faces[f, 2]
    x, y, z = sort3(big if x < 0 else x, big if y < 0 else y, big if z < 0 else z)
    neighbours[i, 0] = rank[x] if x < big else -1
    neighbours[i, 1] = rank[y] if y < big else -1
    neighbours[i, 2] = rank[z] if z < big else -1


@_kernel(writes=2)
def dual_face_rows(
    faces, face_faces, face_order, rank, start, stop, corners, neighbours
):  # pragma: no cover - compiled
    """Rows ``start .. stop − 1`` of the uniform dual engine's face tables (faces taken in
    ``face_order``, ``rank`` its inverse), written into the given arrays (their index
    dtype): N_FV's three vertices of each face (ascending) and N_FF's neighbours by rank
    (ascending by original index, −1 padded): the rows of :mod:`core.operators`'s sparse
    operators, permuted. Disjoint row ranges can be filled at once."""
    for i in range(start, stop):
        _face_row(faces, face_faces, face_order[i], i, rank, corners, neighbours)


@_kernel(writes=4)
def bfs_dual_face_rows(faces, face_faces, order, rank, corners, neighbours):  # pragma: no cover
    """:func:`bfs_order` of the padded FF table and :func:`dual_face_rows` of all faces in
    that order, in one pass: a face's row is written as it leaves the queue, when every
    neighbour of it has been given its rank (the ones seen before, and the ones it puts in
    the queue). Fills ``order``, its inverse ``rank`` and the two tables."""
    m = faces.shape[0]
    for f in range(m):
        rank[f] = -1
    head = 0
    tail = 0
    for root in range(m):
        if rank[root] >= 0:
            continue
        rank[root] = tail
        order[tail] = root
        tail += 1
        while head < tail:
            f = order[head]
            for k in range(3):
                g = face_faces[f, k]
                if g >= 0 and rank[g] < 0:
                    rank[g] = tail
                    order[tail] = g
                    tail += 1
            _face_row(faces, face_faces, f, head, rank, corners, neighbours)
            head += 1


@_kernel(writes=3)
def dual_vertex_rows(corners, vertex_order, vf_indptr, vf_faces):  # pragma: no cover
    """From the face table ``corners`` (:func:`dual_face_rows`): the vertex order (by the
    rank of their first face, ties by index, then the vertices in no face by index) and
    N_VF's rows in that order (each vertex's faces by rank, a counting scatter), written
    into the given arrays."""
    m = corners.shape[0]
    n = vertex_order.shape[0]
    vertex_rank = np.full(n, -1, dtype=np.int64)
    count = np.zeros(n + 1, dtype=np.int64)
    out = 0
    for i in range(m):
        for k in range(3):
            v = corners[i, k]
            if vertex_rank[v] < 0:
                vertex_rank[v] = out
                vertex_order[out] = v
                out += 1
            count[vertex_rank[v] + 1] += 1
    for v in range(n):
        if vertex_rank[v] < 0:
            vertex_order[out] = v
            out += 1
    vf_indptr[0] = 0
    for r in range(n):
        count[r + 1] += count[r]
        vf_indptr[r + 1] = count[r + 1]
    for i in range(m):
        for k in range(3):
            r = vertex_rank[corners[i, k]]
            vf_faces[count[r]] = i
            count[r] += 1


def warm_up() -> None:
    """Compile (or load from the disk cache) every kernel with the callers' argument types."""
    faces = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]], dtype=np.int64)
    indptr = np.array([0, 1, 2], dtype=np.int64)
    indices = np.array([1, 0], dtype=np.int64)
    order = bfs_order(indptr, indices)
    gathered = rows_in_order(indptr, indices, np.ones(2), order, order)
    padded3(*gathered)
    corners = np.empty((4, 3), dtype=np.int32)
    neighbours = np.empty((4, 3), dtype=np.int32)
    vf_indptr = np.empty(5, dtype=np.int32)
    vf_faces = np.empty(12, dtype=np.int32)
    ff = np.array([[1, 3, 2], [2, 3, 0], [0, 3, 1], [0, 1, 2]], dtype=np.int32)  # the pass's
    face_order = bfs_order(np.arange(0, 13, 3, dtype=np.int64), ff.ravel().astype(np.int64))
    vertex_order = np.empty(4, dtype=np.int64)
    order32 = face_order.astype(np.int32)  # (the topology pass's BFS order and its inverse)
    dual_face_rows(faces, ff, order32, order32, 0, 4, corners, neighbours)
    bfs_dual_face_rows(faces, ff, np.empty(4, np.int32), np.empty(4, np.int32), corners, neighbours)
    dual_vertex_rows(corners, vertex_order, vf_indptr, vf_faces)
