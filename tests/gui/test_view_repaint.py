"""A view renders a frame once: a repaint of an unchanged scene only shows VTK's frame.

Every check that something did *not* happen (no render) comes after a positive event that
shows the moment has passed: the paint itself (pyvistaqt's paint ends with the blit of VTK's
frame into the widget, :func:`_event_log`), never after a fixed wait, which a late render
would outlast."""

from __future__ import annotations

import numpy as np
import pytest

from tests.gui.paint_log import PAINT_REUSES_FRAMES

pytestmark = pytest.mark.gui


def _event_log(view) -> list[str]:
    """``"render"`` for each frame VTK renders in ``view`` and ``"blit"`` for each paint of
    the widget (pyvistaqt's ``paintGL`` ends with ``self._blit``, rendered or not), in the
    order they happen. The spy is removed with the window (the instance attribute)."""
    log: list[str] = []
    view.plotter.render_window.AddObserver("EndEvent", lambda *_: log.append("render"))
    base_blit = type(view.plotter)._blit

    def spied(target, rect):
        log.append("blit")
        base_blit(view.plotter, target, rect)

    view.plotter._blit = spied
    return log


def _settled(view, qtbot) -> None:
    """Wait until the widget shows the frame of the current scene (the stamp its last
    shown frame left is the scene's): a paint from now on only blits, unless the scene
    changes."""
    from mesh_duality.app.gui.views import scene_stamp

    plotter = view.plotter
    qtbot.waitUntil(
        lambda: (
            plotter._shown_stamp is not None
            and plotter._shown_stamp == scene_stamp(plotter.render_window)
        ),
        timeout=10000,
    )


def _paint_and_wait(view, log, qtbot) -> None:
    """Ask for a paint and wait for it (its blit)."""
    blits = log.count("blit")
    view.plotter.update()
    qtbot.waitUntil(lambda: log.count("blit") > blits, timeout=5000)


def _image(view) -> np.ndarray:
    image = view.plotter.grabFramebuffer()
    ptr = image.constBits()
    return np.array(ptr, copy=True).reshape(image.height(), image.bytesPerLine())


@PAINT_REUSES_FRAMES
def test_a_repaint_of_an_unchanged_scene_does_not_render(window, qtbot):
    view = window.cameras.views[0]
    _settled(view, qtbot)
    log = _event_log(view)
    _paint_and_wait(view, log, qtbot)  # what an expose or a second paint after show asks for
    assert "render" not in log, log  # the paint has happened, without a render


def test_the_repaint_check_sees_a_paint_that_renders(window, qtbot):
    """The check above can fail: a paint of a changed scene is seen rendering."""
    view = window.cameras.views[0]
    _settled(view, qtbot)
    log = _event_log(view)
    view.plotter.camera.Azimuth(15)
    _paint_and_wait(view, log, qtbot)
    assert log[: log.index("blit")] == ["render"], log


def test_a_changed_camera_actor_or_dataset_renders_on_the_next_paint(window, qtbot):
    view = window.cameras.views[0]
    _settled(view, qtbot)
    log = _event_log(view)
    changes = (
        lambda: view.plotter.camera.Azimuth(15),
        lambda: view.set_visible("surface", False),
        lambda: view.datasets["surface"].Modified(),
    )
    for i, change in enumerate(changes, start=1):
        change()
        view.plotter.update()
        qtbot.waitUntil(lambda i=i: log.count("render") == i, timeout=5000)


@PAINT_REUSES_FRAMES
def test_the_frame_shown_without_a_render_is_the_rendered_frame(window, qtbot):
    view = window.cameras.views[0]
    view.plotter.camera.Azimuth(30)
    view.render()
    _settled(view, qtbot)
    log = _event_log(view)
    shown = _image(view)  # a grab of the unchanged scene: blitted, not rendered (synchronous)
    assert log == ["blit"]
    view.plotter._shown_stamp = None  # forget the frame: the next paint renders afresh
    rendered = _image(view)
    assert log == ["blit", "render", "blit"]
    assert np.array_equal(shown, rendered)


@PAINT_REUSES_FRAMES
@pytest.mark.parametrize("large", [False, True], ids=["small", "large"])
def test_a_new_mesh_is_rendered_once_in_each_view_of_the_tab(window, qtbot, large):
    """A frame of a 10⁶-face mesh takes a fraction of a second in software OpenGL: fitting
    the camera to the new mesh must not draw one more (PyVista's ``reset_camera`` does).

    Positive events first: each view has rendered the new mesh and shown it, then one more
    paint of each view has come, which would render if the scene had changed after its
    frame (a camera fitted without a render); only then are the renders counted."""
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel
    from mesh_duality.core import generators

    panel = window.panel(MeshPanel)
    if large:  # the large-mesh path: the primal first, the dual a turn of the loop later
        window.cameras.lod.face_threshold = 100
    views = (panel.primal, panel.dual_view)
    for view in views:
        _settled(view, qtbot)
    logs = {view: _event_log(view) for view in views}
    window.document.set_mesh(generators.icosphere(2))  # 320 faces
    qtbot.waitUntil(lambda: not panel.dual_pending(), timeout=5000)
    for view in views:  # rendered, then that frame shown
        log = logs[view]
        qtbot.waitUntil(
            lambda log=log: "render" in log and "blit" in log[log.index("render") :],
            timeout=5000,
        )
        _settled(view, qtbot)
        _paint_and_wait(view, log, qtbot)
    assert panel.primal.datasets["surface"].n_cells == 320
    assert {view.title.text(): logs[view].count("render") for view in views} == {
        panel.primal.title.text(): 1,
        panel.dual_view.title.text(): 1,
    }


@PAINT_REUSES_FRAMES
def test_the_frame_is_copied_to_the_widget_unfiltered_and_unchanged(window, qtbot):
    """The widget's copy of VTK's frame is a nearest blit when both have one size (Mesa
    copies memory; a linear one compiles a shader per view): the pixels of pyvistaqt's
    linear blit, and pyvistaqt's filter is left as it was."""
    from pyvistaqt import QtInteractor, rwi

    view = window.cameras.views[0]
    view.plotter.camera.Azimuth(30)  # not a face-on view: edges at every slope
    view.render()
    _settled(view, qtbot)
    renders: list[object] = []
    view.plotter.render_window.AddObserver("EndEvent", lambda *_: renders.append(1))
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
    assert renders == []  # both grabs (synchronous) copied the same frame, neither rendered
    assert filters == [0x2600]  # GL_NEAREST, through the override only
    assert rwi.GL_LINEAR == 0x2601
    assert np.array_equal(nearest, linear)
