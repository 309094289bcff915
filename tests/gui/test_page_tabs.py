"""PageTabs: a page's text change repaints that text, not the whole tab widget."""

from __future__ import annotations

import pytest

from tests.gui.paint_log import PaintLog

pytestmark = pytest.mark.gui


def _tabs(qtbot, cls):
    from PySide6.QtWidgets import QLabel, QPushButton, QVBoxLayout, QWidget

    widget = cls()
    page = QWidget()
    layout = QVBoxLayout(page)
    page.label = QLabel("short")
    page.button = QPushButton("a button")
    layout.addWidget(page.label)
    layout.addWidget(page.button)
    widget.addTab(page, "first")
    widget.addTab(QLabel("second page"), "second")
    widget.page = page
    qtbot.addWidget(widget)
    widget.resize(400, 300)
    widget.show()
    qtbot.waitExposed(widget)
    qtbot.wait(100)
    return widget


@pytest.fixture
def tabs(qtbot):
    from mesh_duality.app.gui.page_tabs import PageTabs

    return _tabs(qtbot, PageTabs)


@pytest.mark.parametrize("kind", ["QTabWidget", "PageTabs"])
def test_a_label_change_repaints_the_label_not_its_neighbours(qtbot, kind):
    """QTabWidget repaints a whole page (the button too) when a label of it changes text:
    the label's layout request reaches the tab widget; PageTabs repaints the label alone."""
    from PySide6 import QtWidgets
    from PySide6.QtCore import QCoreApplication

    from mesh_duality.app.gui import page_tabs

    tabs = _tabs(qtbot, getattr(page_tabs, kind, None) or getattr(QtWidgets, kind))
    page = tabs.page
    label_paints, button_paints = PaintLog(page.label), PaintLog(page.button)
    page.label.setText("shirt")  # (the same size: nothing moves)
    qtbot.waitUntil(lambda: label_paints.count >= 1, timeout=2000)
    # the page's repaint, if any, comes in the same pass as the label's, or from a request
    # already posted: deliver those (a check for "not painted" after a positive event and
    # the posted events, not after a fixed wait)
    for _ in range(3):
        QCoreApplication.sendPostedEvents()
        QtWidgets.QApplication.processEvents()
    if kind == "QTabWidget":
        assert button_paints.count >= 1
    else:
        assert button_paints.count == 0
        assert tabs.skipped_layouts >= 1


def test_a_resize_and_a_larger_page_minimum_still_lay_out(tabs, qtbot):
    tabs.resize(500, 360)
    qtbot.waitUntil(lambda: tabs.page.width() > 400, timeout=2000)
    before = tabs.minimumSizeHint()
    tabs.page.setMinimumSize(450, 320)
    qtbot.waitUntil(lambda: tabs.minimumSizeHint().height() > before.height(), timeout=2000)
    assert tabs.minimumSizeHint().width() >= 450
    tabs.setCurrentIndex(1)
    qtbot.waitUntil(lambda: tabs.currentWidget().isVisible(), timeout=2000)
    assert tabs.currentWidget().width() == tabs.page.width()
