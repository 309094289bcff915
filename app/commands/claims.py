"""``mesh-duality claims MESH``: every claim of the paper, measured on MESH (core.claims).

    mesh-duality claims assets/cow.off
    mesh-duality claims icosphere:2 --json
    mesh-duality claims assets/cow.off --lam 0.6307 --mu -0.6732

Verdicts: ``holds`` (true on this mesh), ``fails`` (false on this mesh, including where the
claim's hypothesis holds and its conclusion does not) and ``not_applicable`` (the claim
says nothing about this mesh). ``--json`` prints an object keyed by claim id, each with
verdict, statement, source, evidence (the numbers measured), summary and view (the GUI
tab that shows it), plus ``schema_version``.
"""

from __future__ import annotations

import argparse
import shutil
import textwrap
from typing import TYPE_CHECKING

from ...core.generators import is_spec
from ...core.io import claimed_face_count
from ...core.limits import CLAIMS_MAX_FACES as MAX_FACES
from ...core.limits import check_size
from ...core.smoothing.methods import PAPER_LAMBDA, PAPER_MU
from ..claim_views import claim_view
from . import options
from .generate import source_mesh
from .output import emit_json
from .slow_steps import SlowSteps

if TYPE_CHECKING:
    from ...core.claims import ClaimResult

GAP_ITERATIONS = 20
"""The default K of ``--iterations`` (:data:`core.claims.GAP_ITERATIONS`, checked by the
tests; the claims are imported only once the mesh has passed the size rule)."""

NAME = "claims"
HELP = "measure every claim of the paper on a mesh: holds, fails or not applicable"

MARK = {"holds": "holds", "fails": "FAILS", "not_applicable": "n/a"}


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = options.command_parser(sub, NAME, run, HELP, __doc__, keep_line_breaks=True)
    options.add_mesh_argument(p, f"a mesh file, or a generator spec: {options.GENERATOR_SPECS}")
    options.add_filter_options(
        p, "λ (default: 0.6)", "μ (default: −0.5640)", lam=PAPER_LAMBDA, mu=PAPER_MU
    )
    p.add_argument(
        "--iterations",
        type=int,
        default=GAP_ITERATIONS,
        metavar="K",
        help=f"k = 1..K for the dual–Taubin gap (default: {GAP_ITERATIONS})",
    )
    p.add_argument(
        "--max-faces",
        type=int,
        default=MAX_FACES,
        metavar="N",
        help=f"refuse meshes of more faces (default: {MAX_FACES:,}; 0: no limit)",
    )
    options.add_json_option(p)


def claims_report(results: dict[str, ClaimResult]) -> dict[str, dict]:
    """The JSON of ``claims --json`` (without ``schema_version``): each claim's entry and
    the GUI view that shows it. One implementation for the command and ``study``."""
    return {i: {**r.as_dict(), "view": claim_view(i)} for i, r in results.items()}


def format_table(results: dict[str, ClaimResult], width: int | None = None) -> str:
    """The claims as a plain-text table: id, verdict, and the evidence in words."""
    width = width or max(80, min(shutil.get_terminal_size((110, 20)).columns, 140))
    id_width = max(len(i) for i in results) + 2
    lines = []
    for r in results.values():
        head = f"{r.id:<{id_width}}{MARK[r.verdict]:<7}"
        body = textwrap.wrap(r.summary, max(20, width - len(head))) or [""]
        lines.append(head + body[0])
        lines += [" " * len(head) + more for more in body[1:]]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    limit = args.max_faces if args.max_faces > 0 else None
    lift = "pass --max-faces 0 to measure anyway"
    if not is_spec(args.mesh):  # a file's header count refuses it before it is read
        check_size(claimed_face_count(args.mesh) or 0, limit, "claims", lift)
    mesh = source_mesh(args.mesh)
    check_size(mesh.n_faces, limit, "claims", lift)
    from ...core.claims import check_claims, verdict_counts  # (scipy: after the size rule)

    steps = SlowSteps(NAME)
    try:
        results = check_claims(
            mesh,
            args.lam,
            args.mu,
            gap_iterations=args.iterations,
            max_faces=None,
            status=steps.step,
        )
    finally:
        steps.close()
    if args.json:
        emit_json(claims_report(results))
        return 0
    counts = verdict_counts(results)
    print(
        f"{args.mesh}: {mesh.n_vertices} vertices, {mesh.n_faces} faces; "
        f"λ = {args.lam:g}, μ = {args.mu:g}"
    )
    print(format_table(results))
    print(
        f"{counts['holds']} hold, {counts['fails']} fail, "
        f"{counts['not_applicable']} do not apply on this mesh"
    )
    return 0
