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
cached on the mesh. Every public function also takes a ``(points, faces)`` pair
(:mod:`core.coerce`); a pair is a new mesh each call, so keep a :class:`TriMesh` to reuse
the cache. Cached matrices are read-only (``.data``, ``.indices``, ``.indptr``).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Literal

import numpy as np

from .coerce import MeshLike, as_mesh
from .errors import ParameterError
from .frozen import freeze
from .mesh import TriMesh
from .numeric import power_of_two_scale, row_norms

if TYPE_CHECKING:  # scipy.sparse is imported by the builders (~0.3 s a job may not need)
    import scipy.sparse as sp

Weights = Literal["uniform", "inverse-distance"]
WEIGHTS: tuple[str, ...] = ("uniform", "inverse-distance")

_CLAMP = 1e-12


def _cache(owner: object, key: tuple, build: Callable[[], sp.csr_matrix]) -> sp.csr_matrix:
    store = owner.__dict__.setdefault("_operator_cache", {})
    if key not in store:
        matrix = build()
        matrix.sort_indices()
        store[key] = freeze(matrix)  # shared by every caller: .data/.indices/.indptr read-only
    return store[key]


def check_weights(weights: str) -> None:
    """:class:`~core.errors.ParameterError` unless ``weights`` is one of :data:`WEIGHTS`."""
    if weights not in WEIGHTS:
        raise ParameterError(f"unknown weights {weights!r}; choose one of {', '.join(WEIGHTS)}")


def _csr(
    indptr: np.ndarray, indices: np.ndarray, data: np.ndarray, shape: tuple[int, int]
) -> sp.csr_matrix:
    """A CSR matrix straight from its three arrays (no COO round trip). The arrays are
    copied: the cache sorts each row's indices in place, and the relations they come from
    (VF in fan order, the faces) must keep their order."""
    import scipy.sparse as sp

    return sp.csr_matrix((data, indices, indptr), shape=shape, copy=True)


def _row_scale(indptr: np.ndarray, data: np.ndarray) -> np.ndarray:
    """``data`` with every row divided by its sum (rows summing to 0 stay 0)."""
    counts = np.diff(indptr)
    rows = np.repeat(np.arange(counts.shape[0]), counts)
    sums = np.bincount(rows, weights=data, minlength=counts.shape[0]).astype(np.float64)
    scale = np.divide(1.0, sums, out=np.zeros_like(sums), where=sums > 0)
    return data * scale[rows]


def _uniform_data(indptr: np.ndarray) -> np.ndarray:
    """``1/m_i`` repeated over the ``m_i`` entries of each row."""
    counts = np.diff(indptr)
    inverse = np.divide(1.0, counts, out=np.zeros(counts.shape[0]), where=counts > 0)
    return np.repeat(inverse, counts)


def _vf_matrix(
    mesh: TriMesh, key: str, data_of: Callable[[np.ndarray], np.ndarray]
) -> sp.csr_matrix:
    """The nV × nF matrix on VF's pattern with ``data_of(VF offsets)`` as its values."""

    def build() -> sp.csr_matrix:
        vf = mesh.vertex_faces
        return _csr(vf.offsets, vf.indices, data_of(vf.offsets), (mesh.n_vertices, mesh.n_faces))

    return _cache(mesh.topology, (key,), build)


def incidence_vf(mesh: MeshLike) -> sp.csr_matrix:
    """I_VF (eq. 5): ``I_VF[i, j] = 1`` iff face ``j`` is in VF(v_i)."""
    mesh = as_mesh(mesh, "incidence_vf")
    return _vf_matrix(mesh, "I_VF", lambda offsets: np.ones(int(offsets[-1])))


def average_vf(mesh: MeshLike) -> sp.csr_matrix:
    """N_VF: ``1/m_i`` where face ``j`` is one of the ``m_i`` faces at vertex ``i``."""
    mesh = as_mesh(mesh, "average_vf")
    return _vf_matrix(mesh, "N_VF", _uniform_data)


def average_fv(mesh: MeshLike) -> sp.csr_matrix:
    """N_FV: ``1/3`` at the vertices of each face, so that ``B = N_FV P`` (eq. 6)."""
    mesh = as_mesh(mesh, "average_fv")

    def build() -> sp.csr_matrix:
        m = mesh.n_faces
        indptr = np.arange(0, 3 * m + 1, 3, dtype=np.int64)
        data = np.full(3 * m, 1.0 / 3.0)
        return _csr(indptr, mesh.faces.ravel(), data, (m, mesh.n_vertices))

    return _cache(mesh.topology, ("N_FV",), build)


def vertex_neighbours(mesh: MeshLike) -> tuple[np.ndarray, np.ndarray]:
    """VV(v_i) as CSR ``(indptr, indices)``: the 1-ring of every vertex (fan order)."""
    mesh = as_mesh(mesh, "vertex_neighbours")
    vv = mesh.vertex_vertices
    return vv.offsets, vv.indices


def face_neighbours(mesh: MeshLike) -> tuple[np.ndarray, np.ndarray]:
    """FF(f) as CSR ``(indptr, indices)``: the 1, 2 or 3 faces sharing an edge with f, in
    the order of f's edges (the dual 1-ring of Sec. 5)."""
    mesh = as_mesh(mesh, "face_neighbours")
    ff = mesh.face_faces
    valid = ff >= 0
    indptr = np.zeros(mesh.n_faces + 1, dtype=np.int64)
    np.cumsum(valid.sum(axis=1), out=indptr[1:])
    return indptr, ff[valid]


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
    mesh: TriMesh, name: str, pattern, positions: np.ndarray, n: int, weights: Weights
) -> sp.csr_matrix:
    """Row-normalised adjacency over ``pattern`` (uniform or 1/distance between
    ``positions``), built straight from the cached relations."""
    check_weights(weights)

    def build() -> sp.csr_matrix:
        indptr, indices = pattern(mesh)
        if weights == "uniform":
            data = _uniform_data(indptr)
        else:
            rows = np.repeat(np.arange(n), np.diff(indptr))
            data = _row_scale(indptr, _inverse_distance(positions, rows, indices))
        return _csr(indptr, indices, data, (n, n))

    owner = mesh.topology if weights == "uniform" else mesh
    return _cache(owner, (name, weights), build)


def average_vv(mesh: MeshLike, weights: Weights = "uniform") -> sp.csr_matrix:
    """N_VV: the weighted average of the 1-ring VV(v_i) (Sec. 5, eq. 7)."""
    mesh = as_mesh(mesh, "average_vv")
    return _neighbour_average(
        mesh, "N_VV", vertex_neighbours, mesh.points, mesh.n_vertices, weights
    )


def average_ff(mesh: MeshLike, weights: Weights = "uniform") -> sp.csr_matrix:
    """N_FF: the weighted average over the faces sharing an edge (the dual 1-ring, eq. 8).

    Inverse-distance weights use the barycenters (convention 8).
    """
    mesh = as_mesh(mesh, "average_ff")
    positions = mesh.face_barycenters if weights != "uniform" else mesh.points
    return _neighbour_average(mesh, "N_FF", face_neighbours, positions, mesh.n_faces, weights)


def _laplacian(average: sp.csr_matrix) -> sp.csr_matrix:
    has_neighbours = np.diff(average.indptr) > 0
    import scipy.sparse as sp

    return sp.csr_matrix(sp.diags(has_neighbours.astype(float)) - average)


def laplacian(mesh: MeshLike, weights: Weights = "uniform") -> sp.csr_matrix:
    """L = I − N_VV (Sec. 5); rows of isolated vertices are zero."""
    mesh = as_mesh(mesh, "laplacian")
    owner = mesh.topology if weights == "uniform" else mesh
    return _cache(owner, ("L", weights), lambda: _laplacian(average_vv(mesh, weights)))


def dual_laplacian(mesh: MeshLike, weights: Weights = "uniform") -> sp.csr_matrix:
    """L' = I − N_FF (eq. 8); rows of isolated faces are zero."""
    mesh = as_mesh(mesh, "dual_laplacian")
    owner = mesh.topology if weights == "uniform" else mesh
    return _cache(owner, ("L'", weights), lambda: _laplacian(average_ff(mesh, weights)))
