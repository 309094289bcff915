"""A view renders a frame once: a repaint of an unchanged scene only shows VTK's frame."""

from __future__ import annotations

import numpy as np
import pytest

pytestmark = pytest.mark.gui


def _render_counter(view):
    count = [0]
    view.plotter.render_window.AddObserver(
        "EndEvent", lambda *_: count.__setitem__(0, count[0] + 1)
    )
    return count


def _image(view) -> np.ndarray:
    image = view.plotter.grabFramebuffer()
    ptr = image.constBits()
    return np.array(ptr, copy=True).reshape(image.height(), image.bytesPerLine())


def test_a_repaint_of_an_unchanged_scene_does_not_render(window, qtbot):
    view = window.cameras.views[0]
    qtbot.wait(200)
    renders = _render_counter(view)
    view.plotter.update()  # what an expose or a second paint after show asks for
    qtbot.wait(200)
    assert renders[0] == 0


def test_a_changed_camera_actor_or_dataset_renders_on_the_next_paint(window, qtbot):
    view = window.cameras.views[0]
    qtbot.wait(200)
    renders = _render_counter(view)
    changes = (
        lambda: view.plotter.camera.Azimuth(15),
        lambda: view.set_visible("surface", False),
        lambda: view.datasets["surface"].Modified(),
    )
    for i, change in enumerate(changes, start=1):
        change()
        view.plotter.update()
        qtbot.waitUntil(lambda i=i: renders[0] == i, timeout=5000)


def test_the_frame_shown_without_a_render_is_the_rendered_frame(window, qtbot):
    view = window.cameras.views[0]
    view.plotter.camera.Azimuth(30)
    view.render()
    qtbot.wait(200)
    renders = _render_counter(view)
    shown = _image(view)  # a grab of the unchanged scene: blitted, not rendered
    assert renders[0] == 0
    view.plotter._shown_stamp = None  # forget the frame: the next paint renders afresh
    rendered = _image(view)
    assert renders[0] == 1
    assert np.array_equal(shown, rendered)
