"""The paper's figures and tables, rendered off-screen: one recipe module per figure.

``mesh-duality figures`` (app/commands/figures.py) runs them through
:func:`app.figures.runner.run_figures`. Importing this package is cheap (no VTK): the
recipes are imported by name when a run needs them.
"""

from __future__ import annotations

FIGURES: dict[str, str] = {
    "fig1": "Triangle mesh and its dual graph",
    "fig2": "1-neighbourhood of a vertex v (Theorem 1)",
    "fig3": "Neighbourhoods of v and w used by eq. (4)",
    "fig4": "Dual mesh, Table 1 colours, reconstruction",
    "fig5": "Quadrilateral mesh: dual and how far reconstruction gets",
    "fig6": "Noise on the reconstruction (Sec. 4.3)",
    "fig7": "Dual Laplacian smoothing on the cow",
    "fig8": "Primal and dual topological masks",
    "fig9": "Dual smoothing with normal noise, larger genus-1 mesh (k = 20)",
    "fig10": "Dual smoothing with normal noise, largest genus-1 mesh (k = 10)",
    "table1": "Table 1: face colouring of the dual graph",
    "claims": "Every claim of PAPER-NOTES measured on the mesh",
}
"""Recipe names in the order they run, with a one-line title each."""

FIGURE_NAMES: tuple[str, ...] = tuple(FIGURES)


def recipe_module(name: str) -> str:
    """The module implementing figure ``name`` (``app.figures.fig4`` …)."""
    return f"mesh_duality.app.figures.{name}"
