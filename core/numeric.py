"""Scale-safe Euclidean norms: lengths whose squares neither underflow nor overflow.

``np.linalg.norm`` sums squares, so a vector below ~1e-154 gets the norm 0 and one above
~1e154 the norm inf. A validated mesh has coordinates ``|x| <= core.mesh.MAX_COORDINATE``
(1e150), so its squared lengths cannot overflow, but a mesh at 1e-300 underflows everywhere
(every face zero-area, every residual 0). The helpers here compute the plain norm first
and, only when its result falls outside ``[SAFE_MIN, SAFE_MAX]`` (0, inf, or a magnitude
where squares lose digits), recompute it on the values divided by a power of two, which is
exact. For ordinary data they cost one reduction more than ``np.linalg.norm`` and give
bit-identical results.
"""

from __future__ import annotations

import math

import numpy as np

SAFE_MIN = 2.0**-100
"""Below this magnitude a norm is recomputed on rescaled values (squares would underflow)."""
SAFE_MAX = 2.0**100
"""Above this magnitude a norm is recomputed on rescaled values (squares would overflow)."""


def column_bounds(rows: object) -> tuple[np.ndarray, np.ndarray]:
    """Per-column minimum and maximum of an ``(n, k)`` array with ``n > 0`` (a NaN in a
    column gives NaN for it, as ``rows.min(axis=0)`` does).

    One strided reduction per column: for points (``k = 3``) that is ~8× faster than
    ``rows.min(axis=0)``, whose inner loop runs over the three columns of each row.

    >>> column_bounds(np.array([[0.0, 5.0, -1.0], [2.0, 3.0, 4.0]]))
    (array([ 0.,  3., -1.]), array([2., 5., 4.]))
    """
    a = np.asarray(rows)
    columns = [a[:, j] for j in range(a.shape[1])]
    return np.array([c.min() for c in columns]), np.array([c.max() for c in columns])


def power_of_two_scale(values: object) -> float:
    """A power of two ``s`` to divide ``values`` by so that their squares are safe.

    ``1.0`` when the largest magnitude ``m`` lies in ``[SAFE_MIN, SAFE_MAX]`` (or is 0, or
    not finite, or there are no values); otherwise ``2**e`` with ``m / s`` in ``[0.5, 1)``.
    Dividing by ``s`` is exact (no rounding) for every value that stays normal.
    """
    a = np.asarray(values, dtype=np.float64)
    if a.size == 0:
        return 1.0
    m = float(max(a.max(), -a.min()))
    if not math.isfinite(m) or m == 0.0 or SAFE_MIN <= m <= SAFE_MAX:
        return 1.0
    return math.ldexp(1.0, math.frexp(m)[1])


_ROWS = 1 << 16
"""Rows :func:`row_norms` squares at a time."""


def row_norms(vectors: object) -> np.ndarray:
    """``‖v_i‖₂`` of every row of an ``(n, k)`` array, without underflow or overflow."""
    a = np.asarray(vectors, dtype=np.float64)
    with np.errstate(over="ignore", under="ignore"):
        if a.ndim != 2:
            d = np.linalg.norm(a, axis=1)
        else:  # in blocks: numpy's norm squares its whole argument first (a copy)
            d = np.empty(a.shape[0])
            for start in range(0, a.shape[0], _ROWS):
                d[start : start + _ROWS] = np.linalg.norm(a[start : start + _ROWS], axis=1)
    if d.size == 0:
        return d
    if SAFE_MIN <= d.max() <= SAFE_MAX:  # NaN fails both tests and is returned below
        return d
    s = power_of_two_scale(a)
    if s == 1.0:
        return d
    with np.errstate(over="ignore", under="ignore"):
        return np.linalg.norm(a / s, axis=1) * s


def norm(values: object) -> float:
    """The 2-norm of all entries (Frobenius for a matrix), without underflow or overflow."""
    a = np.asarray(values, dtype=np.float64).ravel()
    with np.errstate(over="ignore", under="ignore"):
        n = float(np.linalg.norm(a))
    if a.size == 0 or SAFE_MIN <= n <= SAFE_MAX:
        return n
    s = power_of_two_scale(a)
    if s == 1.0:
        return n
    with np.errstate(over="ignore", under="ignore"):
        return float(np.linalg.norm(a / s)) * s


def rms(values: object) -> float:
    """``sqrt(mean(x²))`` of all entries (0 for none), without underflow or overflow."""
    a = np.asarray(values, dtype=np.float64).ravel()
    if a.size == 0:
        return 0.0
    with np.errstate(over="ignore", under="ignore"):
        r = float(np.sqrt(np.mean(a * a)))
    if SAFE_MIN <= r <= SAFE_MAX:
        return r
    s = power_of_two_scale(a)
    if s == 1.0:
        return r
    b = a / s
    return float(np.sqrt(np.mean(b * b))) * s


def unique(values: object) -> np.ndarray:
    """The sorted distinct values of a 1-D array, like ``np.unique(values)``.

    By sorting: numpy 2.4's plain ``np.unique`` takes a hash-table path that is ~20× slower
    on millions of distinct integers (5.2 s against 0.25 s for 3.75·10⁶ int64 here)."""
    a = np.sort(np.asarray(values).ravel())
    if a.size == 0:
        return a
    keep = np.empty(a.shape[0], dtype=bool)
    keep[0] = True
    np.not_equal(a[1:], a[:-1], out=keep[1:])
    return a[keep]
