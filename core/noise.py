"""Noise propagation through the reconstruction (Sec. 4.3, Fig. 6).

The paper perturbs the input of its reconstruction and measures the result against the
unperturbed one: (a) both seed vertices, ṽ = v + e, w̃ = w + e with e a scalar added to
x, y and z (PAPER-NOTES convention 7); (b) one dual vertex b_j + e. We add (c) Gaussian
noise of standard deviation σ on every dual vertex.

Eqs. (3) and (4) are linear, so the deviation P̃ − P is the propagation of the input
deviation alone: δu = 3 δb − δv − δw along the same BFS, with δv, δw from eq. (4) applied
to δB. It is computed that way — exactly linear in e, and free of the round-off that the
unperturbed reconstruction itself accumulates on large meshes — and added to the clean
mesh P for the normals; d_v is ‖δp_i‖ taken from δ directly (the same quantity as
‖p̃_i − p_i‖, without the cancellation of subtracting two large positions). d_v and d_n
are the paper's vectors, reported unnormalised (C_V = C_N = 1, as plotted in Fig. 6) and
normalised.

What the measurement shows (PAPER-NOTES errata): the error is linear in e, not ∝ e^k;
its multiplier grows roughly geometrically with BFS depth, at a rate ``growth_per_ring``
measured here; on 3-colourable regions seed noise stays bounded.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from core.coerce import MeshLike, as_mesh
from core.dual import dual_mesh
from core.errors import NotReconstructibleError, ParameterError
from core.metrics import normal_errors
from core.numeric import row_norms
from core.reconstruct import (
    NO_SEED_REASON,
    choose_seeds,
    dual_topology,
    edge_ids,
    odd_odd_edges,
    propagate,
    rotated_alternating_sum,
)

Target = Literal["seeds", "dual-vertex", "all"]
TARGETS: tuple[str, ...] = ("seeds", "dual-vertex", "all")

PAPER_EPSILON = 5.0e-6
"""The paper's e in Fig. 6."""


@dataclass(frozen=True)
class NoiseResult:
    """Deviation of the reconstruction caused by a perturbation of its input.

    Attributes
    ----------
    target, epsilon, sigma, dual_vertex
        What was perturbed and by how much (``dual_vertex`` is the face index j of b_j).
    seed_edge : (2,) int64
        The seed (v, w) of eq. (4).
    used_by_propagation : bool
        Whether the perturbed input reaches the result: always for seeds; for a dual
        vertex, whether its face equation determined a vertex or it lies in a seed fan.
    d_v : (nV,)  ‖p_i − p̃_i‖ (C_V = 1)
    d_n : (nF,)  ‖n_i − ñ_i‖ of unit normals (C_N = 1; 0 for zero-area faces)
    c_v, c_n : the normalisers C_V = max d_v, C_N = max d_n
    vertex_depth : (nV,) BFS layer at which each vertex was determined
    depth_max, depth_mean : (D + 1,) max and mean of d_v per BFS depth
    growth_per_ring : float
        exp of the least-squares slope of log(max d_v) over depth: the measured factor by
        which the error grows per BFS ring (NaN when there are too few non-zero depths).
    """

    target: str
    epsilon: float
    sigma: float | None
    dual_vertex: int | None
    seed_edge: np.ndarray
    used_by_propagation: bool
    d_v: np.ndarray
    d_n: np.ndarray
    c_v: float
    c_n: float
    vertex_depth: np.ndarray
    depth_max: np.ndarray
    depth_mean: np.ndarray
    growth_per_ring: float

    @property
    def d_v_sorted(self) -> np.ndarray:
        """Increasing d_v, as plotted in Fig. 6."""
        return np.sort(self.d_v)

    @property
    def d_n_sorted(self) -> np.ndarray:
        return np.sort(self.d_n)

    @property
    def d_v_normalised(self) -> np.ndarray:
        return self.d_v / self.c_v if self.c_v > 0 else np.zeros_like(self.d_v)

    @property
    def d_n_normalised(self) -> np.ndarray:
        return self.d_n / self.c_n if self.c_n > 0 else np.zeros_like(self.d_n)

    @property
    def max_bfs_depth(self) -> int:
        return int(self.vertex_depth.max(initial=0))


def noise_propagation(
    mesh: MeshLike,
    target: Target = "seeds",
    epsilon: float = PAPER_EPSILON,
    dual_vertex: int | None = None,
    seed_edge: tuple[int, int] | None = None,
    sigma: float | None = None,
    seed: int = 0,
) -> NoiseResult:
    """Run one of the Sec. 4.3 experiments on ``mesh`` (its dual is the input).

    ``target="seeds"`` perturbs v and w by ``epsilon``; ``"dual-vertex"`` perturbs
    b_{dual_vertex} by ``epsilon`` (default: the first face the BFS visits after the seed
    face, which is always used); ``"all"`` adds Gaussian noise of ``sigma`` (default
    ``epsilon``) to every dual vertex, seeded by ``seed``.

    Parameters
    ----------
    mesh : TriMesh or (points, faces)
        Its dual B is perturbed and the mesh rebuilt by eqs. (3)–(4) from one seed.
    target : {"seeds", "dual-vertex", "all"}
    epsilon : float
        The perturbation (the paper's 5e-6 by default).
    dual_vertex, seed_edge, sigma, seed
        See above.

    Returns
    -------
    NoiseResult
        ``d_v`` (nV,) and ``d_n`` (nF,) against the exact reconstruction, the error per
        BFS depth and ``growth_per_ring``.

    Examples
    --------
    >>> from core import icosphere, noise_propagation, random_edge_flips
    >>> mesh = random_edge_flips(icosphere(2), 0.1, seed=2)  # odd valences give a seed
    >>> once = noise_propagation(mesh, "seeds", 1e-6)
    >>> twice = noise_propagation(mesh, "seeds", 2e-6)
    >>> round(float(twice.c_v / once.c_v), 6)  # linear in e, not e^k (Sec. 4.3)
    2.0
    """
    mesh = as_mesh(mesh, "noise_propagation")
    if target not in TARGETS:
        raise ParameterError(f"unknown noise target {target!r}; choose one of {TARGETS}")
    if not np.isfinite(epsilon):
        raise ParameterError(f"epsilon must be finite, got {epsilon}")
    dual = dual_mesh(mesh)
    topology = dual_topology(dual)
    b = dual.barycenters
    seeds = choose_seeds(topology, odd_odd_edges(topology), "paper", seed_edge)
    if seeds.shape[0] == 0:
        raise NotReconstructibleError(f"no noise experiment without a seed: {NO_SEED_REASON}")
    seeds = seeds[:1]
    v, w = int(seeds[0, 0]), int(seeds[0, 1])
    start_face = topology.edge_faces[edge_ids(topology, seeds), 0]

    delta_b = np.zeros_like(b)
    used_by_propagation = True
    if target == "dual-vertex":
        if dual_vertex is None:
            base = propagate(
                topology, b, start_face, *_seed_state(topology, b, seeds, mesh.n_vertices)
            )
            dual_vertex = int(base.visiting_order[min(1, base.visiting_order.shape[0] - 1)])
        if not 0 <= dual_vertex < b.shape[0]:
            raise ParameterError(f"dual vertex {dual_vertex} is not in 0..{b.shape[0] - 1}")
        delta_b[dual_vertex] = epsilon
    elif target == "all":
        sigma = epsilon if sigma is None else sigma
        if not np.isfinite(sigma) or sigma < 0:
            raise ParameterError(f"sigma must be finite and >= 0, got {sigma}")
        delta_b = np.random.default_rng(seed).normal(scale=sigma, size=b.shape)

    known_delta = np.zeros((mesh.n_vertices, 3))
    known = np.zeros(mesh.n_vertices, dtype=bool)
    known[[v, w]] = True
    if target == "seeds":
        known_delta[[v, w]] = epsilon
    else:
        alpha = rotated_alternating_sum(topology, delta_b, seeds[:, 0], seeds[:, 1])
        beta = rotated_alternating_sum(topology, delta_b, seeds[:, 1], seeds[:, 0])
        known_delta[v] = (2.0 * beta - alpha)[0]
        known_delta[w] = (2.0 * alpha - beta)[0]
    prop = propagate(topology, delta_b, start_face, known_delta, known)
    if target == "dual-vertex":
        in_seed_fans = np.isin(
            dual_vertex,  # type: ignore[arg-type]  # (an int here: set above)
            np.concatenate([topology.vertex_faces.row(v), topology.vertex_faces.row(w)]),
        )
        used_by_propagation = bool(prop.used[dual_vertex] or in_seed_fans)

    delta = np.where(prop.known[:, None], prop.points, 0.0)
    d_v = row_norms(delta)  # ‖δ_i‖ itself, not ‖(p_i + δ_i) − p_i‖: no cancellation
    perturbed = mesh.with_points(mesh.points + delta)
    d_n = normal_errors(mesh, perturbed)
    depth = prop.vertex_depth
    depth_max, depth_mean = _per_depth(d_v, depth)
    return NoiseResult(
        target=target,
        epsilon=float(epsilon),
        sigma=None if sigma is None else float(sigma),
        dual_vertex=dual_vertex,
        seed_edge=seeds[0],
        used_by_propagation=used_by_propagation,
        d_v=d_v,
        d_n=d_n,
        c_v=float(d_v.max(initial=0.0)),
        c_n=float(d_n.max(initial=0.0)),
        vertex_depth=depth,
        depth_max=depth_max,
        depth_mean=depth_mean,
        growth_per_ring=_growth(depth_max),
    )


def _seed_state(topology, b, seeds, n_vertices):
    from core.reconstruct import seed_vertices

    sv, sw = seed_vertices(topology, b, seeds)
    points = np.zeros((n_vertices, 3))
    known = np.zeros(n_vertices, dtype=bool)
    points[seeds[0, 0]], points[seeds[0, 1]] = sv[0], sw[0]
    known[seeds[0]] = True
    return points, known


def _per_depth(d_v: np.ndarray, depth: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    ok = depth >= 0
    n = int(depth.max(initial=-1)) + 1
    if n == 0:
        return np.zeros(0), np.zeros(0)
    maxima = np.zeros(n)
    np.maximum.at(maxima, depth[ok], d_v[ok])
    counts = np.bincount(depth[ok], minlength=n)
    sums = np.bincount(depth[ok], weights=d_v[ok], minlength=n)
    return maxima, np.divide(sums, counts, out=np.zeros(n), where=counts > 0)


def _growth(depth_max: np.ndarray) -> float:
    depths = np.flatnonzero(depth_max > 0)
    if depths.shape[0] < 3:
        return float("nan")
    slope = np.polyfit(depths, np.log(depth_max[depths]), 1)[0]
    return float(np.exp(slope))
