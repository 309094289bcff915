"""Screenshots of the Reconstruction tab (Sec. 4.2, Fig. 4c), from the real window.

Run from the repository root:

    PYTHONPATH=. xvfb-run -a -s "-screen 0 1600x900x24" python \
        screenshots/make_gui_screenshots_reconstruction.py

Writes ``screenshots/gui-reconstruction.png`` (the cow, method auto, the propagation
replay stopped half-way) and ``screenshots/gui-reconstruction-kernel.png`` (a regular torus
whose N_FV has a kernel of dimension 2: the left view is a different mesh with the same
dual as the input on the right). Prints the reconstruction times measured in the GUI.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

os.environ.setdefault("QT_API", "pyside6")

from _window import open_window, scratch_dir, show_panel
from PySide6.QtCore import QTimer

from mesh_duality.app.gui.panels.reconstruction_panel import ReconstructionPanel
from mesh_duality.core import generators
from mesh_duality.core.io import write_mesh
from mesh_duality.core.reconstruction.methods import METHODS

OUT = Path(__file__).resolve().parent
SETTLE_MS = 2500


def main() -> int:
    app, window = open_window(open_default=False)
    work = scratch_dir()
    panel = show_panel(window, ReconstructionPanel)

    def settle() -> None:
        """Let background jobs deliver their results to the GUI thread."""
        deadline = time.perf_counter() + 30
        while (window._running or panel.result is None) and time.perf_counter() < deadline:
            window.runner.wait(100)
            app.processEvents()

    def timed_run(method: str) -> float:
        panel.method.blockSignals(True)
        panel.method.setCurrentIndex(METHODS.index(method))
        panel.method.blockSignals(False)
        panel.result = None
        start = time.perf_counter()
        panel.run()
        settle()
        return time.perf_counter() - start

    def cow() -> None:
        assert window.open_default()
        settle()
        for method in ("paper", "stable", "least-squares", "auto"):
            wall = timed_run(method)
            print(
                f"cow {method:>13}: {panel.result.seconds * 1000:6.1f} ms in the worker, "
                f"{wall * 1000:6.1f} ms from click to shown"
            )
        window.view_preset("+Z")  # the cow's side (its up axis is y)
        panel.colour_by.setCurrentText("newest faces")
        panel.step_slider.setValue(panel.step_slider.maximum() // 2)
        QTimer.singleShot(SETTLE_MS, shoot_cow)

    def shoot_cow() -> None:
        window.grab().save(str(OUT / "gui-reconstruction.png"))
        print(panel.verdict.text())
        print(panel.stats.text())
        torus = work / "torus-24x12.off"
        write_mesh(torus, generators.uv_torus(24, 12))
        assert window.open_mesh(torus)
        settle()
        window.view_preset("iso")
        panel.snap_kernel.click()  # the input mesh, then move off it along the kernel
        panel.axis.setCurrentText("z")
        slider = panel.kernel_sliders[0]
        slider.setValue(min(slider.maximum(), slider.value() + 250))
        QTimer.singleShot(SETTLE_MS, shoot_kernel)

    def shoot_kernel() -> None:
        window.grab().save(str(OUT / "gui-reconstruction-kernel.png"))
        print(panel.verdict.text())
        print(panel.residual_label.text())
        window.close()
        app.quit()

    QTimer.singleShot(300, cow)
    app.exec()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
