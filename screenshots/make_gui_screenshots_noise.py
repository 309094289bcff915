"""Screenshots of the Noise tab (Sec. 4.3, Fig. 6) on the default cow mesh.

Run from the repository root under a virtual display:

    xvfb-run -a -s "-screen 0 1600x900x24" env PYTHONPATH=. python \
        screenshots/make_gui_screenshots_noise.py [--extra DIR]

Writes screenshots/gui-noise.png: the seeds v, w moved by the paper's e = 5e-6. With
``--extra DIR`` also DIR/gui-noise-dual-vertex.png (the front-most used dual vertex, picked
as a click would), DIR/gui-noise-unused.png (a dual vertex the propagation ignores) and
DIR/gui-noise-icosphere.png (a mesh with no odd–odd seed edge).
"""

from __future__ import annotations

import sys
from functools import partial
from pathlib import Path

import numpy as np
from _window import extra_dir, open_window, run_steps, scratch_dir, shot, show_panel

HERE = Path(__file__).resolve().parent
SETTLE_MS = 1500


def _faces(window, panel):
    """Two front-facing faces of the clean paper reconstruction: a used one visited early
    by the BFS (its error reaches much of the mesh) and an unused one (no error at all)."""
    from mesh_duality.core.reconstruction.methods import reconstruct

    mesh = window.document.mesh
    rec = reconstruct(window.document.dual, "paper")
    determining = np.zeros(mesh.n_faces, dtype=bool)
    determining[rec.determining_face[rec.determining_face >= 0]] = True
    v, w = rec.seed_edges[0]
    fans = np.zeros(mesh.n_faces, dtype=bool)
    fans[np.r_[mesh.vertex_faces.row(v), mesh.vertex_faces.row(w)]] = True
    to_eye = np.array(panel.view.plotter.camera.position) - mesh.face_barycenters
    facing = np.einsum("ij,ij->i", mesh.face_normals, to_eye) > 0
    distance = np.linalg.norm(to_eye, axis=1)
    early = facing & determining & ~fans
    order = np.lexsort((distance, np.where(early, rec.face_depth, np.iinfo(np.int64).max)))
    used = int(order[0])
    unused = int(np.argmin(np.where(facing & ~determining & ~fans, distance, np.inf)))
    return used, unused


def main(argv: list[str]) -> int:
    from mesh_duality.app.gui.panels.noise_panel import NoisePanel
    from mesh_duality.core.generators import icosphere
    from mesh_duality.core.io import write_mesh

    extra = extra_dir(argv)
    app, window = open_window()
    tmp = scratch_dir()
    panel = show_panel(window, NoisePanel)
    shoot = partial(shot, app, window)

    def seeds():
        panel.target.setCurrentIndex(panel.target.findData("seeds"))
        panel.epsilon.setValue(5e-6)
        panel.run()

    steps = [seeds, shoot(HERE / "gui-noise.png")]
    if extra is not None:
        faces = {}
        steps += [
            lambda: faces.update(zip(("used", "unused"), _faces(window, panel), strict=True)),
            lambda: panel.pick_face(faces["used"]),
            shoot(extra / "gui-noise-dual-vertex.png"),
            lambda: panel.pick_face(faces["unused"]),
            shoot(extra / "gui-noise-unused.png"),
            lambda: (write_mesh(tmp / "ico.ply", icosphere(2)), window.open_mesh(tmp / "ico.ply")),
            shoot(extra / "gui-noise-icosphere.png"),
        ]
    run_steps(app, window, steps, SETTLE_MS)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
