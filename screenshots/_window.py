"""What the screenshot scripts share: the real main window at 1600×900 with fresh settings,
the ``--extra DIR`` option, a step that saves the window, and the timed steps that drive it."""

from __future__ import annotations

import os
import sys
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path

os.environ.setdefault("QT_API", "pyside6")

from PySide6.QtCore import QSettings, QTimer
from PySide6.QtWidgets import QApplication

Step = Callable[[], object]


def open_window(open_default: bool = True):
    """``(app, window)``: a shown MainWindow, on the default mesh unless ``open_default`` is
    False; exits with status 1 if the default mesh does not open. View → Anti-aliasing is
    on, as a graphics card has it by default (software OpenGL, where these shots are made,
    has it off by default: :mod:`app.gui.anti_aliasing`)."""
    from mesh_duality.app.gui.main_window import MainWindow

    app = QApplication.instance() or QApplication(sys.argv[:1])
    settings = QSettings(str(scratch_dir() / "settings.ini"), QSettings.Format.IniFormat)
    settings.setValue("view/anti_aliasing", True)
    window = MainWindow(settings)
    window.resize(1600, 900)
    window.show()
    if open_default and not window.open_default():
        sys.exit("the default mesh did not open")
    return app, window


def scratch_dir() -> Path:
    """A fresh temporary directory (settings, meshes written for a shot)."""
    return Path(tempfile.mkdtemp(prefix="md-shots-"))


def extra_dir(argv: Sequence[str]) -> Path | None:
    """The DIR of ``--extra DIR`` (created), where the extra shots go; None without it."""
    if "--extra" not in argv:
        return None
    extra = Path(argv[list(argv).index("--extra") + 1])
    extra.mkdir(parents=True, exist_ok=True)
    return extra


def save_window(app, window, path: Path) -> None:
    """Wait for the background jobs (30 s at most), let Qt deliver them, save the window."""
    window.runner.wait(30000)
    app.processEvents()
    window.grab().save(str(path))


def shot(app, window, path: Path, remark: Callable[[], str] | None = None) -> Step:
    """A step that saves the window to ``path`` and prints ``wrote PATH`` (and ``remark()``)."""

    def action() -> None:
        save_window(app, window, path)
        print(f"wrote {path}" + (remark() if remark is not None else ""))

    return action


def show_panel(window, panel_class):
    """The window's panel of ``panel_class``, its tab made the current one."""
    panel = window.panel(panel_class)
    window.tabs.setCurrentWidget(panel)
    return panel


def run_steps(app, window, steps: Sequence[Step], interval_ms: int) -> None:
    """Run ``steps`` one every ``interval_ms`` in the event loop, then close the window
    (without asking about changes) and return."""

    def close() -> None:
        window.document.modified = False
        window.confirm_discard = lambda: True
        window.close()
        app.quit()

    for i, action in enumerate([*steps, close]):
        QTimer.singleShot(interval_ms * (i + 1), action)
    app.exec()
