"""Widgets of the Noise tab that are not the tab itself (its text is in noise_readout)."""

from __future__ import annotations

import math

from PySide6.QtGui import QValidator
from PySide6.QtWidgets import QDoubleSpinBox

from ..guard import qt_virtual


class ScientificSpinBox(QDoubleSpinBox):
    """A positive value in scientific notation (``5.000e-06``); the arrows halve / double it."""

    def __init__(self, value: float, minimum: float = 1e-15, maximum: float = 1.0) -> None:
        super().__init__()
        self.setDecimals(300)  # QDoubleSpinBox rounds to `decimals`: keep every digit
        self.setRange(minimum, maximum)
        self.setKeyboardTracking(False)
        self.setValue(value)
        self.setToolTip("Scientific notation, e.g. 5e-6; the arrows halve or double it")
        self.setMinimumWidth(110)

    def textFromValue(self, value: float) -> str:
        return f"{value:.3e}"

    def valueFromText(self, text: str) -> float:
        try:
            return float(text)
        except ValueError:
            return self.value()

    def validate(self, text: str, pos: int):
        try:
            value = float(text)
        except ValueError:
            return QValidator.State.Intermediate, text, pos
        ok = math.isfinite(value) and self.minimum() <= value <= self.maximum()
        return (QValidator.State.Acceptable if ok else QValidator.State.Intermediate), text, pos

    @qt_virtual()
    def stepBy(self, steps: int) -> None:
        self.setValue(min(self.maximum(), max(self.minimum(), self.value() * 2.0**steps)))
