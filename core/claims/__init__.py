"""The paper's claims, each measured on a mesh: one registry for the CLI, the GUI and figures.

Every statement of the paper that PAPER-NOTES lists as an erratum, and the results it
builds on, is a :class:`Claim` (:mod:`core.claims.registry`) with the paper's words, a
measurement (:mod:`core.claims.measurements`: numbers computed with the rest of ``core``)
and a judge (:mod:`core.claims.judges`: numbers to a verdict). :func:`check_claims` runs
them on one mesh (and one λ, μ) and returns a :class:`ClaimResult` per claim:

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

Every verdict is deterministic: costs are judged from operation counts (face visits of
eq. (3), sparse work of eq. (6)) on the mesh and its 4× subdivision, never from a clock;
wall-clock timings of the same runs are in ``benchmarks/bench_claims_scaling.py``.

Examples
--------
>>> from mesh_duality.core import generators
>>> results = check_claims(generators.icosphere(2), ids=("eq4_seed", "taubin_rule"))
>>> {name: r.verdict for name, r in results.items()}
{'eq4_seed': 'fails', 'taubin_rule': 'fails'}
"""

from .judges import VERDICTS, Verdict, finite_evidence
from .measurements import GAP_ITERATIONS, Measurements
from .registry import (
    CLAIM_IDS,
    CLAIMS,
    PARAMETER_CLAIM_IDS,
    Claim,
    ClaimResult,
    check_claims,
    claim,
    verdict_counts,
)

__all__ = [
    "CLAIMS",
    "CLAIM_IDS",
    "GAP_ITERATIONS",
    "PARAMETER_CLAIM_IDS",
    "VERDICTS",
    "Claim",
    "ClaimResult",
    "Measurements",
    "Verdict",
    "check_claims",
    "claim",
    "finite_evidence",
    "verdict_counts",
]
