"""What showing a frame on the X server costs a VTK view in a native window, against the
render alone: why the 3D views stay pyvistaqt's OpenGL widgets under software OpenGL.

    python benchmarks/bench_view_presentation.py        # re-runs itself under xvfb-run

Two VTK views (VTK's ``QVTKRenderWindowInteractor`` on a plain ``QWidget``: each an X
window of its own) side by side in a 1100×460 PySide6 window, each showing
``subdivide(assets/mannequin-devil.off)`` (103,552 faces, smooth shading, no
multisampling), the sizes and load of the Smoothing tab's two result views. Each of
``--repeats`` steps marks both meshes modified (VTK uploads them again, as a slider step
does) and times, with ``time.perf_counter``:

* **render + swap**: ``Render()`` of both windows as VTK does on screen (it waits for
  llvmpipe to finish the frame, then copies it to the X server);
* **render, no swap**: the same with ``SwapBuffersOff()`` (the call returns before
  llvmpipe has finished drawing);
* **render, no swap, finished**: the same followed by ``WaitForCompletion()``;
* **present only**: ``Frame()`` of both windows: the last frame copied to the X server
  again, with no render.

Prints the median of each and the CPU name.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

from _common import cpu_name  # noqa: E402
from bench_gui_smoothing import _under_xvfb  # noqa: E402


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=20)
    args = parser.parse_args(argv)
    _under_xvfb(argv)

    import pyvista as pv
    from PySide6.QtWidgets import QApplication, QHBoxLayout, QWidget
    from vtkmodules import vtkInteractionStyle, vtkRenderingOpenGL2  # noqa: F401 (factories)
    from vtkmodules.qt.QVTKRenderWindowInteractor import QVTKRenderWindowInteractor
    from vtkmodules.vtkRenderingCore import vtkActor, vtkPolyDataMapper, vtkRenderer

    app = QApplication(sys.argv[:1])
    mesh = pv.read(ROOT / "assets" / "mannequin-devil.off")
    mesh = mesh.extract_surface(algorithm="dataset_surface").triangulate().subdivide(1)
    mesh = mesh.compute_normals(cell_normals=False)
    window = QWidget()
    layout = QHBoxLayout(window)
    window.resize(1100, 460)
    windows, meshes = [], []
    for _ in range(2):
        view = QVTKRenderWindowInteractor(window)
        layout.addWidget(view)
        render_window = view.GetRenderWindow()
        render_window.SetMultiSamples(0)
        renderer = vtkRenderer()
        renderer.SetBackground(1, 1, 1)
        shown = mesh.copy()
        mapper = vtkPolyDataMapper()
        mapper.SetInputData(shown)
        actor = vtkActor()
        actor.SetMapper(mapper)
        renderer.AddActor(actor)
        renderer.ResetCamera()
        render_window.AddRenderer(renderer)
        windows.append(render_window)
        meshes.append(shown)
    window.show()
    for _ in range(20):
        app.processEvents()
        time.sleep(0.02)

    def timed(step) -> float:
        times = []
        for _ in range(args.repeats):
            for shown in meshes:
                shown.Modified()
            start = time.perf_counter()
            step()
            times.append(time.perf_counter() - start)
            app.processEvents()
            time.sleep(0.02)
        return float(np.median(times)) * 1000

    def render(swap: bool, finish: bool) -> None:
        for render_window in windows:
            render_window.SetSwapBuffers(swap)
            render_window.Render()
            if finish:
                render_window.WaitForCompletion()
            render_window.SetSwapBuffers(True)

    def present() -> None:
        for render_window in windows:
            render_window.MakeCurrent()
            render_window.Frame()

    print(f"CPU: {cpu_name()}; 2 views {windows[0].GetSize()}, {mesh.n_cells:,} faces each")
    cases = {
        "render + swap": lambda: render(True, False),
        "render, no swap": lambda: render(False, False),
        "render, no swap, finished": lambda: render(False, True),
        "present only (Frame)": present,
    }
    results: dict[str, list[float]] = {name: [] for name in cases}
    for _ in range(2):  # interleaved
        for name, step in cases.items():
            results[name].append(timed(step))
    for name, values in results.items():
        runs = ", ".join(f"{v:.1f}" for v in values)
        print(f"{name:>26}: median {np.median(values):6.1f} ms for both views [{runs}]")
    for view in window.findChildren(QVTKRenderWindowInteractor):
        view.Finalize()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
