"""Teaching mode: undo/redo of parameters and vertex edits, reset to paper defaults."""

from __future__ import annotations

import numpy as np
import pytest

from mesh_duality.app.gui.history import ParameterChange, VertexMove
from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

pytestmark = pytest.mark.gui


def _panel(window, name):
    return next((p for p in window.panels if type(p).__name__ == name), None)


def test_parameter_changes_undo_and_redo_exactly(window, qtbot):
    mesh_panel = window.panel(MeshPanel)
    history = window.history
    s0 = mesh_panel.get_state()
    assert s0["show_vertices"] is False
    mesh_panel.show_vertices.setChecked(True)
    # the debounced watcher records it without being asked
    qtbot.waitUntil(lambda: len(history.undo_stack) == 1, timeout=3000)
    s1 = mesh_panel.get_state()
    assert s1 == {**s0, "show_vertices": True}
    mesh_panel.palette.setCurrentIndex(1)
    history.watcher.flush()
    s2 = mesh_panel.get_state()
    assert s2["palette"] != s0["palette"]
    assert [type(c) for c in history.undo_stack] == [ParameterChange, ParameterChange]
    window.undo_action.trigger()
    assert mesh_panel.get_state() == s1
    window.undo_action.trigger()
    assert mesh_panel.get_state() == s0
    assert not window.undo_action.isEnabled()
    window.redo_action.trigger()
    assert mesh_panel.get_state() == s1
    window.redo_action.trigger()
    assert mesh_panel.get_state() == s2
    assert not window.redo_action.isEnabled()
    # undoing is not itself recorded
    history.watcher.flush()
    assert len(history.undo_stack) == 2


def test_new_change_after_undo_drops_the_redo_branch(window):
    mesh_panel = window.panel(MeshPanel)
    history = window.history
    mesh_panel.show_normals.setChecked(True)
    history.watcher.flush()
    history.undo()
    assert history.can_redo()
    mesh_panel.show_boundary.setChecked(False)
    history.watcher.flush()
    assert not history.can_redo()
    assert mesh_panel.get_state()["show_normals"] is False


def test_vertex_edits_and_parameters_interleave(window):
    doc, history = window.document, window.history
    mesh_panel = window.panel(MeshPanel)
    p0 = np.array(doc.mesh.points)
    s0 = mesh_panel.get_state()
    window.editor.displace(10, np.array([0.01, 0.0, 0.0]))
    mesh_panel.overlay.setChecked(True)
    history.watcher.flush()
    window.editor.displace(20, np.array([0.0, -0.02, 0.0]))
    assert [type(c) for c in history.undo_stack] == [VertexMove, ParameterChange, VertexMove]
    # a move stores only the moved vertex, not a snapshot of the mesh
    assert history.undo_stack[0].indices.tolist() == [10]
    assert history.undo_stack[0].old.shape == (1, 3)
    p2 = np.array(doc.mesh.points)
    history.undo()
    history.undo()
    assert mesh_panel.get_state() == s0
    history.undo()
    assert np.array_equal(np.asarray(doc.mesh.points), p0)
    for _ in range(3):
        history.redo()
    assert np.array_equal(np.asarray(doc.mesh.points), p2)
    assert mesh_panel.get_state()["overlay"] is True


def test_reset_to_paper_defaults_and_undo(window):
    history = window.history
    smoothing = _panel(window, "SmoothingPanel")
    recon = _panel(window, "ReconstructionPanel")
    noise = _panel(window, "NoisePanel")
    assert smoothing is not None and recon is not None
    smoothing.set_parameters(0.5, -0.53, 4)
    assert recon.method.findData("least-squares") >= 0  # the method's name in core
    recon.set_state({"method": "least-squares"})
    assert recon.get_state() == {"method": "least-squares"}
    if noise is not None:
        noise.epsilon.setValue(1e-3)
    history.watcher.flush()
    changed = {n: p.get_state() for n, p in ((type(p).__name__, p) for p in window.panels)}
    assert smoothing.get_state()["k"] == 4
    assert recon.get_state()["method"] != "auto"
    before = len(history.undo_stack)
    window.history.reset_to_paper_defaults()
    n_changes = len(history.undo_stack) - before
    assert n_changes == len([p for p in window.panels if changed[type(p).__name__] !=
                             history.watcher.states[type(p).__name__]])  # fmt: skip
    s = smoothing.get_state()
    assert (s["lambda"], s["mu"], s["k"]) == (0.6, -0.5640, 10)
    assert recon.get_state() == {"method": "auto"}
    if noise is not None:
        assert noise.epsilon.value() == 5e-6
    claims = _panel(window, "ClaimsPanel")
    if claims is not None:
        assert claims.get_state() == {"lambda": 0.6, "mu": -0.5640}
    # one undo per panel that changed brings back the previous parameters exactly
    for _ in range(n_changes):
        history.undo()
    for p in window.panels:
        assert p.get_state() == changed[type(p).__name__], type(p).__name__
    if noise is not None:
        assert noise.epsilon.value() == 1e-3


def test_other_tabs_follow_a_vertex_edit(window, wait_jobs):
    recon = _panel(window, "ReconstructionPanel")
    inspector = _panel(window, "InspectorPanel")
    window.editor.displace(300, np.array([0.0, 0.0, 0.04]))
    moved = np.asarray(window.document.mesh.points)
    if recon is not None:
        window.tabs.setCurrentWidget(recon)
        wait_jobs(window)
        assert np.array_equal(recon.reference, moved)
        np.testing.assert_allclose(recon.result.points, moved, atol=1e-9)
    if inspector is not None:
        window.tabs.setCurrentWidget(inspector)
        surface = inspector.main.datasets["surface"]
        assert np.array_equal(np.asarray(surface.points), moved)
