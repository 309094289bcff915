"""Corner order of recovered faces: which corner of each triangle comes first.

The dual (B, G) stores every primal face as a dual vertex and its oriented fan position
around each of its three corners, so F is recovered up to rotation of each face's corners:
(i, j, k), (j, k, i) and (k, i, j) are the same oriented triangle and give the same dual.
Which corner an input face listed first is not in the dual. When the primal is at hand,
:func:`match_corner_order` rotates each recovered face to start at the input face's first
vertex, so the result can be written with exactly the input's face array.
"""

from __future__ import annotations

import numpy as np


def corner_shifts(faces: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """(nF,) int64: s with ``faces[f][(s + c) % 3] == reference[f][c]`` for c = 0, 1, 2.

    Parameters
    ----------
    faces, reference : (nF, 3) int arrays
        The same oriented triangles, row by row, up to rotation.

    Returns
    -------
    (nF,) int64
        0 where a face already starts at the reference's first corner, 1 or 2 where it
        starts elsewhere, -1 where the rows are not the same oriented triangle.
    """
    f = np.asarray(faces)
    ref = np.asarray(reference)
    if f.shape != ref.shape:
        raise ValueError(f"face arrays of shapes {f.shape} and {ref.shape} cannot be compared")
    shifts = np.full(f.shape[0], -1, dtype=np.int64)
    for s in (2, 1, 0):  # the smallest matching shift wins (only one can match a triangle)
        match = np.all(np.roll(f, -s, axis=1) == ref, axis=1)
        shifts[match] = s
    return shifts


def match_corner_order(faces: np.ndarray, reference: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotate each face of ``faces`` to start at the first vertex of ``reference``'s face.

    Returns the rotated faces (a new array; rows that are not the same oriented triangle as
    the reference are left as they are) and the shifts of :func:`corner_shifts`.
    """
    shifts = corner_shifts(faces, reference)
    index = (np.maximum(shifts, 0)[:, None] + np.arange(3)) % 3
    return np.take_along_axis(np.asarray(faces), index, axis=1), shifts
