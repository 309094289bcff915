"""How a lesson step reaches the tabs: its parameters set on a panel's controls, its
equation typeset (matplotlib mathtext) into a label.

A step's ``params`` (:mod:`app.lessons.loader`) name a panel attribute or a dotted path
with list indices (``"kernel_sliders.0"``): a control gets the value (a combo box by data
or text, a check box, a spin box, a slider, a line edit, a ``set_value`` widget), a method
is called with it; a missing one is skipped, never an error.
"""

from __future__ import annotations

import io
from functools import lru_cache
from typing import Any

from PySide6.QtGui import QPixmap
from PySide6.QtWidgets import (
    QAbstractButton,
    QAbstractSlider,
    QComboBox,
    QDoubleSpinBox,
    QLabel,
    QLineEdit,
    QSpinBox,
    QWidget,
)

from ...lessons.loader import is_mathtext


def describe_value(value: Any) -> str:
    """A step parameter as the lesson text says it: ``on``/``off``, ``(a = 1, b = 2)``."""
    if isinstance(value, dict):
        return "(" + ", ".join(f"{k} = {describe_value(v)}" for k, v in value.items()) + ")"
    if isinstance(value, bool):
        return "on" if value else "off"
    return str(value)


def panel_module(tab: str) -> str:
    """The module of a lesson tab's panel (:data:`app.lessons.loader.TABS`)."""
    return f"mesh_duality.app.gui.panels.{tab}_panel"


# ---------------------------------------------------------------------- equations
@lru_cache(maxsize=128)
def _equation_png(equation: str, dpi: int) -> bytes | None:
    import matplotlib
    from matplotlib import mathtext

    buffer = io.BytesIO()
    try:
        with matplotlib.rc_context(
            {"mathtext.fontset": "cm", "text.color": "#111111", "savefig.transparent": True}
        ):
            mathtext.math_to_image(equation, buffer, dpi=dpi, format="png")
    except ValueError:
        return None
    return buffer.getvalue()


def set_equation(label: QLabel, equation: str, dpi: int = 110) -> None:
    """Show ``equation`` in ``label``: typeset when it is mathtext, else as Unicode text."""
    png = _equation_png(equation, dpi) if is_mathtext(equation) else None
    if png is not None:
        pixmap = QPixmap()
        pixmap.loadFromData(png, "PNG")
        label.setPixmap(pixmap)
        label.setToolTip(equation)
        label.setProperty("equation", equation)
        return
    label.setText(equation.strip("$"))
    label.setProperty("equation", equation)


# ---------------------------------------------------------------------- parameters
def resolve(target: object, key: str) -> object | None:
    """``key`` on ``target``: an attribute, or a dotted path with list indices
    (``"kernel_sliders.0"``); None when any part is missing."""
    obj = target
    for part in key.split("."):
        if part.isdigit():
            try:
                obj = obj[int(part)]  # type: ignore[index]
            except (IndexError, KeyError, TypeError):
                return None
        else:
            obj = getattr(obj, part, None)
            if obj is None:
                return None
    return obj


def _set_widget(widget: QWidget, value: Any) -> bool:
    if isinstance(widget, QComboBox):
        index = widget.findData(value)
        if index < 0:
            index = widget.findText(str(value))
        if index < 0:
            return False
        widget.setCurrentIndex(index)
        return True
    if isinstance(widget, QAbstractButton):
        if widget.isCheckable():
            widget.setChecked(bool(value))
        elif value is True:
            widget.click()
        else:
            return False
        return True
    if isinstance(widget, QDoubleSpinBox):
        widget.setValue(float(value))
        return True
    if isinstance(widget, QSpinBox | QAbstractSlider):
        widget.setValue(int(value))
        return True
    if isinstance(widget, QLineEdit):
        widget.setText(str(value))
        return True
    setter = getattr(widget, "set_value", None)
    if callable(setter):
        setter(value)
        return True
    return False


def apply_parameter(target: object, key: str, value: Any) -> bool:
    """Set ``key`` to ``value`` on a panel (see :mod:`app.lessons.loader`); False if the
    panel has no such method or control."""
    obj = resolve(target, key)
    if obj is None:
        return False
    if isinstance(obj, QWidget):
        return _set_widget(obj, value)
    if callable(obj):
        if isinstance(value, dict):
            obj(**value)
        elif isinstance(value, list):
            obj(*value)
        elif value is True:
            obj()
        else:
            obj(value)
        return True
    return False
