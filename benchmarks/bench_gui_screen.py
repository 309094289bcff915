"""Time a program from its start to pixels on the screen, the same way for every program.

Shared by ``bench_gui_startup.py`` and ``bench_gui_large.py``: one private Xvfb server
(1600×900×24, software OpenGL) for all runs; each run starts the program's process and
grabs the whole screen (Pillow's XCB grab) every ``period`` seconds (0.1 s: a grab takes
~40 ms of CPU, and a poller grabbing flat out would take one of a 2-core machine's cores
from the program it times), until the picture has not changed for ``settle`` seconds.
From the grabs:

* **first window**: the first grab that differs from the empty screen;
* **drawn**: the first grab equal to the final, settled picture (fewer than 2 % of the
  pixels differ: a status-bar text, a progress bar being hidden or a blinking cursor,
  about 1 % of the screen, does not count; a view's mesh, 5–15 %, does) — the time the
  user sees the mesh as it stays. (MeshLab shows the cow at ~0.6 s and clears its
  "Loading..." status line at ~1.3 s: with 0.3 % the clearing counted as the drawing.)
  With a ``ready`` test (a picture → bool, e.g. "the dual's
  colours are in the right-hand view", :func:`dual_drawn`), the screen counts as settled
  only once a grab passes it: a start-up window waiting for seconds is never taken for the
  final picture, and a run whose screen never passes is reported as not drawn.

Runs alternate between the programs (A B A B …) and medians are reported.
"""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

SCREEN = (1600, 900)
SAME_FRACTION = 0.02
NO_TCP = ("-nolisten", "tcp", "-noreset")
"""No TCP; and no server reset when the last client leaves (a program starting during a
reset cannot connect: Qt then aborts with "no Qt platform plugin could be initialized")."""


class Xvfb:
    """A private X server for the whole benchmark (``with Xvfb() as display:``).

    The server picks a free display number itself (``-displayfd``), so two benchmarks run
    at once never share a screen."""

    def __init__(self) -> None:
        self.display = ""
        self.process: subprocess.Popen | None = None

    def __enter__(self) -> str:
        w, h = SCREEN
        read_end, write_end = os.pipe()
        self.process = subprocess.Popen(
            ["Xvfb", "-displayfd", str(write_end), "-screen", "0", f"{w}x{h}x24", *NO_TCP],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            pass_fds=(write_end,),
        )
        os.close(write_end)
        with os.fdopen(read_end) as pipe:
            number = pipe.readline().strip()
        if not number.isdigit():
            raise RuntimeError("Xvfb did not start")
        self.display = f":{number}"
        time.sleep(0.3)
        return self.display

    def __exit__(self, *exc) -> None:
        if self.process is not None:
            self.process.terminate()
            self.process.wait(10)


def grab(display: str) -> np.ndarray:
    from PIL import ImageGrab

    return np.asarray(ImageGrab.grab(xdisplay=display))


def _differs(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.any(a != b, axis=-1).mean())


@dataclass
class ScreenRun:
    first_window: float | None
    drawn: float | None
    final: np.ndarray | None
    frames: list[tuple[float, np.ndarray]]
    changes: list[tuple[float, float]] = field(default_factory=list)
    """Each change of the picture: (seconds after start, fraction of pixels off the final)."""
    exit_code: int | None = None
    """The program's exit status if it ended by itself before the screen settled."""

    def timeline(self) -> str:
        return " ".join(f"{t:.2f}:{off:.3f}" for t, off in self.changes)


def time_program(
    argv: list[str],
    display: str,
    *,
    settle: float = 5.0,
    timeout: float = 90.0,
    env: dict | None = None,
    keep: tuple[float, ...] = (),
    period: float = 0.1,
    ready: Callable[[np.ndarray], bool] | None = None,
) -> ScreenRun:
    """Start ``argv`` on ``display``; poll the screen until it settles; kill the program.

    ``keep``: times (seconds after start) at which to keep a grab for inspection."""
    empty = grab(display)
    child_env = dict(os.environ, DISPLAY=display, **(env or {}))
    child_env.pop("WAYLAND_DISPLAY", None)
    start = time.perf_counter()
    errors = tempfile.TemporaryFile()
    process = subprocess.Popen(argv, env=child_env, stdout=subprocess.DEVNULL, stderr=errors)
    changes: list[tuple[float, np.ndarray]] = []  # each distinct picture and when it came
    frames: list[tuple[float, np.ndarray]] = []
    wanted = sorted(keep)
    last = empty
    last_change = start
    first_window = None
    ready_at = None  # when a grab first passed ``ready``
    exit_code = None
    try:
        while True:
            wait = period - (time.perf_counter() - start) % period
            time.sleep(wait)
            image = grab(display)
            now = time.perf_counter() - start
            if wanted and now >= wanted[0]:
                frames.append((now, image))
                wanted.pop(0)
            if first_window is None and not np.array_equal(image, empty):
                first_window = now
            if not np.array_equal(image, last):
                changes.append((now, image))
                last = image
                last_change = now
                if ready_at is None and (ready is None or ready(image)):
                    ready_at = now
            elif ready_at is not None and now - last_change >= settle:
                break
            if now > timeout:
                break
            if process.poll() is not None:
                exit_code = process.returncode
                break
    finally:
        process.kill()
        process.wait(10)
    time.sleep(0.5)  # the server clears the screen
    if exit_code is not None:
        errors.seek(0)
        tail = errors.read().decode(errors="replace").strip().splitlines()[-3:]
        print(f"    ({argv[0]} exited with {exit_code}: {' | '.join(tail)})")
    errors.close()
    if not changes or ready_at is None:
        return ScreenRun(first_window, None, None, frames, exit_code=exit_code)
    final = changes[-1][1]
    offs = [(t, _differs(img, final)) for t, img in changes]
    drawn = next(t for t, off in offs if off < SAME_FRACTION and t >= ready_at)
    return ScreenRun(first_window, drawn, final, frames, offs, exit_code)


def interleaved(
    programs: dict[str, list[str]],
    display: str,
    runs: int,
    ready: dict[str, Callable[[np.ndarray], bool]] | None = None,
    **kwargs,
) -> dict[str, list[ScreenRun]]:
    """A B A B …: ``runs`` runs of each program, alternating; ``ready[name]`` is that
    program's ready test (see :func:`time_program`)."""
    results: dict[str, list[ScreenRun]] = {name: [] for name in programs}
    for _ in range(runs):
        for name, argv in programs.items():
            test = (ready or {}).get(name)
            results[name].append(time_program(argv, display, ready=test, **kwargs))
    return results


def report(results: dict[str, list[ScreenRun]], timeline: bool = False) -> dict[str, float | None]:
    """Print each program's medians (and every run's screen changes with ``timeline``);
    return the median drawn times."""
    drawn = {}
    for name, runs in results.items():
        first = [r.first_window for r in runs]
        done = [r.drawn for r in runs]
        drawn[name] = median(done)
        print(
            f"{name:>13}: first window median {_fmt(median(first))} s {_fmt_all(first)}; "
            f"drawn median {_fmt(drawn[name])} s {_fmt_all(done)}"
        )
        if timeline:
            for r in runs:
                print(f"    exit {r.exit_code}; (s:fraction off the final) {r.timeline()}")
    return drawn


def _fmt(value: float | None) -> str:
    return "—" if value is None else f"{value:.2f}"


def _fmt_all(values) -> str:
    return "[" + ", ".join(_fmt(v) for v in values) + "]"


def median(values: list[float | None]) -> float | None:
    known = [v for v in values if v is not None]
    return statistics.median(known) if known else None


def meshlab() -> str | None:
    """The ``meshlab`` executable, or None (the comparison is then skipped with a line)."""
    return shutil.which("meshlab")


def _region(image: np.ndarray, box: tuple[float, float, float, float]) -> np.ndarray:
    """``box`` = (left, top, right, bottom) as fractions of the screen."""
    h, w = image.shape[:2]
    left, top, right, bottom = box
    return image[int(top * h) : int(bottom * h), int(left * w) : int(right * w), :3]


def dual_drawn(image: np.ndarray, fraction: float = 0.005) -> bool:
    """mesh-duality's window shows its dual: Table 1's saturated colours (red, blue, cyan…)
    in the middle of the right-hand view. Neither the start-up window (grey text on white)
    nor the primal (grey) has them, so this cannot pass before the last view is drawn."""
    region = _region(image, (0.55, 0.25, 0.95, 0.8)).astype(np.int16)
    saturated = region.max(axis=-1) - region.min(axis=-1) > 100
    return float(saturated.mean()) > fraction


def bare_mesh_drawn(image: np.ndarray, fraction: float = 0.01) -> bool:
    """``bare_qt_vtk_viewer.py``'s screen-sized view shows its light-grey mesh in the middle of
    the screen, on a dark blue background."""
    region = _region(image, (0.3, 0.3, 0.7, 0.7)).astype(np.int16)
    grey = (region.min(axis=-1) > 100) & (region.max(axis=-1) - region.min(axis=-1) < 25)
    return float(grey.mean()) > fraction


def meshlab_mesh_drawn(image: np.ndarray, fraction: float = 0.01) -> bool:
    """MeshLab's 3D area (left of its layer dialog, on a blue gradient) shows a light-grey
    mesh: pixels with r ≈ g ≈ b > 150 in the middle of the area."""
    region = _region(image, (0.05, 0.15, 0.35, 0.55)).astype(np.int16)
    grey = (region.min(axis=-1) > 150) & (region.max(axis=-1) - region.min(axis=-1) < 25)
    return float(grey.mean()) > fraction
