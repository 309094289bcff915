"""Latency of the Smoothing and Reconstruction sliders on a ~100k-face mesh against the
bare-VTK render floor of the views they update.

    python benchmarks/bench_gui_smoothing.py            # re-runs itself under xvfb-run
    xvfb-run -a -s "-screen 0 1600x900x24" python benchmarks/bench_gui_smoothing.py

Opens the real MainWindow at 1600×900 (software OpenGL under Xvfb), loads
``subdivide(assets/mannequin-devil.off)`` (25,888 × 4 = 103,552 faces, written to a
temporary .npz and opened like a user would), selects the Smoothing tab with the paper's
parameters and normal noise σ = 0.3, waits for the first result, then drags the λ slider
and the k slider 50 steps each (``setSliderDown(True)`` then ``setValue``: what a mouse
drag does; anti-aliasing is off while a slider is held): once in steady steps (λ −0.001,
k +1, as a steady drag or the arrow keys give: the tab computes that next value ahead) and
once in irregular ones (1, 2, 3 slider units in turn, so every guess is wrong, with the
kept outcomes dropped first). For every step it times, with
``time.perf_counter``, from the ``valueChanged`` (the ``setValue`` call) to

* **views**: the end of the last ``Render()`` of the views that show the result (dual and
  Taubin; the input view does not change) — a vtkRenderWindow ``EndEvent`` observer;
* **all**: the end of the last of those renders and of the paints of the two charts the
  step changed (transfer function, the gap chart's k marker; blitted after the renders).

Each step waits for the previous one to finish, so a step is the full pipeline: the job in
the task runner (SmoothingRun from its checkpoints, errors against the clean mesh),
in-place array updates, one render per view. Prints p50 / p95 / max of each. Before
the drags the objects made so far are frozen out of the garbage collector's reach, as the
application's entry point does once every tab is built (``Startup(freeze_gc=True)``).

Then the Reconstruction tab (least squares, the default) on the same mesh: its BFS step
slider dragged 50 steps, each timed from ``setValue`` to the end of the step view's render
(the step updates the propagation colours in place; the result view does not change).

**Render floor**: what VTK alone takes to draw the same views on this machine: for each
view a step updates, an off-screen ``vtkRenderWindow`` of the view's size and
multisampling (as set while the slider is held), a renderer with the view's background,
lights and camera, and a new mapper and actor per 3D actor of the view on the *same*
PolyData, with the view's property (2D text and scalar bars are left out); each of 20
repeats marks what a step changes as modified (points and point arrays for Smoothing, cell
arrays for Reconstruction: VTK uploads them again) and renders. The floor of a step is the
sum over its views (they render one after the other); the verdict is the slider's p95 of
views as a multiple of the floor's median (target ≤ 1.3×), not an absolute budget, which
does not travel between machines. The floor is measured in blocks of 10 before the first
drag and after each one, once every job of the tab (also the gap chart's, whose timer fires
after a drag) has finished, and the median over all blocks is used.
"""

from __future__ import annotations

import argparse
import functools
import os
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

TARGET_RATIO = 1.3
"""Slider p95 at most this × the bare-VTK render floor of the views it updates."""
FLOOR_REPEATS = 20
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


def bare_copies(views) -> tuple[list, list]:
    """For each of ``views``, an off-screen ``vtkRenderWindow`` of its size and
    multisampling drawing its visible actors' PolyData with new mappers and actors (the
    view's property, lights, camera and background; no Qt, no PyVista), not rendered yet;
    and the datasets drawn."""
    import vtk

    windows, datasets = [], []
    for view in views:
        source = view.plotter.renderer
        window = vtk.vtkRenderWindow()
        window.SetOffScreenRendering(True)
        window.SetSize(*view.plotter.window_size)
        window.SetMultiSamples(view.plotter.render_window.GetMultiSamples())
        renderer = vtk.vtkRenderer()
        renderer.SetBackground(source.GetBackground())
        renderer.SetAutomaticLightCreation(False)
        lights = source.GetLights()
        lights.InitTraversal()
        for _ in range(lights.GetNumberOfItems()):
            renderer.AddLight(lights.GetNextItem())
        renderer.SetActiveCamera(source.GetActiveCamera())
        renderer.SetUseDepthPeeling(source.GetUseDepthPeeling())
        actors = source.GetActors()
        actors.InitTraversal()
        for _ in range(actors.GetNumberOfItems()):
            actor = actors.GetNextActor()
            mapper = actor.GetMapper()
            if mapper is None or not actor.GetVisibility():
                continue
            copy = mapper.NewInstance()
            copy.ShallowCopy(mapper)  # colour mode, scalars, lookup table, range
            data = mapper.GetInputDataObject(0, 0)
            copy.SetInputDataObject(data)
            datasets.append(data)
            twin = vtk.vtkActor()
            twin.SetMapper(copy)
            twin.SetProperty(actor.GetProperty())
            renderer.AddActor(twin)
        window.AddRenderer(renderer)
        windows.append(window)
    return windows, datasets


def render_floor(views, changed: str, repeats: int = FLOOR_REPEATS) -> list[float]:
    """Seconds per repeat to render ``views`` with bare VTK (see the module docstring);
    ``changed`` is ``"points"`` or ``"cells"``: what is marked modified before each render."""
    windows, datasets = bare_copies(views)
    for window in windows:
        window.Render()  # first upload and shader compile: not part of a step
    times = []
    for _ in range(repeats):
        for data in datasets:
            if changed == "points":
                data.GetPoints().Modified()
                arrays = data.GetPointData()
            else:
                arrays = data.GetCellData()
            for i in range(arrays.GetNumberOfArrays()):
                arrays.GetAbstractArray(i).Modified()
            data.Modified()
        start = time.perf_counter()
        for window in windows:
            window.Render()
        times.append(time.perf_counter() - start)
    for window in windows:
        window.Finalize()
    return times


def _spread(samples) -> float:
    """p95 / median of ``samples``: how much of a p95-against-median ratio the noise of
    the machine alone gives (a bare VTK render is itself slower at its p95)."""
    return float(np.percentile(samples, 95)) / float(np.median(samples))


def _percentiles(values: list[float]) -> str:
    a = np.asarray(values) * 1000.0
    return (
        f"p50 {np.percentile(a, 50):6.1f} ms   p95 {np.percentile(a, 95):6.1f} ms   "
        f"max {a.max():6.1f} ms   (n = {a.size})"
    )


def wait_for(
    app, condition, timeout: float = 60.0, what: str = "timed out", pause: float = 0.0005
) -> None:
    """Process Qt's events (sleeping ``pause`` s between rounds) until ``condition()``;
    TimeoutError ``what`` after ``timeout`` s."""
    end = time.perf_counter() + timeout
    while not condition():
        if time.perf_counter() > end:
            raise TimeoutError(what)
        app.processEvents()
        time.sleep(pause)


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mesh", default="mannequin-devil.off", help="asset to subdivide once")
    parser.add_argument("--steps", type=int, default=STEPS)
    args = parser.parse_args(argv)
    _under_xvfb(argv)

    from PySide6.QtCore import QSettings
    from PySide6.QtWidgets import QApplication

    from mesh_duality.app.assets import asset_path
    from mesh_duality.app.gui.main_window import MainWindow
    from mesh_duality.app.gui.panels.smoothing_panel import SmoothingPanel
    from mesh_duality.app.huge_pages import avoid_compaction_stalls
    from mesh_duality.app.loading import load_mesh
    from mesh_duality.core.generators import subdivide
    from mesh_duality.core.io import write_mesh

    avoid_compaction_stalls()  # as the application's entry points do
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

    pump = functools.partial(wait_for, app, what="the Smoothing tab did not finish in time")

    settled = panel.settled
    # a step ends when its views show its request (a job may then compute the next value
    # ahead, which the next step waits for if it asks for that value before it is done)
    shown = getattr(panel, "shows_request", settled)

    first = time.perf_counter()
    pump(settled, 120.0)
    print(f"mesh {mesh.n_vertices:,} vertices, {mesh.n_faces:,} faces; first result "
          f"{time.perf_counter() - first:.2f} s (operators, JIT load)")  # fmt: skip
    window.runner.wait(120000)
    pump(lambda: True)
    import gc

    gc.freeze()  # as the application does once every tab is built (Startup's freeze_gc)

    from PySide6.QtCore import QEventLoop, QTimer

    compared = (id(panel.dual_view), id(panel.primal_view))
    renders: dict[int, float] = {}
    draws: list[float] = []
    state: dict = {}
    loop = QEventLoop()

    def rendered(view_id: int) -> None:
        renders[view_id] = time.perf_counter()
        step = state.get("start")
        if step is None or not shown() or not all(renders.get(v, 0) > step for v in compared):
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

    def quiet() -> None:
        """Wait for every job of the tab, also the gap chart's (its timer fires after a
        drag): nothing may compute while the floor is measured."""
        end = time.perf_counter() + 300
        calm = 0
        while calm < 20:  # 0.1 s with no timer armed and no job running
            if time.perf_counter() > end:
                raise TimeoutError("the tab's jobs did not finish in time")
            app.processEvents()
            time.sleep(0.005)
            calm = calm + 1 if idle() else 0

    def idle() -> bool:
        return not panel._gap_timer.isActive() and window.runner.pool.activeThreadCount() == 0

    compared_views = [panel.dual_view, panel.primal_view]
    smoothing_floor: list[float] = []

    def floor_block() -> None:
        quiet()
        panel.k.slider.setSliderDown(True)  # the floor with the drag's multisampling (off)
        smoothing_floor.extend(render_floor(compared_views, "points", FLOOR_REPEATS // 2))
        panel.k.slider.setSliderDown(False)
        quiet()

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
        floor_block()  # interleaved: the machine's load changes between drags
        return list(views_ms), list(all_ms)

    def walk(start: int, steps: list[int]) -> list[int]:
        values, position = [], start
        for step in steps:
            position += step
            values.append(position)
        return values

    # steady steps (what a steady drag or the arrow keys give; the tab computes that next
    # value ahead) and irregular ones (1, 2, 3 slider units in turn: every guess is wrong;
    # the kept outcomes are dropped first, so none of them is shown from there either)
    lam0, k0 = panel.lam.slider.value(), panel.k.slider.value()
    cycle = ([1, 2, 3] * args.steps)[: args.steps]
    drags = {
        "λ slider": (panel.lam, lam0, [-10] * args.steps, k0),  # 0.599, 0.598, …
        "λ irregular": (panel.lam, lam0, [10 * c for c in cycle], k0),  # 0.601, 0.603, …
        "k slider": (panel.k, k0, [1] * args.steps, k0),  # 11, 12, …
        "k irregular": (panel.k, k0, [c for c in cycle[: args.steps // 2]], k0),
    }
    floor_block()
    results = {}
    for name, (control, start, steps, k_start) in drags.items():
        panel.set_parameters(lam0 / panel.lam.scale, panel.mu.value(), k_start)
        control.slider.setValue(start)
        pump(settled, 120.0)
        if "irregular" in name and hasattr(panel.session, "_outcomes"):
            panel.session._outcomes.clear()
        quiet()
        results[name] = drag(control, walk(start, steps))
    print()
    ratios = {}
    print(
        f"Smoothing floor (bare VTK, {len(compared_views)} views) {_percentiles(smoothing_floor)}"
    )
    for name, (views_ms, charts_ms) in results.items():
        print(f"{name:11s} views  {_percentiles(views_ms)}")
        print(f"{'':11s} all    {_percentiles(charts_ms)}")
        ratios[f"Smoothing {name}"] = (np.percentile(views_ms, 95), smoothing_floor)

    # ---------------------------------------------------------------- Reconstruction
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel
    from mesh_duality.app.gui.panels.reconstruction_panel import ReconstructionPanel

    # eq. (3) starts from an edge between two odd-valence vertices, and midpoint
    # subdivision leaves none: the same mesh with 1 % of its edges flipped
    from mesh_duality.core.generators import random_edge_flips

    flipped = tmp / f"{Path(args.mesh).stem}-x4-flipped.npz"
    write_mesh(flipped, random_edge_flips(mesh, 0.01, seed=0))
    recon = window.panel(ReconstructionPanel)
    window.tabs.setCurrentWidget(window.panel(MeshPanel))
    if not window.open_mesh(flipped):
        return 1
    pump(lambda: window.document.path == flipped and not window._running, 120.0)
    window.tabs.setCurrentWidget(recon)
    start = time.perf_counter()
    # the propagation of eq. (3) in BFS order (least squares, "auto" here, has no steps)
    recon.method.setCurrentIndex(recon.method.findData("paper"))

    def reconstructed() -> bool:
        result = recon.result
        return result is not None and result.method == "paper"

    pump(lambda: reconstructed() and not window.runner.busy("reconstruction"), 600.0)
    window.runner.wait(120000)
    pump(lambda: True)
    size = tuple(recon.step_view.plotter.window_size)
    print(f"\nReconstruction: result in {time.perf_counter() - start:.2f} s "
          f"({recon.result.method}); step view {size}")  # fmt: skip
    slider = recon.step_slider
    if slider.maximum() < 2:
        print("Reconstruction: no propagation to replay (step slider disabled): skipped")
    else:
        step_ends: list[float] = []
        recon.step_view.plotter.render_window.AddObserver(
            "EndEvent", lambda *_a: step_ends.append(time.perf_counter())
        )
        top = slider.maximum()
        values = [top - (i + 1) * max(top // (2 * args.steps), 1) for i in range(args.steps)]
        step_ms = []
        slider.setSliderDown(True)
        for value in values:
            step_ends.clear()
            begin = time.perf_counter()
            slider.setValue(value)  # set_step updates the colours and renders, in place
            pump(lambda: bool(step_ends))
            step_ms.append(step_ends[-1] - begin)
            app.processEvents()
        floor = render_floor([recon.step_view], "cells")
        slider.setSliderDown(False)
        print(f"Reconstruction floor (bare VTK, 1 view) {_percentiles(floor)}")
        print(f"step slider views  {_percentiles(step_ms)}")
        ratios["Reconstruction step slider"] = (np.percentile(step_ms, 95), floor)
    print()
    for name, (p95, floor) in ratios.items():
        ratio = float(p95) / float(np.median(floor))
        verdict = "within" if ratio <= TARGET_RATIO else "OVER"
        print(
            f"{name}: p95 = {ratio:.2f}× the render floor (target ≤ {TARGET_RATIO}×): {verdict}"
            f" [the floor's own p95 = {_spread(floor):.2f}× its median;"
            f" p95 / the floor's p95 = {float(p95) / float(np.percentile(floor, 95)):.2f}×]"
        )
    window.document.modified = False
    if hasattr(window, "confirm_discard"):
        window.confirm_discard = lambda: True
    window.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
