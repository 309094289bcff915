"""The 1-neighbourhood of a vertex as pyvista objects (Figs. 2, 3 and 8).

Everything here is a pure builder (no widgets), shared by the GUI's Inspector tab and by the
off-screen figures:

* :func:`vertex_neighbourhood` gathers the numbers of Theorem 1 at one vertex v: the fan
  VF(v) = (f_1 .. f_k), the ring VV(v) = (a_1 .. a_k), w = a_1, the barycenters b_i, the signs
  of the alternating sum and its residual (eqs. 1–2);
* ``*_polydata`` turn it into datasets: the ring of k faces, its spokes and link, the numbered
  barycenters, markers for v and w, the primal mask (the N_VV row of v, Laplacian smoothing,
  eq. 7) and the dual mask (the N_FF rows of the faces of VF(v), dual smoothing, eq. 8, Fig. 8);
* :func:`camera_pose` frames a vertex's neighbourhood (the 1-ring is tiny on a whole mesh).

Index conventions (PAPER-NOTES conventions 1–2): fan slots are 0-based, slot ``s`` holds the
paper's ``f_{s+1} = (v, a_{s+1}, a_{s+2})``; ``w = a_1`` is shared by ``f_1`` and ``f_k``. The
alternating sum started at slot ``start`` is ``Σ_s (−1)^s b_{fan[(s + start) mod k]}``: with
``start = 0`` it is the paper's Σ (−1)^{i+1} b_i (sign ``+`` on odd paper indices), so slot
``s`` carries the sign ``(−1)^s``. Eq. (1) is evaluated with the same signs (its overall sign
does not change a residual), exactly as :func:`core.theorem.theorem1_residuals` does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pyvista as pv

from ...core import numeric
from ...core.errors import IndexOutOfRangeError
from ...core.mesh import TriMesh
from ...core.normals import vertex_normals
from ...core.operators import Weights, average_ff, average_vv

UP = (0.0, 0.0, 1.0)
"""The normal given to a vertex without one (no face of non-zero area at it)."""


@dataclass(frozen=True)
class VertexNeighbourhood:
    """Theorem 1 at one vertex ``v`` (eqs. 1–2, Fig. 2).

    Attributes
    ----------
    vertex : int
        ``v`` (0-based).
    internal : bool
        Whether the 1-ring of ``v`` is closed; Theorem 1 applies to internal vertices only.
    fan_faces : (k,) int64
        VF(v) = (f_1 .. f_k) in fan order (slot ``s`` is the paper's ``f_{s+1}``).
    ring : (k,) or (k + 1,) int64
        VV(v) = (a_1 .. a_k) in fan order (a boundary vertex also has a_{k+1}).
    barycenters : (k, 3) float64
        ``b_i`` of the fan faces, slot by slot.
    start : int
        The fan slot where the alternating sum starts (0 = convention 2; 1 = the trap).
    term : (k,) int64
        Position of each fan slot in the sum: slot ``j`` is term ``(j − start) mod k``.
    signs : (k,) float64
        ``(−1)^term`` of each fan slot: the sign of ``b_i`` in the sum.
    alternating_sum : (3,) float64
        ``Σ_s (−1)^s b_{fan[(s + start) mod k]}`` (zeros for a boundary vertex).
    lhs : (3,)
        ``3 Σ`` for odd ``k`` (eq. 2), ``Σ`` for even ``k`` (eq. 1).
    target : (3,)
        What Theorem 1 says ``lhs`` equals: ``v + 2w`` (odd k) or ``0`` (even k).
    residual : float
        ``‖lhs − target‖`` (``nan`` for a boundary vertex), scale-safe
        (:func:`core.numeric.norm`: not squared to 0 on a mesh at 1e-300).
    relative_residual : float
        ``residual`` divided by the mesh's bounding-box diagonal (floored at the smallest
        normal float): round-off at every scale.
    """

    vertex: int
    internal: bool
    fan_faces: np.ndarray
    ring: np.ndarray
    barycenters: np.ndarray
    start: int
    term: np.ndarray
    signs: np.ndarray
    alternating_sum: np.ndarray
    lhs: np.ndarray
    target: np.ndarray
    residual: float
    relative_residual: float

    @property
    def k(self) -> int:
        """Number of faces incident to ``v`` (Table 1's k)."""
        return int(self.fan_faces.shape[0])

    @property
    def odd(self) -> bool:
        return self.k % 2 == 1

    @property
    def w(self) -> int:
        """``w = a_1``, shared by f_1 and f_k (−1 for an isolated vertex)."""
        return int(self.ring[0]) if self.ring.size else -1

    @property
    def start_neighbour(self) -> int:
        """``a_{1+start}``: for odd k the sum started at slot ``start`` gives v + 2 a_{1+start}."""
        return int(self.ring[self.start % max(self.ring.size, 1)]) if self.ring.size else -1

    @property
    def labels(self) -> list[str]:
        """One label per fan slot: its term number (1-based, as in the paper) and sign."""
        return [
            f"{t + 1} {'+' if s > 0 else '-'}" for t, s in zip(self.term, self.signs, strict=True)
        ]


def vertex_neighbourhood(mesh: TriMesh, vertex: int, start: int = 0) -> VertexNeighbourhood:
    """Theorem 1 (eqs. 1–2) evaluated at ``vertex``, with the sum started at fan slot ``start``.

    ``start = 0`` follows convention 2 and the residual is round-off; ``start = 1`` starts
    at f_2, so for odd k the sum gives ``v + 2 a_2`` instead of ``v + 2 w`` and the residual
    is ``2 ‖a_2 − w‖``. The same numbers as :func:`core.theorem.theorem1_residuals` (which
    does every vertex at once), here with the per-slot detail a figure needs.
    """
    v = int(vertex)
    if not 0 <= v < mesh.n_vertices:
        raise IndexOutOfRangeError(f"vertex {v} is outside 0..{mesh.n_vertices - 1}")
    fan = np.asarray(mesh.vertex_faces.row(v), dtype=np.int64)
    ring = np.asarray(mesh.vertex_vertices.row(v), dtype=np.int64)
    k = fan.shape[0]
    internal = bool(k > 0 and ring.shape[0] == k)
    b = mesh.face_barycenters[fan]
    term = (np.arange(k) - start) % max(k, 1)
    signs = np.where(term % 2 == 0, 1.0, -1.0)
    zero = np.zeros(3)
    if not internal:
        return VertexNeighbourhood(
            v, False, fan, ring, b, start, term, signs, zero, zero, zero, np.nan, np.nan
        )
    total = (signs[:, None] * b).sum(axis=0)
    p = mesh.points
    if k % 2 == 1:
        lhs, target = 3.0 * total, p[v] + 2.0 * p[ring[0]]
    else:
        lhs, target = total, zero
    residual = numeric.norm(lhs - target)
    scale = max(mesh.bounding_box_diagonal, np.finfo(float).tiny)
    return VertexNeighbourhood(
        v, True, fan, ring, b, start, term, signs, total, lhs, target, residual, residual / scale
    )


# ---------------------------------------------------------------------- geometry helpers
def vertex_normal(mesh: TriMesh, vertex: int) -> np.ndarray:
    """Area-weighted unit normal at ``vertex`` (+z if it has none):
    :func:`core.normals.vertex_normals` of one vertex."""
    return vertex_normals(mesh, [int(vertex)], fallback=UP)[0]


def ring_radius(mesh: TriMesh, vertex: int) -> float:
    """Largest distance from ``vertex`` to a 1-ring neighbour (the mean edge length if none)."""
    ring = mesh.vertex_vertices.row(int(vertex))
    if ring.size == 0:
        return mesh.mean_edge_length
    return float(numeric.row_norms(mesh.points[ring] - mesh.points[int(vertex)]).max())


@dataclass(frozen=True)
class CameraPose:
    """A camera framing a vertex: set these on a vtkCamera (perspective or parallel)."""

    position: tuple[float, float, float]
    focal_point: tuple[float, float, float]
    up: tuple[float, float, float]
    parallel_scale: float


def camera_pose(
    mesh: TriMesh,
    vertex: int,
    up: object = (0.0, 0.0, 1.0),
    half_height: float = 1.6,
    view_angle: float = 30.0,
) -> CameraPose:
    """Look at ``vertex`` along its normal so that ``half_height`` ring radii fill half the view.

    1.6 ring radii keep the barycenters of the dual mask (the faces across the link edges,
    about 1.2 radii out) inside the frame. ``up`` is the current view-up, kept as far as it
    is not parallel to the normal.
    """
    v = int(vertex)
    centre = mesh.points[v]
    normal = vertex_normal(mesh, v)
    half = half_height * ring_radius(mesh, v)
    distance = half / np.tan(np.radians(view_angle) / 2.0)
    up_vec = np.asarray(up, dtype=float)
    up_vec = up_vec - np.dot(up_vec, normal) * normal
    if np.linalg.norm(up_vec) < 1e-6:
        helper = np.eye(3)[int(np.argmin(np.abs(normal)))]
        up_vec = helper - np.dot(helper, normal) * normal
    up_vec /= np.linalg.norm(up_vec)
    return CameraPose(
        tuple(float(x) for x in centre + distance * normal),
        tuple(float(x) for x in centre),
        tuple(float(x) for x in up_vec),
        float(half),
    )


def _lift(mesh: TriMesh, faces: np.ndarray, amount: float) -> np.ndarray:
    return mesh.face_barycenters[faces] + amount * mesh.face_normals[faces]


def _lift_vertices(mesh: TriMesh, vertices: np.ndarray, amount: float) -> np.ndarray:
    points = np.array(mesh.points[vertices], dtype=float)
    if amount:
        points += amount * vertex_normals(mesh, vertices, fallback=UP)
    return points


def _lines(pairs: np.ndarray) -> np.ndarray:
    return np.column_stack([np.full(pairs.shape[0], 2), pairs]).ravel()


def _with_lines(points: np.ndarray, lines: np.ndarray | None) -> pv.PolyData:
    """``points`` joined by ``lines`` (VTK's padded cell array), and no cell at all when there
    are no lines: ``pv.PolyData(points)`` alone would make one vertex cell per point, and the
    per-line cell data (empty then) would no longer fit (a vertex without neighbours, an
    isolated triangle)."""
    if lines is not None and len(lines):
        return pv.PolyData(points, lines=lines)
    poly = pv.PolyData()
    poly.points = np.asarray(points, dtype=float).reshape(-1, 3)
    return poly


def _compact(mesh: TriMesh, vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The sorted unique ``vertices`` and a map from mesh index to local point index."""
    used = np.unique(vertices)
    local = np.full(mesh.n_vertices, -1, dtype=np.int64)
    local[used] = np.arange(used.shape[0])
    return used, local


# ---------------------------------------------------------------------- Fig. 2 builders
def ring_polydata(mesh: TriMesh, nb: VertexNeighbourhood, lift: float = 0.0) -> pv.PolyData:
    """The k faces of VF(v) in fan order.

    Cell data: ``face_index`` (mesh face), ``fan_slot`` (0-based), ``term`` (position in the
    sum) and ``sign`` (±1 in the alternating sum); point data ``vertex`` (mesh index).
    ``lift`` moves the points along their vertex normals, so that a view drawing the fan
    over the whole surface has no z-fighting (0 keeps the mesh positions).
    """
    if nb.k == 0:
        return pv.PolyData()
    poly = faces_polydata(mesh, nb.fan_faces, lift=lift)
    poly.cell_data["fan_slot"] = np.arange(nb.k)
    poly.cell_data["term"] = nb.term
    poly.cell_data["sign"] = nb.signs
    return poly


def ring_edges_polydata(mesh: TriMesh, nb: VertexNeighbourhood, lift: float = 0.0) -> pv.PolyData:
    """Spokes v–a_l and link edges a_l–a_{l+1} of the fan; cell data ``kind`` 0 spoke, 1 link.

    ``lift`` moves the points along their vertex normals (as in :func:`ring_polydata`).
    """
    if nb.k == 0:
        return pv.PolyData()
    ring = nb.ring
    link_end = np.roll(ring, -1) if nb.internal else ring[1:]
    link_start = ring if nb.internal else ring[:-1]
    spokes = np.column_stack([np.full(ring.shape[0], nb.vertex), ring])
    links = np.column_stack([link_start, link_end])
    pairs = np.vstack([spokes, links])
    used, local = _compact(mesh, pairs.ravel())
    poly = pv.PolyData(_lift_vertices(mesh, used, lift), lines=_lines(local[pairs]))
    poly.cell_data["kind"] = np.r_[np.zeros(len(spokes), int), np.ones(len(links), int)]
    return poly


def barycenters_polydata(
    mesh: TriMesh, nb: VertexNeighbourhood, lift: float | None = None
) -> pv.PolyData:
    """The barycenters b_1 .. b_k in fan order (point ``s`` is slot ``s``), for numbered labels.

    Points are lifted by ``lift`` along their face normal (default 2 % of the ring radius)
    so that markers and labels are not hidden by their own face. Point data: ``fan_slot``,
    ``face_index``, ``term``, ``sign`` and the label text ``label`` (``"term sign"``).
    """
    if nb.k == 0:
        return pv.PolyData()
    amount = 0.02 * ring_radius(mesh, nb.vertex) if lift is None else lift
    poly = pv.PolyData(_lift(mesh, nb.fan_faces, amount))
    poly.point_data["fan_slot"] = np.arange(nb.k)
    poly.point_data["face_index"] = nb.fan_faces
    poly.point_data["term"] = nb.term
    poly.point_data["sign"] = nb.signs
    poly.point_data["label"] = np.array(nb.labels)
    return poly


def segment_polydata(p: np.ndarray, q: np.ndarray) -> pv.PolyData:
    """One line segment from ``p`` to ``q`` (e.g. the edge vw of Fig. 2)."""
    return pv.PolyData(np.vstack([p, q]).astype(float), lines=np.array([2, 0, 1]))


def markers_polydata(mesh: TriMesh, vertices: list[int], lift: float = 0.0) -> pv.PolyData:
    """Points at mesh ``vertices`` (lifted along their normals), point data ``vertex``."""
    idx = np.asarray(vertices, dtype=np.int64)
    poly = pv.PolyData(mesh.points[idx] + lift * vertex_normals(mesh, idx, fallback=UP))
    poly.point_data["vertex"] = idx
    return poly


# ---------------------------------------------------------------------- Fig. 8 builders
def primal_mask_polydata(
    mesh: TriMesh, vertex: int, weights: Weights = "uniform", lift: float = 0.0
) -> pv.PolyData:
    """The primal topological mask of Fig. 8: the N_VV row of ``vertex`` (eq. 7).

    Point 0 is ``v``, then its neighbours VV(v) (the row's non-zeros, sorted by index); a
    segment joins ``v`` to each. Point data ``vertex`` and ``weight`` (the N_VV entry, 0 at
    v); cell data ``neighbour`` and ``weight``. ``lift`` moves the points along their
    vertex normals.
    """
    v = int(vertex)
    row = average_vv(mesh, weights).getrow(v)
    cols, data = row.indices.astype(np.int64), row.data
    idx = np.r_[v, cols]
    n = cols.shape[0]
    pairs = np.column_stack([np.zeros(n, np.int64), np.arange(1, n + 1)])
    poly = _with_lines(_lift_vertices(mesh, idx, lift), _lines(pairs) if n else None)
    poly.point_data["vertex"] = idx
    poly.point_data["weight"] = np.r_[0.0, data]
    poly.cell_data["neighbour"] = cols
    poly.cell_data["weight"] = data
    return poly


def dual_mask_faces(mesh: TriMesh, vertex: int, weights: Weights = "uniform") -> np.ndarray:
    """The faces the dual mask of ``vertex`` reads: VF(v) and the N_FF neighbours of each."""
    fan = mesh.vertex_faces.row(int(vertex))
    neighbours = average_ff(mesh, weights)[fan].indices
    return np.unique(np.r_[fan, neighbours]).astype(np.int64)


def dual_mask_polydata(
    mesh: TriMesh, vertex: int, weights: Weights = "uniform", lift: float | None = None
) -> pv.PolyData:
    """The dual topological mask of Fig. 8: the N_FF rows of the faces around ``vertex``.

    Dual smoothing (eq. 8) moves v to the mean of the smoothed b_f, f ∈ VF(v), and each
    smoothed b_f reads its N_FF row, i.e. the barycenters of FF(f).

    Points: first the barycenters of :func:`dual_mask_faces` (lifted like
    :func:`barycenters_polydata`), then one midpoint per dual edge. Point data
    ``face_index`` (−1 at a midpoint) and ``role`` (0: a face of VF(v), 1: an FF neighbour
    outside VF(v), 2: the midpoint of the primal edge a dual edge crosses). Lines: each dual
    edge b_f → m → b_g of the rows once, drawn through the midpoint m of the shared primal
    edge so that it follows the surface as in Fig. 1; cell data ``from_face`` (in VF(v)),
    ``to_face`` and ``weight`` (the N_FF entry of the row of ``from_face``).
    """
    v = int(vertex)
    fan = np.asarray(mesh.vertex_faces.row(v), dtype=np.int64)
    faces = dual_mask_faces(mesh, v, weights)
    if faces.size == 0:
        return pv.PolyData()
    rows = average_ff(mesh, weights)[fan].tocoo()
    src, dst, w = fan[rows.row], rows.col.astype(np.int64), rows.data
    keep = ~(np.isin(dst, fan) & (dst < src))  # an edge inside VF(v) appears in two rows
    src, dst, w = src[keep], dst[keep], w[keep]
    corner = np.argmax(mesh.face_faces[src] == dst[:, None], axis=1)
    ends = np.column_stack(
        [mesh.faces[src, corner], mesh.faces[src, (corner + 1) % 3]]
    )  # the primal edge (faces[f, c], faces[f, c+1]) that f shares with g
    up = mesh.face_normals[src] + mesh.face_normals[dst]
    up /= np.maximum(np.linalg.norm(up, axis=1, keepdims=True), np.finfo(float).tiny)
    amount = 0.02 * ring_radius(mesh, v) if lift is None else lift
    middles = mesh.points[ends].mean(axis=1) + amount * up
    local = np.full(mesh.n_faces, -1, dtype=np.int64)
    local[faces] = np.arange(faces.shape[0])
    n_lines = src.shape[0]
    mid = faces.shape[0] + np.arange(n_lines)
    lines = np.column_stack([np.full(n_lines, 3), local[src], mid, local[dst]]).ravel()
    points = np.vstack([_lift(mesh, faces, amount), middles])
    poly = _with_lines(points, lines if n_lines else None)
    poly.point_data["face_index"] = np.r_[faces, np.full(n_lines, -1)]
    poly.point_data["role"] = np.r_[(~np.isin(faces, fan)).astype(np.int64), np.full(n_lines, 2)]
    poly.cell_data["from_face"] = src
    poly.cell_data["to_face"] = dst
    poly.cell_data["weight"] = w
    return poly


def faces_polydata(
    mesh: TriMesh, faces: np.ndarray, role: np.ndarray | None = None, lift: float = 0.0
) -> pv.PolyData:
    """Selected mesh ``faces`` as triangles, points lifted by ``lift`` along vertex normals.

    Point data ``vertex`` (mesh index); cell data ``face_index`` (and ``role`` if given).
    """
    faces = np.asarray(faces, dtype=np.int64)
    if faces.size == 0:
        return pv.PolyData()
    tri = mesh.faces[faces]
    used, local = _compact(mesh, tri.ravel())
    poly = pv.PolyData.from_regular_faces(_lift_vertices(mesh, used, lift), local[tri])
    poly.point_data["vertex"] = used
    poly.cell_data["face_index"] = faces
    if role is not None:
        poly.cell_data["role"] = np.asarray(role)
    return poly


def dual_face_polydata(mesh: TriMesh, nb: VertexNeighbourhood, lift: float | None = None):
    """The dual face of v: the polygon b_1 .. b_k (a polyline for a boundary vertex)."""
    if nb.k == 0:
        return pv.PolyData()
    points = barycenters_polydata(mesh, nb, lift).points
    order = np.arange(nb.k)
    if nb.internal and nb.k >= 3:
        return pv.PolyData(points, lines=np.r_[nb.k + 1, order, 0])
    return pv.PolyData(points, lines=np.r_[nb.k, order])


def point_subset(poly: pv.PolyData, chosen: np.ndarray, arrays: tuple[str, ...]) -> pv.PolyData:
    """The ``chosen`` points of ``poly`` with copies of its point ``arrays``.

    Copies on purpose: a slice of a pyvista array keeps a reference to the whole VTK array,
    which pyvista would then attach to the new dataset with the old length.
    """
    chosen = np.asarray(chosen, dtype=bool)
    if poly.n_points == 0 or not chosen.any():
        return pv.PolyData()
    subset = pv.PolyData(np.array(poly.points)[chosen])
    for name in arrays:
        subset.point_data[name] = np.array(poly.point_data[name])[chosen]
    return subset
