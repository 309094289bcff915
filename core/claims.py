"""The paper's claims, each measured on a mesh: one registry for the CLI, the GUI and figures.

Every statement of the paper that PAPER-NOTES lists as an erratum, and the results it
builds on, is a :class:`Claim` with the paper's words, the GUI tab that shows it and a
judge that measures it with the rest of ``core``. :func:`check_claims` runs them on one
mesh (and one λ, μ) and returns a :class:`ClaimResult` per claim:

``holds``
    the statement is true on this mesh (it may still fail on others: the errata give
    counter-examples, e.g. icosphere(2) for Theorem 2);
``fails``
    the statement is false on this mesh — including where its stated hypothesis holds
    but its conclusion does not (Theorem 2's "at least two internal vertices" holds on
    an icosphere, which eqs. (3)–(4) cannot rebuild);
``not_applicable``
    the statement says nothing about this mesh (no internal vertex, no seed for eq. (4),
    |λ| ≥ 1 where the claim assumes |λ| < 1, …).

Norms (PAPER-NOTES convention 9): vertex errors are Euclidean per vertex, relative to the
bounding-box diagonal; mesh differences are Frobenius norms of n×3 matrices; operator
norms are spectral. χ of the dual uses convention 6 (interior dual edges, one closed dual
face per internal vertex). Costs are judged from operation counts and from a scaling run
timed here: the mesh (or a face-connected patch of it, :data:`SCALING_FACE_CAP` faces at
most) against its midpoint subdivision, 4× the faces; a time ratio near 4 is linear, near
64 cubic, and the log–log slope is reported.

Examples
--------
>>> from core import generators
>>> results = check_claims(generators.icosphere(2), ids=("eq4_seed", "taubin_rule"))
>>> {name: r.verdict for name, r in results.items()}
{'eq4_seed': 'fails', 'taubin_rule': 'fails'}
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, Literal

import numpy as np

from core import generators, operators
from core.dual import DualMesh, dual_mesh
from core.errors import MeshError, NotReconstructibleError, ParameterError
from core.kernel import KernelInfo, kernel_info
from core.mesh import TriMesh
from core.noise import PAPER_EPSILON, noise_propagation
from core.numeric import row_norms, unique
from core.reconstruct import (
    EXACT_TOLERANCE,
    Reconstruction,
    dual_topology,
    least_squares_points,
    odd_odd_edges,
    propagate,
    reconstruct,
)
from core.regularized import smallest_singular_value
from core.smoothing import PAPER_LAMBDA, PAPER_MU
from core.theorem import theorem1_residuals
from core.topology import Topology
from core.transfer import dual_taubin_gap, parameter_claims, storage_claim

Verdict = Literal["holds", "fails", "not_applicable"]
VERDICTS: tuple[str, ...] = ("holds", "fails", "not_applicable")
View = Literal["mesh", "reconstruction", "noise", "smoothing", "inspector"]
VIEWS: tuple[str, ...] = ("mesh", "reconstruction", "noise", "smoothing", "inspector")

ROUND_OFF = float(np.finfo(float).eps)
THEOREM1_TOLERANCE = 1e-10
"""Eqs. (1)–(2) hold when every residual is below this × the bounding-box diagonal."""
STABLE_PER_RING = 10.0
"""Eq. (3) counts as stable when its error stays below this × (BFS depth) × ε·diagonal:
round-off that accumulates additively, ring after ring, as a stable recurrence allows."""
LINEAR_SLOPE_MAX = 1.5
"""Measured log–log time slope below which a cost counts as linear (1 = linear)."""
CUBIC_SLOPE_MIN = 2.5
"""Measured log–log time slope above which the least-squares cost counts as cubic."""
SCALING_FACE_CAP = 16_000
"""At most this many faces in the smaller mesh of a scaling run (the larger has 4×)."""
SCALING_MIN_FACES = 2_000
"""A smaller mesh is subdivided up to this many faces first: below it, fixed overheads
(Python calls, allocation) hide how the work grows."""
NOISE_FACTOR = 10.0
"""The noise claim runs the experiment at e and at this × e."""
TIMING_REPEATS = 3
"""Rounds of a scaling run; the best time of each size is kept."""
LSQ_NOISE_SIGMA = 1e-9
"""σ of the least-squares noise measurement, relative to the bounding-box diagonal."""
GAP_ITERATIONS = 20
"""k = 1..K for the measured gap between eq. (8) and Taubin smoothing."""


@dataclass(frozen=True)
class ClaimResult:
    """One claim measured on one mesh.

    Attributes
    ----------
    id : str
        Registry key, e.g. ``"theorem2_condition"``.
    title : str
        A short name for tables, e.g. "Theorem 2's condition".
    verdict : {"holds", "fails", "not_applicable"}
    statement : str
        The paper's words, short.
    source : str
        Where the paper says it (section, equation, footnote).
    evidence : dict
        The numbers measured (plain ints, floats, bools, strings, lists).
    summary : str
        The evidence in one sentence, for tables.
    view : str
        The GUI tab that shows the claim: one of :data:`VIEWS`.
    uses_parameters : bool
        Whether the verdict depends on λ, μ.
    """

    id: str
    title: str
    verdict: Verdict
    statement: str
    source: str
    evidence: dict[str, Any]
    summary: str
    view: str
    uses_parameters: bool = False

    def as_dict(self) -> dict[str, Any]:
        """The JSON entry of ``mesh-duality claims --json``."""
        return {
            "title": self.title,
            "verdict": self.verdict,
            "statement": self.statement,
            "source": self.source,
            "evidence": self.evidence,
            "summary": self.summary,
            "view": self.view,
        }


Judgement = tuple[Verdict, dict[str, Any], str]


def finite_evidence(evidence: dict[str, Any]) -> dict[str, Any]:
    """``evidence`` without the numbers that were not measured on this mesh.

    A value that is None, NaN or ±inf (a growth rate with too few depths, an error that
    overflowed) is left out and its key listed under ``"not_measured"``, so every number a
    verdict carries is finite and JSON never holds null, NaN or Infinity.
    """
    kept: dict[str, Any] = {}
    missing: list[str] = []
    for key, value in evidence.items():
        if value is None or (
            isinstance(value, float | np.floating) and not math.isfinite(float(value))
        ):
            missing.append(key)
        else:
            kept[key] = value
    if missing:
        kept["not_measured"] = missing
    return kept


@dataclass(frozen=True)
class Claim:
    """A registry entry: the paper's statement and the function that measures it."""

    id: str
    title: str
    statement: str
    source: str
    view: str
    judge: Callable[[_Measurements], Judgement] = field(repr=False)
    uses_parameters: bool = False

    def check(self, measurements: _Measurements) -> ClaimResult:
        verdict, evidence, summary = self.judge(measurements)
        if verdict not in VERDICTS:  # pragma: no cover - a judge's bug
            raise ValueError(f"claim {self.id}: verdict {verdict!r}")
        return ClaimResult(
            self.id,
            self.title,
            verdict,
            self.statement,
            self.source,
            finite_evidence(evidence),
            summary,
            self.view,
            self.uses_parameters,
        )


# ---------------------------------------------------------------------------- measurements
def _interleaved_best(
    runs: dict[str, Callable[[], object]], repeat: int, timed_inside: bool = False
) -> dict[str, float]:
    """Best time of each run over ``repeat`` rounds, the runs alternating within a round so
    that other work on the machine (other threads of the GUI) slows all of them alike.
    ``timed_inside``: the run returns its own time (to leave its set-up out)."""
    best = dict.fromkeys(runs, math.inf)
    for _ in range(repeat):
        for name, run in runs.items():
            t0 = time.perf_counter()
            value = run()
            elapsed = float(value) if timed_inside else time.perf_counter() - t0
            best[name] = min(best[name], elapsed)
    return best


def _patch(mesh: TriMesh, n_faces: int) -> TriMesh | None:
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


def _slope(t_small: float, t_big: float, n_small: int, n_big: int) -> float:
    if t_small <= 0 or t_big <= 0 or n_big <= n_small:
        return float("nan")
    return float(np.log(t_big / t_small) / np.log(n_big / n_small))


class _Measurements:
    """Everything the judges share, computed once and only when a judge asks for it."""

    def __init__(self, mesh: TriMesh, lam: float, mu: float, gap_iterations: int) -> None:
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
    def _max_error(self, rec: Reconstruction) -> float:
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

    # ---------------------------------------------------------------- scaling runs
    @cached_property
    def scaling_meshes(self) -> tuple[TriMesh, TriMesh, str] | None:
        """(small, 4× subdivided, how small was chosen), or None if no patch exists."""
        if self.mesh.n_faces < SCALING_MIN_FACES:
            levels = math.ceil(math.log(SCALING_MIN_FACES / self.mesh.n_faces, 4))
            small = generators.subdivide(self.mesh, levels)
            how = f"the mesh subdivided {levels}× ({small.n_faces} faces)"
        elif self.mesh.n_faces <= SCALING_FACE_CAP:
            small, how = self.mesh, "the mesh"
        else:
            small = _patch(self.mesh, SCALING_FACE_CAP)
            if small is None:
                return None
            how = f"a face-connected patch of {small.n_faces} faces"
        return small, generators.subdivide(small, 1), how

    @cached_property
    def propagation_timing(self) -> dict[str, Any]:
        """Eq. (3) over every face of the small and the big mesh, seeded at face 0 with
        its first two vertices (given, so that subdivided meshes without an odd–odd edge
        can be timed: the visit is what costs, not eq. (4))."""
        meshes = self.scaling_meshes
        if meshes is None:
            return {"measured": False}
        small, big, how = meshes
        out: dict[str, Any] = {"measured": True, "small_mesh": how}
        runs = {}
        for name, mesh in (("small", small), ("big", big)):
            topo = mesh.topology
            _ = topo.face_faces
            known = np.zeros(mesh.n_vertices, dtype=bool)
            known[mesh.faces[0, :2]] = True
            seeded = np.where(known[:, None], mesh.points, 0.0)
            args = (topo, mesh.face_barycenters, np.array([0]), seeded, known)
            runs[name] = lambda args=args: propagate(*args)
            out[f"faces_{name}"] = int(mesh.n_faces)
        seconds = _interleaved_best(runs, TIMING_REPEATS)
        for name, run in runs.items():
            prop = run()
            out[f"seconds_{name}"] = seconds[name]
            out[f"visits_{name}"] = int(prop.visiting_order.shape[0])
            out[f"layers_{name}"] = int(prop.face_depth.max(initial=0)) + 1
        out["time_ratio"] = out["seconds_big"] / max(out["seconds_small"], 1e-12)
        out["slope"] = _slope(
            out["seconds_small"], out["seconds_big"], out["faces_small"], out["faces_big"]
        )
        return out

    @cached_property
    def least_squares_timing(self) -> dict[str, Any]:
        """Eq. (6) by core's sparse least squares on the small and the big mesh, timed from
        a fresh topology each time (its caches would hide the work otherwise)."""
        meshes = self.scaling_meshes
        if meshes is None:
            return {"measured": False}
        small, big, how = meshes
        out: dict[str, Any] = {"measured": True, "small_mesh": how}
        info: dict[str, dict] = {}

        def solver(mesh: TriMesh, name: str) -> Callable[[], float]:
            def run() -> float:
                topo = Topology(mesh.faces, mesh.n_vertices)
                _ = topo.half_edges, topo.face_components
                t0 = time.perf_counter()
                _, info[name] = least_squares_points(topo, mesh.face_barycenters)
                return time.perf_counter() - t0

            return run

        runs = {"small": solver(small, "small"), "big": solver(big, "big")}
        seconds = _interleaved_best(runs, TIMING_REPEATS, timed_inside=True)
        for name, mesh in (("small", small), ("big", big)):
            out[f"seconds_{name}"] = seconds[name]
            out[f"cg_iterations_{name}"] = int(info[name].get("cg_iterations", 0))
            out[f"vertices_{name}"] = int(mesh.n_vertices)
        out["time_ratio"] = out["seconds_big"] / max(out["seconds_small"], 1e-12)
        out["slope"] = _slope(
            out["seconds_small"], out["seconds_big"], out["vertices_small"], out["vertices_big"]
        )
        return out


# ---------------------------------------------------------------------------- judges
def _theorem1(m: _Measurements) -> Judgement:
    res = theorem1_residuals(m.mesh)
    n = int(res.vertices.shape[0])
    odd = res.valence % 2 == 1
    trap = theorem1_residuals(m.mesh, start=1)
    trap_odd = float(trap.relative_residual[trap.valence % 2 == 1].max(initial=0.0))
    evidence = {
        "internal_vertices": n,
        "even_valence": int(np.count_nonzero(~odd)),
        "odd_valence": int(np.count_nonzero(odd)),
        "max_relative_residual": res.max_relative,
        "max_relative_residual_even": float(res.relative_residual[~odd].max(initial=0.0)),
        "max_relative_residual_odd": float(res.relative_residual[odd].max(initial=0.0)),
        "tolerance": THEOREM1_TOLERANCE,
        "wrong_start_max_relative_residual": trap_odd,
    }
    if n == 0:
        return "not_applicable", evidence, "no internal vertex: Theorem 1 says nothing here"
    verdict: Verdict = "holds" if res.max_relative <= THEOREM1_TOLERANCE else "fails"
    summary = (
        f"max residual {res.max_relative:.2g} of the diagonal over {n} internal vertices "
        f"({evidence['odd_valence']} odd k); started one face late, eq. (2) is off by "
        f"{trap_odd:.2g}"
    )
    return verdict, evidence, summary


def _theorem2(m: _Measurements) -> Judgement:
    paper, stable = m.paper, m.stable
    steps = None if paper is None else paper.steps
    stable_error = None if stable is None else m._max_error(stable) / m.diagonal
    rebuilt = bool(
        stable is not None
        and stable.reconstructed
        and paper is not None
        and paper.steps == m.mesh.n_faces
        and bool(paper.determined[m.topology.is_referenced].all())
    )
    evidence = {
        "internal_vertices": m.n_internal,
        "hypothesis_holds": m.n_internal >= 2,
        "odd_odd_internal_edges": int(m.seeds.shape[0]),
        "components": int(m.topology.n_components),
        "components_without_seed": m.components_without_seed,
        "kernel_dimension": int(m.kernel.dimension),
        "steps": steps,
        "n_faces": int(m.mesh.n_faces),
        "max_vertex_error_relative": stable_error,
        "reconstructed_by_eqs_3_4": rebuilt,
    }
    if m.n_internal < 2:
        return (
            "not_applicable",
            evidence,
            f"{m.n_internal} internal vertices: the hypothesis fails, the theorem says nothing",
        )
    if rebuilt:
        summary = (
            f"{m.n_internal} internal vertices; eqs. (3)–(4) visit all {m.mesh.n_faces} "
            f"faces and rebuild M to {stable_error:.2g} of the diagonal"
        )
        return "holds", evidence, summary
    why = []
    if m.components_without_seed:
        why.append(f"no odd–odd internal edge in {m.components_without_seed} component(s)")
    if m.kernel.dimension:
        why.append(f"ker N_FV has dimension {m.kernel.dimension}: no method recovers M")
    if not why:
        why.append(f"eqs. (3)–(4) leave an error of {stable_error:.2g} of the diagonal")
    summary = f"{m.n_internal} internal vertices (hypothesis holds), yet " + "; ".join(why)
    return "fails", evidence, summary


def _eq4_seed(m: _Measurements) -> Judgement:
    topo = m.topology
    internal = ~topo.is_boundary_vertex & topo.is_referenced
    odd = internal & (topo.vertex_valence % 2 == 1)
    evidence = {
        "odd_odd_internal_edges": int(m.seeds.shape[0]),
        "internal_edges": m.internal_edges,
        "odd_internal_vertices": int(np.count_nonzero(odd)),
        "components_without_seed": m.components_without_seed,
        "first_seed_edge": m.seeds[0].tolist() if m.seeds.shape[0] else None,
    }
    if m.internal_edges == 0:
        return "not_applicable", evidence, "no edge joins two internal vertices"
    if m.components_without_seed == 0:
        summary = (
            f"{m.seeds.shape[0]} odd–odd internal edges, e.g. {tuple(evidence['first_seed_edge'])}"
        )
        return "holds", evidence, summary
    n_odd = evidence["odd_internal_vertices"]
    summary = (
        f"{n_odd} odd internal vertices, none adjacent to another"
        if n_odd
        else "every internal vertex has even valence"
    ) + f": {m.components_without_seed} component(s) without a seed for eq. (4)"
    return "fails", evidence, summary


def _footnote2(m: _Measurements) -> Judgement:
    topo = m.topology
    internal = ~topo.is_boundary_vertex & topo.is_referenced
    even = internal & (topo.vertex_valence % 2 == 0)
    n_even = int(np.count_nonzero(even))
    # the footnote's new vertex is the midpoint of the edge opposite v in f_{n1}:
    # (a + c)/2 = (3 b − v)/2 needs v itself, the unknown eq. (4) is solving for
    evidence = {
        "even_internal_vertices": n_even,
        "dual_only": False,
        "needs": "the primal position v (midpoint (a + c)/2 = (3b − v)/2)",
    }
    if n_even == 0:
        return "not_applicable", evidence, "no internal vertex of even valence to split"
    summary = (
        f"{n_even} even internal vertices; the split's midpoint (3b − v)/2 needs v: "
        "not computable from the dual"
    )
    return "fails", evidence, summary


def _genus(m: _Measurements) -> Judgement:
    chi, chi_dual = int(m.mesh.euler_characteristic), int(m.dual.euler_characteristic)
    evidence = {
        "chi_primal": chi,
        "chi_dual": chi_dual,
        "n_dual_vertices": int(m.dual.n_dual_vertices),
        "n_dual_edges": int(m.dual.n_dual_edges),
        "n_dual_faces_closed": int(m.dual.n_closed_dual_faces),
        "n_boundary_edges": int(m.mesh.boundary_edges.shape[0]),
        "counting": "convention 6: interior dual edges, one closed dual face per internal vertex",
    }
    verdict: Verdict = "holds" if chi == chi_dual else "fails"
    summary = (
        f"χ(M) = {chi}, χ(M′) = {evidence['n_dual_vertices']} − {evidence['n_dual_edges']} + "
        f"{evidence['n_dual_faces_closed']} = {chi_dual}"
    )
    return verdict, evidence, summary


def _linear_cost(m: _Measurements) -> Judgement:
    paper = m.paper
    timing = m.propagation_timing
    evidence: dict[str, Any] = {
        "steps": None if paper is None else paper.steps,
        "n_faces": int(m.mesh.n_faces),
        "each_face_once": None,
        **{f"scaling_{k}": v for k, v in timing.items()},
        "linear_slope_max": LINEAR_SLOPE_MAX,
    }
    if paper is None:
        return (
            "not_applicable",
            evidence,
            "no odd–odd seed: the reconstruction of Sec. 4.2 does not run on this mesh",
        )
    order = paper.visiting_order
    once = bool(order.shape[0] == m.mesh.n_faces and unique(order).shape[0] == order.shape[0])
    evidence["each_face_once"] = once
    slope = timing.get("slope", float("nan"))
    linear = once and (not np.isfinite(slope) or slope <= LINEAR_SLOPE_MAX)
    summary = f"{paper.steps} visits for n_F = {m.mesh.n_faces}"
    if timing.get("measured"):
        summary += (
            f"; 4× the faces takes {timing['time_ratio']:.2g}× the time (slope {slope:.2f}"
            + ("" if timing["small_mesh"] == "the mesh" else f", from {timing['small_mesh']}")
            + ")"
        )
    return ("holds" if linear else "fails"), evidence, summary


def _eq3_stability(m: _Measurements) -> Judgement:
    paper = m.paper
    if paper is None:
        return (
            "not_applicable",
            {"odd_odd_internal_edges": 0},
            "no odd–odd seed: eq. (3) cannot start from the dual",
        )
    err = row_norms(paper.points - m.mesh.points)
    determined = paper.determined & m.topology.is_referenced
    err = np.where(determined & np.isfinite(err), err, np.where(determined, np.inf, 0.0))
    max_error = float(err.max(initial=0.0))
    depth = int(paper.face_depth.max(initial=0))
    amplification = max_error / (ROUND_OFF * m.diagonal)
    allowed = STABLE_PER_RING * max(depth, 1)
    # growth of round-off per BFS ring: exp of the slope of log(max error) over depth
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
    evidence = {
        "max_vertex_error": max_error if np.isfinite(max_error) else None,
        "bounding_box_diagonal": float(m.diagonal),
        "amplification": amplification if np.isfinite(amplification) else None,
        "max_bfs_depth": depth,
        "allowed_amplification": allowed,
        "round_off_growth_per_ring": growth,
        "stable_method_max_error": m._max_error(m.stable) if m.stable is not None else None,
    }
    verdict: Verdict = "holds" if amplification <= allowed else "fails"
    shown = f"{amplification:.3g}" if np.isfinite(amplification) else "overflow"
    summary = (
        f"round-off amplified {shown}× (ε·diagonal) after {depth} BFS rings "
        f"(a stable recurrence: ≤ {allowed:.0f}×)"
    )
    if np.isfinite(growth):
        summary += f"; ×{growth:.3g} per ring"
    return verdict, evidence, summary


def _noise(m: _Measurements) -> Judgement:
    e = PAPER_EPSILON
    try:
        low = noise_propagation(m.mesh, "seeds", epsilon=e)
        high = noise_propagation(m.mesh, "seeds", epsilon=NOISE_FACTOR * e)
    except NotReconstructibleError:
        return (
            "not_applicable",
            {"odd_odd_internal_edges": int(m.seeds.shape[0])},
            "no odd–odd seed: the experiment of Sec. 4.3 cannot run",
        )
    ratio = high.c_v / low.c_v if low.c_v > 0 else float("nan")
    depth = low.max_bfs_depth
    linear = bool(np.isfinite(ratio) and abs(ratio / NOISE_FACTOR - 1.0) < 1e-6)
    evidence = {
        "epsilon": e,
        "max_d_v": low.c_v,
        f"max_d_v_at_{NOISE_FACTOR:g}e": high.c_v,
        "ratio": ratio,
        "linear_in_e": linear,
        "multiplier": low.c_v / e,
        "max_bfs_depth": depth,
        "growth_per_ring": low.growth_per_ring,
        "e_to_the_k": e**depth,
    }
    summary = (
        f"{NOISE_FACTOR:g}× e gives {ratio:.6g}× the error: linear in e, with multiplier "
        f"{low.c_v / e:.3g} after {depth} rings (×{low.growth_per_ring:.3g} per ring)"
    )
    if linear and depth >= 2:
        return "fails", evidence, summary
    if not linear and np.isfinite(ratio) and depth >= 2:
        k = math.log(ratio) / math.log(NOISE_FACTOR)
        evidence["apparent_power"] = k
        verdict: Verdict = "holds" if abs(k - depth) < 0.5 else "fails"
        return verdict, evidence, summary
    return "not_applicable", evidence, f"BFS depth {depth}: e^k and k·e cannot be told apart"


def _lsq_cost(m: _Measurements) -> Judgement:
    timing = m.least_squares_timing
    slope = timing.get("slope", float("nan"))
    evidence = {
        **{f"scaling_{k}": v for k, v in timing.items()},
        "solver": "core.reconstruct.least_squares_points: spanning-tree integration, "
        "CG on the normal equations when B is not exactly a dual",
        "cubic_slope_min": CUBIC_SLOPE_MIN,
    }
    if not timing.get("measured") or not np.isfinite(slope):
        return "not_applicable", evidence, "no scaling run possible on this mesh"
    verdict: Verdict = "holds" if slope >= CUBIC_SLOPE_MIN else "fails"
    summary = (
        f"{timing['seconds_small'] * 1e3:.3g} ms at n_V = {timing['vertices_small']}, "
        f"{timing['seconds_big'] * 1e3:.3g} ms at n_V = {timing['vertices_big']}: "
        f"time ∝ n_V^{slope:.2f} (cubic: ×64 for 4×)"
    )
    return verdict, evidence, summary


def _lsq_approximate(m: _Measurements) -> Judgement:
    ls = m.least_squares
    error = m._max_error(ls) / m.diagonal
    dim = int(m.kernel.dimension)
    evidence = {
        "kernel_dimension": dim,
        "max_vertex_error_relative": error,
        "exact": bool(ls.reconstructed),
        "tolerance": EXACT_TOLERANCE,
    }
    if dim == 0 and ls.reconstructed:
        summary = f"ker N_FV = 0: least squares returns M itself ({error:.2g} of the diagonal)"
        return "fails", evidence, summary
    summary = (
        f"ker N_FV has dimension {dim} per coordinate: a {dim}-parameter family of meshes "
        "shares this dual"
        if dim
        else f"error {error:.2g} of the diagonal"
    )
    return "holds", evidence, summary


def _lsq_noise(m: _Measurements) -> Judgement:
    sigma = LSQ_NOISE_SIGMA * m.diagonal
    lsq = noise_propagation(m.mesh, "all", sigma=sigma, method="least-squares")
    evidence: dict[str, Any] = {
        "sigma": sigma,
        "sigma_relative_to_diagonal": LSQ_NOISE_SIGMA,
        "least_squares_max_d_v": lsq.c_v,
        "least_squares_amplification": lsq.amplification,
        "kernel_dimension": int(m.kernel.dimension),
        "operator_bound": None if not m.sigma_min else 1.0 / m.sigma_min,
        "paper_amplification": None,
    }
    summary = f"least squares amplifies Gaussian noise on B by {lsq.amplification:.3g}"
    if evidence["operator_bound"] is not None:
        summary += f" (1/σ_min(N_FV) = {evidence['operator_bound']:.3g})"
    if m.seeds.shape[0]:
        paper = noise_propagation(m.mesh, "all", sigma=sigma, method="paper")
        evidence["paper_amplification"] = paper.amplification
        summary += f"; eqs. (3)–(4) by {paper.amplification:.3g}"
    return "not_applicable", evidence, summary + ": the paper makes no claim about it"


def _check_premise(lam: float, mu: float) -> None:
    if not (math.isfinite(lam) and math.isfinite(mu)) or lam == 0 or mu == 0:
        raise ParameterError(f"λ and μ must be finite and non-zero, got λ={lam}, μ={mu}")


def _taubin_rule(m: _Measurements) -> Judgement:
    _check_premise(m.lam, m.mu)
    pc = parameter_claims(m.lam, m.mu)
    order, passband = pc.claim("taubin_order"), pc.claim("passband_rule")
    evidence = {
        "lambda": m.lam,
        "mu": m.mu,
        "minus_mu_minus_lambda": order.value,
        "order_holds": order.holds,
        "k_pb": pc.k_pb,
        "passband_target": 0.1,
        "passband_holds": passband.holds,
    }
    verdict: Verdict = "holds" if order.holds and passband.holds else "fails"
    summary = f"−μ − λ = {order.value:+.4g}, 1/λ + 1/μ = {pc.k_pb:+.4g} (rule: 0.1)"
    return verdict, evidence, summary


def _g_bound(m: _Measurements) -> Judgement:
    _check_premise(m.lam, m.mu)
    pc = parameter_claims(m.lam, m.mu)
    evidence = {
        "lambda": m.lam,
        "mu": m.mu,
        "g": pc.g,
        "g_minus_one": pc.g_minus_one,
        "t_bar": pc.t_bar,
        "t_bar_is_maximum": pc.t_bar_is_maximum,
        "t_bar_in_0_1": bool(0.0 < pc.t_bar < 1.0),
        "premise_holds": bool(abs(m.lam) < 1 and abs(m.mu) < 1),
    }
    summary = (
        f"g = {pc.g:.6g} (g − 1 = (λ+μ)²/(−4λμ) = {pc.g_minus_one:.3g}); "
        f"t̄ = {pc.t_bar:+.4g} is the {'maximum' if pc.t_bar_is_maximum else 'minimum'}"
    )
    if not evidence["premise_holds"]:
        return "not_applicable", evidence, "|λ| or |μ| ≥ 1: the claim assumes both below 1"
    return ("holds" if abs(pc.g) < 1.0 else "fails"), evidence, summary


def _convergence(m: _Measurements) -> Judgement:
    _check_premise(m.lam, m.mu)
    gap = dual_taubin_gap(m.mesh, m.lam, m.mu, iterations=m.gap_iterations, backend="numpy")
    k_min = int(np.argmin(gap.gap))
    bound_holds = bool(np.all(gap.gap <= gap.bound))
    bound_to_zero = bool(gap.g < 1.0 and gap.g_bar < 1.0)
    evidence = {
        "lambda": m.lam,
        "mu": m.mu,
        "iterations": m.gap_iterations,
        "gap_first": float(gap.gap[0]),
        "gap_last": float(gap.gap[-1]),
        "gap_min": float(gap.gap[k_min]),
        "k_of_gap_min": int(gap.iterations[k_min]),
        "bound_first": float(gap.bound[0]),
        "bound_last": float(gap.bound[-1]),
        "bound_holds": bound_holds,
        "bound_tends_to_zero": bound_to_zero,
        "g": gap.g,
        "norm_fv": gap.norm_fv,
        "norm_vf": gap.norm_vf,
        "norms": "Frobenius for the gap, spectral for N_FV and N_VF",
    }
    verdict: Verdict = "holds" if bound_holds and bound_to_zero else "fails"
    k_last = m.gap_iterations
    middle = (
        f"{gap.gap[k_min]:.3g} at k={evidence['k_of_gap_min']}, "
        if 0 < k_min < len(gap.gap) - 1
        else ""
    )
    relation = "< 1" if gap.g < 1 else "≥ 1"
    summary = (
        f"gap {gap.gap[0]:.3g} at k=1, {middle}{gap.gap[-1]:.3g} at k={k_last}; bound "
        f"{gap.bound[0]:.3g} → {gap.bound[-1]:.3g} (g = {gap.g:.4g} {relation})"
    )
    return verdict, evidence, summary


def _storage(m: _Measurements) -> Judgement:
    st = storage_claim(m.mesh)
    nff = operators.average_ff(m.mesh)
    per_row = np.diff(nff.indptr)
    evidence = {
        "nnz_ff": st.nnz_ff,
        "nnz_vv": st.nnz_vv,
        "nnz_fv": st.nnz_fv,
        "nnz_vf": st.nnz_vf,
        "rows_ff": int(nff.shape[0]),
        "rows_vv": int(m.mesh.n_vertices),
        "max_nnz_per_row_ff": int(per_row.max(initial=0)),
        "eq8_total_nnz": st.nnz_ff + st.nnz_fv + st.nnz_vf,
    }
    verdict: Verdict = "holds" if st.nnz_ff < st.nnz_vv else "fails"
    summary = (
        f"nnz(N_FF) = {st.nnz_ff} ≤ 3 per row over {nff.shape[0]} rows; nnz(N_VV) = "
        f"{st.nnz_vv}; eq. (8) also stores N_FV, N_VF ({st.nnz_fv + st.nnz_vf})"
    )
    return verdict, evidence, summary


# ---------------------------------------------------------------------------- the registry
CLAIMS: tuple[Claim, ...] = (
    Claim(
        "theorem1",
        "Theorem 1 (eqs. 1–2)",
        "At an internal vertex with k faces: Σ (−1)ⁱ bᵢ = 0 if k is even (1); "
        "3 Σ (−1)ⁱ⁺¹ bᵢ = v + 2w if k is odd (2).",
        "Theorem 1, Sec. 4.1",
        "inspector",
        _theorem1,
    ),
    Claim(
        "genus_invariance",
        "Genus invariance",
        "The genus is invariant under duality: χ(M) = χ(M′).",
        "Sec. 3; Theorem 2",
        "mesh",
        _genus,
    ),
    Claim(
        "theorem2_condition",
        "Theorem 2's condition",
        "A 2-manifold triangle mesh with at least two internal vertices is reconstructed "
        "from its dual in n_F steps.",
        "Theorem 2, Sec. 4.3",
        "reconstruction",
        _theorem2,
    ),
    Claim(
        "eq4_seed",
        "A seed for eq. (4)",
        "Without loss of generality n₁ and n₂ are odd: eq. (4) gives v and w.",
        "Sec. 4.2, eq. (4)",
        "reconstruction",
        _eq4_seed,
    ),
    Claim(
        "footnote2_split",
        "Footnote 2's split",
        "If n₁ is even, split fₙ₁ by joining v to the midpoint of the edge opposite v.",
        "Footnote 2, Sec. 4.2",
        "reconstruction",
        _footnote2,
    ),
    Claim(
        "linear_cost",
        "Linear cost",
        "The reconstruction only visits all the triangles: its cost is linear in n_F.",
        "Sec. 4.2",
        "reconstruction",
        _linear_cost,
    ),
    Claim(
        "eq3_stability",
        "Stability of eq. (3)",
        "Expression (3) is computationally stable.",
        "Sec. 4.2, eq. (3)",
        "reconstruction",
        _eq3_stability,
    ),
    Claim(
        "noise_growth_ek",
        "Noise ∝ eᵏ",
        "After k steps, (3) is affected by an error proportional to eᵏ.",
        "Sec. 4.3, Fig. 6",
        "noise",
        _noise,
    ),
    Claim(
        "lsq_noise_amplification",
        "Least-squares noise",
        "Sec. 4.3 measures noise through eqs. (3)–(4) only; it says nothing of least squares (6).",
        "Sec. 4.3, eq. (6)",
        "noise",
        _lsq_noise,
    ),
    Claim(
        "lsq_cubic_cost",
        "Least squares O(n³)",
        "The least-squares solution of N_FV P = B (6) costs O(n_V³).",
        "Sec. 4.3; Sec. 6",
        "reconstruction",
        _lsq_cost,
    ),
    Claim(
        "lsq_approximate",
        "Least squares approximate",
        "Least squares gives only a family of approximate meshes P̄ + ker N_FV, not M.",
        "Sec. 4.3, eq. (6)",
        "reconstruction",
        _lsq_approximate,
    ),
    Claim(
        "taubin_rule",
        "Taubin's rules",
        "−μ > λ > 0, and good results need 1/λ + 1/μ = 0.1 (paper: λ = 0.6, μ = −0.5640).",
        "Sec. 5",
        "smoothing",
        _taubin_rule,
        uses_parameters=True,
    ),
    Claim(
        "g_bound",
        "|g(λ, μ)| < 1",
        "Because |λ|, |μ| < 1, |g(λ, μ)| = |(λ − μ)²/(−4λμ)| < 1, the minimum of "
        "f_λ,μ(t) at t̄ ∈ (0, 1).",
        "Sec. 5, footnote 3",
        "smoothing",
        _g_bound,
        uses_parameters=True,
    ),
    Claim(
        "dual_taubin_convergence",
        "Dual → Taubin convergence",
        "‖P_smooth⁽ᵏ⁾ − P_Taubin⁽ᵏ⁾‖/‖P‖ ≤ ‖N_FV‖‖N_VF‖gᵏ(λ, μ) + gᵏ(λ̄, μ̄) → 0 as k → ∞.",
        "Sec. 5",
        "smoothing",
        _convergence,
        uses_parameters=True,
    ),
    Claim(
        "nff_storage",
        "N_FF saves storage",
        "N_FF has at most three non-zeros per row: dual smoothing optimises storage.",
        "Sec. 5.1",
        "inspector",
        _storage,
    ),
)
"""Every claim, in the order of the paper."""

CLAIM_IDS: tuple[str, ...] = tuple(c.id for c in CLAIMS)
PARAMETER_CLAIM_IDS: tuple[str, ...] = tuple(c.id for c in CLAIMS if c.uses_parameters)
"""The claims whose verdict depends on λ, μ."""


def claim(claim_id: str) -> Claim:
    """The registry entry of ``claim_id``."""
    for c in CLAIMS:
        if c.id == claim_id:
            return c
    raise ParameterError(f"unknown claim {claim_id!r}; known: {', '.join(CLAIM_IDS)}")


def check_claims(
    mesh: TriMesh,
    lam: float = PAPER_LAMBDA,
    mu: float = PAPER_MU,
    *,
    ids: Iterable[str] | None = None,
    gap_iterations: int = GAP_ITERATIONS,
    progress: Callable[[float], None] | None = None,
) -> dict[str, ClaimResult]:
    """Measure the claims ``ids`` (default: all of :data:`CLAIMS`) on ``mesh``.

    λ and μ (default: the paper's 0.6 and −0.5640) enter the claims of Sec. 5 only
    (:data:`PARAMETER_CLAIM_IDS`). ``progress(fraction)`` is called before each claim (it
    may raise to cancel). Returns the results keyed by claim id, in registry order.
    """
    wanted = CLAIM_IDS if ids is None else tuple(ids)
    chosen = [claim(i) for i in wanted]
    if int(gap_iterations) != gap_iterations or gap_iterations < 1:
        raise ParameterError(f"gap_iterations must be an integer >= 1, got {gap_iterations}")
    _check_premise(float(lam), float(mu))
    measurements = _Measurements(mesh, lam, mu, int(gap_iterations))
    results: dict[str, ClaimResult] = {}
    for i, c in enumerate(sorted(chosen, key=lambda c: CLAIM_IDS.index(c.id))):
        if progress is not None:
            progress(i / len(chosen))
        results[c.id] = c.check(measurements)
    if progress is not None:
        progress(1.0)
    return results


def verdict_counts(results: dict[str, ClaimResult]) -> dict[str, int]:
    """How many claims hold, fail and do not apply."""
    return {v: sum(1 for r in results.values() if r.verdict == v) for v in VERDICTS}
