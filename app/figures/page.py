"""A composed figure laid out at the size it is printed: PNG at 300 dpi and PDF with vector text.

Every figure is made for a journal column (:data:`COLUMN_MM`, 85 mm) or the two-column page
width (:data:`PAGE_MM`, 178 mm), :data:`LAYOUTS`. Its panels sit on a grid of that width
(a panel may span columns, so no cell is left empty); each has its bold letter and a title in
:data:`TITLE_PT`-point type above it. Matplotlib plots are made at their printed size
(:func:`cell_inches`), so their fonts are printed at the points they are given; the PDF
draws them as vectors (text stays text, Type 42 fonts), the PNG rasterises them at the
page's dpi. Rendered 3D panels are raster images in both, at the pixels they were rendered
(their print resolution is reported, :attr:`PageInfo.panel_dpi`).

The caption goes to a text file beside the figure (``--captions file``, the default) or is
burned in below the panels (``--captions burn``, for slides).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import matplotlib
import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.backends.backend_mixed import MixedModeRenderer
from matplotlib.backends.backend_pdf import Op, PdfFile, RendererPdf
from matplotlib.figure import Figure
from PIL import Image

from ...core.io import atomic_write
from . import compose

MM_PER_INCH = 25.4
COLUMN_MM = 85.0
"""A journal's single column."""
PAGE_MM = 178.0
"""A journal's text width (two columns)."""
PRINT_DPI = 300
"""Pixels per inch of the composed PNG (× ``--scale``)."""
GAP_MM = 2.5
"""Between panels, horizontally and vertically."""
MARGIN_MM = 1.0
TITLE_PT = 8.0
CAPTION_PT = 8.0
LEGEND_PT = 7.5
"""Type of the legends and colour bars drawn under rendered panels."""
MIN_FONT_PT = 7.0
"""The smallest type a plot is given (readable at print size)."""
MAX_PLOT_FONT_PT = 8.0
CAPTION_MODES = ("file", "burn")
PDF_RC = {"pdf.fonttype": 42, "svg.fonttype": "path"}
"""TrueType (Type 42) fonts in the PDF: text stays text, as journals' preflight asks."""


@dataclass(frozen=True)
class Layout:
    """How a figure is printed: its width, its grid columns, panels spanning columns."""

    width_mm: float
    columns: int
    spans: dict[str, int] = field(default_factory=dict)

    @property
    def width_name(self) -> str:
        if self.width_mm <= COLUMN_MM:
            return "single column"
        return "two columns" if self.width_mm >= PAGE_MM else "between one and two columns"

    def cell_mm(self, span: int = 1) -> float:
        """Printed width of a panel spanning ``span`` grid columns."""
        one = (self.width_mm - 2 * MARGIN_MM - (self.columns - 1) * GAP_MM) / self.columns
        return one * span + (span - 1) * GAP_MM

    def as_dict(self) -> dict:
        return {
            "width_mm": self.width_mm,
            "width": self.width_name,
            "columns": self.columns,
            "spans": dict(self.spans),
        }


LAYOUTS: dict[str, Layout] = {
    "fig1": Layout(PAGE_MM, 2),
    "fig2": Layout(COLUMN_MM, 1),
    "fig3": Layout(PAGE_MM, 2),
    "fig4": Layout(PAGE_MM, 3),
    "fig5": Layout(PAGE_MM, 3),
    # (c) is three plots wide: it spans the row below (a) and (b), no empty quarter
    "fig6": Layout(PAGE_MM, 2, {"c": 2}),
    "fig7": Layout(PAGE_MM, 3),
    "fig8": Layout(PAGE_MM, 2),
    # 3 × 3 cells: (h), two sparsity plots side by side, spans two of them
    "fig9": Layout(PAGE_MM, 3, {"h": 2}),
    "fig10": Layout(PAGE_MM, 3, {"h": 2}),
    # its text is raster (16 px type in a 626 px table): 105 mm prints it at 7.5 pt
    "table1": Layout(105.0, 1),
}
"""The print layout of every composed figure."""


def layout_of(name: str) -> Layout:
    return LAYOUTS.get(name, Layout(PAGE_MM, 2))


def cell_inches(name: str, letter: str = "", span: int | None = None) -> float:
    """Printed width in inches of panel ``letter`` of figure ``name`` (a plot is made so wide)."""
    layout = layout_of(name)
    return layout.cell_mm(span or layout.spans.get(letter, 1)) / MM_PER_INCH


@dataclass
class Panel:
    letter: str
    title: str
    image: Image.Image
    """The raster (a rendered panel, or the plot at its own dpi)."""
    figure: Figure | None = None
    """A plot, drawn as vectors in the PDF and re-rasterised at the page's dpi in the PNG."""


@dataclass(frozen=True)
class PageInfo:
    """What the manifest says about a composed figure's print."""

    width_mm: float
    height_mm: float
    png_dpi: float
    panel_dpi: dict[str, float]
    """Print resolution of each raster panel (pixels over printed inches)."""
    caption: str


def _text_width_pt(text: str, size_pt: float, bold: bool = False) -> float:
    # DejaVu Sans at 10 × the size in pixels, so the measure is in tenths of a point
    return compose.font(size_pt * 10, bold=bold).getlength(text) / 10.0


def _wrap(text: str, size_pt: float, width_pt: float, indent_pt: float = 0.0) -> list[str]:
    """Words of ``text`` in lines of at most ``width_pt`` (the first ``indent_pt`` shorter):
    :func:`compose.wrap` with the font measured in tenths of a point (as
    :func:`_text_width_pt`)."""
    return compose.wrap(text, compose.font(size_pt * 10), width_pt * 10, indent_pt * 10)


def _line_in(size_pt: float) -> float:
    return size_pt * 1.22 / 72.0


def _labelled_text(
    page: Figure, x: float, y: float, label: str, text: str, size: float, width: float
) -> float:
    """``label`` in bold then ``text`` wrapped to ``width`` inches from (x, y) top-left, in
    inches from the page's top; returns the height used."""
    w_in, h_in = page.get_size_inches()
    lead_pt = _text_width_pt(label + " ", size, bold=True) if label else 0.0
    lines = _wrap(text, size, width * 72.0, lead_pt) if text else [""]
    step = _line_in(size)
    for i, line in enumerate(lines):
        top = 1.0 - (y + i * step) / h_in
        dx = 0.0
        if i == 0 and label:
            page.text(x / w_in, top, label, fontsize=size, weight="bold", va="top", ha="left")
            dx = lead_pt / 72.0
        if line:
            page.text((x + dx) / w_in, top, line, fontsize=size, va="top", ha="left")
    return step * len(lines)


def _rows(panels: Sequence[Panel], layout: Layout) -> list[list[tuple[Panel, int, int]]]:
    """Panels flowed into rows of ``layout.columns``: (panel, first column, span)."""
    rows: list[list[tuple[Panel, int, int]]] = [[]]
    used = 0
    for p in panels:
        span = min(layout.spans.get(p.letter, 1), layout.columns)
        if used + span > layout.columns:
            rows.append([])
            used = 0
        rows[-1].append((p, used, span))
        used += span
    return [r for r in rows if r]


def _content_height(p: Panel, width: float) -> float:
    if p.figure is not None:
        fw, fh = p.figure.get_size_inches()
        return fh * width / fw
    return width * p.image.height / p.image.width


class _Placed:
    def __init__(self, panel: Panel, x: float, y: float, w: float, h: float) -> None:
        self.panel, self.x, self.y, self.w, self.h = panel, x, y, w, h


def _page(
    panels: Sequence[Panel], layout: Layout, label: str, caption: str, burn: bool
) -> tuple[Figure, list[_Placed]]:
    """The page as a matplotlib figure of the printed size (titles, caption) and where each
    panel's content goes (inches from the top left)."""
    width = layout.width_mm / MM_PER_INCH
    margin, gap = MARGIN_MM / MM_PER_INCH, GAP_MM / MM_PER_INCH
    one = layout.cell_mm() / MM_PER_INCH
    rows = _rows(panels, layout)
    plan: list[tuple[float, list[tuple[Panel, float, float, int, float]]]] = []
    y = margin
    for row in rows:
        cells = []
        title_h = 0.0
        content_h = 0.0
        for p, col, span in row:
            w = layout.cell_mm(span) / MM_PER_INCH
            x = margin + col * (one + gap)
            head = f"({p.letter})" if p.letter else ""
            n_lines = len(_wrap(p.title, TITLE_PT, w * 72.0, _text_width_pt(head + " ", TITLE_PT)))
            title_h = max(title_h, _line_in(TITLE_PT) * n_lines if (p.title or head) else 0.0)
            content_h = max(content_h, _content_height(p, w))
            cells.append((p, x, w, span, title_h))
        plan.append((y, [(p, x, w, span, title_h) for p, x, w, span, _ in cells]))
        y += title_h + content_h + gap
    body_h = y - gap
    caption_lines = []
    if burn and caption:
        lead = _text_width_pt(label + " ", CAPTION_PT, bold=True)
        caption_lines = _wrap(caption, CAPTION_PT, (width - 2 * margin) * 72.0, lead)
    caption_h = (gap + _line_in(CAPTION_PT) * len(caption_lines)) if caption_lines else 0.0
    height = body_h + caption_h + margin
    page = Figure(figsize=(width, height), facecolor="white")
    placed: list[_Placed] = []
    for top, cells in plan:
        for p, x, w, _span, title_h in cells:
            head = f"({p.letter})" if p.letter else ""
            if p.title or head:
                _labelled_text(page, x, top, head, p.title, TITLE_PT, w)
            placed.append(_Placed(p, x, top + title_h, w, _content_height(p, w)))
    if caption_lines:
        _labelled_text(page, margin, body_h + gap, label, caption, CAPTION_PT, width - 2 * margin)
    return page, placed


def _axes_for(page: Figure, c: _Placed):
    w_in, h_in = page.get_size_inches()
    ax = page.add_axes((c.x / w_in, 1.0 - (c.y + c.h) / h_in, c.w / w_in, c.h / h_in))
    ax.set_axis_off()
    return ax


def _at_dpi(fig: Figure, dpi: float) -> Image.Image:
    """``fig`` (layout frozen) rasterised at ``dpi``."""
    from .base import figure_image

    old = fig.dpi
    fig.set_dpi(dpi)
    try:
        return figure_image(fig)
    finally:
        fig.set_dpi(old)


def render_png(
    panels: Sequence[Panel], layout: Layout, label: str, caption: str, burn: bool, dpi: float
) -> Image.Image:
    page, placed = _page(panels, layout, label, caption, burn)
    for c in placed:
        ax = _axes_for(page, c)
        if c.panel.figure is not None:
            fw = c.panel.figure.get_size_inches()[0]
            image = _at_dpi(c.panel.figure, dpi * c.w / fw)
        else:
            image = c.panel.image
        ax.imshow(np.asarray(image), aspect="auto", interpolation="antialiased")
    page.set_dpi(dpi)
    canvas = FigureCanvasAgg(page)
    canvas.draw()
    rgba = np.asarray(canvas.buffer_rgba())
    return Image.fromarray(rgba[..., :3].copy(), "RGB")


def write_pdf(
    path: Path, panels: Sequence[Panel], layout: Layout, label: str, caption: str, burn: bool
) -> None:
    """The page as a one-page PDF: titles, caption and plots as vectors, 3D panels embedded
    at the pixels they were rendered (``interpolation="none"``: not resampled)."""
    page, placed = _page(panels, layout, label, caption, burn)
    plots = []
    for c in placed:
        if c.panel.figure is None:
            ax = _axes_for(page, c)
            ax.imshow(np.asarray(c.panel.image), aspect="auto", interpolation="none")
        else:
            plots.append(c)
    width, height = page.get_size_inches()

    def write(tmp: Path) -> None:
        with matplotlib.rc_context(PDF_RC):
            file = PdfFile(str(tmp), metadata={"CreationDate": None, "Producer": None})
            try:
                file.newPage(width, height)
                _draw(file, page, width, height)
                for c in plots:
                    fig = c.panel.figure
                    assert fig is not None
                    fw, fh = fig.get_size_inches()
                    s = c.w / fw
                    # plots are drawn where their cell is, in their own coordinates
                    file.output(Op.gsave)
                    file.output(s, 0, 0, s, c.x * 72.0, (height - c.y - c.h) * 72.0)
                    file.output(Op.concat_matrix)
                    _draw(file, fig, fw, fh)
                    file.output(Op.grestore)
                file.finalize()
            finally:
                file.close()

    atomic_write(path, write)


def _draw(file: PdfFile, fig: Figure, width: float, height: float) -> None:
    """Draw ``fig`` into the PDF page being written (as ``FigureCanvasPdf.print_pdf`` does)."""
    old = fig.dpi
    fig.set_dpi(72)  # PDF points
    try:
        renderer = MixedModeRenderer(
            fig, width, height, PRINT_DPI, RendererPdf(file, PRINT_DPI, height * 72, width * 72)
        )
        fig.draw(renderer)
        renderer.finalize()
    finally:
        fig.set_dpi(old)


def panel_dpi(panels: Sequence[Panel], layout: Layout) -> dict[str, float]:
    """Print resolution of each raster panel: its pixels over its printed inches."""
    out = {}
    for p in panels:
        if p.figure is None:
            span = layout.spans.get(p.letter, 1)
            out[p.letter or "-"] = round(p.image.width / (layout.cell_mm(span) / MM_PER_INCH), 1)
    return out


def print_fonts(fig: Figure) -> float:
    """Bring every text of ``fig`` to [:data:`MIN_FONT_PT`, :data:`MAX_PLOT_FONT_PT`] points
    (the figure is made at its printed size); returns the smallest size."""
    from matplotlib.text import Text

    for ax in fig.axes:
        ax.tick_params(labelsize=MIN_FONT_PT)
    sizes = [MIN_FONT_PT] if fig.axes else []  # the tick labels
    for text in fig.findobj(Text):
        size = min(max(float(text.get_fontsize()), MIN_FONT_PT), MAX_PLOT_FONT_PT)
        text.set_fontsize(size)
        if text.get_text():
            sizes.append(size)
    return min(sizes, default=MIN_FONT_PT)
