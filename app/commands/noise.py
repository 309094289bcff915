"""``mesh-duality noise MESH``: the noise-propagation experiments of Sec. 4.3 (Fig. 6)."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

from app.commands.output import emit_json, warn
from app.csv_columns import write_columns_csv
from app.loading import load_mesh
from core.errors import MeshFileError, ParameterError
from core.io import write_error
from core.noise import PAPER_EPSILON, TARGETS, NoiseResult, noise_propagation

NAME = "noise"


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        NAME,
        help="perturb the reconstruction's input and measure how the error propagates",
        description=(
            "Sec. 4.3 / Fig. 6: perturb the seeds v, w (seeds), one dual vertex "
            "(dual-vertex) or every dual vertex with Gaussian noise (all), propagate by "
            "eqs. (3)-(4) and report d_v, d_n and the error against BFS depth."
        ),
    )
    p.add_argument("mesh", metavar="MESH")
    p.add_argument("--target", choices=TARGETS, default="seeds")
    p.add_argument("--dual-vertex", type=int, metavar="I", help="the dual vertex b_I to move")
    p.add_argument("--seed-edge", nargs=2, type=int, metavar=("V", "W"))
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
    p.add_argument("--json", action="store_true")
    p.set_defaults(run=run)


def noise_report(result: NoiseResult) -> dict:
    return {
        "target": result.target,
        "epsilon": result.epsilon,
        "sigma": result.sigma,
        "dual_vertex": result.dual_vertex,
        "seed_edge": result.seed_edge.tolist(),
        "used_by_propagation": result.used_by_propagation,
        "max_d_v": result.c_v,
        "max_d_n": result.c_n,
        "max_bfs_depth": result.max_bfs_depth,
        "growth_per_ring": result.growth_per_ring,
    }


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
    )
    report = noise_report(result)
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
        print(
            f"target            all (Gaussian noise, σ = {result.sigma:g} on every "
            "coordinate of every dual vertex)"
        )
    else:
        size, unit = result.epsilon, "e"
        what = "both seed vertices" if result.target == "seeds" else "one dual vertex"
        print(
            f"target            {result.target} (e = {result.epsilon:g} added to x, y and z "
            f"of {what})"
        )
    if result.target == "dual-vertex" and result.dual_vertex is not None:
        used = "used" if result.used_by_propagation else "NOT used"
        print(f"dual vertex       b_{result.dual_vertex} ({used} by the propagation)")
    print(f"seed edge         {report['seed_edge']}")
    print(f"max d_v           {result.c_v:.3e}  ({result.c_v / size:.3g} {unit})")
    print(f"max d_n           {result.c_n:.3e}")
    print(f"BFS depth         {result.max_bfs_depth}")
    print(
        f"growth per ring   {result.growth_per_ring:.4f}  "
        f"(the error is linear in {unit}; the paper's 'proportional to e^k' does not hold)"
    )
