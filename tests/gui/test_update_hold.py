"""A slider step repaints the window once, after its views have rendered (update_hold)."""

from __future__ import annotations

import time

import pytest

from tests.gui.paint_log import PAINT_REUSES_FRAMES, PaintLog

pytestmark = pytest.mark.gui


def _flush() -> None:
    """Deliver every event posted so far (a window's repaint request is one) and what they
    post in turn: a check that something was *not* painted comes after this, not after a
    fixed wait, which a late repaint would outlast."""
    from PySide6.QtCore import QCoreApplication
    from PySide6.QtWidgets import QApplication

    for _ in range(3):
        QCoreApplication.sendPostedEvents()
        QApplication.processEvents()


def _no_deadline(window) -> None:
    """Let the window's repaint hold wait as long as the step takes: its deadline
    (MAX_HOLD_MS, 0.3 s) is a safety cap that a busy machine's job and renders can outlast,
    and then the window repaints before the views by design (tested above)."""
    window.repaint_hold._timer.setInterval(60_000)


@pytest.fixture
def top(qtbot):
    from PySide6.QtWidgets import QLabel, QVBoxLayout, QWidget

    widget = QWidget()
    widget.label = QLabel("before", widget)
    QVBoxLayout(widget).addWidget(widget.label)
    qtbot.addWidget(widget)
    widget.show()
    qtbot.waitExposed(widget)
    qtbot.wait(50)
    return widget


def test_held_repaints_wait_for_the_release_and_then_come_once(top, qtbot):
    from mesh_duality.app.gui.update_hold import WindowRepaintHold

    hold = WindowRepaintHold(top, max_hold_ms=60_000)
    paints = PaintLog(top.label)
    hold.hold()
    top.label.setText("during")
    qtbot.waitUntil(lambda: hold.held_requests >= 1, timeout=5000)  # the request came, held
    _flush()
    assert paints.times == []
    hold.release()
    qtbot.waitUntil(lambda: len(paints.times) == 1, timeout=2000)
    top.label.setText("after")  # released: repaints come as usual again
    qtbot.waitUntil(lambda: len(paints.times) == 2, timeout=2000)
    assert not hold.holding


def test_a_hold_ends_by_itself_after_its_longest_time(top, qtbot):
    from mesh_duality.app.gui.update_hold import WindowRepaintHold

    hold = WindowRepaintHold(top, max_hold_ms=200)
    paints = PaintLog(top.label)
    start = time.perf_counter()
    hold.hold()
    top.label.setText("during")
    qtbot.waitUntil(lambda: hold.held_requests >= 1, timeout=5000)  # the request came, held
    qtbot.waitUntil(lambda: len(paints.times) == 1, timeout=3000)
    assert paints.times[0] - start >= 0.9 * 0.2  # (a coarse timer may fire 5 % early)
    assert not hold.holding


def test_a_release_without_a_held_request_repaints_nothing(top, qtbot):
    from mesh_duality.app.gui.update_hold import WindowRepaintHold

    hold = WindowRepaintHold(top, max_hold_ms=60_000)
    paints = PaintLog(top.label)
    hold.hold()
    hold.release()
    _flush()  # a repaint the release had asked for would be painted by now
    assert paints.times == [] and hold.held_requests == 0


@PAINT_REUSES_FRAMES
def test_a_smoothing_step_repaints_its_slider_once_after_both_views_rendered(window, qtbot):
    from mesh_duality.app.gui.panels.smoothing_panel import SmoothingPanel

    panel = window.panel(SmoothingPanel)
    window.tabs.setCurrentWidget(panel)
    qtbot.waitUntil(panel.settled, timeout=30000)
    window.runner.wait(30000)
    qtbot.wait(300)  # the gap chart's timer and its job
    window.runner.wait(30000)
    renders: dict[int, float] = {}
    for key, view in enumerate((panel.dual_view, panel.primal_view)):
        view.plotter.render_window.AddObserver(
            "EndEvent", lambda *_a, k=key: renders.__setitem__(k, time.perf_counter())
        )
    paints = PaintLog(panel.lam.slider)
    _no_deadline(window)
    held_before = window.repaint_hold.held_requests
    panel.session._outcomes.clear()  # a value never computed: the step runs a job
    panel.lam.slider.setValue(panel.lam.slider.value() + 30)
    qtbot.waitUntil(lambda: panel.shows_request() and len(renders) == 2, timeout=30000)
    qtbot.waitUntil(lambda: len(paints.times) >= 1, timeout=3000)
    _flush()  # a second repaint already asked for would be painted by now
    assert len(paints.times) == 1
    assert paints.times[0] > max(renders.values())
    assert window.repaint_hold.held_requests > held_before
    assert not window.repaint_hold.holding


@PAINT_REUSES_FRAMES
def test_a_noise_experiment_holds_the_repaints_until_its_view_is_drawn(window, qtbot, wait_jobs):
    from mesh_duality.app.gui.panels.noise_panel import NoisePanel

    panel = window.panel(NoisePanel)
    window.tabs.setCurrentWidget(panel)
    qtbot.waitUntil(lambda: panel.result is not None, timeout=30000)
    wait_jobs(window)
    renders: list[float] = []
    panel.view.plotter.render_window.AddObserver(
        "EndEvent", lambda *_a: renders.append(time.perf_counter())
    )
    paints = PaintLog(panel.epsilon)
    _no_deadline(window)
    before, held_before = panel.result, window.repaint_hold.held_requests
    panel.epsilon.setValue(panel.epsilon.value() * 2)  # a new experiment: a job
    qtbot.waitUntil(lambda: panel.result is not before and bool(renders), timeout=30000)
    qtbot.waitUntil(lambda: len(paints.times) >= 1, timeout=3000)
    assert paints.times[0] > renders[-1]  # the new value appears with the new view
    assert window.repaint_hold.held_requests > held_before
    assert not window.repaint_hold.holding
