"""How every numba kernel of :mod:`core.kernels` is compiled and called: the one place
where the decorators are set up. All are cached on disk and release the GIL; :func:`kernel`
gives a kernel exactly one signature (its array arguments are passed as read-only
C-contiguous views, but for the outputs it fills in); :data:`inline` is the decorator of
small helpers, inlined where they are called."""

from __future__ import annotations

import functools

import numba as _nb
import numpy as np

jit = _nb.njit(cache=True, boundscheck=False, nogil=True)
prange = _nb.prange
parallel_jit = _nb.njit(cache=True, boundscheck=False, nogil=True, parallel=True)
"""For a kernel whose ``prange`` loops run over a few disjoint chunks (one per core)."""
inline = _nb.njit(cache=True, boundscheck=False, nogil=True, inline="always")
"""For a small helper of the kernels, inlined into each (numba IR level) where called."""


def read_only(value):
    if not isinstance(value, np.ndarray):
        return value
    view = np.ascontiguousarray(value).view()
    view.flags.writeable = False
    return view


def kernel(function=None, *, writes: int = 0):
    """Compile ``function`` and call it with read-only views of its array arguments, but
    for the last ``writes`` ones, which it fills in (they must be C-contiguous)."""
    if function is None:
        return functools.partial(kernel, writes=writes)
    compiled = jit(function)

    @functools.wraps(function)
    def call(*args):
        split = len(args) - writes
        inputs = [read_only(a) for a in args[:split]]
        for output in args[split:]:
            if not output.flags.c_contiguous or not output.flags.writeable:
                raise ValueError(f"{function.__name__}: outputs must be writable C arrays")
        return compiled(*inputs, *args[split:])

    return call


@jit
def sort3(a, b, c):  # pragma: no cover - compiled
    """Three integers in ascending order (the vertices of a face as a key)."""
    if a > b:
        a, b = b, a
    if b > c:
        b, c = c, b
    if a > b:
        a, b = b, a
    return a, b, c


@inline
def scaled_point(points, v, inv):  # pragma: no cover - compiled
    """Point ``v`` of ``P · inv`` as three scalars (the kernels' geometry on ``P / s``)."""
    return points[v, 0] * inv, points[v, 1] * inv, points[v, 2] * inv


@jit
def counting_sort(keys, n_keys):  # pragma: no cover - compiled
    """Stable counting sort of ``0 .. len(keys) − 1`` by ``keys`` (each in ``0 .. n_keys −
    1``): ``(start, order)`` with ``order[start[k]:start[k + 1]]`` the indices of key ``k``,
    ascending, int32 (half the bytes; callers sort fewer than 2**31 keys). Linear, unlike
    an int64 argsort."""
    start = np.zeros(n_keys + 1, dtype=np.int64)
    for i in range(keys.shape[0]):
        start[keys[i] + 1] += 1
    for k in range(n_keys):
        start[k + 1] += start[k]
    fill = start[:-1].copy()
    order = np.empty(keys.shape[0], dtype=np.int32)
    for i in range(keys.shape[0]):
        k = keys[i]
        order[fill[k]] = i
        fill[k] += 1
    return start, order
