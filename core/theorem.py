"""Theorem 1: alternating sums of the barycenters around an internal vertex (eqs. 1–2).

For an internal vertex v with fan f_1 .. f_k (convention 2: f_l = (v, a_l, a_{l+1}),
w = a_1 shared by f_1 and f_k) and barycenters b_i of f_i:

* k even:  Σ_{i=1}^{k} (−1)^i b_i = 0                         (eq. 1)
* k odd:   3 Σ_{i=1}^{k} (−1)^{i+1} b_i = v + 2 w              (eq. 2)

In code the fan slots are 0-based (slot s holds f_{s+1}), so the sign of slot s in the
odd sum is ``+1`` for even s; eq. (1) is evaluated with the same signs (its overall sign
does not matter for a residual).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import kernels
from .coerce import MeshLike, as_mesh
from .numeric import row_norms


@dataclass(frozen=True)
class Theorem1Residuals:
    """Residuals of eqs. (1)/(2) at every internal vertex.

    Attributes
    ----------
    vertices : (n,) int64
        The internal vertices checked.
    valence : (n,) int64
        ``k`` of each, whose parity selects the equation.
    w : (n,) int64
        The neighbour ``w = a_1`` used in eq. (2) (also reported for even k).
    alternating_sum : (n, 3)
        Σ (−1)^{i+1} b_i over the fan started at w.
    residual : (n,)
        ‖Σ (−1)^i b_i‖ for even k; ‖3 Σ (−1)^{i+1} b_i − v − 2 w‖ for odd k.
    relative_residual : (n,)
        ``residual`` divided by the bounding-box diagonal.
    """

    vertices: np.ndarray
    valence: np.ndarray
    w: np.ndarray
    alternating_sum: np.ndarray
    residual: np.ndarray
    relative_residual: np.ndarray

    @property
    def max_relative(self) -> float:
        return float(self.relative_residual.max(initial=0.0))


def alternating_sums(mesh: MeshLike, barycenters: np.ndarray | None = None, start: int = 0):
    """Σ_s (−1)^s b_{fan[(s + start) % k]} at every vertex, as (nV, 3).

    ``start = 0`` is convention 2 (the fan starts at the face after w); ``start = 1``
    starts one face later, which gives v + 2 a_2 instead of v + 2 w for odd k.
    """
    mesh = as_mesh(mesh, "alternating_sums")
    b = mesh.face_barycenters if barycenters is None else np.asarray(barycenters)
    compiled = kernels.load("mesh", mesh.n_faces)
    if compiled is not None and b.shape == (mesh.n_faces, 3):
        vf = mesh.topology.compact_vertex_faces
        return compiled.alternating_sums(vf.offsets, vf.indices, b, int(start))
    vf = mesh.vertex_faces
    k = vf.counts
    row = np.repeat(np.arange(mesh.n_vertices), k)
    slot = np.arange(vf.indices.shape[0]) - vf.offsets[row]
    k_row = np.maximum(k[row], 1)
    shifted = vf.offsets[row] + (slot + start) % k_row
    sign = np.where(slot % 2 == 0, 1.0, -1.0)
    terms = b[vf.indices[shifted]] * sign[:, None]
    return np.stack(
        [np.bincount(row, weights=terms[:, a], minlength=mesh.n_vertices) for a in range(3)],
        axis=1,
    )


def theorem1_residuals(
    mesh: MeshLike, barycenters: np.ndarray | None = None, start: int = 0
) -> Theorem1Residuals:
    """Check eqs. (1)/(2) at every internal vertex of ``mesh``.

    ``barycenters`` defaults to the mesh's own (where the theorem holds exactly); pass a
    perturbed or smoothed B to see it fail. ``start`` shifts where the alternating sum
    starts while w stays a_1: ``start=1`` demonstrates that starting at the wrong face
    breaks eq. (2), giving v + 2 a_2 instead of v + 2 w (convention 2).
    """
    mesh = as_mesh(mesh, "theorem1_residuals")
    sums = alternating_sums(mesh, barycenters, start)
    vf = mesh.topology.compact_vertex_faces
    internal = mesh.internal_vertices
    k = vf.counts[internal]
    w = mesh.topology.first_ring_vertices(internal)  # a_1 (VV itself is not built)
    s = sums[internal]
    p = mesh.points
    odd = k % 2 == 1
    lhs = np.where(odd[:, None], 3.0 * s - p[internal] - 2.0 * p[w], s)
    residual = row_norms(lhs)
    scale = max(mesh.bounding_box_diagonal, np.finfo(float).tiny)
    return Theorem1Residuals(
        vertices=internal,
        valence=k,
        w=w,
        alternating_sum=s,
        residual=residual,
        relative_residual=residual / scale,
    )
