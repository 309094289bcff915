"""Presentation mode ("Teaching mode"): full screen, large fonts, projector colours.

Entering hides the menu, status and tool bars, sets a large application font and a dark
high-contrast style sheet, turns the 3D views' backgrounds black and thickens points and
lines. Everything changed is remembered first, so leaving (Esc or F11) restores it exactly.
Panels may react to the window's ``presentation`` property (e.g. hide their controls).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from PySide6.QtCore import QEvent, QObject, Qt
from PySide6.QtWidgets import QApplication, QToolBar, QWidget

from .guard import qt_virtual

if TYPE_CHECKING:
    from .main_window import MainWindow

FONT_SCALE = 1.6
SIZE_SCALE = 2.0
"""Point sizes and line widths are multiplied by this."""
BACKGROUND = (0.0, 0.0, 0.0)
DARK = 0.25
LIGHT = (0.95, 0.95, 0.95)
"""Actors darker than ``DARK`` (relative luminance) are drawn in ``LIGHT`` on the black."""
STYLE = """
QWidget { background-color: #111111; color: #f5f5f5; }
QLabel#viewTitle { color: #ffd54f; font-weight: bold; }
QTabBar::tab { background: #222222; color: #f5f5f5; padding: 8px 18px; }
QTabBar::tab:selected { background: #ffd54f; color: #000000; }
QCheckBox::indicator { width: 16px; height: 16px; border: 2px solid #f5f5f5; }
QCheckBox::indicator:checked { background: #ffd54f; }
QPushButton, QComboBox, QSpinBox, QDoubleSpinBox {
    background-color: #222222; color: #ffffff; border: 1px solid #888888; }
"""
"""Light text on near-black, one bright accent: readable on a projector."""


class PresentationMode(QObject):
    """Toggles presentation mode on ``window`` and restores the previous look on leave."""

    def __init__(self, window: MainWindow) -> None:
        super().__init__(window)
        self.window = window
        self.active = False
        self._saved: dict = {}

    def toggle(self) -> None:
        if self.active:
            self.leave()
        else:
            self.enter()

    def enter(self) -> None:
        if self.active:
            return
        w = self.window
        app = QApplication.instance()
        toolbars = w.findChildren(QToolBar)
        views = self._views()
        self._saved = {
            "state": w.windowState(),
            "menu": w.menuBar().isVisible(),
            "status": w.statusBar().isVisible(),
            "toolbars": [(t, t.isVisible()) for t in toolbars],
            "docks": [(d, d.isVisible()) for d in self._side_docks()],
            "font": app.font(),
            "sheet": w.styleSheet(),
            "backgrounds": [(v, v.plotter.renderer.GetBackground()) for v in views],
            "props": [
                (prop, prop.GetPointSize(), prop.GetLineWidth(), prop.GetColor())
                for v in views
                for prop in self._props(v)
            ],
        }
        w.menuBar().hide()
        w.statusBar().hide()
        for t in toolbars:
            t.hide()
        for d in self._side_docks():
            d.hide()
        font = app.font()
        size = max(font.pointSizeF(), 9.0) * FONT_SCALE
        font.setPointSizeF(size)
        app.setFont(font)
        w.setStyleSheet(STYLE + f"QWidget {{ font-size: {size:.1f}pt; }}")
        for v in views:
            v.plotter.renderer.SetBackground(*BACKGROUND)
        for prop, point, line, colour in self._saved["props"]:
            prop.SetPointSize(point * SIZE_SCALE)
            prop.SetLineWidth(line * SIZE_SCALE)
            if _luminance(colour) < DARK:
                prop.SetColor(*LIGHT)  # black points / lines would vanish on black
        w.setProperty("presentation", True)
        w.showFullScreen()
        QApplication.instance().installEventFilter(self)  # Esc from any focused widget
        self.active = True
        w.cameras.render_all()

    def leave(self) -> None:
        if not self.active:
            return
        w = self.window
        s = self._saved
        QApplication.instance().removeEventFilter(self)
        w.setProperty("presentation", False)
        w.setStyleSheet(s["sheet"])
        QApplication.instance().setFont(s["font"])
        for v, background in s["backgrounds"]:
            v.plotter.renderer.SetBackground(*background)
        for prop, point, line, colour in s["props"]:
            prop.SetPointSize(point)
            prop.SetLineWidth(line)
            prop.SetColor(*colour)
        w.setWindowState(s["state"])
        w.menuBar().setVisible(s["menu"])
        w.statusBar().setVisible(s["status"])
        for d, visible in s["docks"]:
            d.setVisible(visible)
        for t, visible in s["toolbars"]:
            t.setVisible(visible)
        self.active = False
        self._saved = {}
        w.cameras.render_all()

    @qt_virtual(False)
    def eventFilter(self, obj, event) -> bool:  # Qt API name
        if (
            self.active
            and event.type() == QEvent.Type.KeyPress
            and event.key() == Qt.Key.Key_Escape
            and isinstance(obj, QWidget)
            and obj.window() is self.window
        ):
            self.leave()
            return True
        return False

    def _side_docks(self):
        """Information and messages docks (the lesson guide stays: teachers need it)."""
        return [d for d in (getattr(self.window, n, None) for n in ("info_dock", "log_dock")) if d]

    def _views(self):
        """The views that exist; one created later (a tab first shown) gets the dark
        background when it appears."""
        views = [v for p in self.window.panels for v in p.views]
        for v in views:
            if not v.is_created:
                v.when_created(lambda v=v: self._darken_new(v))
        return [v for v in views if v.is_created]

    def _darken_new(self, view) -> None:
        if self.active:
            self._saved["backgrounds"].append((view, view.plotter.renderer.GetBackground()))
            view.plotter.renderer.SetBackground(*BACKGROUND)

    @staticmethod
    def _props(view):
        return [a.GetProperty() for a in view.actors.values() if hasattr(a, "GetProperty")]


def _luminance(rgb) -> float:
    r, g, b = rgb
    return 0.2126 * r + 0.7152 * g + 0.0722 * b
