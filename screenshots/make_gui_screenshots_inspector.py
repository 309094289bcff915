"""Screenshot of the Inspector tab (Figs. 2, 3, 8), from the real window.

Run from the repository root:

    PYTHONPATH=. xvfb-run -a -s "-screen 0 1600x900x24" python \
        screenshots/make_gui_screenshots_inspector.py

Writes ``screenshots/gui-inspector.png``: the cow, zoomed on an internal vertex of odd
valence k = 7 (the best-shaped such fan, so that the numbered barycenters are readable),
with the fan tinted by sign, the labels 1+ .. 7+, w = a_1 and the edge vw, the Theorem 1
readout, and the primal (N_VV) and dual (N_FF) masks of Fig. 8 below. Prints the readout.
"""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path

import numpy as np

os.environ.setdefault("QT_API", "pyside6")

from _window import open_window, show_panel
from PySide6.QtCore import QTimer

from mesh_duality.app.gui.panels.inspector_panel import InspectorPanel
from mesh_duality.core.mesh import TriMesh

OUT = Path(__file__).resolve().parent
SETTLE_MS = 2500
VALENCE = 7


def best_shaped_vertex(mesh: TriMesh, valence: int) -> int:
    """The internal vertex of the given valence whose fan has the largest smallest angle."""
    internal = mesh.internal_vertices
    candidates = internal[mesh.vertex_valence[internal] == valence]
    p = mesh.points[mesh.faces]
    edges = [p[:, 1] - p[:, 0], p[:, 2] - p[:, 1], p[:, 0] - p[:, 2]]
    angles = []
    for a, b in ((0, 2), (1, 0), (2, 1)):  # the angle at each corner
        u, w = edges[a], -edges[b]
        cos = np.sum(u * w, axis=1) / (np.linalg.norm(u, axis=1) * np.linalg.norm(w, axis=1))
        angles.append(np.arccos(np.clip(cos, -1, 1)))
    smallest = np.min(angles, axis=0)
    score = [smallest[mesh.vertex_faces.row(v)].min() for v in candidates]
    return int(candidates[int(np.argmax(score))])


def main() -> int:
    app, window = open_window()
    panel = show_panel(window, InspectorPanel)
    failures: list[str] = []

    def inspect() -> None:
        v = best_shaped_vertex(window.document.mesh, VALENCE)
        panel.select_vertex(v, zoom=True)
        QTimer.singleShot(SETTLE_MS, shoot)

    def shoot() -> None:
        window.grab().save(str(OUT / "gui-inspector.png"))
        text = re.sub(r"<[^>]+>", "", panel.readout.text().replace("<br>", "\n"))
        print(text)
        nb = panel.current
        if nb is None or not nb.odd or not nb.relative_residual < 1e-12:
            failures.append("the inspected vertex is not an odd vertex satisfying eq. (2)")
        window.close()
        app.quit()

    QTimer.singleShot(SETTLE_MS, inspect)
    app.exec()
    for failure in failures:
        print("FAILED:", failure, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
