"""A widget's paint events as the tests see them: :class:`PaintLog`."""

from __future__ import annotations

import time

from PySide6.QtCore import QEvent, QObject


class PaintLog(QObject):
    """The ``time.perf_counter()`` of each paint event ``widget`` receives (an event filter
    that lets every event through)."""

    def __init__(self, widget) -> None:
        super().__init__(widget)
        self.times: list[float] = []
        widget.installEventFilter(self)

    @property
    def count(self) -> int:
        return len(self.times)

    def eventFilter(self, watched, event) -> bool:
        if event.type() == QEvent.Type.Paint:
            self.times.append(time.perf_counter())
        return False
