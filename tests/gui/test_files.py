"""File menu: save result with fields, CSV export, sessions, quitting with unsaved work."""

from __future__ import annotations

import json

import numpy as np

from mesh_duality.core.io import read_fields, read_mesh
from mesh_duality.core.table1 import valence_class


def _tab(window, name):
    for i in range(window.tabs.count()):
        if window.tabs.tabText(i).replace("&&", "&").startswith(name):
            window.tabs.setCurrentIndex(i)
            return window.tabs.widget(i)
    raise AssertionError(f"no tab {name}")


def test_save_result_of_the_mesh_tab_keeps_fields(window, tmp_path):
    _tab(window, "Mesh")
    path = tmp_path / "cow-classes.ply"
    assert window.save_result(path)
    saved = read_mesh(path)
    np.testing.assert_array_equal(saved.points, window.document.mesh.points)
    point_data, _ = read_fields(path)
    k = window.document.mesh.vertex_valence
    np.testing.assert_array_equal(point_data["table1_class"], valence_class(k))


def test_save_reconstruction_with_error_and_depth(window, tmp_path, qtbot, wait_jobs):
    panel = _tab(window, "Reconstruction")
    qtbot.waitUntil(lambda: panel.result is not None, timeout=30000)
    path = tmp_path / "rebuilt.npz"
    assert window.save_result(path)
    point_data, face_data = read_fields(path)
    rebuilt = read_mesh(path)
    err = np.linalg.norm(rebuilt.points - window.document.mesh.points, axis=1)
    np.testing.assert_allclose(point_data["error"], err, atol=1e-15)
    assert err.max() < 1e-9 * window.document.mesh.bounding_box_diagonal
    assert face_data["face_bfs_depth"].min() == 0  # (names apart from the point array's)
    assert point_data["vertex_bfs_depth"].min() == 0 and set(point_data).isdisjoint(face_data)


def test_export_csv_pads_columns(window, tmp_path, qtbot):
    panel = _tab(window, "Reconstruction")
    qtbot.waitUntil(lambda: panel.result is not None, timeout=30000)
    path = tmp_path / "plot.csv"
    assert window.export_csv(path)
    rows = path.read_text("utf-8").splitlines()
    assert len(rows) == 1 + 2904 and rows[0].startswith("vertex,error")


def test_nothing_to_export_says_so(window, tmp_path):
    _tab(window, "Mesh")
    assert not window.export_csv(tmp_path / "x.csv")
    assert "nothing to export" in window.last_error


def test_session_round_trip(window, tmp_path):
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    panel = window.panel(MeshPanel)
    _tab(window, "Mesh")
    panel.show_vertices.setChecked(True)
    panel.palette.setCurrentText("colour-blind safe")
    camera = window.cameras.views[0].plotter.camera
    camera.position = (5.0, 1.0, 2.0)
    session = tmp_path / "demo.mdsession"
    assert window.save_session(session)
    state = json.loads(session.read_text("utf-8"))
    assert state["mesh"].endswith("cow.off") and len(state["mesh_sha256"]) == 64
    panel.show_vertices.setChecked(False)
    panel.palette.setCurrentText("paper")
    camera.position = (0.0, 0.0, 9.0)
    assert window.open_session(session)
    assert panel.show_vertices.isChecked() and panel.palette.currentText() == "colour-blind safe"
    np.testing.assert_allclose(window.cameras.views[0].plotter.camera.position, (5, 1, 2))


def test_quitting_with_an_edited_mesh_asks(window, qtbot):
    mesh = window.document.mesh
    window.document.move_points(mesh.points + 0.01)  # an edit, not a derived result
    asked = []
    window.confirm_discard = lambda: asked.append(True) or False
    window.close()
    assert asked and window.isVisible()  # cancelled: the window stays open
    window.confirm_discard = lambda: True


def test_saving_a_smoothing_result_keeps_the_dragged_mesh_unsaved(window, qtbot, tmp_path):
    from mesh_duality.app.gui.panels.smoothing_panel import TASK_KEY, SmoothingPanel

    before = np.array(window.document.mesh.points)
    v = 321
    # the same code path a mouse drag in the primal view takes (begin, move, end)
    window.editor.move_vertex(v, before[v] + 0.05 * np.ptp(before, axis=0))
    assert window.document.modified
    panel = window.panel(SmoothingPanel)
    window.tabs.setCurrentWidget(panel)
    qtbot.waitUntil(
        lambda: panel.outcome is not None and not panel.runner.busy(TASK_KEY), timeout=30000
    )
    path = tmp_path / "smoothed.ply"
    assert window.save_result(path)
    smoothed = read_mesh(path)
    assert not np.array_equal(smoothed.points, window.document.mesh.points)
    assert window.document.modified  # the smoothed mesh is not the edited one
    asked = []
    window.confirm_discard = lambda: asked.append(True) or False
    window.close()
    assert asked == [True] and window.isVisible()
    window.confirm_discard = lambda: True


def test_saving_the_edited_mesh_itself_clears_the_unsaved_state(window, tmp_path):
    before = np.array(window.document.mesh.points)
    window.editor.move_vertex(12, before[12] + 0.05 * np.ptp(before, axis=0))
    _tab(window, "Mesh")
    path = tmp_path / "edited.ply"
    assert window.save_result(path)
    np.testing.assert_array_equal(read_mesh(path).points[12], window.document.mesh.points[12])
    assert not window.document.modified


def test_a_screenshot_is_the_tab_s_views_side_by_side_and_replaces_a_file_whole(window, tmp_path):
    from PIL import Image

    panel = _tab(window, "Mesh")
    sizes = [tuple(view.plotter.window_size) for view in panel.views]
    folder = tmp_path / "shots"
    folder.mkdir()
    path = folder / "views.png"
    path.write_bytes(b"an older picture")
    window.screenshot(path, scale=1)
    with Image.open(path) as image:
        assert image.format == "PNG"
        assert image.size == (sum(w for w, _ in sizes), max(h for _, h in sizes))
        pixels = np.asarray(image.convert("RGB"))
    assert len(np.unique(pixels.reshape(-1, 3), axis=0)) > 50  # meshes drawn, not blank
    assert sorted(p.name for p in folder.iterdir()) == ["views.png"]  # no temporary left
    missing = folder / "no such folder" / "views.png"
    try:
        window.screenshot(missing, scale=1)
    except OSError as exc:
        assert exc.filename == str(missing)
    else:
        raise AssertionError("a screenshot into a missing folder was not refused")
    assert sorted(p.name for p in folder.iterdir()) == ["views.png"]
