"""Play/Pause with a speed for a slider: the lecture room's replay of eq. (3) and of k.

A :class:`Player` moves its slider forward on a timer (:data:`TICKS_PER_SECOND`), so the
whole range takes the chosen number of seconds, and pauses at the end; Play at the end
starts again from the beginning. The slider's own ``valueChanged`` does the rest, exactly
as when the user drags it (the Reconstruction tab's step view, the Smoothing tab's k).
"""

from __future__ import annotations

import math

from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QComboBox, QHBoxLayout, QSlider, QToolButton, QWidget

TICKS_PER_SECOND = 10
SPEEDS = (("4 s", 4.0), ("8 s", 8.0), ("16 s", 16.0), ("30 s", 30.0))
DEFAULT_SPEED = 1  # 8 s


class Player(QWidget):
    """A Play/Pause button and a speed box driving ``slider``."""

    def __init__(self, slider: QSlider, what: str) -> None:
        super().__init__()
        self.slider = slider
        self.button = QToolButton()
        self.button.setText("Play")
        self.button.setCheckable(True)
        self.button.setToolTip(f"Play {what} forward; pauses at the end")
        self.speed = QComboBox()
        for label, seconds in SPEEDS:
            self.speed.addItem(label, seconds)
        self.speed.setCurrentIndex(DEFAULT_SPEED)
        self.speed.setToolTip(f"How long a replay of {what} takes from start to end")
        self.speed.setSizeAdjustPolicy(QComboBox.SizeAdjustPolicy.AdjustToContents)
        self.timer = QTimer(self)
        self.timer.setInterval(round(1000 / TICKS_PER_SECOND))
        self.timer.timeout.connect(self._tick)
        self.button.toggled.connect(self._toggled)
        layout = QHBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(3)
        layout.addWidget(self.button)
        layout.addWidget(self.speed)

    @property
    def playing(self) -> bool:
        return self.timer.isActive()

    def increment(self) -> int:
        """Slider positions per tick: the range over the chosen seconds, at least one."""
        span = self.slider.maximum() - self.slider.minimum()
        ticks = float(self.speed.currentData()) * TICKS_PER_SECOND
        return max(1, math.ceil(span / ticks))

    def play(self) -> None:
        self.button.setChecked(True)

    def pause(self) -> None:
        self.button.setChecked(False)

    def _toggled(self, on: bool) -> None:
        if on:
            if self.slider.value() >= self.slider.maximum():
                self.slider.setValue(self.slider.minimum())
            self.timer.start()
        else:
            self.timer.stop()
        self.button.setText("Pause" if on else "Play")

    def _tick(self) -> None:
        if not self.slider.isEnabled() or self.slider.maximum() <= self.slider.minimum():
            self.pause()
            return
        value = min(self.slider.value() + self.increment(), self.slider.maximum())
        self.slider.setValue(value)
        if value >= self.slider.maximum():
            self.pause()
