"""Two calls at once where two cores are there: :func:`side_by_side`.

The numba kernels release the GIL (``nogil``), and so do numpy's large copies and file
writes, so two such calls on two threads overlap; everything else runs as it would in
sequence.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import TypeVar

A = TypeVar("A")
B = TypeVar("B")

__all__ = ["TWO_CORES", "side_by_side"]


def _two_cores() -> bool:
    try:
        return len(os.sched_getaffinity(0)) > 1
    except AttributeError:  # pragma: no cover - not on Linux
        return (os.cpu_count() or 1) > 1


TWO_CORES = _two_cores()
"""Whether this process may run on two cores or more (then :func:`side_by_side` runs its
two calls at once)."""


def side_by_side(first: Callable[[], A], second: Callable[[], B]) -> tuple[A, B]:
    """``(first(), second())``, ``second`` on a second thread while ``first`` runs when two
    cores are there, else one after the other. An exception of either is raised (the
    first's when both fail), after both have finished."""
    if not TWO_CORES:
        return first(), second()
    with ThreadPoolExecutor(max_workers=1) as pool:
        other = pool.submit(second)
        try:
            mine = first()
        finally:
            theirs = other.exception()  # waits: nothing runs on after this call
        if theirs is not None:
            raise theirs
        return mine, other.result()
