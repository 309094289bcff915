"""The window never dies (issue 32): RSS over 200 opens in one window.

    python benchmarks/bench_gui_opens.py [--opens 200]      # starts Xvfb when needed

Builds the MainWindow as the tests do and opens ``--opens`` files one after another,
cycling through the shipped assets (up to 2 MB: the 10⁶-face renders are bounded by the
README, not here) and the good meshes of ``tests/data``, each shown before the next
(every second one in the background, as File → Open does for a large file). Prints the
process's RSS at the start (default mesh open), after the first round through the files
(warm-up), and after 50, 100 and 200 opens, with the growth after the warm-up in MB and
per cent; the peer is the same window's own first round (a leak grows with the opens,
caches do not). Also prints the time per open.
"""

from __future__ import annotations

import argparse
import gc
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))


def rss_mb() -> float:
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return float("nan")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--opens", type=int, default=200)
    parser.add_argument(
        "--tabs",
        action="store_true",
        help="two meshes in turn (cow, elk), and every tab shown after each open (its jobs "
        "run and its charts are drawn)",
    )
    args = parser.parse_args(argv)
    if not os.environ.get("DISPLAY"):
        os.execvp(
            "xvfb-run",
            ["xvfb-run", "-a", "-s", "-screen 0 1920x1080x24", sys.executable, *sys.argv],
        )
    from PySide6.QtCore import QCoreApplication, QEventLoop, QSettings
    from PySide6.QtWidgets import QApplication

    from mesh_duality.app._compat import numba_startup

    numba_startup.install()
    _app = QApplication.instance() or QApplication(sys.argv[:1])  # (kept alive)
    import monkey  # scripts/monkey.py: the same file lists

    from mesh_duality.app.gui.main_window import MainWindow

    good, _broken, _repairable = monkey.mesh_files()
    files = sorted(set(good), key=lambda p: (p.parent.name, p.name))
    if args.tabs:
        files = [ROOT / "assets" / "cow.off", ROOT / "assets" / "elk.off"]

    def wait(seconds: float) -> None:
        end = time.perf_counter() + seconds
        while time.perf_counter() < end:
            QCoreApplication.processEvents(QEventLoop.ProcessEventsFlag.AllEvents, 20)
            time.sleep(0.002)

    def settle(window) -> None:
        while window._running:
            wait(0.02)
        wait(0.05)

    cpu = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
    model = next(
        (ln.split(":", 1)[1].strip() for ln in cpu.splitlines() if "Model name" in ln), "?"
    )
    print(f"CPU: {model}, {os.cpu_count()} cores; {len(files)} files in the cycle")
    with tempfile.TemporaryDirectory() as tmp:
        window = MainWindow(QSettings(str(Path(tmp) / "s.ini"), QSettings.Format.IniFormat))
        window.confirm_discard = lambda: True
        window.show()
        wait(1.0)
        assert window.open_default()
        settle(window)
        gc.collect()
        marks = {"start": rss_mb()}
        times = []
        failed = 0
        for n in range(1, args.opens + 1):
            path = files[(n - 1) % len(files)]
            start = time.perf_counter()
            if not window.open_mesh(path, background=n % 2 == 0):
                failed += 1
                box = window.error_dialog
                print(f"  open {n} {path.name} refused: {box.text() if box else '?'}")
                if box is not None:
                    box.close()
            settle(window)
            if args.tabs:
                for index in range(window.tabs.count()):
                    window.tabs.setCurrentIndex(index)
                    settle(window)
                window.tabs.setCurrentIndex(0)
            times.append(time.perf_counter() - start)
            if n == len(files) or n in (10, 20, 50, 100, 200) or n == args.opens:
                gc.collect()
                marks[f"after {n}"] = rss_mb()
                print(f"  after {n} opens: RSS {marks[f'after {n}']:.0f} MB", flush=True)
        window.runner.wait(30000)
        window.close()
    warm = marks[f"after {len(files)}"]
    last = marks[f"after {args.opens}"]
    times.sort()
    print(
        f"RSS start {marks['start']:.0f} MB; after the first round ({len(files)} opens) "
        f"{warm:.0f} MB; "
        + "; ".join(f"{k} {v:.0f} MB" for k, v in marks.items() if k.startswith("after"))
        + f"; growth after the warm-up {last - warm:+.0f} MB ({(last - warm) / warm * 100:+.1f} %)"
    )
    print(
        f"open + show: median {times[len(times) // 2] * 1e3:.0f} ms, "
        f"max {times[-1] * 1e3:.0f} ms; {failed} refused"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
