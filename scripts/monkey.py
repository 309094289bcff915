"""A seeded random-action driver of the real window (issue 32): the monkey.

    python scripts/monkey.py --seed 7 --minutes 15            # long mode (starts Xvfb)
    python scripts/monkey.py --seed 7 --replay 120            # the first 120 actions again

It builds the MainWindow as the tests do (tests/gui/conftest.py) and performs random
valid actions, chosen by a ``random.Random(seed)``: tab switches, slider drags, spin boxes,
check boxes, drop-down lists, file opens of good and broken files of ``tests/data`` and
``assets`` (30 % in the background, some while a job runs), undo/redo, resizes, camera
presets, presentation mode, lesson steps, session save and load, repair, Save result.

It fails on any Python exception (``sys.excepthook``, ``sys.unraisablehook``, and what
app.gui.guard turned into a dialog), any Qt warning (``qInstallMessageHandler``) or a
dialog that shows Python's own words; a crash ends the process. Between actions it
measures the event loop: a 10 ms timer records every gap between its ticks (an action
that blocks the GUI thread is a gap too). It prints the seed, the action log (so a failure
replays with ``--seed``/``--replay``), the gap distribution and the RSS at start and end.

``tests/gui/test_monkey.py`` runs it for ~60 s with two fixed seeds in the suite, with a
generous gap bound there (a busy machine must not fail it).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import random
import re
import sys
import tempfile
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data"
CAMERA = ("+X", "-X", "+Y", "-Y", "+Z", "-Z", "iso", "reset")
PYTHON_WORDS = re.compile(
    r"Traceback|\b(Value|Type|Key|Index|Attribute|Overflow|Runtime|System|ZeroDivision|"
    r"Recursion|Name|Assertion|Lookup)Error\b|KeyError"
)
"""A dialog with these words shows Python's own message: a bug, not a refused file."""
QT_NOISE = (
    # Xvfb has no window manager: Qt says it cannot honour full screen's size hints
    "This plugin does not support propagateSizeHints()",
    "QXcbConnection",
    # Qt 6.6 (the PySide6 floor) on its own painter's state while VTK's widget paints
    "QPainter::end: Painter ended with",
)
"""Qt messages that describe the headless display or Qt itself, not the program."""
LARGE_BYTES = 2_000_000
"""Good files above this size are left out (a render of a 10⁶-face file is bounded by the
README, not by the monkey)."""


def rss_mb() -> float:
    """The process's resident set size (MB)."""
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return float("nan")


def percentile(values: list[float], q: float) -> float:
    if not values:
        return float("nan")
    ordered = sorted(values)
    k = (len(ordered) - 1) * q
    lo, hi = math.floor(k), math.ceil(k)
    return ordered[lo] + (ordered[hi] - ordered[lo]) * (k - lo)


def mesh_files() -> tuple[list[Path], list[Path], list[Path]]:
    """(good, broken, repairable) files of tests/data and assets."""
    corpus = json.loads((DATA / "bad" / "CORPUS.json").read_text())
    good = [DATA / "bad" / e["file"] for e in corpus if e["valid"]]
    broken = [DATA / "bad" / e["file"] for e in corpus if not e["valid"]]
    repairable = [DATA / "bad" / e["file"] for e in corpus if not e["valid"] and e["repairable"]]
    for path in sorted((DATA / "io").iterdir()):
        if path.suffix in (".py",):
            continue
        (good if path.stem.startswith(("pyramid", "quad_pyramid")) else broken).append(path)
    for path in sorted((ROOT / "assets").glob("*.off")):
        if path.stat().st_size <= LARGE_BYTES:
            good.append(path)
    return good, broken, repairable


@dataclass
class Report:
    seed: int
    actions: list[str] = field(default_factory=list)
    failures: list[str] = field(default_factory=list)
    gaps: list[float] = field(default_factory=list)
    """Seconds between consecutive ticks of the 10 ms timer (all of them)."""
    long_gaps: list[tuple[float, str]] = field(default_factory=list)
    """Gaps over 0.5 s and the action they followed (or were inside)."""
    rss_start: float = float("nan")
    rss_end: float = float("nan")
    seconds: float = 0.0

    def summary(self) -> str:
        gaps = self.gaps
        over = sum(1 for g in gaps if g > 0.5)
        return (
            f"seed {self.seed}: {len(self.actions)} actions in {self.seconds:.0f} s; "
            f"event-loop gaps p50 {percentile(gaps, 0.5) * 1e3:.0f} ms, "
            f"p95 {percentile(gaps, 0.95) * 1e3:.0f} ms, p99 {percentile(gaps, 0.99) * 1e3:.0f} "
            f"ms, max {max(gaps, default=0) * 1e3:.0f} ms, {over} over 0.5 s; "
            f"RSS {self.rss_start:.0f} MB at start, {self.rss_end:.0f} MB at the end; "
            f"{len(self.failures)} failures"
        )


class Monkey:
    """Random valid actions on ``window`` with ``random.Random(seed)``."""

    def __init__(self, window, seed: int, workdir: Path, log=print) -> None:
        self.window = window
        self.rng = random.Random(seed)
        self.report = Report(seed)
        self.workdir = Path(workdir)
        self.log = log
        self.good, self.broken, self.repairable = mesh_files()
        self._last_tick: float | None = None
        self._last_action = "start"
        self._timer = None

    # ------------------------------------------------------------------ hooks
    def _install(self):
        from PySide6.QtCore import QTimer, QtMsgType, qInstallMessageHandler

        from mesh_duality.app.gui import guard

        report = self.report
        self._previous = (sys.excepthook, sys.unraisablehook)

        def excepthook(kind, value, tb):
            report.failures.append(
                "exception: " + "".join(traceback.format_exception(kind, value, tb))
            )

        def unraisable(info):
            text = "".join(
                traceback.format_exception(info.exc_type, info.exc_value, info.exc_traceback)
            )
            report.failures.append(f"unraisable ({info.err_msg}, {info.object!r}): {text}")

        def messages(kind, context, message):
            if kind == QtMsgType.QtDebugMsg or kind == QtMsgType.QtInfoMsg:
                return
            if any(noise in message for noise in QT_NOISE):
                return
            report.failures.append(f"Qt {kind.name}: {message}")

        sys.excepthook, sys.unraisablehook = excepthook, unraisable
        self._previous_handler = qInstallMessageHandler(messages)
        guard.reported.clear()
        self._timer = QTimer()
        self._timer.setInterval(10)
        self._timer.timeout.connect(self._tick)
        self._last_tick = None
        self._timer.start()

    def _uninstall(self) -> None:
        from PySide6.QtCore import qInstallMessageHandler

        if self._timer is not None:
            self._timer.stop()
        sys.excepthook, sys.unraisablehook = self._previous
        qInstallMessageHandler(self._previous_handler)

    def _tick(self) -> None:
        now = time.perf_counter()
        if self._last_tick is not None:
            gap = now - self._last_tick
            self.report.gaps.append(gap)
            if gap > 0.5:
                self.report.long_gaps.append((gap, self._last_action))
        self._last_tick = now

    # ------------------------------------------------------------------ running
    def wait(self, seconds: float) -> None:
        """Let the event loop run for ``seconds`` (jobs deliver, views paint)."""
        from PySide6.QtCore import QCoreApplication, QEventLoop

        end = time.perf_counter() + seconds
        while time.perf_counter() < end:
            QCoreApplication.processEvents(QEventLoop.ProcessEventsFlag.AllEvents, 20)
            time.sleep(0.002)

    def run(self, seconds: float | None = None, actions: int | None = None) -> Report:
        """Act until ``seconds`` have passed or ``actions`` were done; returns the report
        (its ``failures`` list is empty when the window survived everything)."""
        from mesh_duality.app.gui import guard

        self.report.rss_start = rss_mb()
        self._install()
        start = time.perf_counter()
        try:
            n = 0
            while True:
                if seconds is not None and time.perf_counter() - start >= seconds:
                    break
                if actions is not None and n >= actions:
                    break
                n += 1
                name, act = self._choose()
                self._last_action = f"{n} {name}"
                try:
                    description = act()
                except Exception:  # the monkey's own call raised: the window's API broke
                    description = name
                    self.report.failures.append(
                        f"action {n} ({name}) raised: {traceback.format_exc()}"
                    )
                self._last_action = f"{n} {description}"
                line = f"{n:5d} {time.perf_counter() - start:7.1f}s {description}"
                self.report.actions.append(line)
                self.log(line)
                self._check_dialog(n)
                if guard.reported:
                    self.report.failures.extend(f"guard: {m}" for m in guard.reported)
                    guard.reported.clear()
                if self.report.failures:
                    break
                self.wait(self.rng.choice((0.0, 0.02, 0.05, 0.1, 0.3)))
            self._settle()
        finally:
            self._uninstall()
            self.report.seconds = time.perf_counter() - start
            self.report.rss_end = rss_mb()
        return self.report

    def _settle(self) -> None:
        """Let running jobs finish (their results are delivered and shown)."""
        deadline = time.perf_counter() + 60
        while self.window._running and time.perf_counter() < deadline:
            self.wait(0.05)
        self._close_dialogs()

    def _check_dialog(self, n: int) -> None:
        box = self.window.error_dialog
        if box is not None and box.isVisible():
            text = box.text()
            if PYTHON_WORDS.search(text):
                self.report.failures.append(
                    f"action {n}: a dialog with Python's words: {box.windowTitle()}: {text}"
                )
            self.report.actions.append(f"       dialog: {box.windowTitle()}: {text[:160]}")
        self._close_dialogs()

    def _close_dialogs(self) -> None:
        from PySide6.QtWidgets import QMessageBox

        for box in self.window.findChildren(QMessageBox):
            if box.isVisible():
                box.close()

    # ------------------------------------------------------------------ actions
    def _choose(self):
        pool = [
            (8, "tab", self.switch_tab),
            (10, "slider", self.drag_slider),
            (8, "spin", self.spin_box),
            (6, "check", self.toggle_check_box),
            (5, "combo", self.choose_combo),
            (6, "open", self.open_file),
            (2, "open under a job", self.open_under_a_job),
            (4, "undo/redo", self.undo_redo),
            (3, "resize", self.resize),
            (4, "camera", self.camera_preset),
            (1, "presentation", self.presentation),
            (4, "lesson", self.lesson_step),
            (2, "session", self.session),
            (2, "repair", self.repair),
            (2, "save result", self.save_result),
            (3, "run", self.run_current),
        ]
        weights = [w for w, _, _ in pool]
        _, name, act = self.rng.choices(pool, weights=weights)[0]
        return name, act

    def _current(self):
        return self.window.current_panel()

    def _widgets(self, kind):
        panel = self._current()
        if panel is None:
            return []
        found = [w for w in panel.findChildren(kind) if w.isVisible() and w.isEnabled()]
        found.sort(key=lambda w: (w.objectName(), type(w).__name__, w.x(), w.y()))
        return found

    def switch_tab(self) -> str:
        tabs = self.window.tabs
        index = self.rng.randrange(tabs.count())
        tabs.setCurrentIndex(index)
        return f"tab {tabs.tabText(index)!r}"

    def drag_slider(self) -> str:
        from PySide6.QtWidgets import QAbstractSlider, QScrollBar

        sliders = [s for s in self._widgets(QAbstractSlider) if not isinstance(s, QScrollBar)]
        if not sliders:
            return "slider: none"
        slider = self.rng.choice(sliders)
        lo, hi = slider.minimum(), slider.maximum()
        steps = self.rng.randint(1, 6)
        values = [self.rng.randint(lo, hi) for _ in range(steps)]
        from shiboken6 import isValid

        name = _name(slider)
        slider.setSliderDown(True)
        for i, value in enumerate(values):
            slider.setValue(value)
            self.wait(0.01)
            if not isValid(slider):  # a job's result rebuilt the tab's sliders mid-drag
                return f"slider {name} -> {values[: i + 1]} (rebuilt under the drag)"
        slider.setSliderDown(False)
        return f"slider {name} -> {values}"

    def spin_box(self) -> str:
        from PySide6.QtWidgets import QAbstractSpinBox, QDoubleSpinBox, QSpinBox

        boxes = [
            b for b in self._widgets(QAbstractSpinBox) if isinstance(b, QSpinBox | QDoubleSpinBox)
        ]
        if not boxes:
            return "spin: none"
        box = self.rng.choice(boxes)
        if isinstance(box, QSpinBox):
            value = self.rng.randint(box.minimum(), box.maximum())
        else:
            lo, hi = box.minimum(), box.maximum()
            if lo > 0 and hi / lo > 1e3:  # a scientific box: a log-uniform value
                value = math.exp(self.rng.uniform(math.log(lo), math.log(hi)))
            else:
                value = self.rng.uniform(lo, hi)
        box.setValue(value)
        return f"spin {_name(box)} -> {value:.6g}"

    def toggle_check_box(self) -> str:
        from PySide6.QtWidgets import QCheckBox

        boxes = self._widgets(QCheckBox)
        if not boxes:
            return "check: none"
        box = self.rng.choice(boxes)
        box.click()
        return f"check {box.text()!r} -> {box.isChecked()}"

    def choose_combo(self) -> str:
        from PySide6.QtWidgets import QComboBox

        combos = [c for c in self._widgets(QComboBox) if c.count() > 1]
        if not combos:
            return "combo: none"
        combo = self.rng.choice(combos)
        index = self.rng.randrange(combo.count())
        combo.setCurrentIndex(index)
        return f"combo {_name(combo)} -> {combo.itemText(index)!r}"

    def open_file(self) -> str:
        pool = self.good if self.rng.random() < 0.5 else self.broken
        path = self.rng.choice(pool)
        background = self.rng.random() < 0.3
        ok = self.window.open_mesh(path, background=background)
        where = "background" if background else "foreground"
        return f"open {path.relative_to(ROOT)} ({where}) -> {ok}"

    def open_under_a_job(self) -> str:
        started = self.run_current()
        path = self.rng.choice(self.good)
        ok = self.window.open_mesh(path, background=self.rng.random() < 0.5)
        return f"{started}; then open {path.relative_to(ROOT)} -> {ok}"

    def undo_redo(self) -> str:
        history = self.window.history
        if self.rng.random() < 0.5:
            return f"undo -> {history.undo()}"
        return f"redo -> {history.redo()}"

    def resize(self) -> str:
        w, h = self.rng.randint(700, 1700), self.rng.randint(500, 1000)
        if not self.window.presentation.active:
            self.window.resize(w, h)
        return f"resize {w}x{h}"

    def camera_preset(self) -> str:
        name = self.rng.choice(CAMERA)
        if name == "reset":
            self.window.reset_camera()
        else:
            self.window.view_preset(name)
        return f"camera {name}"

    def presentation(self) -> str:
        self.window.presentation.toggle()
        return f"presentation -> {self.window.presentation.active}"

    def lesson_step(self) -> str:
        from mesh_duality.app.gui.panels.learn_panel import LearnPanel

        learn = self.window.panel(LearnPanel)
        if learn.lesson is None:
            self.window.tabs.setCurrentWidget(learn)
            return "lesson: shown"
        choice = self.rng.random()
        if choice < 0.5:
            learn.next_step()
            return f"lesson next -> step {learn.index + 1}"
        if choice < 0.75:
            learn.previous_step()
            return f"lesson previous -> step {learn.index + 1}"
        index = self.rng.randrange(len(learn.lesson.steps))
        return f"lesson go to {index + 1} -> {learn.go_to(index)}"

    def session(self) -> str:
        path = self.workdir / "monkey-session.json"
        if self.rng.random() < 0.5 or not path.exists():
            return f"session save -> {self.window.save_session(path)}"
        hostile = sorted((DATA / "hostile" / "sessions").glob("*.json"))
        if hostile and self.rng.random() < 0.3:
            path = self.rng.choice(hostile)
        return f"session open {path.name} -> {self.window.open_session(path)}"

    def repair(self) -> str:
        path = self.rng.choice(self.repairable)
        return f"repair {path.name} -> {self.window.repair_and_open(path)}"

    def save_result(self) -> str:
        suffix = self.rng.choice((".ply", ".npz", ".obj"))
        path = self.workdir / f"result{suffix}"
        return f"save result {suffix} -> {self.window.save_result(path)}"

    def run_current(self) -> str:
        panel = self._current()
        run = getattr(panel, "run", None)
        if panel is None or not callable(run) or self.window.document.mesh is None:
            return "run: nothing"
        run()
        return f"run {type(panel).__name__}"


def _name(widget) -> str:
    """A widget by its owner's attribute name when it has one (``step_slider``)."""
    parent = widget.parent()
    while parent is not None:
        for key, value in vars(parent).items():
            if value is widget:
                return key
        parent = parent.parent()
    return widget.objectName() or type(widget).__name__


def make_window(settings_path: Path):
    """A MainWindow as tests/gui/conftest.py makes it (the default mesh open)."""
    from PySide6.QtCore import QSettings

    from mesh_duality.app.gui.main_window import MainWindow

    settings = QSettings(str(settings_path), QSettings.Format.IniFormat)
    window = MainWindow(settings)
    window.confirm_discard = lambda: True  # the monkey never answers a blocking question
    window.show()
    return window


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seed", type=int, action="append", help="repeat for several runs")
    parser.add_argument("--minutes", type=float, default=10.0, help="per seed")
    parser.add_argument("--replay", type=int, help="stop after this many actions")
    parser.add_argument("--json", type=Path, help="write the reports here")
    parser.add_argument("--quiet", action="store_true", help="no action log while running")
    args = parser.parse_args(argv)
    seeds = args.seed or [20251224]
    if not os.environ.get("DISPLAY") and not os.environ.get("MONKEY_NO_XVFB"):
        os.execvp(
            "xvfb-run",
            ["xvfb-run", "-a", "-s", "-screen 0 1920x1080x24", sys.executable, *sys.argv],
        )
    from PySide6.QtWidgets import QApplication

    from mesh_duality.app._compat import numba_startup

    numba_startup.install()
    app = QApplication.instance() or QApplication(sys.argv[:1])
    app.setApplicationName("mesh-duality-monkey")
    reports = []
    status = 0
    for seed in seeds:
        with tempfile.TemporaryDirectory(prefix="monkey-") as tmp:
            window = make_window(Path(tmp) / "settings.ini")
            monkey = Monkey(window, seed, Path(tmp))
            monkey.wait(1.0)
            assert window.open_default()
            monkey.wait(1.0)
            log = (lambda line: None) if args.quiet else (lambda line: print(line, flush=True))
            monkey.log = log
            print(f"monkey: seed {seed}", flush=True)
            report = monkey.run(
                seconds=None if args.replay else args.minutes * 60, actions=args.replay
            )
            window.runner.wait(30000)
            window.close()
            window.deleteLater()
            monkey.wait(0.5)
        print(report.summary(), flush=True)
        for failure in report.failures:
            print(f"FAILURE (seed {seed}): {failure}", flush=True)
            status = 1
        if report.failures and args.quiet:
            print("\n".join(report.actions[-40:]))
        buckets = [0.05, 0.1, 0.25, 0.5, 1.0, 2.0]
        counts = [sum(1 for g in report.gaps if g > b) for b in buckets]
        print(
            "gaps over " + ", ".join(f"{b:g} s: {c}" for b, c in zip(buckets, counts, strict=True)),
            flush=True,
        )
        for gap, what in sorted(report.long_gaps, reverse=True)[:10]:
            print(f"  gap {gap:.2f} s at action {what}", flush=True)
        reports.append(
            {
                "seed": seed,
                "actions": len(report.actions),
                "seconds": report.seconds,
                "gap_p50": percentile(report.gaps, 0.5),
                "gap_p95": percentile(report.gaps, 0.95),
                "gap_p99": percentile(report.gaps, 0.99),
                "gap_max": max(report.gaps, default=0.0),
                "gaps_over": dict(zip(map(str, buckets), counts, strict=True)),
                "rss_start_mb": report.rss_start,
                "rss_end_mb": report.rss_end,
                "failures": report.failures,
                "longest_gaps": [
                    f"{g:.2f} s at {what}"
                    for g, what in sorted(report.long_gaps, reverse=True)[:15]
                ],
            }
        )
    if args.json:
        args.json.write_text(json.dumps(reports, indent=2))
    return status


if __name__ == "__main__":
    sys.exit(main())
