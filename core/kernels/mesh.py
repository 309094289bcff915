"""numba kernels of the one-pass relations (:mod:`core.topology`), the geometry reductions
of :class:`core.TriMesh`, F from G and eq. (4)'s sums; imported on first use.

Each kernel is a linear pass with counting sorts (bucketing by vertex) in place of the
int64 argsorts of the numpy path, and returns exactly what that path returns, so the two
are interchangeable (a test compares them on every mesh of the corpus). Indices are
0-based; half-edge ``h = 3 f + c`` runs from ``faces[f, c]`` to ``faces[f, (c + 1) % 3]``
and is also the corner of face ``f`` at ``faces[f, c]`` (:mod:`core.topology`).

The kernels are serial but for the half-edge pass, whose steps run over two disjoint
chunks with ``prange`` (the largest pass: 0.25 -> 0.16 s at 1.5·10⁶ faces on two cores);
:func:`topology_pass` runs the fan pass beside the duplicate scan, FF and the components
(:func:`core.concurrency.side_by_side`). Every array argument is passed as a read-only
C-contiguous view (:mod:`core.kernels._compile`), so each kernel has exactly one compiled
signature, the one :func:`warm_up` puts in the disk cache at set-up. The smoothing
engines' table kernels are in :mod:`core.kernels.engines`.
"""

from __future__ import annotations

import numpy as np

from ..concurrency import side_by_side
from ._compile import counting_sort, prange, read_only, scaled_point, sort3
from ._compile import inline as _inline
from ._compile import jit as _jit
from ._compile import kernel as _kernel
from ._compile import parallel_jit as _parallel_jit


@_jit
def _true_indices(mask, count):  # pragma: no cover - compiled
    """``np.flatnonzero(mask)``, whose length ``count`` the caller has counted."""
    result = np.empty(count, dtype=np.int64)
    k = 0
    for i in range(mask.shape[0]):
        if mask[i]:
            result[k] = i
            k += 1
    return result


@_jit
def _count_low(faces, first, stop, count):  # pragma: no cover - compiled
    """``count[v + 1]`` += the half-edges of faces ``first .. stop − 1`` whose low vertex
    is ``v`` (recomputed from the faces, read in order, instead of stored)."""
    for f in range(first, stop):
        for c in range(3):
            count[min(faces[f, c], faces[f, (c + 1) % 3]) + 1] += 1


@_jit
def _scatter_half_edges(faces, first, stop, fill, bucket, bucket_high, upward):  # pragma: no cover
    """Put the half-edges of faces ``first .. stop − 1`` in their low vertex's bucket from
    slot ``fill[low]`` on: the half-edge, its high vertex and whether it runs upward."""
    for f in range(first, stop):
        for c in range(3):
            a = faces[f, c]
            b = faces[f, (c + 1) % 3]
            lo = min(a, b)
            slot = fill[lo]
            bucket[slot] = 3 * f + c
            bucket_high[slot] = max(a, b)
            upward[slot] = a < b
            fill[lo] = slot + 1


@_jit
def _sort_buckets(start, first, stop, bucket, bucket_high, upward):  # pragma: no cover
    """Within the buckets of vertices ``first .. stop − 1``, a stable insertion sort by the
    high vertex; returns the number of distinct edges there."""
    n_edges = 0
    for v in range(first, stop):
        s = start[v]
        e = start[v + 1]
        for i in range(s + 1, e):
            h = bucket[i]
            key = bucket_high[i]
            up = upward[i]
            j = i - 1
            while j >= s and bucket_high[j] > key:
                bucket[j + 1] = bucket[j]
                bucket_high[j + 1] = bucket_high[j]
                upward[j + 1] = upward[j]
                j -= 1
            bucket[j + 1] = h
            bucket_high[j + 1] = key
            upward[j + 1] = up
        for i in range(s, e):
            if i == s or bucket_high[i] != bucket_high[i - 1]:
                n_edges += 1
    return n_edges


@_jit
def _sweep_edges(start, first, stop, e, slots, out):  # pragma: no cover - compiled
    """Number the edges of vertices ``first .. stop − 1`` from ``e`` on: every run of equal
    (low, high) in the sorted buckets is an edge; a run of two is a twin pair when its
    half-edges run in opposite directions, else misoriented. Returns how many were.

    ``slots``: the sorted buckets (half-edge, high vertex, upward); ``out``: the arrays
    written (edge_of, edge_starts, edges, counts, twin, misoriented)."""
    bucket, bucket_high, upward = slots
    edge_of, edge_starts, edges, counts, twin, misoriented = out
    n_bad = 0
    for v in range(first, stop):
        i = start[v]
        end = start[v + 1]
        while i < end:
            high = bucket_high[i]
            j = i + 1
            while j < end and bucket_high[j] == high:
                j += 1
            edge_starts[e] = i
            edges[e, 0] = v
            edges[e, 1] = high
            counts[e] = j - i
            for k in range(i, j):
                edge_of[bucket[k]] = e
            if j - i == 2:
                if upward[i] != upward[i + 1]:
                    twin[bucket[i]] = bucket[i + 1]
                    twin[bucket[i + 1]] = bucket[i]
                else:
                    misoriented[e] = True
                    n_bad += 1
            e += 1
            i = j
    return n_bad


@_parallel_jit
def _half_edge_pass(faces, n_vertices):  # pragma: no cover - compiled
    """Group the ``3 m`` half-edges into undirected edges (lexicographic), with twins.

    Returns ``edges (nE, 2)``, ``edge_of (3m,)``, ``edge_counts (nE,)``, ``twin (3m,)``,
    ``misoriented (k,)`` (edges with two half-edges pointing the same way),
    ``sorted_half_edges (3m,)`` (half-edges ordered by edge, then by index) and
    ``edge_starts (nE + 1,)``: the fields of :class:`core.topology.HalfEdges`.

    A counting sort by low vertex, then an insertion sort by high vertex in each bucket.
    Each step runs over two disjoint chunks at once (faces split in two, then vertices
    split where half the half-edges are), and the chunks of the first face half fill the
    front of every bucket, so the result is the serial one, whatever the thread count.
    """
    m = faces.shape[0]
    n_half = 3 * m
    faces_at = np.array([0, m // 2, m], dtype=np.int64)
    count = np.zeros((2, n_vertices + 1), dtype=np.int64)
    for t in prange(2):
        _count_low(faces, faces_at[t], faces_at[t + 1], count[t])
    start = np.zeros(n_vertices + 1, dtype=np.int64)
    fill = np.empty((2, n_vertices), dtype=np.int64)
    for v in range(n_vertices):
        start[v + 1] = start[v] + count[0, v + 1] + count[1, v + 1]
        fill[0, v] = start[v]
        fill[1, v] = start[v] + count[0, v + 1]
    # each slot: the half-edge, its high vertex and whether it runs upward; every index
    # array is int32 (half the bytes: callers pass fewer than 2**31 half-edges)
    bucket = np.empty(n_half, dtype=np.int32)
    bucket_high = np.empty(n_half, dtype=np.int32)
    upward = np.empty(n_half, dtype=np.bool_)
    for t in prange(2):
        _scatter_half_edges(
            faces, faces_at[t], faces_at[t + 1], fill[t], bucket, bucket_high, upward
        )
    vertices_at = np.array([0, np.searchsorted(start, n_half // 2), n_vertices], dtype=np.int64)
    edges_in = np.zeros(2, dtype=np.int64)
    for t in prange(2):
        edges_in[t] = _sort_buckets(
            start, vertices_at[t], vertices_at[t + 1], bucket, bucket_high, upward
        )
    n_edges = edges_in[0] + edges_in[1]
    first_edge = np.array([0, edges_in[0]], dtype=np.int64)
    edge_of = np.empty(n_half, dtype=np.int32)
    edge_starts = np.empty(n_edges + 1, dtype=np.int32)
    edges = np.empty((n_edges, 2), dtype=np.int32)
    edge_counts = np.empty(n_edges, dtype=np.int32)
    twin = np.full(n_half, -1, dtype=np.int32)
    is_misoriented = np.zeros(n_edges, dtype=np.bool_)
    bad_in = np.zeros(2, dtype=np.int64)
    slots = (bucket, bucket_high, upward)
    out = (edge_of, edge_starts, edges, edge_counts, twin, is_misoriented)
    for t in prange(2):
        bad_in[t] = _sweep_edges(
            start, vertices_at[t], vertices_at[t + 1], first_edge[t], slots, out
        )
    edge_starts[n_edges] = n_half
    misoriented = _true_indices(is_misoriented, bad_in[0] + bad_in[1])
    return edges, edge_of, edge_counts, twin, misoriented, bucket, edge_starts


@_jit
def _walk(c, twin, visited, fan_faces, fan_corners, out):  # pragma: no cover - compiled
    """Append the fan from corner ``c`` to ``fan_faces[out:]``, ``fan_corners[out:]``;
    return the new end. The corner after ``c`` is the twin of the half-edge arriving at
    ``c``'s vertex in ``c``'s face (the previous half-edge of that face)."""
    while c >= 0 and not visited[c]:
        visited[c] = True
        f = c // 3
        k = c - 3 * f
        fan_faces[out] = f
        fan_corners[out] = k
        out += 1
        c = twin[3 * f + (k + 2) % 3]
    return out


@_jit
def _fan_pass(faces, twin, n_vertices):  # pragma: no cover - compiled
    """Corners grouped by vertex in fan order (convention 2), as their faces and their
    corner 0..2 in each face, the fans per vertex and the valence (faces per vertex).

    Around vertex ``v`` the corner after corner ``c`` (face ``(v, a_l, a_{l+1})``) is the
    twin of the half-edge arriving at ``v`` in that face: the corner of ``v`` in
    ``(v, a_{l+1}, a_{l+2})``. So a corner has a predecessor iff its own half-edge has a
    twin (the predecessor is the corner after that twin). A boundary vertex's fan starts
    at the corner with no predecessor; an internal vertex's at its corner of smallest
    index (its face of smallest index). A vertex is manifold iff its corners form one
    chain or one cycle; ``fans`` counts chains plus cycles, as the numpy path does.
    """
    n_half = 3 * faces.shape[0]
    start, corners = counting_sort(faces.ravel(), n_vertices)
    fan_faces = np.empty(n_half, dtype=np.int32)
    fan_corners = np.empty(n_half, dtype=np.int8)
    fans = np.zeros(n_vertices, dtype=np.int32)
    valence = np.empty(n_vertices, dtype=np.int32)
    visited = np.zeros(n_half, dtype=np.bool_)
    for v in range(n_vertices):
        valence[v] = start[v + 1] - start[v]
        s = start[v]
        e = start[v + 1]
        out = s
        # chains first (each starts at a corner without predecessor), then cycles
        for i in range(s, e):
            if twin[corners[i]] < 0:
                fans[v] += 1
                out = _walk(corners[i], twin, visited, fan_faces, fan_corners, out)
        for i in range(s, e):
            if not visited[corners[i]]:
                fans[v] += 1
                out = _walk(corners[i], twin, visited, fan_faces, fan_corners, out)
    return fan_faces, fan_corners, fans, valence


@_jit
def _duplicate_faces(faces, n_vertices):  # pragma: no cover - compiled
    """Faces that repeat an earlier face (the same three vertices in any order), ascending."""
    m = faces.shape[0]
    sorted_faces = np.empty((m, 3), dtype=np.int32)
    for f in range(m):
        a, b, c = sort3(faces[f, 0], faces[f, 1], faces[f, 2])
        sorted_faces[f, 0] = a
        sorted_faces[f, 1] = b
        sorted_faces[f, 2] = c
    start, bucket = counting_sort(sorted_faces[:, 0].copy(), n_vertices)
    is_dup = np.zeros(m, dtype=np.bool_)
    n_dup = 0
    for v in range(n_vertices):
        for i in range(start[v] + 1, start[v + 1]):
            f = bucket[i]
            for j in range(start[v], i):  # earlier faces of the bucket have smaller indices
                g = bucket[j]
                if sorted_faces[g, 1] == sorted_faces[f, 1] and (
                    sorted_faces[g, 2] == sorted_faces[f, 2]
                ):
                    is_dup[f] = True
                    n_dup += 1
                    break
    return _true_indices(is_dup, n_dup)


@_jit
def _face_components(face_faces):  # pragma: no cover - compiled
    """Edge-connected components of faces, numbered by their smallest face (as scipy does),
    and the faces in breadth-first order: each component from its smallest face, a face's
    neighbours in FF's column order. That is the traversal of the dual smoothing engine's
    own BFS (:func:`core.kernels.engines.bfs_dual_face_rows`), so the engine keeps its rows
    in this order (:attr:`core.topology.Topology.face_bfs_order`)."""
    m = face_faces.shape[0]
    labels = np.full(m, -1, dtype=np.int32)
    order = np.empty(m, dtype=np.int32)
    head = 0
    tail = 0
    n = 0
    for root in range(m):
        if labels[root] >= 0:
            continue
        labels[root] = n
        order[tail] = root
        tail += 1
        while head < tail:
            f = order[head]
            head += 1
            for c in range(3):
                g = face_faces[f, c]
                if g >= 0 and labels[g] < 0:
                    labels[g] = n
                    order[tail] = g
                    tail += 1
        n += 1
    return labels, order


@_jit
def _face_faces_and_components(twin):  # pragma: no cover - compiled
    """FF from the twins (the face across each half-edge, −1 where it has none), the
    edge-connected components of faces through them and the faces' breadth-first order."""
    m = twin.shape[0] // 3
    face_faces = np.empty((m, 3), dtype=np.int32)
    for h in range(3 * m):
        t = twin[h]
        face_faces[h // 3, h % 3] = t // 3 if t >= 0 else -1
    labels, order = _face_components(face_faces)
    return face_faces, labels, order


def topology_pass(faces, n_vertices):
    """Everything :class:`core.topology.Topology` derives from the faces alone: the
    half-edge fields, the corners in fan order (as their faces and their corner 0..2 in
    each face), fans and valence per vertex, the duplicate faces, FF, the face
    components (through consistently oriented interior edges) and the faces'
    breadth-first order through FF.

    Four compiled passes, two at a time where two cores are there: the duplicate scan
    beside the half-edge pass, then FF with the components beside the fan pass (0.60 ->
    0.45 s at 1.5·10⁶ faces)."""
    faces = read_only(faces)
    n_vertices = int(n_vertices)
    half = _half_edge_pass(faces, n_vertices)  # (on two cores itself)
    twin = half[3]
    fan, (duplicates, face_faces) = side_by_side(
        lambda: _fan_pass(faces, twin, n_vertices),
        lambda: (_duplicate_faces(faces, n_vertices), _face_faces_and_components(twin)),
    )
    return (*half, *fan, duplicates, *face_faces)


@_kernel
def face_cross(points, faces, scale, with_cross):  # pragma: no cover - compiled
    """``(p_j − p_i) × (p_k − p_i)`` of every face on ``P / scale`` (an empty array unless
    ``with_cross``), and half its length."""
    m = faces.shape[0]
    cross = np.empty((m if with_cross else 0, 3), dtype=np.float64)
    area = np.empty(m, dtype=np.float64)
    inv = 1.0 / scale
    for f in range(m):
        ix, iy, iz = scaled_point(points, faces[f, 0], inv)
        jx, jy, jz = scaled_point(points, faces[f, 1], inv)
        kx, ky, kz = scaled_point(points, faces[f, 2], inv)
        ux, uy, uz = jx - ix, jy - iy, jz - iz
        vx, vy, vz = kx - ix, ky - iy, kz - iz
        cx = uy * vz - uz * vy
        cy = uz * vx - ux * vz
        cz = ux * vy - uy * vx
        if with_cross:
            cross[f, 0] = cx
            cross[f, 1] = cy
            cross[f, 2] = cz
        area[f] = 0.5 * np.sqrt(cx * cx + cy * cy + cz * cz)
    return cross, area


@_inline
def _triple_product(points, faces, f, inv):  # pragma: no cover - compiled
    """``p_a · (p_b × p_c)`` of face ``f`` on ``P · inv``."""
    ax, ay, az = scaled_point(points, faces[f, 0], inv)
    bx, by, bz = scaled_point(points, faces[f, 1], inv)
    cx, cy, cz = scaled_point(points, faces[f, 2], inv)
    return ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) + az * (bx * cy - by * cx)


@_inline
def _neumaier_add(total, compensation, term):  # pragma: no cover - compiled
    """``(total + term, compensation)`` of Neumaier's compensated sum."""
    t = total + term
    if abs(total) >= abs(term):
        compensation += (total - t) + term
    else:
        compensation += (term - t) + total
    return t, compensation


@_kernel
def signed_volume6(points, faces, scale):  # pragma: no cover - compiled
    """``Σ_f p_a · (p_b × p_c)`` on ``P / scale`` (six times the signed volume), summed
    with Neumaier's compensation so the result does not depend on the face count."""
    inv = 1.0 / scale
    total = 0.0
    compensation = 0.0
    for f in range(faces.shape[0]):
        term = _triple_product(points, faces, f, inv)
        total, compensation = _neumaier_add(total, compensation, term)
    return total + compensation


@_kernel
def component_volumes6(points, faces, scale, labels, n_labels):  # pragma: no cover - compiled
    """:func:`signed_volume6` over the faces of each label (six times each component's
    signed volume), with Neumaier's compensation per label."""
    inv = 1.0 / scale
    total = np.zeros(n_labels)
    compensation = np.zeros(n_labels)
    for f in range(faces.shape[0]):
        k = labels[f]
        term = _triple_product(points, faces, f, inv)
        total[k], compensation[k] = _neumaier_add(total[k], compensation[k], term)
    return total + compensation


@_kernel
def faces_from_fans(offsets, indices, closed, labels, n_faces):  # pragma: no cover - compiled
    """F from G (:attr:`core.dual.DualMesh.primal_faces`): the three dual faces holding dual
    vertex ``f`` are those of the three vertices of face ``f``; around vertex ``v`` the
    face after ``f = (v, r, q)`` shares the edge ``(v, q)``, the face before it ``(v, r)``.

    Returns ``(faces, error, where)``: ``error`` 0 on success; 1 a dual vertex is not in
    exactly three dual faces (``where`` = that vertex); 2 a dual face lists a dual vertex
    twice; 3 consecutive dual vertices share no primal edge. Each face is oriented by the
    last slot (in G's order) that decides it, successors before predecessors, as the numpy
    path does.
    """
    n_rows = closed.shape[0]
    count = np.zeros(n_faces, dtype=np.int64)
    triple = np.full((n_faces, 3), -1, dtype=np.int64)
    for r in range(n_rows):
        v = labels[r]
        for s in range(offsets[r], offsets[r + 1]):
            f = indices[s]
            c = count[f]
            if c < 3:
                triple[f, c] = v
            count[f] = c + 1
    faces = np.zeros((n_faces, 3), dtype=np.int64)
    for f in range(n_faces):
        if count[f] != 3:
            return faces, 1, f
        # sorted, as the numpy path's fallback for faces no slot decides
        a = triple[f, 0]
        b = triple[f, 1]
        c = triple[f, 2]
        if a == b or b == c or a == c:
            return faces, 2, f
        a, b, c = sort3(a, b, c)
        faces[f, 0] = a
        faces[f, 1] = b
        faces[f, 2] = c
    decided = np.zeros(n_faces, dtype=np.bool_)
    for use_successor in (True, False):
        for r in range(n_rows):
            v = labels[r]
            start = offsets[r]
            stop = offsets[r + 1]
            for s in range(start, stop):
                if use_successor:
                    if s + 1 < stop:
                        o = s + 1
                    elif closed[r]:
                        o = start
                    else:
                        continue
                else:
                    if s > start:
                        o = s - 1
                    elif closed[r]:
                        o = stop - 1
                    else:
                        continue
                f = indices[s]
                if not use_successor and decided[f]:
                    continue
                g = indices[o]
                # the two vertices of f other than v
                x = -1
                y = -1
                for i in range(3):
                    t = triple[f, i]
                    if t != v:
                        if x < 0:
                            x = t
                        else:
                            y = t
                in_x = triple[g, 0] == x or triple[g, 1] == x or triple[g, 2] == x
                in_y = triple[g, 0] == y or triple[g, 1] == y or triple[g, 2] == y
                if in_x == in_y:
                    return faces, 3, f
                q = x if in_x else y  # the other end of the edge f shares with g
                other = y if in_x else x
                faces[f, 0] = v
                if use_successor:
                    faces[f, 1] = other
                    faces[f, 2] = q
                else:
                    faces[f, 1] = q
                    faces[f, 2] = other
                decided[f] = True
    return faces, 0, -1


@_inline
def _fan_sum(vf_indices, first, k, rotation, barycenters):  # pragma: no cover - compiled
    """Σ_s (−1)^s b_{fan[(s + rotation) % k]} over the k slots of one fan starting at
    ``first`` in ``vf_indices``, as three scalars summed slot after slot from 0.0."""
    s0 = 0.0
    s1 = 0.0
    s2 = 0.0
    for s in range(k):
        f = vf_indices[first + (s + rotation) % k]
        if s % 2 == 0:
            s0 += barycenters[f, 0]
            s1 += barycenters[f, 1]
            s2 += barycenters[f, 2]
        else:
            s0 -= barycenters[f, 0]
            s1 -= barycenters[f, 1]
            s2 -= barycenters[f, 2]
    return s0, s1, s2


@_kernel
def alternating_sums(vf_offsets, vf_indices, barycenters, start):  # pragma: no cover
    """Σ_s (−1)^s b_{fan[(s + start) % k]} at every vertex (:func:`core.theorem.
    alternating_sums`), summed slot after slot from 0.0 as ``np.bincount`` does there, so
    the sums are the numpy path's to the bit, without its (3m, 3) terms."""
    n = vf_offsets.shape[0] - 1
    out = np.zeros((n, 3), dtype=np.float64)
    for v in range(n):
        first = vf_offsets[v]
        k = vf_offsets[v + 1] - first
        out[v, 0], out[v, 1], out[v, 2] = _fan_sum(vf_indices, first, k, start, barycenters)
    return out


@_kernel
def rotated_alternating_sums(
    vf_offsets, vf_indices, vv_offsets, vv_indices, barycenters, v, w
):  # pragma: no cover - compiled
    """α = Σ_{i=1}^{k} (−1)^{i+1} b_i over VF(v) started at w (convention 3), per pair.

    The fan of ``v[p]`` is rotated so that its first face is ``(v, w, ·)``: the slot of
    ``w`` in VV(v) (VV rows of internal vertices align with VF slots) is slot 0, with sign +.
    """
    n = v.shape[0]
    out = np.zeros((n, 3), dtype=np.float64)
    for p in range(n):
        a = v[p]
        start = vf_offsets[a]
        k = vf_offsets[a + 1] - start
        ring = vv_offsets[a]
        first = 0
        for s in range(k):
            if vv_indices[ring + s] == w[p]:
                first = s
        out[p, 0], out[p, 1], out[p, 2] = _fan_sum(vf_indices, start, k, first, barycenters)
    return out


@_kernel
def vertex_ring(faces, fan_faces, fan_corners, vf_offsets, is_boundary):  # pragma: no cover
    """VV in fan order (:attr:`core.topology.Topology.vertex_vertices`): for the slot of
    face ``f_l = (v, a_l, a_{l+1})`` the vertex ``a_l`` after ``v``, and for a boundary
    vertex also ``a_{k+1}``, the vertex before ``v`` in its last face."""
    n = vf_offsets.shape[0] - 1
    offsets = np.empty(n + 1, dtype=np.int64)
    offsets[0] = 0
    for v in range(n):
        k = vf_offsets[v + 1] - vf_offsets[v]
        extra = 1 if (is_boundary[v] and k > 0) else 0
        offsets[v + 1] = offsets[v] + k + extra
    indices = np.empty(offsets[n], dtype=np.int64)
    for v in range(n):
        out = offsets[v]
        start = vf_offsets[v]
        stop = vf_offsets[v + 1]
        for s in range(start, stop):
            indices[out] = faces[fan_faces[s], (fan_corners[s] + 1) % 3]
            out += 1
        if is_boundary[v] and stop > start:
            last = stop - 1
            indices[out] = faces[fan_faces[last], (fan_corners[last] + 2) % 3]
    return offsets, indices


def warm_up() -> None:
    """Compile (or load from the disk cache) every kernel, with the argument types the
    callers pass (int64 indices, float64 coordinates, Python int and float scalars)."""
    faces = np.array([[0, 1, 2], [0, 2, 3], [0, 3, 1], [1, 3, 2]], dtype=np.int64)
    points = np.eye(4, 3)
    face_cross(points, faces, 1.0, True)
    signed_volume6(points, faces, 1.0)
    offsets = np.array([0, 3, 6, 9, 12], dtype=np.int64)
    fans = np.array([0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3], dtype=np.int64)
    labels = np.arange(4, dtype=np.int64)
    faces_from_fans(offsets, fans, np.ones(4, dtype=np.bool_), labels, 4)
    pair = np.zeros(1, dtype=np.int64)
    rotated_alternating_sums(offsets, fans, offsets, fans, points, pair, pair)
    alternating_sums(offsets, fans.astype(np.int32), points, 0)  # (the pass's int32 fans)
    one = topology_pass(faces, 4)
    vf_offsets = np.arange(0, 13, 3, dtype=np.int64)
    vertex_ring(faces, one[7], one[8], vf_offsets, np.zeros(4, dtype=np.bool_))
    from . import engines as _engine_kernels

    _engine_kernels.warm_up()
