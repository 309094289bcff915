"""The window on a large mesh: from process start to the mesh on screen against MeshLab,
then, in one window, opening it in the background, Cancel, and camera drags with and
without the decimated proxy.

    python benchmarks/bench_gui_large.py               # camel ×4³: 1,250,304 faces
    python benchmarks/bench_gui_large.py --levels 4    # camel ×4⁴: 5,001,216 faces
    python benchmarks/bench_gui_large.py --screen-only --runs 5
    xvfb-run -a -s "-screen 0 1600x900x24" python benchmarks/bench_gui_large.py

**Screen** (first, unless ``--no-screen``): ``mesh-duality BIG.ply`` and ``meshlab BIG.ply``
(skipped with a line when MeshLab is not installed), A B A B on one private Xvfb, timed by
polling the screen the same way (``bench_gui_screen.py``). BIG.ply is ``--big`` or, by
default, the cow subdivided 4 times with 1 % of its edges flipped (1,485,824 faces, made
with ``mesh-duality generate`` once and kept in the temporary folder). The settle rule
needs the program's mesh on screen (mesh-duality: the dual's Table 1 colours in the
right-hand view; MeshLab: its grey mesh in the 3D area), so the start-up window, shown
for seconds on this file, is never taken for the final picture.

**In one window** (unless ``--screen-only``): opens the real MainWindow at 1600×900
(software OpenGL under Xvfb) on the cow, then opens
``subdivide^levels(assets/camel.off)`` from an ``.npz`` the way a user does (File → Open:
files over 4 MiB load in a worker thread). It prints

* **open**: seconds until the new mesh is in the document, and the longest the event loop
  went without running (a 10 ms QTimer's largest gap) while the worker read, validated and
  built the relations and dual — what "the window stays responsive" means — then the
  GUI thread's share: the primal shown, the dual drawn in a later turn of the event
  loop, and every event-loop gap over 0.2 s from the start to the dual drawn (the
  renders: one VTK render of a 10⁶-face view takes longer than that in software GL);
* **floor**: the first frame of each of those two views drawn by VTK alone (a new
  off-screen render window of the view's size with the same PolyData, property, camera
  and lights; upload and draw, waited for with ``WaitForCompletion``): when it is above
  0.2 s, no program drawing the view in one render keeps the event loop under 0.2 s
  (drawing a view in passes was tried: see docs/benchmarks.md);
* **cancel**: the file opened again and cancelled after 0.5 s: time from Cancel to an
  idle window, and whether the mesh shown is still the one that was there;
* **drag**: 30 mouse moves rotating the linked primal and dual views of the Mesh tab, each
  timed from the move event to the end of both renders, with the proxy (the default above
  250,000 faces) and with View → Fast interaction off; p50 / p95 and the ratio;
* **memory**: the process's peak resident set.
"""

from __future__ import annotations

import argparse
import functools
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

sys.path.insert(0, str(ROOT / "benchmarks"))

import bench_gui_screen as polled  # noqa: E402
from _common import cpu_name  # noqa: E402
from bench_gui_smoothing import _percentiles, _under_xvfb, bare_copies, wait_for  # noqa: E402

MOVES = 30
ENTRY_POINT = "import sys; from mesh_duality.app.cli import main; sys.exit(main())"
"""What the ``mesh-duality`` console script runs."""
FRESH_SETTINGS = ("env", f"XDG_CONFIG_HOME={tempfile.mkdtemp()}")
"""A first start: no window geometry or docks saved by an earlier session."""
BIG = Path(tempfile.gettempdir()) / "mesh-duality-bench-cow-x256.ply"


def big_mesh(path: Path | None) -> Path:
    """``path``, or the 1,485,824-face cow (made once with ``mesh-duality generate``)."""
    if path is not None:
        return path
    if not BIG.exists():
        command = [sys.executable, "-c", ENTRY_POINT, "generate", str(ROOT / "assets/cow.off")]
        command += ["--subdivide", "4", "--flip", "0.01", "-o", str(BIG)]
        subprocess.run(command, check=True, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    return BIG


def screen(path: Path, runs: int, timeline: bool) -> None:
    """Process start to the big mesh drawn, mesh-duality against MeshLab."""
    programs = {"mesh-duality": [*FRESH_SETTINGS, sys.executable, "-c", ENTRY_POINT, str(path)]}
    lab = polled.meshlab()
    if lab is None:
        print("meshlab not installed (apt-get install meshlab): MeshLab comparison skipped")
    else:
        programs["MeshLab"] = [lab, str(path)]
    print(f"screen: CPU {cpu_name()}; {path.name}; {runs} runs each, interleaved")
    with polled.Xvfb() as display:
        results = polled.interleaved(
            programs,
            display,
            runs,
            ready={"mesh-duality": polled.dual_drawn, "MeshLab": polled.meshlab_mesh_drawn},
            env={"PYTHONPATH": str(ROOT)},
            timeout=180.0,
        )
    drawn = polled.report(results, timeline)
    if drawn.get("MeshLab") and drawn.get("mesh-duality"):
        print(f"drawn: mesh-duality / MeshLab = {drawn['mesh-duality'] / drawn['MeshLab']:.2f}×")


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--levels", type=int, default=3, help="midpoint subdivisions of camel")
    parser.add_argument("--moves", type=int, default=MOVES)
    parser.add_argument("--big", type=Path, default=None, help="mesh for the screen timing")
    parser.add_argument("--runs", type=int, default=3, help="screen runs of each program")
    parser.add_argument("--timeline", action="store_true", help="every screen change")
    parser.add_argument("--no-screen", action="store_true")
    parser.add_argument("--screen-only", action="store_true")
    args = parser.parse_args(argv)
    if not args.no_screen:
        screen(big_mesh(args.big), args.runs, args.timeline)
        if args.screen_only:
            return 0
    _under_xvfb([*argv, "--no-screen"])

    from PySide6.QtCore import QSettings, QTimer
    from PySide6.QtWidgets import QApplication

    from mesh_duality.app.assets import asset_path
    from mesh_duality.app.gui.main_window import MainWindow
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel
    from mesh_duality.app.huge_pages import avoid_compaction_stalls
    from mesh_duality.app.loading import load_mesh
    from mesh_duality.core.generators import subdivide
    from mesh_duality.core.io import write_mesh

    avoid_compaction_stalls()  # as the application's entry points do
    app = QApplication.instance() or QApplication(sys.argv[:1])
    tmp = Path(tempfile.mkdtemp())
    mesh = load_mesh(asset_path("camel.off"))
    for _ in range(args.levels):
        mesh = subdivide(mesh)
    path = tmp / f"camel-x{4**args.levels}.npz"
    write_mesh(path, mesh)
    n_faces = mesh.n_faces
    del mesh
    print(f"mesh: {path.name}, {n_faces:,} faces, {path.stat().st_size / 2**20:.0f} MiB")

    window = MainWindow(QSettings(str(tmp / "settings.ini"), QSettings.Format.IniFormat))
    window.resize(1600, 900)
    window.show()
    window.open_default()
    app.processEvents()

    ticks: list[float] = []
    timer = QTimer()
    timer.setInterval(10)
    timer.timeout.connect(lambda: ticks.append(time.perf_counter()))

    pump = functools.partial(wait_for, app, timeout=600.0, pause=0.001)

    # ---------------------------------------------------------------- open in the background
    timer.start()
    start = time.perf_counter()
    delivered: list[float] = []
    set_mesh = window.document.set_mesh

    def timed_set_mesh(*args, **kwargs):  # the worker's result reaches the GUI thread
        delivered.append(time.perf_counter())
        set_mesh(*args, **kwargs)
        delivered.append(time.perf_counter())

    window.document.set_mesh = timed_set_mesh
    window.open_mesh(path)
    pump(lambda: len(delivered) == 2)
    arrived, built = delivered
    mesh_panel = window.panel(MeshPanel)
    pump(lambda: not mesh_panel.dual_pending())  # the dual follows the primal, rendered
    views = (mesh_panel.primal, mesh_panel.dual_view)
    shown = time.perf_counter()
    pump(lambda: time.perf_counter() > shown + 0.1)
    timer.stop()
    window.document.set_mesh = set_mesh
    gaps = np.diff([start, *ticks])
    ends = np.asarray(ticks)
    during = gaps[: int(np.searchsorted(ends, arrived))]
    long_gaps = [
        f"{gap:.2f} s at +{end - gap - start:.2f} s"
        for gap, end in zip(gaps, ends, strict=True)
        if gap > 0.2
    ]
    print(
        f"open: the worker read, validated and built relations and dual in "
        f"{arrived - start:.2f} s; longest event-loop gap meanwhile {during.max() * 1000:.0f} ms "
        f"(median tick {np.median(during) * 1000:.0f} ms); then on the GUI thread "
        f"{built - arrived:.2f} s showing the primal and {shown - built:.2f} s until the dual "
        f"is drawn; event-loop gaps over 0.2 s: {', '.join(long_gaps) or 'none'}"
    )  # fmt: skip
    if window.document.mesh.n_faces != n_faces:
        print("error: the large mesh did not open")
        return 1
    firsts = []
    for view in views:  # the same first frames drawn by VTK alone, waited for
        (bare,), _ = bare_copies([view])
        begin = time.perf_counter()
        bare.Render()
        bare.WaitForCompletion()
        firsts.append(time.perf_counter() - begin)
        bare.Finalize()
    print(
        f"floor: a bare VTK first frame of the same views (upload and draw, waited for, "
        f"no Qt): primal {firsts[0]:.2f} s, dual {firsts[1]:.2f} s; one render per view "
        f"cannot keep every event-loop gap under 0.2 s when these are above it"
    )

    # ---------------------------------------------------------------- cancel
    big = window.document.mesh
    window.open_mesh(path)  # the same file again, cancelled half a second in
    end = time.perf_counter() + 0.5
    pump(lambda: time.perf_counter() > end)
    clicked = time.perf_counter()
    window.cancel_button.click()
    app.processEvents()
    idle = time.perf_counter() - clicked
    window.runner.wait(600000)  # the worker stops at its next stage
    app.processEvents()
    kept = window.document.mesh is big
    print(
        f"cancel: window idle {idle * 1000:.0f} ms after Cancel; the mesh shown stayed: "
        f"{'yes' if kept else 'NO'}"
    )

    # ---------------------------------------------------------------- camera drags
    panel = window.panel(MeshPanel)
    window.tabs.setCurrentWidget(panel)
    app.processEvents()
    view = panel.primal

    def drag(moves: int) -> list[float]:
        iren = view.plotter.iren.interactor
        x, y = (s // 2 for s in view.plotter.render_window.GetSize())
        iren.SetEventInformation(x, y, 0, 0, "\0", 0)
        iren.InvokeEvent("LeftButtonPressEvent")
        times = []
        for i in range(1, moves + 1):
            iren.SetEventInformation(x + 4 * i, y + i, 0, 0, "\0", 0)
            t = time.perf_counter()
            iren.InvokeEvent("MouseMoveEvent")  # renders this view and the linked dual view
            times.append(time.perf_counter() - t)
        iren.InvokeEvent("LeftButtonReleaseEvent")
        window.cameras.lod.restore()
        app.processEvents()
        return times

    results = {}
    for label, enabled in (("proxy", True), ("full detail", False)):
        window.cameras.lod.enabled = enabled
        drag(3)  # warm up (builds the proxy once)
        times = drag(args.moves)
        results[label] = float(np.percentile(times, 95))
        print(f"drag, {label:11s}: {_percentiles(times)}")
    print(f"drag p95 ratio full / proxy: {results['full detail'] / results['proxy']:.1f}×")
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    print(f"memory: peak resident {peak / 2**30:.2f} GiB")
    window.confirm_discard = lambda: True
    window.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
