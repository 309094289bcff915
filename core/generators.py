"""Meshes with known answers for tests and demos, and ways to make big ones from real ones.

Every generator returns a consistently oriented :class:`core.TriMesh` with outward normals
(counter-clockwise faces seen from outside). Known invariants:

==========================  ====  =====  ========  =====================================
generator                   χ     genus  boundary  notes
==========================  ====  =====  ========  =====================================
``icosahedron()``           2     0      0         all valences 5: odd–odd edges exist
``icosphere(level>=1)``     2     0      0         valence-5 vertices never adjacent
``octahedron()``            2     0      0         valence 4, 3-colourable: kernel 2
``uv_torus(n, m)``          0     1      0         valence 6; 3-colourable if 3 | n, m
``grid(nx, ny)``            1     0      1         a disc
``split_faces(m)``          χ(m)  g(m)   b(m)      kernel of N_FV ≥ 1
==========================  ====  =====  ========  =====================================

Every generator refuses, before allocating anything, a request for more than
:data:`MAX_FACES` faces (a :class:`~core.errors.ParameterError` naming the count): the
count follows from the parameters (20·4^L for ``icosphere(L)``, 8·4^L for
``subdivided_octahedron(L)``, ×4 per level of ``subdivide``, ×3 for ``split_faces``,
2nm for ``uv_torus(n, m)``, 2·nx·ny for ``grid(nx, ny)``).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from .coerce import MeshLike, as_mesh
from .errors import ParameterError
from .mesh import TriMesh

MAX_FACES = 50_000_000
"""The most faces a generator makes (5·10^7: about 1.2 GB of int64 faces alone, several
times that once the mesh's relations are built)."""


def _count_text(count: int) -> str:
    return f"{count:,}" if count < 10**15 else f"{float(count):.3g}"


def check_face_count(count: int, what: str) -> None:
    """Raise :class:`ParameterError` when ``count`` faces (of ``what``) exceed MAX_FACES."""
    if count > MAX_FACES:
        raise ParameterError(
            f"{what} would have {_count_text(count)} faces, more than the limit of "
            f"{MAX_FACES:,} (core.generators.MAX_FACES)"
        )


def check_subdivided_face_count(n_faces: int, levels: int, what: str) -> None:
    """Refuse ``levels`` midpoint subdivisions of ``n_faces`` faces (n·4^levels) beyond
    :data:`MAX_FACES`, without building n·4^levels for absurd levels."""
    if n_faces > 0 and levels > 64:  # 4^64 > 10^38: past the limit, say only how far
        exponent = math.log10(n_faces) + levels * math.log10(4.0)
        raise ParameterError(
            f"{what} would have about 10^{exponent:.0f} faces, more than the limit of "
            f"{MAX_FACES:,} (core.generators.MAX_FACES)"
        )
    check_face_count(int(n_faces) * 4 ** max(int(levels), 0), what)


def icosahedron(radius: float = 1.0) -> TriMesh:
    """The regular icosahedron (12 vertices, 20 faces, every valence 5)."""
    t = (1.0 + 5.0**0.5) / 2.0
    points = np.array(
        [
            [-1, t, 0],
            [1, t, 0],
            [-1, -t, 0],
            [1, -t, 0],
            [0, -1, t],
            [0, 1, t],
            [0, -1, -t],
            [0, 1, -t],
            [t, 0, -1],
            [t, 0, 1],
            [-t, 0, -1],
            [-t, 0, 1],
        ],
        dtype=float,
    )
    faces = np.array(
        [
            [0, 11, 5],
            [0, 5, 1],
            [0, 1, 7],
            [0, 7, 10],
            [0, 10, 11],
            [1, 5, 9],
            [5, 11, 4],
            [11, 10, 2],
            [10, 7, 6],
            [7, 1, 8],
            [3, 9, 4],
            [3, 4, 2],
            [3, 2, 6],
            [3, 6, 8],
            [3, 8, 9],
            [4, 9, 5],
            [2, 4, 11],
            [6, 2, 10],
            [8, 6, 7],
            [9, 8, 1],
        ]
    )
    points *= radius / np.linalg.norm(points[0])
    return TriMesh(points, faces)


def octahedron(radius: float = 1.0) -> TriMesh:
    """The regular octahedron (6 vertices of valence 4, 8 faces)."""
    points = radius * np.array(
        [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=float
    )
    faces = np.array(
        [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]]
    )
    return TriMesh(points, faces)


def subdivide(mesh: MeshLike, levels: int = 1) -> TriMesh:
    """Midpoint (1-to-4) subdivision, ``levels`` times, keeping the geometry piecewise flat.

    New vertices are edge midpoints (valence 6 inside, 4 on the boundary); old vertices
    keep their valence, so after one level no edge joins two odd-valence vertices.
    """
    mesh = as_mesh(mesh, "subdivide")
    if levels < 0:
        raise ParameterError(f"subdivision levels must be >= 0, got {levels}")
    if levels > 0:
        check_subdivided_face_count(
            mesh.n_faces, levels, f"{levels} subdivision levels of {mesh.n_faces:,} faces"
        )
    for _ in range(levels):
        topo = mesh.topology
        edge_of = topo.face_edges  # (nF, 3): edge of (f[c], f[c+1])
        n = mesh.n_vertices
        e = topo.edges
        points = np.vstack([mesh.points, 0.5 * (mesh.points[e[:, 0]] + mesh.points[e[:, 1]])])
        f = mesh.faces
        m01, m12, m20 = (edge_of[:, c] + n for c in range(3))
        faces = np.concatenate(
            [
                np.stack([f[:, 0], m01, m20], axis=1),
                np.stack([f[:, 1], m12, m01], axis=1),
                np.stack([f[:, 2], m20, m12], axis=1),
                np.stack([m01, m12, m20], axis=1),
            ]
        )
        mesh = TriMesh(points, faces, validate=False)
    return mesh


def split_faces(mesh: MeshLike) -> TriMesh:
    """1-to-3 split: a new vertex at every face's centroid joined to its three corners.

    Every new face has exactly one centroid vertex, so N_FV has a kernel of dimension 1
    (x = 1 on old vertices, −2 on centroids) unless it already had one of dimension 2.
    """
    mesh = as_mesh(mesh, "split_faces")
    check_face_count(3 * mesh.n_faces, f"splitting {mesh.n_faces:,} faces in three")
    f = mesh.faces
    n = mesh.n_vertices
    centre = n + np.arange(mesh.n_faces)
    points = np.vstack([mesh.points, mesh.face_barycenters])
    faces = np.concatenate(
        [
            np.stack([f[:, 0], f[:, 1], centre], axis=1),
            np.stack([f[:, 1], f[:, 2], centre], axis=1),
            np.stack([f[:, 2], f[:, 0], centre], axis=1),
        ]
    )
    return TriMesh(points, faces)


def icosphere(level: int = 2, radius: float = 1.0) -> TriMesh:
    """Icosahedron subdivided ``level`` times and projected to the sphere (20·4^level faces).

    Parameters
    ----------
    level : int
        Subdivision levels (0 is the icosahedron).
    radius : float

    Returns
    -------
    TriMesh
        Closed, genus 0; valence 5 at the 12 original vertices, 6 elsewhere.

    Examples
    --------
    >>> from mesh_duality.core import icosphere
    >>> sphere = icosphere(2)
    >>> sphere.n_vertices, sphere.n_faces, sphere.euler_characteristic
    (162, 320, 2)
    """
    _check_level(level, 20, "icosphere")
    mesh = subdivide(icosahedron(), level)
    p = mesh.points / np.linalg.norm(mesh.points, axis=1, keepdims=True) * radius
    return TriMesh(p, mesh.faces)


def subdivided_octahedron(level: int = 1, radius: float = 1.0) -> TriMesh:
    """Octahedron subdivided ``level`` times, projected to the sphere (8·4^level faces, all
    valences even)."""
    _check_level(level, 8, "subdivided octahedron")
    mesh = subdivide(octahedron(), level)
    p = mesh.points / np.linalg.norm(mesh.points, axis=1, keepdims=True) * radius
    return TriMesh(p, mesh.faces)


def _check_level(level: int, base_faces: int, name: str) -> None:
    if level < 0:
        raise ParameterError(f"{name} level must be >= 0, got {level}")
    check_subdivided_face_count(base_faces, level, f"{name} level {level} ({base_faces}·4^{level})")


def uv_torus(n: int = 24, m: int = 12, major: float = 1.0, minor: float = 0.35) -> TriMesh:
    """A regular torus: ``n`` steps around the axis, ``m`` around the tube, ``2nm`` faces.

    Every vertex has valence 6. When 3 divides both ``n`` and ``m`` the vertices can be
    3-coloured with every face rainbow, so N_FV has a kernel of dimension 2.
    """
    if n < 3 or m < 3:
        raise ParameterError(f"uv_torus needs n, m >= 3, got n={n}, m={m}")
    check_face_count(2 * int(n) * int(m), f"uv_torus({n}, {m}) (2·n·m)")
    u = 2 * np.pi * np.arange(n) / n
    v = 2 * np.pi * np.arange(m) / m
    uu, vv = np.meshgrid(u, v, indexing="ij")
    ring = major + minor * np.cos(vv)
    points = np.stack([ring * np.cos(uu), ring * np.sin(uu), minor * np.sin(vv)], axis=-1)
    i, j = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
    a = i * m + j
    b = ((i + 1) % n) * m + j
    c = ((i + 1) % n) * m + (j + 1) % m
    d = i * m + (j + 1) % m
    faces = np.concatenate(
        [np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)]
    )
    return TriMesh(points.reshape(-1, 3), faces)


def grid(nx: int = 10, ny: int = 10, pattern: str = "regular", size: float = 1.0) -> TriMesh:
    """A triangulated ``nx × ny`` square grid in the plane z = 0 (a disc, one boundary loop).

    ``pattern`` chooses the diagonals: ``"regular"`` (all the same way: interior valence
    6, 3-colourable), ``"alternating"`` (checkerboard of diagonals) or ``"union-jack"``.
    """
    if nx < 1 or ny < 1:
        raise ParameterError(f"grid needs nx, ny >= 1, got {nx}, {ny}")
    check_face_count(2 * int(nx) * int(ny), f"grid({nx}, {ny}) (2·nx·ny)")
    xs = np.linspace(0.0, size, nx + 1)
    ys = np.linspace(0.0, size * ny / nx, ny + 1)
    xx, yy = np.meshgrid(xs, ys, indexing="ij")
    points = np.stack([xx, yy, np.zeros_like(xx)], axis=-1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    a = i * (ny + 1) + j
    b = (i + 1) * (ny + 1) + j
    c = (i + 1) * (ny + 1) + j + 1
    d = i * (ny + 1) + j + 1
    if pattern == "regular":
        flip = np.zeros_like(i, dtype=bool)
    elif pattern == "alternating":
        flip = (i + j) % 2 == 1
    elif pattern == "union-jack":
        flip = (i % 2) != (j % 2)
    else:
        raise ParameterError(f"unknown grid pattern {pattern!r} (regular, alternating, union-jack)")
    t1 = np.where(flip[..., None], np.stack([a, b, d], -1), np.stack([a, b, c], -1))
    t2 = np.where(flip[..., None], np.stack([b, c, d], -1), np.stack([a, c, d], -1))
    faces = np.concatenate([t1.reshape(-1, 3), t2.reshape(-1, 3)])
    return TriMesh(points, faces)


def jitter(mesh: MeshLike, sigma: float = 0.01, seed: int = 0) -> TriMesh:
    """Move every vertex by Gaussian noise of standard deviation ``sigma`` × mean edge length."""
    mesh = as_mesh(mesh, "jitter")
    if not np.isfinite(sigma) or sigma < 0:
        raise ParameterError(f"jitter sigma must be finite and >= 0, got {sigma}")
    rng = np.random.default_rng(seed)
    noise = rng.normal(scale=sigma * mesh.mean_edge_length, size=mesh.points.shape)
    return mesh.with_points(mesh.points + noise)


def random_edge_flips(mesh: MeshLike, fraction: float = 0.05, seed: int = 0) -> TriMesh:
    """Flip about ``fraction`` of the interior edges at random, keeping the mesh manifold.

    Flips are chosen in rounds of independent edges (no two in one face), never create an
    existing edge and never leave a vertex with fewer than three faces; ``fraction`` is a
    target, reached or approached within 20 rounds.
    """
    mesh = as_mesh(mesh, "random_edge_flips")
    if not 0.0 <= fraction <= 1.0:
        raise ParameterError(f"flip fraction must be in [0, 1], got {fraction}")
    rng = np.random.default_rng(seed)
    faces = mesh.faces.copy()
    target = round(fraction * (mesh.n_edges - mesh.boundary_edges.shape[0]))
    flipped = 0
    for _ in range(20):
        if flipped >= target:
            break
        # (the first round reads the input's own relations: its faces are the same)
        done = _flip_round(mesh, faces, target - flipped, rng, reuse=flipped == 0)
        if done == 0:
            break
        flipped += done
    return TriMesh(mesh.points, faces)


def _flip_round(
    mesh: TriMesh, faces: np.ndarray, budget: int, rng: np.random.Generator, reuse: bool
) -> int:
    """One round of :func:`random_edge_flips` on ``faces`` (changed in place): at most
    ``budget`` independent flips; returns how many. A function of its own, so that the
    round's relations are freed before the next round builds its own."""
    n = mesh.n_vertices
    current = mesh if reuse else TriMesh(mesh.points, faces, validate=False)
    topo = current.topology
    he = topo.half_edges
    interior = np.flatnonzero(he.edge_counts == 2)
    ef = topo.edge_faces[interior]
    f0, f1 = ef[:, 0], ef[:, 1]
    # Random priority; an edge flips when it beats every other candidate on its faces.
    priority = rng.random(interior.shape[0])
    best = np.full(current.n_faces, -1.0)
    np.maximum.at(best, f0, priority)
    np.maximum.at(best, f1, priority)
    chosen = (best[f0] == priority) & (best[f1] == priority)
    interior, f0, f1 = interior[chosen], f0[chosen], f1[chosen]
    edges = topo.edges  # (int64: he.edges is the compiled pass's int32)
    ea, eb = edges[interior, 0], edges[interior, 1]
    opp0 = faces[f0].sum(axis=1) - ea - eb
    opp1 = faces[f1].sum(axis=1) - ea - eb
    new_key = np.minimum(opp0, opp1) * n + np.maximum(opp0, opp1)
    existing = edges[:, 0] * n + edges[:, 1]
    ok = ~np.isin(new_key, existing)
    _, first = np.unique(new_key, return_index=True)
    unique_mask = np.zeros_like(ok)
    unique_mask[first] = True
    ok &= unique_mask
    valence = topo.vertex_valence
    loss = np.bincount(np.concatenate([ea[ok], eb[ok]]), minlength=n)
    ok &= (valence[ea] - loss[ea] >= 3) & (valence[eb] - loss[eb] >= 3)
    idx = rng.permutation(np.flatnonzero(ok))[:budget]
    # Keep orientation: in f0 the half-edge ea->eb or eb->ea; rebuild both faces from it.
    for sel_f, sel_o, other_o in ((f0, opp0, opp1), (f1, opp1, opp0)):
        fsel = faces[sel_f[idx]]
        o = sel_o[idx]
        p = other_o[idx]
        # Rotate each face so it reads (x, y, o): x->y is the shared edge in this face.
        pos = np.argmax(fsel == o[:, None], axis=1)
        x = fsel[np.arange(idx.size), (pos + 1) % 3]
        # new face keeps x and replaces y by p: (x, p, o) is oriented like (x, y, o)
        faces[sel_f[idx]] = np.stack([x, p, o], axis=1)
    return int(idx.size)


# --------------------------------------------------------------------------- specs
def _icosphere_spec(level: str = "2") -> TriMesh:
    return icosphere(int(level))


def _octasphere_spec(level: str = "1") -> TriMesh:
    return subdivided_octahedron(int(level))


def _torus_spec(size: str = "24x12") -> TriMesh:
    n, m = map(int, size.split("x"))
    return uv_torus(n, m)


def _grid_spec(size: str = "10x10", pattern: str = "regular") -> TriMesh:
    nx, ny = map(int, size.split("x"))
    return grid(nx, ny, pattern=pattern)


SPECS: dict[str, Callable[..., TriMesh]] = {
    "icosahedron": lambda: icosahedron(),  # (no parameters: "icosahedron:2" is refused)
    "octahedron": lambda: octahedron(),
    "icosphere": _icosphere_spec,
    "octasphere": _octasphere_spec,
    "torus": _torus_spec,
    "grid": _grid_spec,
}
"""Generators by spec name: ``NAME[:PARAM[:PARAM]]`` (``icosphere:3``, ``torus:24x12``,
``grid:10x10:alternating``), as ``mesh-duality generate`` and the lessons name them."""

SPEC_FORMS: dict[str, str] = {
    "icosahedron": "icosahedron",
    "octahedron": "octahedron",
    "icosphere": "icosphere[:LEVEL]",
    "octasphere": "octasphere[:LEVEL]",
    "torus": "torus[:NxM]",
    "grid": "grid[:NxM[:regular|alternating|union-jack]]",
}
"""How each spec of :data:`SPECS` is written, for messages."""


def spec_forms() -> str:
    """The generators' forms as one line: ``icosahedron, …, torus[:NxM], …``."""
    return ", ".join(SPEC_FORMS[name] for name in SPECS)


SPEC_FACES: dict[str, Callable[..., int | tuple[int, int]]] = {
    "icosahedron": lambda: 20,
    "octahedron": lambda: 8,
    "icosphere": lambda level="2": (20, int(level)),
    "octasphere": lambda level="1": (8, int(level)),
    "torus": lambda size="24x12": 2 * _size_product(size),
    "grid": lambda size="10x10", pattern="regular": 2 * _size_product(size),
}
"""Faces of every spec, from its parameters alone: a count, or (base faces, levels)."""


def _size_product(size: str) -> int:
    n, m = map(int, size.split("x"))
    return n * m


def is_spec(source: str) -> bool:
    """Whether ``source`` names a generator of :data:`SPECS` (anything else is a file)."""
    return source.split(":")[0] in SPECS


def spec_faces(spec: str) -> int | None:
    """How many faces the generator ``spec`` makes, from its parameters alone, before
    anything is built (None when it is not a spec this module counts or is malformed:
    :func:`mesh_from_spec` then says what is wrong). Levels past 64 count as 64 (4^64 is
    past any limit)."""
    name, *params = spec.split(":")
    counter = SPEC_FACES.get(name)
    if counter is None:
        return None
    try:
        count = counter(*params)
    except (TypeError, ValueError):
        return None
    base, levels = count if isinstance(count, tuple) else (count, 0)
    if levels < 0 or base < 0:
        return None
    return int(base) * 4 ** min(int(levels), 64)


def check_spec_size(source: str, subdivide: int = 0) -> None:
    """Refuse a spec (with ``subdivide`` more levels) beyond :data:`MAX_FACES` before
    building anything; a file is checked by :func:`subdivide` once read."""
    name, *params = source.split(":")
    if name not in SPEC_FACES:
        return
    try:
        count = SPEC_FACES[name](*params)
    except (TypeError, ValueError):
        return  # the spec itself is malformed: mesh_from_spec says how
    base, levels = count if isinstance(count, tuple) else (count, 0)
    if levels < 0 or subdivide < 0:
        return  # the generator names the negative level
    what = source if not subdivide else f"{source} with --subdivide {subdivide}"
    check_subdivided_face_count(base, levels + subdivide, what)


def mesh_from_spec(spec: str) -> TriMesh:
    """The mesh a spec of :data:`SPECS` names; :class:`~core.errors.ParameterError` for an
    unknown name, malformed parameters or too many faces."""
    name, *params = spec.split(":")
    if name not in SPECS:
        raise ParameterError(f"unknown generator {name!r}: one of {', '.join(SPECS)}")
    check_spec_size(spec)
    try:
        return SPECS[name](*params)
    except TypeError:  # more parameters than the generator takes
        raise ParameterError(f"cannot make {spec!r}: it is written {SPEC_FORMS[name]}") from None
    except ValueError as exc:
        text = str(exc)
        if text.startswith(("invalid literal", "not enough values", "too many values")):
            # int("a"), or "24" where "24x12" is due: the form, not Python's words
            text = f"it is written {SPEC_FORMS[name]}, with whole numbers"
        raise ParameterError(f"cannot make {spec!r}: {text}") from None
