"""Small meshes built by hand in tests (independent of the generators under test)."""

from __future__ import annotations

import numpy as np

from mesh_duality.core import TriMesh


def bipyramid(n: int) -> TriMesh:
    """An n-gon equator with two apexes: apexes have valence n, equator vertices 4."""
    angle = 2 * np.pi * np.arange(n) / n
    ring = np.stack([np.cos(angle), np.sin(angle), 0.1 * np.sin(3 * angle)], axis=1)
    points = np.vstack([ring, [[0, 0, 1.3], [0, 0, -1.1]]])
    top, bottom = n, n + 1
    i = np.arange(n)
    j = (i + 1) % n
    faces = np.concatenate(
        [np.stack([i, j, np.full(n, top)], 1), np.stack([j, i, np.full(n, bottom)], 1)]
    )
    return TriMesh(points, faces)


def canonical_faces(faces) -> np.ndarray:
    """Rotate each oriented triangle so its smallest index comes first (keeps orientation)."""
    f = np.asarray(faces)
    shift = np.argmin(f, axis=1)
    idx = (shift[:, None] + np.arange(3)) % 3
    return np.take_along_axis(f, idx, axis=1)
