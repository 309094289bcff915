"""Laplacian, Taubin λ|μ and dual Laplacian smoothing (Sec. 5, eqs. 7 and 8).

==============  =====================================================================
method          k iterations of (0-based rows; the paper numbers them from 1)
==============  =====================================================================
``laplacian``   P ← f_λ(L) P = (I − λL) P                                  (eq. 7)
``taubin``      P ← f_μ(L) f_λ(L) P: (I − λL) then (I − μL)         (Sec. 5, [17])
``dual``        B = N_FV P;  B ← (I − μL')(I − λL') B;  P = N_VF B          (eq. 8)
==============  =====================================================================

``L = I − N_VV`` and ``L' = I − N_FF`` come from :mod:`core.operators` (cached per mesh,
so a call with new λ, μ or k reuses them). ``μ = 0`` with ``dual`` is the plain dual
Laplacian (the μ pass is skipped: f_0 = I). At ``k = 0`` eq. (8) gives
``N_VF N_FV P ≠ P``, as in the paper. Weights (PAPER-NOTES convention 8): ``"uniform"``
(eq. 7's constant weights) or ``"inverse-distance"`` (1/‖p_i − p_j‖ in N_VV, 1/‖b_i − b_j‖
between barycenters in N_FF), both computed once from the mesh being smoothed.

Boundary vertices move by default (the matrix form). ``fix_boundary=True`` puts the
primal boundary vertices back at their input positions after every iteration of the
primal methods, and after the final N_VF average of the dual method. Vertices in no face
keep their positions under every method.

Two implementations compute the same numbers (to round-off, checked to 1e-12 in the
tests): fused numba kernels over operators reordered once in breadth-first order, and
plain scipy sparse products (:mod:`core.smoothing.engines`). :data:`BACKEND` says which
one ``backend="auto"`` uses.

A slider over k uses :class:`SmoothingRun`, which keeps checkpointed iterates (a bounded
number of copies) and advances from the nearest one.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from .. import kernels, operators
from ..coerce import MeshLike, as_mesh
from ..errors import ParameterError
from ..mesh import TriMesh
from ..operators import Weights
from . import engines

Method = Literal["laplacian", "taubin", "dual"]
METHODS: tuple[str, ...] = ("laplacian", "taubin", "dual")
Backend = Literal["auto", "numba", "numpy"]
BACKENDS: tuple[str, ...] = ("auto", "numba", "numpy")

BACKEND: str = "numba" if kernels.AVAILABLE else "numpy"
"""The implementation ``backend="auto"`` uses: ``"numba"`` (fast path) or ``"numpy"``."""

PAPER_LAMBDA = 0.6
PAPER_MU = -0.5640
PAPER_ITERATIONS = 10
"""The paper's values (Figs. 7, 10; Fig. 9 uses k = 20). They break its own rules."""

TAUBIN_LAMBDA = 0.6307
TAUBIN_MU = -0.6732
"""Taubin's classic choice: −μ > λ > 0 and k_PB = 1/λ + 1/μ ≈ 0.1."""

DEFAULTS: dict[str, tuple[float, float | None]] = {
    "laplacian": (PAPER_LAMBDA, None),
    "taubin": (PAPER_LAMBDA, PAPER_MU),
    "dual": (PAPER_LAMBDA, PAPER_MU),
}
"""Each method's (λ, μ) when none is given, whichever entry point is used (:func:`smooth`,
its shortcuts, the command line, the window): the paper's, as Figs. 7, 9 and 10 compare
eq. (8) with Taubin "with previous λ, μ, k". They break the paper's own rules (reported
by :mod:`core.smoothing.transfer`); Taubin's own pair: :data:`TAUBIN_LAMBDA`, :data:`TAUBIN_MU`."""


def defaults(method: str, lam: float | None, mu: float | None) -> tuple[float, float | None]:
    """``(lam, mu)`` with each ``None`` replaced by ``method``'s :data:`DEFAULTS`."""
    if method not in DEFAULTS:
        raise ParameterError(
            f"unknown smoothing method {method!r}; choose one of {', '.join(METHODS)}"
        )
    default_lam, default_mu = DEFAULTS[method]
    return (default_lam if lam is None else lam), (default_mu if mu is None else mu)


# --------------------------------------------------------------------------- parameters
def check_parameters(method: str, lam: float, mu: float | None, iterations: int) -> None:
    """Raise :class:`~core.errors.ParameterError` unless the parameters make sense.

    ``method`` is one of :data:`METHODS`; ``λ > 0`` finite; ``μ ≤ 0`` finite (ignored by
    ``laplacian``); ``k ≥ 0`` an integer.
    """
    if method not in METHODS:
        raise ParameterError(
            f"unknown smoothing method {method!r}; choose one of {', '.join(METHODS)}"
        )
    if isinstance(iterations, bool) or not isinstance(iterations, int | np.integer):
        raise ParameterError(f"the number of iterations k must be an integer, got {iterations!r}")
    if iterations < 0:
        raise ParameterError(f"the number of iterations k must be >= 0, got {iterations}")
    if not _is_real(lam) or not math.isfinite(float(lam)):
        raise ParameterError(f"λ must be a finite number, got {lam!r}")
    if float(lam) <= 0:
        raise ParameterError(f"λ must be > 0 (it scales the smoothing step), got {lam}")
    if method != "laplacian":
        if mu is None or not _is_real(mu) or not math.isfinite(float(mu)):
            raise ParameterError(f"μ must be a finite number, got {mu!r}")
        if float(mu) > 0:
            raise ParameterError(
                f"μ must be <= 0 (the inflating step of λ|μ; 0 turns it off), got {mu}"
            )


def _is_real(value: object) -> bool:
    return isinstance(value, int | float | np.integer | np.floating) and not isinstance(value, bool)


def resolve_backend(backend: str = "auto") -> str:
    """``"numba"`` or ``"numpy"`` for a requested backend (``"auto"`` means :data:`BACKEND`)."""
    if backend not in BACKENDS:
        raise ParameterError(f"unknown backend {backend!r}; choose one of {', '.join(BACKENDS)}")
    if backend == "auto":
        return BACKEND
    if backend == "numba" and not kernels.AVAILABLE:
        raise ParameterError("the numba backend is not available (numba is not installed)")
    return backend


@dataclass(frozen=True)
class SmoothingParameters:
    """One smoother: method, λ, μ (``None`` for ``laplacian``), weights and boundary rule."""

    method: Method
    lam: float
    mu: float | None
    weights: Weights = "uniform"
    fix_boundary: bool = False

    def __post_init__(self) -> None:
        check_parameters(self.method, self.lam, self.mu, 0)
        operators.check_weights(self.weights)
        object.__setattr__(self, "lam", float(self.lam))
        if self.method == "laplacian":
            object.__setattr__(self, "mu", None)
        else:
            object.__setattr__(self, "mu", float(self.mu))  # type: ignore[arg-type]

    @property
    def factors(self) -> tuple[float, ...]:
        """The c of each pass ``I − cL`` in one iteration (a zero μ pass is skipped)."""
        if self.method == "laplacian" or self.mu == 0.0:
            return (self.lam,)
        return (self.lam, float(self.mu))  # type: ignore[arg-type]

    @property
    def is_dual(self) -> bool:
        return self.method == "dual"


@dataclass(frozen=True)
class SmoothingResult:
    """Smoothed positions (nV, 3), in the input's vertex order, and what it cost."""

    points: np.ndarray
    parameters: SmoothingParameters
    iterations: int
    backend: str
    seconds_operators: float
    """Building (or fetching from the cache) the operators, reordering, JIT loading."""
    seconds_smoothing: float
    """The k iterations alone, including B = N_FV P and the N_VF average for ``dual``."""


def prepare(
    mesh: MeshLike, method: Method = "dual", weights: Weights = "uniform", backend: Backend = "auto"
) -> float:
    """Build and cache what ``method`` needs on ``mesh``; return the seconds it took.

    A second call (or any call with other λ, μ, k) finds everything cached and returns ~0.
    """
    mesh = as_mesh(mesh, "prepare")
    if method not in METHODS:
        raise ParameterError(
            f"unknown smoothing method {method!r}; choose one of {', '.join(METHODS)}"
        )
    operators.check_weights(weights)
    chosen = resolve_backend(backend)
    start = time.perf_counter()
    engines.engine(mesh, method == "dual", weights, chosen)
    return time.perf_counter() - start


def _reset_rule(
    engine: engines.Engine, state: np.ndarray, params: SmoothingParameters
) -> engines.ResetRule:
    if engine.is_dual or not params.fix_boundary or engine.boundary.shape[0] == 0:
        return None
    return engine.boundary, state[engine.boundary].copy()


# --------------------------------------------------------------------------- one-shot API
def smooth(
    mesh: MeshLike,
    method: Method = "dual",
    lam: float | None = None,
    mu: float | None = None,
    iterations: int = PAPER_ITERATIONS,
    *,
    weights: Weights = "uniform",
    fix_boundary: bool = False,
    backend: Backend = "auto",
    keep_engine: bool = True,
) -> SmoothingResult:
    """Smooth ``mesh`` with ``method`` for ``iterations`` iterations (eq. 7, Taubin, eq. 8).

    Parameters
    ----------
    mesh : TriMesh
        The mesh to smooth (its points are the input P; inverse-distance weights come from
        them).
    method : {"laplacian", "taubin", "dual"}
    lam, mu : float, optional
        λ > 0 and μ ≤ 0 (μ is ignored by ``laplacian``; ``μ = 0`` with ``dual`` is the
        plain dual Laplacian); ``None``: the method's :data:`DEFAULTS` (the paper's).
    iterations : int
        k ≥ 0.
    weights : {"uniform", "inverse-distance"}
    fix_boundary : bool
        Keep the primal boundary vertices at their input positions.
    backend : {"auto", "numba", "numpy"}
    keep_engine : bool
        Keep the engine (its tables and state buffers) on the mesh for the next call;
        False for a one-shot call: the engines cached on the mesh are dropped and this
        one is freed when the call returns, the tables only its first step reads before
        the iterations (less memory at the peak: 12 bytes per face for the dual).

    Returns
    -------
    SmoothingResult
        ``points`` (nV, 3) in the input's vertex order, plus the timings.

    Examples
    --------
    >>> from mesh_duality.core import generators
    >>> from mesh_duality.core.smoothing.methods import smooth
    >>> sphere = generators.icosphere(2)
    >>> result = smooth(sphere, "dual", 0.6307, -0.6732, 10, backend="numpy")
    >>> result.points.shape
    (162, 3)
    """
    mesh = as_mesh(mesh, "smooth")
    lam, mu = defaults(method, lam, mu)
    check_parameters(method, lam, mu, iterations)
    params = SmoothingParameters(method, lam, mu, weights, fix_boundary)
    chosen = resolve_backend(backend)
    seconds_operators = prepare(mesh, method, weights, chosen)  # type: ignore[arg-type]
    engine = engines.engine(mesh, params.is_dual, weights, chosen)
    if not keep_engine:
        engines.release(mesh)  # (this call's reference keeps it until the call returns)
    start = time.perf_counter()
    points = mesh.points
    borrowed = engine.workspace.borrow() if engine.workspace is not None else engines.no_workspace()
    with borrowed as (first, second):
        state = engine.initial(points, first)
        if not keep_engine:
            engine.shed()
        reset = _reset_rule(engine, state, params)
        state, _ = engine.iterate(state, second, params.factors, int(iterations), reset)
        result = engine.output(state, points, params.fix_boundary)
    seconds_smoothing = time.perf_counter() - start
    return SmoothingResult(
        points=result,
        parameters=params,
        iterations=int(iterations),
        backend=chosen,
        seconds_operators=seconds_operators,
        seconds_smoothing=seconds_smoothing,
    )


def laplacian_smooth(
    mesh: MeshLike, lam: float | None = None, iterations: int = PAPER_ITERATIONS, **options: Any
) -> SmoothingResult:
    """Eq. (7) k times: ``P ← (I − λL) P``, ``L = I − N_VV``: :func:`smooth` with method
    ``laplacian`` (the same defaults and result; ``options``: ``weights``,
    ``fix_boundary``, ``backend``)."""
    return smooth(as_mesh(mesh, "laplacian_smooth"), "laplacian", lam, None, iterations, **options)


def taubin_smooth(
    mesh: MeshLike,
    lam: float | None = None,
    mu: float | None = None,
    iterations: int = PAPER_ITERATIONS,
    **options: Any,
) -> SmoothingResult:
    """Taubin's λ|μ (Sec. 5): ``P_Taubin^(k) = [f_λ(L) f_μ(L)]^k P``: :func:`smooth` with
    method ``taubin`` (the same defaults, the paper's λ, μ, and result; ``options`` as
    for :func:`laplacian_smooth`).

    Examples
    --------
    >>> import numpy as np
    >>> from mesh_duality.core import grid, taubin_smooth
    >>> flat = grid(4, 4)
    >>> points = taubin_smooth((flat.points, flat.faces), iterations=5).points
    >>> points += 0.0  # a fresh, writable array: yours to change
    >>> bool(np.allclose(points[:, 2], 0.0))  # a plane stays in its plane
    True
    """
    return smooth(as_mesh(mesh, "taubin_smooth"), "taubin", lam, mu, iterations, **options)


def dual_smooth(
    mesh: MeshLike,
    lam: float | None = None,
    mu: float | None = None,
    iterations: int = PAPER_ITERATIONS,
    **options: Any,
) -> SmoothingResult:
    """Eq. (8): ``P^(k) = N_VF f_{λ,μ}^k(L') N_FV P``, ``L' = I − N_FF``: :func:`smooth`
    with method ``dual`` (the same defaults and result; ``options`` as for
    :func:`laplacian_smooth`). ``μ = 0`` gives the plain dual Laplacian
    ``N_VF f_λ^k(L') N_FV P``.

    Examples
    --------
    >>> from mesh_duality.core import dual_smooth, icosphere
    >>> dual_smooth(icosphere(1), iterations=3).points.shape
    (42, 3)
    """
    return smooth(as_mesh(mesh, "dual_smooth"), "dual", lam, mu, iterations, **options)


# --------------------------------------------------------------------------- slider
@dataclass
class _Checkpoints:
    every: int
    states: dict[int, np.ndarray] = field(default_factory=dict)


class SmoothingRun:
    """All iterates ``P^(0), P^(1), …`` of one smoother on one mesh, for a k-slider.

    Iterate ``k`` is computed from the nearest stored state at or below ``k`` (or the last
    one returned, if nearer), so moving a slider by one costs one iteration. States are
    stored every ``checkpoint_every`` iterations; when more than ``max_checkpoints`` would
    be kept, the spacing doubles and every other one is dropped, so memory stays at most
    ``max_checkpoints + 2`` states (nV × 3 floats for the primal methods, nF × 3 for dual)
    whatever k is asked for.

    Examples
    --------
    >>> from mesh_duality.core import generators
    >>> run = SmoothingRun(generators.icosphere(2), "taubin", 0.6307, -0.6732, backend="numpy")
    >>> run.points(25).shape
    (162, 3)
    """

    def __init__(
        self,
        mesh: TriMesh,
        method: Method = "dual",
        lam: float = PAPER_LAMBDA,
        mu: float | None = PAPER_MU,
        *,
        weights: Weights = "uniform",
        fix_boundary: bool = False,
        checkpoint_every: int = 8,
        max_checkpoints: int = 32,
        backend: Backend = "auto",
    ) -> None:
        if checkpoint_every < 1 or max_checkpoints < 1:
            raise ParameterError(
                f"checkpoint_every and max_checkpoints must be >= 1, got "
                f"{checkpoint_every}, {max_checkpoints}"
            )
        self.mesh = mesh
        self.parameters = SmoothingParameters(method, lam, mu, weights, fix_boundary)
        self.backend = resolve_backend(backend)
        self.seconds_operators = prepare(mesh, method, weights, self.backend)  # type: ignore[arg-type]
        self._engine = engines.engine(mesh, self.parameters.is_dual, weights, self.backend)
        self._points = mesh.points
        initial = self._engine.initial(self._points)
        self._reset = _reset_rule(self._engine, initial, self.parameters)
        self._max_checkpoints = int(max_checkpoints)
        self._checkpoints = _Checkpoints(every=int(checkpoint_every), states={0: initial})
        self._current_k = 0
        self._current = initial.copy()
        self._scratch: np.ndarray | None = None

    @property
    def checkpoint_iterations(self) -> tuple[int, ...]:
        """The k of every stored state (always includes 0)."""
        return tuple(sorted(self._checkpoints.states))

    @property
    def nbytes(self) -> int:
        """Bytes held in stored states and working buffers."""
        held = sum(s.nbytes for s in self._checkpoints.states.values()) + self._current.nbytes
        return held + (self._scratch.nbytes if self._scratch is not None else 0)

    def state(self, k: int) -> np.ndarray:
        """The internal state after k iterations (P for primal, B for dual; engine order)."""
        check_parameters(self.parameters.method, self.parameters.lam, self.parameters.mu, k)
        base = max(i for i in self._checkpoints.states if i <= k)
        if not (base <= self._current_k <= k):
            self._current = self._checkpoints.states[base].copy()
            self._current_k = base
        while self._current_k < k:
            every = self._checkpoints.every
            target = min(k, (self._current_k // every + 1) * every)
            self._current, self._scratch = self._engine.iterate(
                self._current,
                self._scratch,
                self.parameters.factors,
                target - self._current_k,
                self._reset,
            )
            self._current_k = target
            if target % every == 0 and target not in self._checkpoints.states:
                self._store(target)
        return self._current

    def points(self, k: int) -> np.ndarray:
        """``P^(k)`` (nV, 3), a fresh writable array, in the input's vertex order."""
        return self._engine.output(self.state(k), self._points, self.parameters.fix_boundary)

    def __iter__(self) -> Iterator[np.ndarray]:
        """``P^(0), P^(1), …`` without end; stop it yourself, e.g. ``zip(range(K + 1), run)``."""
        k = 0
        while True:
            yield self.points(k)
            k += 1

    def _store(self, k: int) -> None:
        states = self._checkpoints.states
        states[k] = self._current.copy()
        while len(states) > self._max_checkpoints:
            self._checkpoints.every *= 2
            every = self._checkpoints.every
            for key in [i for i in states if i % every != 0]:
                del states[key]
