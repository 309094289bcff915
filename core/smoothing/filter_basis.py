"""Sec. 5's smoothers for many λ, μ at one k from one Chebyshev basis: :class:`FilterBasis`.

k iterations of Taubin's filter (or eq. 7, or the dual eq. 8) apply the polynomial
``f(t) = (1 − λt)^k (1 − μt)^k`` (``(1 − λt)^k`` for μ = 0 or ``laplacian``) of the
Laplacian to the initial state X (P, or B = N_FV P for the dual): ``f(L) X``. With
``N = D⁻¹W`` row-stochastic and ``W`` symmetric (uniform and inverse-distance weights
alike) ``L = I − N`` is similar to a symmetric matrix with its spectrum in [0, 2], so the
Chebyshev vectors ``V_j = T_j(L − I) X`` of the three-term recurrence
``V_{j+1} = 2 (L − I) V_j − V_{j−1}`` stay as large as X. Then

    f(L) X = Σ_j a_j V_j,   a_j the Chebyshev coefficients of f(x + 1) on [−1, 1],

exactly (interpolating a degree-n polynomial at n + 1 Chebyshev points reproduces it), so
after n = 2k passes for the basis a new λ or μ costs n + 1 scaled sums instead of 2k
sparse passes, and gives the iteration's numbers to round-off (~1e-15 relative for the
paper's λ, μ; the tests compare the two to 1e-12). The basis is kept as the points of its
vectors, ``W_j = N_VF V_j`` for the dual (eq. 8's last product is linear, so
``N_VF f(L′) B = Σ_j a_j W_j``): half the rows of the faces' states, and no N_VF pass per
λ. ``fix_boundary`` resets rows after every iteration of the primal smoothers, which is
not a polynomial in L: it has no basis (the dual puts the boundary back once, after N_VF,
so it has). Rows are 0-based.
"""

from __future__ import annotations

import numpy as np
from numpy.polynomial import chebyshev

from .. import kernels
from ..errors import ParameterError
from ..mesh import TriMesh
from ..operators import Weights
from . import engines
from .methods import check_parameters, prepare, resolve_backend


def filter_polynomial_degree(method: str, mu: float | None, k: int) -> int:
    """The degree of k iterations' filter polynomial in L: 2k, or k with one pass each
    (``laplacian``, or μ = 0)."""
    return k if method == "laplacian" or not mu else 2 * k


def chebyshev_coefficients(lam: float, mu: float | None, k: int, degree: int) -> np.ndarray:
    """``a_0 … a_degree``: ``f(t) = (1 − λt)^k (1 − μt)^k = Σ_j a_j T_j(t − 1)`` on [0, 2]."""
    mu_f = 0.0 if mu is None else float(mu)

    def f(x: np.ndarray) -> np.ndarray:
        t = x + 1.0
        return (1.0 - lam * t) ** k * (1.0 - mu_f * t) ** k

    if degree == 0:
        return np.array([float(f(np.zeros(1))[0])])
    return chebyshev.chebinterpolate(f, degree)


class FilterBasis:
    """``V_0 … V_n`` (``V_j = T_j(L − I) X``) of one mesh, method domain and weights, and
    the smoothed points for any λ, μ whose filter has degree ``n`` (:meth:`points`).

    ``dual``: the basis of L′ on B = N_FV P (eq. 8), else of L on P. Holds the points of
    its n + 1 vectors ((n + 1) × nV × 3 floats): :attr:`nbytes`.

    Examples
    --------
    >>> import numpy as np
    >>> from mesh_duality.core import generators, smoothing
    >>> sphere = generators.icosphere(2)
    >>> basis = FilterBasis(sphere, dual=True, degree=20, backend="numpy")
    >>> points = basis.points("dual", 0.6307, -0.6732, 10)
    >>> iterated = smoothing.smooth(sphere, "dual", 0.6307, -0.6732, 10, backend="numpy")
    >>> bool(np.allclose(points, iterated.points, rtol=0, atol=1e-12))
    True
    """

    def __init__(
        self,
        mesh: TriMesh,
        dual: bool,
        degree: int,
        weights: Weights = "uniform",
        backend: str = "auto",
    ) -> None:
        if int(degree) != degree or degree < 0:
            raise ParameterError(f"degree must be an integer >= 0, got {degree!r}")
        self.mesh, self.dual, self.degree, self.weights = mesh, bool(dual), int(degree), weights
        backend = resolve_backend(backend)
        self._backend = backend
        prepare(mesh, "dual" if dual else "taubin", weights, backend)  # type: ignore[arg-type]
        self._engine = engines.engine(mesh, self.dual, weights, backend)
        engine = self._engine
        zeros = np.zeros_like(mesh.points, dtype=np.float64)  # the kept rows' input: 0
        basis = np.empty((self.degree + 1, mesh.n_vertices, 3))
        before, current = None, engine.initial(mesh.points)
        spare = np.empty_like(current)
        basis[0] = engine.output(current, zeros, False)
        for j in range(self.degree):
            # (L − I) V = −N V, and one pass with c = 1 gives V − L V = N V (into the
            # spare, or a new array): V_1 = −N V_0, V_{j+1} = −2 N V_j − V_{j−1}
            passed, _ = engine.advance(current, spare, 1.0)
            if before is None:
                np.negative(passed, out=passed)
                spare = np.empty_like(current)
            else:
                passed *= -2.0
                passed -= before
                spare = before  # V_{j−1} is not needed again
            basis[j + 1] = engine.output(passed, zeros, False)
            before, current = current, passed
        self._basis = basis

    @property
    def nbytes(self) -> int:
        return int(self._basis.nbytes)

    def points(
        self, method: str, lam: float, mu: float | None, k: int, fix_boundary: bool = False
    ) -> np.ndarray:
        """``P^(k)`` (nV, 3) of ``method`` (``dual`` for a dual basis, ``taubin`` or
        ``laplacian`` for a primal one) with λ, μ: what :func:`core.smoothing.methods.smooth` gives,
        to round-off, when the filter's degree is this basis's. ``fix_boundary`` only for
        the dual (its boundary is put back once, after N_VF); the primal one resets the
        boundary after every iteration, which no basis of L gives."""
        check_parameters(method, lam, mu, k)
        if (method == "dual") != self.dual:
            raise ParameterError(f"a {'dual' if self.dual else 'primal'} basis cannot {method}")
        if fix_boundary and not self.dual:
            raise ParameterError("a primal basis cannot fix the boundary (see FilterBasis)")
        degree = filter_polynomial_degree(method, mu, k)
        if degree != self.degree:
            raise ParameterError(f"the basis has degree {self.degree}, the filter {degree}")
        a = chebyshev_coefficients(float(lam), mu, int(k), degree)
        points = self._combine(a)
        kept = self._engine.kept_rows(fix_boundary)
        points[kept] = self.mesh.points[kept]
        return points

    def _combine(self, a: np.ndarray) -> np.ndarray:
        """``Σ_j a_j W_j`` without BLAS (whose threads spin beside the views' rendering)."""
        if self._backend == "numba":
            state = np.empty(self._basis.shape[1:])
            kernels.require("smoothing").combine_states(
                np.ascontiguousarray(a, dtype=np.float64), self._basis, state
            )
            return state
        state = a[0] * self._basis[0]
        for j in range(1, a.shape[0]):
            state += a[j] * self._basis[j]
        return state
