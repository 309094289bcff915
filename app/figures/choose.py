"""Pick the vertex (and edge) that Figs. 1, 2, 3 and 8 zoom into, readably and repeatably.

A neighbourhood reads well when its fan is nearly flat (seen along the normal nothing
hides) and its spokes have similar lengths. Eq. (4) needs an edge (v, w) of two internal
vertices of odd valence, so that is what Figs. 2 and 3 show when the mesh has one; the
small odd valence 5 is preferred (the paper's Fig. 2 has a handful of faces).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...core import numeric
from ...core.mesh import TriMesh
from ...core.normals import vertex_normals
from ...core.reconstruction.methods import odd_odd_edges


@dataclass(frozen=True)
class VertexChoice:
    v: int
    w: int
    odd_odd: bool
    """True when (v, w) is an odd–odd internal edge (eq. (4) applies)."""
    why: str


def vertex_scores(mesh: TriMesh) -> np.ndarray:
    """Lower is more readable: fan bending + spoke-length spread (inf for boundary / k < 3)."""
    vf = mesh.vertex_faces
    vv = mesh.vertex_vertices
    k = vf.counts
    n = mesh.n_vertices
    normals = vertex_normals(mesh)
    row = np.repeat(np.arange(n), k)
    dots = np.einsum("ij,ij->i", mesh.face_normals[vf.indices], normals[row])
    bend = np.ones(n)
    np.minimum.at(bend, row, dots)
    counts_vv = vv.counts
    row_vv = np.repeat(np.arange(n), counts_vv)
    lengths = numeric.row_norms(mesh.points[vv.indices] - mesh.points[row_vv])  # not 0 at 1e-300
    longest = np.zeros(n)
    shortest = np.full(n, np.inf)
    np.maximum.at(longest, row_vv, lengths)
    np.minimum.at(shortest, row_vv, lengths)
    with np.errstate(divide="ignore", invalid="ignore"):
        spread = longest / shortest
    score = (1.0 - bend) + 0.15 * (spread - 1.0) + 0.02 * np.abs(k - 5)
    score[mesh.topology.is_boundary_vertex | (k < 3)] = np.inf
    return np.where(np.isfinite(score), score, np.inf)


def choose_vertex_pair(mesh: TriMesh) -> VertexChoice:
    """The most readable odd–odd internal edge (v, w); else an internal vertex and w = a_1."""
    score = vertex_scores(mesh)
    edges = odd_odd_edges(mesh.topology)
    if edges.shape[0]:
        pair_score = np.maximum(score[edges[:, 0]], score[edges[:, 1]])
        best = int(np.argmin(pair_score))
        v, w = (int(x) for x in edges[best])
        if mesh.vertex_valence[w] < mesh.vertex_valence[v]:
            v, w = w, v
        return VertexChoice(v, w, True, "the most readable odd–odd internal edge")
    internal = mesh.internal_vertices
    if internal.size == 0:
        v = 0
    else:
        v = int(internal[np.argmin(score[internal])])
    ring = mesh.vertex_vertices.row(v)
    w = int(ring[0]) if ring.size else v
    return VertexChoice(v, w, False, "no odd–odd internal edge: eq. (4) has no seed")
