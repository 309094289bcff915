"""Which mesh each figure is drawn on, loaded once per run.

Without MESH every figure uses the shipped asset that fits it (assets/README.md):

=========================  ==========================================================
figures                    mesh
=========================  ==========================================================
fig1–4, fig6–8, table1,    ``cow.off``: the paper's exact 2,904-vertex, 5,804-face mesh
claims                     (Figs. 4 and 7 quote these counts)
fig5                       ``cross_quad.off``: a closed quad mesh (Fig. 5 is about
                           q-meshes), read with :func:`core.io.read_polygons`
fig9                       ``knot1.off`` (genus 1, 6,400 faces) subdivided once with
                           :func:`core.generators.subdivide`: 25,600 faces
fig10                      ``elk.off`` (genus 1, 3,290 faces) subdivided twice: 52,640
=========================  ==========================================================

With MESH, every figure that takes a triangle mesh uses it as read (no subdivision);
fig5 uses MESH only when it has non-triangle faces (on a triangle mesh the polygon rule
of Sec. 4.3 is eq. (3) and reconstructs everything, which Fig. 5 is not about).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...core import generators
from ...core.errors import MeshError, NonTriangleFaceError
from ...core.io import PolygonMesh, read_polygons
from ...core.limits import check_size
from ...core.mesh import TriMesh
from ...core.numeric import unique
from ..assets import asset_path
from ..loading import ensure_vtk_formats, load_mesh
from .base import MeshInfo, thousands

DEFAULT_TRIANGLE = "cow.off"
QUAD = "cross_quad.off"
LARGE = {
    "fig9": ("knot1.off", 1),
    "fig10": ("elk.off", 2),
}
"""Figures 9 and 10: (asset, subdivision levels)."""

_LEVELS = {0: "", 1: "subdivided once", 2: "subdivided twice"}


@dataclass(frozen=True)
class FigureMesh:
    mesh: TriMesh
    info: MeshInfo


@dataclass(frozen=True)
class FigurePolygons:
    mesh: PolygonMesh
    info: MeshInfo


def polygon_info(mesh: PolygonMesh, name: str, path: str) -> MeshInfo:
    sizes = mesh.face_sizes
    kinds = sorted(set(int(s) for s in sizes))
    names = {3: "triangles", 4: "quads", 5: "pentagons", 6: "hexagons"}
    text = ", ".join(names.get(k, f"{k}-gons") for k in kinds) if kinds else "none"
    offsets, indices = mesh.face_offsets, mesh.face_indices
    n_edges = _polygon_edge_count(offsets, indices, mesh.n_points)
    return MeshInfo(
        name=name,
        path=path,
        derivation="",
        n_vertices=mesh.n_points,
        n_faces=mesh.n_faces,
        n_edges=n_edges,
        genus=None,
        boundary_loops=None,
        face_sizes=text,
    )


def _polygon_edge_count(offsets: np.ndarray, indices: np.ndarray, n_points: int) -> int:
    sizes = np.diff(offsets)
    face = np.repeat(np.arange(sizes.shape[0]), sizes)
    slot = np.arange(indices.shape[0])
    nxt = np.where(slot + 1 == offsets[face + 1], offsets[face], slot + 1)
    a, b = indices, indices[nxt]
    key = np.minimum(a, b) * (n_points + 1) + np.maximum(a, b)
    return int(unique(key).shape[0])


class MeshSource:
    """Loads the figures' meshes on demand and keeps them for the rest of the run."""

    def __init__(self, mesh_path: str | Path | None = None) -> None:
        self.mesh_path = None if mesh_path is None else Path(mesh_path)
        self._cache: dict[tuple[str, int], FigureMesh] = {}
        self._user: FigureMesh | FigurePolygons | None = None
        if self.mesh_path is not None:
            self._user = self._read_user(self.mesh_path)

    @staticmethod
    def _read_user(path: Path) -> FigureMesh | FigurePolygons:
        ensure_vtk_formats(path)
        try:
            mesh = load_mesh(path)
        except NonTriangleFaceError:
            polygons = read_polygons(path)
            return FigurePolygons(polygons, polygon_info(polygons, path.name, str(path)))
        return FigureMesh(mesh, MeshInfo.of(mesh, path.name, str(path)))

    @property
    def user_is_polygonal(self) -> bool:
        return isinstance(self._user, FigurePolygons)

    def check(self, names: list[str]) -> None:
        """Refuse a polygon MESH for figures that need a triangle mesh, before any work."""
        if self.user_is_polygonal:
            wanting = [n for n in names if n != "fig5"]
            if wanting:
                raise NonTriangleFaceError(
                    f"{self.mesh_path} has non-triangle faces; only fig5 takes a polygon mesh "
                    f"({', '.join(wanting)} {'needs' if len(wanting) == 1 else 'need'} "
                    "triangles): use --only fig5"
                )

    def check_size(self, max_faces: int | None) -> None:
        """Refuse a MESH of more than ``max_faces`` faces (None: no limit), before any work."""
        if self._user is not None:
            check_size(
                self._user.mesh.n_faces, max_faces, "figures", "pass --max-faces 0 to run anyway"
            )

    def _asset(self, name: str, levels: int = 0) -> FigureMesh:
        key = (name, levels)
        if key not in self._cache:
            path = asset_path(name)
            mesh = load_mesh(path)
            if levels:
                mesh = generators.subdivide(mesh, levels)
            derivation = _LEVELS.get(levels, f"subdivided {levels} times")
            if levels:
                derivation += " (core.generators.subdivide)"
            self._cache[key] = FigureMesh(
                mesh, MeshInfo.of(mesh, name, f"assets/{name}", derivation)
            )
        return self._cache[key]

    def triangle(self, figure: str) -> FigureMesh:
        """The triangle mesh of ``figure`` (MESH if given, else its default asset)."""
        if isinstance(self._user, FigureMesh):
            return self._user
        if self._user is not None:
            raise MeshError(f"{figure} needs a triangle mesh")
        if figure in LARGE:
            return self._asset(*LARGE[figure])
        return self._asset(DEFAULT_TRIANGLE)

    def polygons(self) -> FigurePolygons:
        """Fig. 5's polygon mesh: MESH if it has non-triangle faces, else cross_quad.off."""
        if isinstance(self._user, FigurePolygons):
            return self._user
        key = ("polygons", 0)
        if key not in self._cache:
            path = asset_path(QUAD)
            polygons = read_polygons(path)
            self._cache[key] = FigurePolygons(  # type: ignore[assignment]
                polygons, polygon_info(polygons, QUAD, f"assets/{QUAD}")
            )
        return self._cache[key]  # type: ignore[return-value]


def describe_default(figure: str) -> str:
    """One line for --help: which asset a figure uses by default."""
    if figure == "fig5":
        return QUAD
    if figure in LARGE:
        name, levels = LARGE[figure]
        return f"{name} {_LEVELS[levels]}"
    return DEFAULT_TRIANGLE


__all__ = ["FigureMesh", "FigurePolygons", "MeshSource", "describe_default", "thousands"]
