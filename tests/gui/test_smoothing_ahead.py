"""The Smoothing tab computes a slider's next value ahead and keeps computed outcomes.

Whatever path a value takes (a job, the ahead job, the kept outcomes), the views must show
the same thing: every expectation is an independent run of core.smoothing.methods on the same
noisy input, never read back from the panel.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from mesh_duality.core.smoothing import methods as smoothing
from mesh_duality.core.smoothing import perturbation

SIGMA = 0.3
ATOL = 1e-12


@pytest.fixture
def panel(window, qtbot):
    from mesh_duality.app.gui.panels.smoothing_panel import SmoothingPanel

    panel = window.panel(SmoothingPanel)
    window.tabs.setCurrentWidget(panel)
    qtbot.waitUntil(panel.settled, timeout=30000)
    return panel


def _shown(view) -> np.ndarray:
    return np.array(view.datasets["surface"].points, dtype=float)


def _noisy(window):
    return perturbation.perturb(window.document.mesh, "normal", SIGMA, 0)


def _assert_views(window, panel, lam, mu, k):
    noisy = _noisy(window)
    dual = smoothing.smooth(noisy, "dual", lam, mu, k).points
    taubin = smoothing.smooth(noisy, "taubin", lam, mu, k).points
    np.testing.assert_allclose(_shown(panel.dual_view), dual, atol=ATOL)
    np.testing.assert_allclose(_shown(panel.primal_view), taubin, atol=ATOL)


def test_value_at_is_the_value_the_slider_gives(panel):
    for control, positions in (
        (panel.lam, [1, 2, 999, 5990, 5989, 6307, 7777, 9999, 10000]),
        (panel.mu, [-10000, -6732, -5640, -5641, -1, 0]),
        (panel.k, [0, 1, 9, 11, 57, 100]),
    ):
        for position in positions:
            predicted = control.value_at(position)
            control.slider.setValue(position)
            assert predicted == control.value(), (position, predicted, control.value())
        assert control.value_at(control.slider.maximum() + 1) is None
        assert control.value_at(control.slider.minimum() - 1) is None


@pytest.mark.parametrize(
    ("name", "positions", "field", "expected"),
    [
        # k: 10 -> 11 -> 12 (the same step twice), so k = 13 is computed ahead
        ("k", (11, 12, 13), "k", {"lam": 0.6, "k": 13}),
        # λ: 0.6 -> 0.599 -> 0.598, so λ = 0.597 is computed ahead
        ("lam", (5990, 5980, 5970), "lam", {"lam": 0.597, "k": 10}),
    ],
)
def test_a_steady_step_is_computed_ahead_and_shown_without_a_job(
    window, panel, qtbot, name, positions, field, expected
):
    from mesh_duality.app.gui.panels.smoothing_panel import TASK_KEY

    control = getattr(panel, name)
    slider = control.slider
    first, second, third = positions
    slider.setSliderDown(True)
    slider.setValue(first)
    qtbot.waitUntil(panel.settled, timeout=30000)
    next_one = dataclasses.replace(panel.request(), **{field: control.value_at(second)})
    assert panel.session.cached(next_one) is None  # one step is no pattern: nothing ahead
    guess = dataclasses.replace(panel.request(), **{field: expected[field]})
    slider.setValue(second)  # the same step again
    qtbot.waitUntil(panel.settled, timeout=30000)  # the ahead job is done too
    assert panel.session.cached(guess) is not None
    slider.setValue(third)
    # shown inside setValue: no job was started for it, and the views already hold it
    assert not window.runner.busy(TASK_KEY)
    assert getattr(panel.outcome.request, field) == expected[field]
    _assert_views(window, panel, expected["lam"], -0.564, expected["k"])
    qtbot.waitUntil(panel.settled, timeout=30000)
    slider.setSliderDown(False)


def test_a_wrong_guess_and_a_step_back_show_the_right_points(window, panel, qtbot):
    panel.k.slider.setValue(11)
    qtbot.waitUntil(panel.settled, timeout=30000)
    panel.k.slider.setValue(12)
    qtbot.waitUntil(panel.settled, timeout=30000)  # 13 computed ahead
    panel.k.slider.setValue(30)  # not the guess
    qtbot.waitUntil(panel.settled, timeout=30000)
    _assert_views(window, panel, 0.6, -0.564, 30)
    panel.k.slider.setValue(11)  # shown before: from the kept outcomes
    assert panel.outcome.request.k == 11
    _assert_views(window, panel, 0.6, -0.564, 11)
    panel.lam.slider.setValue(5000)  # λ moves while the k runs are kept
    qtbot.waitUntil(panel.settled, timeout=30000)
    _assert_views(window, panel, 0.5, -0.564, 11)


def test_fast_steps_through_the_ahead_job_end_on_the_newest_value(window, panel, qtbot):
    panel.k.slider.setSliderDown(True)
    for k in range(11, 31):  # each step may land on, wait for, or miss the ahead job
        panel.k.slider.setValue(k)
        qtbot.wait(1)
    qtbot.waitUntil(panel.settled, timeout=30000)
    panel.k.slider.setSliderDown(False)
    assert panel.outcome.request.k == 30
    _assert_views(window, panel, 0.6, -0.564, 30)
