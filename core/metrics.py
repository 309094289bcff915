"""Errors of a mesh against a reference with the same faces (Sec. 4.3 and Figs. 7, 9, 10).

``d_v`` and ``d_n`` are the paper's vectors with ``C_V = C_N = 1`` (the unnormalised form
it plots, PAPER-NOTES convention 7):

    d_v[i] = ‖p_i − p̃_i‖₂          i = 0 .. nV−1  (the paper's 1 .. nV)
    d_n[f] = ‖n_f − ñ_f‖₂          unit face normals, f over the faces with a normal in both

A face whose area is zero (below round-off, ``TriMesh.zero_area_faces``) in either mesh
has no normal; it is left out of ``d_n`` and counted, so no NaN ever appears. Shrinkage is
measured by the ratio of enclosed volumes (closed meshes; signed volume by the divergence
theorem) and of bounding-box diagonals. Pure numpy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from core.coerce import MeshLike, as_mesh
from core.errors import ShapeError
from core.jit import mesh_kernels
from core.mesh import TriMesh
from core.numeric import rms, row_norms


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
    kernels = mesh_kernels(mesh.n_faces)
    if kernels is not None:
        return float(kernels.signed_volume6(mesh.points, mesh.faces, s) / 6.0)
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
