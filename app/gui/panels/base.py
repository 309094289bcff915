"""What every panel (tab page) has: the document, the task runner and the camera link."""

from __future__ import annotations

import functools
import traceback
from dataclasses import dataclass, field

import numpy as np
from PySide6.QtWidgets import QComboBox, QWidget

from ...schema import Table
from ..document import Document
from ..guard import qt_virtual
from ..views import CameraLink, MeshView
from ..worker import TaskRunner


def guarded(method):
    """Run a panel slot; an exception goes to the panel's ``_report`` (an error message in the
    tab) instead of escaping the Qt event loop."""

    @functools.wraps(method)
    def wrapper(self, *args, **kwargs):
        try:
            return method(self, *args, **kwargs)
        except Exception as exc:  # reported to the user, never lost
            self._report(f"{type(exc).__name__}: {exc}", traceback.format_exc())
            return None

    return wrapper


@dataclass
class ResultMesh:
    """A computed mesh to save: positions, faces and per-vertex / per-face fields."""

    name: str
    points: np.ndarray
    faces: np.ndarray
    point_data: dict[str, np.ndarray] = field(default_factory=dict)
    face_data: dict[str, np.ndarray] = field(default_factory=dict)


class Panel(QWidget):
    """A tab page. Subclasses build their views in ``__init__`` and redraw on the signals."""

    title = "Panel"
    STATE_SCHEMA = Table(what="a table of this tab's parameters")
    """What :meth:`set_state` accepts from a session file (checked before it is called)."""

    def __init__(self, document: Document, runner: TaskRunner, cameras: CameraLink) -> None:
        super().__init__()
        self.document = document
        self.runner = runner
        self.cameras = cameras
        self.views: list[MeshView] = []
        self._stale: str | None = None
        document.mesh_changed.connect(lambda: self._document_changed("mesh"))
        document.geometry_changed.connect(lambda: self._document_changed("geometry"))

    def _document_changed(self, what: str) -> None:
        """Redraw now if this tab is shown; a hidden tab redraws when it is next shown, so
        loading a mesh only pays for the visible tab (charts and 3D views are costly)."""
        if self.isVisible():
            self._stale = None
            self._refresh(what)
        elif self._stale != "mesh":
            self._stale = what

    def large(self) -> bool:
        """Whether the mesh is above the level-of-detail threshold: edges would hide it, and
        its views do not multisample (its triangles are smaller than a pixel)."""
        mesh = self.document.mesh
        return mesh is not None and mesh.n_faces > self.cameras.lod.face_threshold

    def _refresh(self, what: str) -> None:
        if what == "mesh":
            large = self.large()
            for view in self.views:
                view.when_created(lambda view=view: view.set_multisampling(not large))
            self.on_mesh_changed()
            self.prepare_proxies()
        else:
            self.on_geometry_changed()

    def prepare_proxies(self) -> None:
        """Build the proxies of a large mesh's surfaces in the pool, for the first drag
        (:class:`app.gui.interaction.InteractionLOD`)."""
        self.cameras.lod.prepare(self.views)

    @qt_virtual()
    def showEvent(self, event) -> None:
        super().showEvent(event)
        for view in self.views:
            view.ensure_created()  # the views of a tab are made when it is first shown
        if self._stale is not None:
            what, self._stale = self._stale, None
            self._refresh(what)

    def add_view(self, title: str) -> MeshView:
        view = MeshView(title, self, self.cameras.anti_aliasing)
        self.views.append(view)
        self.cameras.add(view)
        return view

    def hold_repaints(self) -> None:
        """Hold the window's repaints until :meth:`release_repaints`: a step that computes
        and then renders its views repaints the window once (:mod:`app.gui.update_hold`)."""
        hold = getattr(self.window(), "repaint_hold", None)
        if hold is not None:
            hold.hold()

    def release_repaints(self) -> None:
        hold = getattr(self.window(), "repaint_hold", None)
        if hold is not None:
            hold.release()

    def on_mesh_changed(self) -> None:
        """A new mesh: rebuild what this panel shows."""

    def on_geometry_changed(self) -> None:
        """Points moved: by default the same as a new mesh."""
        self.on_mesh_changed()

    def plot_data(self) -> dict[str, list]:
        """Columns this panel can export as CSV (File → Export plot data)."""
        return {}

    def result_mesh(self) -> ResultMesh | None:
        """The mesh this panel computed, with its fields (File → Save result)."""
        return None

    def get_state(self) -> dict:
        """Parameters to store in a session file (plain JSON values)."""
        return {}

    def set_state(self, state: dict) -> None:
        """Restore what :meth:`get_state` returned."""

    def allow_narrow_controls(self, width: int = 110) -> None:
        """Let drop-down lists shrink below their longest item (their text is elided), so
        the window fits a laptop screen with the side panels open; with room to spare they
        still show their whole text."""
        for combo in self.findChildren(QComboBox):
            if combo.minimumWidth() == 0:
                combo.setMinimumWidth(min(width, combo.sizeHint().width()))

    def close_views(self) -> None:
        for view in self.views:
            view.close_view()
