"""``TriMesh``: an immutable, validated 2-manifold triangle mesh M = (P, F) (Sec. 3).

Points are (nV, 3) float64 and faces (nF, 3) int64, both read-only. Relations live in a
:class:`core.topology.Topology` built lazily and shared by every mesh made with
:meth:`TriMesh.with_points`, so moving vertices never rebuilds connectivity.
"""

from __future__ import annotations

from typing import Generic, NoReturn, TypeVar, overload

import numpy as np

from . import kernels
from .errors import (
    CoordinateTooLargeError,
    DegenerateFaceError,
    DependencyError,
    EmptyMeshError,
    IndexOutOfRangeError,
    MeshError,
    NonFiniteError,
    NonTriangleFaceError,
    Problem,
    ShapeError,
    describe,
    first_indices,
    raise_first,
)
from .frozen import frozen_cached_property as cached_property  # caches are read-only
from .numeric import column_bounds, power_of_two_scale
from .topology import CSR, Topology

ZERO_AREA_RELATIVE = 1e-14
"""A face is reported as zero-area when its area is below this times the squared bbox diagonal."""

MAX_COORDINATE = 1e150
"""Largest coordinate magnitude a mesh may have (:class:`core.errors.CoordinateTooLargeError`).

With ``|x| <= 1e150`` a coordinate difference is at most 2e150, a squared 3-D distance at
most 12e300 = 1.2e301 (float64 ends at 1.8e308), an area at most 6e300, and a sum of up to
10^7 such squares (a Frobenius norm, an RMS) stays finite; ``1 / distance`` weights are at
least 3e-151. Beyond it squared lengths overflow to inf and areas, normals, norms and
weights turn into NaN. Tiny coordinates need no bound: the geometry of :class:`TriMesh` is
computed on points divided by a power of two (:attr:`TriMesh.coordinate_scale`).
"""


def _float64(points: object, copy: bool) -> np.ndarray:
    # (np.asarray, not np.array(copy=None): numpy 1.x refuses copy=None)
    if copy:
        return np.array(points, dtype=np.float64, copy=True)
    return np.asarray(points, dtype=np.float64)


def points_array(points: object, copy: bool = True) -> np.ndarray:
    """``points`` as an (n, 3) float64 array (a copy unless ``copy`` is False and it
    already is one), or the ShapeError that says why it cannot be."""
    try:
        array = _float64(points, copy)
    except (TypeError, ValueError) as exc:
        # the same call on three plain numbers tells the points' fault from numpy's own: an
        # error there (an API numpy lacks, a broken install) is no fault of the user's file
        try:
            _float64([[0.0, 0.0, 0.0]], copy)
        except (TypeError, ValueError) as own:
            raise DependencyError(
                f"numpy {np.__version__} cannot convert plain numbers to float64: {own}"
            ) from exc
        raise ShapeError(f"points cannot be read as numbers: {exc}") from None
    if array.ndim != 2 or array.shape[1] != 3:
        raise ShapeError(f"points must have shape (n, 3), got {array.shape}")
    return array


def _as_faces(faces: object) -> np.ndarray:
    try:
        raw = np.array(faces, copy=True)
    except (TypeError, ValueError):
        raise NonTriangleFaceError(
            "faces have different lengths; a triangle mesh is required "
            "(polygon meshes are read with core.io.read_polygons)"
        ) from None
    if raw.ndim != 2:
        raise ShapeError(f"faces must have shape (m, 3), got {raw.shape}")
    if raw.shape[1] != 3:
        raise NonTriangleFaceError(
            f"faces have {raw.shape[1]} vertices each; a triangle mesh is required "
            "(polygon meshes are read with core.io.read_polygons)"
        )
    if raw.size and not np.issubdtype(raw.dtype, np.integer):
        if not np.issubdtype(raw.dtype, np.number) or not np.all(np.isfinite(raw)):
            raise ShapeError("faces must be integer vertex indices")
        if np.any(raw != np.round(raw)):
            raise ShapeError("faces must be integer vertex indices, found fractions")
    return raw.astype(np.int64, copy=False)  # (np.array above already copied)


def _is_shareable(array: np.ndarray, dtype: type) -> bool:
    """A read-only, C-contiguous array of ``dtype``: safe to keep without a copy."""
    return array.dtype == dtype and not array.flags.writeable and array.flags.c_contiguous


TOO_LARGE = (
    f"have a coordinate too large for float64 geometry (|x| > {MAX_COORDINATE:.0e}, "
    "where squared lengths overflow)"
)
"""The wording of :class:`CoordinateTooLargeError` after ``"<count> vertices "``."""


def corner_sums(points: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """(nF, 3) ``p_i + p_j + p_k`` of every face ``(i, j, k)``: the rows of ``3 N_FV P``
    (Sec. 3), added in that order, so bit for bit ``points[faces].sum(axis=1)``, but by
    three row gathers instead of an (nF, 3, 3) one and a reduction over its middle axis
    (2.8× faster at 10⁶ faces)."""
    total = np.take(points, faces[:, 0], axis=0)
    total += np.take(points, faces[:, 1], axis=0)
    total += np.take(points, faces[:, 2], axis=0)
    return total


def all_representable(points: np.ndarray) -> bool:
    """Every coordinate finite and within ±:data:`MAX_COORDINATE` (NaN propagates through
    min and max, so two reductions decide it); True for no points."""
    if points.size == 0:
        return True
    lo, hi = float(points.min()), float(points.max())
    return bool(np.isfinite(lo) and np.isfinite(hi) and max(-lo, hi) <= MAX_COORDINATE)


def coordinate_problems(points: np.ndarray) -> list[Problem]:
    """NaN/inf coordinates, and finite ones beyond ±:data:`MAX_COORDINATE` (every vertex)."""
    found: list[Problem] = []
    if all_representable(points):
        return found  # (two reductions, no temporary array: the common case at 10⁶ points)
    non_finite = ~np.all(np.isfinite(points), axis=1)
    bad_rows = np.flatnonzero(non_finite)
    if bad_rows.size:
        found.append(
            Problem(
                "non_finite",
                int(bad_rows.size),
                first_indices(bad_rows),
                describe(
                    "vertices", int(bad_rows.size), first_indices(bad_rows), "have NaN or inf"
                ),
                NonFiniteError,
            )
        )
    huge = np.flatnonzero(np.any(np.abs(points) > MAX_COORDINATE, axis=1) & ~non_finite)
    if huge.size:
        found.append(
            Problem(
                "coordinate_too_large",
                int(huge.size),
                first_indices(huge),
                describe("vertices", int(huge.size), first_indices(huge), TOO_LARGE),
                CoordinateTooLargeError,
            )
        )
    return found


def geometry_problems(points: np.ndarray, faces: np.ndarray) -> list[Problem]:
    """Problems that need no relations: emptiness, index range, repeated index, NaN/inf and
    coordinates too large (:func:`coordinate_problems`)."""
    found: list[Problem] = []
    if points.shape[0] == 0 or faces.shape[0] == 0:
        found.append(
            Problem(
                "empty",
                0,
                (),
                f"the mesh is empty ({points.shape[0]} vertices, {faces.shape[0]} faces)",
                EmptyMeshError,
            )
        )
        return found
    found += coordinate_problems(points)
    # two reductions decide the common case; the mask is built only to name the faces
    if faces.min() < 0 or faces.max() >= points.shape[0]:
        out = np.flatnonzero(np.any((faces < 0) | (faces >= points.shape[0]), axis=1))
        found.append(
            Problem(
                "index_out_of_range",
                int(out.size),
                first_indices(out),
                describe(
                    "faces",
                    int(out.size),
                    first_indices(out),
                    f"use a vertex index outside 0..{points.shape[0] - 1} (negative or too large)",
                ),
                IndexOutOfRangeError,
            )
        )
    repeated = np.flatnonzero(
        (faces[:, 0] == faces[:, 1]) | (faces[:, 1] == faces[:, 2]) | (faces[:, 2] == faces[:, 0])
    )
    if repeated.size:
        found.append(
            Problem(
                "degenerate_face",
                int(repeated.size),
                first_indices(repeated),
                describe(
                    "faces", int(repeated.size), first_indices(repeated), "repeat a vertex index"
                ),
                DegenerateFaceError,
            )
        )
    return found


T = TypeVar("T")


class _FromTopology(Generic[T]):
    """A read-only attribute of :class:`TriMesh` that is the relation of the same name of
    its :class:`core.topology.Topology` (the one property all of them are)."""

    def __init__(self, doc: str | None = None) -> None:
        self.__doc__ = doc

    def __set_name__(self, owner: type, name: str) -> None:
        self.name = name

    @overload
    def __get__(self, mesh: None, owner: type | None = None) -> _FromTopology[T]: ...
    @overload
    def __get__(self, mesh: TriMesh, owner: type | None = None) -> T: ...
    def __get__(self, mesh: TriMesh | None, owner: type | None = None) -> T | _FromTopology[T]:
        if mesh is None:
            return self
        return getattr(mesh.topology, self.name)

    def __set__(self, mesh: TriMesh, value: object) -> NoReturn:
        raise AttributeError(f"property {self.name!r} of 'TriMesh' object has no setter")


class TriMesh:
    """A validated, immutable 2-manifold triangle mesh ``M = (P, F)``.

    Parameters
    ----------
    points : (nV, 3) array_like of float
        Vertex positions ``P`` (rows ``p_i``, 0-based ``i``).
    faces : (nF, 3) array_like of int
        Oriented triangles ``F``; a face ``(i, j, k)`` is counter-clockwise about its
        outward normal.
    validate : bool
        Check every defect listed in :mod:`core.errors` and raise the first one found,
        its message also naming the others. Only internal code that already validated the
        same faces passes ``False``.

    Examples
    --------
    >>> from mesh_duality.core import TriMesh
    >>> m = TriMesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    >>> m.euler_characteristic, m.n_boundary_loops
    (1, 1)
    """

    def __init__(
        self,
        points: object,
        faces: object,
        *,
        validate: bool = True,
        _topology: Topology | None = None,
        _share: bool = False,
    ) -> None:
        # ``_share``: internal callers (the readers) hand over read-only arrays they own;
        # keeping them saves a copy of P and F (54 MB at 1.5·10⁶ faces)
        pts: np.ndarray
        fcs: np.ndarray
        if (
            _share
            and isinstance(points, np.ndarray)
            and isinstance(faces, np.ndarray)
            and _is_shareable(points, np.float64)
            and _is_shareable(faces, np.int64)
            and points.ndim == 2
            and points.shape[1] == 3
            and faces.ndim == 2
            and faces.shape[1] == 3
        ):
            pts, fcs = points, faces
        else:
            pts, fcs = points_array(points), _as_faces(faces)
        if validate:
            problems = geometry_problems(pts, fcs)
            raise_first(problems)
        pts.flags.writeable = False
        fcs.flags.writeable = False
        self._points = pts
        self._faces = fcs
        self._topology = _topology if _topology is not None else Topology(fcs, pts.shape[0])
        if validate and _topology is None:
            raise_first(self._topology.problems())

    # ------------------------------------------------------------------ data
    @property
    def points(self) -> np.ndarray:
        """(nV, 3) float64 vertex positions P, read-only."""
        return self._points

    @property
    def faces(self) -> np.ndarray:
        """(nF, 3) int64 oriented triangles F (the FV relation), read-only."""
        return self._faces

    @property
    def topology(self) -> Topology:
        return self._topology

    @property
    def n_vertices(self) -> int:
        return int(self._points.shape[0])

    @property
    def n_faces(self) -> int:
        return int(self._faces.shape[0])

    def with_points(self, points: object, *, copy: bool = True) -> TriMesh:
        """A mesh with the same faces and cached relations and new positions ``points``;
        with ``copy=False`` an (n, 3) float64 array is adopted (and made read-only), not
        copied: for a caller that owns it and will not write to it again."""
        pts = points_array(points, copy=copy)
        if pts.shape != self._points.shape:
            raise ShapeError(f"new points have shape {pts.shape}, expected {self._points.shape}")
        raise_first(coordinate_problems(pts))
        pts.flags.writeable = False  # our own (or adopted) array: shared with the new mesh
        return TriMesh(pts, self._faces, validate=False, _topology=self._topology, _share=True)

    def without_relations(self) -> TriMesh:
        """The same (shared, read-only) points and faces, with none of the relations and
        geometry this mesh has cached: for a caller done with them (at 10⁶ faces the
        relations are ~100 bytes per face), the next query builds them again."""
        return TriMesh(self._points, self._faces, validate=False, _share=True)

    def __repr__(self) -> str:
        return (
            f"TriMesh(n_vertices={self.n_vertices}, n_faces={self.n_faces}, "
            f"chi={self.euler_characteristic}, genus={self.genus}, "
            f"boundary_loops={self.n_boundary_loops})"
        )

    # ------------------------------------------------------------------ relations
    # each the relation of the same name of the mesh's Topology, built once and shared
    edges = _FromTopology[np.ndarray]("(nE, 2) int64 undirected edges ``(i, j)``, ``i < j``.")
    n_edges = _FromTopology[int]()
    edge_faces = _FromTopology[np.ndarray]()
    face_faces = _FromTopology[np.ndarray](
        "FF (nF, 3): face across edge ``(faces[f,c], faces[f,(c+1)%3])``; -1 on the boundary."
    )
    vertex_faces = _FromTopology[CSR]("VF in fan order (PAPER-NOTES convention 2).")
    vertex_vertices = _FromTopology[CSR](
        "VV in fan order: ``a_1 .. a_k`` (plus ``a_{k+1}`` for boundary vertices)."
    )
    vertex_valence = _FromTopology[np.ndarray](
        "Number of faces incident to each vertex (Table 1's ``k``)."
    )
    boundary_edges = _FromTopology[np.ndarray]()
    boundary_vertices = _FromTopology[np.ndarray]()
    internal_vertices = _FromTopology[np.ndarray]()
    boundary_loops = _FromTopology[list[np.ndarray]]()
    n_boundary_loops = _FromTopology[int]()
    face_components = _FromTopology[np.ndarray]()
    n_components = _FromTopology[int]()
    euler_characteristic = _FromTopology[int]()
    genus = _FromTopology[int]()
    is_closed = _FromTopology[bool]()

    # ------------------------------------------------------------------ geometry
    @cached_property
    def face_barycenters(self) -> np.ndarray:
        """B: (nF, 3) barycenters ``b_f = (p_i + p_j + p_k) / 3`` (Sec. 3)."""
        barycenters = corner_sums(self._points, self._faces)
        barycenters /= 3.0
        return barycenters

    @cached_property
    def _bounding_box(self) -> tuple[np.ndarray, np.ndarray]:
        """(lo, hi): per-coordinate min and max over the vertices that belong to a face."""
        referenced = self._topology.is_referenced
        # (no copy of P when every vertex is in a face, as in nearly every file)
        ref = self._points if referenced.all() else self._points[referenced]
        if ref.shape[0] == 0:
            return np.zeros(3), np.zeros(3)
        return column_bounds(ref)

    @cached_property
    def coordinate_scale(self) -> float:
        """The power of two ``s`` the geometry is computed on ``P / s`` with (exact).

        1.0 when the largest ``|coordinate|`` of a vertex in a face lies in
        ``[2**-100, 2**100]`` (every ordinary mesh: results are bit-identical to unscaled
        ones); otherwise ``2**e`` with that magnitude ``/ s`` in ``[0.5, 1)``. Cross
        products, normals, the zero-area test, edge lengths and the diagonal then neither
        underflow (a mesh at 1e-300 has the normals of the same mesh at 1) nor overflow.
        """
        lo, hi = self._bounding_box
        return power_of_two_scale(np.concatenate([lo, hi]))

    @cached_property
    def _face_cross_scaled(self) -> np.ndarray:
        """(nF, 3) ``(p_j − p_i) × (p_k − p_i)`` on ``P / s``: ``2 A_f n_f / s²``."""
        return self._face_cross(with_cross=True)[0]

    def _face_cross(self, with_cross: bool) -> tuple[np.ndarray, np.ndarray]:
        """The cross products (or an empty array when not ``with_cross``: the zero-area scan
        needs lengths only, and the (nF, 3) array costs 36 MB at 1.5·10⁶ faces) and half
        their lengths, in one pass (numba, for 10⁵+ faces) or with numpy."""
        s = self.coordinate_scale
        compiled = kernels.load("mesh", self.n_faces)
        if compiled is not None:
            cross, area = compiled.face_cross(self._points, self._faces, s, with_cross)
        else:
            p = self._points[self._faces]
            if s != 1.0:
                p /= s
            cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
            area = 0.5 * np.linalg.norm(cross, axis=1)
        cross.flags.writeable = False
        area.flags.writeable = False
        return cross, area

    @cached_property
    def scaled_face_areas(self) -> np.ndarray:
        """(nF,) ``face_areas / s²`` (``s`` = :attr:`coordinate_scale`, 1 for ordinary meshes).

        Proportional to the areas and never underflowing: use it for area weights (the true
        area of a face at 1e-300 is 1e-600, which float64 cannot hold).
        """
        if "_face_cross_scaled" in self.__dict__:
            cross = self._face_cross_scaled
            area = 0.5 * np.linalg.norm(cross, axis=1)
            area.flags.writeable = False
            return area
        return self._face_cross(with_cross=False)[1]

    @cached_property
    def face_areas(self) -> np.ndarray:
        """(nF,) face areas ``A_f`` (0 where ``A_f`` underflows, below ~1e-308)."""
        s = self.coordinate_scale
        if s == 1.0:
            return self.scaled_face_areas
        with np.errstate(under="ignore"):
            return self.scaled_face_areas * (s * s)

    @cached_property
    def zero_area_faces(self) -> np.ndarray:
        """Faces whose area is below round-off; quantities needing a normal skip them.

        ``A_f <= ZERO_AREA_RELATIVE · diagonal²``, evaluated on ``P / s`` (scale-invariant).
        """
        diagonal = self.bounding_box_diagonal / self.coordinate_scale
        scale = max(diagonal, np.finfo(float).tiny) ** 2
        return np.flatnonzero(self.scaled_face_areas <= ZERO_AREA_RELATIVE * scale)

    @cached_property
    def face_normals(self) -> np.ndarray:
        """(nF, 3) unit normals; zero vectors for zero-area faces (see ``zero_area_faces``)."""
        cross = self._face_cross_scaled
        length = 2.0 * self.scaled_face_areas
        normals = np.zeros_like(cross)
        ok = np.ones(length.shape[0], dtype=bool)
        ok[self.zero_area_faces] = False
        normals[ok] = cross[ok] / length[ok, None]
        return normals

    @cached_property
    def component_volumes(self) -> np.ndarray:
        """(``n_components``,) signed volume enclosed by each face component, by the
        divergence theorem: ``Σ_f p_a · (p_b × p_c) / 6`` over its faces.

        Meaningful for closed components (positive when their normals point outwards);
        the values sum to :func:`core.metrics.signed_volume`. Computed on ``P / s``
        (``s`` = :attr:`coordinate_scale`) and multiplied by ``s³``.
        """
        s = self.coordinate_scale
        labels, n = self.face_components, self.n_components
        compiled = kernels.load("mesh", self.n_faces)
        if compiled is not None:
            volumes = compiled.component_volumes6(self._points, self._faces, s, labels, n)
        else:
            p = self._points[self._faces]
            if s != 1.0:
                p /= s
            terms = np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2]))
            volumes = np.bincount(labels, weights=terms, minlength=n)
        volumes /= 6.0
        if s != 1.0:
            with np.errstate(over="ignore", under="ignore"):
                volumes *= s * s * s
        volumes.flags.writeable = False
        return volumes

    @cached_property
    def bounding_box_diagonal(self) -> float:
        """Length of the diagonal of the axis-aligned box of the vertices in a face."""
        lo, hi = self._bounding_box
        s = self.coordinate_scale
        if s == 1.0:
            return float(np.linalg.norm(hi - lo))
        return float(np.linalg.norm((hi - lo) / s)) * s

    @cached_property
    def mean_edge_length(self) -> float:
        """Mean length of the edges (computed on ``P / s``, so it does not underflow)."""
        e = self.edges
        d = self._points[e[:, 0]] - self._points[e[:, 1]]
        s = self.coordinate_scale
        if s != 1.0:
            d /= s
        return float(np.linalg.norm(d, axis=1).mean()) * s

    # ------------------------------------------------------------------ reports
    def warnings(self) -> list[Problem]:
        """Valid-but-unusual features: unreferenced vertices, several components, zero area."""
        found: list[Problem] = []
        unref = np.flatnonzero(~self._topology.is_referenced)
        if unref.size:
            found.append(
                Problem(
                    "unreferenced_vertices",
                    int(unref.size),
                    first_indices(unref),
                    describe(
                        "vertices",
                        int(unref.size),
                        first_indices(unref),
                        "belong to no face (ignored)",
                    ),
                    None,
                )
            )
        if self.n_components > 1:
            found.append(
                Problem(
                    "components",
                    self.n_components,
                    (),
                    f"the mesh has {self.n_components} connected components",
                    None,
                )
            )
        zero = self.zero_area_faces
        if zero.size:
            found.append(
                Problem(
                    "zero_area_faces",
                    int(zero.size),
                    first_indices(zero),
                    describe(
                        "faces",
                        int(zero.size),
                        first_indices(zero),
                        "have zero area (no normal; skipped by normal-based measures)",
                    ),
                    None,
                )
            )
        return found


def validate(points: object, faces: object) -> list[Problem]:
    """Every problem of ``(points, faces)``, fatal ones and warnings, without raising."""
    try:
        pts = points_array(points)
        fcs = _as_faces(faces)
    except MeshError as exc:
        return [Problem("shape", 0, (), str(exc), type(exc))]
    problems = geometry_problems(pts, fcs)
    if any(p.kind in ("empty", "index_out_of_range") for p in problems):
        return problems
    topology = Topology(fcs, pts.shape[0])
    problems += topology.problems()
    if not any(p.is_fatal for p in problems):
        problems += TriMesh(pts, fcs, validate=False, _topology=topology).warnings()
    return problems
