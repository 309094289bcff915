"""Play/Pause on the Reconstruction step slider and the Smoothing k slider."""

from __future__ import annotations

import itertools

import pytest

pytestmark = pytest.mark.gui


def test_play_replays_eq3_to_the_last_face_and_pauses_there(window, wait_jobs, qtbot):
    from mesh_duality.app.gui.panels.reconstruction_panel import ReconstructionPanel

    panel = window.panel(ReconstructionPanel)
    window.tabs.setCurrentWidget(panel)
    wait_jobs(window)
    slider, player = panel.step_slider, panel.step_player
    n = panel.result.visiting_order.shape[0]
    assert slider.maximum() == n == window.document.mesh.n_faces  # the cow is one component
    player.speed.setCurrentIndex(0)  # the whole range in 4 s: 40 ticks
    assert player.increment() == -(-n // 40)
    slider.setValue(n)
    seen: list[int] = []
    slider.valueChanged.connect(seen.append)
    player.play()  # at the end: starts again from step 0
    assert player.playing and player.button.text() == "Pause"
    qtbot.waitUntil(lambda: not player.playing, timeout=30000)
    assert seen[0] == 0 and seen[-1] == n
    assert all(b - a == player.increment() for a, b in itertools.pairwise(seen[:-1]))
    assert player.button.text() == "Play" and not player.button.isChecked()
    # the step view shows the last step: every face visited
    assert panel.step_label.text().startswith(f"step {n} / {n}")


def test_pause_stops_the_k_slider_where_it_is(window, wait_jobs, qtbot):
    from mesh_duality.app.gui.panels.smoothing_panel import SmoothingPanel

    panel = window.panel(SmoothingPanel)
    window.tabs.setCurrentWidget(panel)
    wait_jobs(window)
    slider, player = panel.k.slider, panel.k_player
    slider.setValue(0)
    player.speed.setCurrentIndex(3)  # 30 s for k = 0…100: one k a tick
    assert player.increment() == 1
    player.play()
    qtbot.waitUntil(lambda: slider.value() >= 2, timeout=30000)
    player.pause()
    stopped = slider.value()
    assert not player.playing and panel.k.value() == stopped
    assert 2 <= stopped < slider.maximum()
