"""GUI fixtures: a real MainWindow under Xvfb (pytest-xvfb), closed after every test."""

from __future__ import annotations

import gc
import sys

import pytest


def _open_window(qtbot, tmp_path, **options):
    """A real MainWindow (``options`` as for it) with the default mesh open; closed once
    its background jobs have finished."""
    from PySide6.QtCore import QSettings

    from mesh_duality.app.gui.main_window import MainWindow

    settings = QSettings(str(tmp_path / "settings.ini"), QSettings.Format.IniFormat)
    win = MainWindow(settings, **options)
    win.confirm_discard = lambda: True  # tests never answer a blocking question
    qtbot.addWidget(win)
    win.show()
    qtbot.waitExposed(win)
    assert win.open_default()
    yield win
    win.runner.wait(30000)
    win.close()


@pytest.fixture
def window(qtbot, tmp_path):
    yield from _open_window(qtbot, tmp_path)


@pytest.fixture
def deferred_window(qtbot, tmp_path):
    """A window whose panels other than the first are built when first needed."""
    yield from _open_window(qtbot, tmp_path, defer_panels=True)


@pytest.fixture(autouse=True)
def no_guarded_exception():
    """An exception that a Qt-virtual guard turned into a dialog (app.gui.guard) fails the
    test like one pytest-qt catches; a test that raises on purpose clears ``reported``."""
    from mesh_duality.app.gui import guard

    guard.reported.clear()
    yield
    assert guard.reported == [], f"exceptions reported by app.gui.guard: {guard.reported}"


@pytest.fixture(autouse=True)
def no_interactor_survives():
    """Like pyvistaqt's own tests: every QtInteractor made in a test is closed by its end."""
    yield
    if "pyvistaqt" not in sys.modules:
        return
    from pyvistaqt import QtInteractor

    gc.collect()

    def open_interactor(o: object) -> bool:
        try:
            return isinstance(o, QtInteractor) and not o._closed
        except ReferenceError:  # a weak proxy whose object is gone (seen at the floors)
            return False

    alive = [o for o in gc.get_objects() if open_interactor(o)]
    assert alive == [], f"{len(alive)} QtInteractor(s) left open"


@pytest.fixture
def wait_jobs(qtbot):
    """Wait until the window's background jobs have delivered their results."""

    def wait(win, timeout=30000):
        qtbot.waitUntil(lambda: not win._running, timeout=timeout)

    return wait
