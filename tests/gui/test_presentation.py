"""Teaching mode: presentation mode hides the chrome and restores it exactly."""

from __future__ import annotations

import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QApplication

from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

pytestmark = pytest.mark.gui


def test_presentation_mode_enters_and_restores(window, qtbot):
    panel = window.panel(MeshPanel)
    app = QApplication.instance()
    font = app.font()
    background = panel.primal.plotter.renderer.GetBackground()
    prop = panel.dual_view.actors["dual faces"].GetProperty()
    sizes = (prop.GetPointSize(), prop.GetLineWidth())
    assert window.menuBar().isVisible() and window.statusBar().isVisible()
    window.presentation_action.trigger()  # F11
    qtbot.waitUntil(lambda: window.isFullScreen(), timeout=3000)
    assert not window.menuBar().isVisible()
    assert not window.statusBar().isVisible()
    assert window.property("presentation") is True
    assert panel.primal.plotter.renderer.GetBackground() == (0.0, 0.0, 0.0)
    assert app.font().pointSizeF() > 1.5 * font.pointSizeF()
    assert (prop.GetPointSize(), prop.GetLineWidth()) == (2 * sizes[0], 2 * sizes[1])
    # views stay on screen
    assert panel.primal.isVisible() and panel.dual_view.isVisible()
    qtbot.keyClick(window, Qt.Key.Key_Escape)
    qtbot.waitUntil(lambda: not window.isFullScreen(), timeout=3000)
    assert window.menuBar().isVisible() and window.statusBar().isVisible()
    assert app.font() == font
    assert panel.primal.plotter.renderer.GetBackground() == background
    assert (prop.GetPointSize(), prop.GetLineWidth()) == sizes
    assert window.styleSheet() == ""
    assert window.property("presentation") is False


def test_undo_and_f11_stay_reachable_with_the_menu_bar_hidden(window, qtbot):
    """Xvfb has no window manager, so the window is never active and QTest cannot fire
    shortcuts; check that the actions live on the window itself (not only in the hidden
    menus), with their keys, and that triggering them works in presentation mode."""
    panel = window.panel(MeshPanel)
    keys = {a.shortcut().toString() for a in window.actions()}
    assert {"Ctrl+Z", "Ctrl+Shift+Z", "F11"} <= keys
    window.presentation.enter()
    panel.show_normals.setChecked(True)
    window.history.watcher.flush()
    window.undo_action.trigger()
    assert panel.show_normals.isChecked() is False
    window.redo_action.trigger()
    assert panel.show_normals.isChecked() is True
    window.presentation_action.trigger()
    assert window.menuBar().isVisible()
    assert not window.presentation.active


def test_presentation_hides_side_panels_and_darkens_views_made_later(window, qtbot):
    from mesh_duality.app.gui.panels.noise_panel import NoisePanel

    window.info_dock.show()
    noise = window.panel(NoisePanel)
    assert not noise.view.is_created  # a tab never shown has no interactor yet
    window.presentation_action.trigger()
    qtbot.waitUntil(lambda: window.isFullScreen(), timeout=3000)
    assert not window.info_dock.isVisible() and not window.toolbar.isVisible()
    window.tabs.setCurrentWidget(noise)  # its views are made now, in presentation mode
    assert noise.view.is_created
    assert noise.view.plotter.renderer.GetBackground() == (0.0, 0.0, 0.0)
    window.presentation_action.trigger()
    qtbot.waitUntil(lambda: not window.isFullScreen(), timeout=3000)
    assert window.info_dock.isVisible() and window.toolbar.isVisible()
    assert noise.view.plotter.renderer.GetBackground() == (1.0, 1.0, 1.0)
