"""Where the GUI's start-up goes: an in-process timeline of the default cow's start.

    python benchmarks/bench_gui_timeline.py [--runs 5] [--compare OLD_CHECKOUT]

Starts a private Xvfb (1600×900×24, software OpenGL, as ``bench_gui_startup.py``) and
there the ``mesh-duality`` GUI on ``assets/cow.off`` ``--runs`` times, each in a fresh
process with fresh settings, instrumented from the inside (wrapped methods, VTK render
observers, an import-time hook): the seconds from the process's start (``/proc``) to

* the start-up window's first paint, the mesh read (relations) and its dual built in the
  reader thread;
* the import of the 3D stack (``app.gui.main_window``: VTK, PyVista, the first tab) in the
  import thread, its start and end (matplotlib's base, which the start-up imports first
  since it defers matplotlib's pyplot and Agg canvas, comes before that start);
* the hand-over, the real window built, each view's first render (start and end), the
  window shown, and the start-up window closed (the first picture is on screen by then:
  the screen harness sees it within one 0.1 s grab);
* and CPU seconds, steadier than the clock on a machine whose cores other programs share:
  the process's (all its threads) when the window was shown, the import thread's for the
  first picture's imports, and the GUI thread's from the hand-over to the window shown.

Prints the median and spread of each milestone. ``--compare DIR`` times another checkout
(e.g. an older commit from ``git archive``) alternately with this one (A B A B …) and
prints both; ``--off PATCHES`` (repeatable) times this checkout also with
``MESH_DUALITY_NO_COMPAT=PATCHES`` (``1``: the plain path; ``qtpy,pyvistaqt``: those patches
of ``app._compat`` off), interleaved the same way (``docs/compat.md``). The screen itself
is timed by ``bench_gui_startup.py``.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

from _common import cpu_name  # noqa: E402
from bench_gui_screen import Xvfb  # noqa: E402

COMPAT_OFF = "MESH_DUALITY_NO_COMPAT"
"""Switches the patches of ``app._compat`` off: all (``1``) or those named."""

CHILD = r'''
import importlib.abc, importlib.machinery, json, os, sys, threading, time

_T0 = time.perf_counter()


def _process_age():
    with open("/proc/self/stat") as f:
        ticks = int(f.read().rsplit(")", 1)[1].split()[19])
    with open("/proc/uptime") as f:
        return float(f.read().split()[0]) - ticks / os.sysconf("SC_CLK_TCK")


_OFFSET = _process_age()
TIMES = {}


def mark(name):
    TIMES.setdefault(name, time.perf_counter() - _T0 + _OFFSET)


class _Watch(importlib.abc.MetaPathFinder):
    """Marks the start and end of the 3D stack's import (app.gui.main_window)."""

    def find_spec(self, name, path, target=None):
        if name != "mesh_duality.app.gui.main_window":
            return None
        spec = importlib.machinery.PathFinder.find_spec(name, path)
        run = spec.loader.exec_module

        def exec_module(module):
            mark("3D stack import start")
            run(module)
            mark("3D stack import end")
            # the import thread's own CPU seconds (it started with the start-up and does
            # nothing else before): the first picture's imports, whoever else runs
            TIMES.setdefault("CPU seconds, import thread", time.thread_time())

        spec.loader.exec_module = exec_module
        return spec


sys.meta_path.insert(0, _Watch())

import mesh_duality.app.gui.startup as startup


def wrap(owner, name, before=None, after=None):
    original = getattr(owner, name)

    def wrapper(*args, **kwargs):
        if before:
            mark(before)
        result = original(*args, **kwargs)
        if after:
            mark(after)
        return result

    setattr(owner, name, wrapper)


wrap(startup, "_prepare", after="mesh read")
wrap(startup, "_prepare_dual", after="dual built")
_paint = startup.StartupWindow.paintEvent


def _shell_paint(self, event):
    mark("start-up window painted")
    _paint(self, event)


startup.StartupWindow.paintEvent = _shell_paint
_hand_over = startup.Startup._hand_over


def render_ended(title):
    mark(f"{title} render end")
    if title == "dual" and "dual built" in TIMES:  # the first render with the dual in it
        mark("dual render end, dual built")


def hand_over(self, result):
    mark("hand-over")
    gui_cpu = time.thread_time()
    from mesh_duality.app.gui import main_window, views

    wrap(main_window.MainWindow, "__init__", after="window built")
    wrap(main_window.MainWindow, "show", after="window shown")
    show = main_window.MainWindow.show

    def shown(self):
        show(self)
        # the process's CPU time (every thread) by then, and the GUI thread's from the
        # hand-over (the window built, each view's first frame): steadier than the clock
        # when other programs share the cores
        TIMES.setdefault("CPU seconds to window shown", time.process_time())
        TIMES.setdefault("CPU seconds, GUI thread from hand-over", time.thread_time() - gui_cpu)

    main_window.MainWindow.show = shown
    create = views.MeshView._create

    def _create(self):
        create(self)
        title = self.title.text().split(" ")[0].lower()  # "primal", "dual"
        window = self._plotter.render_window
        window.AddObserver("StartEvent", lambda *_: mark(f"{title} render start"))
        window.AddObserver("EndEvent", lambda *_: render_ended(title))

    views.MeshView._create = _create
    _hand_over(self, result)


startup.Startup._hand_over = hand_over
_close = startup.Startup._close_shell


def close_shell(self):
    mark("start-up window closed")
    _close(self)
    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QApplication

    def done():
        if "dual render end, dual built" not in TIMES and time.perf_counter() - _T0 < 60:
            QTimer.singleShot(100, done)  # a big mesh: until its dual is drawn
            return
        with open(os.environ["TIMELINE_OUT"], "w") as f:
            json.dump(TIMES, f)
        QApplication.instance().quit()

    QTimer.singleShot(500, done)


startup.Startup._close_shell = close_shell
from mesh_duality.app.gui.application import run_application

sys.exit(run_application(sys.argv[1]))
'''
"""The instrumented start-up, run in each fresh process (as the app's modules are at
``PYTHONPATH``; the wrapped names exist in every version since the start-up window)."""


def time_once(
    checkout: Path,
    display: str,
    timeout: float,
    mesh: Path | None = None,
    extra_env: dict[str, str] | None = None,
) -> dict[str, float]:
    out = Path(tempfile.mkstemp(suffix=".json")[1])
    env = dict(
        os.environ,
        DISPLAY=display,
        PYTHONPATH=str(checkout),
        XDG_CONFIG_HOME=tempfile.mkdtemp(),
        TIMELINE_OUT=str(out),
    )
    env.pop("WAYLAND_DISPLAY", None)
    env.pop(COMPAT_OFF, None)
    env.update(extra_env or {})
    subprocess.run(
        [sys.executable, "-c", CHILD, str(mesh or checkout / "assets" / "cow.off")],
        cwd=checkout,  # `-c` puts the working folder first on sys.path
        env=env,
        timeout=timeout,
        check=True,
        stdout=subprocess.DEVNULL,
    )
    times = json.loads(out.read_text() or "{}")
    out.unlink()
    return times


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--compare", type=Path, default=None, help="another checkout to time")
    parser.add_argument("--timeout", type=float, default=90.0)
    parser.add_argument("--mesh", type=Path, default=None, help="a file instead of the cow")
    parser.add_argument(
        "--off",
        action="append",
        default=[],
        metavar="PATCHES",
        help=f"also time this checkout with {COMPAT_OFF}=PATCHES (repeatable)",
    )
    args = parser.parse_args(argv)
    checkouts: dict[str, tuple[Path, dict[str, str]]] = {"this": (ROOT, {})}
    if args.compare is not None:
        checkouts = {"other": (args.compare.resolve(), {}), **checkouts}
    for patches in args.off:
        checkouts[f"off: {patches}"] = (ROOT, {COMPAT_OFF: patches})
    shown = args.mesh.name if args.mesh else "cow.off"
    print(f"CPU: {cpu_name()}; {shown}; {args.runs} runs each, interleaved")
    results: dict[str, list[dict[str, float]]] = {name: [] for name in checkouts}
    with Xvfb() as display:
        for _ in range(args.runs):
            for name, (checkout, extra_env) in checkouts.items():
                times = time_once(checkout, display, args.timeout, args.mesh, extra_env)
                results[name].append(times)
    for name, runs in results.items():
        print(f"{name} ({checkouts[name][0]}): seconds from the process's start")
        milestones = sorted({k for run in runs for k in run}, key=lambda k: _median(runs, k))
        for milestone in milestones:
            values = [run[milestone] for run in runs if milestone in run]
            spread = ", ".join(f"{v:.2f}" for v in values)
            print(f"  {milestone:>26}: median {_median(runs, milestone):.3f} [{spread}]")
    return 0


def _median(runs: list[dict[str, float]], key: str) -> float:
    return statistics.median(run[key] for run in runs if key in run)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
