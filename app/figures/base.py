"""What every figure recipe shares: the run settings, the mesh facts and the file writer.

A recipe is a module of :mod:`app.figures` with ``NAME``, ``TITLE``, ``make(run)``. It asks
``run`` for its mesh (:meth:`Run.mesh_for`), computes with :mod:`core`, renders panels with
``run.renderer`` (or matplotlib), and writes everything through a :class:`FigureWriter`:

* one PNG per panel under ``OUT/<name>/`` (``fig4a.png`` …), plots also as SVG and PDF;
* the plotted or measured numbers as CSV (full float precision, ``repr``);
* the composed figure ``OUT/<name>.png`` (300 dpi at its printed width) and ``OUT/<name>.pdf``
  (vector plots and text), laid out by :mod:`app.figures.page` for an 85 or 178 mm width;
* the caption, which states the mesh, its counts and every parameter, in
  ``OUT/<name>.caption.txt`` (or burned in below the panels: ``captions="burn"``).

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
from . import compose, page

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
    """``figure`` (composed PNG), ``figure-pdf``, ``caption``, ``panel``, ``plot-svg``,
    ``plot-pdf``, ``csv``, ``markdown``."""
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
    captions: str = "file"
    """``file``: the caption in ``<name>.caption.txt``; ``burn``: also below the panels."""
    panels: list[page.Panel] = field(default_factory=list)
    caption: str = ""
    label: str = ""
    print_info: dict[str, Any] = field(default_factory=dict)
    """The composed figure's print: layout, width, dpi, smallest plot font (the manifest's)."""
    smallest_font_pt: float | None = None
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
    def text_px(self, letter: str, image_width: int, points: float = page.LEGEND_PT) -> float:
        """Pixels of ``points``-point type in panel ``letter``'s image, ``image_width``
        pixels wide, once printed at its cell's width (legends and colour bars use it)."""
        return points * image_width / (page.cell_inches(self.name, letter) * 72.0)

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
        shown = compose_image if compose_image is not None else img
        self.panels.append(page.Panel(letter, title, shown))
        return path

    def plot(self, letter: str, title: str, fig: Figure, description: str = "") -> Path:
        """Save a matplotlib figure as PNG (for the composition), SVG and PDF; return the PNG.

        ``fig`` is made at its printed size (:func:`plot_figure`): its type is brought to
        7–8 pt (:func:`app.figures.page.print_fonts`). The PNG is drawn first; its
        constrained layout is then frozen so the SVG, the PDF and the composed figure draw
        the same positions without laying the figure out again.
        """
        smallest = page.print_fonts(fig)
        self.smallest_font_pt = min(smallest, self.smallest_font_pt or smallest)
        image = figure_image(fig)
        fig.set_layout_engine("none")
        with matplotlib.rc_context({"svg.hashsalt": SVG_SALT, **page.PDF_RC}):
            svg = self.folder / f"{self.name}{letter}.svg"
            atomic_write(svg, lambda tmp: fig.savefig(tmp, format="svg", metadata={"Date": None}))
            pdf = self.folder / f"{self.name}{letter}.pdf"
            atomic_write(
                pdf,
                lambda tmp: fig.savefig(
                    tmp, format="pdf", metadata={"CreationDate": None, "Producer": None}
                ),
            )
        self._record(svg, "plot-svg", letter, description or title)
        self._record(pdf, "plot-pdf", letter, description or title)
        path = self.panel(letter, title, image, description)
        self.panels[-1].figure = fig
        return path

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
    def finish(self, caption: str, label: str | None = None) -> Path:
        """Compose the panels into ``OUT/<name>.png`` and ``.pdf``; the caption into
        ``OUT/<name>.caption.txt`` (and below the panels when ``captions == "burn"``)."""
        self.caption = caption
        self.label = label if label is not None else f"Figure {self.name[3:]}."
        layout = page.layout_of(self.name)
        burn = self.captions == "burn"
        dpi = page.PRINT_DPI * self.scale
        image = page.render_png(self.panels, layout, self.label, caption, burn, dpi)
        path = self.out / f"{self.name}.png"
        atomic_write(path, lambda tmp: image.save(tmp, compress_level=6, dpi=(dpi, dpi)))
        what = "panels and caption" if burn else "panels (caption in the .caption.txt)"
        self._record(path, "figure", "", f"{self.label} composed: {what}")
        pdf = self.out / f"{self.name}.pdf"
        page.write_pdf(pdf, self.panels, layout, self.label, caption, burn)
        self._record(pdf, "figure-pdf", "", f"{self.label} composed, vector plots and text")
        text = self.out / f"{self.name}.caption.txt"
        atomic_write(text, lambda tmp: tmp.write_text(caption_text(self), encoding="utf-8"))
        self._record(text, "caption", "", f"{self.label} caption")
        self.print_info = {
            **layout.as_dict(),
            "height_mm": round(image.height / dpi * page.MM_PER_INCH, 1),
            "png_pixels": [image.width, image.height],
            "png_dpi": dpi,
            "panel_dpi": page.panel_dpi(self.panels, layout),
            "smallest_plot_font_pt": self.smallest_font_pt,
            "title_font_pt": page.TITLE_PT,
            "captions": self.captions,
        }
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


def caption_text(writer: FigureWriter) -> str:
    """The caption file's text: the figure's label and its caption on one line."""
    return f"{writer.label} {writer.caption}\n"


def plot_geometry(
    run, name: str, letter: str, height_ratio: float = 1.0, height_inches: float | None = None
) -> tuple[tuple[float, float], float]:
    """(figsize, dpi) of plot ``letter`` of figure ``name``: as wide as it is printed
    (:func:`app.figures.page.cell_inches`), ``height_ratio`` × the panel's aspect tall (or
    ``height_inches``), rasterised at the panel's pixels (× its span) for its own PNG."""
    width = page.cell_inches(name, letter)
    span = page.layout_of(name).spans.get(letter, 1)
    size = run.settings.size
    height = height_inches if height_inches is not None else width * size[1] / size[0]
    inches = (width, height * (height_ratio if height_inches is None else 1.0))
    return inches, span * size[0] * run.scale / width


def plot_figure(
    run, name: str, letter: str, height_ratio: float = 1.0, height_inches: float | None = None
) -> Figure:
    """An empty matplotlib figure for plot ``letter`` of ``name`` (:func:`plot_geometry`)."""
    inches, dpi = plot_geometry(run, name, letter, height_ratio, height_inches)
    return Figure(figsize=inches, dpi=dpi, layout="constrained")


ProgressCallback = Callable[[str], None]
"""Called by recipes with a short status ("rendering (c)") while a figure is made."""
