"""Errors of a mesh against a reference with the same faces (Sec. 4.3 and Figs. 7, 9, 10).

``d_v`` and ``d_n`` are the paper's vectors with ``C_V = C_N = 1`` (the unnormalised form
it plots, PAPER-NOTES convention 7):

    d_v[i] = ‖p_i − p̃_i‖₂          i = 0 .. nV−1  (the paper's 1 .. nV)
    d_n[f] = ‖n_f − ñ_f‖₂          unit face normals, f over the faces with a normal in both

A face whose area is zero (below round-off, ``TriMesh.zero_area_faces``) in either mesh
has no normal; it is left out of ``d_n`` and counted, so no NaN ever appears. Shrinkage is
measured by the ratio of enclosed volumes (closed meshes; signed volume by the divergence
theorem) and of bounding-box diagonals. Pure numpy.

Per element, for every slider move of the Smoothing tab: :class:`ErrorArrays` holds
``d_v`` and a full-length ``d_n`` (NaN where a face has no normal) with the summary
:class:`MeshComparison`; :func:`error_arrays` computes them through ``TriMesh``, and
:func:`fast_error_arrays` from a precomputed :class:`ErrorReference` without building a
mesh — numpy, or one numba pass over the vertices and one over the faces
(:mod:`core.kernels.metrics`, imported on first use).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import kernels
from .coerce import MeshLike, as_mesh
from .errors import ShapeError
from .mesh import ZERO_AREA_RELATIVE, TriMesh
from .numeric import column_bounds, rms, row_norms


def vertex_errors(points: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """``d_v`` (nV,): ``‖p_i − p̃_i‖₂`` per vertex, unnormalised (``C_V = 1``).

    Parameters
    ----------
    points, reference : (nV, 3) array_like of float
        The two position sets, rows in the same vertex order.
    """
    p = np.asarray(points, dtype=np.float64)
    q = np.asarray(reference, dtype=np.float64)
    if p.shape != q.shape or p.ndim != 2 or p.shape[1] != 3:
        raise ShapeError(f"vertex_errors needs two (n, 3) arrays, got {p.shape} and {q.shape}")
    return row_norms(p - q)


def _check_same_faces(mesh_a: TriMesh, mesh_b: TriMesh) -> None:
    if mesh_a.faces is mesh_b.faces:
        return
    if mesh_a.faces.shape != mesh_b.faces.shape or not np.array_equal(mesh_a.faces, mesh_b.faces):
        raise ShapeError("the two meshes must have the same faces to be compared face by face")


def compared_faces(mesh_a: MeshLike, mesh_b: MeshLike) -> np.ndarray:
    """Indices (increasing) of the faces that have a normal in both meshes."""
    mesh_a = as_mesh(mesh_a, "compared_faces", "mesh_a")
    mesh_b = as_mesh(mesh_b, "compared_faces", "mesh_b")
    _check_same_faces(mesh_a, mesh_b)
    ok = np.ones(mesh_a.n_faces, dtype=bool)
    ok[mesh_a.zero_area_faces] = False
    ok[mesh_b.zero_area_faces] = False
    return np.flatnonzero(ok)


def normal_errors(mesh_a: MeshLike, mesh_b: MeshLike) -> np.ndarray:
    """``d_n``: ``‖n_f − ñ_f‖₂`` of unit face normals, for the faces of :func:`compared_faces`.

    Entry ``j`` belongs to face ``compared_faces(mesh_a, mesh_b)[j]``; faces that are
    zero-area in either mesh are skipped (``mesh_a.n_faces − len(result)`` of them), so
    the result never holds NaN. Values lie in [0, 2] (2 is a flipped face).
    """
    mesh_a = as_mesh(mesh_a, "normal_errors", "mesh_a")
    mesh_b = as_mesh(mesh_b, "normal_errors", "mesh_b")
    faces = compared_faces(mesh_a, mesh_b)
    return np.linalg.norm(mesh_a.face_normals[faces] - mesh_b.face_normals[faces], axis=1)


def normal_angles_deg(mesh_a: MeshLike, mesh_b: MeshLike) -> np.ndarray:
    """Angles in degrees between unit face normals, ``2 asin(d_n / 2)``, same faces as d_n."""
    mesh_a = as_mesh(mesh_a, "normal_angles_deg", "mesh_a")
    mesh_b = as_mesh(mesh_b, "normal_angles_deg", "mesh_b")
    d = normal_errors(mesh_a, mesh_b)
    return np.degrees(2.0 * np.arcsin(np.clip(d / 2.0, 0.0, 1.0)))


def _scaled_volume(mesh: TriMesh, s: float) -> float:
    """The signed volume of ``P / s`` (``s`` a power of two, so the division is exact)."""
    compiled = kernels.load("mesh", mesh.n_faces)
    if compiled is not None:
        return float(compiled.signed_volume6(mesh.points, mesh.faces, s) / 6.0)
    p = mesh.points[mesh.faces]
    if s != 1.0:
        p /= s
    return float(np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6.0)


def signed_volume(mesh: MeshLike) -> float:
    """Enclosed volume by the divergence theorem: ``Σ_f p_a · (p_b × p_c) / 6``.

    Meaningful for closed, consistently oriented meshes (positive for outward normals).
    Computed on ``P / s`` (``s`` = ``mesh.coordinate_scale``) and multiplied by ``s³``: a
    volume float64 cannot hold (coordinates beyond ~1e102 or below ~1e-102) is ±inf or 0;
    :func:`volume_ratio` does not suffer from it.
    """
    mesh = as_mesh(mesh, "signed_volume")
    s = mesh.coordinate_scale
    volume = _scaled_volume(mesh, s)
    if s == 1.0:
        return volume
    with np.errstate(over="ignore", under="ignore"):
        return float(np.float64(volume) * s * s * s)


def volume_ratio(mesh: MeshLike, reference: MeshLike) -> float | None:
    """``V(mesh) / V(reference)`` for closed meshes; ``None`` if open or V(reference) = 0.

    Both volumes are computed on the points divided by the same power of two, so the ratio
    is finite whenever it is representable, however large or small the coordinates.
    """
    mesh = as_mesh(mesh, "volume_ratio")
    reference = as_mesh(reference, "volume_ratio", "reference")
    if not (mesh.is_closed and reference.is_closed):
        return None
    s = max(mesh.coordinate_scale, reference.coordinate_scale)
    ref = _scaled_volume(reference, s)
    if ref == 0.0:
        return None
    return _scaled_volume(mesh, s) / ref


def bounding_box_diagonal_ratio(mesh: MeshLike, reference: MeshLike) -> float | None:
    """Ratio of bounding-box diagonals (``None`` when the reference's is 0)."""
    mesh = as_mesh(mesh, "bounding_box_diagonal_ratio")
    reference = as_mesh(reference, "bounding_box_diagonal_ratio", "reference")
    ref = reference.bounding_box_diagonal
    if ref == 0.0:
        return None
    return mesh.bounding_box_diagonal / ref


@dataclass(frozen=True)
class MeshComparison:
    """Summary of a mesh against a reference with the same faces."""

    rms_vertex_error: float
    max_vertex_error: float
    mean_normal_angle_deg: float
    """Mean over the compared faces (NaN only if no face can be compared)."""
    max_normal_angle_deg: float
    n_faces_compared: int
    n_faces_skipped: int
    """Faces with zero area in either mesh (no normal), left out of the normal measures."""
    volume_ratio: float | None
    """V / V_ref for closed meshes, else ``None``."""
    bounding_box_diagonal_ratio: float | None


def compare(mesh: MeshLike, reference: MeshLike) -> MeshComparison:
    """RMS/max of d_v, mean/max normal angle, volume and bounding-box ratios vs ``reference``."""
    mesh = as_mesh(mesh, "compare")
    reference = as_mesh(reference, "compare", "reference")
    _check_same_faces(mesh, reference)
    d_v = vertex_errors(mesh.points, reference.points)
    angles = normal_angles_deg(mesh, reference)
    n_compared = int(angles.shape[0])
    return MeshComparison(
        rms_vertex_error=rms(d_v),
        max_vertex_error=float(d_v.max(initial=0.0)),
        mean_normal_angle_deg=float(angles.mean()) if n_compared else float("nan"),
        max_normal_angle_deg=float(angles.max()) if n_compared else float("nan"),
        n_faces_compared=n_compared,
        n_faces_skipped=mesh.n_faces - n_compared,
        volume_ratio=volume_ratio(mesh, reference),
        bounding_box_diagonal_ratio=bounding_box_diagonal_ratio(mesh, reference),
    )


# --------------------------------------------------------------------------- per element
CLIP_PERCENTILE = 99.0
"""Default percentile of :meth:`ErrorArrays.upper` (the GUI's colour ranges end there: a
few outliers would otherwise paint everything else in the bottom colour)."""


@dataclass(frozen=True)
class ErrorArrays:
    """Errors of one mesh against a reference with the same faces (Figs. 7e–f).

    ``d_v[i] = ‖p_i − p̃_i‖₂`` for every vertex; ``d_n[f] = ‖n_f − ñ_f‖₂`` for every face,
    NaN where either mesh has no normal (zero area, :func:`compared_faces`).
    ``comparison`` is :func:`compare` on the same pair (RMS, angles, volume).
    """

    d_v: np.ndarray
    d_n: np.ndarray
    comparison: MeshComparison
    _uppers: dict = field(default_factory=dict, compare=False, repr=False)

    def values(self, mode: str) -> np.ndarray:
        return self.d_v if mode == "vertex" else self.d_n

    def maximum(self, mode: str) -> float:
        return self.upper(mode, None)

    def upper(self, mode: str, percentile: float | None = CLIP_PERCENTILE) -> float:
        """The ``percentile``-th percentile of the finite values (None: their maximum).

        Cached: a job computes it off the GUI thread, the GUI reads it.
        """
        key = (mode, percentile)
        if key not in self._uppers:
            self._uppers[key] = upper_value(self.values(mode), mode == "vertex", percentile)
        return self._uppers[key]


def upper_value(values: np.ndarray, all_finite: bool, percentile: float | None) -> float:
    """The ``percentile``-th percentile of the finite ``values`` (None: their maximum; 0
    for none), the inverted-CDF way (a value of the array). ``all_finite``: skip the
    finiteness filter (d_v has no NaN; d_n has one per face without a normal)."""
    finite = values if all_finite else values[np.isfinite(values)]
    if finite.size == 0:
        return 0.0
    if percentile is None:
        return float(finite.max())
    rank = max(min(finite.size - 1, int(np.ceil(percentile / 100.0 * finite.size)) - 1), 0)
    return float(np.partition(finite, rank)[rank])


@dataclass(frozen=True)
class VertexErrors:
    """The first pass of :func:`fast_error_arrays`: ``d_v`` of every vertex, and what the
    pass over the faces (:func:`finish_error_arrays`) needs from it. A view coloured by
    d_v can be drawn from this while the faces' pass runs (normal errors, volume)."""

    points: np.ndarray
    reference: ErrorReference
    d_v: np.ndarray
    sum_of_squares: float
    """``Σ (d_v / s)²`` (``s`` the reference's scale)."""
    largest: float
    """``max d_v / s``."""
    scaled_diagonal: float
    """The bounding-box diagonal of the referenced vertices of ``points / s``."""
    _uppers: dict = field(default_factory=dict, compare=False, repr=False)

    def upper(self, mode: str, percentile: float | None = CLIP_PERCENTILE) -> float:
        """:meth:`ErrorArrays.upper` of ``d_v`` (``mode`` must be ``"vertex"``)."""
        if mode != "vertex":
            raise ValueError("the vertex errors have no normal errors yet")
        if percentile not in self._uppers:
            self._uppers[percentile] = upper_value(self.d_v, True, percentile)
        return self._uppers[percentile]


def error_arrays(mesh: TriMesh, reference: TriMesh) -> ErrorArrays:
    """:class:`ErrorArrays` of ``mesh`` against ``reference`` (same faces, unnormalised)."""
    comparison = compare(mesh, reference)
    d_v = vertex_errors(mesh.points, reference.points)
    d_n = np.full(mesh.n_faces, np.nan)
    faces = compared_faces(mesh, reference)
    d_n[faces] = normal_errors(mesh, reference)
    return ErrorArrays(d_v, d_n, comparison)


class ErrorReference:
    """What every comparison with one clean mesh needs, computed once (normals, volume…).

    ``scale`` is the reference's :attr:`TriMesh.coordinate_scale` (a power of two, 1 for
    every ordinary mesh): :func:`fast_error_arrays` computes cross products, the zero-area
    test, the diagonal and the volume on ``points / scale``, as ``TriMesh`` and
    :func:`volume_ratio` do, so a mesh at 1e-300 or 1e149 gets the numbers of
    the same mesh at 1 instead of zero areas, a zero diagonal or an infinite volume.
    ``scaled_volume`` is the enclosed volume of ``P / scale`` (None for an open mesh).
    """

    def __init__(self, reference: TriMesh) -> None:
        self.mesh = reference
        faces = np.asarray(reference.faces)
        self.faces = np.ascontiguousarray(faces, dtype=np.int64)
        self.corners = tuple(np.ascontiguousarray(faces[:, c]) for c in range(3))
        self.reference_points = np.ascontiguousarray(reference.points, dtype=np.float64)
        self.normals = np.ascontiguousarray(reference.face_normals)
        self.has_normal = np.ones(reference.n_faces, dtype=bool)
        self.has_normal[reference.zero_area_faces] = False
        self.referenced = reference.topology.is_referenced
        self.all_referenced = bool(self.referenced.all())
        self.closed = reference.is_closed
        self.scale = reference.coordinate_scale
        self.scaled_volume = (
            _corner_volume(*(_scaled(self.reference_points, self.scale)[c] for c in self.corners))
            if self.closed
            else None
        )
        self.diagonal = reference.bounding_box_diagonal


def _scaled(points: np.ndarray, scale: float) -> np.ndarray:
    """``points / scale`` (``scale`` a power of two: exact); ``points`` itself for 1."""
    return points if scale == 1.0 else points / scale


def _corner_volume(q0: np.ndarray, q1: np.ndarray, q2: np.ndarray) -> float:
    """``Σ_f q_a · (q_b × q_c) / 6`` (rows: the corners of each face): the divergence-theorem
    volume of the points ``q`` (``P / scale``)."""
    return float(np.einsum("ij,ij->i", q0, _cross(q1, q2)).sum() / 6.0)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a × b for (n, 3) arrays with the products of ``numpy.cross`` (same bits)."""
    out = np.empty_like(a)
    np.multiply(a[:, 1], b[:, 2], out=out[:, 0])
    out[:, 0] -= a[:, 2] * b[:, 1]
    np.multiply(a[:, 2], b[:, 0], out=out[:, 1])
    out[:, 1] -= a[:, 0] * b[:, 2]
    np.multiply(a[:, 0], b[:, 1], out=out[:, 2])
    out[:, 2] -= a[:, 1] * b[:, 0]
    return out


def _row_norms(rows: np.ndarray) -> np.ndarray:
    """‖row‖₂ of each row of an (n, 3) array."""
    return np.sqrt(np.einsum("ij,ij->i", rows, rows))


def _numba_kernels():
    """``(vertex_pass, face_pass)`` of :mod:`core.kernels.metrics`, imported on first use, or
    None without numba (or with ``MESH_DUALITY_NO_JIT=1``): importing numba costs ~0.3 s."""
    global _KERNELS
    if _KERNELS is None:
        _KERNELS = ()
        compiled = kernels.load("metrics")
        if compiled is not None:
            _KERNELS = (compiled.vertex_pass, compiled.face_pass)
    return _KERNELS or None


_KERNELS: tuple | None = None


def _face_errors_numba(first: VertexErrors, face_pass) -> ErrorArrays:
    reference, p, s = first.reference, first.points, first.reference.scale
    scaled_diagonal = first.scaled_diagonal
    threshold = ZERO_AREA_RELATIVE * max(scaled_diagonal, np.finfo(float).tiny) ** 2
    d_n = np.empty(reference.faces.shape[0])
    closed = bool(reference.closed and reference.scaled_volume)
    angle_sum, angle_max, count, volume = face_pass(
        p,
        reference.faces,
        reference.normals,
        reference.has_normal,
        threshold,
        closed,
        1.0 / s,
        d_n,
    )
    diagonal = scaled_diagonal * s
    comparison = MeshComparison(
        rms_vertex_error=float(np.sqrt(first.sum_of_squares / p.shape[0])) * s
        if p.shape[0]
        else 0.0,
        max_vertex_error=float(first.largest) * s,
        mean_normal_angle_deg=angle_sum / count if count else float("nan"),
        max_normal_angle_deg=float(angle_max) if count else float("nan"),
        n_faces_compared=int(count),
        n_faces_skipped=int(reference.faces.shape[0] - count),
        volume_ratio=volume / reference.scaled_volume if closed else None,
        bounding_box_diagonal_ratio=diagonal / reference.diagonal if reference.diagonal else None,
    )
    return ErrorArrays(first.d_v, d_n, comparison)


def fast_error_arrays(
    points: np.ndarray, reference: ErrorReference, backend: str = "auto"
) -> ErrorArrays:
    """:func:`error_arrays` of ``points`` (the reference's faces), fast.

    The same definitions as :func:`compare` and ``TriMesh`` (unit normals of the faces
    whose area exceeds ``ZERO_AREA_RELATIVE`` × bbox diagonal², divergence-theorem volume),
    computed without building a TriMesh and reusing the reference's normals and volume.
    ``backend="auto"`` uses one numba pass over the vertices and one over the faces when
    numba is installed (~1 ms at 10⁵ faces, ~20× the TriMesh route), ``"numpy"`` the
    vectorised path. Both agree with :func:`error_arrays` to round-off, at every scale:
    the geometry is computed on ``points / reference.scale`` (see :class:`ErrorReference`),
    so the volume ratio of a mesh at 1e149 is finite and its faces at 1e-300 have normals.
    """
    return finish_error_arrays(vertex_error_pass(points, reference, backend), backend)


def vertex_error_pass(
    points: np.ndarray, reference: ErrorReference, backend: str = "auto"
) -> VertexErrors:
    """The first half of :func:`fast_error_arrays`: one pass over the vertices (d_v, its
    RMS and maximum, the bounding box)."""
    p = np.ascontiguousarray(points, dtype=np.float64)
    s = reference.scale
    kernels = _numba_kernels() if backend in ("auto", "numba") else None
    if kernels is not None:
        d_v = np.empty(p.shape[0])
        bounds = np.empty((2, 3))
        bounds[0], bounds[1] = np.inf, -np.inf
        total, top = kernels[0](p, reference.reference_points, reference.referenced, 1.0 / s,
                                d_v, bounds)  # fmt: skip
        any_used = bool(np.all(np.isfinite(bounds)))
        scaled_diagonal = float(np.linalg.norm(bounds[1] - bounds[0])) if any_used else 0.0
        return VertexErrors(p, reference, d_v, float(total), float(top), scaled_diagonal)
    q = _scaled(p, s)
    used = q if reference.all_referenced else q[reference.referenced]
    scaled_diagonal = 0.0
    if used.size:
        lo, hi = column_bounds(used)
        scaled_diagonal = float(np.linalg.norm(hi - lo))
    d_v = vertex_errors(p, reference.mesh.points)
    scaled = d_v / s
    largest = float(scaled.max(initial=0.0))
    return VertexErrors(p, reference, d_v, float(scaled @ scaled), largest, scaled_diagonal)


def finish_error_arrays(first: VertexErrors, backend: str = "auto") -> ErrorArrays:
    """The second half of :func:`fast_error_arrays`: one pass over the faces (d_n, the
    normal angles, the volume) and the comparison."""
    kernels = _numba_kernels() if backend in ("auto", "numba") else None
    if kernels is not None:
        return _face_errors_numba(first, kernels[1])
    return _face_errors_numpy(first)


def _face_errors_numpy(first: VertexErrors) -> ErrorArrays:
    """The pass over the faces, vectorised: the same definitions as :func:`compare` and
    ``TriMesh`` (unit normals of the faces whose area exceeds ``ZERO_AREA_RELATIVE`` ×
    bbox diagonal², divergence-theorem volume), computed without building a TriMesh and
    reusing the reference's normals and volume (~5× faster at 10⁵ faces)."""
    reference, p = first.reference, first.points
    s = reference.scale
    q = _scaled(p, s)  # geometry on P / s: no underflow at 1e-300, no inf volume at 1e149
    q0, q1, q2 = (q[c] for c in reference.corners)
    cross = _cross(q1 - q0, q2 - q0)
    length = _row_norms(cross)
    scaled_diagonal = first.scaled_diagonal
    diagonal = scaled_diagonal * s
    area_scale = max(scaled_diagonal, np.finfo(float).tiny) ** 2
    has_normal = 0.5 * length > ZERO_AREA_RELATIVE * area_scale
    both = has_normal & reference.has_normal
    d_n = np.full(q0.shape[0], np.nan)
    if both.all():  # the usual case: no fancy indexing
        compared = None
        d_n[:] = _row_norms(cross / length[:, None] - reference.normals)
        compared_d_n = d_n
    else:
        compared = np.flatnonzero(both)
        normals = cross[compared] / length[compared, None]
        compared_d_n = _row_norms(normals - reference.normals[compared])
        d_n[compared] = compared_d_n
    d_v = first.d_v
    angles = np.degrees(2.0 * np.arcsin(np.clip(compared_d_n / 2.0, 0.0, 1.0)))
    volume_ratio = None
    if reference.closed and reference.scaled_volume:
        volume_ratio = _corner_volume(q0, q1, q2) / reference.scaled_volume
    n_compared = int(angles.shape[0])
    comparison = MeshComparison(
        rms_vertex_error=rms(d_v),
        max_vertex_error=float(d_v.max(initial=0.0)),
        mean_normal_angle_deg=float(angles.mean()) if n_compared else float("nan"),
        max_normal_angle_deg=float(angles.max()) if n_compared else float("nan"),
        n_faces_compared=n_compared,
        n_faces_skipped=q0.shape[0] - n_compared,
        volume_ratio=volume_ratio,
        bounding_box_diagonal_ratio=diagonal / reference.diagonal if reference.diagonal else None,
    )
    return ErrorArrays(d_v, d_n, comparison)
