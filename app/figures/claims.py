"""Every claim of the paper (PAPER-NOTES errata) measured on the mesh, as Markdown and CSV.

The claims and their judges are :mod:`core.claims`' registry (:func:`core.claims.check_claims`),
the same the ``claims`` command and the GUI use; this recipe only writes the report: one row
per claim with the paper's words, where it says it, what was measured on this mesh and the
verdict ("holds", "fails", or "not applicable" when the statement says nothing about this
mesh). Two conventions of PAPER-NOTES that are not claims of the paper are measured below
the table.
"""

from __future__ import annotations

import numpy as np

from ...core import numeric
from ...core.claims import CLAIMS, check_claims, verdict_counts
from ...core.operators import average_fv, average_vf
from ...core.smoothing.methods import PAPER_LAMBDA, PAPER_MU
from ...core.theorem import theorem1_residuals
from .text import sci

NAME = "claims"
TITLE = "Claims measured"

VERDICT_TEXT = {"holds": "holds", "fails": "**fails**", "not_applicable": "not applicable"}


def _md(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def convention_notes(mesh) -> list[tuple[str, str]]:
    """Convention 2 (where the alternating sum starts) and convention 8 (eq. 8 at k = 0)."""
    trap = theorem1_residuals(mesh, start=1)
    odd = trap.valence % 2 == 1
    trap_max = float(trap.relative_residual[odd].max(initial=0.0))
    p = mesh.points
    k0 = np.asarray(average_vf(mesh) @ (average_fv(mesh) @ p))
    k0_gap = numeric.norm(k0 - p) / max(numeric.norm(p), np.finfo(float).tiny)
    return [
        (
            "Convention 2: eq. (2) needs the sum started at f₁, the face after w",
            f"started one face later it is off by up to {sci(trap_max)} of the bounding-box "
            f"diagonal at the {int(odd.sum()):,} odd vertices (it gives v + 2a₂)",
        ),
        (
            "Convention 8: eq. (8) at k = 0 is N_VF N_FV P, not P",
            f"‖N_VF N_FV P − P‖_F / ‖P‖_F = {sci(k0_gap)}: eq. (8) smooths even at k = 0",
        ),
    ]


COUNTER_EXAMPLES = (
    "the meshes that show it are listed in docs/PAPER-NOTES.md, section “Counter-examples”, "
    "of the mesh-duality repository (`mesh-duality claims MESH` measures any of them)"
)
"""Where the caption sends a reader for meshes on which a claim fails: the project's own
notes, by a path inside the repository (never a file outside it)."""


def report(results: dict, sentence: str, notes: list[tuple[str, str]]) -> str:
    counts = verdict_counts(results)
    lines = [
        "# The paper's claims, measured",
        "",
        f"{sentence} {len(results)} claims (core.claims registry, λ = {PAPER_LAMBDA:g}, "
        f"μ = {PAPER_MU:g}): {counts['holds']} hold, {counts['fails']} fail, "
        f"{counts['not_applicable']} do not apply to this mesh. A claim that holds here may "
        f"still fail on other meshes: {COUNTER_EXAMPLES}.",
        "",
        "| # | the paper says | where | measured on this mesh | verdict |",
        "| ---: | :--- | :--- | :--- | :--- |",
    ]
    for i, (claim_id, r) in enumerate(results.items(), start=1):
        lines.append(
            f"| {i} | {_md(r.statement)} | {_md(r.source)} | {_md(r.summary)} | "
            f"{VERDICT_TEXT[r.verdict]} (`{claim_id}`) |"
        )
    lines += ["", "## Conventions measured", "", "| convention | measured |", "| :--- | :--- |"]
    lines += [f"| {_md(a)} | {_md(b)} |" for a, b in notes]
    return "\n".join(lines) + "\n"


def make(run) -> None:
    source = run.meshes.triangle(NAME)
    mesh = source.mesh
    fig = run.writer(
        NAME,
        source.info,
        {
            "lambda": PAPER_LAMBDA,
            "mu": PAPER_MU,
            "registry": "mesh_duality.core.claims",
            "claims": len(CLAIMS),
        },
    )
    run.status("measuring the claims")
    results = check_claims(mesh, PAPER_LAMBDA, PAPER_MU)
    notes = convention_notes(mesh)
    fig.markdown(
        "claims",
        report(results, source.info.sentence, notes),
        "every claim of the paper measured on the mesh (core.claims)",
        folder=False,
    )
    fig.csv(
        "claims",
        {
            "id": list(results),
            "verdict": [r.verdict for r in results.values()],
            "source": [r.source for r in results.values()],
            "summary": [r.summary for r in results.values()],
        },
        "the claims with their verdict and what each rests on",
    )
    counts = verdict_counts(results)
    fig.notes.update({claim_id: r.verdict for claim_id, r in results.items()})
    fig.caption = (
        f"{len(results)} claims of the paper measured on the mesh: {counts['holds']} hold, "
        f"{counts['fails']} fail, {counts['not_applicable']} do not apply. "
        f"{source.info.sentence}"
    )
    fig.done()
