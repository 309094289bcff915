"""Teaching mode: drag a vertex and watch the barycenters, the dual and Theorem 1 follow."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from scipy.spatial import cKDTree

from mesh_duality.app.gui.panels.mesh_panel import MeshPanel
from mesh_duality.core.theorem import theorem1_residuals

pytestmark = pytest.mark.gui


def _barycenters(points: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Hand-computed barycenters b_j = (p_a + p_b + p_c) / 3, independent of the core."""
    return (points[faces[:, 0]] + points[faces[:, 1]] + points[faces[:, 2]]) / 3.0


def _neighbours(faces: np.ndarray, v: int) -> np.ndarray:
    ring = np.unique(faces[np.any(faces == v, axis=1)])
    return ring


def _check_follows(window, v: int) -> None:
    panel = window.panel(MeshPanel)
    mesh = window.document.mesh
    points, faces = np.asarray(mesh.points), np.asarray(mesh.faces)
    # the view gives every dual face corners of its own: each corner is a barycenter, and
    # each barycenter is a corner of the three dual faces of its triangle's vertices
    corners = np.asarray(panel.dual_view.datasets["dual faces"].points)
    distance, nearest = cKDTree(_barycenters(points, faces)).query(corners)
    assert distance.max() < 1e-12
    assert np.array_equal(np.bincount(nearest, minlength=faces.shape[0]), np.full(len(faces), 3))
    res = theorem1_residuals(mesh)
    ring = _neighbours(faces, v)
    checked = np.isin(res.vertices, ring)
    assert checked.sum() == ring.size  # the cow is closed: every neighbour is internal
    assert res.relative_residual[checked].max() < 1e-12


def test_move_vertex_updates_dual_theorem1_and_undo_redo(window):
    doc = window.document
    before = np.array(doc.mesh.points)
    v = 1234
    diag = float(np.linalg.norm(np.ptp(before, axis=0)))
    target = before[v] + np.array([0.03, -0.02, 0.05]) * diag
    window.editor.move_vertex(v, target)
    after = np.asarray(doc.mesh.points)
    assert np.array_equal(after[v], target)
    others = np.arange(before.shape[0]) != v
    assert np.array_equal(after[others], before[others])
    _check_follows(window, v)
    # the primal surface shown moved too (updated in place)
    surface = window.panel(MeshPanel).primal.datasets["surface"]
    assert np.array_equal(np.asarray(surface.points)[v], target)
    assert len(window.history.undo_stack) == 1
    window.undo_action.trigger()
    assert np.array_equal(np.asarray(doc.mesh.points), before)
    _check_follows(window, v)
    window.redo_action.trigger()
    assert np.array_equal(np.asarray(doc.mesh.points)[v], target)
    assert np.array_equal(np.asarray(doc.mesh.points)[others], before[others])


def test_drag_is_throttled_and_recorded_once(window, qtbot):
    editor, doc = window.editor, window.document
    before = np.array(doc.mesh.points)
    v = 77
    editor.begin_drag(v)
    step = 1e-3 * np.linalg.norm(np.ptp(before, axis=0))
    for i in range(1, 21):  # 20 mouse moves in a burst: at most one update per 30 ms
        editor.drag_to(before[v] + i * step)
    assert editor.updates <= 2
    editor.end_drag()
    assert np.array_equal(np.asarray(doc.mesh.points)[v], before[v] + 20 * step)
    assert len(window.history.undo_stack) == 1
    change = window.history.undo_stack[0]
    np.testing.assert_allclose(change.delta, [[20 * step] * 3], rtol=1e-12)
    window.history.undo()
    assert np.array_equal(np.asarray(doc.mesh.points), before)


def test_real_mouse_drag_in_the_primal_view(window, qtbot):
    panel = window.panel(MeshPanel)
    editor, doc = window.editor, window.document
    widget = panel.primal.plotter.interactor
    before = np.array(doc.mesh.points)
    camera = panel.primal.plotter.camera
    position = tuple(camera.position)
    direction = np.array(camera.direction)
    # a vertex of a face under the middle of the view
    w, h = widget.width(), widget.height()
    start = None
    for dx in range(0, w // 3, 10):
        vertex = editor.pick(*editor.widget_to_display(w / 2 + dx, h / 2))
        if vertex is not None:
            break
    assert vertex is not None
    x, y = editor.display_to_widget(*editor.project(before[vertex]))
    start = QPoint(round(x), round(y))
    assert editor.pick(*editor.widget_to_display(start.x(), start.y())) == vertex
    window.editor.set_enabled(True)
    qtbot.mousePress(widget, Qt.MouseButton.LeftButton, pos=start)
    assert editor.vertex == vertex
    end = start + QPoint(40, -25)
    qtbot.mouseMove(widget, start + QPoint(20, -12))
    qtbot.wait(40)
    qtbot.mouseMove(widget, end)
    qtbot.mouseRelease(widget, Qt.MouseButton.LeftButton, pos=end)
    after = np.asarray(doc.mesh.points)
    moved = after[vertex] - before[vertex]
    assert np.linalg.norm(moved) > 0
    # dragged in the view plane: no motion along the camera direction
    assert abs(moved @ direction) < 1e-9 * np.linalg.norm(moved)
    # and it lands under the mouse
    px, py = editor.display_to_widget(*editor.project(after[vertex]))
    assert abs(px - end.x()) < 1.5 and abs(py - end.y()) < 1.5
    # the camera did not rotate, and only this vertex moved
    assert tuple(camera.position) == position
    others = np.arange(before.shape[0]) != vertex
    assert np.array_equal(after[others], before[others])
    assert len(window.history.undo_stack) == 1
    _check_follows(window, vertex)
    window.history.undo()
    assert np.array_equal(np.asarray(doc.mesh.points), before)


def test_press_off_the_mesh_rotates_the_camera_as_usual(window, qtbot):
    panel = window.panel(MeshPanel)
    window.editor.set_enabled(True)
    widget = panel.primal.plotter.interactor
    corner = QPoint(3, 3)
    assert window.editor.pick(*window.editor.widget_to_display(3, 3)) is None
    qtbot.mousePress(widget, Qt.MouseButton.LeftButton, pos=corner)
    assert window.editor.vertex is None
    qtbot.mouseRelease(widget, Qt.MouseButton.LeftButton, pos=corner)
    assert window.history.undo_stack == []
