"""Small widgets shared by the tabs: a slider with a spin box, a blitting chart canvas."""

from __future__ import annotations

from matplotlib.backends.backend_qtagg import FigureCanvasQTAgg
from matplotlib.figure import Figure
from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import (
    QDoubleSpinBox,
    QHBoxLayout,
    QSizePolicy,
    QSlider,
    QSpinBox,
    QWidget,
)

from ..guard import qt_virtual


class ValueControl(QWidget):
    """A slider and a spin box for one number; ``changed(value)`` fires on either."""

    changed = Signal(float)

    def __init__(
        self,
        minimum: float,
        maximum: float,
        value: float,
        steps_per_unit: int = 1,
        decimals: int = 0,
        tooltip: str = "",
    ) -> None:
        super().__init__()
        self.scale = steps_per_unit
        self.slider = QSlider(Qt.Orientation.Horizontal)
        self.slider.setRange(round(minimum * self.scale), round(maximum * self.scale))
        self.slider.setMinimumWidth(70)
        if decimals > 0:
            self.spin: QDoubleSpinBox | QSpinBox = QDoubleSpinBox()
            self.spin.setDecimals(decimals)
            self.spin.setSingleStep(1.0 / self.scale if self.scale > 1 else 1.0)
        else:
            self.spin = QSpinBox()
        self.spin.setRange(minimum, maximum)
        self.spin.setKeyboardTracking(False)
        self.spin.setMinimumWidth(72)
        for widget in (self.slider, self.spin):
            widget.setToolTip(tooltip)
        layout = QHBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(3)
        layout.addWidget(self.slider, 1)
        layout.addWidget(self.spin)
        self.set_value(value, emit=False)
        self.slider.valueChanged.connect(self._from_slider)
        self.spin.valueChanged.connect(self._from_spin)

    def value(self) -> float:
        return float(self.spin.value())

    def value_at(self, position: int) -> float | None:
        """The value the control would hold with its slider at ``position`` (None outside
        the slider's range), without moving it: the spin box's rounding to its decimals."""
        if not self.slider.minimum() <= position <= self.slider.maximum():
            return None
        if self.scale <= 1:
            return float(position)
        decimals = self.spin.decimals() if isinstance(self.spin, QDoubleSpinBox) else 0
        value = min(max(position / self.scale, self.spin.minimum()), self.spin.maximum())
        return float(f"{value:.{decimals}f}")

    def set_value(self, value: float, emit: bool = True) -> None:
        for widget in (self.slider, self.spin):
            widget.blockSignals(True)
        self.spin.setValue(value)
        self.slider.setValue(round(float(self.spin.value()) * self.scale))
        for widget in (self.slider, self.spin):
            widget.blockSignals(False)
        if emit:
            self.changed.emit(self.value())

    def _from_slider(self, position: int) -> None:
        self.spin.blockSignals(True)
        self.spin.setValue(position / self.scale if self.scale > 1 else position)
        self.spin.blockSignals(False)
        self.changed.emit(self.value())

    def _from_spin(self, value: float) -> None:
        self.slider.blockSignals(True)
        self.slider.setValue(round(float(value) * self.scale))
        self.slider.blockSignals(False)
        self.changed.emit(self.value())


class ChartCanvas(FigureCanvasQTAgg):
    """A matplotlib canvas that redraws only what moves.

    The layout is solved once per size (constrained layout), not on every draw. Artists
    passed as ``animated`` are left out of full draws and drawn over a saved background by
    :meth:`update_animated` (blitting): a slider move redraws two lines and a text, not the
    axes, ticks and legend.
    """

    def __init__(self, figure: Figure, animated: list | None = None) -> None:
        super().__init__(figure)
        self._relayout = True
        self._background = None
        self.animated = list(animated or [])
        for artist in self.animated:
            artist.set_animated(True)
        self.setMinimumSize(200, 170)
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)
        self.mpl_connect("draw_event", self._on_draw)

    @qt_virtual()
    def resizeEvent(self, event) -> None:
        self._relayout = True
        self._background = None
        super().resizeEvent(event)

    def _draw_idle(self) -> None:
        """matplotlib's idle draw, skipped while the canvas is hidden (a tab not shown yet
        gets resize events too): the draw stays pending, and the first paint when the tab
        is shown does it."""
        if not self.isVisible():
            return
        super()._draw_idle()

    def draw(self) -> None:
        if self._relayout:
            self.figure.set_layout_engine("constrained")
            super().draw()
            self.figure.set_layout_engine("none")
            self._relayout = False
        super().draw()

    def _on_draw(self, _event) -> None:
        self._background = self.copy_from_bbox(self.figure.bbox)
        self._draw_animated()

    def _draw_animated(self) -> None:
        for artist in self.animated:
            self.figure.draw_artist(artist)

    def blit(self, bbox=None) -> None:
        """Like matplotlib's, but schedule the repaint instead of painting now: under Xvfb
        every synchronous repaint flushes the window (~20 ms); scheduled ones merge into
        one flush after the views have rendered."""
        if bbox is None:
            bbox = self.figure.bbox
        left, bottom, width, height = (int(v / self.device_pixel_ratio) for v in bbox.bounds)
        self.update(left, self.rect().height() - (bottom + height), width, height)

    def update_animated(self) -> None:
        """Redraw the animated artists over the background (a full draw if there is none)."""
        if self._background is None or self._relayout:
            self.draw_idle()
            return
        self.restore_region(self._background)
        self._draw_animated()
        self.blit(self.figure.bbox)
