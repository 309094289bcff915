"""The numbers behind each claim of the paper, measured on one mesh (no verdicts here).

:class:`Measurements` computes, once and only when asked, what several claims share (the
dual, F recovered from G, the odd–odd seeds, the kernel of N_FV, the reconstructions of
eqs. (3)–(4) and (6)). Each ``measure_*`` function returns the evidence of one claim: a
dict of plain numbers, booleans and strings that :mod:`core.claims.judges` turns into a
verdict. Nothing here reads a clock: costs are operation counts, so the same mesh always
gives the same evidence (wall-clock timings are in ``benchmarks/bench_claims_scaling.py``).

Norms (PAPER-NOTES convention 9): vertex errors are Euclidean per vertex, relative to the
bounding-box diagonal; mesh differences are Frobenius norms of n×3 matrices; operator norms
are spectral. χ of the dual uses convention 6 (interior dual edges, one closed dual face
per internal vertex).

Costs are counted on a scaling pair (:func:`scaling_meshes`): the mesh (or a face-connected
patch of it, :data:`SCALING_FACE_CAP` faces at most) and its midpoint subdivision, 4× the
faces. The reconstruction's count is its face visits; the least-squares solver's is its
sparse work in units of nnz(N_FV) (one pass for the opposite-vertex integration and the
residual, one per CG iteration on N_FVᵀ N_FV).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import cached_property
from typing import Any

import numpy as np

from .. import generators, operators
from ..dual import DualMesh, dual_mesh
from ..errors import MeshError, NotReconstructibleError, ParameterError
from ..mesh import TriMesh
from ..numeric import row_norms, unique
from ..reconstruction.methods import (
    EXACT_TOLERANCE,
    Reconstruction,
    dual_topology,
    least_squares_points,
    odd_odd_edges,
    propagate,
    reconstruct,
)
from ..reconstruction.noise import PAPER_EPSILON, noise_propagation
from ..reconstruction.null_space import KernelInfo, kernel_info
from ..reconstruction.regularized import smallest_singular_value
from ..smoothing.transfer import dual_taubin_gap, parameter_claims, storage_claim
from ..theorem import theorem1_residuals
from ..topology import Topology

ROUND_OFF = float(np.finfo(float).eps)
SCALING_FACE_CAP = 16_000
"""At most this many faces in the smaller mesh of a scaling pair (the larger has 4×)."""
SCALING_MIN_FACES = 2_000
"""A smaller mesh is subdivided up to this many faces first, so that both meshes of the
pair are large enough for their counts to show how the work grows."""
NOISE_FACTOR = 10.0
"""The noise claim runs the experiment at e and at this × e."""
LSQ_NOISE_SIGMA = 1e-9
"""σ of the least-squares noise measurement, relative to the bounding-box diagonal."""
GAP_ITERATIONS = 20
"""k = 1..K for the measured gap between eq. (8) and Taubin smoothing."""


def check_parameters(lam: float, mu: float) -> None:
    """Refuse λ, μ that the formulas of Sec. 5 cannot take (non-finite or zero)."""
    if not (math.isfinite(lam) and math.isfinite(mu)) or lam == 0 or mu == 0:
        raise ParameterError(f"λ and μ must be finite and non-zero, got λ={lam}, μ={mu}")


def patch(mesh: TriMesh, n_faces: int) -> TriMesh | None:
    """A face-connected piece of ``mesh`` of at most ``n_faces`` faces (whole BFS layers
    around face 0), or None when no such piece is a valid manifold mesh."""
    ff = mesh.face_faces
    depth = np.full(mesh.n_faces, -1, dtype=np.int64)
    layer = np.array([0])
    depth[0] = 0
    sizes = [1]
    d = 0
    while layer.size and sum(sizes) < n_faces:
        nxt = ff[layer].ravel()
        nxt = unique(nxt[nxt >= 0])
        nxt = nxt[depth[nxt] < 0]
        d += 1
        depth[nxt] = d
        sizes.append(int(nxt.size))
        layer = nxt
    cumulative = np.cumsum(sizes)
    for last in range(int(np.searchsorted(cumulative, n_faces, side="right")) - 1, 0, -1):
        chosen = np.flatnonzero((depth >= 0) & (depth <= last))
        faces = mesh.faces[chosen]
        used, inverse = np.unique(faces, return_inverse=True)
        try:
            return TriMesh(mesh.points[used], inverse.reshape(-1, 3))
        except MeshError:  # a bow-tie where the front met itself: try a smaller ball
            continue
    return None


def scaling_meshes(mesh: TriMesh) -> tuple[TriMesh, TriMesh, str] | None:
    """(small, its midpoint subdivision with 4× the faces, how small was chosen), or None
    if ``mesh`` is too large and no face-connected patch of it is a valid mesh."""
    if mesh.n_faces < SCALING_MIN_FACES:
        levels = math.ceil(math.log(SCALING_MIN_FACES / mesh.n_faces, 4))
        small = generators.subdivide(mesh, levels)
        how = f"the mesh subdivided {levels}× ({small.n_faces} faces)"
    elif mesh.n_faces <= SCALING_FACE_CAP:
        small, how = mesh, "the mesh"
    else:
        piece = patch(mesh, SCALING_FACE_CAP)
        if piece is None:
            return None
        small = piece
        how = f"a face-connected patch of {small.n_faces} faces"
    return small, generators.subdivide(small, 1), how


def log_slope(count_small: float, count_big: float, n_small: int, n_big: int) -> float:
    """log(count_big / count_small) / log(n_big / n_small): 1 for linear growth, 3 cubic."""
    if count_small <= 0 or count_big <= 0 or n_big <= n_small:
        return float("nan")
    return float(np.log(count_big / count_small) / np.log(n_big / n_small))


def propagation_arguments(mesh: TriMesh) -> tuple:
    """Arguments of :func:`core.reconstruction.methods.propagate` for eq. (3) over every face of
    ``mesh``, seeded at face 0 with its first two vertices given (so that a subdivided mesh
    without an odd–odd edge can be measured too: the visit is what costs, not eq. (4))."""
    topo = mesh.topology
    _ = topo.face_faces
    known = np.zeros(mesh.n_vertices, dtype=bool)
    known[mesh.faces[0, :2]] = True
    seeded = np.where(known[:, None], mesh.points, 0.0)
    return topo, mesh.face_barycenters, np.array([0]), seeded, known


class Measurements:
    """Everything the claims share on one mesh, computed once and only when asked for."""

    def __init__(
        self, mesh: TriMesh, lam: float, mu: float, gap_iterations: int = GAP_ITERATIONS
    ) -> None:
        self.mesh = mesh
        self.lam = float(lam)
        self.mu = float(mu)
        self.gap_iterations = int(gap_iterations)

    # ---------------------------------------------------------------- combinatorics
    @cached_property
    def dual(self) -> DualMesh:
        return dual_mesh(self.mesh)

    @cached_property
    def topology(self) -> Topology:
        """F recovered from the dual's G (the reconstruction's own view of the mesh)."""
        return dual_topology(self.dual)

    @cached_property
    def diagonal(self) -> float:
        return max(self.mesh.bounding_box_diagonal, np.finfo(float).tiny)

    @cached_property
    def n_internal(self) -> int:
        return int(self.mesh.internal_vertices.shape[0])

    @cached_property
    def seeds(self) -> np.ndarray:
        """(s, 2) odd–odd internal edges: where eq. (4) applies."""
        return odd_odd_edges(self.topology)

    @cached_property
    def internal_edges(self) -> int:
        """Edges whose two ends are internal vertices (where eq. (4) could be tried)."""
        internal = ~self.topology.is_boundary_vertex & self.topology.is_referenced
        e = self.topology.edges
        return int(np.count_nonzero(internal[e[:, 0]] & internal[e[:, 1]]))

    @cached_property
    def components_without_seed(self) -> int:
        topo = self.topology
        seeded = np.zeros(topo.n_components, dtype=bool)
        if self.seeds.shape[0]:
            vf = topo.vertex_faces
            first_face = vf.indices[vf.offsets[self.seeds[:, 0]]]
            seeded[topo.face_components[first_face]] = True
        return int(np.count_nonzero(~seeded))

    @cached_property
    def kernel(self) -> KernelInfo:
        return kernel_info(self.topology)

    @cached_property
    def sigma_min(self) -> float | None:
        """σ_min(N_FV) (None above the size where it is computed)."""
        return smallest_singular_value(self.topology)

    # ---------------------------------------------------------------- reconstructions
    def max_error(self, rec: Reconstruction) -> float:
        """Max ‖p_i − p̃_i‖ over the vertices the method determined (an unreferenced vertex
        is in no face, so no method determines it, and it counts for nothing)."""
        ok = rec.determined & self.topology.is_referenced
        err = row_norms(rec.points[ok] - self.mesh.points[ok])
        value = float(err.max(initial=0.0))
        return value if np.isfinite(value) else float("inf")

    @cached_property
    def paper(self) -> Reconstruction | None:
        """Eqs. (3)–(4) as written: one seed per component (None without any seed)."""
        if self.seeds.shape[0] == 0:
            return None
        return reconstruct(self.dual, "paper")

    @cached_property
    def stable(self) -> Reconstruction | None:
        """Eqs. (3)–(4) from every odd–odd seed at once (short BFS), polished."""
        if self.seeds.shape[0] == 0:
            return None
        return reconstruct(self.dual, "stable")

    @cached_property
    def least_squares(self) -> Reconstruction:
        return reconstruct(self.dual, "least-squares")

    # ---------------------------------------------------------------- operation counts
    @cached_property
    def scaling_meshes(self) -> tuple[TriMesh, TriMesh, str] | None:
        return scaling_meshes(self.mesh)

    def _scaling_counts(
        self, count: Callable[[TriMesh], dict[str, int]], work: str, size: str, ratio: str
    ) -> dict[str, Any]:
        """``count`` on the small and the big scaling mesh (keys ending ``_small``, ``_big``),
        the ``ratio`` big/small of ``work`` and its log–log ``slope`` against ``size``."""
        meshes = self.scaling_meshes
        if meshes is None:
            return {"measured": False}
        small, big, how = meshes
        out: dict[str, Any] = {"measured": True, "small_mesh": how}
        for name, mesh in (("small", small), ("big", big)):
            out.update({f"{key}_{name}": value for key, value in count(mesh).items()})
        out[ratio] = out[f"{work}_big"] / max(out[f"{work}_small"], 1)
        out["slope"] = log_slope(
            out[f"{work}_small"], out[f"{work}_big"], out[f"{size}_small"], out[f"{size}_big"]
        )
        return out

    @cached_property
    def propagation_counts(self) -> dict[str, Any]:
        """Face visits and BFS layers of eq. (3) over the small and the big mesh."""

        def count(mesh: TriMesh) -> dict[str, int]:
            prop = propagate(*propagation_arguments(mesh))
            return {
                "faces": int(mesh.n_faces),
                "visits": int(prop.visiting_order.shape[0]),
                "layers": int(prop.face_depth.max(initial=0)) + 1,
            }

        return self._scaling_counts(count, "visits", "faces", "visit_ratio")

    @cached_property
    def least_squares_counts(self) -> dict[str, Any]:
        """Sparse work of eq. (6) by core's least squares on the small and the big mesh,
        in units of nnz(N_FV): 1 + the CG iterations (0 when B is exactly a dual)."""

        def count(mesh: TriMesh) -> dict[str, int]:
            topo = Topology(mesh.faces, mesh.n_vertices)
            _, info = least_squares_points(topo, mesh.face_barycenters)
            nnz = int(operators.average_fv(mesh).nnz)
            iterations = int(info.get("cg_iterations", 0))
            return {
                "vertices": int(mesh.n_vertices),
                "nnz_fv": nnz,
                "cg_iterations": iterations,
                "work": nnz * (1 + iterations),
            }

        return self._scaling_counts(count, "work", "vertices", "work_ratio")


# ---------------------------------------------------------------------------- per claim
def measure_theorem1(m: Measurements) -> dict[str, Any]:
    """Eqs. (1)–(2) residuals at every internal vertex, and with the fan started one late."""
    res = theorem1_residuals(m.mesh)
    odd = res.valence % 2 == 1
    trap = theorem1_residuals(m.mesh, start=1)
    return {
        "internal_vertices": int(res.vertices.shape[0]),
        "even_valence": int(np.count_nonzero(~odd)),
        "odd_valence": int(np.count_nonzero(odd)),
        "max_relative_residual": res.max_relative,
        "max_relative_residual_even": float(res.relative_residual[~odd].max(initial=0.0)),
        "max_relative_residual_odd": float(res.relative_residual[odd].max(initial=0.0)),
        "wrong_start_max_relative_residual": float(
            trap.relative_residual[trap.valence % 2 == 1].max(initial=0.0)
        ),
    }


def measure_theorem2(m: Measurements) -> dict[str, Any]:
    """Theorem 2's hypothesis, the seeds, the kernel and whether eqs. (3)–(4) rebuild M."""
    paper, stable = m.paper, m.stable
    rebuilt = bool(
        stable is not None
        and stable.reconstructed
        and paper is not None
        and paper.steps == m.mesh.n_faces
        and bool(paper.determined[m.topology.is_referenced].all())
    )
    return {
        "internal_vertices": m.n_internal,
        "hypothesis_holds": m.n_internal >= 2,
        "odd_odd_internal_edges": int(m.seeds.shape[0]),
        "components": int(m.topology.n_components),
        "components_without_seed": m.components_without_seed,
        "kernel_dimension": int(m.kernel.dimension),
        "steps": None if paper is None else paper.steps,
        "n_faces": int(m.mesh.n_faces),
        "max_vertex_error_relative": None if stable is None else m.max_error(stable) / m.diagonal,
        "reconstructed_by_eqs_3_4": rebuilt,
    }


def measure_eq4_seed(m: Measurements) -> dict[str, Any]:
    """Odd–odd internal edges (eq. 4's seeds) and the components that have none."""
    topo = m.topology
    internal = ~topo.is_boundary_vertex & topo.is_referenced
    odd = internal & (topo.vertex_valence % 2 == 1)
    return {
        "odd_odd_internal_edges": int(m.seeds.shape[0]),
        "internal_edges": m.internal_edges,
        "odd_internal_vertices": int(np.count_nonzero(odd)),
        "components_without_seed": m.components_without_seed,
        "first_seed_edge": m.seeds[0].tolist() if m.seeds.shape[0] else None,
    }


def measure_footnote2(m: Measurements) -> dict[str, Any]:
    """Internal vertices of even valence, the ones footnote 2 would split."""
    topo = m.topology
    internal = ~topo.is_boundary_vertex & topo.is_referenced
    even = internal & (topo.vertex_valence % 2 == 0)
    # the footnote's new vertex is the midpoint of the edge opposite v in f_{n1}:
    # (a + c)/2 = (3 b − v)/2 needs v itself, the unknown eq. (4) is solving for
    return {
        "even_internal_vertices": int(np.count_nonzero(even)),
        "dual_only": False,
        "needs": "the primal position v (midpoint (a + c)/2 = (3b − v)/2)",
    }


def measure_genus(m: Measurements) -> dict[str, Any]:
    """χ of the mesh and of its dual (convention 6)."""
    return {
        "chi_primal": int(m.mesh.euler_characteristic),
        "chi_dual": int(m.dual.euler_characteristic),
        "n_dual_vertices": int(m.dual.n_dual_vertices),
        "n_dual_edges": int(m.dual.n_dual_edges),
        "n_dual_faces_closed": int(m.dual.n_closed_dual_faces),
        "n_boundary_edges": int(m.mesh.boundary_edges.shape[0]),
        "counting": "convention 6: interior dual edges, one closed dual face per internal vertex",
    }


def measure_linear_cost(m: Measurements) -> dict[str, Any]:
    """Steps of eqs. (3)–(4) on the mesh, whether each face is visited once, and the face
    visits on the scaling pair."""
    paper = m.paper
    counts = m.propagation_counts
    once = None
    if paper is not None:
        order = paper.visiting_order
        once = bool(order.shape[0] == m.mesh.n_faces and unique(order).shape[0] == order.shape[0])
    return {
        "steps": None if paper is None else paper.steps,
        "n_faces": int(m.mesh.n_faces),
        "each_face_once": once,
        **{f"scaling_{k}": v for k, v in counts.items()},
    }


def measure_eq3_stability(m: Measurements) -> dict[str, Any]:
    """Round-off of eqs. (3)–(4) on exact input, in units of ε·diagonal, and its growth per
    BFS ring (exp of the slope of log(max error) over the depth)."""
    paper = m.paper
    if paper is None:
        return {"odd_odd_internal_edges": 0}
    err = row_norms(paper.points - m.mesh.points)
    determined = paper.determined & m.topology.is_referenced
    err = np.where(determined & np.isfinite(err), err, np.where(determined, np.inf, 0.0))
    max_error = float(err.max(initial=0.0))
    vdepth = paper.vertex_depth
    ok = (vdepth >= 0) & np.isfinite(err) & determined
    per_depth = np.zeros(int(vdepth.max(initial=0)) + 1)
    np.maximum.at(per_depth, vdepth[ok], err[ok])
    nonzero = np.flatnonzero(per_depth > 0)
    growth = (
        float(np.exp(np.polyfit(nonzero, np.log(per_depth[nonzero]), 1)[0]))
        if nonzero.shape[0] >= 3
        else float("nan")
    )
    return {
        "max_vertex_error": max_error,
        "bounding_box_diagonal": float(m.diagonal),
        "amplification": max_error / (ROUND_OFF * m.diagonal),
        "max_bfs_depth": int(paper.face_depth.max(initial=0)),
        "round_off_growth_per_ring": growth,
        "stable_method_max_error": m.max_error(m.stable) if m.stable is not None else None,
    }


def measure_noise(m: Measurements) -> dict[str, Any]:
    """Sec. 4.3's experiment (seeds moved by e on x, y, z) at e and at NOISE_FACTOR × e."""
    e = PAPER_EPSILON
    try:
        low = noise_propagation(m.mesh, "seeds", epsilon=e)
        high = noise_propagation(m.mesh, "seeds", epsilon=NOISE_FACTOR * e)
    except NotReconstructibleError:
        return {"odd_odd_internal_edges": int(m.seeds.shape[0])}
    ratio = high.c_v / low.c_v if low.c_v > 0 else float("nan")
    depth = low.max_bfs_depth
    return {
        "epsilon": e,
        "noise_factor": NOISE_FACTOR,
        "max_d_v": low.c_v,
        f"max_d_v_at_{NOISE_FACTOR:g}e": high.c_v,
        "ratio": ratio,
        "linear_in_e": bool(np.isfinite(ratio) and abs(ratio / NOISE_FACTOR - 1.0) < 1e-6),
        "apparent_power": (
            math.log(ratio) / math.log(NOISE_FACTOR)
            if np.isfinite(ratio) and ratio > 0
            else float("nan")
        ),
        "multiplier": low.c_v / e,
        "max_bfs_depth": depth,
        "growth_per_ring": low.growth_per_ring,
        "e_to_the_k": e**depth,
    }


def measure_lsq_cost(m: Measurements) -> dict[str, Any]:
    """The sparse work of core's least squares (6) on the scaling pair."""
    return {
        **{f"scaling_{k}": v for k, v in m.least_squares_counts.items()},
        "solver": "core.reconstruction.methods.least_squares_points: spanning-tree integration, "
        "CG on the normal equations when B is not exactly a dual",
    }


def measure_lsq_approximate(m: Measurements) -> dict[str, Any]:
    """The kernel of N_FV and how far the least-squares solution (6) is from M."""
    ls = m.least_squares
    return {
        "kernel_dimension": int(m.kernel.dimension),
        "max_vertex_error_relative": m.max_error(ls) / m.diagonal,
        "exact": bool(ls.reconstructed),
        "tolerance": EXACT_TOLERANCE,
    }


def measure_lsq_noise(m: Measurements) -> dict[str, Any]:
    """Gaussian noise on every dual vertex through least squares (6) and, with a seed,
    through eqs. (3)–(4); the operator bound 1/σ_min(N_FV)."""
    sigma = LSQ_NOISE_SIGMA * m.diagonal
    lsq = noise_propagation(m.mesh, "all", sigma=sigma, method="least-squares")
    paper = (
        noise_propagation(m.mesh, "all", sigma=sigma, method="paper") if m.seeds.shape[0] else None
    )
    return {
        "sigma": sigma,
        "sigma_relative_to_diagonal": LSQ_NOISE_SIGMA,
        "least_squares_max_d_v": lsq.c_v,
        "least_squares_amplification": lsq.amplification,
        "kernel_dimension": int(m.kernel.dimension),
        "operator_bound": None if not m.sigma_min else 1.0 / m.sigma_min,
        "paper_amplification": None if paper is None else paper.amplification,
    }


def measure_taubin_rule(m: Measurements) -> dict[str, Any]:
    """Taubin's order −μ > λ > 0 and the pass-band rule 1/λ + 1/μ = 0.1."""
    check_parameters(m.lam, m.mu)
    pc = parameter_claims(m.lam, m.mu)
    order, passband = pc.claim("taubin_order"), pc.claim("passband_rule")
    return {
        "lambda": m.lam,
        "mu": m.mu,
        "minus_mu_minus_lambda": order.value,
        "order_holds": order.holds,
        "k_pb": pc.k_pb,
        "passband_target": 0.1,
        "passband_holds": passband.holds,
    }


def measure_g_bound(m: Measurements) -> dict[str, Any]:
    """g(λ, μ), g − 1 without cancellation, t̄ and whether it is the parabola's maximum."""
    check_parameters(m.lam, m.mu)
    pc = parameter_claims(m.lam, m.mu)
    return {
        "lambda": m.lam,
        "mu": m.mu,
        "g": pc.g,
        "g_minus_one": pc.g_minus_one,
        "t_bar": pc.t_bar,
        "t_bar_is_maximum": pc.t_bar_is_maximum,
        "t_bar_in_0_1": bool(0.0 < pc.t_bar < 1.0),
        "premise_holds": bool(abs(m.lam) < 1 and abs(m.mu) < 1),
    }


def measure_convergence(m: Measurements) -> dict[str, Any]:
    """The gap between eq. (8) and Taubin for k = 1..K next to the paper's bound."""
    check_parameters(m.lam, m.mu)
    gap = dual_taubin_gap(m.mesh, m.lam, m.mu, iterations=m.gap_iterations, backend="numpy")
    k_min = int(np.argmin(gap.gap))
    return {
        "lambda": m.lam,
        "mu": m.mu,
        "iterations": m.gap_iterations,
        "gap_first": float(gap.gap[0]),
        "gap_last": float(gap.gap[-1]),
        "gap_min": float(gap.gap[k_min]),
        "k_of_gap_min": int(gap.iterations[k_min]),
        "bound_first": float(gap.bound[0]),
        "bound_last": float(gap.bound[-1]),
        "bound_holds": bool(np.all(gap.gap <= gap.bound)),
        "bound_tends_to_zero": bool(gap.g < 1.0 and gap.g_bar < 1.0),
        "g": gap.g,
        "norm_fv": gap.norm_fv,
        "norm_vf": gap.norm_vf,
        "norms": "Frobenius for the gap, spectral for N_FV and N_VF",
    }


def measure_storage(m: Measurements) -> dict[str, Any]:
    """Non-zeros of N_FF, N_VV, N_FV and N_VF (Sec. 5.1)."""
    st = storage_claim(m.mesh)
    nff = operators.average_ff(m.mesh)
    per_row = np.diff(nff.indptr)
    return {
        "nnz_ff": st.nnz_ff,
        "nnz_vv": st.nnz_vv,
        "nnz_fv": st.nnz_fv,
        "nnz_vf": st.nnz_vf,
        "rows_ff": int(nff.shape[0]),
        "rows_vv": int(m.mesh.n_vertices),
        "max_nnz_per_row_ff": int(per_row.max(initial=0)),
        "eq8_total_nnz": st.nnz_ff + st.nnz_fv + st.nnz_vf,
    }
