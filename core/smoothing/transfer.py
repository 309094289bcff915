"""The parameter claims of Sec. 5, computed and checked, never hidden.

The paper's claims about λ|μ smoothing and the dual Laplacian, each with a measured verdict
(PAPER-NOTES errata):

* Taubin's rule ``−μ > λ > 0`` and the "good results" rule ``1/λ + 1/μ = 0.1`` (the
  pass-band frequency ``k_PB = 1/λ + 1/μ``). The paper's own λ = 0.6, μ = −0.5640 give
  ``k_PB = 1/0.6 − 1/0.564 ≈ −0.106`` and ``−μ = 0.564 < λ``: they break both.
* Footnote 3: ``f_{λ,μ}(t) = (1 − λt)(1 − μt)`` has its *minimum* at
  ``t̄ = (1/λ + 1/μ)/2 ∈ (0, 1)`` with ``f(t̄) = g(λ, μ) = (λ − μ)²/(−4λμ)``, and
  ``|g| < 1``. For λ > 0 > μ the parabola opens downwards (its t² coefficient is λμ < 0),
  so t̄ is its *maximum*, and ``g − 1 = (λ + μ)²/(−4λμ) ≥ 0``: ``g ≥ 1`` always.
* The bound ``‖P_dual^(k) − P_Taubin^(k)‖/‖P‖ ≤ ‖N_FV‖₂‖N_VF‖₂ g^k(λ, μ) + g^k(λ̄, μ̄)``
  and its conclusion that the gap tends to 0: with g ≥ 1 the bound never decreases. The
  gap itself is measured (Frobenius norms of the n×3 point matrices, spectral norms of the
  operators, PAPER-NOTES convention 9).
* Sec. 5.1: N_FF "optimises storage": on a closed mesh N_FF has exactly as many non-zeros
  as N_VV (3 nF = 2 nE).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .. import numeric, operators
from ..errors import ParameterError
from ..mesh import TriMesh
from ..operators import Weights
from .methods import PAPER_LAMBDA, PAPER_MU, Backend, SmoothingRun

if TYPE_CHECKING:
    import scipy.sparse as sp

PASSBAND_TARGET = 0.1
"""The paper's "good results" value of 1/λ + 1/μ."""


DIVERGENCE_RATIO = 10.0
"""Smoothing whose bounding-box diagonal grows more than this many times (smoothed / input,
or not finite) is reported as diverged: λ|μ smoothing keeps the size within a few per cent,
so such growth means |f_{λ,μ}(t)| > 1 amplified the high frequencies. The one threshold of
the CLI and the GUI."""


def diverged(diagonal_ratio: float | None) -> bool:
    """Whether a smoothed/input bounding-box diagonal ratio means divergence (None: no ratio)."""
    return diagonal_ratio is not None and not (
        math.isfinite(diagonal_ratio) and diagonal_ratio <= DIVERGENCE_RATIO
    )


@dataclass(frozen=True)
class Check:
    """One rule of Sec. 5 checked on a number: the number and whether the rule holds.

    A part of a claim, not a claim: the registry of the paper's claims and their verdicts
    is :mod:`core.claims`, whose judges read these checks.
    """

    name: str
    statement: str
    holds: bool
    value: float
    detail: str

    @property
    def fails(self) -> bool:
        return not self.holds

    @property
    def verdict(self) -> str:
        return "holds" if self.holds else "fails"


def _check_pair(lam: float, mu: float) -> tuple[float, float]:
    lam_f, mu_f = float(lam), float(mu)
    if not (math.isfinite(lam_f) and math.isfinite(mu_f)):
        raise ParameterError(f"λ and μ must be finite, got λ={lam}, μ={mu}")
    if lam_f == 0.0 or mu_f == 0.0:
        raise ParameterError(f"λ and μ must be non-zero for these formulas, got λ={lam}, μ={mu}")
    return lam_f, mu_f


def passband(lam: float, mu: float) -> float:
    """The pass-band frequency ``k_PB = 1/λ + 1/μ`` (Taubin [17]); it equals ``2 t̄``."""
    lam_f, mu_f = _check_pair(lam, mu)
    return 1.0 / lam_f + 1.0 / mu_f


def g(lam: float, mu: float) -> float:
    """``g(λ, μ) = (λ − μ)² / (−4λμ)`` (Sec. 5), the value of ``f_{λ,μ}`` at ``t̄``.

    For λμ < 0 it is evaluated as ``1 + (λ + μ)²/(−4λμ)`` (the same number, without the
    round-off that can put the direct quotient just below 1 when μ ≈ −λ).
    """
    lam_f, mu_f = _check_pair(lam, mu)
    if lam_f * mu_f < 0:
        return 1.0 + g_minus_one(lam_f, mu_f)
    return (lam_f - mu_f) ** 2 / (-4.0 * lam_f * mu_f)


def g_minus_one(lam: float, mu: float) -> float:
    """``g − 1 = (λ + μ)² / (−4λμ)``, computed without cancellation (≥ 0 for λμ < 0)."""
    lam_f, mu_f = _check_pair(lam, mu)
    return (lam_f + mu_f) ** 2 / (-4.0 * lam_f * mu_f)


def transfer_function(
    lam: float, mu: float, k: int = 1, t: np.ndarray | None = None, samples: int = 401
) -> tuple[np.ndarray, np.ndarray]:
    """``f_{λ,μ}^k(t) = [(1 − λt)(1 − μt)]^k`` on ``t ∈ [0, 2]`` (the spectrum of L).

    Returns ``(t, values)`` for a plot; pass ``t`` to evaluate elsewhere. ``μ = 0`` gives
    the Laplacian filter ``(1 − λt)^k``.
    """
    if int(k) != k or k < 0:
        raise ParameterError(f"k must be an integer >= 0, got {k}")
    ts = np.linspace(0.0, 2.0, int(samples)) if t is None else np.asarray(t, dtype=np.float64)
    return ts, ((1.0 - lam * ts) * (1.0 - mu * ts)) ** int(k)


class _CheckList:
    """Look-ups over the ``claims`` of a report (a tuple of :class:`Check`)."""

    claims: tuple[Check, ...]

    @property
    def failing(self) -> tuple[Check, ...]:
        return tuple(c for c in self.claims if c.fails)

    def claim(self, name: str) -> Check:
        for c in self.claims:
            if c.name == name:
                return c
        raise KeyError(name)


@dataclass(frozen=True)
class ParameterClaims(_CheckList):
    """Every Sec. 5 rule and claim about one (λ, μ), with its numbers and verdicts."""

    lam: float
    mu: float
    k_pb: float
    """1/λ + 1/μ."""
    g: float
    """(λ − μ)²/(−4λμ) = f_{λ,μ}(t̄)."""
    g_minus_one: float
    """(λ + μ)²/(−4λμ), exact form of g − 1."""
    t_bar: float
    """(1/λ + 1/μ)/2, the vertex of the parabola f_{λ,μ}."""
    t_bar_is_maximum: bool
    """λμ < 0: the parabola opens downwards, so f(t̄) = g is its maximum."""
    max_gain: float
    """max |f_{λ,μ}(t)| on t ∈ [0, 2] (≥ f(0) = 1)."""
    stopband_gain: float
    """|f_{λ,μ}(2)|, the gain at the highest frequency of L."""
    claims: tuple[Check, ...]


def parameter_claims(lam: float, mu: float, tolerance: float = 1e-3) -> ParameterClaims:
    """Check the paper's rules and footnote 3 for ``(λ, μ)``.

    ``tolerance`` is the absolute tolerance on ``1/λ + 1/μ = 0.1``. ``μ`` must be
    non-zero (the rules are about λ|μ pairs).

    Examples
    --------
    >>> report = parameter_claims(0.6, -0.5640)
    >>> [c.name for c in report.failing]  # doctest: +NORMALIZE_WHITESPACE
    ['taubin_order', 'passband_rule', 'g_below_one', 't_bar_in_0_1', 't_bar_is_minimum']
    """
    lam_f, mu_f = _check_pair(lam, mu)
    k_pb = passband(lam_f, mu_f)
    g_value = g(lam_f, mu_f)
    g_m1 = g_minus_one(lam_f, mu_f)
    t_bar = 0.5 * k_pb
    candidates = [0.0, 2.0] + ([t_bar] if 0.0 <= t_bar <= 2.0 else [])
    _, gains = transfer_function(lam_f, mu_f, 1, np.array(candidates))
    max_gain = float(np.max(np.abs(gains)))
    stop = float(abs((1 - 2 * lam_f) * (1 - 2 * mu_f)))
    claims = (
        Check(
            "taubin_order",
            "−μ > λ > 0 (Sec. 5, Taubin's condition)",
            bool(-mu_f > lam_f > 0),
            -mu_f - lam_f,
            f"−μ − λ = {-mu_f - lam_f:+.6g} (must be > 0, with λ = {lam_f:g} > 0)",
        ),
        Check(
            "passband_rule",
            "1/λ + 1/μ = 0.1 (Sec. 5, 'good results')",
            bool(abs(k_pb - PASSBAND_TARGET) <= tolerance),
            k_pb,
            f"k_PB = 1/λ + 1/μ = {k_pb:+.6g} (target 0.1 ± {tolerance:g})",
        ),
        Check(
            "g_below_one",
            "|g(λ, μ)| < 1 (Sec. 5, so that g^k → 0)",
            bool(abs(g_value) < 1.0),
            g_value,
            f"g = {g_value:.6g}; g − 1 = (λ+μ)²/(−4λμ) = {g_m1:.6g}"
            + (" ≥ 0 for every λ > 0 > μ" if lam_f * mu_f < 0 else ""),
        ),
        Check(
            "t_bar_in_0_1",
            "t̄ = (1/λ + 1/μ)/2 ∈ (0, 1) (footnote 3)",
            bool(0.0 < t_bar < 1.0),
            t_bar,
            f"t̄ = {t_bar:+.6g}",
        ),
        Check(
            "t_bar_is_minimum",
            "f_{λ,μ} has its minimum at t̄ (footnote 3)",
            bool(lam_f * mu_f > 0),
            lam_f * mu_f,
            f"t² coefficient λμ = {lam_f * mu_f:+.6g}: "
            + ("opens downwards, t̄ is the maximum" if lam_f * mu_f < 0 else "opens upwards"),
        ),
    )
    return ParameterClaims(
        lam=lam_f,
        mu=mu_f,
        k_pb=k_pb,
        g=g_value,
        g_minus_one=g_m1,
        t_bar=t_bar,
        t_bar_is_maximum=bool(lam_f * mu_f < 0),
        max_gain=max_gain,
        stopband_gain=stop,
        claims=claims,
    )


# --------------------------------------------------------------------------- on a mesh
LANCZOS_TOLERANCE = 1e-13
"""Relative accuracy of λ_max(AᵀA) at which :func:`spectral_norm`'s Lanczos stops."""


def spectral_norm(matrix: sp.spmatrix) -> float:
    """``‖A‖₂``, the largest singular value (dense SVD for small A).

    For a sparse A: λ_max of the smaller Gram matrix (AᵀA or AAᵀ, applied as two sparse
    products) by plain Lanczos from the all-ones vector, stopped when the a-posteriori bound
    on the top Ritz value, (β_m s_m)² / (θ₁ − θ₂), falls below :data:`LANCZOS_TOLERANCE` θ₁,
    or when θ₁ stops moving (a converged value the recurrence starts to copy). ARPACK's
    ``svds`` waits for the singular vector instead, whose convergence is slow where the top
    of the spectrum is dense (the smooth modes of a large mesh): 1.7 s and 4.4 s for N_FV
    and N_VF of the cow subdivided twice, against 0.5 s and 0.7 s here, same values to
    1e-14. ``svds`` remains the fallback if Lanczos has not converged after 20,000 steps.
    """
    rows, cols = matrix.shape
    if min(rows, cols) <= 64:
        return float(np.linalg.norm(matrix.toarray(), 2))
    a = matrix.astype(np.float64).tocsr()
    at = a.T.tocsr()
    if rows >= cols:

        def gram(x: np.ndarray) -> np.ndarray:
            return at @ (a @ x)
    else:

        def gram(x: np.ndarray) -> np.ndarray:
            return a @ (at @ x)

    value = _lanczos_largest(gram, np.ones(min(rows, cols)), LANCZOS_TOLERANCE, 20_000)
    if value is None:
        from scipy.sparse.linalg import svds  # imported only for the fallback (~0.3 s)

        return float(svds(a, k=1, return_singular_vectors=False, v0=np.ones(min(rows, cols)))[0])
    return float(np.sqrt(max(value, 0.0)))


def _lanczos_largest(
    apply: Callable[[np.ndarray], np.ndarray], start: np.ndarray, tol: float, maxiter: int
) -> float | None:
    """λ_max of the symmetric positive semidefinite operator ``apply`` (None if unconverged)."""
    from scipy.linalg import eigh_tridiagonal

    q = start / np.linalg.norm(start)
    q_prev = np.zeros_like(q)
    diagonal: list[float] = []
    off: list[float] = []
    beta, last = 0.0, -1.0
    for step in range(1, maxiter + 1):
        w = apply(q)
        alpha = float(q @ w)
        w -= alpha * q
        w -= beta * q_prev
        diagonal.append(alpha)
        beta = float(np.linalg.norm(w))
        if step % 5 == 0 or beta == 0.0:
            m = len(diagonal)
            values, vectors = eigh_tridiagonal(
                np.array(diagonal), np.array(off), select="i", select_range=(max(0, m - 2), m - 1)
            )
            theta = float(values[-1])
            if beta == 0.0 or theta <= 0.0:
                return max(theta, 0.0)
            gap = float(values[-1] - values[-2]) if m > 1 else theta
            estimate = (beta * abs(float(vectors[-1, -1]))) ** 2
            if estimate <= tol * theta * gap or abs(theta - last) <= 4e-16 * theta:
                return theta
            last = theta
        off.append(beta)
        q_prev, q = q, w / beta
    return None


@dataclass(frozen=True)
class GapReport(_CheckList):
    """Measured ‖P_dual^(k) − P_Taubin^(k)‖_F / ‖P‖_F next to the paper's bound, k = 1..K."""

    lam: float
    mu: float
    lam_bar: float
    mu_bar: float
    weights: str
    iterations: np.ndarray
    """k = 1 .. K."""
    gap: np.ndarray
    """Relative Frobenius gap for each k."""
    bound: np.ndarray
    """‖N_FV‖₂ ‖N_VF‖₂ g^k(λ, μ) + g^k(λ̄, μ̄) for each k."""
    norm_fv: float
    norm_vf: float
    g: float
    g_bar: float
    claims: tuple[Check, ...]


def relative_gap(
    mesh: TriMesh,
    lam: float,
    mu: float,
    iterations: int,
    *,
    lam_bar: float | None = None,
    mu_bar: float | None = None,
    primal_method: str = "taubin",
    weights: Weights = "uniform",
    fix_boundary: bool = False,
    backend: Backend = "auto",
    progress: Callable[[float], None] | None = None,
) -> np.ndarray:
    """``‖P_dual^(k) − P_primal^(k)‖_F / ‖P‖_F`` for k = 1..K: the gap of Sec. 5, measured.

    ``primal_method="taubin"`` compares eq. (8) with λ|μ against Taubin with λ̄|μ̄
    (default λ, μ); ``"laplacian"`` compares eq. (8) with μ = 0 against eq. (7).
    Frobenius norms are scale-safe (:func:`core.numeric.norm`). ``progress(fraction)`` is
    called every few k (it may raise to cancel).
    """
    if int(iterations) != iterations or iterations < 1:
        raise ParameterError(f"the number of iterations K must be >= 1, got {iterations}")
    if primal_method not in ("taubin", "laplacian"):
        raise ParameterError(f"primal_method is 'taubin' or 'laplacian', got {primal_method!r}")
    laplacian = primal_method == "laplacian"
    lam_bar = lam if lam_bar is None else lam_bar
    mu_bar = mu if mu_bar is None else mu_bar
    dual = SmoothingRun(
        mesh,
        "dual",
        lam,
        0.0 if laplacian else mu,
        weights=weights,
        fix_boundary=fix_boundary,
        backend=backend,
    )
    primal = SmoothingRun(
        mesh,
        "laplacian" if laplacian else "taubin",
        lam_bar,
        None if laplacian else mu_bar,
        weights=weights,
        fix_boundary=fix_boundary,
        backend=backend,
    )
    scale = max(numeric.norm(mesh.points), np.finfo(float).tiny)
    n = int(iterations)
    gap = np.empty(n)
    for i in range(n):
        gap[i] = numeric.norm(dual.points(i + 1) - primal.points(i + 1)) / scale
        if progress is not None and (i % 4 == 3 or i == n - 1):
            progress((i + 1) / n)
    return gap


def dual_taubin_gap(
    mesh: TriMesh,
    lam: float = PAPER_LAMBDA,
    mu: float = PAPER_MU,
    lam_bar: float | None = None,
    mu_bar: float | None = None,
    iterations: int = 20,
    *,
    weights: Weights = "uniform",
    backend: Backend = "auto",
    progress: Callable[[float], None] | None = None,
) -> GapReport:
    """Measure the Sec. 5 comparison of eq. (8) with Taubin on ``mesh`` for k = 1..K.

    ``λ̄, μ̄`` default to ``λ, μ`` (the paper compares "with previous λ, μ, k").
    ``progress(fraction)`` follows :func:`relative_gap` (it may raise to cancel).
    """
    lam_bar = lam if lam_bar is None else lam_bar
    mu_bar = mu if mu_bar is None else mu_bar
    if int(iterations) != iterations or iterations < 1:
        raise ParameterError(f"the number of iterations K must be >= 1, got {iterations}")
    g_value, g_bar = g(lam, mu), g(lam_bar, mu_bar)
    norm_fv = spectral_norm(operators.average_fv(mesh))
    norm_vf = spectral_norm(operators.average_vf(mesh))
    ks = np.arange(1, int(iterations) + 1)
    gap = relative_gap(mesh, lam, mu, iterations, lam_bar=lam_bar, mu_bar=mu_bar,
                       weights=weights, backend=backend, progress=progress)  # fmt: skip
    bound = norm_fv * norm_vf * g_value**ks + g_bar**ks
    k_last = int(ks[-1])
    claims = (
        Check(
            "bound_holds",
            "‖P_dual − P_Taubin‖/‖P‖ ≤ ‖N_FV‖‖N_VF‖ g^k(λ,μ) + g^k(λ̄,μ̄) (Sec. 5)",
            bool(np.all(gap <= bound)),
            float(np.max(gap - bound)),
            f"max over k of gap − bound = {np.max(gap - bound):+.4g}",
        ),
        Check(
            "bound_tends_to_zero",
            "the bound → 0 as k → ∞, since |g| < 1 (Sec. 5)",
            bool(g_value < 1.0 and g_bar < 1.0),
            float(bound[-1]),
            f"g = {g_value:.6g}, ḡ = {g_bar:.6g} ≥ 1: bound at k={k_last} is {bound[-1]:.4g} "
            f"(at k=1: {bound[0]:.4g})",
        ),
        Check(
            "gap_decreases",
            "the measured gap decreases from k = 1 to k = K",
            bool(gap[-1] < gap[0]),
            float(gap[-1]),
            f"gap at k=1: {gap[0]:.4g}, at k={k_last}: {gap[-1]:.4g}",
        ),
    )
    return GapReport(
        lam=float(lam),
        mu=float(mu),
        lam_bar=float(lam_bar),
        mu_bar=float(mu_bar),
        weights=weights,
        iterations=ks,
        gap=gap,
        bound=bound,
        norm_fv=norm_fv,
        norm_vf=norm_vf,
        g=g_value,
        g_bar=g_bar,
        claims=claims,
    )


@dataclass(frozen=True)
class StorageClaim:
    """Sec. 5.1's storage argument: non-zeros of N_FF against N_VV on ``mesh``."""

    nnz_ff: int
    nnz_vv: int
    nnz_fv: int
    nnz_vf: int
    claim: Check


def storage_claim(mesh: TriMesh) -> StorageClaim:
    """Count non-zeros: N_FF has ≤ 3 per row but twice the rows of N_VV (3nF = 2nE closed)."""
    nnz_ff = int(operators.average_ff(mesh).nnz)
    nnz_vv = int(operators.average_vv(mesh).nnz)
    nnz_fv = int(operators.average_fv(mesh).nnz)
    nnz_vf = int(operators.average_vf(mesh).nnz)
    claim = Check(
        "dual_saves_storage",
        "N_FF (≤ 3 non-zeros per row) needs less storage than N_VV (Sec. 5.1)",
        nnz_ff < nnz_vv,
        nnz_ff / nnz_vv if nnz_vv else float("nan"),
        f"nnz(N_FF) = {nnz_ff}, nnz(N_VV) = {nnz_vv}; eq. (8) also needs N_FV and N_VF "
        f"({nnz_fv} + {nnz_vf} non-zeros)",
    )
    return StorageClaim(nnz_ff, nnz_vv, nnz_fv, nnz_vf, claim)
