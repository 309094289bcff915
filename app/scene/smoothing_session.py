"""The Smoothing tab's model, without Qt: requests, the computed outcome and its texts.

A :class:`SmoothingRequest` holds every parameter the views depend on (noise, σ, seed,
method, weights, λ, μ, k); a :class:`SmoothingSession` turns it into a
:class:`SmoothingOutcome` inside task-runner jobs: the noisy input, the dual (eq. 8)
``P^(k) = N_VF f_{λ,μ}^k(L′) N_FV P`` and Taubin (or eq. 7) results and their errors
against the clean mesh (:mod:`core.metrics`), from checkpointed
:class:`core.smoothing.methods.SmoothingRun` iterates, so a k move costs |Δk| iterations.
:func:`readout_html` and :func:`rules_html` give the readout table and the parameter rules
of Sec. 5 (k_PB = 1/λ + 1/μ, g(λ, μ)) as rich text for the tab's labels.
"""

from __future__ import annotations

import dataclasses
import threading
import time
from collections import OrderedDict
from concurrent.futures import Future
from dataclasses import dataclass, field

import numpy as np

from ...core.concurrency import side_by_side
from ...core.kernels import one_thread_here
from ...core.mesh import TriMesh
from ...core.metrics import (
    ErrorArrays,
    ErrorReference,
    MeshComparison,
    VertexErrors,
    error_arrays,
    finish_error_arrays,
    vertex_error_pass,
)
from ...core.smoothing import perturbation, transfer
from ...core.smoothing.filter_basis import FilterBasis, filter_polynomial_degree
from ...core.smoothing.methods import PAPER_LAMBDA, PAPER_MU, SmoothingRun

CHUNK = 16
"""Iterations between two progress reports (a superseded job stops there)."""
KEPT_RUNS = 2
"""Pairs of :class:`SmoothingRun` kept (the shown λ, μ and the one computed ahead)."""
KEPT_OUTCOME_BYTES = 64 * 2**20
"""Computed outcomes are kept up to this many bytes (at least the two newest)."""
BASIS_BYTES = 192 * 2**20
"""The Chebyshev bases of a λ or μ move (:class:`core.smoothing.filter_basis.FilterBasis`, dual and
primal) are kept when together they hold at most this many bytes (a 10⁵-face mesh at
k = 10: 50 MiB); beyond it every λ, μ is computed by iterating."""


@dataclass(frozen=True)
class SmoothingRequest:
    """Everything the views depend on; the controls stand for one of these."""

    noise: str
    sigma: float
    seed: int
    method: str
    """``"taubin"`` or ``"laplacian"`` (the primal method; the dual uses the same λ, μ)."""
    weights: str
    fix_boundary: bool
    lam: float
    mu: float
    k: int
    colour: str = field(default="vertex", compare=False)
    """What the job prepares the colour range for (not part of the smoothing)."""
    percentile: float | None = field(default=None, compare=False)

    @property
    def dual_mu(self) -> float:
        return 0.0 if self.method == "laplacian" else self.mu

    @property
    def primal_mu(self) -> float | None:
        return None if self.method == "laplacian" else self.mu

    @property
    def noise_key(self) -> tuple:
        return (self.noise, self.sigma, self.seed) if self.sigma > 0 else ("none",)

    @property
    def run_key(self) -> tuple:
        return (*self.noise_key, self.method, self.weights, self.fix_boundary, self.lam,
                self.dual_mu)  # fmt: skip


@dataclass(frozen=True)
class SmoothingOutcome:
    """One computed state of the tab (made in a pool thread, shown on the GUI thread).

    The smoothed points come with their d_v (``dual_vertex``, ``primal_vertex``); the
    pass over the faces (d_n, normal angles, volume: :attr:`dual_errors`,
    :attr:`primal_errors`) may still be running on a thread of its own (``errors``), so a
    view coloured by d_v is drawn meanwhile: a render keeps one core of the two busy
    (software OpenGL's rasteriser scarcely uses the second), and that pass takes the
    other. Reading the errors waits for it."""

    request: SmoothingRequest
    clean: TriMesh
    noisy: TriMesh
    noisy_errors: ErrorArrays
    dual_vertex: VertexErrors
    primal_vertex: VertexErrors
    errors: Future
    """Of ``(dual_errors, primal_errors)``."""
    seconds: float

    @property
    def dual_points(self) -> np.ndarray:
        return self.dual_vertex.points

    @property
    def primal_points(self) -> np.ndarray:
        return self.primal_vertex.points

    @property
    def dual_errors(self) -> ErrorArrays:
        return self.errors.result()[0]

    @property
    def primal_errors(self) -> ErrorArrays:
        return self.errors.result()[1]

    def colour_errors(self, mode: str) -> list[VertexErrors] | list[ErrorArrays]:
        """The dual's and the primal's errors a colouring by ``mode`` reads (d_v needs
        only the vertices' pass)."""
        if mode == "vertex":
            return [self.dual_vertex, self.primal_vertex]
        return [self.dual_errors, self.primal_errors]


def _face_passes(first: tuple[VertexErrors, VertexErrors]) -> Future:
    """The passes over the faces of both results, on a thread of their own."""
    done: Future = Future()

    def run() -> None:
        one_thread_here()
        try:
            done.set_result(tuple(finish_error_arrays(errors) for errors in first))
        except BaseException as exc:  # raised again where the errors are read
            done.set_exception(exc)

    threading.Thread(target=run, name="smoothing errors", daemon=True).start()
    return done


class SmoothingSession:
    """The noisy input, the :class:`SmoothingRun` pairs of the newest parameters and the
    outcomes computed so far.

    Used inside task-runner jobs, one at a time (``lock``): the runs keep their
    checkpointed iterates between jobs, so a k move advances from the nearest one; the
    outcomes are kept (up to :data:`KEPT_OUTCOME_BYTES`), so a request computed before,
    e.g. ahead of a slider, is shown without a job (:meth:`cached`).
    """

    def __init__(self, clean: TriMesh) -> None:
        self.clean = clean
        self.lock = threading.Lock()
        self._noise_key: tuple | None = None
        self._noisy: TriMesh = clean
        self._noisy_errors: ErrorArrays | None = None
        self._runs: OrderedDict[tuple, tuple[SmoothingRun, SmoothingRun]] = OrderedDict()
        self._outcomes: OrderedDict[SmoothingRequest, SmoothingOutcome] = OrderedDict()
        self._reference: ErrorReference | None = None
        self._last: SmoothingRequest | None = None
        self._bases: tuple[tuple, FilterBasis, FilterBasis] | None = None
        self._building: threading.Thread | None = None
        self.basis_outcomes = 0
        """Outcomes computed from the Chebyshev bases (for tests and benchmarks)."""

    @property
    def reference(self) -> ErrorReference:
        """The clean mesh's normals, volume and bbox, computed once (in a job)."""
        if self._reference is None:
            self._reference = ErrorReference(self.clean)
        return self._reference

    def noisy(self, request: SmoothingRequest) -> tuple[TriMesh, ErrorArrays]:
        if request.noise_key != self._noise_key or self._noisy_errors is None:
            if request.sigma > 0:
                noisy = perturbation.perturb(self.clean, request.noise, request.sigma, request.seed)
            else:
                noisy = self.clean
            self._noisy, self._noise_key = noisy, request.noise_key
            self._noisy_errors = error_arrays(noisy, self.clean)
        return self._noisy, self._noisy_errors

    def runs(self, request: SmoothingRequest, noisy: TriMesh) -> tuple[SmoothingRun, SmoothingRun]:
        """The two checkpointed runs of ``request``'s noise, method, weights, λ and μ (the
        newest :data:`KEPT_RUNS` pairs are kept, so a value computed ahead does not throw
        away the iterates of the shown one)."""
        key = request.run_key
        runs = self._runs.get(key)
        if runs is None:
            options = {"weights": request.weights, "fix_boundary": request.fix_boundary}
            dual = SmoothingRun(noisy, "dual", request.lam, request.dual_mu, **options)
            primal = SmoothingRun(noisy, request.method, request.lam, request.primal_mu, **options)
            runs = self._runs[key] = (dual, primal)
        self._runs.move_to_end(key)
        while len(self._runs) > KEPT_RUNS:
            self._runs.popitem(last=False)
        return runs

    @staticmethod
    def _basis_key(request: SmoothingRequest) -> tuple | None:
        """What the bases of ``request`` depend on (not λ, μ), or None when it has none:
        Taubin's or eq. (7)'s boundary reset is no polynomial of L (core.smoothing.filter_basis)."""
        if request.fix_boundary:
            return None
        dual = filter_polynomial_degree("dual", request.dual_mu, request.k)
        primal = filter_polynomial_degree(request.method, request.primal_mu, request.k)
        return (*request.noise_key, request.method, request.weights, dual, primal)

    def bases(
        self, request: SmoothingRequest, noisy: TriMesh
    ) -> tuple[FilterBasis, FilterBasis] | None:
        """The dual and primal Chebyshev bases of ``request``'s noise, method, weights and
        k, if made already, else None. A request that moves λ or μ of the last one and
        nothing else starts making them on a thread of their own (about one run's work,
        and fresh memory: they do not hold up this job), for the moves that follow: from
        the bases a λ or μ costs a few scaled sums instead of 2k sparse passes."""
        key = self._basis_key(request)
        bases = self._bases
        if key is None:
            return None
        if bases is not None and bases[0] == key:
            return bases[1], bases[2]
        last = self._last
        moved = last is not None and (last.lam, last.mu) != (request.lam, request.mu)
        if not moved or self._basis_key(last) != key:  # type: ignore[arg-type]
            return None
        states = (key[-2] + key[-1] + 2) * noisy.n_vertices  # (FilterBasis.nbytes)
        if states * 3 * 8 <= BASIS_BYTES and (
            self._building is None or not self._building.is_alive()
        ):
            self._building = threading.Thread(
                target=self._make_bases, args=(key, noisy, request.weights), daemon=True,
                name="smoothing bases",
            )  # fmt: skip
            self._building.start()
        return None

    def _make_bases(self, key: tuple, noisy: TriMesh, weights: str) -> None:
        one_thread_here()
        self._bases = None  # (the old ones go first)
        dual = FilterBasis(noisy, True, key[-2], weights)  # type: ignore[arg-type]
        primal = FilterBasis(noisy, False, key[-1], weights)  # type: ignore[arg-type]
        self._bases = (key, dual, primal)  # (one assignment: jobs see both or neither)

    def join_bases(self, timeout: float | None = None) -> None:
        """Wait for bases being made (tests and benchmarks)."""
        if self._building is not None:
            self._building.join(timeout)

    def cached(self, request: SmoothingRequest) -> SmoothingOutcome | None:
        """The outcome of ``request`` if a job computed it already, else None.

        For the GUI thread: it never waits for the lock (a job may hold it for a while);
        one ``get`` of the ordered dict is atomic, and jobs change it only under ``lock``."""
        return self._outcomes.get(request)

    def _keep(self, outcome: SmoothingOutcome) -> None:
        self._outcomes[outcome.request] = outcome
        self._outcomes.move_to_end(outcome.request)
        size = 0
        for first in (outcome.dual_vertex, outcome.primal_vertex):  # points, d_v and d_n
            size += first.points.nbytes + first.d_v.nbytes + 8 * outcome.clean.n_faces
        kept = max(2, KEPT_OUTCOME_BYTES // max(size, 1))
        while len(self._outcomes) > kept:
            self._outcomes.popitem(last=False)

    def compute(self, request: SmoothingRequest, progress) -> SmoothingOutcome:
        """The outcome of ``request`` (from the cache when computed before)."""
        one_thread_here()
        with self.lock:
            start = time.perf_counter()
            progress(0.0)  # a superseded job stops here, before any work
            outcome = self._outcomes.get(request)
            if outcome is not None:
                self._outcomes.move_to_end(request)
                for errors in outcome.colour_errors(request.colour):
                    errors.upper(request.colour, request.percentile)
                return outcome
            noisy, noisy_errors = self.noisy(request)
            k = int(request.k)
            reference = self.reference
            bases = self.bases(request, noisy)
            self._last = request

            runs = None if bases is not None else self.runs(request, noisy)
            if bases is not None:
                self.basis_outcomes += 1

            def smoothed(dual: bool, report) -> VertexErrors:
                """The points of the dual (eq. 8) or primal smoother, and their d_v."""
                one_thread_here()  # (numba's setting is per thread)
                if bases is not None:  # a λ or μ move: a few scaled sums
                    method, mu = ("dual", request.dual_mu) if dual else (
                        request.method, request.primal_mu)  # fmt: skip
                    basis = bases[0] if dual else bases[1]
                    points = basis.points(method, request.lam, mu, k, request.fix_boundary)
                else:
                    run = runs[0] if dual else runs[1]  # type: ignore[index]
                    base = max(c for c in run.checkpoint_iterations if c <= k)
                    for target in range(base + CHUNK, k, CHUNK):
                        run.state(target)
                        report(0.8 * target / max(k, 1))
                    points = run.points(k)
                    report(0.85)  # a cancelled job stops after each kernel
                return vertex_error_pass(points, reference)

            # the dual and the primal on two threads (their kernels release the GIL): the
            # views wait for this job, so it may take both cores; only this thread reports
            # progress, and a cancel raised there stops after both have finished
            first = side_by_side(
                lambda: smoothed(True, progress), lambda: smoothed(False, lambda _: None)
            )
            progress(0.9)
            outcome = SmoothingOutcome(request, self.clean, noisy, noisy_errors, *first,
                                       _face_passes(first), 0.0)  # fmt: skip
            for errors in outcome.colour_errors(request.colour):  # the colour range, here
                errors.upper(request.colour, request.percentile)  # (not on the GUI thread)
            outcome = dataclasses.replace(outcome, seconds=time.perf_counter() - start)
            self._keep(outcome)
            return outcome


# --------------------------------------------------------------------------- texts
def diverged(comparison: MeshComparison) -> bool:
    """Whether a smoothed mesh blew up: its bbox diagonal ratio is not finite or exceeds
    :data:`core.smoothing.transfer.DIVERGENCE_RATIO` (the one threshold of the CLI and the GUI)."""
    return transfer.diverged(comparison.bounding_box_diagonal_ratio)


def input_title(request: SmoothingRequest) -> str:
    """The input view's title: the loaded mesh (Fig. 7) or the noise that perturbed it."""
    if request.sigma <= 0:
        return "Input: the loaded mesh (no noise, Fig. 7)"
    kind = "normal error" if request.noise == "normal" else "isotropic noise"
    return f"Noisy input: {kind}, σ = {request.sigma:g} ℓ̄, seed {request.seed}"


def readout_html(outcome: SmoothingOutcome) -> tuple[str, list[str]]:
    """The readout table (RMS and max d_v, mean normal angle, volume ratio of the input and
    of both results) as rich text, and the names of the results that diverged."""
    request = outcome.request
    primal_name = "Taubin λ|μ" if request.method == "taubin" else "Laplacian (7)"
    rows = (
        ("input" if request.sigma <= 0 else "noisy input", outcome.noisy_errors),
        ("dual (eq. 8)", outcome.dual_errors),
        (primal_name, outcome.primal_errors),
    )
    head = "".join(
        f"<th align='right' style='padding:0 6px'>{h}</th>"
        for h in ("RMS d<sub>v</sub>", "max d<sub>v</sub>", "mean ∠n", "vol. ratio")
    )
    body = ""
    for name, errors in rows:
        c = errors.comparison
        volume = "n/a" if c.volume_ratio is None else f"{c.volume_ratio:.6f}"
        cells = (
            f"{c.rms_vertex_error:.4e}",
            f"{c.max_vertex_error:.4e}",
            f"{c.mean_normal_angle_deg:.3f}°",
            volume,
        )
        body += f"<tr><td style='white-space:nowrap'><b>{name}</b></td>" + "".join(
            f"<td align='right' style='padding:0 6px'>{v}</td>" for v in cells
        ) + "</tr>"  # fmt: skip
    reference = "the loaded mesh" if request.sigma > 0 else "the input"
    if outcome.dual_errors.comparison.volume_ratio is None:
        reference += " (open mesh: no volume)"
    names = [name for name, errors in rows[1:] if diverged(errors.comparison)]
    alarm = ""
    if names:
        alarm = (
            f"<div style='color:#b42318'><b>Diverged</b>: {' and '.join(names)} "
            f"grew over {transfer.DIVERGENCE_RATIO:g}× the input's size — f<sup>k</sup> amplifies "
            "the frequencies t where |f(t)| &gt; 1 (see the transfer plot); these numbers "
            "and colours describe a blow-up, not a smoothing.</div>"
        )
    text = (
        f"{alarm}"
        f"<table cellspacing='0' cellpadding='1'><tr><th></th>{head}</tr>{body}</table>"
        f"<div style='color:#555'>errors against {reference}; k = {request.k}, "
        f"{request.weights} weights{', boundary fixed' if request.fix_boundary else ''}; "
        f"computed in {outcome.seconds * 1000:.0f} ms</div>"
    )
    return text, names


def rules_html(lam: float, mu: float, method: str) -> tuple[str, str | None]:
    """k_PB, g and the paper's rules for λ, μ as rich text, and the warning when the rules
    (−μ > λ > 0, 1/λ + 1/μ = 0.1, Sec. 5) are broken (None when they hold)."""
    if method == "laplacian" or mu == 0.0:
        return (
            f"Laplacian filter f<sub>λ</sub>(t) = 1 − λt, λ = {lam:g}: "
            "−μ &gt; λ &gt; 0 and 1/λ + 1/μ = 0.1 do not apply (μ = 0)."
        ), None
    claims = transfer.parameter_claims(lam, mu)
    order, passband = claims.claim("taubin_order"), claims.claim("passband_rule")
    mark = {True: "<span style='color:#1a7f37'>✓</span>",
            False: "<span style='color:#b42318'>✗</span>"}  # fmt: skip
    rules = (
        f"k<sub>PB</sub> = 1/λ + 1/μ = <b>{claims.k_pb:+.4f}</b> {mark[passband.holds]} "
        f"(rule: 0.1) &nbsp; −μ − λ = {-mu - lam:+.4f} {mark[order.holds]} (rule: &gt; 0)"
        f"<br>g(λ, μ) = (λ − μ)²/(−4λμ) = <b>{claims.g:.6g}</b> at t̄ = {claims.t_bar:+.4f}: "
        "the maximum of f<sub>λ,μ</sub> (footnote 3 says minimum), and g ≥ 1 for every "
        "λ &gt; 0 &gt; μ, so Sec. 5's bound never shrinks"
    )
    broken = [c for c in (order, passband) if c.fails]
    if not broken:
        return rules, None
    paper = (lam, mu) == (PAPER_LAMBDA, PAPER_MU)
    which = " and ".join(c.statement.split(" (")[0] for c in broken)
    warning = (
        f"<b>λ = {lam:g}, μ = {mu:g}{' (the paper’s values)' if paper else ''} break the "
        f"paper’s own rule{'s' if len(broken) > 1 else ''} {which}</b>: "
        f"k<sub>PB</sub> = {claims.k_pb:+.4f}, −μ − λ = {-mu - lam:+.4f}. "
        "“Taubin preset” sets λ = 0.6307, μ = −0.6732 (k<sub>PB</sub> ≈ 0.1)."
    )
    return rules, warning
