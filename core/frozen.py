"""Read-only caches: what a mesh caches cannot be changed by whoever reads it.

Relations and operators are built once and shared (by every mesh made with
``with_points``, by the dual, by the smoothing engines), so a caller who writes into one —
``mesh.edges[0] = 7`` or ``laplacian(mesh).data[:] = 0`` — would silently change the answer
of every later computation. :func:`freeze` makes the arrays of a cached value read-only (numpy
then raises ``ValueError: assignment destination is read-only``), and
:class:`frozen_cached_property` is :func:`functools.cached_property` that freezes the value
it caches. Results handed to users are fresh arrays and stay writable.
"""

from __future__ import annotations

import dataclasses
from functools import cached_property
from typing import Any, TypeVar

import numpy as np

T = TypeVar("T")

_SPARSE_ARRAYS = ("data", "indices", "indptr", "offsets", "row", "col")


def freeze(value: T) -> T:
    """Make every numpy array held by ``value`` read-only, in place; return ``value``.

    Handles arrays, scipy sparse matrices (their ``data``/``indices``/``indptr``, or
    ``row``/``col`` for COO, ``data``/``offsets`` for DIA), dataclasses of arrays and
    tuples/lists of those. Anything else is returned unchanged.
    """
    if isinstance(value, np.ndarray):
        value.flags.writeable = False
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        for field in dataclasses.fields(value):
            freeze(getattr(value, field.name))
    elif isinstance(value, tuple | list):
        for item in value:
            freeze(item)
    elif hasattr(value, "nnz") and hasattr(value, "tocsr"):  # scipy.sparse, not imported
        for name in _SPARSE_ARRAYS:
            array = getattr(value, name, None)
            if isinstance(array, np.ndarray):
                array.flags.writeable = False
    return value


class frozen_cached_property(cached_property[T]):
    """:func:`functools.cached_property` whose cached value is :func:`freeze`-d first."""

    def __get__(self, instance: Any, owner: type | None = None) -> Any:
        if instance is None:
            return self
        cache = instance.__dict__
        name = self.attrname
        if name is None:  # pragma: no cover (set by __set_name__ in every class body)
            raise TypeError("frozen_cached_property needs __set_name__")
        if name in cache:
            return cache[name]
        value = freeze(self.func(instance))
        cache[name] = value
        return value
