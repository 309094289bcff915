"""The views' anti-aliasing (app.gui.anti_aliasing): off by default in software OpenGL (the
test machine's llvmpipe), on by the user's choice, which the settings keep."""

from __future__ import annotations

import pytest
from PySide6.QtCore import QSettings

from mesh_duality.app.gui.anti_aliasing import SAMPLES, AntiAliasing, is_software

pytestmark = pytest.mark.gui


@pytest.mark.parametrize(
    ("renderer", "software"),
    [
        ("llvmpipe (LLVM 15.0.6, 256 bits)", True),
        ("softpipe", True),
        ("Software Rasterizer", True),
        ("Google SwiftShader", True),
        ("GDI Generic", True),
        ("Mesa Intel(R) UHD Graphics 620 (KBL GT2)", False),
        ("NVIDIA GeForce RTX 3060/PCIe/SSE2", False),
        ("AMD Radeon RX 6600 (radeonsi, navi23, LLVM 15.0.6, DRM 3.49)", False),
        ("Apple M1", False),
    ],
)
def test_software_renderers_are_told_from_graphics_cards(renderer, software):
    assert is_software(renderer) is software


def test_the_choice_wins_over_the_renderer_and_none_gives_the_renderers_default():
    policy = AntiAliasing()
    assert policy.samples == SAMPLES  # unknown renderer: on
    policy.note_renderer("llvmpipe (LLVM 15.0.6, 256 bits)")
    assert policy.samples == 0
    policy.note_renderer("NVIDIA GeForce RTX 3060/PCIe/SSE2")  # the first one decides
    assert policy.samples == 0
    policy.set_choice(True)
    assert policy.samples == SAMPLES
    policy.set_choice(None)
    assert policy.samples == 0


def _samples(window) -> list[int]:
    return [view.plotter.render_window.GetMultiSamples() for view in window.current_views()]


def _first_frame_samples(view, seen: list[int]) -> None:
    window = view.plotter.render_window
    window.AddObserver("StartEvent", lambda *_: seen.append(window.GetMultiSamples()))


def test_software_opengl_draws_without_multisampling_from_the_first_frame(qtbot, tmp_path):
    from mesh_duality.app.gui.main_window import MainWindow

    settings = QSettings(str(tmp_path / "settings.ini"), QSettings.Format.IniFormat)
    win = MainWindow(settings)
    win.confirm_discard = lambda: True
    qtbot.addWidget(win)
    seen: list[int] = []
    for view in win.current_views():
        _first_frame_samples(view, seen)
    win.show()
    qtbot.waitExposed(win)
    assert win.open_default()
    qtbot.waitUntil(lambda: len(seen) >= 2, timeout=10000)
    assert "llvmpipe" in win.cameras.anti_aliasing.renderer  # what the test machine has
    assert seen[0] == 0  # the very first frame, not a multisampled one first
    assert set(seen) == {0} and _samples(win) == [0, 0]
    assert not win.anti_aliasing_action.isChecked()
    win.runner.wait(30000)
    win.close()


def test_view_anti_aliasing_turns_multisampling_on_and_is_kept(window, qtbot, tmp_path):
    assert _samples(window) == [0, 0]
    renders: list[int] = []
    for view in window.current_views():
        _first_frame_samples(view, renders)
    window.anti_aliasing_action.trigger()
    qtbot.waitUntil(lambda: len(renders) >= 2, timeout=5000)
    assert window.anti_aliasing_action.isChecked()
    assert _samples(window) == [SAMPLES, SAMPLES] and set(renders) == {SAMPLES}
    assert window.settings.value("view/anti_aliasing", False, bool) is True

    from mesh_duality.app.gui.main_window import MainWindow

    again = MainWindow(window.settings)  # the next start: the choice, not the renderer
    qtbot.addWidget(again)
    again.show()
    qtbot.waitExposed(again)
    assert again.open_default()
    qtbot.waitUntil(lambda: again.cameras.anti_aliasing.renderer is not None, timeout=5000)
    assert again.anti_aliasing_action.isChecked() and _samples(again) == [SAMPLES, SAMPLES]
    again.runner.wait(30000)
    again.close()


def test_a_large_mesh_is_not_multisampled_even_with_anti_aliasing_on(window, qtbot):
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel
    from mesh_duality.core import generators

    window.anti_aliasing_action.trigger()
    assert _samples(window) == [SAMPLES, SAMPLES]
    panel = window.panel(MeshPanel)
    window.cameras.lod.face_threshold = 100
    window.document.set_mesh(generators.icosphere(2))  # 320 faces: "large" here
    qtbot.waitUntil(lambda: not panel.dual_pending(), timeout=5000)
    assert _samples(window) == [0, 0]


def test_a_held_smoothing_slider_draws_without_multisampling_and_release_restores_it(window, qtbot):
    from mesh_duality.app.gui.panels.smoothing_panel import SmoothingPanel

    window.anti_aliasing_action.trigger()  # on: what a graphics card has by default
    panel = window.panel(SmoothingPanel)
    window.tabs.setCurrentWidget(panel)
    qtbot.waitUntil(panel.settled, timeout=30000)
    samples = lambda: [v.plotter.render_window.GetMultiSamples() for v in panel.views]  # noqa: E731
    assert samples() == [SAMPLES] * 3
    panel.k.slider.setSliderDown(True)
    assert samples() == [0] * 3
    panel.k.slider.setValue(panel.k.slider.value() + 1)
    qtbot.waitUntil(panel.settled, timeout=30000)
    panel.k.slider.setSliderDown(False)
    assert samples() == [SAMPLES] * 3
    window.anti_aliasing_action.trigger()  # off again: the release left the views to it
    assert samples() == [0] * 3
