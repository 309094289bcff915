"""Screenshots of the main window: the Mesh & dual tab with its side panels, and a camera
drag over a large mesh drawn as its decimated proxy.

Run from the repository root under a virtual display:

    xvfb-run -a -s "-screen 0 1600x900x24" env PYTHONPATH=. python \
        screenshots/make_gui_screenshots_main.py

Writes screenshots/gui-mesh.png (the cow, its dual by Table 1 with the dual graph over the
primal, the Mesh information and Messages panels open), screenshots/gui-large-drag.png
(camel ×4³, 1,250,304 faces, opened in the background, caught in the middle of a rotation:
proxies without edges or overlays) and screenshots/gui-large-rest.png (the same view once
the mouse rests: full detail).
"""

from __future__ import annotations

import sys
from pathlib import Path

from _window import open_window, scratch_dir

HERE = Path(__file__).resolve().parent


def main(argv: list[str]) -> int:
    import time

    from mesh_duality.app.assets import asset_path
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel
    from mesh_duality.app.loading import load_mesh
    from mesh_duality.core.generators import subdivide
    from mesh_duality.core.io import write_mesh

    app, window = open_window()
    tmp = scratch_dir()
    panel = window.panel(MeshPanel)
    panel.overlay.setChecked(True)
    window.info_dock.show()
    window.log_dock.show()

    def settle(seconds: float = 1.0) -> None:
        window.runner.wait(600000)
        end = time.perf_counter() + seconds
        while time.perf_counter() < end:
            app.processEvents()
            time.sleep(0.01)

    def shoot(name: str) -> None:
        window.cameras.render_all()
        for _ in range(5):  # let Qt compose the freshly rendered frames before grabbing
            app.processEvents()
            time.sleep(0.1)
        window.grab().save(str(HERE / name))
        print(f"wrote {HERE / name}")

    settle()
    shoot("gui-mesh.png")

    mesh = load_mesh(asset_path("camel.off"))
    for _ in range(3):
        mesh = subdivide(mesh)
    path = tmp / "camel-x64.npz"
    write_mesh(path, mesh)
    panel.overlay.setChecked(False)
    window.open_mesh(path)  # 30 MB: read in the worker thread
    while window.document.mesh.n_faces != mesh.n_faces:
        settle(0.2)
    settle()
    view = panel.primal
    iren = view.plotter.iren.interactor
    x, y = (s // 2 for s in view.plotter.render_window.GetSize())
    iren.SetEventInformation(x, y, 0, 0, "\0", 0)
    iren.InvokeEvent("LeftButtonPressEvent")
    for i in range(1, 6):
        iren.SetEventInformation(x + 12 * i, y + 2 * i, 0, 0, "\0", 0)
        iren.InvokeEvent("MouseMoveEvent")
    shoot("gui-large-drag.png")  # still dragging: the proxies are on screen
    iren.InvokeEvent("LeftButtonReleaseEvent")
    settle(1.0)
    shoot("gui-large-rest.png")

    window.document.modified = False
    window.confirm_discard = lambda: True
    window.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
