"""Noise propagation through the reconstruction (Sec. 4.3, Fig. 6), by every method.

The paper perturbs the input of its reconstruction and measures the result against the
unperturbed one: (a) both seed vertices, ṽ = v + e, w̃ = w + e with e a scalar added to
x, y and z (PAPER-NOTES convention 7); (b) one dual vertex b_j + e. We add (c) Gaussian
noise of standard deviation σ on every dual vertex.

Methods (those of :mod:`core.reconstruct`, plus a regularized least squares):

``paper``
    Eqs. (3) and (4) from one seed edge, as the paper does. They are linear, so the
    deviation P̃ − P is the propagation of the input deviation alone: δu = 3 δb − δv − δw
    along the same BFS, with δv, δw from eq. (4) applied to δB (target seeds: δv = δw = e,
    δB = 0). Exactly linear in e, free of the round-off the clean reconstruction itself
    accumulates on large meshes.
``stable``
    Eq. (4) at every odd–odd internal edge, eq. (3) from all of them at once, then the
    method's refinement step δP += S(δB − N_FV δP) with S the exact solver of
    :func:`core.reconstruction.null_space.solve_from_dual` (the branch the method takes for any
    noise below
    10⁻³ of the diagonal). Linear in δB.
``least-squares``
    Eq. (6): δP = argmin ‖N_FV δP − δB‖, by
    :func:`core.reconstruction.regularized.regularized_points`
    at α = 0. Linear in δB; bounded by ‖δB‖/σ_min(N_FV).
``regularized``
    min ‖N_FV P − B̃‖² + α‖L P‖² on the perturbed B̃ = B + δB, compared with the true
    mesh: d_v includes the bias the regularization adds (so it is affine, not linear, in
    δB). Without α, α is chosen on B̃ alone by the L-curve
    (:func:`core.reconstruction.regularized.l_curve`).

Like for like: the methods other than ``paper`` read only B, so for target ``seeds`` they
perturb the dual vertices eq. (4) computes the seeds from — every b_f of VF(v) ∪ VF(w) —
by e; eq. (4) maps exactly that perturbation to ṽ = v + e, w̃ = w + e (alternating sums of
an odd number of equal terms), so every method sees the seeds move by e.

d_v = ‖δp_i‖ from δ directly (no cancellation of subtracting two large positions); d_n
compares the unit normals of P and P + δ on the faces that have an area in both (zero-area
faces are skipped and counted). Reported unnormalised (C_V = C_N = 1, as plotted in Fig. 6).
``amplification`` is max d_v over the largest coordinate of the input perturbation.

What the measurement shows (PAPER-NOTES errata): the paper's error is linear in e, not ∝
e^k; its multiplier grows roughly geometrically with BFS depth (``growth_per_ring``); least
squares amplifies by about 1/σ_min(N_FV) at most.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from ..coerce import MeshLike, as_mesh
from ..dual import DualMesh, dual_mesh
from ..errors import NotReconstructibleError, ParameterError
from ..mesh import TriMesh
from ..metrics import compared_faces
from ..numeric import row_norms
from ..topology import Topology
from .methods import (
    NO_SEED_REASON,
    choose_seeds,
    dual_topology,
    edge_ids,
    odd_odd_edges,
    propagate,
    rotated_alternating_sum,
    seed_vertices,
)
from .null_space import solve_from_dual
from .regularized import check_alpha, l_curve, regularized_points

Target = Literal["seeds", "dual-vertex", "all"]
TARGETS: tuple[str, ...] = ("seeds", "dual-vertex", "all")
NoiseMethod = Literal["paper", "stable", "least-squares", "regularized"]
NOISE_METHODS: tuple[NoiseMethod, ...] = ("paper", "stable", "least-squares", "regularized")
LINEAR_METHODS: tuple[str, ...] = ("paper", "stable", "least-squares")
"""The methods whose error is exactly linear in the perturbation."""
DEPTH_METHODS: tuple[str, ...] = ("paper", "stable")
"""The methods that determine vertices along a BFS (and so have a per-depth error)."""

PAPER_EPSILON = 5.0e-6
"""The paper's e in Fig. 6."""
NOISE_CG_RTOL = 1e-10
"""Relative residual of CG for the least-squares deviation on large meshes (the deviation
is then known to about 1e-10 × 1/σ_min² of itself: far below anything plotted)."""


@dataclass(frozen=True)
class NoiseResult:
    """Deviation of the reconstruction caused by a perturbation of its input.

    Attributes
    ----------
    target, epsilon, sigma, dual_vertex
        What was perturbed and by how much (``dual_vertex`` is the face index j of b_j).
    method : str
        The reconstruction method the perturbed input went through.
    alpha : float or None
        α of the regularized method (None for the others); ``alpha_choice`` says whether
        it was given or picked by the L-curve.
    perturbation : str
        The input perturbation in words (which points moved and how).
    seed_edge : (2,) int64 or None
        The seed (v, w) of eq. (4) (None when the mesh has none and the method needs none).
    used_by_propagation : bool
        Whether the perturbed input reaches the result: for eq. (3), whether the dual
        vertex's face equation determined a vertex or lies in a seed fan; always for least
        squares (every face equation enters eq. 6).
    d_v : (nV,)  ‖p_i − p̃_i‖ (C_V = 1; 0 for vertices the method did not determine)
    d_n : (nC,)  ‖n_i − ñ_i‖ of unit normals (C_N = 1) over the faces that have an area in
        both meshes; ``skipped_faces`` = nF − nC zero-area faces are left out
    c_v, c_n : the normalisers C_V = max d_v, C_N = max d_n (NaN when no face is left)
    input_max : float
        The largest absolute coordinate of the input perturbation (e, or max |δB|).
    amplification : float
        c_v / input_max (NaN for a zero perturbation).
    vertex_depth : (nV,) BFS layer at which each vertex was determined (-1: none, or a
        method without BFS)
    depth_max, depth_mean : (D + 1,) max and mean of d_v per BFS depth (empty without BFS)
    growth_per_ring : float
        exp of the least-squares slope of log(max d_v) over depth: the measured factor by
        which the error grows per BFS ring (NaN when there are too few non-zero depths).
    components, components_measured : int
        Face-connected components of the mesh, and how many of them the method
        determined (the paper's single seed reaches only its own).
    measured_vertices : int
        Vertices the method determined (d_v is measured on those).
    """

    target: str
    epsilon: float
    sigma: float | None
    dual_vertex: int | None
    seed_edge: np.ndarray | None
    used_by_propagation: bool
    d_v: np.ndarray
    d_n: np.ndarray
    c_v: float
    c_n: float
    vertex_depth: np.ndarray
    depth_max: np.ndarray
    depth_mean: np.ndarray
    growth_per_ring: float
    method: str = "paper"
    alpha: float | None = None
    alpha_choice: str | None = None
    perturbation: str = ""
    input_max: float = 0.0
    amplification: float = float("nan")
    skipped_faces: int = 0
    components: int = 1
    components_measured: int = 1
    measured_vertices: int = 0

    @property
    def d_v_sorted(self) -> np.ndarray:
        """Increasing d_v, as plotted in Fig. 6."""
        return np.sort(self.d_v)

    @property
    def d_n_sorted(self) -> np.ndarray:
        return np.sort(self.d_n)

    @property
    def has_depth(self) -> bool:
        """Whether the method determined vertices along a BFS (paper, stable)."""
        return self.depth_max.shape[0] > 0

    @property
    def max_bfs_depth(self) -> int:
        return int(self.vertex_depth.max(initial=0))


def _check_method(method: str) -> None:
    if method not in NOISE_METHODS:
        raise ParameterError(
            f"unknown noise method {method!r}; choose one of {', '.join(NOISE_METHODS)}"
        )


def noise_propagation(
    mesh: MeshLike,
    target: Target = "seeds",
    epsilon: float = PAPER_EPSILON,
    dual_vertex: int | None = None,
    seed_edge: tuple[int, int] | None = None,
    sigma: float | None = None,
    seed: int = 0,
    method: NoiseMethod = "paper",
    alpha: float | None = None,
    _dual: DualMesh | None = None,
) -> NoiseResult:
    """Run one of the Sec. 4.3 experiments on ``mesh`` (its dual is the input) by ``method``.

    ``target="seeds"`` perturbs v and w by ``epsilon`` (for methods other than ``paper``:
    the dual vertices of their fans, see the module docstring); ``"dual-vertex"`` perturbs
    b_{dual_vertex} by ``epsilon`` (default: the first face the BFS visits after the seed
    face, which is always used; face 0 on a mesh without seed); ``"all"`` adds Gaussian
    noise of ``sigma`` (default ``epsilon``) to every dual vertex, seeded by ``seed``.
    ``alpha`` applies to ``method="regularized"`` only (None: chosen by the L-curve).

    Parameters
    ----------
    mesh : TriMesh or (points, faces)
        Its dual B is perturbed and the mesh rebuilt by ``method``.
    target : {"seeds", "dual-vertex", "all"}
    epsilon : float
        The perturbation (the paper's 5e-6 by default).
    dual_vertex, seed_edge, sigma, seed
        See above.
    method : {"paper", "stable", "least-squares", "regularized"}
        How the perturbed dual is rebuilt (the paper's single-seed propagation by default).
    alpha : float, optional
        The Laplacian weight of ``"regularized"`` (None: chosen by the L-curve).

    Returns
    -------
    NoiseResult
        ``d_v`` (nV,) and ``d_n`` (nF,) against the exact reconstruction, the error per
        BFS depth and ``growth_per_ring``.

    Examples
    --------
    >>> from mesh_duality.core import icosphere, noise_propagation, random_edge_flips
    >>> mesh = random_edge_flips(icosphere(2), 0.1, seed=2)  # odd valences give a seed
    >>> once = noise_propagation(mesh, "seeds", 1e-6)
    >>> twice = noise_propagation(mesh, "seeds", 2e-6)
    >>> round(float(twice.c_v / once.c_v), 6)  # linear in e, not e^k (Sec. 4.3)
    2.0
    """
    mesh = as_mesh(mesh, "noise_propagation")
    if target not in TARGETS:
        raise ParameterError(f"unknown noise target {target!r}; choose one of {TARGETS}")
    _check_method(method)
    if not np.isfinite(epsilon):
        raise ParameterError(f"epsilon must be finite, got {epsilon}")
    if alpha is not None:
        alpha = check_alpha(alpha)
    dual = dual_mesh(mesh) if _dual is None else _dual  # (a sweep passes one dual to all)
    topology = dual_topology(dual)
    b = dual.barycenters
    seeds_all = odd_odd_edges(topology)
    seeds = choose_seeds(topology, seeds_all, "paper", seed_edge)[:1]
    needs_seed = method in DEPTH_METHODS or target == "seeds"
    if seeds.shape[0] == 0 and needs_seed:
        raise NotReconstructibleError(f"no noise experiment without a seed: {NO_SEED_REASON}")

    delta_b = np.zeros_like(b)
    if target == "dual-vertex":
        if dual_vertex is None:
            dual_vertex = _default_dual_vertex(topology, b, seeds, mesh.n_vertices)
        if not 0 <= dual_vertex < b.shape[0]:
            raise ParameterError(f"dual vertex {dual_vertex} is not in 0..{b.shape[0] - 1}")
        delta_b[dual_vertex] = epsilon
        what = f"b_{dual_vertex} + e on x, y, z"
        input_max = abs(float(epsilon))
    elif target == "all":
        sigma = epsilon if sigma is None else sigma
        if not np.isfinite(sigma) or sigma < 0:
            raise ParameterError(f"sigma must be finite and >= 0, got {sigma}")
        delta_b = np.random.default_rng(seed).normal(scale=sigma, size=b.shape)
        what = f"Gaussian noise of σ = {sigma:g} on every coordinate of every dual vertex"
        input_max = float(np.abs(delta_b).max(initial=0.0))
    else:
        input_max = abs(float(epsilon))
        if method == "paper":
            what = "ṽ = v + e, w̃ = w + e on x, y, z (the paper's experiment; B unchanged)"
        else:
            fans = _seed_fans(topology, seeds[0])
            delta_b[fans] = epsilon
            what = (
                f"e on x, y, z of the {fans.shape[0]} dual vertices of VF(v) ∪ VF(w), from "
                "which eq. (4) computes the seeds (it moves them by exactly e): like for like"
            )

    used_by_propagation = True
    vertex_depth = np.full(mesh.n_vertices, -1, dtype=np.int64)
    chosen_alpha, alpha_choice = None, None
    if method in DEPTH_METHODS:
        delta, known, vertex_depth, used = _propagated_deviation(
            topology, delta_b, seeds_all, seeds, seed_edge, method, target, epsilon
        )
        if target == "dual-vertex":
            fans = _seed_fans(topology, seeds[0])
            assert dual_vertex is not None  # resolved above for this target
            used_by_propagation = bool(used[dual_vertex] or np.isin(dual_vertex, fans))
    elif method == "least-squares":
        delta, _ = regularized_points(topology, delta_b, 0.0, rtol=NOISE_CG_RTOL, start="zero")
        known = topology.is_referenced.copy()
    else:
        noisy = b + delta_b
        if alpha is None:
            curve = l_curve(topology, noisy)
            chosen_alpha = curve.alpha
            alpha_choice = (
                f"l-curve on a patch of {curve.n_faces} faces" if curve.patch else "l-curve"
            )
        else:
            chosen_alpha, alpha_choice = alpha, "given"
        rebuilt, _ = regularized_points(topology, noisy, chosen_alpha)
        known = topology.is_referenced.copy()
        delta = np.where(known[:, None], rebuilt - mesh.points, 0.0)

    delta = np.where(known[:, None], delta, 0.0)
    d_v = row_norms(delta)  # ‖δ_i‖ itself, not ‖(p_i + δ_i) − p_i‖: no cancellation
    perturbed = mesh.with_points(mesh.points + delta)
    faces = compared_faces(mesh, perturbed)
    d_n = row_norms(mesh.face_normals[faces] - perturbed.face_normals[faces])  # as normal_errors
    skipped = int(mesh.n_faces - faces.shape[0])
    depth_max, depth_mean = _per_depth(d_v, vertex_depth)
    c_v = float(d_v.max(initial=0.0))
    measured_faces = np.all(known[topology.faces], axis=1)
    components = int(topology.n_components)
    measured = int(np.unique(topology.face_components[measured_faces]).shape[0])
    return NoiseResult(
        target=target,
        epsilon=float(epsilon),
        sigma=None if sigma is None else float(sigma),
        dual_vertex=dual_vertex,
        seed_edge=seeds[0] if seeds.shape[0] else None,
        used_by_propagation=used_by_propagation,
        d_v=d_v,
        d_n=d_n,
        c_v=c_v,
        c_n=float(d_n.max()) if d_n.shape[0] else float("nan"),
        vertex_depth=vertex_depth,
        depth_max=depth_max,
        depth_mean=depth_mean,
        growth_per_ring=_growth(depth_max),
        method=method,
        alpha=None if chosen_alpha is None else float(chosen_alpha),
        alpha_choice=alpha_choice,
        perturbation=what,
        input_max=input_max,
        amplification=c_v / input_max if input_max > 0 else float("nan"),
        skipped_faces=skipped,
        components=components,
        components_measured=measured,
        measured_vertices=int(np.count_nonzero(known & topology.is_referenced)),
    )


def _seed_fans(topology: Topology, seed: np.ndarray) -> np.ndarray:
    """The faces of VF(v) ∪ VF(w): the dual vertices eq. (4) reads for the seed (v, w)."""
    v, w = int(seed[0]), int(seed[1])
    return np.union1d(topology.vertex_faces.row(v), topology.vertex_faces.row(w))


def _default_dual_vertex(
    topology: Topology, b: np.ndarray, seeds: np.ndarray, n_vertices: int
) -> int:
    """The first face the paper's BFS visits after the seed face (face 0 without a seed)."""
    if seeds.shape[0] == 0:
        return 0
    start_face = topology.edge_faces[edge_ids(topology, seeds), 0]
    sv, sw = seed_vertices(topology, b, seeds)
    points = np.zeros((n_vertices, 3))
    known = np.zeros(n_vertices, dtype=bool)
    points[seeds[0, 0]], points[seeds[0, 1]] = sv[0], sw[0]
    known[seeds[0]] = True
    base = propagate(topology, b, start_face, points, known)
    return int(base.visiting_order[min(1, base.visiting_order.shape[0] - 1)])


def _propagated_deviation(
    topology: Topology,
    delta_b: np.ndarray,
    seeds_all: np.ndarray,
    paper_seed: np.ndarray,
    seed_edge: tuple[int, int] | None,
    method: str,
    target: str,
    epsilon: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """δP by eqs. (3)–(4) from the paper's seed or (stable) every seed, refined for stable."""
    n_v = topology.n_vertices
    seeds = (
        paper_seed if method == "paper" else choose_seeds(topology, seeds_all, method, seed_edge)
    )
    known_delta = np.zeros((n_v, 3))
    known = np.zeros(n_v, dtype=bool)
    if method == "paper" and target == "seeds":
        known_delta[seeds[0]] = epsilon
        known[seeds[0]] = True
    else:
        alpha = rotated_alternating_sum(topology, delta_b, seeds[:, 0], seeds[:, 1])
        beta = rotated_alternating_sum(topology, delta_b, seeds[:, 1], seeds[:, 0])
        both = np.concatenate([seeds[:, 0], seeds[:, 1]])
        values = np.concatenate([2.0 * beta - alpha, 2.0 * alpha - beta])
        _, first = np.unique(both, return_index=True)  # a shared vertex: the first seed's
        known_delta[both[first]] = values[first]
        known[both[first]] = True
    start_faces = topology.edge_faces[edge_ids(topology, seeds), 0]
    prop = propagate(topology, delta_b, start_faces, known_delta, known)
    delta = np.where(prop.known[:, None], prop.points, 0.0)
    if method == "stable" and prop.known[topology.is_referenced].all():
        f = topology.faces
        residual = delta_b - (delta[f[:, 0]] + delta[f[:, 1]] + delta[f[:, 2]]) / 3.0
        delta = delta + solve_from_dual(topology, residual)
    return delta, prop.known, prop.vertex_depth, prop.used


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


def compare_methods(
    mesh: TriMesh, methods: tuple[NoiseMethod, ...] = NOISE_METHODS, **params
) -> dict[str, NoiseResult]:
    """The same experiment (``params`` of :func:`noise_propagation`) through each method.

    A method that cannot run on this mesh (no seed for eqs. 3–4) is left out. The default
    dual vertex is resolved once, so every method perturbs the same b_j.
    """
    results: dict[str, NoiseResult] = {}
    params = {"_dual": dual_mesh(mesh), **params}
    for method in methods:
        try:
            result = noise_propagation(mesh, method=method, **params)
        except NotReconstructibleError:
            continue
        if params.get("target") == "dual-vertex" and params.get("dual_vertex") is None:
            params = dict(params, dual_vertex=result.dual_vertex)
        results[method] = result
    return results


def sigma_sweep(
    mesh: TriMesh,
    sigmas: np.ndarray,
    methods: tuple[NoiseMethod, ...] = NOISE_METHODS,
    alpha: float | None = None,
    seed: int = 0,
) -> dict[str, np.ndarray]:
    """max d_v against σ (Gaussian noise on every dual vertex, same random draw scaled) per
    method; NaN where a method cannot run. ``alpha`` is the regularized method's (None: the
    L-curve at every σ)."""
    out: dict[str, np.ndarray] = {}
    dual = dual_mesh(mesh)  # one dual, so one topology and one factorisation per method
    for method in methods:
        values = np.full(len(sigmas), np.nan)
        for i, sigma in enumerate(sigmas):
            try:
                r = noise_propagation(
                    mesh,
                    "all",
                    sigma=float(sigma),
                    seed=seed,
                    method=method,
                    alpha=alpha,
                    _dual=dual,
                )
            except NotReconstructibleError:
                break
            values[i] = r.c_v
        out[method] = values
    return out
