"""app.scene.charts: drawing a chart whose view shrank to a few pixels."""

from __future__ import annotations

import warnings

import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from mesh_duality.app.scene.charts import draw_figure


def _tiny_figure() -> Figure:
    figure = Figure(figsize=(0.05, 0.05), dpi=100, layout="constrained")
    FigureCanvasAgg(figure)
    axes = figure.subplots(2, 2)
    for ax in axes.ravel():
        ax.set_title("a title longer than the figure")
        ax.set_ylabel("d_v")
    return figure


def test_a_collapsed_chart_warns_when_drawn_plainly():
    with pytest.warns(UserWarning, match="constrained_layout not applied"):
        _tiny_figure().canvas.draw()


def test_draw_figure_draws_it_without_the_warning_and_leaves_the_filters_alone():
    before = list(warnings.filters)
    figure = _tiny_figure()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        draw_figure(figure)
    assert figure.canvas.get_renderer() is not None
    assert warnings.filters == before
