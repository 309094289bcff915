"""Latency of the Smoothing tab on a ~100k-face mesh: slider move → last render of the views.

    python benchmarks/bench_gui_smoothing.py            # re-runs itself under xvfb-run
    xvfb-run -a -s "-screen 0 1600x900x24" python benchmarks/bench_gui_smoothing.py

Opens the real MainWindow at 1600×900 (software OpenGL under Xvfb), loads
``subdivide(assets/mannequin-devil.off)`` (25,888 × 4 = 103,552 faces, written to a
temporary .npz and opened like a user would), selects the Smoothing tab with the paper's
parameters and normal noise σ = 0.3, waits for the first result, then drags the λ slider
and the k slider 50 steps each (``setSliderDown(True)`` then ``setValue``: what a mouse
drag does; anti-aliasing is off while a slider is held). For every step it times, with
``time.perf_counter``, from the ``valueChanged`` (the ``setValue`` call) to

* **views**: the end of the last ``Render()`` of the views that show the result (dual and
  Taubin; the input view does not change) — a vtkRenderWindow ``EndEvent`` observer;
* **all**: the end of the last of those renders and of the paints of the two charts the
  step changed (transfer function, the gap chart's k marker; blitted after the renders).

Each step waits for the previous one to finish, so a step is the full pipeline: the job in
the task runner (SmoothingRun from its checkpoints, errors against the clean mesh),
in-place array updates, one render per view. Prints p50 / p95 / max of each, and the
budget verdict (p95 of views ≤ 150 ms).
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

BUDGET_MS = 150.0
STEPS = 50
PAUSE_MS = 16
"""Between two steps (a mouse drag moves about once a frame)."""
SCREEN = "-screen 0 1600x900x24"


def _under_xvfb(argv: list[str]) -> None:
    """Run this script again under xvfb-run when there is no display."""
    if os.environ.get("DISPLAY") or os.environ.get("BENCH_GUI_NO_XVFB"):
        return
    xvfb = shutil.which("xvfb-run")
    if xvfb is None:
        sys.exit("no DISPLAY and no xvfb-run: run under a virtual X server")
    env = dict(os.environ, BENCH_GUI_NO_XVFB="1", PYTHONPATH=str(ROOT))
    script = str(Path(sys.argv[0]).resolve())  # the benchmark that was run, not this module
    os.execvpe(xvfb, [xvfb, "-a", "-s", SCREEN, sys.executable, script, *argv], env)


def _percentiles(values: list[float]) -> str:
    a = np.asarray(values) * 1000.0
    return (
        f"p50 {np.percentile(a, 50):6.1f} ms   p95 {np.percentile(a, 95):6.1f} ms   "
        f"max {a.max():6.1f} ms   (n = {a.size})"
    )


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mesh", default="mannequin-devil.off", help="asset to subdivide once")
    parser.add_argument("--steps", type=int, default=STEPS)
    args = parser.parse_args(argv)
    _under_xvfb(argv)

    from PySide6.QtCore import QSettings
    from PySide6.QtWidgets import QApplication

    from app.assets import asset_path
    from app.gui.main_window import MainWindow
    from app.gui.panels.smoothing_panel import SmoothingPanel
    from app.loading import load_mesh
    from core.generators import subdivide
    from core.io import write_mesh

    app = QApplication.instance() or QApplication(sys.argv[:1])
    tmp = Path(tempfile.mkdtemp())
    mesh = subdivide(load_mesh(asset_path(args.mesh)))
    path = tmp / f"{Path(args.mesh).stem}-x4.npz"
    write_mesh(path, mesh)
    window = MainWindow(QSettings(str(tmp / "settings.ini"), QSettings.Format.IniFormat))
    window.resize(1600, 900)
    window.show()
    app.processEvents()
    if not window.open_mesh(path):
        return 1
    panel = window.panel(SmoothingPanel)
    window.tabs.setCurrentWidget(panel)

    def pump(condition, timeout: float = 60.0) -> None:
        end = time.perf_counter() + timeout
        while not condition():
            if time.perf_counter() > end:
                raise TimeoutError("the Smoothing tab did not finish in time")
            app.processEvents()
            time.sleep(0.0005)

    settled = panel.settled

    first = time.perf_counter()
    pump(settled, 120.0)
    print(f"mesh {mesh.n_vertices:,} vertices, {mesh.n_faces:,} faces; first result "
          f"{time.perf_counter() - first:.2f} s (operators, JIT load)")  # fmt: skip
    window.runner.wait(120000)
    pump(lambda: True)

    from PySide6.QtCore import QEventLoop, QTimer

    compared = (id(panel.dual_view), id(panel.primal_view))
    renders: dict[int, float] = {}
    draws: list[float] = []
    state: dict = {}
    loop = QEventLoop()

    def rendered(view_id: int) -> None:
        renders[view_id] = time.perf_counter()
        step = state.get("start")
        if step is None or not settled() or not all(renders.get(v, 0) > step for v in compared):
            return
        views_ms.append(max(renders[v] for v in compared) - step)
        state["start"] = None
        state["last"] = step
        QTimer.singleShot(PAUSE_MS, next_step)

    for view in panel.views:
        view_id = id(view)
        view.plotter.render_window.AddObserver("EndEvent", lambda *_a, v=view_id: rendered(v))
    canvases = (panel.transfer_canvas, panel.gap_canvas)
    for canvas in canvases:
        original = canvas.paintEvent  # the charts' pixels reach the window here

        def painted(event, original=original):
            original(event)
            draws.append(time.perf_counter())

        canvas.paintEvent = painted
    sizes = [tuple(v.plotter.window_size) for v in panel.views]
    print(f"views {sizes}, anti-aliasing {panel.views[0].plotter.render_window.GetMultiSamples()}"
          f" samples (off while dragging)")  # fmt: skip

    views_ms: list[float] = []
    all_ms: list[float] = []

    def next_step() -> None:
        if state.get("last") is not None:  # the previous step, with its chart paints
            all_ms.append(max([*draws, *renders.values()]) - state["last"])
            state["last"] = None
        values = state["values"]
        if not values:
            loop.quit()
            return
        renders.clear()
        draws.clear()
        value = values.pop(0)
        state["start"] = time.perf_counter()
        state["control"].slider.setValue(value)  # valueChanged fires inside setValue

    def drag(control, values) -> tuple[list[float], list[float]]:
        views_ms.clear()
        all_ms.clear()
        state.update(values=list(values), control=control, start=None, last=None)
        control.slider.setSliderDown(True)  # a mouse drag: anti-aliasing off
        QTimer.singleShot(PAUSE_MS, next_step)
        watchdog = QTimer()
        watchdog.setSingleShot(True)
        watchdog.timeout.connect(loop.quit)
        watchdog.start(int(1000 * (30 + 2 * len(values))))
        loop.exec()
        watchdog.stop()
        control.slider.setSliderDown(False)
        if len(views_ms) != len(values):
            raise TimeoutError(f"only {len(views_ms)} of {len(values)} steps finished")
        window.runner.wait(120000)
        pump(lambda: True)
        return list(views_ms), list(all_ms)

    lam0 = panel.lam.slider.value()
    lam_values = [lam0 - 10 * (i + 1) for i in range(args.steps)]  # 0.599, 0.598, …
    k_values = [panel.k.slider.value() + i + 1 for i in range(args.steps)]  # 11, 12, …
    results = {"λ slider": drag(panel.lam, lam_values), "k slider": drag(panel.k, k_values)}
    print()
    for name, (views_ms, charts_ms) in results.items():
        print(f"{name:9s} views  {_percentiles(views_ms)}")
        print(f"{'':9s} all    {_percentiles(charts_ms)}")
    worst = max(float(np.percentile(np.asarray(v) * 1000, 95)) for v, _ in results.values())
    verdict = "within" if worst <= BUDGET_MS else "OVER"
    print(f"\nbudget: p95 of views ≤ {BUDGET_MS:.0f} ms — worst p95 {worst:.1f} ms: {verdict}")
    window.document.modified = False
    if hasattr(window, "confirm_discard"):
        window.confirm_discard = lambda: True
    window.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
