"""Composing figures with PIL: panel letters, titles, captions, legends and tables.

Text is drawn with the DejaVu Sans fonts that matplotlib ships (the same on every machine,
so reference images compare), black on white, sized in points × ``scale``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import lru_cache
from pathlib import Path

import matplotlib
import numpy as np
from PIL import Image, ImageDraw, ImageFont

WHITE = (255, 255, 255)
BLACK = (0, 0, 0)
GREY = (110, 110, 110)
MARGIN = 16
"""Pixels (× scale) around and between panels."""


@lru_cache(maxsize=32)
def font(size: float, bold: bool = False) -> ImageFont.FreeTypeFont:
    """DejaVu Sans (bold) at ``size`` pixels, from matplotlib's data directory."""
    name = "DejaVuSans-Bold.ttf" if bold else "DejaVuSans.ttf"
    path = Path(matplotlib.get_data_path()) / "fonts" / "ttf" / name
    return ImageFont.truetype(str(path), max(6, round(size)))


def as_image(panel: np.ndarray | Image.Image) -> Image.Image:
    if isinstance(panel, Image.Image):
        return panel.convert("RGB")
    return Image.fromarray(np.asarray(panel, dtype=np.uint8)[..., :3], "RGB")


def wrap(
    text: str, face: ImageFont.FreeTypeFont, width: float, first_indent: float = 0.0
) -> list[str]:
    """Greedy word wrap of ``text`` (paragraphs separated by newlines) to ``width`` pixels,
    the first line ``first_indent`` pixels shorter (a label set before it)."""
    lines: list[str] = []
    for paragraph in text.split("\n"):
        words = paragraph.split(" ")
        current = ""
        for word in words:
            candidate = word if not current else f"{current} {word}"
            limit = width - (first_indent if not lines else 0.0)
            if current and face.getlength(candidate) > limit:
                lines.append(current)
                current = word
            else:
                current = candidate
        lines.append(current)
    return lines


def line_height(face: ImageFont.FreeTypeFont) -> int:
    ascent, descent = face.getmetrics()
    return math.ceil((ascent + descent) * 1.18)


def text_block(
    text: str,
    width: int,
    size: float,
    bold_prefix: str = "",
    colour: tuple[int, int, int] = BLACK,
) -> Image.Image:
    """``text`` wrapped to ``width`` pixels on white; ``bold_prefix`` starts it in bold."""
    regular, bold = font(size), font(size, bold=True)
    lead = bold.getlength(bold_prefix + " ") if bold_prefix else 0.0
    # the first line is shorter by the bold prefix: wrap it with that indent, then the rest
    first, _, remainder = text.partition("\n")
    head = wrap(first, regular, width - 2 - lead)[0] if first else ""
    rest = (first[len(head) :].lstrip(" ") + ("\n" + remainder if remainder else "")).strip()
    lines = [head, *(wrap(rest, regular, width - 2) if rest else [])]
    step = line_height(regular)
    image = Image.new("RGB", (width, step * len(lines) + 2), WHITE)
    draw = ImageDraw.Draw(image)
    y = 0
    for i, line in enumerate(lines):
        x = 0.0
        if i == 0 and bold_prefix:
            draw.text((0, y), bold_prefix, font=bold, fill=colour)
            x = lead
        draw.text((x, y), line, font=regular, fill=colour)
        y += step
    return image


def letter_panel(
    panel: np.ndarray | Image.Image,
    letter: str,
    title: str = "",
    scale: float = 1.0,
) -> Image.Image:
    """The panel with its letter "(a)" in bold and a one-line ``title`` above it."""
    body = as_image(panel)
    size = 15 * scale
    head = text_block(title, body.width, size, bold_prefix=f"({letter})" if letter else "")
    out = Image.new("RGB", (body.width, head.height + body.height), WHITE)
    out.paste(head, (0, 0))
    out.paste(body, (0, head.height))
    return out


def grid(
    panels: Sequence[Image.Image],
    columns: int,
    scale: float = 1.0,
) -> Image.Image:
    """Panels in rows of ``columns`` (each cell as large as its row/column's largest)."""
    gap = round(MARGIN * scale)
    columns = max(1, min(columns, len(panels)))
    rows = [list(panels[i : i + columns]) for i in range(0, len(panels), columns)]
    col_w = [max(row[c].width for row in rows if c < len(row)) for c in range(columns)]
    row_h = [max(p.height for p in row) for row in rows]
    width = sum(col_w) + gap * (columns - 1)
    height = sum(row_h) + gap * (len(rows) - 1)
    out = Image.new("RGB", (width, height), WHITE)
    y = 0
    for r, row in enumerate(rows):
        x = 0
        for c, p in enumerate(row):
            out.paste(p, (x + (col_w[c] - p.width) // 2, y))
            x += col_w[c] + gap
        y += row_h[r] + gap
    return out


def compose(
    panels: Sequence[tuple[str, str, np.ndarray | Image.Image]],
    caption: str,
    figure_label: str,
    columns: int,
    scale: float = 1.0,
) -> Image.Image:
    """A whole figure: lettered panels on a grid and the caption below, all on white.

    ``panels`` are ``(letter, title, image)``; ``figure_label`` starts the caption in bold
    ("Figure 4.").
    """
    lettered = [letter_panel(img, letter, title, scale) for letter, title, img in panels]
    body = grid(lettered, columns, scale)
    margin = round(MARGIN * scale)
    text = text_block(caption, body.width, 14 * scale, bold_prefix=figure_label)
    out = Image.new("RGB", (body.width + 2 * margin, body.height + text.height + 3 * margin), WHITE)
    out.paste(body, (margin, margin))
    out.paste(text, (margin, body.height + 2 * margin))
    return out


def beside(left: Image.Image, right: Image.Image, scale: float = 1.0) -> Image.Image:
    """``right`` to the right of ``left``, vertically centred."""
    gap = round(MARGIN * scale)
    height = max(left.height, right.height)
    out = Image.new("RGB", (left.width + gap + right.width, height), WHITE)
    out.paste(left, (0, (height - left.height) // 2))
    out.paste(right, (left.width + gap, (height - right.height) // 2))
    return out


def legend(
    entries: Sequence[tuple[str, tuple[int, int, int] | np.ndarray]],
    title: str = "",
    scale: float = 1.0,
    size: float = 15.0,
) -> Image.Image:
    """Colour swatches with black labels beside them (readable at any colour)."""
    regular, bold = font(size * scale), font(size * scale, bold=True)
    step = round(line_height(regular) * 1.25)
    swatch = round(step * 0.72)
    pad = round(8 * scale)
    widths = [regular.getlength(label) for label, _ in entries]
    title_h = line_height(bold) + pad if title else 0
    width = int(
        max([swatch + pad + w for w in widths] + [bold.getlength(title) if title else 0]) + 2 * pad
    )
    height = title_h + step * len(entries) + 2 * pad
    image = Image.new("RGB", (width, height), WHITE)
    draw = ImageDraw.Draw(image)
    if title:
        draw.text((pad, pad), title, font=bold, fill=BLACK)
    y = pad + title_h
    for label, colour in entries:
        rgb = tuple(int(c) for c in np.asarray(colour).ravel()[:3])
        top = y + (step - swatch) // 2
        draw.rectangle(
            [pad, top, pad + swatch, top + swatch],
            fill=rgb,
            outline=GREY,
            width=max(1, round(scale)),
        )
        text_y = y + (step - line_height(regular)) // 2 + round(2 * scale)
        draw.text((pad + swatch + pad, text_y), label, font=regular, fill=BLACK)
        y += step
    return image


def table(
    header: Sequence[str],
    rows: Sequence[Sequence[str]],
    swatches: Sequence[tuple[int, int, int] | np.ndarray] | None = None,
    scale: float = 1.0,
    size: float = 16.0,
) -> Image.Image:
    """A ruled table (header in bold); ``swatches`` fills the first column with colours."""
    regular, bold = font(size * scale), font(size * scale, bold=True)
    pad = round(10 * scale)
    step = line_height(regular) + pad
    cells = [list(header), *[list(r) for r in rows]]
    widths = [
        max((bold if i == 0 else regular).getlength(row[c]) for i, row in enumerate(cells))
        for c in range(len(header))
    ]
    swatch_w = round(54 * scale) if swatches is not None else 0
    col_w = [int(w + 2 * pad) for w in widths]
    width = swatch_w + sum(col_w) + 2
    height = step * len(cells) + 2
    image = Image.new("RGB", (width, height), WHITE)
    draw = ImageDraw.Draw(image)
    rule = max(1, round(scale))
    for i, row in enumerate(cells):
        y = i * step
        x = swatch_w
        if swatches is not None and i > 0:
            rgb = tuple(int(c) for c in np.asarray(swatches[i - 1]).ravel()[:3])
            draw.rectangle(
                [pad // 2, y + pad // 2, swatch_w - pad // 2, y + step - pad // 2],
                fill=rgb,
                outline=GREY,
                width=rule,
            )
        for c, text in enumerate(row):
            draw.text((x + pad, y + pad // 2), text, font=bold if i == 0 else regular, fill=BLACK)
            x += col_w[c]
        if i in (0, 1):
            draw.line(
                [0, y + (step if i == 0 else 0), width, y + (step if i == 0 else 0)],
                fill=BLACK,
                width=rule,
            )
    draw.line([0, 0, width, 0], fill=BLACK, width=rule * 2)
    draw.line([0, height - 1, width, height - 1], fill=BLACK, width=rule * 2)
    return image


def pad_to(image: Image.Image, size: tuple[int, int]) -> Image.Image:
    """``image`` centred on a white canvas of at least ``size``."""
    width, height = max(size[0], image.width), max(size[1], image.height)
    out = Image.new("RGB", (width, height), WHITE)
    out.paste(image, ((width - image.width) // 2, (height - image.height) // 2))
    return out


def colorbar(
    cmap: str,
    clim: tuple[float, float],
    title: str,
    height: int,
    scale: float = 1.0,
    ticks: Sequence[float] | None = None,
    tick_format: str = "{:g}",
) -> Image.Image:
    """A vertical colour bar for ``cmap`` over ``clim`` (black text), ``height`` pixels tall."""
    from matplotlib import colormaps

    regular, bold = font(14 * scale), font(14 * scale, bold=True)
    pad = round(8 * scale)
    bar_w = round(22 * scale)
    title_h = line_height(bold) + pad
    extra = 0
    bar_h = max(40, height - title_h - 2 * pad - extra - line_height(regular))
    lo, hi = float(clim[0]), float(clim[1])
    if ticks is None:
        ticks = np.linspace(lo, hi, 5)
    labels = [tick_format.format(t) for t in ticks]
    width = int(pad + bar_w + pad + max(regular.getlength(s) for s in labels) + pad)
    width = max(width, int(bold.getlength(title) + 2 * pad))
    image = Image.new("RGB", (width, height), WHITE)
    draw = ImageDraw.Draw(image)
    draw.text((pad, pad), title, font=bold, fill=BLACK)
    top = pad + title_h + extra + line_height(regular) // 2
    values = np.linspace(1.0, 0.0, bar_h)
    rgb = (colormaps[cmap](values)[:, :3] * 255).round().astype(np.uint8)
    strip = np.repeat(rgb[:, None, :], bar_w, axis=1)
    image.paste(Image.fromarray(strip, "RGB"), (pad, top))
    draw.rectangle([pad, top, pad + bar_w, top + bar_h], outline=GREY, width=max(1, round(scale)))
    span = hi - lo if hi > lo else 1.0
    for t, s in zip(ticks, labels, strict=True):
        y = top + (hi - t) / span * bar_h
        draw.line(
            [pad + bar_w, y, pad + bar_w + round(4 * scale), y],
            fill=BLACK,
            width=max(1, round(scale)),
        )
        draw.text(
            (pad + bar_w + pad, y - line_height(regular) // 2 + round(2 * scale)),
            s,
            font=regular,
            fill=BLACK,
        )
    return image


def below(top: Image.Image, bottom: Image.Image, gap: int = 0) -> Image.Image:
    """``bottom`` under ``top``, horizontally centred."""
    width = max(top.width, bottom.width)
    out = Image.new("RGB", (width, top.height + gap + bottom.height), WHITE)
    out.paste(top, ((width - top.width) // 2, 0))
    out.paste(bottom, ((width - bottom.width) // 2, top.height + gap))
    return out


def flow_legend(
    entries: Sequence[tuple[str, tuple[int, int, int] | np.ndarray]],
    title: str,
    width: int,
    size: float,
) -> Image.Image:
    """Swatches and labels in rows across ``width`` pixels (a legend under a panel); text of
    ``size`` pixels, the ``title`` in bold leading the first row."""
    regular, bold = font(size), font(size, bold=True)
    step = round(line_height(regular) * 1.15)
    swatch = round(size * 0.9)
    gap = round(size * 0.45)
    items: list[tuple[str, object, float]] = []
    if title:
        items.append((title, None, bold.getlength(title) + gap))
    items += [
        (label, colour, swatch + gap + regular.getlength(label) + 2 * gap)
        for label, colour in entries
    ]
    rows: list[list[tuple[str, object, float]]] = [[]]
    used = 0.0
    for item in items:
        if rows[-1] and used + item[2] > width:
            rows.append([])
            used = 0.0
        rows[-1].append(item)
        used += item[2]
    image = Image.new("RGB", (width, step * len(rows) + gap), WHITE)
    draw = ImageDraw.Draw(image)
    outline = max(1, round(size / 15))
    for r, row in enumerate(rows):
        x = (width - sum(w for _, _, w in row)) / 2
        y = r * step + gap // 2
        for label, colour, w in row:
            if colour is None:
                draw.text((x, y), label, font=bold, fill=BLACK)
            else:
                rgb = tuple(int(c) for c in np.asarray(colour).ravel()[:3])
                top = y + (line_height(regular) - swatch) // 2
                draw.rectangle(
                    [x, top, x + swatch, top + swatch], fill=rgb, outline=GREY, width=outline
                )
                draw.text((x + swatch + gap, y), label, font=regular, fill=BLACK)
            x += w
    return image


def colorbar_below(
    cmap: str,
    clim: tuple[float, float],
    title: str,
    width: int,
    size: float,
    ticks: Sequence[float] | None = None,
    tick_format: str = "{:g}",
) -> Image.Image:
    """A horizontal colour bar ``width`` pixels wide (a panel's, under it): the bold
    ``title`` on its left, tick labels of ``size`` pixels under it."""
    from matplotlib import colormaps

    regular, bold = font(size), font(size, bold=True)
    pad = round(size * 0.5)
    lo, hi = float(clim[0]), float(clim[1])
    ticks = np.linspace(lo, hi, 5) if ticks is None else ticks
    labels = [tick_format.format(t) for t in ticks]
    title_w = int(bold.getlength(title)) + 2 * pad if title else 0
    half = int(max(regular.getlength(s) for s in labels) / 2) + pad
    left = title_w + half
    bar_w = max(40, width - left - half)
    bar_h = round(size * 0.8)
    height = bar_h + pad + line_height(regular) + pad
    image = Image.new("RGB", (width, height), WHITE)
    draw = ImageDraw.Draw(image)
    if title:
        draw.text((pad, max(0, (bar_h - line_height(bold)) // 2)), title, font=bold, fill=BLACK)
    values = np.linspace(0.0, 1.0, bar_w)
    rgb = (colormaps[cmap](values)[:, :3] * 255).round().astype(np.uint8)
    image.paste(Image.fromarray(np.repeat(rgb[None, :, :], bar_h, axis=0), "RGB"), (left, 0))
    rule = max(1, round(size / 15))
    draw.rectangle([left, 0, left + bar_w, bar_h], outline=GREY, width=rule)
    span = hi - lo if hi > lo else 1.0
    for t, s in zip(ticks, labels, strict=True):
        x = left + (t - lo) / span * bar_w
        draw.line([x, bar_h, x, bar_h + pad // 2], fill=BLACK, width=rule)
        draw.text((x - regular.getlength(s) / 2, bar_h + pad // 2), s, font=regular, fill=BLACK)
    return image
