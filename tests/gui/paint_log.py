"""A widget's paint events as the tests see them: :class:`PaintLog`."""

from __future__ import annotations

import time

import pytest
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


def _pyvistaqt_version() -> tuple[int, ...]:
    import pyvistaqt

    return tuple(int(p) for p in pyvistaqt.__version__.split(".")[:2] if p.isdigit())


PAINT_REUSES_FRAMES = pytest.mark.skipif(
    _pyvistaqt_version() < (0, 14),
    reason="pyvistaqt 0.13 (the floor) renders the scene on every paint; a paint that only "
    "shows the last frame (what these tests count) came with pyvistaqt 0.14",
)
"""For tests that count renders per paint."""
