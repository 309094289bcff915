"""Table 1: the colour classes of dual faces by their number of vertices k, with counts.

The classes are :mod:`core.table1`'s (PAPER-NOTES convention 5: k is the number of faces
at the primal vertex; "1 ≤ k < 2" means k = 1). Written as an image (swatches in the
paper palette), as Markdown and as CSV, with the class counts of the mesh.
"""

from __future__ import annotations

import numpy as np

from ...core.table1 import CLASS_NAMES, CLASS_RANGES, class_counts
from ..scene.palette import COLORBLIND_PALETTE, PAPER_PALETTE, hex_to_rgb
from . import compose

PRINT_SCALE = 2.2
"""The composed figure's table is drawn this much larger than its panel (626 px → 1,377 px,
above 300 dpi at 105 mm)."""

NAME = "table1"
TITLE = "Table 1"

PAPER_RANGES = {
    "yellow": "1 ≤ k < 2",
    "cyan": "2 ≤ k < 6",
    "blue": "k = 6",
    "red": "7 ≤ k < 10",
    "black": "k ≥ 10",
}
"""The k column as the paper prints it."""


def make(run) -> None:
    source = run.meshes.triangle(NAME)
    mesh = source.mesh
    k = mesh.vertex_valence
    counts = class_counts(k)
    total = sum(counts.values())
    fig = run.writer(NAME, source.info, {"palette": "paper"})
    header = ["Color", "k (paper)", "k (integers)", "dual faces", "share"]
    rows = [
        [
            name,
            PAPER_RANGES[name],
            CLASS_RANGES[name],
            f"{counts[name]:,}",
            f"{100.0 * counts[name] / total:.1f} %" if total else "–",
        ]
        for name in CLASS_NAMES
    ]
    swatches = [hex_to_rgb(PAPER_PALETTE[n]) for n in CLASS_NAMES]

    def drawn(scale: float):
        image = compose.table(header, rows, swatches, scale)
        return compose.pad_to(image, (image.width + round(24 * scale), image.height))

    fig.panel(
        "",
        "Table 1. Face coloring in the dual graph",
        drawn(run.scale),
        "Table 1 with swatches and the class counts of the mesh",
        # the composed table, printed 105 mm wide, drawn at 300 dpi or more
        compose_image=drawn(run.scale * PRINT_SCALE),
    )
    lines = [
        "| Color | k (paper) | k (integers) | dual faces | share | hex (paper) | hex (colour-blind safe) |",  # noqa: E501
        "| :--- | :--- | :--- | ---: | ---: | :--- | :--- |",
    ]
    for name, row in zip(CLASS_NAMES, rows, strict=True):
        lines.append(
            f"| {name} | {row[1]} | {row[2]} | {counts[name]} | {row[4]} | "
            f"`{PAPER_PALETTE[name]}` | `{COLORBLIND_PALETTE[name]}` |"
        )
    valences, per_k = np.unique(k[k > 0], return_counts=True)
    markdown = (
        "# Table 1. Face coloring in the dual graph\n\n"
        f"{source.info.sentence} The dual has one face per referenced vertex; its number of "
        "vertices k is the number of faces at that vertex (PAPER-NOTES convention 5).\n\n"
        + "\n".join(lines)
        + "\n\nValence histogram: "
        + ", ".join(f"k = {int(a)}: {int(b)}" for a, b in zip(valences, per_k, strict=True))
        + ".\n"
    )
    fig.markdown("table1", markdown, "Table 1 as Markdown with the class counts")
    fig.csv(
        "table1_counts",
        {
            "class": list(CLASS_NAMES),
            "k": [CLASS_RANGES[n] for n in CLASS_NAMES],
            "count": [counts[n] for n in CLASS_NAMES],
            "hex": [PAPER_PALETTE[n] for n in CLASS_NAMES],
        },
        "dual faces per Table 1 class on the mesh",
    )
    fig.csv(
        "table1_valences",
        {"k": valences, "vertices": per_k},
        "how many vertices have each valence k",
    )
    fig.notes["class_counts"] = counts
    caption = (
        "Face coloring in the dual graph: each dual face (one per primal vertex) is coloured by "
        'its number of vertices k. "1 ≤ k < 2" can only be k = 1 (a boundary vertex with one '
        "face); k < 3 occurs only on the boundary. Counts and shares are those of the mesh. "
        f"{source.info.sentence}"
    )
    fig.finish(caption, label="Table 1.")
