"""Colours: the paper's Table 1 palette, a colour-blind-safe alternative, error colour maps."""

from __future__ import annotations

import numpy as np

from ...core.table1 import CLASS_NAMES, CLASS_RANGES

PAPER_PALETTE: dict[str, str] = {
    "yellow": "#ffff00",
    "cyan": "#00ffff",
    "blue": "#0000ff",
    "red": "#ff0000",
    "black": "#000000",
}
"""Table 1 as printed: class name = colour."""

COLORBLIND_PALETTE: dict[str, str] = {
    "yellow": "#f0e442",
    "cyan": "#56b4e9",
    "blue": "#0072b2",
    "red": "#d55e00",
    "black": "#000000",
}
"""Okabe–Ito colours for the same classes (distinguishable with every common colour blindness)."""

PALETTES = {"paper": PAPER_PALETTE, "colour-blind safe": COLORBLIND_PALETTE}

ERROR_CMAP = "viridis"
"""Perceptually uniform map for per-vertex and per-face errors."""

OUTLINE_ON_DARK = "#bbbbbb"
"""Dual-face outline colour that keeps black faces visible on a dark background."""


def hex_to_rgb(colour: str) -> np.ndarray:
    colour = colour.lstrip("#")
    return np.array([int(colour[i : i + 2], 16) for i in (0, 2, 4)], dtype=np.uint8)


def class_rgb(classes: np.ndarray, palette: dict[str, str] = PAPER_PALETTE) -> np.ndarray:
    """(n, 3) uint8 colours for Table 1 class indices (grey for ``-1``)."""
    rows = [hex_to_rgb(palette[name]) for name in CLASS_NAMES] + [[128, 128, 128]]
    table = np.array(rows, dtype=np.uint8)
    return table[np.where(classes >= 0, classes, len(CLASS_NAMES))]


def legend_html(counts: dict[str, int], palette: dict[str, str] = PAPER_PALETTE) -> str:
    """A one-line HTML legend (swatch, class, k range, count) for Qt labels."""
    cells = [
        f'<span style="background:{palette[name]};border:1px solid #888">&nbsp;&nbsp;&nbsp;'
        f"</span>&nbsp;{name} ({CLASS_RANGES[name]}): <b>{counts.get(name, 0)}</b>"
        for name in CLASS_NAMES
    ]
    return "&nbsp;&nbsp;&nbsp;".join(cells)
