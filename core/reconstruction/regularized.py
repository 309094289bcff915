"""Laplacian-regularized least squares for eq. (6): min ‖N_FV P − B‖² + α‖L P‖².

Eq. (6) asks for P with N_FV P = B in the least-squares sense. On a noisy B the plain solution
follows the noise (amplified by at most 1/σ_min(N_FV)); adding α‖L P‖², with L = I − N_VV the
uniform graph Laplacian of F (connectivity only, so it is known from the dual's G), trades a
bias for less noise. The minimiser solves the normal equations

    (N_FVᵀ N_FV + α Lᵀ L) P = N_FVᵀ B        (one system, three right-hand sides x, y, z),

assembled sparse and solved by a sparse LU factorisation of the symmetric matrix (SuperLU
with a symmetric ordering; below :data:`DIRECT_MAX_VERTICES` unknowns) or by conjugate
gradients on all three columns at once, warm-started from the exact opposite-vertex solution
of :func:`core.reconstruction.null_space.solve_from_dual`. Rows and columns of unreferenced
vertices are left
out (they are 0 in both operators) and those vertices get 0. At α = 0 this is eq. (6) itself
and, where the kernel of N_FV is 0, returns M from its exact dual to round-off.

Norms: Euclidean per column (x, y, z), the Frobenius norm of the n×3 matrices for ‖N_FV P −
B‖ and ‖L P‖ (PAPER-NOTES convention 9).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import ParameterError
from ..mesh import TriMesh
from ..operators import average_fv, laplacian
from ..topology import Topology
from .null_space import solve_from_dual

DIRECT_MAX_VERTICES = 60_000
"""Up to this many referenced vertices the normal equations are factorised (SuperLU);
above, conjugate gradients (a factorisation's fill-in grows faster than the mesh)."""

CG_RTOL = 1e-13
"""Relative residual ‖r‖/‖N_FVᵀB‖ per column at which conjugate gradients stop."""

L_CURVE_ALPHAS = tuple(float(a) for a in np.logspace(-8, 2, 21))
"""The grid of α on which the L-curve is traced (two points per decade)."""

L_CURVE_MAX_FACES = 10_000
"""The size rule of :func:`l_curve`: on a mesh of more faces the curve is traced on a
face-connected patch of at most this many faces around face 0 (whole BFS rings), with the
patch's own B̃ (its faces' entries of the data, unchanged). Each point of the curve is a
factorisation of the normal matrix (21 of them), whose fill grows faster than the mesh:
the whole curve took minutes at 9.3·10⁴ faces, 17.5 s on a patch of 2·10⁴ and 2.8 s on the
cow (5,804), all under load on a 2-core EPYC. The α at the corner
depends on the noise and on the local shape of the mesh, which a patch of 10⁴ faces has."""


@dataclass(frozen=True)
class LCurve:
    """The L-curve of the regularized solve: (log‖N_FV P_α − B‖, log‖L P_α‖) over α.

    ``alpha`` is the grid point of maximum curvature κ (Hansen's corner criterion), κ the
    Menger curvature of three consecutive, visibly distinct points (NaN elsewhere).
    """

    alphas: np.ndarray
    residual_norms: np.ndarray
    smoothness_norms: np.ndarray
    curvature: np.ndarray
    alpha: float
    n_faces: int = 0
    """Faces of the mesh the curve was traced on (fewer than the mesh's on a patch)."""
    patch: bool = False
    """Whether it was traced on a patch (:data:`L_CURVE_MAX_FACES`)."""


def _operators(topology: Topology) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """N_FV and the uniform L = I − N_VV of the connectivity F (no positions needed)."""
    bare = TriMesh(
        np.zeros((topology.n_vertices, 3)), topology.faces, validate=False, _topology=topology
    )
    return average_fv(bare), laplacian(bare, "uniform")


def factorise(matrix: sp.spmatrix, ordering: str = "MMD_AT_PLUS_A") -> spla.SuperLU:
    """SuperLU of a symmetric positive (semi-)definite ``matrix``, as a Cholesky would do it.

    The normal matrices here are symmetric and positive semidefinite, so no pivoting is
    needed: SuperLU's symmetric mode and a diagonal pivot threshold of 0 keep the fill-
    reducing ``ordering`` of the columns. SuperLU's default (threshold 1, partial pivoting
    by rows) breaks that ordering wherever a pivot is small, and its fill then grew without
    bound: minutes at 4.6·10⁴ unknowns (α = 10⁻⁴, the cow subdivided twice) instead of 2 s.
    ``ordering``: a minimum degree on Aᵀ + A (the default, best on the two-ring pattern of
    N_FVᵀN_FV + αLᵀL) or ``"COLAMD"`` (for N_FVᵀN_FV alone, a one-ring pattern on which the
    minimum degree took 13 s to order that mesh and COLAMD 0.9 s to factorise it).
    Raises RuntimeError on an exactly zero pivot.
    """
    return spla.splu(
        matrix.tocsc(),
        permc_spec=ordering,
        diag_pivot_thresh=0.0,
        options={"SymmetricMode": True},
    )


def check_alpha(alpha: float) -> float:
    """α as a float; :class:`~core.errors.ParameterError` unless finite and >= 0."""
    if isinstance(alpha, bool) or not isinstance(alpha, int | float | np.integer | np.floating):
        raise ParameterError(f"alpha must be a number, got {alpha!r}")
    value = float(alpha)
    if not np.isfinite(value) or value < 0:
        raise ParameterError(f"alpha must be finite and >= 0, got {alpha}")
    return value


def normal_matrix(topology: Topology, alpha: float) -> sp.csr_matrix:
    """N_FVᵀ N_FV + α LᵀL (n_V × n_V, sparse; zero rows for unreferenced vertices)."""
    n_fv, lap = _operators(topology)
    normal = (n_fv.T @ n_fv).tocsr()
    if alpha:
        normal = (normal + alpha * (lap.T @ lap)).tocsr()
    return normal


def regularized_points(
    topology: Topology,
    barycenters: np.ndarray,
    alpha: float,
    *,
    solver: str = "auto",
    rtol: float = CG_RTOL,
    maxiter: int = 20_000,
    start: str = "dual",
) -> tuple[np.ndarray, dict]:
    """argmin_P ‖N_FV P − B‖² + α‖L P‖² (see the module docstring), sparse throughout.

    ``solver``: ``"direct"`` (SuperLU of the normal matrix), ``"cg"`` (block conjugate
    gradients) or ``"auto"`` (direct up to :data:`DIRECT_MAX_VERTICES`). A singular normal
    matrix (α = 0 on a mesh whose N_FV has a kernel) falls back to CG, which from the
    opposite-vertex start stays on that start's offsets along the kernel. Returns the
    points (n_V, 3) and a dict saying how it was solved. ``start`` is CG's first iterate:
    ``"dual"`` (the opposite-vertex solution, right for B near a dual) or ``"zero"`` (for
    a B that is pure noise, where integrating it along a tree is a poor guess).
    """
    alpha = check_alpha(alpha)
    if start not in ("dual", "zero"):
        raise ParameterError(f"unknown start {start!r}; choose dual or zero")
    if solver not in ("auto", "direct", "cg"):
        raise ParameterError(f"unknown solver {solver!r}; choose auto, direct or cg")
    return system_of(topology).solve(barycenters, alpha, solver, rtol, maxiter, start)


def system_of(topology: Topology) -> _System:
    """The normal equations of ``topology``, built once and kept on it (they depend on the
    connectivity only), with the factorisation of the last α solved directly: a σ sweep at
    one α factorises once."""
    system = topology.__dict__.get("_regularized_system")
    if system is None:
        system = _System(topology)
        topology.__dict__["_regularized_system"] = system
    return system


class _System:
    """N_FVᵀN_FV and LᵀL restricted to the referenced vertices, built once per topology."""

    def __init__(self, topology: Topology) -> None:
        self._factor: tuple[float, spla.SuperLU] | None = None
        self.topology = topology
        self.n_fv, self.lap = _operators(topology)
        self.referenced = np.flatnonzero(topology.is_referenced)
        ref = self.referenced
        self.data_term = (self.n_fv.T @ self.n_fv).tocsc()[ref][:, ref].tocsc()
        self._smooth_term: sp.csc_matrix | None = None

    @property
    def smooth_term(self) -> sp.csc_matrix:
        if self._smooth_term is None:
            ref = self.referenced
            self._smooth_term = (self.lap.T @ self.lap).tocsc()[ref][:, ref].tocsc()
        return self._smooth_term

    def solve(
        self,
        barycenters: np.ndarray,
        alpha: float,
        solver: str,
        rtol: float,
        maxiter: int,
        start: str = "dual",
    ) -> tuple[np.ndarray, dict]:
        b = np.asarray(barycenters, dtype=np.float64)
        ref = self.referenced
        normal = self.data_term + alpha * self.smooth_term if alpha else self.data_term
        rhs = (self.n_fv.T @ b)[ref]
        points = np.zeros((self.topology.n_vertices, 3))
        info: dict = {"alpha": alpha, "unknowns": int(ref.shape[0])}
        use_direct = solver == "direct" or (
            solver == "auto" and ref.shape[0] <= DIRECT_MAX_VERTICES
        )
        if use_direct:
            try:
                if self._factor is None or self._factor[0] != alpha:
                    self._factor = None  # the old one freed before the new one is made
                    ordering = "MMD_AT_PLUS_A" if alpha else "COLAMD"
                    self._factor = (alpha, factorise(normal, ordering))
                solution = self._factor[1].solve(rhs)
                if np.all(np.isfinite(solution)):
                    points[ref] = solution
                    info["solver"] = "direct (SuperLU)"
                    return points, info
            except RuntimeError:  # exactly singular: α = 0 with a kernel
                pass
            info["direct_failed"] = "singular normal matrix"
        first = solve_from_dual(self.topology, b)[ref] if start == "dual" else np.zeros_like(rhs)
        solution, iterations = _block_cg(normal.tocsr(), rhs, first, rtol, maxiter)
        points[ref] = solution
        info.update(solver="conjugate gradients", cg_iterations=iterations)
        return points, info


def _block_cg(
    matrix: sp.spmatrix, rhs: np.ndarray, start: np.ndarray, rtol: float, maxiter: int
) -> tuple[np.ndarray, int]:
    """CG on the columns of ``rhs`` together (one sparse product per step for all three)."""
    x = np.array(start, dtype=np.float64, order="C")
    r = rhs - matrix @ x
    p = r.copy()
    rs = np.einsum("ij,ij->j", r, r)
    target = (rtol**2) * np.maximum(np.einsum("ij,ij->j", rhs, rhs), np.finfo(float).tiny)
    iterations = 0
    scratch = np.empty_like(p)
    while iterations < maxiter:
        active = rs > target
        if not active.any():
            break
        ap = matrix @ p
        pap = np.einsum("ij,ij->j", p, ap)
        step = np.where(active & (pap > 0), rs / np.where(pap > 0, pap, 1.0), 0.0)
        np.multiply(p, step, out=scratch)
        x += scratch
        np.multiply(ap, step, out=scratch)
        r -= scratch
        rs_new = np.einsum("ij,ij->j", r, r)
        beta = np.where(active, rs_new / np.where(rs > 0, rs, 1.0), 0.0)
        p *= beta
        p += r
        rs = np.where(active, rs_new, rs)
        iterations += 1
    return x, iterations


def l_curve(
    topology: Topology, barycenters: np.ndarray, alphas: tuple[float, ...] = L_CURVE_ALPHAS
) -> LCurve:
    """Trace the L-curve of the regularized solve on ``barycenters`` and pick its corner.

    Only the data B is used (not the true mesh): ρ(α) = ‖N_FV P_α − B‖ and η(α) = ‖L P_α‖;
    the chosen α maximises the curvature of (log ρ, log η) as a function of log α.
    """
    grid = np.asarray(sorted(check_alpha(a) for a in alphas), dtype=np.float64)
    if grid.shape[0] < 3 or grid[0] <= 0:
        raise ParameterError("the L-curve needs at least three values of alpha > 0")
    b = np.asarray(barycenters, dtype=np.float64)
    n_faces, on_patch = int(topology.n_faces), False
    if topology.n_faces > L_CURVE_MAX_FACES:
        piece = face_patch(topology, L_CURVE_MAX_FACES)
        if piece is not None:
            topology, chosen = piece
            b, n_faces, on_patch = b[chosen], int(chosen.shape[0]), True
    system = system_of(topology)
    rho = np.empty(grid.shape[0])
    eta = np.empty(grid.shape[0])
    for i, alpha in enumerate(grid):
        points, _ = system.solve(b, float(alpha), "auto", CG_RTOL, 20_000)
        rho[i] = np.linalg.norm(system.n_fv @ points - b)
        eta[i] = np.linalg.norm(system.lap @ points)
    return LCurve(grid, rho, eta, *_corner(grid, rho, eta), n_faces=n_faces, patch=on_patch)


def face_patch(topology: Topology, n_faces: int) -> tuple[Topology, np.ndarray] | None:
    """A face-connected piece of at most ``n_faces`` faces: whole BFS rings of faces around
    face 0, re-indexed, and the indices of its faces; None if no such piece is a manifold
    (a smaller ball is tried each time the front meets itself in a bow-tie)."""
    ff = topology.face_faces
    depth = np.full(topology.n_faces, -1, dtype=np.int64)
    depth[0] = 0
    layer = np.array([0])
    sizes = [1]
    while layer.size and sum(sizes) < n_faces:
        nxt = ff[layer].ravel()
        nxt = np.unique(nxt[nxt >= 0])
        nxt = nxt[depth[nxt] < 0]
        depth[nxt] = len(sizes)
        sizes.append(int(nxt.size))
        layer = nxt
    cumulative = np.cumsum(sizes)
    for last in range(int(np.searchsorted(cumulative, n_faces, side="right")) - 1, 0, -1):
        chosen = np.flatnonzero((depth >= 0) & (depth <= last))
        used, inverse = np.unique(topology.faces[chosen], return_inverse=True)
        piece = Topology(inverse.reshape(-1, 3), int(used.shape[0]))
        if not any(p.is_fatal for p in piece.problems()):
            return piece, chosen
    return None


def _corner(grid: np.ndarray, rho: np.ndarray, eta: np.ndarray) -> tuple[np.ndarray, float]:
    """Menger curvature of (log ρ, log η) at each grid point, and the α of the largest.

    Points that lie closer than 1/50 of the curve's length to the previous one are merged
    into it first: at small α the curve sits still (P_α ≈ the plain least squares) and
    finite differences there measure round-off, not a corner.
    """
    tiny = np.finfo(float).tiny
    xy = np.column_stack([np.log(np.maximum(rho, tiny)), np.log(np.maximum(eta, tiny))])
    steps = np.linalg.norm(np.diff(xy, axis=0), axis=1)
    spacing = steps.sum() / 50.0
    kept = [0]
    for i in range(1, xy.shape[0]):
        if np.linalg.norm(xy[i] - xy[kept[-1]]) >= spacing or i == xy.shape[0] - 1:
            kept.append(i)
    curvature = np.full(grid.shape[0], np.nan)
    for j in range(1, len(kept) - 1):
        p0, p1, p2 = xy[kept[j - 1]], xy[kept[j]], xy[kept[j + 1]]
        a, c = p1 - p0, p2 - p1
        lengths = np.linalg.norm(a) * np.linalg.norm(c) * np.linalg.norm(p2 - p0)
        if lengths > 0:
            curvature[kept[j]] = 2.0 * (a[0] * c[1] - a[1] * c[0]) / lengths
    if np.all(np.isnan(curvature)):
        return curvature, float(grid[0])
    return curvature, float(grid[int(np.nanargmax(curvature))])


def smallest_singular_value(topology: Topology) -> float | None:
    """σ_min(N_FV) over the referenced vertices (spectral norm; 0 when N_FV has a kernel).

    1/σ_min is the operator bound on how much least squares can amplify a perturbation of
    B: ‖δP‖ ≤ ‖δB‖/σ_min. Computed by shift-invert Lanczos on N_FVᵀN_FV, so only up to
    :data:`DIRECT_MAX_VERTICES` vertices (None above).
    """
    referenced = np.flatnonzero(topology.is_referenced)
    n = referenced.shape[0]
    if n == 0 or n > DIRECT_MAX_VERTICES:
        return None
    normal = system_of(topology).data_term
    if n < 200:
        eig = float(np.linalg.eigvalsh(normal.toarray())[0])
    else:
        try:
            shift = -1e-3
            lu = factorise(normal - shift * sp.identity(n, format="csc"), "COLAMD")
            inverse = spla.LinearOperator((n, n), matvec=lu.solve, dtype=np.float64)
            eig = float(spla.eigsh(normal, k=1, sigma=shift, which="LM", OPinv=inverse)[0][0])
        except (RuntimeError, spla.ArpackNoConvergence):
            return None
    return float(np.sqrt(max(eig, 0.0))) if eig > 1e-12 else 0.0
