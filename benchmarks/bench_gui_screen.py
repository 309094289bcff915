"""Time a program from its start to pixels on the screen, the same way for every program.

Shared by ``bench_gui_startup.py`` and ``bench_gui_large.py``: one private Xvfb server
(1600×900×24, software OpenGL) for all runs; each run starts the program's process and
grabs the whole screen (Pillow's XCB grab) as fast as it can, until the picture has not
changed for ``settle`` seconds. From the grabs:

* **first window**: the first grab that differs from the empty screen;
* **drawn**: the first grab equal to the final, settled picture (fewer than 0.3 % of the
  pixels differ, so a status-bar text or a blinking cursor does not count) — the time the
  user sees the mesh as it stays.

Runs alternate between the programs (A B A B …) and medians are reported.
"""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

SCREEN = (1600, 900)
SAME_FRACTION = 0.003


class Xvfb:
    """A private X server for the whole benchmark (``with Xvfb() as display:``)."""

    def __init__(self, number: int = 87) -> None:
        self.display = f":{number}"
        self.process: subprocess.Popen | None = None

    def __enter__(self) -> str:
        w, h = SCREEN
        self.process = subprocess.Popen(
            ["Xvfb", self.display, "-screen", "0", f"{w}x{h}x24", "-nolisten", "tcp"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        for _ in range(100):
            if Path(f"/tmp/.X11-unix/X{self.display[1:]}").exists():
                break
            time.sleep(0.05)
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


def time_program(
    argv: list[str],
    display: str,
    *,
    settle: float = 5.0,
    timeout: float = 90.0,
    env: dict | None = None,
    keep: tuple[float, ...] = (),
) -> ScreenRun:
    """Start ``argv`` on ``display``; poll the screen until it settles; kill the program.

    ``keep``: times (seconds after start) at which to keep a grab for inspection."""
    empty = grab(display)
    child_env = dict(os.environ, DISPLAY=display, **(env or {}))
    child_env.pop("WAYLAND_DISPLAY", None)
    start = time.perf_counter()
    process = subprocess.Popen(
        argv, env=child_env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    changes: list[tuple[float, np.ndarray]] = []  # each distinct picture and when it came
    frames: list[tuple[float, np.ndarray]] = []
    wanted = sorted(keep)
    last = empty
    last_change = start
    first_window = None
    try:
        while True:
            image = grab(display)
            now = time.perf_counter() - start
            if wanted and now >= wanted[0]:
                frames.append((now, image))
                wanted.pop(0)
            if first_window is None and _differs(image, empty) > 0:
                first_window = now
            if _differs(image, last) > 0:
                changes.append((now, image))
                last = image
                last_change = now
            elif first_window is not None and now - last_change >= settle:
                break
            if now > timeout or process.poll() is not None:
                break
    finally:
        process.kill()
        process.wait(10)
    time.sleep(0.5)  # the server clears the screen
    if not changes:
        return ScreenRun(first_window, None, None, frames)
    final = changes[-1][1]
    drawn = next(t for t, img in changes if _differs(img, final) < SAME_FRACTION)
    return ScreenRun(first_window, drawn, final, frames)


def interleaved(
    programs: dict[str, list[str]], display: str, runs: int, **kwargs
) -> dict[str, list[ScreenRun]]:
    """A B A B …: ``runs`` runs of each program, alternating."""
    results: dict[str, list[ScreenRun]] = {name: [] for name in programs}
    for _ in range(runs):
        for name, argv in programs.items():
            results[name].append(time_program(argv, display, **kwargs))
    return results


def median(values: list[float | None]) -> float | None:
    known = [v for v in values if v is not None]
    return statistics.median(known) if known else None


def meshlab() -> str | None:
    """The ``meshlab`` executable, or None (the comparison is then skipped with a line)."""
    return shutil.which("meshlab")
