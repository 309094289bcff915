"""The kernel of N_FV and an exact linear solver of N_FV P = B (eq. 6) that scales.

Two faces sharing an interior edge (x, y), f = (x, y, z) and g = (y, x, z'), give
b_f − b_g = (z − z') / 3 by eq. (3): the dual fixes the *difference* of the two vertices
opposite every interior edge. Let O be the graph on vertices joining those opposite pairs.

* A kernel vector of N_FV is constant on each component of O (its differences vanish),
  and on each face-connected component of the mesh the faces all carry the same multiset
  of O-components (adjacent faces share two vertices; their third ones are O-neighbours).
  With m_j copies of O-component j in a face, the kernel there is {t : Σ_j m_j t_j = 0}:
  of dimension (number of O-components) − 1, which is 0, 1 or 2 (PAPER-NOTES errata).
  Two O-components: one vertex class hits each face once (e.g. the centres of a 1-to-3
  split); three: the mesh is 3-coloured with rainbow faces (octahedron, regular grids).
* P itself is recovered by integrating the differences along a spanning tree of O — each
  step adds one rounded difference, so round-off grows like the square root of the tree
  depth, not exponentially as in eq. (3) — then fixing one offset per O-component from the
  face equations. Everything is O(n) numpy/scipy work; no dense or cubic step.
* :func:`component_kernels` says, per face-connected component, whether the dual determines
  it (kernel 0: always so when an edge joins two internal odd-valence vertices) and why not
  (2: 3-colourable with rainbow faces; 1: two vertex classes). The dense kernel basis is
  built only when asked for.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import breadth_first_order, connected_components

from ..mesh import corner_sums
from ..topology import Topology


@dataclass(frozen=True)
class OppositeGraph:
    """The graph O of vertices opposite each interior edge, with its components.

    Attributes
    ----------
    first, second : (nI,) int64
        Opposite vertices z (in face ``first_face``) and z' (in ``second_face``).
    first_face, second_face : (nI,) int64
        The two faces of each interior edge.
    component : (nV,) int64
        O-component label of every vertex (-1 for unreferenced vertices).
    n_components : int
    """

    first: np.ndarray
    second: np.ndarray
    first_face: np.ndarray
    second_face: np.ndarray
    component: np.ndarray
    n_components: int


def opposite_graph(topology: Topology) -> OppositeGraph:
    """Build O from the half-edge twins of ``topology`` (vectorized)."""
    cache = topology.__dict__.setdefault("_operator_cache", {})
    if "opposite_graph" in cache:
        return cache["opposite_graph"]
    twin = topology.half_edges.twin
    h = np.flatnonzero(twin >= 0)
    h = h[h < twin[h]]  # one half-edge per interior edge
    t = twin[h].astype(np.int64)  # (int32 from the compiled pass)
    faces_flat = topology.faces.ravel()
    opposite = lambda he: faces_flat[he - he % 3 + (he + 2) % 3]  # noqa: E731
    z, z2 = opposite(h), opposite(t)
    n = topology.n_vertices
    graph = sp.csr_matrix((np.ones(z.shape[0], dtype=np.int8), (z, z2)), shape=(n, n))
    _, labels = connected_components(graph, directed=False)
    referenced = topology.is_referenced
    # renumber components of referenced vertices 0..n_c-1; unreferenced get -1
    used, labels_ref = np.unique(labels[referenced], return_inverse=True)
    component = np.full(n, -1, dtype=np.int64)
    component[referenced] = labels_ref
    result = OppositeGraph(
        first=z,
        second=z2,
        first_face=h // 3,
        second_face=t // 3,
        component=component,
        n_components=int(used.shape[0]),
    )
    cache["opposite_graph"] = result
    return result


@dataclass(frozen=True)
class KernelInfo:
    """The kernel of N_FV, per coordinate (the same for x, y and z).

    Attributes
    ----------
    dimension : int
        Summed over face-connected components (unreferenced vertices excluded).
    per_component : (nC,) int64
        Kernel dimension of each face-connected component (0, 1 or 2).
    multiplicities : list of dict
        For each face-connected component, {O-component: copies per face}.
    vertex_class : (nV,) int64
        O-component of every vertex (-1 for unreferenced ones); kernel vectors are
        constant on each.
    basis : (nV, dimension) float64
        Orthonormal kernel vectors (the 3-colouring patterns); N_FV @ basis = 0. Built
        on first access (it is dense: nV × dimension).
    """

    dimension: int
    per_component: np.ndarray
    multiplicities: list[dict[int, int]]
    vertex_class: np.ndarray = field(repr=False)

    @cached_property
    def basis(self) -> np.ndarray:
        """Orthonormal kernel vectors, one block of columns per component with a kernel.

        On a component with O-classes j (class sizes n_j, copies per face m_j) the kernel
        is {x = t[class] : m·t = 0}; with T an orthonormal basis of m⊥ (k × (k−1)), the
        vertex vectors T[class] have Gram matrix Tᵀ diag(n) T = RᵀR (QR of diag(√n) T),
        so T R⁻¹ gives orthonormal columns without touching the vertices twice.
        """
        vertex_class = self.vertex_class
        n = vertex_class.shape[0]
        n_classes = int(vertex_class.max(initial=-1)) + 1
        referenced = np.flatnonzero(vertex_class >= 0)
        cls = vertex_class[referenced]
        sizes = np.bincount(cls, minlength=n_classes).astype(float)
        values = np.zeros((n_classes, 2))
        start = np.zeros(n_classes, dtype=np.int64)
        width = np.zeros(n_classes, dtype=np.int64)
        column = 0
        for pattern in self.multiplicities:
            k = len(pattern)
            if k < 2:
                continue
            comps = np.fromiter(pattern, dtype=np.int64, count=k)
            m = np.array([pattern[c] for c in comps], dtype=float)
            _, _, vt = np.linalg.svd(m[None, :])  # rows 1.. span {t : m·t = 0}
            t = vt[1:].T
            _, r = np.linalg.qr(np.sqrt(sizes[comps])[:, None] * t)
            values[comps, : k - 1] = np.linalg.solve(r.T, t.T).T  # t R⁻¹
            start[comps] = column
            width[comps] = k - 1
            column += k - 1
        basis = np.zeros((n, column))
        for i in range(2):
            sel = width[cls] > i
            basis[referenced[sel], start[cls[sel]] + i] = values[cls[sel], i]
        basis.flags.writeable = False  # cached: callers copy before changing it
        return basis


def _component_patterns(topology: Topology, graph: OppositeGraph) -> list[dict[int, int]]:
    """The O-component multiset of the first face of every face-connected component."""
    labels = topology.face_components
    n_c = topology.n_components
    first_face = np.full(n_c, -1, dtype=np.int64)
    first_face[labels[::-1]] = np.arange(labels.shape[0] - 1, -1, -1)
    triples = np.sort(graph.component[topology.faces[first_face]], axis=1)
    return [dict(Counter(row)) for row in triples.tolist()]


def zero_kernel(topology: Topology) -> KernelInfo:
    """The kernel of a mesh known to have a seed edge in every component: {0}."""
    return KernelInfo(
        dimension=0,
        per_component=np.zeros(topology.n_components, dtype=np.int64),
        multiplicities=[],
        vertex_class=np.full(topology.n_vertices, -1, dtype=np.int64),
    )


def kernel_info(topology: Topology) -> KernelInfo:
    """Dimension of ker N_FV per component, combinatorially (O(n)); the basis on demand."""
    graph = opposite_graph(topology)
    patterns = _component_patterns(topology, graph)
    per_component = np.array([len(p) - 1 for p in patterns], dtype=np.int64)
    return KernelInfo(
        dimension=int(per_component.sum()),
        per_component=per_component,
        multiplicities=patterns,
        vertex_class=graph.component,
    )


def solve_from_dual(topology: Topology, barycenters: np.ndarray) -> np.ndarray:
    """A solution of N_FV P = B by integrating opposite-vertex differences (exact for a dual).

    For a consistent B (the dual of some mesh) the result satisfies every face equation to
    round-off and equals the mesh when the kernel is 0; along a kernel it picks, per
    face-connected component, the offsets of least norm. For an inconsistent B (noise) it
    is a good starting point for a least-squares refinement. Unreferenced vertices get 0.
    """
    b = np.asarray(barycenters, dtype=np.float64)
    n = topology.n_vertices
    graph = opposite_graph(topology)
    # directed differences: value(z' -> z) = z - z' = 3 (b_f - b_g), and the reverse
    diff = 3.0 * (b[graph.first_face] - b[graph.second_face])
    src = np.concatenate([graph.second, graph.first])
    dst = np.concatenate([graph.first, graph.second])
    values = np.concatenate([diff, -diff])
    # spanning forest of O by one BFS from a virtual root joined to each component's root
    comp = graph.component
    referenced = np.flatnonzero(comp >= 0)
    roots = np.full(graph.n_components, n, dtype=np.int64)
    np.minimum.at(roots, comp[referenced], referenced)
    super_root = n
    rows = np.concatenate([src, np.full(roots.shape[0], super_root)])
    cols = np.concatenate([dst, roots])
    adjacency = sp.csr_matrix(
        (np.ones(rows.shape[0], dtype=np.int8), (rows, cols)), shape=(n + 1, n + 1)
    )
    _, parent = breadth_first_order(adjacency, super_root, directed=False)
    parent = parent.astype(np.int64)
    has_parent = parent >= 0
    child = np.flatnonzero(has_parent)
    # step value for each tree edge parent -> child; root edges carry 0
    key = src * (n + 1) + dst
    order = np.argsort(key, kind="stable")
    wanted = parent[child] * (n + 1) + child
    pos = np.searchsorted(key[order], wanted)
    pos = np.minimum(pos, order.shape[0] - 1)
    found = key[order][pos] == wanted if order.shape[0] else np.zeros(pos.shape, dtype=bool)
    step = np.zeros((n + 1, 3))
    step[child[found]] = values[order[pos[found]]]
    # prefix sums along tree paths by pointer jumping (Wyllie); roots carry 0
    pointer = np.where(has_parent, parent, np.arange(n + 1))
    points = step
    while True:
        points = points + points[pointer]
        nxt = pointer[pointer]
        if np.array_equal(nxt, pointer):
            break
        pointer = nxt
    points = points[:n]
    _fix_offsets(topology, graph, b, points)
    points[comp < 0] = 0.0
    return points


def _fix_offsets(
    topology: Topology, graph: OppositeGraph, b: np.ndarray, points: np.ndarray
) -> None:
    """Add to each O-component the offset that satisfies the face equations on average."""
    faces = topology.faces
    residual = 3.0 * b - corner_sums(points, faces)  # (nF, 3): what the offsets must supply
    labels = topology.face_components
    n_c = topology.n_components
    mean_residual = (
        np.stack(
            [np.bincount(labels, weights=residual[:, a], minlength=n_c) for a in range(3)], axis=1
        )
        / np.bincount(labels, minlength=n_c)[:, None]
    )
    offsets = np.zeros((graph.n_components, 3))
    for c, pattern in enumerate(_component_patterns(topology, graph)):
        comps = np.array(list(pattern))
        m = np.array([pattern[j] for j in comps], dtype=float)
        offsets[comps] = np.outer(m / (m @ m), mean_residual[c])
    referenced = graph.component >= 0
    points[referenced] += offsets[graph.component[referenced]]


@dataclass(frozen=True)
class ComponentKernel:
    """What the dual determines on one face-connected component (PAPER-NOTES errata).

    Attributes
    ----------
    component : int
        Label in ``Topology.face_components``.
    first_face : int
        The smallest face index of the component (to find it in the mesh).
    n_faces, n_vertices : int
        Size of the component (referenced vertices only).
    kernel_dim : int
        Dimension of ker N_FV per coordinate on this component: 0, 1 or 2.
    n_seed_edges : int
        Edges joining two internal odd-valence vertices (the seeds of eq. (4)).
    n_odd_internal : int
        Internal vertices of odd valence.
    determined : bool
        True when the dual fixes every vertex of the component (``kernel_dim == 0``).
    why : str
        The reason in one sentence (2: 3-colourable; 1: two vertex classes; 0: a seed of
        eq. (4), or no seed but still no kernel).
    """

    component: int
    first_face: int
    n_faces: int
    n_vertices: int
    kernel_dim: int
    n_seed_edges: int
    n_odd_internal: int
    determined: bool
    why: str

    def as_dict(self) -> dict[str, int | bool | str]:
        """Plain JSON-ready fields."""
        return {
            "component": self.component,
            "first_face": self.first_face,
            "n_faces": self.n_faces,
            "n_vertices": self.n_vertices,
            "kernel_dim": self.kernel_dim,
            "determined": self.determined,
            "n_seed_edges": self.n_seed_edges,
            "n_odd_internal": self.n_odd_internal,
            "why": self.why,
        }


WHY_SEEDED = "an edge joins two internal odd-valence vertices, which forces the kernel to 0"
WHY_ZERO = (
    "the kernel is 0 although no edge joins two internal odd-valence vertices: eq. (4) has no "
    "seed here, least squares recovers it"
)
WHY_TWO_CLASSES = (
    "the vertices fall into two classes, one meeting every face once and the other twice"
)
WHY_ODD_UNPAIRED = (
    "; an internal odd-valence vertex forces its neighbours to −x_v/2, but no two of them "
    "are adjacent"
)
WHY_THREE_COLOURS = "the vertices can be 3-coloured so that every face has all three colours"


def _why(kernel_dim: int, n_seed_edges: int, n_odd_internal: int) -> str:
    if kernel_dim == 0:
        return WHY_SEEDED if n_seed_edges else WHY_ZERO
    if kernel_dim == 1:
        return WHY_TWO_CLASSES + (WHY_ODD_UNPAIRED if n_odd_internal else "")
    return WHY_THREE_COLOURS


def component_kernels(topology: Topology, kernel: KernelInfo) -> list[ComponentKernel]:
    """Per face-connected component: kernel dimension, seeds and why it is (not) determined.

    The counts are vectorized; the list has one entry per component, in the order of
    ``kernel.per_component`` (labels of ``topology.face_components``).
    """
    faces = topology.faces
    labels = topology.face_components
    n_c = topology.n_components
    vertex_component = np.full(topology.n_vertices, -1, dtype=np.int64)
    vertex_component[faces.ravel()] = np.repeat(labels, 3)
    referenced = vertex_component >= 0
    n_faces = np.bincount(labels, minlength=n_c)
    first_face = np.full(n_c, labels.shape[0], dtype=np.int64)
    np.minimum.at(first_face, labels, np.arange(labels.shape[0]))
    n_vertices = np.bincount(vertex_component[referenced], minlength=n_c)
    odd = (topology.vertex_valence % 2 == 1) & ~topology.is_boundary_vertex
    n_odd = np.bincount(vertex_component[odd & referenced], minlength=n_c)
    e = topology.edges
    seeds = e[odd[e[:, 0]] & odd[e[:, 1]]]
    n_seeds = np.bincount(vertex_component[seeds[:, 0]], minlength=n_c)
    dims = np.asarray(kernel.per_component, dtype=np.int64)
    return [
        ComponentKernel(
            component=c,
            first_face=int(first_face[c]),
            n_faces=int(n_faces[c]),
            n_vertices=int(n_vertices[c]),
            kernel_dim=int(dims[c]),
            n_seed_edges=int(n_seeds[c]),
            n_odd_internal=int(n_odd[c]),
            determined=bool(dims[c] == 0),
            why=_why(int(dims[c]), int(n_seeds[c]), int(n_odd[c])),
        )
        for c in range(n_c)
    ]


def kernel_reason(kernel: KernelInfo) -> str:
    """Why a non-zero kernel stops any reconstruction, with the dimension per component."""
    dims = np.asarray(kernel.per_component, dtype=np.int64)
    head = f"the kernel of N_FV has dimension {kernel.dimension} per coordinate"
    if dims.shape[0] == 1:
        cause = WHY_THREE_COLOURS if dims[0] == 2 else WHY_TWO_CLASSES
        return f"{head}: {cause}, so a family of meshes shares this dual"
    counts = np.bincount(dims, minlength=3)
    parts = ", ".join(f"{d} on {counts[d]}" for d in (2, 1, 0) if counts[d])
    return (
        f"{head}, summed over {dims.shape[0]} face-connected components ({parts}): each "
        f"of the {dims.shape[0] - counts[0]} with a non-zero kernel is shared by a family of "
        "meshes with this dual"
    )
