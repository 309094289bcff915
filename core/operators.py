"""The paper's sparse operators (eq. 5 ff.) as scipy CSR matrices, built once and cached.

=========  ==========  ==========================================================
name       shape       definition (0-based rows/columns; the paper's are 1-based)
=========  ==========  ==========================================================
I_VF       nV × nF     1 where face j is incident to vertex i (eq. 5)
N_VF       nV × nF     I_VF with rows divided by #VF(v_i): averages faces at a vertex
N_FV       nF × nV     1/3 at the three vertices of each face: B = N_FV P (Sec. 3)
N_VV       nV × nV     neighbour average over VV(v_i) (uniform or inverse distance)
N_FF       nF × nF     neighbour average over FF(f) (1, 2 or 3 neighbours)
L          nV × nV     I − N_VV (Sec. 5)
L'         nF × nF     I − N_FF (eq. 8)
=========  ==========  ==========================================================

Rows with no neighbour (an unreferenced vertex, an isolated face) are zero in N_VV, N_FF
and N_VF, and zero in L and L' too, so smoothing leaves such elements where they are
instead of shrinking them; no row is ever divided by zero.

Weights (PAPER-NOTES convention 8): ``"uniform"`` (constant w = 1, eq. 7) or
``"inverse-distance"`` (w_ij = 1/‖p_i − p_j‖ for N_VV, 1/‖b_i − b_j‖ between barycenters
for N_FF, from the positions the operator is built on); N_FV and N_VF are always the
plain averages of eq. (5). Distances below 1e-12 of the mean edge length are clamped, so
coincident points give large finite weights, never NaN.

Uniform operators depend on connectivity only and are cached on the mesh's
:class:`~core.topology.Topology` (shared by ``with_points``); inverse-distance ones are
cached on the mesh.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Literal

import numpy as np
import scipy.sparse as sp

from core.errors import ParameterError
from core.mesh import TriMesh
from core.numeric import power_of_two_scale, row_norms

Weights = Literal["uniform", "inverse-distance"]
WEIGHTS: tuple[str, ...] = ("uniform", "inverse-distance")

_CLAMP = 1e-12


def _cache(owner: object, key: tuple, build: Callable[[], sp.csr_matrix]) -> sp.csr_matrix:
    store = owner.__dict__.setdefault("_operator_cache", {})
    if key not in store:
        matrix = build()
        matrix.sort_indices()
        store[key] = matrix
    return store[key]


def check_weights(weights: str) -> None:
    """:class:`~core.errors.ParameterError` unless ``weights`` is one of :data:`WEIGHTS`."""
    if weights not in WEIGHTS:
        raise ParameterError(f"unknown weights {weights!r}; choose one of {', '.join(WEIGHTS)}")


def _row_normalise(matrix: sp.csr_matrix) -> sp.csr_matrix:
    sums = np.asarray(matrix.sum(axis=1)).ravel()
    scale = np.divide(1.0, sums, out=np.zeros_like(sums), where=sums > 0)
    return sp.csr_matrix(sp.diags(scale) @ matrix)


def incidence_vf(mesh: TriMesh) -> sp.csr_matrix:
    """I_VF (eq. 5): ``I_VF[i, j] = 1`` iff face ``j`` is in VF(v_i)."""

    def build() -> sp.csr_matrix:
        rows = mesh.faces.ravel()
        cols = np.repeat(np.arange(mesh.n_faces), 3)
        data = np.ones(rows.shape[0])
        return sp.csr_matrix((data, (rows, cols)), shape=(mesh.n_vertices, mesh.n_faces))

    return _cache(mesh.topology, ("I_VF",), build)


def average_vf(mesh: TriMesh) -> sp.csr_matrix:
    """N_VF: ``1/m_i`` where face ``j`` is one of the ``m_i`` faces at vertex ``i``."""
    return _cache(mesh.topology, ("N_VF",), lambda: _row_normalise(incidence_vf(mesh)))


def average_fv(mesh: TriMesh) -> sp.csr_matrix:
    """N_FV: ``1/3`` at the vertices of each face, so that ``B = N_FV P`` (eq. 6)."""

    def build() -> sp.csr_matrix:
        return sp.csr_matrix(incidence_vf(mesh).T / 3.0)

    return _cache(mesh.topology, ("N_FV",), build)


def _edge_pairs(mesh: TriMesh) -> tuple[np.ndarray, np.ndarray]:
    e = mesh.edges
    return np.concatenate([e[:, 0], e[:, 1]]), np.concatenate([e[:, 1], e[:, 0]])


def _dual_pairs(mesh: TriMesh) -> tuple[np.ndarray, np.ndarray]:
    ef = mesh.edge_faces
    inner = ef[ef[:, 1] >= 0]
    return np.concatenate([inner[:, 0], inner[:, 1]]), np.concatenate([inner[:, 1], inner[:, 0]])


def _inverse_distance(positions: np.ndarray, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    d = row_norms(positions[rows] - positions[cols])
    # rows are normalised, so a common factor changes nothing: dividing tiny (1e-300) or
    # huge distances by a power of two keeps 1/d finite (1 for ordinary meshes: no change)
    s = power_of_two_scale(d)
    if s != 1.0:
        d = d / s
    scale = float(d.mean()) if d.any() else 1.0  # all points coincident: uniform weights
    return 1.0 / np.maximum(d, _CLAMP * max(scale, np.finfo(float).tiny))


def _neighbour_average(
    mesh: TriMesh, name: str, pairs, positions: np.ndarray, n: int, weights: Weights
) -> sp.csr_matrix:
    """Row-normalised adjacency over ``pairs`` (uniform or 1/distance between ``positions``)."""
    check_weights(weights)

    def build() -> sp.csr_matrix:
        rows, cols = pairs(mesh)
        if weights == "uniform":
            data = np.ones(rows.shape[0])
        else:
            data = _inverse_distance(positions, rows, cols)
        return _row_normalise(sp.csr_matrix((data, (rows, cols)), shape=(n, n)))

    owner = mesh.topology if weights == "uniform" else mesh
    return _cache(owner, (name, weights), build)


def average_vv(mesh: TriMesh, weights: Weights = "uniform") -> sp.csr_matrix:
    """N_VV: the weighted average of the 1-ring VV(v_i) (Sec. 5, eq. 7)."""
    return _neighbour_average(mesh, "N_VV", _edge_pairs, mesh.points, mesh.n_vertices, weights)


def average_ff(mesh: TriMesh, weights: Weights = "uniform") -> sp.csr_matrix:
    """N_FF: the weighted average over the faces sharing an edge (the dual 1-ring, eq. 8).

    Inverse-distance weights use the barycenters (convention 8).
    """
    positions = mesh.face_barycenters if weights != "uniform" else mesh.points
    return _neighbour_average(mesh, "N_FF", _dual_pairs, positions, mesh.n_faces, weights)


def _laplacian(average: sp.csr_matrix) -> sp.csr_matrix:
    has_neighbours = np.diff(average.indptr) > 0
    return sp.csr_matrix(sp.diags(has_neighbours.astype(float)) - average)


def laplacian(mesh: TriMesh, weights: Weights = "uniform") -> sp.csr_matrix:
    """L = I − N_VV (Sec. 5); rows of isolated vertices are zero."""
    owner = mesh.topology if weights == "uniform" else mesh
    return _cache(owner, ("L", weights), lambda: _laplacian(average_vv(mesh, weights)))


def dual_laplacian(mesh: TriMesh, weights: Weights = "uniform") -> sp.csr_matrix:
    """L' = I − N_FF (eq. 8); rows of isolated faces are zero."""
    owner = mesh.topology if weights == "uniform" else mesh
    return _cache(owner, ("L'", weights), lambda: _laplacian(average_ff(mesh, weights)))
