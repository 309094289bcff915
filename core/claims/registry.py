"""The registry of the paper's claims: each one's words, where the paper says it, how it is
measured (:mod:`core.claims.measurements`) and judged (:mod:`core.claims.judges`)."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Any

from ..errors import ParameterError
from ..limits import CLAIMS_MAX_FACES, check_size
from ..mesh import TriMesh
from ..smoothing.methods import PAPER_LAMBDA, PAPER_MU
from . import judges
from . import measurements as measure
from .judges import VERDICTS, Judgement, Verdict, finite_evidence
from .measurements import GAP_ITERATIONS, Measurements, check_parameters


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
        The numbers measured (plain ints, floats, bools, strings, lists), and the
        thresholds the verdict compared them with.
    summary : str
        The evidence in one sentence, for tables.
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
    uses_parameters: bool = False

    def as_dict(self) -> dict[str, Any]:
        """The JSON entry of one claim (``mesh-duality claims --json`` adds the GUI view)."""
        return {
            "title": self.title,
            "verdict": self.verdict,
            "statement": self.statement,
            "source": self.source,
            "evidence": self.evidence,
            "summary": self.summary,
        }


@dataclass(frozen=True)
class Claim:
    """A statement of the paper, the measurement of its numbers and the judge of them."""

    id: str
    title: str
    statement: str
    source: str
    measure: Callable[[Measurements], dict[str, Any]] = field(repr=False)
    judge: Callable[[dict[str, Any]], Judgement] = field(repr=False)
    uses_parameters: bool = False

    def check(self, measurements: Measurements) -> ClaimResult:
        """Measure this claim on ``measurements.mesh`` and judge the numbers."""
        evidence = self.measure(measurements)
        verdict, summary, criteria = self.judge(evidence)
        if verdict not in VERDICTS:  # pragma: no cover - a judge's bug
            raise ValueError(f"claim {self.id}: verdict {verdict!r}")
        return ClaimResult(
            self.id,
            self.title,
            verdict,
            self.statement,
            self.source,
            finite_evidence({**evidence, **criteria}),
            summary,
            self.uses_parameters,
        )


CLAIMS: tuple[Claim, ...] = (
    Claim(
        "theorem1",
        "Theorem 1 (eqs. 1–2)",
        "At an internal vertex with k faces: Σ (−1)ⁱ bᵢ = 0 if k is even (1); "
        "3 Σ (−1)ⁱ⁺¹ bᵢ = v + 2w if k is odd (2).",
        "Theorem 1, Sec. 4.1",
        measure.measure_theorem1,
        judges.theorem1,
    ),
    Claim(
        "genus_invariance",
        "Genus invariance",
        "The genus is invariant under duality: χ(M) = χ(M′).",
        "Sec. 3; Theorem 2",
        measure.measure_genus,
        judges.genus,
    ),
    Claim(
        "theorem2_condition",
        "Theorem 2's condition",
        "A 2-manifold triangle mesh with at least two internal vertices is reconstructed "
        "from its dual in n_F steps.",
        "Theorem 2, Sec. 4.3",
        measure.measure_theorem2,
        judges.theorem2,
    ),
    Claim(
        "eq4_seed",
        "A seed for eq. (4)",
        "Without loss of generality n₁ and n₂ are odd: eq. (4) gives v and w.",
        "Sec. 4.2, eq. (4)",
        measure.measure_eq4_seed,
        judges.eq4_seed,
    ),
    Claim(
        "footnote2_split",
        "Footnote 2's split",
        "If n₁ is even, split fₙ₁ by joining v to the midpoint of the edge opposite v.",
        "Footnote 2, Sec. 4.2",
        measure.measure_footnote2,
        judges.footnote2,
    ),
    Claim(
        "linear_cost",
        "Linear cost",
        "The reconstruction only visits all the triangles: its cost is linear in n_F.",
        "Sec. 4.2",
        measure.measure_linear_cost,
        judges.linear_cost,
    ),
    Claim(
        "eq3_stability",
        "Stability of eq. (3)",
        "Expression (3) is computationally stable.",
        "Sec. 4.2, eq. (3)",
        measure.measure_eq3_stability,
        judges.eq3_stability,
    ),
    Claim(
        "noise_growth_ek",
        "Noise ∝ eᵏ",
        "After k steps, (3) is affected by an error proportional to eᵏ.",
        "Sec. 4.3, Fig. 6",
        measure.measure_noise,
        judges.noise,
    ),
    Claim(
        "lsq_noise_amplification",
        "Least-squares noise",
        "Sec. 4.3 measures noise through eqs. (3)–(4) only; it says nothing of least squares (6).",
        "Sec. 4.3, eq. (6)",
        measure.measure_lsq_noise,
        judges.lsq_noise,
    ),
    Claim(
        "lsq_cubic_cost",
        "Least squares O(n³)",
        "The least-squares solution of N_FV P = B (6) costs O(n_V³).",
        "Sec. 4.3; Sec. 6",
        measure.measure_lsq_cost,
        judges.lsq_cost,
    ),
    Claim(
        "lsq_approximate",
        "Least squares approximate",
        "Least squares gives only a family of approximate meshes P̄ + ker N_FV, not M.",
        "Sec. 4.3, eq. (6)",
        measure.measure_lsq_approximate,
        judges.lsq_approximate,
    ),
    Claim(
        "taubin_rule",
        "Taubin's rules",
        "−μ > λ > 0, and good results need 1/λ + 1/μ = 0.1 (paper: λ = 0.6, μ = −0.5640).",
        "Sec. 5",
        measure.measure_taubin_rule,
        judges.taubin_rule,
        uses_parameters=True,
    ),
    Claim(
        "g_bound",
        "|g(λ, μ)| < 1",
        "Because |λ|, |μ| < 1, |g(λ, μ)| = |(λ − μ)²/(−4λμ)| < 1, the minimum of "
        "f_λ,μ(t) at t̄ ∈ (0, 1).",
        "Sec. 5, footnote 3",
        measure.measure_g_bound,
        judges.g_bound,
        uses_parameters=True,
    ),
    Claim(
        "dual_taubin_convergence",
        "Dual → Taubin convergence",
        "‖P_smooth⁽ᵏ⁾ − P_Taubin⁽ᵏ⁾‖/‖P‖ ≤ ‖N_FV‖‖N_VF‖gᵏ(λ, μ) + gᵏ(λ̄, μ̄) → 0 as k → ∞.",
        "Sec. 5",
        measure.measure_convergence,
        judges.convergence,
        uses_parameters=True,
    ),
    Claim(
        "nff_storage",
        "N_FF saves storage",
        "N_FF has at most three non-zeros per row: dual smoothing optimises storage.",
        "Sec. 5.1",
        measure.measure_storage,
        judges.storage,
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


MAX_FACES = CLAIMS_MAX_FACES
"""The size rule of :func:`check_claims` (:data:`core.limits.CLAIMS_MAX_FACES`)."""
CLAIMS_LIFT = (
    "lift the limit (check_claims(..., max_faces=None); on the command line --max-faces 0)"
)


def check_claims(
    mesh: TriMesh,
    lam: float = PAPER_LAMBDA,
    mu: float = PAPER_MU,
    *,
    ids: Iterable[str] | None = None,
    gap_iterations: int = GAP_ITERATIONS,
    progress: Callable[[float], None] | None = None,
    max_faces: int | None = MAX_FACES,
    status: Callable[[str], None] | None = None,
) -> dict[str, ClaimResult]:
    """Measure the claims ``ids`` (default: all of :data:`CLAIMS`) on ``mesh``.

    λ and μ (default: the paper's 0.6 and −0.5640) enter the claims of Sec. 5 only
    (:data:`PARAMETER_CLAIM_IDS`). ``progress(fraction)`` is called before each claim (it
    may raise to cancel), ``status(title)`` too, with the claim's title. A mesh of more
    than ``max_faces`` faces (default :data:`MAX_FACES`; None for no limit) is refused
    with :class:`~core.errors.MeshTooLargeError` before anything is measured. Returns the
    results keyed by claim id, in registry order.
    """
    check_size(mesh.n_faces, max_faces, "claims", CLAIMS_LIFT)
    wanted = CLAIM_IDS if ids is None else tuple(ids)
    chosen = [claim(i) for i in wanted]
    if int(gap_iterations) != gap_iterations or gap_iterations < 1:
        raise ParameterError(f"gap_iterations must be an integer >= 1, got {gap_iterations}")
    check_parameters(float(lam), float(mu))
    measurements = Measurements(mesh, lam, mu, int(gap_iterations))
    results: dict[str, ClaimResult] = {}
    for i, c in enumerate(sorted(chosen, key=lambda c: CLAIM_IDS.index(c.id))):
        if progress is not None:
            progress(i / len(chosen))
        if status is not None:
            status(f"[{i + 1}/{len(chosen)}] {c.title}")
        results[c.id] = c.check(measurements)
    if progress is not None:
        progress(1.0)
    return results


def verdict_counts(results: dict[str, ClaimResult]) -> dict[str, int]:
    """How many claims hold, fail and do not apply."""
    return {v: sum(1 for r in results.values() if r.verdict == v) for v in VERDICTS}
