"""Reconstruction of a triangle mesh from its dual alone (Sec. 4.2, eqs. 3, 4 and 6).

Input: a :class:`core.dual.DualMesh` (B and G only). Output: F (recovered from G) and P.

Methods
-------
``paper``
    Exactly as written: one seed edge (v, w) of two internal odd-valence vertices per
    face-connected component, v and w from eq. (4), then eq. (3) ``u = 3 b − v − w`` over
    the faces in BFS order, each face visited once (n_F steps). Deterministic: the seed is
    the lexicographically smallest odd–odd internal edge unless one is named; the BFS visits
    each layer in increasing face index and, when two faces of one layer would determine
    the same vertex, the smaller index does. Round-off is amplified at every BFS layer, so
    on large meshes the result is garbage; it is reported, not hidden.
``stable``
    Eq. (4) at *every* odd–odd internal edge (each gives its two vertices exactly, from
    barycenters only), eq. (3) propagated layer by layer from all of them at once, so the
    BFS depth stays short; then one step of iterative refinement with the exact solver of
    :mod:`core.reconstruction.null_space` polishes what round-off is left.
``least-squares``
    Eq. (6), N_FV P = B in the least-squares sense, solved without any dense or cubic step:
    the opposite-vertex differences integrated along a spanning tree
    (:mod:`core.reconstruction.null_space`),
    then, when B is not exactly a dual, conjugate gradients on the normal equations warm
    started there. Exact whenever the kernel of N_FV is 0 — no seed needed.
``auto``
    ``stable`` where every face-connected component has a seed, else ``least-squares``.

Why eq. (4) can fail: it needs an edge whose two ends are internal and of odd valence.
Icospheres of level ≥ 1 have none (their valence-5 vertices are never adjacent), nor has
any mesh after one midpoint subdivision. Footnote 2 of the paper proposes splitting a
face to change a parity, but placing the new vertex at the midpoint of the opposite edge
needs that edge's primal endpoints — positions the dual does not give — so it is not a
dual-only step. When the kernel of N_FV is not 0 (3-colourable meshes), no method can
recover the mesh from the dual: a whole family of meshes has the same dual. The kernel is
counted per face-connected component (0, 1 or 2 each, PAPER-NOTES errata; see
:func:`core.reconstruction.null_space.component_kernels`), so one 3-colourable component beside
others leaves
only that one undetermined.

Corner order: F is recovered from G up to a rotation of each face's corners. A dual face
lists the primal faces around a vertex, so (i, j, k), (j, k, i) and (k, i, j) — the same
oriented triangle — give the same dual, and which corner an input face listed first is not
stored (on the cow 4,145 of 5,804 faces come back starting at another corner). Points and
face order are kept; to compare with, or write in, the input's corner order, rotate each
recovered face with :func:`core.reconstruction.corner_order.match_corner_order` (``reconstruct
MESH`` does
this when the primal is at hand).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import scipy.sparse.linalg as spla

from .. import kernels, numeric
from ..coerce import DualLike, as_dual
from ..dual import DualMesh
from ..errors import MeshError, NotReconstructibleError, ParameterError, raise_first
from ..mesh import TriMesh
from ..numeric import row_norms, unique
from ..operators import average_fv
from ..topology import Topology
from .corner_order import match_corner_order
from .null_space import KernelInfo, kernel_info, kernel_reason, solve_from_dual, zero_kernel

Method = Literal["paper", "stable", "least-squares", "auto"]
METHODS: tuple[str, ...] = ("paper", "stable", "least-squares", "auto")

EXACT_TOLERANCE = 1e-9
"""``reconstructed`` needs max ‖N_FV P − B‖ ≤ this × the bounding-box diagonal."""

POLISH_ABOVE = 1e-12
"""``stable`` refines with the exact solver when its residual exceeds this × the diagonal."""

NO_SEED_REASON = (
    "no edge joins two internal vertices of odd valence, so eq. (4) has no seed; footnote 2's "
    "face split would need primal positions the dual does not have"
)


@dataclass(frozen=True)
class Reconstruction:
    """What a reconstruction produced and how trustworthy it is.

    Attributes
    ----------
    method : str
        The method actually used (``auto`` resolved).
    points : (nV, 3)
        Reconstructed P (0 where a vertex could not be determined: see ``determined``).
    faces : (nF, 3)
        F recovered from G.
    determined : (nV,) bool
        Vertices the method determined.
    reconstructed : bool
        True only when the result is *the* mesh with this dual (kernel 0 in every
        component) and satisfies every face equation to ``EXACT_TOLERANCE``.
    reason : str or None
        Why not, when ``reconstructed`` is False.
    seed_edges : (s, 2) int64
        Seed edges (v, w) used by eq. (4) (empty for least squares).
    visiting_order : (nF,) int64
        Faces in the order eq. (3) visited them (empty for least squares).
    face_depth : (nF,) int64
        BFS layer of each face (-1 if not visited).
    vertex_depth : (nV,) int64
        BFS layer at which each vertex was determined (-1 if not).
    determining_face : (nV,) int64
        The face whose eq. (3) gave the vertex (-1 for seeds and undetermined ones).
    unused_residuals : (nF,)
        ‖3 b_f − Σ p‖ for the faces whose equation the BFS did not use, NaN for used ones.
    residual : float
        max_f ‖N_FV P − B‖ over determined faces.
    relative_residual : float
        ``residual`` over the bounding-box diagonal of the barycenters B: a scale the dual
        gives (the result's own diagonal would make a diverging result look close: a
        residual of 1e88 was 0.2 of it).
    kernel : KernelInfo
    steps : int or None
        Faces propagated (n_F for a complete BFS); None for least squares.
    seconds : float
    details : dict
        Method-specific numbers (CG iterations, error before the polish, …).
    """

    method: str
    points: np.ndarray
    faces: np.ndarray
    determined: np.ndarray
    reconstructed: bool
    reason: str | None
    seed_edges: np.ndarray
    visiting_order: np.ndarray
    face_depth: np.ndarray
    vertex_depth: np.ndarray
    determining_face: np.ndarray
    unused_residuals: np.ndarray
    residual: float
    relative_residual: float
    kernel: KernelInfo
    steps: int | None
    seconds: float
    details: dict = field(default_factory=dict)

    def mesh(self) -> TriMesh:
        """The reconstructed mesh (its faces are validated again)."""
        return TriMesh(self.points, self.faces)


# ---------------------------------------------------------------------- topology of a dual
def dual_topology(dual: DualMesh) -> Topology:
    """The primal connectivity F recovered from G, validated and cached on the dual."""
    if "topology" not in dual._cache:
        faces = dual.primal_faces
        topology = Topology(faces, dual.n_primal_vertices)
        raise_first(topology.problems(), "the dual's connectivity G is not a manifold fan")
        dual._cache["topology"] = topology
    return dual._cache["topology"]


def odd_odd_edges(topology: Topology) -> np.ndarray:
    """(s, 2) internal edges whose two ends are internal vertices of odd valence, sorted."""
    odd = (topology.vertex_valence % 2 == 1) & ~topology.is_boundary_vertex
    e = topology.edges
    return e[odd[e[:, 0]] & odd[e[:, 1]]]


def rotated_alternating_sum(
    topology: Topology, barycenters: np.ndarray, v: np.ndarray, w: np.ndarray
) -> np.ndarray:
    """α = Σ_{i=1}^{k} (−1)^{i+1} b_i over VF(v) started at w (convention 3), one per pair.

    The fan of v is rotated so that f_1 = (v, w, ·); slot s (0-based) has sign (−1)^s.
    One pass over the fans (numba) where available; the numpy path sums in the same order.
    """
    vf, vv = topology.vertex_faces, topology.vertex_vertices
    compiled = kernels.load("mesh", int(barycenters.shape[0]))
    if compiled is not None:
        return compiled.rotated_alternating_sums(
            vf.offsets,
            vf.indices,
            vv.offsets,
            vv.indices,
            np.asarray(barycenters, dtype=np.float64),
            np.asarray(v, dtype=np.int64),
            np.asarray(w, dtype=np.int64),
        )
    k = vf.counts[v]
    # slot of w in the ring of v: VV rows of internal vertices align with VF slots
    row = np.repeat(np.arange(v.shape[0]), k)
    slot = np.arange(row.shape[0]) - np.repeat(np.cumsum(k) - k, k)
    ring = vv.indices[vv.offsets[v][row] + slot]
    start = np.zeros(v.shape[0], dtype=np.int64)
    hit = ring == w[row]
    start[row[hit]] = slot[hit]
    shifted = vf.offsets[v][row] + (slot + start[row]) % k[row]
    sign = np.where(slot % 2 == 0, 1.0, -1.0)
    terms = barycenters[vf.indices[shifted]] * sign[:, None]
    return np.stack(
        [np.bincount(row, weights=terms[:, a], minlength=v.shape[0]) for a in range(3)], axis=1
    )


def seed_vertices(
    topology: Topology, barycenters: np.ndarray, seeds: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Eq. (4): w = 2α − β and v = 2β − α for each seed edge (v, w).

    α is the alternating sum over VF(v) started at w, β over VF(w) started at v, so that
    3α = v + 2w and 3β = w + 2v (PAPER-NOTES convention 3; the swapped assignment is wrong).
    """
    v, w = seeds[:, 0], seeds[:, 1]
    alpha = rotated_alternating_sum(topology, barycenters, v, w)
    beta = rotated_alternating_sum(topology, barycenters, w, v)
    return 2.0 * beta - alpha, 2.0 * alpha - beta


# ---------------------------------------------------------------------- propagation, eq. (3)
@dataclass(frozen=True)
class Propagation:
    points: np.ndarray
    known: np.ndarray
    visiting_order: np.ndarray
    face_depth: np.ndarray
    vertex_depth: np.ndarray
    determining_face: np.ndarray
    used: np.ndarray


def propagate(
    topology: Topology,
    barycenters: np.ndarray,
    start_faces: np.ndarray,
    known_points: np.ndarray,
    known: np.ndarray,
    progress: Callable[[float], None] | None = None,
) -> Propagation:
    """Eq. (3) over faces in BFS order from ``start_faces``, vectorized by BFS layer.

    Every face of a layer shares an edge with a face of the previous layer, so at least two
    of its vertices are known; its third, if unknown, is u = 3 b − (sum of the two known).
    A layer is handled in increasing face index; a vertex two faces of the layer could
    give is taken from the smaller index, the other equation left unused.
    """
    faces = topology.faces
    ff = topology.face_faces
    n_f = faces.shape[0]
    points = known_points.copy()
    known = known.copy()
    vertex_depth = np.where(known, 0, -1).astype(np.int64)
    determining_face = np.full(known.shape[0], -1, dtype=np.int64)
    face_depth = np.full(n_f, -1, dtype=np.int64)
    used = np.zeros(n_f, dtype=bool)
    layer = unique(start_faces)
    face_depth[layer] = 0
    order_parts = []
    depth = 0
    visited = 0
    while layer.size:
        order_parts.append(layer)
        visited += layer.size
        tri = faces[layer]
        unknown = ~known[tri]
        n_unknown = unknown.sum(axis=1)
        if np.any(n_unknown > 1):  # cannot happen in an edge-connected BFS
            raise MeshError("eq. (3) propagation reached a face with two unknown vertices")
        one = np.flatnonzero(n_unknown == 1)
        if one.size:
            target = tri[one][unknown[one]]
            # smallest face index wins each vertex (layer is sorted)
            _, first = np.unique(target, return_index=True)
            chosen = one[first]
            vert = target[first]
            ctri = tri[chosen]
            mask = known[ctri]
            known_sum = (points[ctri] * mask[..., None]).sum(axis=1)
            points[vert] = 3.0 * barycenters[layer[chosen]] - known_sum
            known[vert] = True
            vertex_depth[vert] = depth
            determining_face[vert] = layer[chosen]
            used[layer[chosen]] = True
        nxt = ff[layer].ravel()
        nxt = nxt[nxt >= 0]
        nxt = unique(nxt[face_depth[nxt] < 0])
        depth += 1
        face_depth[nxt] = depth
        layer = nxt
        if progress is not None:
            progress(visited / n_f)
    order = np.concatenate(order_parts) if order_parts else np.zeros(0, dtype=np.int64)
    return Propagation(points, known, order, face_depth, vertex_depth, determining_face, used)


# ---------------------------------------------------------------------- least squares, eq. (6)
def least_squares_points(
    topology: Topology,
    barycenters: np.ndarray,
    start: np.ndarray | None = None,
    rtol: float = 1e-14,
    maxiter: int = 2000,
) -> tuple[np.ndarray, dict]:
    """Eq. (6): min ‖N_FV P − B‖ per coordinate, sparse throughout.

    Starts from the exact opposite-vertex solution (or ``start``); if that leaves a
    residual above round-off (B is not exactly a dual), refines with CG on the normal
    equations N_FVᵀ N_FV P = N_FVᵀ B.
    """
    mesh_like = _Operators(topology)
    n_fv = mesh_like.n_fv
    points = solve_from_dual(topology, barycenters) if start is None else start.copy()
    residual = n_fv @ points - barycenters
    scale = max(float(np.ptp(barycenters, axis=0).max(initial=0.0)), np.finfo(float).tiny)
    info: dict = {"cg_iterations": 0, "initial_residual": float(np.abs(residual).max())}
    if np.abs(residual).max() > 1e-13 * scale:
        normal = (n_fv.T @ n_fv).tocsr()
        for axis in range(3):
            rhs = n_fv.T @ barycenters[:, axis]
            count = [0]

            def tick(_x: np.ndarray, count: list[int] = count) -> None:
                count[0] += 1

            solution, _ = spla.cg(
                normal, rhs, x0=points[:, axis], rtol=rtol, maxiter=maxiter, callback=tick
            )
            points[:, axis] = solution
            info["cg_iterations"] += count[0]
    return points, info


class _Operators:
    """N_FV of a bare topology (the dual has no TriMesh; operators need only faces)."""

    def __init__(self, topology: Topology) -> None:
        dummy = TriMesh(
            np.zeros((topology.n_vertices, 3)), topology.faces, validate=False, _topology=topology
        )
        self.n_fv = average_fv(dummy)


# ---------------------------------------------------------------------- driver
def reconstruct(
    dual: DualLike,
    method: Method = "auto",
    seed_edge: tuple[int, int] | None = None,
    progress: Callable[[float], None] | None = None,
    *,
    corner_order: np.ndarray | None = None,
) -> Reconstruction:
    """Rebuild (P, F) from the dual ``(B, G)`` alone by ``method`` (see module docstring).

    Parameters
    ----------
    dual : DualMesh, TriMesh or (points, faces)
        The dual; a mesh stands for its barycentric dual (its points are not used beyond
        B = N_FV P).
    method : {"auto", "paper", "stable", "least-squares"}
        ``paper``: eq. (4) at one seed edge, then eq. (3) face by face (Sec. 4.2);
        ``stable``: seeds at every odd–odd edge; ``least-squares``: eq. (6) without a
        seed; ``auto``: ``stable`` when every component has a seed, else least squares.
    seed_edge : (v, w), optional
        The seed of ``paper`` (default: the first odd–odd internal edge).
    progress : callable, optional
        Called with a fraction in [0, 1].
    corner_order : (nF, 3) array_like of int, optional
        Faces whose corner order the recovered faces take (the input mesh's, when it is at
        hand): each recovered face that is the same oriented triangle is rotated to start
        at the same vertex. The dual does not store which corner came first, so by default
        a face may start at another corner (:mod:`core.reconstruction.corner_order`).

    Returns
    -------
    Reconstruction
        ``points`` (nV, 3) and ``faces`` (nF, 3), fresh arrays; ``reconstructed`` says
        whether they are *the* mesh with this dual, ``reason`` why not.

    Examples
    --------
    >>> from mesh_duality.core import dual_mesh, icosphere, reconstruct, uv_torus
    >>> sphere = icosphere(1)
    >>> result = reconstruct(dual_mesh(sphere), "least-squares")
    >>> bool(result.reconstructed), bool(abs(result.points - sphere.points).max() < 1e-12)
    (True, True)
    >>> reconstruct(uv_torus(6, 3)).kernel.dimension  # 3-colourable: a family shares the dual
    2
    >>> same = reconstruct(dual_mesh(sphere), corner_order=sphere.faces)
    >>> bool((same.faces == sphere.faces).all())  # the input's corners, face by face
    True
    """
    dual = as_dual(dual, "reconstruct")
    if method not in METHODS:
        raise ParameterError(f"unknown method {method!r}; choose one of {', '.join(METHODS)}")
    t0 = time.perf_counter()
    topology = dual_topology(dual)
    b = np.asarray(dual.barycenters)
    seeds_all = odd_odd_edges(topology)
    comp_of_face = topology.face_components
    n_comp = topology.n_components
    seed_faces = topology.edge_faces[edge_ids(topology, seeds_all), 0]
    seeded_components = unique(comp_of_face[seed_faces])
    # two adjacent odd internal vertices force every kernel vector to 0 on their component
    # (PAPER-NOTES errata), so the combinatorial count is only needed where seeds are missing
    kernel = (
        zero_kernel(topology) if seeded_components.shape[0] == n_comp else kernel_info(topology)
    )
    if method == "auto":
        method = "stable" if seeded_components.shape[0] == n_comp else "least-squares"

    n_v = topology.n_vertices
    details: dict = {}
    reason: str | None = None
    seeds = np.zeros((0, 2), dtype=np.int64)
    order = np.zeros(0, dtype=np.int64)
    face_depth = np.full(topology.n_faces, -1, dtype=np.int64)
    vertex_depth = np.full(n_v, -1, dtype=np.int64)
    determining = np.full(n_v, -1, dtype=np.int64)
    used = np.zeros(topology.n_faces, dtype=bool)
    steps: int | None = None
    face_residual: np.ndarray | None = None

    if method in ("paper", "stable"):
        seeds = choose_seeds(topology, seeds_all, method, seed_edge)
        if seeds.shape[0] == 0:
            points = np.zeros((n_v, 3))
            determined = np.zeros(n_v, dtype=bool)
            reason = NO_SEED_REASON
        else:
            sv, sw = seed_vertices(topology, b, seeds)
            known_points = np.zeros((n_v, 3))
            known = np.zeros(n_v, dtype=bool)
            # several seeds may share a vertex: the first (smallest edge) gives it
            both = np.concatenate([seeds[:, 0], seeds[:, 1]])
            vals = np.concatenate([sv, sw])
            _, first = np.unique(both, return_index=True)
            known_points[both[first]] = vals[first]
            known[both[first]] = True
            start_faces = topology.edge_faces[edge_ids(topology, seeds), 0]
            prop = propagate(topology, b, start_faces, known_points, known, progress)
            points, determined = prop.points, prop.known
            order, face_depth = prop.visiting_order, prop.face_depth
            vertex_depth, determining, used = prop.vertex_depth, prop.determining_face, prop.used
            steps = int(order.shape[0])
            if method == "stable" and determined[topology.is_referenced].all():
                face_residual = _face_residuals(topology, b, points)
                before = float(face_residual.max(initial=0.0))
                details["residual_before_polish"] = before
                scale = _diagonal(b)
                if not before <= 1e-3 * scale:  # garbage (or overflow): start afresh
                    points = solve_from_dual(topology, b)
                    details["polish"] = "replaced"
                    face_residual = None
                elif before > POLISH_ABOVE * scale:  # one step of iterative refinement
                    points = points + solve_from_dual(topology, b - _n_fv_apply(topology, points))
                    details["polish"] = "refined"
                    face_residual = None
            unseeded = n_comp - unique(comp_of_face[start_faces]).shape[0]
            if unseeded:
                reason = f"{unseeded} face-connected components have no seed: {NO_SEED_REASON}"
    else:
        points, info = least_squares_points(topology, b)
        determined = topology.is_referenced.copy()
        details.update(info)

    if not determined.all():
        points = np.where(determined[:, None], points, 0.0)
        face_residual = None
    residual_faces = np.all(determined[topology.faces], axis=1)
    if face_residual is None:
        face_residual = _face_residuals(topology, b, points)
    residual = float(face_residual[residual_faces].max(initial=0.0))
    diag = _diagonal(b)  # (the result's own diagonal grows with a diverging result)
    relative = residual / max(diag, np.finfo(float).tiny)
    unused = np.where(~used & (face_depth >= 0), face_residual, np.nan)
    if reason is None and not np.isfinite(relative):
        reason = "unstable: round-off overflowed during eq. (3) propagation"
    if reason is None and kernel.dimension > 0:
        reason = kernel_reason(kernel)
    if reason is None and relative > EXACT_TOLERANCE:
        depth = int(face_depth.max(initial=0))
        reason = (
            f"unstable: face equations violated by {relative:.3g} of the bounding-box diagonal "
            f"after {depth} BFS layers (eq. (3) amplifies round-off)"
            if method == "paper"
            else f"residual {relative:.3g} of the bounding-box diagonal: B is not exactly a dual"
        )
    if not np.all(np.isfinite(points)):
        points = np.nan_to_num(points, nan=0.0, posinf=0.0, neginf=0.0)
    faces = topology.faces.copy()  # the caller's own array, not the cached F
    if corner_order is not None:
        faces = match_corner_order(faces, _corner_reference(corner_order, faces.shape))[0]
    return Reconstruction(
        method=method,
        points=points,
        faces=faces,
        determined=determined,
        reconstructed=reason is None,
        reason=reason,
        seed_edges=seeds,
        visiting_order=order,
        face_depth=face_depth,
        vertex_depth=vertex_depth,
        determining_face=determining,
        unused_residuals=unused,
        residual=residual if np.isfinite(residual) else float("inf"),
        relative_residual=relative if np.isfinite(relative) else float("inf"),
        kernel=kernel,
        steps=steps,
        seconds=time.perf_counter() - t0,
        details=details,
    )


def _corner_reference(corner_order: object, shape: tuple[int, ...]) -> np.ndarray:
    """``corner_order`` as an int array of the recovered faces' shape, or a ParameterError."""
    try:
        reference = np.asarray(corner_order, dtype=np.int64)
    except (TypeError, ValueError):
        raise ParameterError(
            f"corner_order must be an (nF, 3) array of vertex indices, got "
            f"{type(corner_order).__name__}"
        ) from None
    if reference.shape != shape:
        raise ParameterError(
            f"corner_order must have the recovered faces' shape {shape}, got {reference.shape}"
        )
    return reference


def edge_ids(topology: Topology, pairs: np.ndarray) -> np.ndarray:
    e = topology.edges
    n = topology.n_vertices
    keys = e[:, 0] * n + e[:, 1]
    lo, hi = np.minimum(pairs[:, 0], pairs[:, 1]), np.maximum(pairs[:, 0], pairs[:, 1])
    ids = np.searchsorted(keys, lo * n + hi)
    ids = np.minimum(ids, max(keys.shape[0] - 1, 0))
    if pairs.shape[0] and np.any(keys[ids] != lo * n + hi):
        raise ParameterError("a seed edge is not an edge of the mesh")
    return ids


def choose_seeds(
    topology: Topology, seeds_all: np.ndarray, method: str, seed_edge: tuple[int, int] | None
) -> np.ndarray:
    if seed_edge is not None:
        v, w = int(seed_edge[0]), int(seed_edge[1])
        pair = np.array([[v, w]], dtype=seeds_all.dtype)
        # unordered pairs: (v, w) and (w, v) are the same edge
        same = np.all(np.sort(seeds_all, axis=1) == np.sort(pair, axis=1), axis=1)
        if not same.any():
            raise NotReconstructibleError(
                f"seed edge ({v}, {w}) is not an edge of two internal odd-valence vertices"
            )
        # the given seed first (in the given order), then every other one, each edge once
        return pair if method == "paper" else np.vstack([pair, seeds_all[~same]])
    if seeds_all.shape[0] == 0:
        return seeds_all
    if method == "stable":
        return seeds_all
    # paper: the lexicographically smallest seed of each face-connected component
    comp = topology.face_components[topology.edge_faces[edge_ids(topology, seeds_all), 0]]
    _, first = np.unique(comp, return_index=True)
    return seeds_all[np.sort(first)]


def _n_fv_apply(topology: Topology, points: np.ndarray) -> np.ndarray:
    """N_FV P: the barycenter of every face."""
    f = topology.faces
    return (points[f[:, 0]] + points[f[:, 1]] + points[f[:, 2]]) / 3.0


def _face_residuals(topology: Topology, b: np.ndarray, points: np.ndarray) -> np.ndarray:
    """‖b_f − (p_i + p_j + p_k)/3‖ per face."""
    return row_norms(b - _n_fv_apply(topology, points))


def _diagonal(points: np.ndarray) -> float:
    if points.shape[0] == 0:
        return 0.0
    lo, hi = numeric.column_bounds(points)
    return numeric.norm(hi - lo)
