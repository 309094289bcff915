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


def test_every_comparison_plot_has_a_y_label():
    from mesh_duality.app.scene.charts import comparison_figure

    fig = comparison_figure()
    assert all(ax.get_ylabel() for ax in fig.axes[:3])


def test_coinciding_sweeps_stay_visible_and_are_said_to_coincide():
    """Fig. 6(f): least-squares equal to regularized at every σ but the first is drawn
    after it, dashed with hollow markers, and a note says they coincide."""
    import numpy as np

    from mesh_duality.app.scene.charts import comparison_figure, update_comparison_figure

    sigmas = np.logspace(-9, -2, 8)
    sweep = {
        "paper": sigmas * 1e6,
        "least-squares": sigmas * 10.0,
        "regularized": sigmas * 10.0 * (1 + 0.01 * np.linspace(-1, 1, 8)),
    }
    fig = comparison_figure()
    update_comparison_figure(fig, {}, sigmas, sweep)
    lines = {line.get_gid(): line for line in fig.axes[2].lines}
    ls, reg = lines["sweep:least-squares"], lines["sweep:regularized"]
    assert ls.get_zorder() > reg.get_zorder()
    assert ls.get_linestyle() != reg.get_linestyle() and ls.get_fillstyle() == "none"
    notes = [t.get_text() for t in fig.axes[2].texts if t.get_gid() == "coincide"]
    assert len(notes) == 1 and "least-squares" in notes[0] and "regularized" in notes[0]
    assert "paper" not in notes[0] and "for σ ≥" not in notes[0]
    # 10 % off at the two smallest σ: they coincide from the third on
    sweep["regularized"] = sigmas * 10.0 * np.where(np.arange(8) < 2, 1.1, 1.0)
    update_comparison_figure(fig, {}, sigmas, sweep)
    notes = [t.get_text() for t in fig.axes[2].texts if t.get_gid() == "coincide"]
    assert len(notes) == 1 and notes[0].endswith(f"for σ ≥ {sigmas[2]:.1e}")
    # 10 % off everywhere, or only at the largest σ: not said to coincide
    for factor in (np.full(8, 1.1), np.where(np.arange(8) == 7, 1.1, 1.0)):
        sweep["regularized"] = sigmas * 10.0 * factor
        update_comparison_figure(fig, {}, sigmas, sweep)
        assert not [t for t in fig.axes[2].texts if t.get_gid() == "coincide"]
