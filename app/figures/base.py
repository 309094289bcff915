"""What every figure recipe shares: the run settings, the mesh facts and the file writer.

A recipe is a module of :mod:`app.figures` with ``NAME``, ``TITLE``, ``make(run)``. It asks
``run`` for its mesh (:meth:`Run.mesh_for`), computes with :mod:`core`, renders panels with
``run.renderer`` (or matplotlib), and writes everything through a :class:`FigureWriter`:

* one PNG per panel under ``OUT/<name>/`` (``fig4a.png`` …), plots also as SVG;
* the plotted or measured numbers as CSV (full float precision, ``repr``);
* the composed figure ``OUT/<name>.png``: lettered panels and the caption, which states the
  mesh, its counts and every parameter.

Each file is recorded with its figure, kind, panel, the mesh and the parameters, and
:mod:`app.figures.runner` writes them all to ``manifest.json``.
"""

from __future__ import annotations

import io
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import matplotlib
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from PIL import Image

from ...core.errors import counted
from ...core.io import atomic_write
from ...core.mesh import TriMesh
from ..csv_columns import write_columns_csv as write_csv
from . import compose

SVG_SALT = "mesh-duality"
"""Fixed salt for matplotlib's SVG ids, so the same run writes the same SVG bytes."""


def thousands(n: int) -> str:
    return f"{int(n):,}"


@dataclass(frozen=True)
class MeshInfo:
    """The mesh a figure is drawn on: where it came from and its counts."""

    name: str
    """File name of the source (e.g. ``cow.off``)."""
    path: str
    derivation: str
    """How the figure's mesh was made from the file ("" when used as read)."""
    n_vertices: int
    n_faces: int
    n_edges: int
    genus: int | None
    boundary_loops: int | None
    face_sizes: str = "triangles"

    @classmethod
    def of(cls, mesh: TriMesh, name: str, path: str, derivation: str = "") -> MeshInfo:
        return cls(
            name=name,
            path=path,
            derivation=derivation,
            n_vertices=mesh.n_vertices,
            n_faces=mesh.n_faces,
            n_edges=mesh.n_edges,
            genus=mesh.genus,
            boundary_loops=mesh.n_boundary_loops,
        )

    @property
    def label(self) -> str:
        """``cow.off`` or ``knot1.off subdivided once``."""
        return f"{self.name} {self.derivation}".strip()

    @property
    def counts(self) -> str:
        """ "2,904 vertices, 5,804 faces, 8,706 edges, genus 0, closed"."""
        parts = [
            f"{thousands(self.n_vertices)} vertices",
            f"{thousands(self.n_faces)} {'faces' if self.face_sizes == 'triangles' else 'faces (' + self.face_sizes + ')'}",  # noqa: E501
            f"{thousands(self.n_edges)} edges",
        ]
        if self.genus is not None:
            parts.append(f"genus {self.genus}")
        if self.boundary_loops is not None:
            parts.append(
                "closed"
                if self.boundary_loops == 0
                else counted(self.boundary_loops, "boundary loops")
            )
        return ", ".join(parts)

    @property
    def sentence(self) -> str:
        """ "Mesh: cow.off (2,904 vertices, …)."."""
        return f"Mesh: {self.label} ({self.counts})."

    def as_dict(self) -> dict[str, Any]:
        """Every field by name, in the order declared (the manifest's ``mesh`` entry)."""
        return asdict(self)


@dataclass(frozen=True)
class FileRecord:
    path: str
    """Relative to the output directory, with forward slashes."""
    figure: str
    kind: str
    """``figure`` (composed), ``panel``, ``plot-svg``, ``csv``, ``markdown``."""
    panel: str
    description: str


@dataclass
class FigureWriter:
    """Writes one figure's files and remembers them (see the module docstring)."""

    name: str
    out: Path
    scale: float
    mesh: MeshInfo | None = None
    parameters: dict[str, Any] = field(default_factory=dict)
    records: list[FileRecord] = field(default_factory=list)
    panels: list[tuple[str, str, Image.Image]] = field(default_factory=list)
    caption: str = ""
    started: float = field(default_factory=time.perf_counter)
    seconds: float = 0.0
    notes: dict[str, Any] = field(default_factory=dict)
    """Measured numbers for the manifest (what the caption quotes)."""

    @property
    def folder(self) -> Path:
        folder = self.out / self.name
        folder.mkdir(parents=True, exist_ok=True)
        return folder

    def _record(self, path: Path, kind: str, panel: str, description: str) -> None:
        rel = path.relative_to(self.out).as_posix()
        self.records.append(FileRecord(rel, self.name, kind, panel, description))

    # ------------------------------------------------------------------ panels
    def panel(
        self,
        letter: str,
        title: str,
        image: np.ndarray | Image.Image,
        description: str = "",
        compose_image: Image.Image | None = None,
    ) -> Path:
        """Save a rendered panel as ``<name><letter>.png`` and keep it for the composition.

        ``compose_image`` replaces the saved image in the composed figure (e.g. the render
        with its legend beside it).
        """
        img = compose.as_image(image)
        path = self.folder / f"{self.name}{letter}.png"
        atomic_write(path, lambda tmp: img.save(tmp, optimize=False, compress_level=6))
        self._record(path, "panel", letter, description or title)
        self.panels.append((letter, title, compose_image if compose_image is not None else img))
        return path

    def plot(self, letter: str, title: str, fig: Figure, description: str = "") -> Path:
        """Save a matplotlib figure as PNG (for the composition) and SVG; return the PNG path.

        The PNG is drawn first; its constrained layout is then frozen so the SVG is drawn
        with the same positions without laying the figure out again.
        """
        image = figure_image(fig)
        fig.set_layout_engine("none")
        with matplotlib.rc_context({"svg.hashsalt": SVG_SALT}):
            svg = self.folder / f"{self.name}{letter}.svg"
            atomic_write(svg, lambda tmp: fig.savefig(tmp, format="svg", metadata={"Date": None}))
        self._record(svg, "plot-svg", letter, description or title)
        return self.panel(letter, title, image, description)

    def extra_image(self, stem: str, image: Image.Image, description: str) -> Path:
        """An image that is part of the figure's files but not a panel of it."""
        path = self.folder / f"{stem}.png"
        atomic_write(path, lambda tmp: image.save(tmp, compress_level=6))
        self._record(path, "image", "", description)
        return path

    # ------------------------------------------------------------------ data
    def csv(
        self,
        stem: str,
        columns: Mapping[str, Sequence[Any] | np.ndarray],
        description: str,
        panel: str = "",
    ) -> Path:
        """Columns (possibly of different lengths) as CSV; floats with full precision."""
        path = self.folder / f"{stem}.csv"
        write_csv(path, columns)
        self._record(path, "csv", panel, description)
        return path

    def markdown(self, stem: str, text: str, description: str, folder: bool = True) -> Path:
        path = (self.folder if folder else self.out) / f"{stem}.md"
        atomic_write(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))
        self._record(path, "markdown", "", description)
        return path

    # ------------------------------------------------------------------ composition
    def finish(self, caption: str, columns: int, label: str | None = None) -> Path:
        """Compose the panels with ``caption`` into ``OUT/<name>.png``."""
        self.caption = caption
        figure_label = label if label is not None else f"Figure {self.name[3:]}."
        image = compose.compose(self.panels, caption, figure_label, columns, self.scale)
        path = self.out / f"{self.name}.png"
        atomic_write(path, lambda tmp: image.save(tmp, compress_level=6))
        self._record(path, "figure", "", f"{figure_label} composed: panels and caption")
        self.done()
        return path

    def done(self) -> None:
        """Stop the clock (figures without a composed image call this themselves)."""
        self.seconds = time.perf_counter() - self.started


def figure_image(fig: Figure) -> Image.Image:
    """Render a matplotlib figure (Agg, at its own dpi) to an RGB image."""
    canvas = FigureCanvasAgg(fig)
    buffer = io.BytesIO()
    canvas.print_png(buffer)
    buffer.seek(0)
    return Image.open(buffer).convert("RGB")


PLOT_WIDTH_INCHES = 8.0
"""Plots are laid out on an 8-inch-wide page and rasterised at the panel's pixel width, so a
small ``--size`` shrinks them instead of collapsing their layout."""


def plot_dpi(size: tuple[int, int], scale: float) -> float:
    return size[0] * scale / PLOT_WIDTH_INCHES


def plot_figure(size: tuple[int, int], scale: float, height_ratio: float = 1.0) -> Figure:
    """An empty matplotlib figure of ``size`` × ``scale`` pixels (height × ``height_ratio``)."""
    inches = (PLOT_WIDTH_INCHES, PLOT_WIDTH_INCHES * size[1] / size[0] * height_ratio)
    return Figure(figsize=inches, dpi=plot_dpi(size, scale), layout="constrained")


ProgressCallback = Callable[[str], None]
"""Called by recipes with a short status ("rendering (c)") while a figure is made."""
