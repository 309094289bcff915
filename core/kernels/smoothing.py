"""numba kernels of the smoothing passes (:mod:`core.smoothing.engines`, fast path).

Each kernel is one fused pass over the rows of a sparse operator: it reads a row's
neighbours, forms their weighted average and writes the filtered value, with no
intermediate ``L @ X`` array. One pass of ``f_c(L) = I − c L`` (eq. 7; ``L'`` for eq. 8) is

    dst[i] = src[i] + c · (Σ_j w_ij src[j] − src[i])      if row i has a neighbour,
    dst[i] = src[i]                                        otherwise,

since ``L = I − N`` with ``N`` row-stochastic (rows of isolated elements are zero in L,
see :mod:`core.operators`). Indices are 0-based rows of the operator the caller passes
(the paper's are 1-based). Loaded by :func:`core.kernels.load` on first use.
"""

from __future__ import annotations

import numpy as np

from ._compile import inline as _inline
from ._compile import parallel_jit as _jit
from ._compile import prange


@_inline
def _filter_row(src, dst, i, c, s0, s1, s2, scale, has_neighbour):  # pragma: no cover
    """``dst[i] = src[i] + c · (scale · s − src[i])``, or ``src[i]`` with no neighbour:
    the row update every pass below shares (``s`` the weighted sum of the neighbours)."""
    x0 = src[i, 0]
    x1 = src[i, 1]
    x2 = src[i, 2]
    if has_neighbour:
        dst[i, 0] = x0 + c * (s0 * scale - x0)
        dst[i, 1] = x1 + c * (s1 * scale - x1)
        dst[i, 2] = x2 + c * (s2 * scale - x2)
    else:
        dst[i, 0] = x0
        dst[i, 1] = x1
        dst[i, 2] = x2


@_inline
def _pad3_row(neighbours, weights, src, dst, i, c):  # pragma: no cover - compiled
    """One row of ``I − c L'`` over the (n, 3) neighbour table; ``weights`` None: uniform
    (1/number of neighbours, compiled without the weight loads)."""
    s0 = 0.0
    s1 = 0.0
    s2 = 0.0
    count = 0
    for slot in range(3):
        j = neighbours[i, slot]
        if j >= 0:
            w = 1.0 if weights is None else weights[i, slot]
            s0 += w * src[j, 0]
            s1 += w * src[j, 1]
            s2 += w * src[j, 2]
            count += 1
    scale = (1.0 / count if count > 0 else 0.0) if weights is None else 1.0
    _filter_row(src, dst, i, c, s0, s1, s2, scale, count > 0)


@_jit
def step_pad3_uniform(neighbours, src, dst, c):  # pragma: no cover - compiled
    """One pass of ``I − c L'`` with uniform weights (1/number of neighbours).

    ``neighbours``: (n, 3) int32, ``-1`` where a face has no neighbour across an edge.
    """
    for i in prange(src.shape[0]):
        _pad3_row(neighbours, None, src, dst, i, c)


@_jit
def step_pad3_weighted(neighbours, weights, src, dst, c):  # pragma: no cover - compiled
    """One pass of ``I − c L'`` with stored row-stochastic weights (0 where padded)."""
    for i in prange(src.shape[0]):
        _pad3_row(neighbours, weights, src, dst, i, c)


@_inline
def _csr_row(indptr, indices, data, src, dst, i, c):  # pragma: no cover - compiled
    """One row of ``I − c L`` over CSR rows; ``data`` None: uniform (1/row length,
    compiled without the weight loads)."""
    start = indptr[i]
    stop = indptr[i + 1]
    s0 = 0.0
    s1 = 0.0
    s2 = 0.0
    for e in range(start, stop):
        j = indices[e]
        w = 1.0 if data is None else data[e]
        s0 += w * src[j, 0]
        s1 += w * src[j, 1]
        s2 += w * src[j, 2]
    scale = (1.0 / (stop - start) if stop > start else 0.0) if data is None else 1.0
    _filter_row(src, dst, i, c, s0, s1, s2, scale, stop > start)


@_jit
def step_csr(indptr, indices, data, src, dst, c):  # pragma: no cover - compiled
    """One pass of ``I − c L`` for a row-stochastic CSR average ``N`` (primal N_VV)."""
    for i in prange(src.shape[0]):
        _csr_row(indptr, indices, data, src, dst, i, c)


@_jit
def step_csr_uniform(indptr, indices, src, dst, c):  # pragma: no cover - compiled
    """:func:`step_csr` for uniform weights 1/row length, recomputed instead of loaded
    (a pass reads a third fewer bytes: ~20 % faster at 10⁵ vertices)."""
    for i in prange(src.shape[0]):
        _csr_row(indptr, indices, None, src, dst, i, c)


@_jit
def face_means(corners, src, dst):  # pragma: no cover - compiled
    """``dst = N_FV @ src``: the mean of each face's three corner rows (Sec. 3, B = N_FV P)."""
    n = dst.shape[0]
    third = 1.0 / 3.0
    for i in prange(n):
        a = corners[i, 0]
        b = corners[i, 1]
        c = corners[i, 2]
        dst[i, 0] = third * src[a, 0] + third * src[b, 0] + third * src[c, 0]
        dst[i, 1] = third * src[a, 1] + third * src[b, 1] + third * src[c, 1]
        dst[i, 2] = third * src[a, 2] + third * src[b, 2] + third * src[c, 2]


@_jit
def vertex_means(indptr, indices, src, rows, dst):  # pragma: no cover - compiled
    """``dst[rows[i]] = mean of src[indices[indptr[i]:indptr[i+1]]]`` (N_VF, eq. 8).

    Row ``i`` lists the faces at one vertex; the mean weight 1/m_i is exactly N_VF's.
    Rows with no face are left untouched in ``dst``.
    """
    n = rows.shape[0]
    for i in prange(n):
        start = indptr[i]
        stop = indptr[i + 1]
        if stop > start:
            s0 = 0.0
            s1 = 0.0
            s2 = 0.0
            for e in range(start, stop):
                j = indices[e]
                s0 += src[j, 0]
                s1 += src[j, 1]
                s2 += src[j, 2]
            inv = 1.0 / (stop - start)
            r = rows[i]
            dst[r, 0] = s0 * inv
            dst[r, 1] = s1 * inv
            dst[r, 2] = s2 * inv


@_jit
def combine_states(coefficients, basis, out):  # pragma: no cover - compiled
    """``out = Σ_j coefficients[j] · basis[j]`` over (n, 3) states: a Chebyshev sum of
    :class:`core.smoothing.filter_basis.FilterBasis` (no BLAS: its threads would spin beside the
    views' software rendering)."""
    m = coefficients.shape[0]
    for i in prange(out.shape[0]):
        for c in range(3):
            s = 0.0
            for j in range(m):
                s += coefficients[j] * basis[j, i, c]
            out[i, c] = s


@_inline
def _copy_row(src, i, dst, j):  # pragma: no cover - compiled
    """``dst[j] = src[i]`` for one (3,) row."""
    dst[j, 0] = src[i, 0]
    dst[j, 1] = src[i, 1]
    dst[j, 2] = src[i, 2]


@_jit
def gather_rows(src, index, dst):  # pragma: no cover - compiled
    """``dst[i] = src[index[i]]`` (into the engine's vertex order)."""
    for i in prange(index.shape[0]):
        _copy_row(src, index[i], dst, i)


@_jit
def scatter_rows(src, index, dst):  # pragma: no cover - compiled
    """``dst[index[i]] = src[i]`` (back to the input's vertex order)."""
    for i in prange(index.shape[0]):
        _copy_row(src, i, dst, index[i])


def warm_up(names: tuple[str, ...] | None = None) -> None:
    """Compile (or load from the disk cache) the kernels ``names`` (default: all) on a tiny
    input. Loading one cached kernel costs tens of milliseconds, so an engine loads only
    the ones it runs."""
    neighbours = np.array([[1, -1, -1], [0, -1, -1]], dtype=np.int32)
    weights = np.array([[1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    src = np.zeros((2, 3))
    dst = np.empty((2, 3))
    indptr = np.array([0, 1, 2], dtype=np.int32)
    indices = np.array([1, 0], dtype=np.int32)
    data = np.ones(2)
    corners = np.array([[0, 1, 0], [1, 0, 1]], dtype=np.int32)
    read_only = src.view()
    read_only.flags.writeable = False
    calls = {
        "step_pad3_uniform": lambda: step_pad3_uniform(neighbours, src, dst, 0.5),
        "step_pad3_weighted": lambda: step_pad3_weighted(neighbours, weights, src, dst, 0.5),
        "step_csr": lambda: step_csr(indptr, indices, data, src, dst, 0.5),
        "step_csr_uniform": lambda: step_csr_uniform(indptr, indices, src, dst, 0.5),
        "face_means": lambda: face_means(corners, read_only, dst),
        "gather_rows": lambda: gather_rows(read_only, indices, dst),
        "scatter_rows": lambda: scatter_rows(src, indices, dst),
        "combine_states": lambda: combine_states(np.ones(2), np.zeros((2, 2, 3)), dst),
        "vertex_means": lambda: vertex_means(indptr, indices, src, indices, dst),
    }
    for name in calls if names is None else names:
        calls[name]()
