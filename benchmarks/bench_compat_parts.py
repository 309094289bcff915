"""What each patch of ``app._compat`` saves, part by part, in CPU seconds of one thread.

    python benchmarks/bench_compat_parts.py [--runs 6]

The whole start-up with and without each patch is timed by ``bench_gui_timeline.py --off
PATCH`` (and on the screen by ``bench_gui_startup.py --off PATCH``); on a machine whose
cores other programs share, the clock there moves by a second from run to run. This
times, in fresh processes (A B A B …) and by the CPU time of the importing thread
(:func:`time.thread_time`, which other programs' load barely moves), only what a patch
changes:

* ``imports.matplotlib``: PyVista imported within
  :func:`app._compat.imports.first_picture_imports` (what the start-up does), then the
  import of what it deferred (what the plain path pays before the first picture);
* ``imports.pooch``, ``imports.mypy``: likewise, with ``pooch`` made a stand-in too (resp.
  mypy hidden: ``find_spec("mypy")`` is ``None``) as the start-up did before
  ``docs/compat.md`` deleted those two patches (restored here only to measure them), then
  the import of ``pooch`` (resp. ``mypy.nodes`` and ``mypy.plugin``);
* ``qtpy``: ``import pyvistaqt`` (PySide6 and PyVista imported before), with and without
  :func:`app._compat.qtpy.install`;
* ``pyside``: the first picture's imports (``app.gui.startup.FIRST_PICTURE_MODULES``, the
  other patches on) after PySide6, with and without :func:`app._compat.pyside.lighten`
  (PySide's per-import source scan as a read of the file).

The blit of ``app._compat.pyvistaqt`` is a cost of each view's first frame, on the GUI
thread: ``bench_gui_timeline.py`` reports that thread's CPU seconds from the hand-over to
the window shown. Results: ``docs/compat.md``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "benchmarks"))

from _common import cpu_name  # noqa: E402

DEFERRED_PART = """
import sys, time
from mesh_duality.app._compat import imports
{restore}
with imports.first_picture_imports():
    import pyvista, pyvista.plotting  # noqa
start = time.thread_time()
{late}
print(time.thread_time() - start)
"""
LATE = {"imports.matplotlib": "import matplotlib.pyplot, matplotlib.backends.backend_agg"}
DELETED = {
    # the deleted stand-in of pooch (PyVista imports it only to fetch a file by URL)
    "imports.pooch": ('imports.DEFERRED["pooch"] = ()', "import pooch"),
    # the deleted hiding of mypy (PyVista's typing helpers import mypy.nodes if found)
    "imports.mypy": (
        'sys.modules["mypy"] = None',
        'del sys.modules["mypy"]; import mypy.nodes, mypy.plugin',
    ),
}
"""Each deleted part: what restores it for the measurement, and what the plain path imports
before the first picture that it deferred."""
QTPY = """
import time
import PySide6.QtCore, PySide6.QtGui, PySide6.QtWidgets, PySide6.QtOpenGLWidgets  # noqa
import pyvista, pyvista.plotting  # noqa
from mesh_duality.app._compat import qtpy
start = time.thread_time()
{install}
import pyvistaqt  # noqa
print(time.thread_time() - start)
"""
PYSIDE = """
import importlib, sys, time
import PySide6.QtCore, PySide6.QtWidgets  # noqa
from mesh_duality.app.gui import startup
from mesh_duality.app._compat.imports import first_picture_imports


from mesh_duality.app._compat import pyside

{lighten}
start = time.thread_time()
with first_picture_imports():
    for name in startup.FIRST_PICTURE_MODULES:
        importlib.import_module(name)
print(time.thread_time() - start)
"""


def cases() -> dict[str, dict[str, str]]:
    """Each patch: the code timed with it (``on``) and on the plain path (``off``)."""
    out = {
        part: {
            "on": DEFERRED_PART.format(restore="", late="pass"),
            "off": DEFERRED_PART.format(restore="", late=late),
        }
        for part, late in LATE.items()
    }
    for part, (restore, late) in DELETED.items():
        out[part] = {
            "on": DEFERRED_PART.format(restore=restore, late="pass"),
            "off": DEFERRED_PART.format(restore=restore, late=late),
        }
    out["qtpy"] = {
        "on": QTPY.format(install="assert qtpy.install()"),
        "off": QTPY.format(install="pass"),
    }
    out["pyside"] = {
        "on": PYSIDE.format(lighten="assert pyside.lighten()"),
        "off": PYSIDE.format(lighten="pass"),
    }
    return out


def seconds(code: str) -> float:
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    env.pop("MESH_DUALITY_NO_COMPAT", None)
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    return float(out.stdout.split()[-1])


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=6)
    parser.add_argument("--only", nargs="*", default=None, help="patch names")
    args = parser.parse_args(argv)
    print(f"CPU: {cpu_name()}; {args.runs} runs each, interleaved; CPU seconds of one thread")
    for name, codes in cases().items():
        if args.only and name not in args.only:
            continue
        times: dict[str, list[float]] = {"on": [], "off": []}
        for _ in range(args.runs):
            for side, code in codes.items():
                times[side].append(seconds(code))
        on, off = (statistics.median(times[s]) for s in ("on", "off"))
        paired = statistics.median(b - a for a, b in zip(times["on"], times["off"], strict=True))
        spread = {s: ", ".join(f"{v:.3f}" for v in times[s]) for s in times}
        print(
            f"{name:>20}: with {on:.3f} s [{spread['on']}], plain {off:.3f} s "
            f"[{spread['off']}]; saves {off - on:+.3f} s (paired median {paired:+.3f} s)"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
