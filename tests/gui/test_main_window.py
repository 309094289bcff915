"""The main window drives real views: counts, Table 1 colours, toggles, bad files."""

from __future__ import annotations

import numpy as np
import pytest

from mesh_duality.app.scene.palette import COLORBLIND_PALETTE, PAPER_PALETTE, hex_to_rgb
from mesh_duality.core.table1 import CLASS_NAMES, valence_class


def test_default_mesh_fills_primal_and_dual_views(window):
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    panel = window.panel(MeshPanel)
    surface = panel.primal.datasets["surface"]
    assert (surface.n_points, surface.n_cells) == (2904, 5804)
    dual = panel.dual_view.datasets["dual faces"]
    assert dual.n_cells == 2904  # one dual face per vertex
    # each with corners of its own: a triangle's barycenter is a corner of 3 dual faces
    assert dual.n_points == 3 * 5804
    assert np.unique(np.asarray(dual.points), axis=0).shape[0] == 5804
    k = np.asarray(dual.cell_data["k"])
    valence = window.document.mesh.vertex_valence[np.asarray(dual.cell_data["primal_vertex"])]
    np.testing.assert_array_equal(k, valence)
    expected = np.array([hex_to_rgb(PAPER_PALETTE[CLASS_NAMES[c]]) for c in valence_class(k)])
    np.testing.assert_array_equal(np.asarray(dual.cell_data["rgb"]), expected)
    # the colour the view draws: the face's, on each of its k corners
    np.testing.assert_array_equal(np.asarray(dual.point_data["rgb"]), np.repeat(expected, k, 0))
    mapper = panel.dual_view.actors["dual faces"].GetMapper()
    assert mapper.GetScalarModeAsString() in ("UsePointData", "UsePointFieldData")
    assert mapper.GetArrayName() == "rgb" and mapper.GetScalarVisibility()
    assert "χ = 2" in window.counts_label.text() and "genus 0" in window.counts_label.text()
    assert "1359" in panel.legend.text()  # blue (k = 6) count of the cow


def test_palette_switch_recolours_the_dual(window, qtbot):
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    panel = window.panel(MeshPanel)
    panel.palette.setCurrentText("colour-blind safe")
    rgb = np.asarray(panel.dual_view.datasets["dual faces"].cell_data["rgb"])
    k = np.asarray(panel.dual_view.datasets["dual faces"].cell_data["k"])
    blue = valence_class(k) == 2
    assert np.all(rgb[blue] == hex_to_rgb(COLORBLIND_PALETTE["blue"]))


def test_toggles_change_what_the_views_show(window):
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    panel = window.panel(MeshPanel)
    hidden = panel.primal.actors.get("vertices")
    assert hidden is None or not hidden.GetVisibility()  # built only once switched on
    panel.show_vertices.setChecked(True)
    assert panel.primal.actors["vertices"].GetVisibility()
    assert panel.primal.datasets["vertices"].n_points == window.document.mesh.n_vertices
    panel.show_vertices.setChecked(False)
    assert not panel.primal.actors["vertices"].GetVisibility()
    panel.show_edges.setChecked(False)
    assert not panel.primal.actors["surface"].prop.show_edges
    panel.overlay.setChecked(True)
    graph = panel.primal.datasets["dual graph"]
    assert panel.primal.actors["dual graph"].GetVisibility() and graph.n_lines == 8706


def test_bad_file_shows_dialog_and_keeps_the_mesh(window, tmp_path):
    bad = tmp_path / "three-faces-on-an-edge.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n")
    before = window.document.mesh
    assert not window.open_mesh(bad)
    assert window.document.mesh is before
    assert window.error_dialog is not None and window.error_dialog.isVisible()
    assert "non-manifold" in window.error_dialog.text()
    window.error_dialog.close()


def test_opening_another_mesh_updates_every_view(window):
    from mesh_duality.app.assets import asset_path
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    assert window.open_mesh(asset_path("mannequin-devil.off"))
    panel = window.panel(MeshPanel)
    assert panel.primal.datasets["surface"].n_cells == 25888
    assert panel.primal.datasets["boundary"].n_lines == 64
    assert window.counts_label.text().endswith(", 1 boundary loop")
    dual = panel.dual_view.datasets["dual faces"]
    assert dual.n_lines + dual.n_verts == 64  # open chains of the 64 boundary vertices


def test_save_dual_from_the_window(window, tmp_path):
    from mesh_duality.core.io.dual import load_dual

    path = tmp_path / "cow-dual.npz"
    assert window.save_dual(path)
    assert load_dual(path).n_dual_faces == 2904


def test_save_dialogs_write_the_chosen_file_and_nothing_when_cancelled(
    window, tmp_path, monkeypatch
):
    import json

    from PySide6.QtWidgets import QFileDialog

    from mesh_duality.core.io.dual import load_dual

    out = tmp_path / "chosen"
    out.mkdir()
    chosen = {"path": ""}
    asked = []

    def answer(parent, title, name, filters):
        asked.append((title, name))
        return chosen["path"], filters

    monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(answer))
    window.save_dual_dialog()  # cancelled
    window.save_session_dialog()
    assert asked == [("Save dual", "dual.npz"), ("Save session", "demo.mdsession")]
    assert list(out.iterdir()) == []
    chosen["path"] = str(out / "cow-dual.npz")
    window.save_dual_dialog()
    assert load_dual(out / "cow-dual.npz").n_dual_faces == 2904
    chosen["path"] = str(out / "demo.mdsession")
    window.save_session_dialog()
    session = json.loads((out / "demo.mdsession").read_text("utf-8"))
    assert session["mesh"] == str(window.document.path.resolve())


def test_in_place_view_updates_never_write_into_the_mesh(window):
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    mesh = window.document.mesh
    before = mesh.points.copy()
    panel = window.panel(MeshPanel)
    window.document.move_points(before + 1.0)  # views update their datasets in place
    np.testing.assert_array_equal(mesh.points, before)  # the old mesh is untouched
    np.testing.assert_allclose(panel.primal.datasets["surface"].points, before + 1.0)


def test_the_views_first_look_down_minus_z_with_y_up_as_meshlab_and_paraview_do(window):
    """The cow of the paper stands upright, seen from its side (Figs. 4, 7), not from
    PyVista's isometric corner."""
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    panel = window.panel(MeshPanel)
    for view in (panel.primal, panel.dual_view):
        camera = view.plotter.camera
        assert camera.GetDirectionOfProjection() == pytest.approx((0.0, 0.0, -1.0))
        assert camera.GetViewUp() == pytest.approx((0.0, 1.0, 0.0))
    # the whole cow in view: its extreme points project inside the picture
    points = np.asarray(window.document.mesh.points)
    renderer = panel.primal.plotter.renderer
    for corner in points[[points[:, 0].argmin(), points[:, 0].argmax(), points[:, 1].argmin(),
                          points[:, 1].argmax()]]:  # fmt: skip
        renderer.SetWorldPoint(*corner, 1.0)
        renderer.WorldToDisplay()
        x, y, _ = renderer.GetDisplayPoint()
        width, height = panel.primal.plotter.window_size
        assert 0 <= x <= width and 0 <= y <= height
