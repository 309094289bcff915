"""Duals of polygon meshes and why reconstruction stops on them (Sec. 4.3, Fig. 5).

For a face with l vertices, knowing l − 1 of them and its barycenter gives the last one:
p_{v_l} = l b_f − Σ_{i<l} p_{v_i}. On a triangle mesh every face next to a known face
shares an edge with it, so only one vertex is unknown and eq. (3) propagates. A quad next
to a known quad shares the same edge — two vertices — and has two unknown ones, with one
(vector) equation: the propagation stops at once (Fig. 5).

:func:`polygon_propagation` measures exactly how far it gets: starting from faces whose
vertices are all given, it repeatedly solves every face that has exactly one unknown
vertex, vectorized per round.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import ParameterError
from .numeric import unique


def polygon_barycenters(
    points: np.ndarray, face_offsets: np.ndarray, face_indices: np.ndarray
) -> np.ndarray:
    """b_f = (1/l) Σ p_{v_i} for faces of any size l (Sec. 3), CSR faces."""
    sizes = np.diff(face_offsets)
    row = np.repeat(np.arange(sizes.shape[0]), sizes)
    sums = np.stack(
        [
            np.bincount(row, weights=points[face_indices, a], minlength=sizes.shape[0])
            for a in range(3)
        ],
        axis=1,
    )
    return sums / sizes[:, None]


@dataclass(frozen=True)
class PolygonPropagation:
    """How far barycenter propagation gets on a polygon mesh.

    Attributes
    ----------
    determined : (nV,) bool
        Vertices known at the end (the seed face's included).
    rounds : int
        Propagation rounds until nothing changed.
    faces_used : (n,) int64
        Faces whose equation determined a vertex, in order.
    blocked_faces : (n,) int64
        Faces that touch the known region but still have 2+ unknown vertices.
    reason : str
    """

    determined: np.ndarray
    rounds: int
    faces_used: np.ndarray
    blocked_faces: np.ndarray
    reason: str

    @property
    def n_determined(self) -> int:
        return int(self.determined.sum())


def polygon_propagation(
    face_offsets: np.ndarray,
    face_indices: np.ndarray,
    n_vertices: int,
    seed_faces: np.ndarray | list[int] | tuple[int, ...] = (0,),
) -> PolygonPropagation:
    """Propagate "l − 1 known vertices give the last" from fully known ``seed_faces``.

    This is generous to the method: the seed faces' vertices are taken as given (the dual
    alone does not even provide those for quads, having no analogue of Theorem 1).
    """
    face_offsets = np.asarray(face_offsets, dtype=np.int64)
    face_indices = np.asarray(face_indices, dtype=np.int64)
    n_faces = face_offsets.shape[0] - 1
    seeds = np.asarray(seed_faces, dtype=np.int64)
    if seeds.size == 0 or seeds.min() < 0 or seeds.max() >= n_faces:
        raise ParameterError(f"seed faces must lie in 0..{n_faces - 1}")
    sizes = np.diff(face_offsets)
    row = np.repeat(np.arange(n_faces), sizes)
    known = np.zeros(n_vertices, dtype=bool)
    mask = np.isin(row, seeds)
    known[face_indices[mask]] = True
    used: list[np.ndarray] = []
    rounds = 0
    while True:
        unknown_count = np.bincount(row, weights=~known[face_indices], minlength=n_faces)
        solvable = np.flatnonzero(unknown_count == 1)
        if solvable.size == 0:
            break
        slot = np.isin(row, solvable) & ~known[face_indices]
        new = face_indices[slot]
        known[new] = True
        used.append(row[slot])
        rounds += 1
    unknown_count = np.bincount(row, weights=~known[face_indices], minlength=n_faces)
    touching = np.bincount(row, weights=known[face_indices], minlength=n_faces) > 0
    blocked = np.flatnonzero(touching & (unknown_count >= 2))
    if known[unique(face_indices)].all():
        reason = "every vertex was determined"
    else:
        smallest = int(sizes[blocked].min()) if blocked.size else 0
        reason = (
            f"{blocked.size} faces next to the known region still have 2 or more unknown "
            f"vertices (one barycenter equation per face cannot fix two points); "
            f"a {smallest}-gon sharing an edge with a known face leaves {max(smallest - 2, 0)} "
            "unknown"
        )
    return PolygonPropagation(
        determined=known,
        rounds=rounds,
        faces_used=np.concatenate(used) if used else np.zeros(0, dtype=np.int64),
        blocked_faces=blocked,
        reason=reason,
    )
