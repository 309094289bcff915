"""``mesh-duality noise MESH``: the noise-propagation experiments of Sec. 4.3 (Fig. 6).

``--method`` sends the perturbed input through the paper's propagation (default), the stable
one, least squares (eq. 6) or a Laplacian-regularized least squares (``--alpha``, else α from
the L-curve); see :mod:`core.noise_propagation`.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from ...core.dual import dual_mesh
from ...core.errors import MeshFileError, ParameterError
from ...core.io import write_error
from ...core.mesh import TriMesh
from ...core.reconstruction.methods import dual_topology
from ...core.reconstruction.noise import (
    NOISE_METHODS,
    PAPER_EPSILON,
    TARGETS,
    NoiseResult,
    noise_propagation,
)
from ...core.reconstruction.regularized import DIRECT_MAX_VERTICES, smallest_singular_value
from ..csv_columns import write_columns_csv
from ..loading import load_mesh
from . import options
from .output import emit_json, warn

NAME = "noise"
HELP = "perturb the reconstruction's input and measure how the error propagates"
DESCRIPTION = (
    "Sec. 4.3 / Fig. 6: perturb the seeds v, w (seeds), one dual vertex "
    "(dual-vertex) or every dual vertex with Gaussian noise (all), propagate by "
    "eqs. (3)-(4) (or another --method) and report d_v, d_n, the amplification and "
    "the error against BFS depth."
)


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = options.command_parser(sub, NAME, run, HELP, DESCRIPTION)
    options.add_mesh_argument(p, help=None)
    p.add_argument(
        "--target",
        choices=TARGETS,
        default="seeds",
        help="what the noise moves: the seeds v, w, one dual vertex, or every dual vertex "
        "(default: seeds)",
    )
    p.add_argument(
        "--method",
        choices=NOISE_METHODS,
        default="paper",
        help="the reconstruction the perturbed dual goes through (default: paper)",
    )
    p.add_argument(
        "--alpha",
        type=float,
        metavar="A",
        help="α >= 0 of --method regularized (default: chosen by the L-curve)",
    )
    p.add_argument("--dual-vertex", type=int, metavar="I", help="the dual vertex b_I to move")
    p.add_argument(
        "--seed-edge",
        nargs=2,
        type=int,
        metavar=("V", "W"),
        help="the seed edge of eqs. (3)-(4): two primal vertices (default: the method's own)",
    )
    p.add_argument(
        "--epsilon",
        type=float,
        default=None,
        metavar="E",
        help="e > 0 for --target seeds and dual-vertex (default: the paper's 5e-6)",
    )
    p.add_argument(
        "--sigma",
        type=float,
        metavar="S",
        help="standard deviation > 0 for --target all (default: e)",
    )
    p.add_argument("--seed", type=int, default=0, help="random seed for --target all")
    p.add_argument("--csv", metavar="FILE", help="write sorted d_v, d_n and per-depth errors")
    options.add_json_option(p)


def noise_report(result: NoiseResult, operator_bound: float | None = None) -> dict:
    """The JSON object of ``noise --json`` (NaN and inf become null)."""
    return {
        "target": result.target,
        "method": result.method,
        "alpha": result.alpha,
        "alpha_choice": result.alpha_choice,
        "perturbation": result.perturbation,
        "epsilon": result.epsilon,
        "sigma": result.sigma,
        "dual_vertex": result.dual_vertex,
        "seed_edge": None if result.seed_edge is None else result.seed_edge.tolist(),
        "used_by_propagation": result.used_by_propagation,
        "max_d_v": result.c_v,
        "max_d_n": result.c_n,
        "largest_input_perturbation": result.input_max,
        "amplification": result.amplification,
        "operator_bound": operator_bound,
        "skipped_zero_area_faces": result.skipped_faces,
        "components": result.components,
        "components_measured": result.components_measured,
        "max_bfs_depth": result.max_bfs_depth if result.has_depth else None,
        "growth_per_ring": result.growth_per_ring,
    }


def operator_bound(mesh: TriMesh, method: str) -> float | None:
    """1/σ_min(N_FV), the bound on the amplification of the least-squares methods, where it
    is computed (``None`` for the propagations, a kernel, or a mesh too large for it)."""
    if method in ("least-squares", "regularized") and mesh.n_vertices <= DIRECT_MAX_VERTICES:
        s_min = smallest_singular_value(dual_topology(dual_mesh(mesh)))
        return None if not s_min else 1.0 / s_min
    return None


def write_csv(path: str | Path, result: NoiseResult) -> None:
    """Columns: rank, d_v sorted, d_n sorted, and per BFS depth the max and mean of d_v."""
    dv, dn = result.d_v_sorted, result.d_n_sorted
    rows = max(dv.shape[0], dn.shape[0], result.depth_max.shape[0])
    columns = {
        "rank": range(rows),
        "d_v_sorted": dv,
        "d_n_sorted": dn,
        "depth": range(result.depth_max.shape[0]),
        "d_v_max_at_depth": result.depth_max,
        "d_v_mean_at_depth": result.depth_mean,
    }
    try:
        write_columns_csv(path, columns)
    except OSError as exc:
        raise write_error(path, exc) from None


def _check_positive(name: str, value: float) -> None:
    if not math.isfinite(value) or value <= 0:
        raise ParameterError(f"{name} must be a finite number > 0, got {value:g}")


def _check_csv_target(path: str) -> None:
    """Refuse a CSV path that cannot be written before the experiment runs."""
    target = Path(path)
    if target.is_dir():
        raise MeshFileError(f"{path}: cannot write: Is a directory")
    parent = target.parent
    if not parent.is_dir():
        reason = "Not a directory" if parent.exists() else "No such file or directory"
        raise MeshFileError(f"{path}: cannot write: {reason} ({parent})")


def _parameters(args: argparse.Namespace) -> tuple[float, float | None, int | None, list[str]]:
    """e, σ (target all only), the dual vertex (target dual-vertex only), and warnings."""
    notes: list[str] = []
    epsilon = PAPER_EPSILON if args.epsilon is None else args.epsilon
    sigma = args.sigma
    dual_vertex = args.dual_vertex
    if args.target == "all":
        if sigma is None:
            sigma = epsilon
        elif args.epsilon is not None:
            notes.append("--epsilon is not used by --target all when --sigma is given; ignored")
        _check_positive("--sigma" if args.sigma is not None else "--epsilon (σ)", sigma)
    else:
        _check_positive("--epsilon", epsilon)
        if sigma is not None:
            notes.append("--sigma applies to --target all only; ignored")
            sigma = None
    if args.alpha is not None:
        if args.method != "regularized":
            notes.append("--alpha applies to --method regularized only; ignored")
        elif not math.isfinite(args.alpha) or args.alpha < 0:
            raise ParameterError(f"--alpha must be a finite number >= 0, got {args.alpha:g}")
    if args.target != "dual-vertex" and dual_vertex is not None:
        notes.append("--dual-vertex applies to --target dual-vertex only; ignored")
        dual_vertex = None
    return epsilon, sigma, dual_vertex, notes


def run(args: argparse.Namespace) -> int:
    # every parameter is checked before anything is read or printed
    epsilon, sigma, dual_vertex, notes = _parameters(args)
    if args.csv:
        _check_csv_target(args.csv)
    for message in notes:
        warn(message)
    mesh = load_mesh(args.mesh)
    result = noise_propagation(
        mesh,
        args.target,
        epsilon=epsilon,
        dual_vertex=dual_vertex,
        seed_edge=args.seed_edge,
        sigma=sigma,
        seed=args.seed,
        method=args.method,
        alpha=args.alpha if args.method == "regularized" else None,
    )
    report = noise_report(result, operator_bound(mesh, args.method))
    if args.csv:
        write_csv(args.csv, result)
        report["csv"] = args.csv
    if args.json:
        emit_json(report)
        return 0
    _print_text(result, report)
    return 0


def _print_text(result: NoiseResult, report: dict) -> None:
    if result.target == "all":
        assert result.sigma is not None
        size, unit = result.sigma, "σ"
    else:
        size, unit = result.epsilon, "e"
    amount = f"σ = {size:g}" if result.target == "all" else f"e = {size:g}"
    print(f"target            {result.target} ({amount}): {result.perturbation}")
    method = result.method
    if method == "regularized":
        how = "given" if result.alpha_choice == "given" else "chosen by the L-curve"
        method += f" (α = {result.alpha:.3g}, {how})"
    print(f"method            {method}")
    if result.target == "dual-vertex" and result.dual_vertex is not None:
        used = "used" if result.used_by_propagation else "NOT used"
        print(f"dual vertex       b_{result.dual_vertex} ({used} by the reconstruction)")
    if report["seed_edge"] is not None:
        print(f"seed edge         {report['seed_edge']}")
    if result.components > 1:
        print(
            f"components        {result.components}; measured only on the "
            f"{result.components_measured} the method reaches"
            + (" (the seed's component)" if result.method == "paper" else "")
            + f": {result.measured_vertices} vertices"
        )
    print(f"max d_v           {result.c_v:.3e}  ({result.c_v / size:.3g} {unit})")
    amplification = (
        f"amplification     {result.amplification:.4g}  "
        "(max d_v / largest entry of the perturbation)"
    )
    if report.get("operator_bound") is not None:
        amplification += f"; operator bound 1/σ_min(N_FV) = {report['operator_bound']:.4g}"
    elif result.method in ("least-squares", "regularized"):
        amplification += (
            f"; 1/σ_min(N_FV) not computed (kernel, or over {DIRECT_MAX_VERTICES} vertices)"
        )
    print(amplification)
    if math.isfinite(result.c_n):
        print(f"max d_n           {result.c_n:.3e}")
    else:
        print("max d_n           — (every face is zero-area: no normal to compare)")
    if result.skipped_faces:
        print(f"skipped faces     {result.skipped_faces} zero-area faces have no normal for d_n")
    if result.has_depth:
        print(f"BFS depth         {result.max_bfs_depth}")
        if math.isfinite(result.growth_per_ring):
            print(
                f"growth per ring   {result.growth_per_ring:.4f}  "
                f"(the error is linear in {unit}; the paper's 'proportional to e^k' does not hold)"
            )
        else:
            print("growth per ring   — (fewer than 3 BFS depths with an error)")
