"""No exception crosses a Qt virtual (issue 32): an exception raised inside each kind of
Python override Qt calls (an application-wide event filter, showEvent, resizeEvent,
event(), a slot) becomes the error dialog and a log line, and the window lives on."""

from __future__ import annotations

import sys

import pytest
from PySide6.QtCore import QEvent, QObject, Qt, Signal
from PySide6.QtWidgets import QApplication

pytestmark = pytest.mark.gui


def _assert_reported(window, where: str, text: str) -> None:
    from mesh_duality.app.gui import guard

    expected = f"{where} failed: RuntimeError: {text}"
    assert expected in guard.reported
    assert window.error_dialog is not None and window.error_dialog.isVisible()
    assert window.error_dialog.text() == expected
    assert window.error_dialog.windowTitle() == "Unexpected error"
    assert expected in window.log_dock.text.toPlainText()
    guard.reported.clear()  # (raised on purpose)


def _window_lives_on(window, qtbot) -> None:
    """The window still answers: a tab switch, a repaint, the event loop."""
    assert window.isVisible()
    window.error_dialog.close()
    index = (window.tabs.currentIndex() + 1) % window.tabs.count()
    window.tabs.setCurrentIndex(index)
    qtbot.wait(50)
    assert window.tabs.currentIndex() == index
    window.tabs.setCurrentIndex(0)
    window.repaint()


def _boom(text):
    def raise_(*_args, **_kwargs):
        raise RuntimeError(text)

    return raise_


def test_the_application_wide_filter_of_presentation_mode(window, qtbot, monkeypatch):
    """The filter that took the window down (a segfault in libshiboken6)."""
    presentation = window.presentation
    presentation.enter()
    try:
        monkeypatch.setattr(presentation, "leave", _boom("leave broke"))
        qtbot.keyClick(window.tabs, Qt.Key.Key_Escape)
        _assert_reported(window, "PresentationMode.eventFilter", "leave broke")
        # other events still pass the filter: the window answers
        qtbot.keyClick(window.tabs, Qt.Key.Key_Right)
        assert window.isVisible() and presentation.active
    finally:
        monkeypatch.undo()
        presentation.leave()
    _window_lives_on(window, qtbot)


def test_show_event_of_a_tab(window, qtbot, monkeypatch):
    from mesh_duality.app.gui.panels.inspector_panel import InspectorPanel

    page = window.panel(InspectorPanel)
    page._stale = "mesh"
    monkeypatch.setattr(page, "on_mesh_changed", _boom("the tab could not draw"))
    window.tabs.setCurrentWidget(page)
    assert window.tabs.currentWidget() is page
    _assert_reported(window, "Panel.showEvent", "the tab could not draw")
    monkeypatch.undo()
    _window_lives_on(window, qtbot)


def test_resize_event(window, qtbot, monkeypatch):
    from mesh_duality.app.gui.panels.claims_panel import ClaimsPanel

    page = window.panel(ClaimsPanel)
    window.tabs.setCurrentWidget(page)
    qtbot.wait(50)
    monkeypatch.setattr(page, "_fit_rows", _boom("rows could not fit"))
    window.resize(window.width() - 120, window.height() - 60)
    qtbot.waitUntil(lambda: window.error_dialog is not None and window.error_dialog.isVisible())
    _assert_reported(window, "ClaimsPanel.resizeEvent", "rows could not fit")
    monkeypatch.undo()
    _window_lives_on(window, qtbot)


def test_event(window, qtbot, monkeypatch):
    monkeypatch.setattr(window.tabs, "_layout_key", _boom("no layout key"))
    handled = QApplication.sendEvent(window.tabs, QEvent(QEvent.Type.LayoutRequest))
    assert handled is False
    _assert_reported(window, "PageTabs.event", "no layout key")
    monkeypatch.undo()
    _window_lives_on(window, qtbot)


class _Emitter(QObject):
    fired = Signal()


def test_a_slot_connected_to_a_signal(window, qtbot):
    from mesh_duality.app.gui import guard

    previous = guard.install_excepthook()
    try:
        emitter = _Emitter()

        def slot():
            raise RuntimeError("the slot broke")

        emitter.fired.connect(slot)
        emitter.fired.emit()
        qtbot.wait(10)
    finally:
        sys.excepthook = previous
    _assert_reported(window, "slot", "the slot broke")
    _window_lives_on(window, qtbot)


def test_a_report_that_repeats_shows_one_dialog(window, qtbot):
    from mesh_duality.app.gui import guard

    for _ in range(3):
        guard.report(RuntimeError("again"), "A paint handler")
    dialogs = [w for w in window.findChildren(type(window.error_dialog)) if w.isVisible()]
    assert len(dialogs) == 1
    assert guard.reported.count("A paint handler failed: RuntimeError: again") == 3
    guard.reported.clear()
