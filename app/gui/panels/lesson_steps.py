"""How a lesson step reaches the tabs: its parameters set on a panel's controls, its
equation typeset (matplotlib mathtext) into a label.

A step's ``params`` are the names of :data:`app.lessons.loader.PARAMETERS` for its tab,
their values already checked when the file was read: a control gets the value (a combo
box by data or text, a check box, a spin box, a slider, a ``set_value`` widget; a button
``true`` is pressed), and only the named actions of that list are called, with the checked
keyword arguments. Nothing else of a panel can be reached from a lesson file; a listed
control this build does not have is skipped, never an error.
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
    QSpinBox,
    QWidget,
)

from ...lessons.loader import PARAMETERS, Call, is_mathtext
from ...schema import Bool, Choice, Float, Int, Press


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


def _set_widget(widget: QWidget, value: Any, spec: object) -> bool:
    if isinstance(spec, Press):
        if isinstance(widget, QAbstractButton) and not widget.isCheckable():
            if widget.isEnabled():
                widget.click()
            return True
        return False
    if isinstance(spec, Bool):
        if isinstance(widget, QAbstractButton) and widget.isCheckable():
            widget.setChecked(value)
            return True
        return False
    if not isinstance(spec, Choice | Int | Float):
        return False
    if isinstance(widget, QComboBox):
        index = widget.findData(value)
        if index < 0:
            index = widget.findText(str(value))
        if index < 0:
            return False
        widget.setCurrentIndex(index)
        return True
    if isinstance(spec, Choice):
        return False  # only a combo box takes one of its items
    if isinstance(widget, QDoubleSpinBox):
        widget.setValue(float(value))
        return True
    if isinstance(widget, QSpinBox | QAbstractSlider) and isinstance(spec, Int):
        widget.setValue(int(value))
        return True
    setter = getattr(widget, "set_value", None)  # a ValueControl (slider and spin box)
    if callable(setter):
        setter(float(value))
        return True
    return False


class ParameterRefused(ValueError):
    """A parameter that is not in :data:`app.lessons.loader.PARAMETERS` for its tab."""


def apply_parameter(target: object, tab: str, key: str, value: Any) -> bool:
    """Set the lesson parameter ``key`` of ``tab`` to ``value`` on its panel: False if this
    build's panel has no such control; :class:`ParameterRefused` for a name that is not in
    the tab's list (a step built by hand, past the loader). ``value`` is checked again
    against its spec, so no unchecked value reaches a widget or an action."""
    spec = PARAMETERS.get(tab, {}).get(key)
    if spec is None:
        raise ParameterRefused(f"{key!r} is not a parameter of the {tab} tab")
    value = spec.check(value, f"params.{key}")
    obj = resolve(target, key)
    if obj is None:
        return False
    if isinstance(spec, Call):
        if isinstance(obj, QWidget) or not callable(obj):
            return False
        obj(**value)  # a listed action, with its listed, checked arguments only
        return True
    if isinstance(obj, QWidget):
        return _set_widget(obj, value, spec)
    return False
