"""3D views: a pyvistaqt QtInteractor with a title, in-place updates and linked cameras.

A view creates its interactor (a render window and an OpenGL context, ~0.1 s each under
software GL) only when its tab is first shown or it is first used, so the window opens
with just the views of the visible tab; and it renders a frame only when its scene
changed (:class:`_Interactor`), so an expose or a tab shown again costs a blit.
"""

from __future__ import annotations

import functools
import weakref
from collections.abc import Callable

import numpy as np
import pyvista as pv
import shiboken6
from PySide6.QtWidgets import QLabel, QVBoxLayout, QWidget

# pyvistaqt takes its Qt classes through qtpy, which picks its binding when first imported
# (here, or by app._compat.qtpy in the window's entry point): with PySide6 imported already
# (above) and no FORCE_QT_API, qtpy takes PySide6 whatever QT_API says, so the window never
# loads a second Qt; nothing of ours sets QT_API.
from pyvistaqt import QtInteractor

from .._compat import pyvistaqt as pyvistaqt_compat
from .anti_aliasing import GL_RENDERER, AntiAliasing
from .back_faces import FaceCulling
from .interaction import InteractionLOD

VIEW_PRESETS = {
    "+X": ((1, 0, 0), (0, 0, 1)),
    "-X": ((-1, 0, 0), (0, 0, 1)),
    "+Y": ((0, 1, 0), (0, 0, 1)),
    "-Y": ((0, -1, 0), (0, 0, 1)),
    "+Z": ((0, 0, 1), (0, 1, 0)),
    "-Z": ((0, 0, -1), (0, 1, 0)),
    "iso": ((1, 1, 1), (0, 0, 1)),
}
"""Camera direction (from the focal point towards the eye) and view-up of each preset."""

HOME_VIEW = "+Z"
"""The direction a view first looks from: down −Z with +Y up, as MeshLab and ParaView
open a mesh (files are mostly modelled Y-up), not PyVista's isometric default."""


def scene_stamp(render_window) -> tuple:
    """What a frame of ``render_window`` depends on, as VTK modification times: its size,
    every renderer, camera and light, and every prop with its mapper and the mapper's
    input. VTK's modification times come from one global counter, so a change to any of
    them (a moved camera, a toggled actor, ``dataset.Modified()``) changes the stamp."""
    parts: list = [render_window.GetSize(), render_window.GetMTime()]
    renderers = render_window.GetRenderers()
    renderers.InitTraversal()
    for _ in range(renderers.GetNumberOfItems()):
        renderer = renderers.GetNextItem()
        parts += [renderer.GetMTime(), renderer.GetActiveCamera().GetMTime()]
        lights = renderer.GetLights()
        lights.InitTraversal()
        parts += [lights.GetNextItem().GetMTime() for _ in range(lights.GetNumberOfItems())]
        props = renderer.GetViewProps()
        props.InitTraversal()
        for _ in range(props.GetNumberOfItems()):
            prop = props.GetNextProp()
            parts.append(prop.GetMTime())
            mapper = prop.GetMapper() if hasattr(prop, "GetMapper") else None
            if mapper is not None:
                data = mapper.GetInputDataObject(0, 0)
                parts += [mapper.GetMTime(), data.GetMTime() if data is not None else 0]
    return tuple(parts)


class _Interactor(QtInteractor):
    """A QtInteractor that does not render a frame it already shows.

    pyvistaqt renders on every paint but the one a render schedules (an expose, the
    window's second paint after it is shown, a tab shown again), because PyVista changes
    the scene without telling the widget. Here a paint renders only when
    :func:`scene_stamp` differs from the frame last shown (or the GL context or the size is
    new); otherwise it only blits VTK's framebuffer. On a 10⁶-face mesh in software
    OpenGL a render takes seconds: the window's first picture is rendered once, not
    twice."""

    def __init__(self, *args, **kwargs) -> None:
        self._shown_stamp: tuple | None = None
        self.context_made: Callable[[str | None], None] | None = None
        """Called with ``GL_RENDERER`` whenever Qt makes the widget's OpenGL context."""
        super().__init__(*args, **kwargs)
        # a weak reference: VTK holds its observers strongly and would pin the widget
        self.render_window.AddObserver(
            "WindowFrameEvent", functools.partial(_frame_shown, weakref.ref(self))
        )

    def initializeGL(self) -> None:
        self._shown_stamp = None  # a new context: VTK's framebuffer is gone
        super().initializeGL()
        if self.context_made is not None:  # (the context is current here)
            context = self.context()
            renderer = context.functions().glGetString(GL_RENDERER) if context else None
            self.context_made(renderer)

    def close(self) -> None:
        """pyvistaqt's close, then the Python wrapper of the context's surface is let go.

        Qt deletes that surface (a ``QSurface``, not a QObject: shiboken is not told) with
        the widget, but pyvistaqt keeps its wrapper when the window goes first, so shiboken
        keeps the wrapper registered at a freed address. At PySide 6.6 a Qt object made
        later at that address came back to Python as that ``QSurface`` (CI: a ``QAction``
        and a ``QOpenGLContext`` of the next window, 2 of ~900 windows). The surface is
        taken through the public ``context().surface()`` (shiboken hands back the wrapper
        pyvistaqt holds) and invalidated; pyvistaqt treats an invalid wrapper as a context
        already gone."""
        context = self.context() if shiboken6.isValid(self) else None
        surface = context.surface() if context is not None else None
        super().close()
        if surface is not None and shiboken6.isValid(surface):
            shiboken6.invalidate(surface)

    def resizeGL(self, w: int, h: int) -> None:
        self._shown_stamp = None
        super().resizeGL(w, h)

    def paintGL(self) -> None:
        render_window = self._RenderWindow
        if (
            self._shown_stamp is not None
            and render_window is not None
            and scene_stamp(render_window) == self._shown_stamp
        ):
            self._frame_fresh = True  # pyvistaqt then blits without rendering
        super().paintGL()


pyvistaqt_compat.nearest_blit(_Interactor)  # each view's first frame (app._compat.pyvistaqt)


def _frame_shown(widget_ref, render_window, _event) -> None:
    widget = widget_ref()
    if widget is None:
        return
    if render_window.GetDoubleBuffer() and not render_window.GetSwapBuffers():
        widget._shown_stamp = None  # a back-buffer render (picking): not what is shown
    else:
        widget._shown_stamp = scene_stamp(render_window)


class MeshView(QWidget):
    """A titled 3D view. Datasets are added once per key and then updated in place.

    ``anti_aliasing``: the multisampling policy the view follows (the window's, shared by
    its views; a policy of its own when not given)."""

    def __init__(
        self,
        title: str,
        parent: QWidget | None = None,
        anti_aliasing: AntiAliasing | None = None,
    ) -> None:
        super().__init__(parent)
        self.title = QLabel(title)
        self.title.setObjectName("viewTitle")
        self.title.setMinimumWidth(40)  # a long title is clipped, never widens the window
        self.title.setToolTip(title)
        self._layout = QVBoxLayout(self)
        self._layout.setContentsMargins(0, 0, 0, 0)
        self._layout.setSpacing(2)
        self._layout.addWidget(self.title)
        self._placeholder = QWidget(self)
        self._layout.addWidget(self._placeholder, 1)
        self._plotter: QtInteractor | None = None
        self._on_created: list[Callable[[], None]] = []
        self._closed = False
        self._creating = False
        self.datasets: dict[str, pv.DataSet] = {}
        self.actors: dict[str, object] = {}
        self.anti_aliasing = anti_aliasing or AntiAliasing()
        self.anti_aliasing.attach(self)
        self._multisampling = True
        """The panel's wish (off for large meshes, while a slider is held)."""

    # ------------------------------------------------------------------ lazy interactor
    @property
    def plotter(self) -> QtInteractor:
        """The interactor, created on first use."""
        if self._plotter is None:
            self._create()
        return self._plotter

    @property
    def is_created(self) -> bool:
        return self._plotter is not None

    def when_created(self, callback: Callable[[], None]) -> None:
        """Run ``callback`` once the interactor exists (now if it already does)."""
        if self._plotter is not None:
            callback()
        else:
            self._on_created.append(callback)

    def _create(self) -> None:
        if self._closed:
            raise RuntimeError(f"view {self.title.text()!r} is closed")
        if self._creating:
            raise RuntimeError(f"view {self.title.text()!r} used while its interactor is made")
        self._creating = True
        try:
            plotter = _Interactor(self, auto_update=False, multi_samples=self._samples())
        finally:
            self._creating = False
        self._plotter = plotter
        plotter.context_made = self._context_made
        plotter.set_background("white")
        direction, up = VIEW_PRESETS[HOME_VIEW]
        camera = plotter.camera  # (a linked view takes the shared camera after this)
        camera.focal_point = (0.0, 0.0, 0.0)
        camera.position = direction
        camera.up = up
        self._layout.replaceWidget(self._placeholder, self._plotter.interactor)
        self._placeholder.deleteLater()
        callbacks, self._on_created = self._on_created, []
        for callback in callbacks:
            callback()

    def ensure_created(self) -> None:
        """Create the interactor now, if it is not made yet or being made.

        The panel calls this when its tab is shown. The window must already hold one
        OpenGL widget when it is first shown (:class:`MainWindow` makes the current tab's
        views before showing): the first QOpenGLWidget added to a visible window makes Qt
        recreate that window, re-entering show events, and VTK crashes at teardown."""
        if self._plotter is None and not self._closed and not self._creating:
            self._create()

    # ------------------------------------------------------------------ content
    def show(self, key: str, dataset: pv.DataSet, **add_mesh_kwargs) -> object:  # type: ignore[override]
        """Show ``dataset`` under ``key``: a new actor the first time or when the cells change,
        else the points and arrays are copied into the dataset already shown."""
        current = self.datasets.get(key)
        if current is not None and _same_cells(current, dataset):
            current.points[:] = dataset.points
            for name in dataset.point_data:
                current.point_data[name] = dataset.point_data[name]
            for name in dataset.cell_data:
                current.cell_data[name] = dataset.cell_data[name]
            current.Modified()
            return self.actors[key]
        actor = self.plotter.add_mesh(dataset, name=key, render=False, **add_mesh_kwargs)
        self.datasets[key] = dataset
        self.actors[key] = actor
        return actor

    def remove(self, key: str) -> None:
        if key in self.actors:
            self.plotter.remove_actor(self.actors.pop(key), render=False)
            self.datasets.pop(key, None)

    def set_visible(self, key: str, visible: bool) -> None:
        actor = self.actors.get(key)
        if actor is not None:
            actor.SetVisibility(bool(visible))

    def clear(self) -> None:
        for key in list(self.actors):
            self.remove(key)
        if self.plotter.legend is not None:
            self.plotter.remove_legend(render=False)
        for title in list(self.plotter.scalar_bars.keys()):
            self.plotter.remove_scalar_bar(title, render=False)

    def set_multisampling(self, on: bool) -> None:
        """Multisample anti-aliasing as the window's policy says (``on``) or off. Off for
        meshes above the level-of-detail threshold: their triangles are smaller than a
        pixel, so MSAA changes almost nothing but costs ~2× per frame in software OpenGL."""
        self._multisampling = on
        self.apply_samples()

    def apply_samples(self) -> None:
        """Give the render window the multisamples the policy and the panel ask for (VTK
        makes its framebuffers again at the next render when they change)."""
        if self._plotter is not None:
            self._plotter.render_window.SetMultiSamples(self._samples())

    def _samples(self) -> int:
        return self.anti_aliasing.samples if self._multisampling else 0

    def _context_made(self, renderer: str | None) -> None:
        self.anti_aliasing.note_renderer(renderer)
        self.apply_samples()  # before the context's first frame

    def render(self) -> None:
        """Render, if the interactor exists (a view never shown has nothing to draw)."""
        if self._plotter is not None:
            self._plotter.render()

    # ------------------------------------------------------------------ camera
    def view_preset(self, name: str) -> None:
        direction, up = VIEW_PRESETS[name]
        camera = self.plotter.camera
        focal = np.array(camera.focal_point)
        distance = max(camera.distance, 1e-12)
        d = np.asarray(direction, dtype=float)
        camera.position = tuple(focal + distance * d / np.linalg.norm(d))
        camera.up = up
        self.reset_camera()
        self.render()

    def reset_camera(self, bounds: tuple[float, ...] | None = None) -> None:
        """Fit the camera to the visible props (or ``bounds``) without rendering: PyVista's
        ``Plotter.reset_camera`` renders whatever its ``render`` argument says, a second
        full frame on every new mesh (0.17 s at 1.25·10⁶ faces in software OpenGL)."""
        self.plotter.renderer.reset_camera(render=False, bounds=bounds)

    def close_view(self) -> None:
        self._closed = True
        self._on_created.clear()
        if self._plotter is not None:
            self._plotter.close()


def _same_cells(a: pv.DataSet, b: pv.DataSet) -> bool:
    if a.n_points != b.n_points or a.n_cells != b.n_cells or type(a) is not type(b):
        return False
    if isinstance(a, pv.PolyData):
        return all(
            np.array_equal(getattr(a, part), getattr(b, part))
            for part in ("faces", "lines", "verts")
        )
    return False


class CameraLink:
    """Share one vtkCamera between views; moving any of them re-renders the others, and
    large meshes are drawn coarsely while the camera moves (:class:`InteractionLOD`) and
    without the faces they hide (:class:`FaceCulling`); the views anti-alias as
    :class:`AntiAliasing` says."""

    def __init__(self) -> None:
        self.lod = InteractionLOD()
        self.culling = FaceCulling()
        self.anti_aliasing = AntiAliasing()
        """The multisampling of every view of the window (:mod:`app.gui.anti_aliasing`)."""
        self.views: list[MeshView] = []
        self.enabled = True
        self.parallel_projection = False
        self._camera = None
        self._rendering = False

    def add(self, view: MeshView) -> None:
        """Link ``view``; its camera joins when its interactor is created."""
        self.views.append(view)
        view.when_created(lambda: self._created(view))

    def created_views(self) -> list[MeshView]:
        return [view for view in self.views if view.is_created]

    def _created(self, view: MeshView) -> None:
        if self.enabled:
            self._attach(view)
        elif self._camera is not None:
            view.plotter.camera = self._camera.copy()
        view.plotter.camera.parallel_projection = self.parallel_projection
        iren = view.plotter.iren
        iren.add_observer("StartInteractionEvent", lambda *_: self._start(view))
        iren.add_observer("EndInteractionEvent", lambda *_: self._end(view))
        iren.add_observer("InteractionEvent", lambda *_: self._sync(view))

    def _moving_together(self, source: MeshView) -> list[MeshView]:
        return self.created_views() if self.enabled else [source]

    def _start(self, source: MeshView) -> None:
        self.lod.begin(self._moving_together(source))

    def _end(self, source: MeshView) -> None:
        self.lod.end()
        self._sync(source)

    def set_enabled(self, enabled: bool) -> None:
        self.enabled = enabled
        if enabled:
            for view in self.created_views():
                self._attach(view)
        else:
            for view in self.created_views():
                view.plotter.camera = view.plotter.camera.copy()
        self.render_all()

    def set_parallel_projection(self, parallel: bool) -> None:
        self.parallel_projection = parallel
        for view in self.created_views():
            view.plotter.camera.parallel_projection = parallel
        self.render_all()

    def _attach(self, view: MeshView) -> None:
        if self._camera is None:
            self._camera = view.plotter.camera
        else:
            view.plotter.camera = self._camera

    def _sync(self, source: MeshView) -> None:
        if not self.enabled or self._rendering:
            return
        self._rendering = True
        try:
            for view in self.created_views():
                if view is not source and view.isVisible():  # hidden tabs paint when shown
                    view.render()
        finally:
            self._rendering = False

    def render_all(self) -> None:
        for view in self.created_views():
            view.render()
