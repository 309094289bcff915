"""Screenshots of the Smoothing tab (Sec. 5, eq. 8; Figs. 7, 9, 10).

Run from the repository root under a virtual display:

    xvfb-run -a -s "-screen 0 1600x900x24" env PYTHONPATH=. python \
        screenshots/make_gui_screenshots_smoothing.py [--extra DIR]

Writes screenshots/gui-smoothing.png: the default cow with normal error σ = 0.3 (mean edge
lengths, seed 0) and the paper's λ = 0.6, μ = −0.5640, k = 10 (the broken-rule warning
shows), coloured by the vertex error d_v. With ``--extra DIR`` also
DIR/gui-smoothing-taubin-normals.png (Taubin preset, k = 30, coloured by the normal error
d_n) and DIR/gui-smoothing-boundary.png (mannequin-devil, an open mesh, boundary fixed).
"""

from __future__ import annotations

import sys
from pathlib import Path

from _window import extra_dir, open_window, run_steps, shot, show_panel

HERE = Path(__file__).resolve().parent
SETTLE_MS = 2500


def main(argv: list[str]) -> int:
    from mesh_duality.app.assets import asset_path
    from mesh_duality.app.gui.panels.smoothing_panel import SmoothingPanel

    extra = extra_dir(argv)
    app, window = open_window()
    panel = show_panel(window, SmoothingPanel)

    def shoot(path: Path):
        return shot(
            app, window, path, lambda: f" (error: {panel.last_error})" if panel.last_error else ""
        )

    def paper_defaults():
        panel.noise.setCurrentIndex(panel.noise.findData("normal"))
        panel.sigma.set_value(0.3)
        panel.seed.setValue(0)
        panel.colour.setCurrentIndex(panel.colour.findData("vertex"))
        panel.paper_preset()

    steps = [paper_defaults, shoot(HERE / "gui-smoothing.png")]
    if extra is not None:

        def taubin_normals():
            panel.colour.setCurrentIndex(panel.colour.findData("normal"))
            panel.set_parameters(0.6307, -0.6732, 30)

        def boundary():
            window.open_mesh(asset_path("mannequin-devil.off"))
            panel.colour.setCurrentIndex(panel.colour.findData("vertex"))
            panel.paper_preset()
            panel.fix_boundary.setChecked(True)

        steps += [
            taubin_normals,
            shoot(extra / "gui-smoothing-taubin-normals.png"),
            boundary,
            shoot(extra / "gui-smoothing-boundary.png"),
        ]

    run_steps(app, window, steps, SETTLE_MS)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
