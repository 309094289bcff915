"""Large meshes: while the camera moves, surfaces above the face threshold are drawn as a
decimated proxy with edges and overlays off; full detail returns once the mouse rests."""

from __future__ import annotations

import numpy as np
import pytest
import pyvista as pv


def _drag(view, steps: int = 3) -> None:
    """Press, move and (optionally later) release the left button on ``view``."""
    iren = view.plotter.iren.interactor
    x, y = (s // 2 for s in view.plotter.render_window.GetSize())
    iren.SetEventInformation(x, y, 0, 0, "\0", 0)
    iren.InvokeEvent("LeftButtonPressEvent")
    for i in range(1, steps + 1):
        iren.SetEventInformation(x + 7 * i, y + 3 * i, 0, 0, "\0", 0)
        iren.InvokeEvent("MouseMoveEvent")


def _release(view) -> None:
    view.plotter.iren.interactor.InvokeEvent("LeftButtonReleaseEvent")


def _mapped(view, key):
    return view.actors[key].GetMapper().GetInput()


@pytest.fixture
def mesh_panel(window):
    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel

    panel = window.panel(MeshPanel)
    panel.overlay.setChecked(True)  # the dual graph drawn on the primal (Fig. 1)
    return panel


def test_dragging_a_large_mesh_draws_proxies_without_edges_and_overlays(window, mesh_panel, qtbot):
    lod = window.cameras.lod
    lod.face_threshold, lod.proxy_faces = 1_000, 800  # the cow (5,804 faces) counts as large
    primal, dual = mesh_panel.primal, mesh_panel.dual_view
    surface = primal.datasets["surface"]
    edges = primal.actors["surface"].GetProperty()
    assert edges.GetEdgeVisibility() and primal.actors["dual graph"].GetVisibility()
    dual_faces = _mapped(dual, "dual faces")

    _drag(primal)
    assert lod.active
    proxy = _mapped(primal, "surface")
    assert proxy is not surface and 400 <= proxy.GetNumberOfCells() <= 1_600
    assert not edges.GetEdgeVisibility()
    assert not primal.actors["dual graph"].GetVisibility()
    assert not primal.actors["boundary"].GetVisibility() or primal.datasets["boundary"].n_cells == 0
    # the linked dual view moved too and is drawn coarsely as well (its 2,904 polygons)
    dual_proxy = _mapped(dual, "dual faces")
    assert dual_proxy.GetNumberOfCells() < dual_faces.GetNumberOfCells()
    assert not dual.actors["dual edges"].GetVisibility()
    # the view draws the dual's Table 1 colours from its corners: the proxy's triangles
    # are each one colour, their dual face's (not a cluster's first corner's)
    wrapped = pv.wrap(dual_proxy)
    corners = np.asarray(wrapped.point_data["rgb"]).reshape(-1, 3, 3)
    faces = wrapped.regular_faces
    assert np.array_equal(faces.ravel(), np.arange(faces.size))  # corners of their own
    assert np.all(corners == corners[:, :1])
    np.testing.assert_array_equal(corners[:, 0], wrapped.cell_data["rgb"])
    kept = set(map(tuple, np.asarray(dual.datasets["dual faces"].cell_data["rgb"])))
    assert set(map(tuple, corners[:, 0])) <= kept

    _release(primal)
    assert lod.active  # full detail waits until the mouse has rested
    qtbot.waitUntil(lambda: not lod.active, timeout=3000)
    assert _mapped(primal, "surface") is surface
    assert _mapped(dual, "dual faces") is dual_faces
    assert edges.GetEdgeVisibility()
    assert primal.actors["dual graph"].GetVisibility()
    assert dual.actors["dual edges"].GetVisibility()


def test_a_second_drag_reuses_the_proxy_until_the_mesh_changes(window, mesh_panel, qtbot):
    lod = window.cameras.lod
    lod.face_threshold, lod.proxy_faces = 1_000, 800
    primal = mesh_panel.primal
    _drag(primal)
    first = _mapped(primal, "surface")
    _release(primal)
    lod.restore()
    _drag(primal)
    assert _mapped(primal, "surface") is first
    _release(primal)
    lod.restore()
    window.document.move_points(window.document.mesh.points * 1.5)  # in place: a new proxy
    _drag(primal)
    moved = _mapped(primal, "surface")
    assert moved is not first
    assert max(abs(b) for b in moved.GetBounds()) > 1.4 * max(abs(b) for b in first.GetBounds())
    _release(primal)
    lod.restore()


def test_meshes_below_the_threshold_and_a_disabled_lod_draw_full_detail(window, mesh_panel, qtbot):
    lod = window.cameras.lod
    primal = mesh_panel.primal
    surface = primal.datasets["surface"]
    _drag(primal)  # the default threshold is far above the cow's 5,804 faces
    assert not lod.active and _mapped(primal, "surface") is surface
    _release(primal)
    lod.face_threshold = 1_000
    window.lod_action.trigger()  # View → Fast interaction on large meshes: off
    assert not window.lod_action.isChecked()
    _drag(primal)
    assert not lod.active and _mapped(primal, "surface") is surface
    assert primal.actors["surface"].GetProperty().GetEdgeVisibility()
    _release(primal)


def test_views_with_labels_keep_them_and_simplify_the_rest(window, qtbot, recwarn):
    """The inspector's numbered barycenters are label actors (no polygon input)."""
    from mesh_duality.app.gui.panels.inspector_panel import InspectorPanel

    panel = window.panel(InspectorPanel)
    window.tabs.setCurrentWidget(panel)
    panel.select_vertex(0)
    lod = window.cameras.lod
    lod.face_threshold, lod.proxy_faces = 1_000, 800
    _drag(panel.main)
    assert lod.active
    _release(panel.main)
    lod.restore()
    callback_errors = [w for w in recwarn if "Encountered issue in callback" in str(w.message)]
    assert callback_errors == []


def test_a_dense_mesh_opens_with_edges_and_outlines_off_and_no_proxy_note(
    window, mesh_panel, qtbot
):
    mesh_panel.edges_off_faces = 1_000  # the cow counts as dense, not as large
    assert mesh_panel.show_edges.isChecked()
    assert window.open_default()
    assert not mesh_panel.show_edges.isChecked() and not mesh_panel.show_dual_edges.isChecked()
    qtbot.waitUntil(lambda: not mesh_panel.dual_pending(), timeout=5000)
    assert not mesh_panel.primal.actors["surface"].GetProperty().GetEdgeVisibility()
    assert not mesh_panel.dual_view.actors["dual faces"].GetProperty().GetEdgeVisibility()
    assert window.log_dock.lines()[-1].endswith(
        "edges and dual outlines are off (Mesh & dual → Edges, Dual edges)"
    )
    mesh_panel.edges_off_faces = 10**9  # a sparse mesh next: the edges as they were
    assert window.open_default()
    assert mesh_panel.show_edges.isChecked() and mesh_panel.show_dual_edges.isChecked()
    assert mesh_panel.primal.actors["surface"].GetProperty().GetEdgeVisibility()
    mesh_panel.edges_off_faces = 1_000
    assert window.open_default()
    mesh_panel.show_edges.click()  # the user wants edges on this dense mesh
    mesh_panel.edges_off_faces = 10**9
    assert window.open_default()  # the user's choice stays: edges on, dual outlines off
    assert mesh_panel.show_edges.isChecked() and not mesh_panel.show_dual_edges.isChecked()


def test_a_large_mesh_opens_with_edges_and_outlines_off(window, mesh_panel, qtbot):
    lod = window.cameras.lod
    lod.face_threshold = 1_000  # the cow counts as large
    mesh_panel.edges_off_faces = 1_000  # (and dense)
    assert mesh_panel.show_edges.isChecked()
    assert window.open_default()
    assert not mesh_panel.show_edges.isChecked() and not mesh_panel.show_dual_edges.isChecked()
    qtbot.waitUntil(lambda: not mesh_panel.dual_pending(), timeout=5000)  # dual after primal
    surface = mesh_panel.primal.actors["surface"].GetProperty()
    assert not surface.GetEdgeVisibility()
    assert not mesh_panel.dual_view.actors["dual faces"].GetProperty().GetEdgeVisibility()
    assert "edges and dual outlines are off" in window.log_dock.lines()[-1]
    assert "coarse proxy" in window.log_dock.lines()[-1]
    mesh_panel.show_edges.setChecked(True)  # the user can still have them
    assert surface.GetEdgeVisibility()


def test_proxies_are_built_in_the_background_before_the_first_drag(
    window, mesh_panel, qtbot, monkeypatch, recwarn
):
    import mesh_duality.app.gui.interaction as interaction

    lod = window.cameras.lod
    lod.face_threshold, lod.proxy_faces = 1_000, 800
    assert window.open_default()  # a new mesh: the panel asks the pool for its proxies,
    # once the first picture is complete (the dual follows the primal)
    assert mesh_panel.dual_pending() and not lod._pending
    window.runner.wait(30000)
    qtbot.waitUntil(lambda: not mesh_panel.dual_pending(), timeout=5000)  # dual after primal
    primal = mesh_panel.primal
    surface = _mapped(primal, "surface")
    dual_faces = _mapped(mesh_panel.dual_view, "dual faces")
    qtbot.waitUntil(
        lambda: id(surface) in lod._cache and id(dual_faces) in lod._cache, timeout=5000
    )

    def no_build(*_args, **_kwargs):
        raise AssertionError("the drag built a proxy on the GUI thread")

    monkeypatch.setattr(interaction, "interaction_proxy", no_build)
    _drag(primal)
    assert _mapped(primal, "surface").GetNumberOfCells() < surface.GetNumberOfCells()
    assert _mapped(mesh_panel.dual_view, "dual faces") is lod._cache[id(dual_faces)][1]
    _release(primal)
    lod.restore()
    assert [w for w in recwarn if "Encountered issue in callback" in str(w.message)] == []


def test_a_large_mesh_shows_its_primal_first_and_its_dual_in_the_next_turn(
    window, mesh_panel, qtbot
):
    lod = window.cameras.lod
    lod.face_threshold = 1_000  # the cow counts as large
    assert window.open_default()
    primal, dual = mesh_panel.primal, mesh_panel.dual_view
    assert primal.datasets["surface"].n_cells == 5804
    assert mesh_panel.dual_pending() and "dual faces" not in dual.actors
    qtbot.waitUntil(lambda: not mesh_panel.dual_pending(), timeout=5000)
    assert dual.datasets["dual faces"].n_cells == 2904  # one dual face per cow vertex
    # a newer mesh before the dual arrived: only the newest dual is built
    built = []
    show_dual = mesh_panel._show_dual
    mesh_panel._show_dual = lambda: (built.append(window.document.dual), show_dual())
    assert window.open_default()
    assert window.open_default()
    qtbot.waitUntil(lambda: not mesh_panel.dual_pending(), timeout=5000)
    qtbot.wait(100)
    assert built == [window.document.dual]
