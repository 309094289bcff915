"""The Noise tab's "every method" chart: one perturbation through every reconstruction
method, and max d_v against σ (Sec. 4.3 beside eq. (6) and its regularized form).

Computed in the background, after the tab's main experiment and only while this chart is
on screen (its tab of the chart tabs current): the other three methods and the 8-point σ
sweep take seconds on 10^4 faces, the main experiment milliseconds.
"""

from __future__ import annotations

import numpy as np
import pyvista as pv
from PySide6.QtWidgets import QTabWidget

from ....core.reconstruction.noise import NOISE_METHODS, NoiseResult, compare_methods, sigma_sweep
from ...scene.charts import (
    comparison_figure,
    comparison_lines,
    draw_figure,
    noise_chart,
    update_comparison_figure,
)
from ..views import MeshView

COMPARE_KEY = "noise comparison"
"""Task key of the comparison job (a newer main run supersedes it)."""
TAB_TEXT = "Every method; error against σ"
SWEEP_SIGMAS = tuple(float(x) for x in np.logspace(-9, -2, 8))
"""σ of the error-against-σ chart, as fractions of the bounding-box diagonal."""


class MethodComparison:
    """The comparison chart of a Noise panel: its view, figure, pending request and job."""

    def __init__(self, panel, tabs: QTabWidget) -> None:
        self.panel, self.tabs = panel, tabs
        self.results: dict[str, NoiseResult] = {}
        self.sigmas = np.zeros(0)
        self.sweep: dict[str, np.ndarray] = {}
        self.request: tuple | None = None
        """(mesh, method, main result, its parameters, α) still to compare, if any."""
        self.view = MeshView(
            "Every method on the same noise; error against σ", panel, panel.cameras.anti_aliasing
        )
        panel.views.append(self.view)  # closed with the panel; no camera to link
        self.figure = comparison_figure()
        self.chart: pv.ChartMPL | None = None
        self.view.when_created(self._make_chart)
        self.index = tabs.addTab(self.view, TAB_TEXT)
        tabs.setTabToolTip(
            self.index,
            "Every method on the same noise, and max d_v against σ: computed in the "
            "background when this tab is shown",
        )
        tabs.currentChanged.connect(lambda _: self._on_tab_changed())

    def _on_tab_changed(self) -> None:
        if self.shown() and self.chart is not None:
            self.draw()
        self.maybe_run()

    def shown(self) -> bool:
        """Whether the chart is on screen (its tab current and the panel shown)."""
        return self.panel.isVisible() and self.tabs.currentWidget() is self.view

    def clear(self) -> None:
        """Forget the comparison (a new mesh, a new main result, an error)."""
        self.panel.runner.cancel(COMPARE_KEY)
        self.results, self.sigmas, self.sweep = {}, np.zeros(0), {}
        self.request = None
        self.tabs.setTabText(self.index, TAB_TEXT)

    def ask(self, request: tuple) -> None:
        """Compare the methods on ``request``'s perturbation now if shown, else when shown."""
        self.clear()
        self.request = request
        self.maybe_run()

    def maybe_run(self) -> None:
        if self.request is None or not self.shown():
            return
        mesh, method, result, same, alpha = self.request
        self.request = None
        diagonal = mesh.bounding_box_diagonal

        def job(progress):
            others = tuple(m for m in NOISE_METHODS if m != method)
            compared = {method: result, **compare_methods(mesh, others, **same, alpha=alpha)}
            compared = {m: compared[m] for m in NOISE_METHODS if m in compared}
            progress(0.4)
            reg = compared.get("regularized")
            sigmas = np.asarray(SWEEP_SIGMAS) * diagonal
            sweep = sigma_sweep(mesh, sigmas, alpha=reg.alpha if reg else alpha)
            progress(1.0)
            return mesh, result, compared, sigmas, sweep

        self.tabs.setTabText(self.index, TAB_TEXT + " (computing…)")
        self.panel.runner.submit(COMPARE_KEY, job, self._on_done, self._on_error)

    def _on_done(self, value) -> None:
        mesh, result, compared, sigmas, sweep = value
        if mesh is not self.panel.document.mesh or result is not self.panel.result:
            return  # a newer experiment has replaced this one
        self.results, self.sigmas, self.sweep = compared, sigmas, sweep
        self.tabs.setTabText(self.index, TAB_TEXT)
        self.draw()

    def _on_error(self, exc: Exception) -> None:
        self.tabs.setTabText(self.index, TAB_TEXT + " (failed)")
        self.panel.show_message(f"<b>Comparing the methods failed:</b> {exc}", "error")

    def draw(self) -> None:
        update_comparison_figure(self.figure, self.results, self.sigmas, self.sweep)
        # a hidden chart has no size yet (matplotlib's layout would collapse): it is drawn
        # when its tab is shown
        if self.chart is not None and self.shown():
            draw_figure(self.figure)
            self.view.render()

    def _make_chart(self) -> None:
        self.chart = noise_chart(self.figure)
        self.view.plotter.add_chart(self.chart)
        self.draw()

    def lines(self) -> dict:
        """The lines of the chart by gid (depth:M, sorted:M, sweep:M)."""
        return comparison_lines(self.figure)
