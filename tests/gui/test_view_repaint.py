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


@pytest.mark.parametrize("large", [False, True], ids=["small", "large"])
def test_a_new_mesh_is_rendered_once_in_each_view_of_the_tab(window, qtbot, large):
    """A frame of a 10⁶-face mesh takes a fraction of a second in software OpenGL: fitting
    the camera to the new mesh must not draw one more (PyVista's ``reset_camera`` does)."""
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel
    from mesh_duality.core import generators

    panel = window.panel(MeshPanel)
    if large:  # the large-mesh path: the primal first, the dual a turn of the loop later
        window.cameras.lod.face_threshold = 100
    qtbot.wait(200)
    renders = {view: _render_counter(view) for view in (panel.primal, panel.dual_view)}
    window.document.set_mesh(generators.icosphere(2))  # 320 faces
    qtbot.waitUntil(lambda: not panel.dual_pending(), timeout=5000)
    qtbot.wait(300)  # the repaints that follow blit the frames
    assert panel.primal.datasets["surface"].n_cells == 320
    assert {view.title.text(): count[0] for view, count in renders.items()} == {
        panel.primal.title.text(): 1,
        panel.dual_view.title.text(): 1,
    }


def test_the_frame_is_copied_to_the_widget_unfiltered_and_unchanged(window, qtbot):
    """The widget's copy of VTK's frame is a nearest blit when both have one size (Mesa
    copies memory; a linear one compiles a shader per view): the pixels of pyvistaqt's
    linear blit, and pyvistaqt's filter is left as it was."""
    from pyvistaqt import QtInteractor, rwi

    view = window.cameras.views[0]
    view.plotter.camera.Azimuth(30)  # not a face-on view: edges at every slope
    view.render()
    qtbot.wait(200)
    renders = _render_counter(view)
    filters = []
    base_blit = QtInteractor._blit

    def spy(self, target, rect):
        filters.append(rwi.GL_LINEAR)
        base_blit(self, target, rect)

    QtInteractor._blit = spy
    try:
        nearest = _image(view)  # the override, then pyvistaqt's blit (spied)
        view.plotter._blit = lambda target, rect: base_blit(view.plotter, target, rect)
        linear = _image(view)
    finally:
        QtInteractor._blit = base_blit
        del view.plotter._blit
    assert renders[0] == 0  # both grabs copied the same frame, neither rendered
    assert filters == [0x2600]  # GL_NEAREST, through the override only
    assert rwi.GL_LINEAR == 0x2601
    assert np.array_equal(nearest, linear)
