"""Edit a vertex and watch ("Teaching mode"): drag primal vertices in a 3D view.

With "Edit vertices" on, a left press on the surface picks the nearest corner of the picked
face; moving the mouse drags that vertex in the plane through it perpendicular to the
camera's view direction; release ends the drag. Every ~30 ms the new positions go to
``Document.move_points`` (``TriMesh.with_points`` keeps the topology), so the incident
barycenters b_i, the dual M', the Theorem 1 sums (eqs. 1–2) and the reconstruction follow
live. One drag is recorded once in the history as (vertex, old, new).

The mouse events are taken in a Qt event filter on the view's interactor widget, so the
camera does not rotate while a vertex is dragged; a press that misses the mesh rotates the
camera as usual.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from PySide6.QtCore import QEvent, QObject, Qt, QTimer
from PySide6.QtWidgets import (
    QCheckBox,
    QDialog,
    QDialogButtonBox,
    QDoubleSpinBox,
    QFormLayout,
    QPushButton,
    QSpinBox,
)
from vtkmodules.vtkRenderingCore import vtkCellPicker

from ..scene.primal import point_polydata
from .guard import qt_virtual

if TYPE_CHECKING:
    from .document import Document
    from .history import History
    from .views import MeshView

THROTTLE_MS = 30
"""At most one geometry update per this many milliseconds while dragging."""


class VertexEditor(QObject):
    """Picks and drags vertices of ``document.mesh`` shown as key ``surface_key`` in ``view``."""

    def __init__(
        self,
        view: MeshView,
        document: Document,
        history: History | None = None,
        surface_key: str = "surface",
    ) -> None:
        super().__init__(view)
        self.view = view
        self.document = document
        self.history = history
        self.surface_key = surface_key
        self.checkbox = QCheckBox("Edit vertices")
        self.checkbox.setToolTip(
            "Drag a vertex with the left mouse button: its barycenters, the dual, the "
            "Theorem 1 sums and the reconstruction follow"
        )
        self.displace_button = QPushButton("Move vertex…")
        self.displace_button.setToolTip("Type a displacement dx, dy, dz for one vertex")
        self.displace_button.clicked.connect(self.displace_dialog)
        self.vertex: int | None = None
        """The vertex being dragged (None when not dragging)."""
        self.last_vertex: int | None = None
        self._start: np.ndarray | None = None
        self._plane_normal: np.ndarray | None = None
        self._pending: np.ndarray | None = None
        self.updates = 0
        """Geometry updates sent to the document (tests check the throttling)."""
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(THROTTLE_MS)
        self._timer.timeout.connect(self._apply_pending)
        self._picker = vtkCellPicker()
        self._picker.SetTolerance(0.002)
        view.when_created(lambda: view.plotter.interactor.installEventFilter(self))

    @property
    def enabled(self) -> bool:
        return self.checkbox.isChecked()

    def set_enabled(self, on: bool) -> None:
        self.checkbox.setChecked(on)

    # ------------------------------------------------------------------ geometry helpers
    @property
    def renderer(self):
        return self.view.plotter.renderer

    def _display_height(self) -> int:
        return int(self.view.plotter.render_window.GetSize()[1])

    def _scale(self) -> float:
        return float(self.view.plotter.interactor.devicePixelRatioF())

    def widget_to_display(self, x: float, y: float) -> tuple[float, float]:
        """Qt widget coordinates (top-left origin) to VTK display coordinates."""
        s = self._scale()
        return x * s, self._display_height() - y * s - 1

    def display_to_widget(self, x: float, y: float) -> tuple[float, float]:
        s = self._scale()
        return x / s, (self._display_height() - 1 - y) / s

    def project(self, point) -> tuple[float, float]:
        """World point to VTK display coordinates."""
        r = self.renderer
        r.SetWorldPoint(*np.asarray(point, dtype=float), 1.0)
        r.WorldToDisplay()
        x, y, _ = r.GetDisplayPoint()
        return x, y

    def _ray(self, x: float, y: float) -> tuple[np.ndarray, np.ndarray]:
        r = self.renderer
        ends = []
        for z in (0.0, 1.0):
            r.SetDisplayPoint(x, y, z)
            r.DisplayToWorld()
            w = np.array(r.GetWorldPoint(), dtype=float)
            ends.append(w[:3] / w[3])
        return ends[0], ends[1] - ends[0]

    def view_plane_point(self, x: float, y: float) -> np.ndarray:
        """Where the mouse ray through display (x, y) meets the drag plane (through the
        vertex, perpendicular to the camera direction)."""
        origin, direction = self._ray(x, y)
        n = self._plane_normal
        denom = float(direction @ n)
        if abs(denom) < 1e-300:
            return self._start.copy()
        t = float((self._start - origin) @ n) / denom
        return origin + t * direction

    # ------------------------------------------------------------------ picking
    def pick(self, x: float, y: float) -> int | None:
        """The vertex under display point (x, y): nearest corner of the picked face."""
        mesh = self.document.mesh
        actor = self.view.actors.get(self.surface_key)
        if mesh is None or actor is None:
            return None
        self._picker.InitializePickList()
        self._picker.AddPickList(actor)
        self._picker.PickFromListOn()
        if not self._picker.Pick(x, y, 0, self.renderer):
            return None
        cell = self._picker.GetCellId()
        if cell < 0 or cell >= mesh.n_faces:
            return None
        corners = np.asarray(mesh.faces[cell])
        hit = np.array(self._picker.GetPickPosition())
        d = np.linalg.norm(np.asarray(mesh.points)[corners] - hit, axis=1)
        return int(corners[int(np.argmin(d))])

    # ------------------------------------------------------------------ dragging
    def begin_drag(self, vertex: int) -> None:
        mesh = self.document.mesh
        assert mesh is not None
        self.vertex = int(vertex)
        self.last_vertex = self.vertex
        self._start = np.array(mesh.points[self.vertex], dtype=np.float64)
        camera = self.renderer.GetActiveCamera()
        n = np.array(camera.GetDirectionOfProjection(), dtype=float)
        self._plane_normal = n / np.linalg.norm(n)
        self._pending = None

    def drag_to_display(self, x: float, y: float) -> None:
        """Move the dragged vertex under display point (x, y) (throttled)."""
        if self.vertex is None:
            return
        self.drag_to(self.view_plane_point(x, y))

    def drag_to(self, position) -> None:
        """Move the dragged vertex to world ``position`` (throttled to one update / 30 ms)."""
        if self.vertex is None:
            return
        self._pending = np.asarray(position, dtype=np.float64).reshape(3)
        if not self._timer.isActive():
            self._apply_pending()
            self._timer.start()

    def _apply_pending(self) -> None:
        if self.vertex is None or self._pending is None:
            return
        mesh = self.document.mesh
        points = np.array(mesh.points, dtype=np.float64)
        points[self.vertex] = self._pending
        self._pending = None
        self.view.show(
            "edited vertex",
            point_polydata(points[self.vertex]),
            color="#ff7f0e",
            point_size=14,
            render_points_as_spheres=True,
        )
        self.document.move_points(points)  # the panel re-renders the view
        self.updates += 1

    def end_drag(self) -> None:
        """Apply the last position and record the whole drag once in the history."""
        if self.vertex is None:
            return
        self._timer.stop()
        self._apply_pending()
        vertex, start = self.vertex, self._start
        self.vertex = None
        end = np.array(self.document.mesh.points[vertex], dtype=np.float64)
        if self.history is not None:
            self.history.record_move([vertex], start[None, :], end[None, :])

    def move_vertex(self, vertex: int, position) -> None:
        """One programmatic edit: a whole drag from the current position to ``position``."""
        self.begin_drag(vertex)
        self.drag_to(position)
        self.end_drag()

    def displace(self, vertex: int, delta) -> None:
        mesh = self.document.mesh
        if mesh is None:
            return
        self.move_vertex(vertex, np.asarray(mesh.points[vertex], dtype=float) + delta)

    def displace_dialog(self) -> None:
        """A small dialog: vertex index and dx, dy, dz."""
        mesh = self.document.mesh
        if mesh is None:
            return
        dialog = QDialog(self.view)
        dialog.setWindowTitle("Move vertex")
        form = QFormLayout(dialog)
        index = QSpinBox()
        index.setRange(0, mesh.n_vertices - 1)
        index.setValue(self.last_vertex or 0)
        form.addRow("Vertex", index)
        spins = []
        step = 0.01 * float(np.linalg.norm(np.ptp(np.asarray(mesh.points), axis=0)))
        for name in ("dx", "dy", "dz"):
            spin = QDoubleSpinBox()
            spin.setDecimals(6)
            spin.setRange(-1e6, 1e6)
            spin.setSingleStep(step or 0.01)
            form.addRow(name, spin)
            spins.append(spin)
        buttons = QDialogButtonBox(
            QDialogButtonBox.StandardButton.Ok | QDialogButtonBox.StandardButton.Cancel
        )
        buttons.accepted.connect(dialog.accept)
        buttons.rejected.connect(dialog.reject)
        form.addRow(buttons)
        if dialog.exec() == QDialog.DialogCode.Accepted:
            self.displace(index.value(), np.array([s.value() for s in spins]))

    # ------------------------------------------------------------------ mouse
    @qt_virtual(False)
    def eventFilter(self, obj, event) -> bool:  # Qt API name
        kind = event.type()
        if not self.enabled and self.vertex is None:
            return False
        if kind == QEvent.Type.MouseButtonPress and event.button() == Qt.MouseButton.LeftButton:
            pos = event.position()
            vertex = self.pick(*self.widget_to_display(pos.x(), pos.y()))
            if vertex is None:
                return False  # missed the mesh: rotate the camera as usual
            self.begin_drag(vertex)
            return True
        if kind == QEvent.Type.MouseMove and self.vertex is not None:
            pos = event.position()
            self.drag_to_display(*self.widget_to_display(pos.x(), pos.y()))
            return True
        if kind == QEvent.Type.MouseButtonRelease and self.vertex is not None:
            pos = event.position()
            self.drag_to_display(*self.widget_to_display(pos.x(), pos.y()))
            self.end_drag()
            return True
        return False
