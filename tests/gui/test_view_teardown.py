"""A closed view leaves no Python wrapper registered for a Qt object that Qt deletes.

Each view's OpenGL context draws on a surface (a ``QSurface``, not a QObject) that Qt
deletes with the widget, without telling shiboken. A wrapper still registered for it after
the window is gone is one whose address a later Qt object can take: at PySide 6.6 such an
object came back to Python as a ``QSurface`` (a new window's ``QAction``, its
``QOpenGLContext``)."""

from __future__ import annotations

import pytest
import shiboken6

pytestmark = pytest.mark.gui


def _views(win):
    return [view for panel in win.panels for view in panel.views if view._plotter is not None]


def test_closing_the_window_lets_go_of_every_surface_wrapper(window, qtbot):
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    window.tabs.setCurrentWidget(window.panel(MeshPanel))
    shown = [view for view in _views(window) if view.plotter.context() is not None]
    assert len(shown) >= 2  # the primal and the dual view have drawn
    surfaces = [view.plotter.context().surface() for view in shown]
    assert all(shiboken6.isValid(s) for s in surfaces)
    window.close()
    assert [shiboken6.isValid(s) for s in surfaces] == [False] * len(surfaces)
