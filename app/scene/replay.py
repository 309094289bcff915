"""The three replays of the lessons as whole-scene builders: one call puts a step on a plotter.

Each builder adds the actors a tab's view shows at one step, with the styles the GUI's
views use (the colour constants below are theirs), so an animation frame
(:mod:`app.share.animation`) is that view at that step:

- :func:`add_propagation_step`: the Reconstruction tab's step view: eq. (3) after ``step``
  faces of the BFS (visited faces, the newest ~1 % highlighted, or coloured by BFS depth),
  the not-yet-visited mesh as a pale ghost, and the seed edge (v, w) of eq. (4);
- :func:`add_smoothed_surface`: one of the Smoothing tab's compared views: a smoothed mesh
  coloured by its error through the one shared lookup table (:mod:`app.scene.smoothing`);
- :func:`add_noise_rings`: Sec. 4.3's noise experiment with the error shown up to BFS ring
  ``ring`` (log10 d_v; vertices of later rings are grey, not yet determined).

No widgets and no Qt: the figures and the command line use these off-screen.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, fields

import numpy as np
import pyvista as pv

from .palette import ERROR_CMAP
from .reconstruction import ERROR_FLOOR, propagation_polydata, seed_polydata
from .smoothing import NAN_COLOUR, colour_by_error

SEED_COLOUR = "#e41a1c"
OTHER_SEEDS_COLOUR = "#ff7f00"
VISITED_COLOUR = "#4a90c2"
NEWEST_COLOUR = "#ff7f00"
GHOST_COLOUR = "#d0d0d0"
EDGE_COLOUR = "#444444"
PROPAGATION_MODES = ("newest faces", "BFS depth")


@dataclass(frozen=True)
class Lines:
    """Line widths and point sizes in pixels (a renderer scales them to its panel)."""

    seed: float = 8.0
    other_seeds: float = 2.0
    seed_points: float = 14.0
    edges: float = 1.0

    def scaled(self, px: Callable[[float], float]) -> Lines:
        """Each size through ``px`` (a renderer's scale to its panel, e.g.
        :meth:`app.figures.render.OffscreenRenderer.px`)."""
        return Lines(*(px(getattr(self, f.name)) for f in fields(self)))


def add_propagation_step(
    pl: pv.Plotter,
    points: np.ndarray,
    faces: np.ndarray,
    visiting_order: np.ndarray,
    face_depth: np.ndarray,
    seed_edges: np.ndarray,
    step: int,
    mode: str = "newest faces",
    show_edges: bool = False,
    lines: Lines | None = None,
    depth_cmap: str = "plasma",
    other_seeds: bool = False,
) -> pv.PolyData:
    """The step view of eq. (3) after ``step`` faces; returns the propagation dataset.

    ``other_seeds``: also the seed edges of the other face-connected components (the tab's
    "All seed edges", off by default as there)."""
    lines = lines or Lines()
    faces = np.asarray(faces)
    ghost = pv.PolyData.from_regular_faces(np.asarray(points, dtype=np.float64), faces)
    pl.add_mesh(ghost, color=GHOST_COLOUR, opacity=0.2, show_scalar_bar=False, render=False)
    poly = propagation_polydata(points, faces, visiting_order, face_depth, step)
    common = {
        "show_edges": show_edges,
        "edge_color": EDGE_COLOUR,
        "line_width": lines.edges,
        "show_scalar_bar": False,
        "render": False,
    }
    if poly.n_cells:
        if mode == "BFS depth":
            top = max(int(np.max(face_depth, initial=0)), 1)
            pl.add_mesh(poly, scalars="depth", cmap=depth_cmap, clim=(0, top), **common)
        else:
            pl.add_mesh(
                poly, scalars="newest", cmap=[VISITED_COLOUR, NEWEST_COLOUR], clim=(0, 1), **common
            )
    seeds = np.asarray(seed_edges, dtype=np.int64).reshape(-1, 2)
    first, ends = seed_polydata(points, seeds[:1])
    others, _ = seed_polydata(points, seeds[1:])
    if other_seeds and others.n_cells:
        pl.add_mesh(others, color=OTHER_SEEDS_COLOUR, line_width=lines.other_seeds, render=False)
    if first.n_cells:
        _add_seed_edge(pl, first, ends, lines)
    return poly


def add_smoothed_surface(
    pl: pv.Plotter,
    poly: pv.PolyData,
    lut: pv.LookupTable,
    clim: tuple[float, float],
    mode: str = "vertex",
    show_edges: bool = False,
) -> pv.Actor:
    """A :func:`app.scene.smoothing.smoothing_polydata` coloured through the shared ``lut``."""
    actor = pl.add_mesh(
        poly,
        scalars="d_v",
        cmap=ERROR_CMAP,
        clim=clim,
        show_scalar_bar=False,
        show_edges=show_edges,
        edge_color="#555555",
        smooth_shading=False,
        nan_color=NAN_COLOUR,
        render=False,
    )
    colour_by_error([actor.mapper], lut, mode, clim)
    return actor


def noise_ring_values(d_v: np.ndarray, vertex_depth: np.ndarray, ring: int) -> np.ndarray:
    """log10 d_v of the vertices determined by BFS ring ``ring``; NaN for the later ones
    (and for vertices no ring determined). Zero errors (the seeds' own exact vertices)
    sit at :data:`app.scene.reconstruction.ERROR_FLOOR`."""
    depth = np.asarray(vertex_depth)
    with np.errstate(divide="ignore"):
        values = np.log10(np.maximum(np.asarray(d_v, dtype=np.float64), ERROR_FLOOR))
    return np.where((depth >= 0) & (depth <= ring), values, np.nan)


def noise_clim(d_v: np.ndarray, vertex_depth: np.ndarray) -> tuple[float, float]:
    """One log10 range for every ring (whole decades over the determined, non-zero errors)."""
    d_v = np.asarray(d_v, dtype=np.float64)
    ok = (np.asarray(vertex_depth) >= 0) & (d_v > 0) & np.isfinite(d_v)
    if not ok.any():
        return (np.log10(ERROR_FLOOR), 0.0)
    lo, hi = np.log10(d_v[ok].min()), np.log10(d_v[ok].max())
    lo, hi = float(np.floor(lo)), float(np.ceil(hi))
    return (lo, hi if hi > lo else lo + 1.0)


def add_noise_rings(
    pl: pv.Plotter,
    points: np.ndarray,
    faces: np.ndarray,
    d_v: np.ndarray,
    vertex_depth: np.ndarray,
    ring: int,
    clim: tuple[float, float],
    seed_edge: np.ndarray | None = None,
    show_edges: bool = False,
    lines: Lines | None = None,
    cmap: str = ERROR_CMAP,
) -> pv.PolyData:
    """The mesh coloured by log10 d_v up to BFS ring ``ring`` (grey beyond), locked ``clim``."""
    lines = lines or Lines()
    poly = pv.PolyData.from_regular_faces(np.asarray(points, dtype=np.float64), np.asarray(faces))
    poly.point_data["log10_d_v"] = noise_ring_values(d_v, vertex_depth, ring)
    pl.add_mesh(
        poly,
        scalars="log10_d_v",
        cmap=cmap,
        above_color="#ff00ff",
        clim=clim,
        nan_color=NAN_COLOUR,
        show_scalar_bar=False,
        show_edges=show_edges,
        edge_color=EDGE_COLOUR,
        line_width=lines.edges,
        render=False,
    )
    if seed_edge is not None:
        first, ends = seed_polydata(points, np.asarray(seed_edge).reshape(1, 2))
        _add_seed_edge(pl, first, ends, lines)
    return poly


def _add_seed_edge(pl, edge, ends, lines) -> None:
    """The seed edge (v, w) of eq. (4) and its two vertices, as the tabs draw them."""
    pl.add_mesh(edge, color=SEED_COLOUR, line_width=lines.seed, render=False)
    pl.add_mesh(
        ends,
        color=SEED_COLOUR,
        point_size=lines.seed_points,
        render_points_as_spheres=True,
        render=False,
    )
