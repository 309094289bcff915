"""Verdicts on the paper's claims from the numbers :mod:`core.claims.measurements` gives.

A judge reads one claim's evidence (a dict of numbers) and returns ``(verdict, summary,
criteria)``: ``"holds"``, ``"fails"`` or ``"not_applicable"``, the evidence in one sentence,
and the thresholds it compared against (added to the evidence so that a reader sees what
the verdict rests on). Judges compute nothing on the mesh and read no clock: the same
evidence always gives the same verdict.
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np

Verdict = Literal["holds", "fails", "not_applicable"]
VERDICTS: tuple[str, ...] = ("holds", "fails", "not_applicable")
Judgement = tuple[Verdict, str, dict[str, Any]]

THEOREM1_TOLERANCE = 1e-10
"""Eqs. (1)–(2) hold when every residual is below this × the bounding-box diagonal."""
STABLE_PER_RING = 10.0
"""Eq. (3) counts as stable when its error stays below this × (BFS depth) × ε·diagonal:
round-off that accumulates additively, ring after ring, as a stable recurrence allows."""
LINEAR_SLOPE_MAX = 1.5
"""Log–log slope of the counted work below which a cost counts as linear (1 = linear)."""
CUBIC_SLOPE_MIN = 2.5
"""Log–log slope of the counted work above which the least-squares cost counts as cubic."""


def _finite(value: Any) -> bool:
    return value is not None and bool(np.isfinite(value))


def theorem1(ev: dict[str, Any]) -> Judgement:
    n = ev["internal_vertices"]
    criteria = {"tolerance": THEOREM1_TOLERANCE}
    if n == 0:
        return "not_applicable", "no internal vertex: Theorem 1 says nothing here", criteria
    residual = ev["max_relative_residual"]
    verdict: Verdict = "holds" if residual <= THEOREM1_TOLERANCE else "fails"
    summary = (
        f"max residual {residual:.2g} of the diagonal over {n} internal vertices "
        f"({ev['odd_valence']} odd k); started one face late, eq. (2) is off by "
        f"{ev['wrong_start_max_relative_residual']:.2g}"
    )
    return verdict, summary, criteria


def theorem2(ev: dict[str, Any]) -> Judgement:
    n_internal = ev["internal_vertices"]
    if not ev["hypothesis_holds"]:
        return (
            "not_applicable",
            f"{n_internal} internal vertices: the hypothesis fails, the theorem says nothing",
            {},
        )
    error = ev["max_vertex_error_relative"]
    if ev["reconstructed_by_eqs_3_4"]:
        summary = (
            f"{n_internal} internal vertices; eqs. (3)–(4) visit all {ev['n_faces']} "
            f"faces and rebuild M to {error:.2g} of the diagonal"
        )
        return "holds", summary, {}
    why = []
    if ev["components_without_seed"]:
        why.append(f"no odd–odd internal edge in {ev['components_without_seed']} component(s)")
    if ev["kernel_dimension"]:
        why.append(f"ker N_FV has dimension {ev['kernel_dimension']}: no method recovers M")
    if not why:
        why.append(f"eqs. (3)–(4) leave an error of {error:.2g} of the diagonal")
    summary = f"{n_internal} internal vertices (hypothesis holds), yet " + "; ".join(why)
    return "fails", summary, {}


def eq4_seed(ev: dict[str, Any]) -> Judgement:
    if ev["internal_edges"] == 0:
        return "not_applicable", "no edge joins two internal vertices", {}
    missing = ev["components_without_seed"]
    if missing == 0:
        first = tuple(ev["first_seed_edge"])
        return "holds", f"{ev['odd_odd_internal_edges']} odd–odd internal edges, e.g. {first}", {}
    n_odd = ev["odd_internal_vertices"]
    summary = (
        f"{n_odd} odd internal vertices, none adjacent to another"
        if n_odd
        else "every internal vertex has even valence"
    ) + f": {missing} component(s) without a seed for eq. (4)"
    return "fails", summary, {}


def footnote2(ev: dict[str, Any]) -> Judgement:
    n_even = ev["even_internal_vertices"]
    if n_even == 0:
        return "not_applicable", "no internal vertex of even valence to split", {}
    summary = (
        f"{n_even} even internal vertices; the split's midpoint (3b − v)/2 needs v: "
        "not computable from the dual"
    )
    return "fails", summary, {}


def genus(ev: dict[str, Any]) -> Judgement:
    chi, chi_dual = ev["chi_primal"], ev["chi_dual"]
    summary = (
        f"χ(M) = {chi}, χ(M′) = {ev['n_dual_vertices']} − {ev['n_dual_edges']} + "
        f"{ev['n_dual_faces_closed']} = {chi_dual}"
    )
    return ("holds" if chi == chi_dual else "fails"), summary, {}


def linear_cost(ev: dict[str, Any]) -> Judgement:
    criteria = {"linear_slope_max": LINEAR_SLOPE_MAX}
    if ev["steps"] is None:
        return (
            "not_applicable",
            "no odd–odd seed: the reconstruction of Sec. 4.2 does not run on this mesh",
            criteria,
        )
    slope = ev.get("scaling_slope", float("nan"))
    linear = bool(ev["each_face_once"]) and (not _finite(slope) or slope <= LINEAR_SLOPE_MAX)
    summary = f"{ev['steps']} visits for n_F = {ev['n_faces']}"
    if ev.get("scaling_measured"):
        how = ev["scaling_small_mesh"]
        summary += (
            f"; 4× the faces takes {ev['scaling_visit_ratio']:.3g}× the visits (slope "
            f"{slope:.2f}" + ("" if how == "the mesh" else f", from {how}") + ")"
        )
    return ("holds" if linear else "fails"), summary, criteria


def eq3_stability(ev: dict[str, Any]) -> Judgement:
    if "max_bfs_depth" not in ev:
        return "not_applicable", "no odd–odd seed: eq. (3) cannot start from the dual", {}
    depth = ev["max_bfs_depth"]
    amplification = ev["amplification"]
    allowed = STABLE_PER_RING * max(depth, 1)
    verdict: Verdict = "holds" if amplification <= allowed else "fails"
    shown = f"{amplification:.3g}" if np.isfinite(amplification) else "overflow"
    summary = (
        f"round-off amplified {shown}× (ε·diagonal) after {depth} BFS rings "
        f"(a stable recurrence: ≤ {allowed:.0f}×)"
    )
    growth = ev["round_off_growth_per_ring"]
    if np.isfinite(growth):
        summary += f"; ×{growth:.3g} per ring"
    return verdict, summary, {"allowed_amplification": allowed}


def noise(ev: dict[str, Any]) -> Judgement:
    if "ratio" not in ev:
        return "not_applicable", "no odd–odd seed: the experiment of Sec. 4.3 cannot run", {}
    ratio, depth, factor = ev["ratio"], ev["max_bfs_depth"], ev["noise_factor"]
    summary = (
        f"{factor:g}× e gives {ratio:.6g}× the error: linear in e, with multiplier "
        f"{ev['multiplier']:.3g} after {depth} rings (×{ev['growth_per_ring']:.3g} per ring)"
    )
    if depth >= 2 and ev["linear_in_e"]:
        return "fails", summary, {}
    if depth >= 2 and np.isfinite(ratio):
        verdict: Verdict = "holds" if abs(ev["apparent_power"] - depth) < 0.5 else "fails"
        return verdict, summary, {}
    return "not_applicable", f"BFS depth {depth}: e^k and k·e cannot be told apart", {}


def lsq_cost(ev: dict[str, Any]) -> Judgement:
    criteria = {"cubic_slope_min": CUBIC_SLOPE_MIN}
    slope = ev.get("scaling_slope", float("nan"))
    if not ev.get("scaling_measured") or not np.isfinite(slope):
        return "not_applicable", "no scaling pair possible on this mesh", criteria
    verdict: Verdict = "holds" if slope >= CUBIC_SLOPE_MIN else "fails"
    summary = (
        f"sparse work {ev['scaling_work_small']:,} at n_V = {ev['scaling_vertices_small']}, "
        f"{ev['scaling_work_big']:,} at n_V = {ev['scaling_vertices_big']} (non-zeros of "
        f"N_FV × passes): work ∝ n_V^{slope:.2f} (cubic: ×64 for 4×)"
    )
    return verdict, summary, criteria


def lsq_approximate(ev: dict[str, Any]) -> Judgement:
    dim, error = ev["kernel_dimension"], ev["max_vertex_error_relative"]
    if dim == 0 and ev["exact"]:
        summary = f"ker N_FV = 0: least squares returns M itself ({error:.2g} of the diagonal)"
        return "fails", summary, {}
    summary = (
        f"ker N_FV has dimension {dim} per coordinate: a {dim}-parameter family of meshes "
        "shares this dual"
        if dim
        else f"error {error:.2g} of the diagonal"
    )
    return "holds", summary, {}


def lsq_noise(ev: dict[str, Any]) -> Judgement:
    summary = (
        f"least squares amplifies Gaussian noise on B by {ev['least_squares_amplification']:.3g}"
    )
    if ev["operator_bound"] is not None:
        summary += f" (1/σ_min(N_FV) = {ev['operator_bound']:.3g})"
    if ev["paper_amplification"] is not None:
        summary += f"; eqs. (3)–(4) by {ev['paper_amplification']:.3g}"
    return "not_applicable", summary + ": the paper makes no claim about it", {}


def taubin_rule(ev: dict[str, Any]) -> Judgement:
    verdict: Verdict = "holds" if ev["order_holds"] and ev["passband_holds"] else "fails"
    summary = (
        f"−μ − λ = {ev['minus_mu_minus_lambda']:+.4g}, 1/λ + 1/μ = {ev['k_pb']:+.4g} (rule: 0.1)"
    )
    return verdict, summary, {}


def g_bound(ev: dict[str, Any]) -> Judgement:
    if not ev["premise_holds"]:
        return "not_applicable", "|λ| or |μ| ≥ 1: the claim assumes both below 1", {}
    kind = "maximum" if ev["t_bar_is_maximum"] else "minimum"
    summary = (
        f"g = {ev['g']:.6g} (g − 1 = (λ+μ)²/(−4λμ) = {ev['g_minus_one']:.3g}); "
        f"t̄ = {ev['t_bar']:+.4g} is the {kind}"
    )
    return ("holds" if abs(ev["g"]) < 1.0 else "fails"), summary, {}


def convergence(ev: dict[str, Any]) -> Judgement:
    verdict: Verdict = "holds" if ev["bound_holds"] and ev["bound_tends_to_zero"] else "fails"
    k_min, k_last = ev["k_of_gap_min"], ev["iterations"]
    middle = f"{ev['gap_min']:.3g} at k={k_min}, " if 1 < k_min < k_last else ""
    relation = "< 1" if ev["g"] < 1 else "≥ 1"
    summary = (
        f"gap {ev['gap_first']:.3g} at k=1, {middle}{ev['gap_last']:.3g} at k={k_last}; bound "
        f"{ev['bound_first']:.3g} → {ev['bound_last']:.3g} (g = {ev['g']:.4g} {relation})"
    )
    return verdict, summary, {}


def storage(ev: dict[str, Any]) -> Judgement:
    verdict: Verdict = "holds" if ev["nnz_ff"] < ev["nnz_vv"] else "fails"
    summary = (
        f"nnz(N_FF) = {ev['nnz_ff']} ≤ 3 per row over {ev['rows_ff']} rows; nnz(N_VV) = "
        f"{ev['nnz_vv']}; eq. (8) also stores N_FV, N_VF ({ev['nnz_fv'] + ev['nnz_vf']})"
    )
    return verdict, summary, {}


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
