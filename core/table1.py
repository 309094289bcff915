"""Table 1 of the paper: colour classes of dual faces by their number of vertices ``k``.

``k`` is the number of vertices of the dual face of a primal vertex, which is the number
of faces incident to that vertex (PAPER-NOTES convention 5; for a boundary vertex, its
number of neighbours minus one). "1 ≤ k < 2" means k = 1. Unreferenced vertices (k = 0)
have no dual face and belong to no class.

=======  ==============
colour   k
=======  ==============
yellow   1 ≤ k < 2
cyan     2 ≤ k < 6
blue     k = 6
red      7 ≤ k < 10
black    k ≥ 10
=======  ==============
"""

from __future__ import annotations

import numpy as np

CLASS_NAMES: tuple[str, ...] = ("yellow", "cyan", "blue", "red", "black")
"""Class names in increasing k; a class index is a position in this tuple."""

LOWER_BOUNDS: tuple[int, ...] = (1, 2, 6, 7, 10)
"""The smallest ``k`` of each class, in the order of :data:`CLASS_NAMES` (the table's one
home: the class of a ``k`` and the ranges shown are both read from it)."""


def _range_text(low: int, next_low: int | None) -> str:
    """How a class whose smallest ``k`` is ``low`` reads, the next class starting at
    ``next_low`` (``None``: no class above)."""
    if next_low is None:
        return f"k ≥ {low}"
    if next_low == low + 1:
        return f"k = {low}"
    return f"{low} ≤ k ≤ {next_low - 1}"


CLASS_RANGES: dict[str, str] = {
    name: _range_text(low, high)
    for name, low, high in zip(CLASS_NAMES, LOWER_BOUNDS, (*LOWER_BOUNDS[1:], None), strict=True)
}
"""Class name → its range of ``k`` as text (``"2 ≤ k ≤ 5"``)."""

_LOWER_BOUNDS = np.array(LOWER_BOUNDS)


def valence_class(k: np.ndarray) -> np.ndarray:
    """Table 1 class index (0 yellow … 4 black) for each ``k``; ``-1`` where ``k < 1``."""
    k = np.asarray(k, dtype=np.int64)
    return np.searchsorted(_LOWER_BOUNDS, k, side="right").astype(np.int64) - 1


def class_counts(k: np.ndarray) -> dict[str, int]:
    """How many dual faces fall in each Table 1 class (``k < 1`` is not counted)."""
    cls = valence_class(k)
    counts = np.bincount(cls[cls >= 0], minlength=len(CLASS_NAMES))
    return {name: int(c) for name, c in zip(CLASS_NAMES, counts, strict=True)}
