"""Screenshots of teaching mode: a dragged vertex, and presentation mode.

Run from the repository root under a virtual X server:

    xvfb-run -a -s "-screen 0 1600x900x24" python screenshots/make_gui_screenshots_presentation.py

Writes screenshots/gui-vertex-drag.png (the Mesh & dual tab after dragging one vertex of the
cow: its incident barycenters and dual face follow) and screenshots/gui-presentation.png
(the same tab in presentation mode); the views of presentation mode at 2x scale go to
/tmp/gui-presentation-views-2x.png.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from _window import open_window
from PySide6.QtCore import QTimer

OUT = Path(__file__).resolve().parent


def main() -> None:
    app, window = open_window()
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    panel = window.panel(MeshPanel)
    panel.show_vertices.setChecked(True)

    def drag() -> None:
        editor = window.editor
        editor.set_enabled(True)
        widget = panel.primal.plotter.interactor
        w, h = widget.width(), widget.height()
        vertex = None
        for dx in range(0, w // 3, 8):
            vertex = editor.pick(*editor.widget_to_display(w * 0.45 + dx, h * 0.45))
            if vertex is not None:
                break
        assert vertex is not None, "no vertex under the view centre"
        x, y = editor.project(window.document.mesh.points[vertex])
        editor.begin_drag(vertex)
        for t in np.linspace(0.0, 1.0, 6):
            editor.drag_to_display(x + 70 * t, y + 50 * t)
        editor.end_drag()
        print(f"dragged vertex {vertex}: delta {window.history.undo_stack[-1].delta[0]}")
        window.grab().save(str(OUT / "gui-vertex-drag.png"))
        panel.show_vertices.setChecked(False)
        window.presentation.enter()
        QTimer.singleShot(1500, present)

    def present() -> None:
        window.grab().save(str(OUT / "gui-presentation.png"))
        window.screenshot(Path("/tmp/gui-presentation-views-2x.png"), scale=2)
        window.presentation.leave()
        window.document.modified = False
        window.close()
        app.quit()

    QTimer.singleShot(2500, drag)
    app.exec()


if __name__ == "__main__":
    main()
