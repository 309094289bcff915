"""numba kernels that build the smoothing engines' tables (:mod:`core.smoothing_engines`):
a breadth-first locality order, rows of an operator gathered in that order, and the uniform
dual engine's tables straight from the relations. Imported by the numba engines only."""

from __future__ import annotations

import numpy as np

from core._kernel_support import kernel as _kernel
from core._kernel_support import sort3


@_kernel
def bfs_order(indptr, indices):  # pragma: no cover - compiled
    """Breadth-first order of a graph given as CSR rows (each component from its smallest
    node): a Cuthill–McKee-like locality order in one linear pass."""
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
                if not seen[j]:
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


@_kernel
def vertices_by_first_face(faces, face_order, n_vertices):  # pragma: no cover - compiled
    """Vertices ordered by the rank of their first face in ``face_order`` (ties by index),
    then the vertices in no face by index: the dual engine's vertex order."""
    order = np.empty(n_vertices, dtype=np.int64)
    seen = np.zeros(n_vertices, dtype=np.bool_)
    out = 0
    for i in range(face_order.shape[0]):
        f = face_order[i]
        a, b, c = sort3(faces[f, 0], faces[f, 1], faces[f, 2])
        for v in (a, b, c):
            if not seen[v]:
                seen[v] = True
                order[out] = v
                out += 1
    for v in range(n_vertices):
        if not seen[v]:
            order[out] = v
            out += 1
    return order


@_kernel(writes=4)
def dual_tables(
    faces,
    face_faces,
    vf_offsets,
    vf_indices,
    face_order,
    vertex_order,
    corners,
    neighbours,
    vf_indptr,
    vf_rows_faces,
):  # pragma: no cover - compiled
    """The uniform dual engine's tables, written into the given arrays (their index dtype):
    N_FV's three vertices of each face in ``face_order`` (ascending), N_FF's neighbours
    renumbered by rank in ``face_order`` (ascending by original index, −1 padded) and
    N_VF's faces of each vertex in ``vertex_order`` (renumbered, ascending by original
    index): the same rows as the sparse operators of :mod:`core.operators`, permuted."""
    m = faces.shape[0]
    rank = np.empty(m, dtype=np.int64)
    for i in range(m):
        rank[face_order[i]] = i
    for i in range(m):
        f = face_order[i]
        a, b, c = sort3(faces[f, 0], faces[f, 1], faces[f, 2])
        corners[i, 0] = a
        corners[i, 1] = b
        corners[i, 2] = c
        x = face_faces[f, 0]
        y = face_faces[f, 1]
        z = face_faces[f, 2]
        big = m  # padding sorts last
        x, y, z = sort3(big if x < 0 else x, big if y < 0 else y, big if z < 0 else z)
        neighbours[i, 0] = rank[x] if x < big else -1
        neighbours[i, 1] = rank[y] if y < big else -1
        neighbours[i, 2] = rank[z] if z < big else -1
    n = vertex_order.shape[0]
    vf_indptr[0] = 0
    for i in range(n):
        v = vertex_order[i]
        start = vf_offsets[v]
        stop = vf_offsets[v + 1]
        out = vf_indptr[i]
        for e in range(start, stop):  # insertion sort by original face index
            f = vf_indices[e]
            j = out + e - start
            while j > out and face_order[vf_rows_faces[j - 1]] > f:
                vf_rows_faces[j] = vf_rows_faces[j - 1]
                j -= 1
            vf_rows_faces[j] = rank[f]
        vf_indptr[i + 1] = out + stop - start


def warm_up() -> None:
    """Compile (or load from the disk cache) every kernel with the callers' argument types."""
    faces = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]], dtype=np.int64)
    offsets = np.array([0, 3, 6, 9, 12], dtype=np.int64)
    fans = np.array([0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3], dtype=np.int64)
    indptr = np.array([0, 1, 2], dtype=np.int64)
    indices = np.array([1, 0], dtype=np.int64)
    order = bfs_order(indptr, indices)
    gathered = rows_in_order(indptr, indices, np.ones(2), order, order)
    padded3(*gathered)
    vertices_by_first_face(faces, np.arange(4, dtype=np.int64), 4)
    corners = np.empty((4, 3), dtype=np.int32)
    neighbours = np.empty((4, 3), dtype=np.int32)
    vf_indptr = np.empty(5, dtype=np.int32)
    vf_faces = np.empty(12, dtype=np.int32)
    order = np.arange(4, dtype=np.int64)
    ff = np.array([[1, 3, 2], [2, 3, 0], [0, 3, 1], [0, 1, 2]], dtype=np.int64)
    dual_tables(faces, ff, offsets, fans, order, order, corners, neighbours, vf_indptr, vf_faces)
