"""One repaint of the window per slider step: :class:`WindowRepaintHold`.

The 3D views are OpenGL widgets (pyvistaqt renders VTK into a framebuffer object), so Qt
composes the whole window through OpenGL on every repaint, however small the changed
region. Under software OpenGL (llvmpipe, as under Xvfb or on a machine without a GPU) one
composition of a 1600×900 window costs 20–40 ms on two cores. A slider step used to
compose the window two or three times: for the moved handle and the spin box as the job
started, again for a status line while it ran (both on the cores the job computes on), and
once more for the rendered views. While a step is held, the window's repaints wait, and
the step ends with one: the handle, the texts, the charts and the views appear together.
A hold ends after :data:`MAX_HOLD_MS` at the latest, so a long job still lets the window
repaint.
"""

from __future__ import annotations

from PySide6.QtCore import QCoreApplication, QEvent, QObject, QTimer
from PySide6.QtWidgets import QWidget

from .guard import qt_virtual

MAX_HOLD_MS = 300
"""A hold ends by itself after this long (the window then repaints as usual)."""


class WindowRepaintHold(QObject):
    """Holds the repaint requests of a top-level window between :meth:`hold` and
    :meth:`release`, then lets one through (if any came meanwhile).

    Qt asks a window to repaint by posting it one ``UpdateRequest`` event, and posts no
    other until that one is handled; so the held request is dropped here, and
    :meth:`release` posts a new one, which repaints everything marked dirty meanwhile.
    """

    def __init__(self, window: QWidget, max_hold_ms: int = MAX_HOLD_MS) -> None:
        super().__init__(window)
        self.window = window
        self._holding = False
        self._held = False
        self.held_requests = 0
        """Repaint requests held so far (for tests and benchmarks)."""
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(max_hold_ms)
        self._timer.timeout.connect(self.release)
        window.installEventFilter(self)

    @property
    def holding(self) -> bool:
        return self._holding

    def hold(self) -> None:
        """Hold the window's repaints until :meth:`release` (or :data:`MAX_HOLD_MS`); a
        hold already running keeps its deadline, so the window repaints at least that often."""
        if not self._holding:
            self._holding = True
            self._timer.start()

    def release(self) -> None:
        """Stop holding; the window repaints once if it was asked to meanwhile."""
        self._timer.stop()
        self._holding = False
        if self._held:
            self._held = False
            QCoreApplication.postEvent(self.window, QEvent(QEvent.Type.UpdateRequest))

    @qt_virtual(False)
    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        if self._holding and watched is self.window and event.type() == QEvent.Type.UpdateRequest:
            self._held = True
            self.held_requests += 1
            return True
        return False
