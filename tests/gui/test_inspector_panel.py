"""The Inspector tab (Figs. 2, 3, 8): Theorem 1 at a picked vertex and the two masks.

Expected values are computed here by hand from the mesh's faces, barycenters and fan order,
never by calling core.theorem or the panel's own builders.
"""

from __future__ import annotations

import re

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt

pytestmark = pytest.mark.gui


@pytest.fixture
def panel(window):
    from mesh_duality.app.gui.panels.inspector_panel import InspectorPanel

    page = window.panel(InspectorPanel)
    window.tabs.setCurrentWidget(page)
    return page


def _internal_vertices_by_parity(mesh, odd: bool) -> np.ndarray:
    """Vertices whose every incident edge has two faces, with k of the asked parity."""
    faces = mesh.faces
    k = np.bincount(faces.ravel(), minlength=mesh.n_vertices)
    directed = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    undirected, count = np.unique(np.sort(directed, axis=1), axis=0, return_counts=True)
    on_boundary = np.zeros(mesh.n_vertices, dtype=bool)
    on_boundary[undirected[count == 1].ravel()] = True
    chosen = ~on_boundary & (k > 0) & ((k % 2 == 1) == odd)
    return np.flatnonzero(chosen)


def _hand_theorem1(mesh, v: int, start: int = 0) -> tuple[float, int]:
    """‖3 Σ(−1)^{i+1} b_i − v − 2w‖ (odd k) or ‖Σ(−1)^i b_i‖ (even k), and w = a_1.

    The sum runs over the fan f_1 .. f_k read from VF(v), started at f_{1+start}.
    """
    fan = list(mesh.vertex_faces.row(v))
    fan = fan[start:] + fan[:start]
    b = mesh.face_barycenters
    total = np.zeros(3)
    for i, f in enumerate(fan, start=1):  # paper's 1-based i
        total += (-1) ** (i + 1) * b[f]
    w = int(mesh.vertex_vertices.row(v)[0])
    p = mesh.points
    if len(fan) % 2 == 1:
        return float(np.linalg.norm(3 * total - p[v] - 2 * p[w])), w
    return float(np.linalg.norm(total)), w


def _readout_residual(panel) -> tuple[float, float]:
    text = panel.readout.text()
    absolute = float(re.search(r"residual = ([-+0-9.e]+)", text).group(1))
    relative = float(re.search(r"relative = ([-+0-9.e]+)", text).group(1))
    return absolute, relative


def test_picking_an_odd_vertex_shows_its_theorem1_residual(panel, window):
    mesh = window.document.mesh
    v = int(_internal_vertices_by_parity(mesh, odd=True)[3])
    panel.select_vertex(v)
    expected, w = _hand_theorem1(mesh, v)
    k = int(np.sum(mesh.faces == v))
    absolute, relative = _readout_residual(panel)
    diagonal = np.linalg.norm(mesh.points.max(0) - mesh.points.min(0))
    assert abs(absolute - expected) < 1e-12 * diagonal
    assert relative < 1e-12 and expected / diagonal < 1e-12
    text = panel.readout.text()
    assert f"v = {v}</b>, k = {k} faces" in text and "odd" in text and "eq. (2)" in text
    assert f"w = a₁ = {w}" in text
    # w is the neighbour shared by f_1 and f_k (convention 2)
    fan = mesh.vertex_faces.row(v)
    assert w in mesh.faces[fan[0]] and w in mesh.faces[fan[-1]]


def test_even_vertex_compares_the_sum_with_zero(panel, window):
    mesh = window.document.mesh
    v = int(_internal_vertices_by_parity(mesh, odd=False)[0])
    panel.select_vertex(v)
    expected, _ = _hand_theorem1(mesh, v)
    absolute, relative = _readout_residual(panel)
    assert abs(absolute - expected) < 1e-14 and relative < 1e-12
    assert "even" in panel.readout.text() and "eq. (1)" in panel.readout.text()


def test_ring_dataset_holds_exactly_the_faces_around_v(panel, window):
    mesh = window.document.mesh
    v = int(_internal_vertices_by_parity(mesh, odd=True)[0])
    panel.select_vertex(v)
    ring = panel.main.datasets["ring"]
    around = np.flatnonzero(np.any(mesh.faces == v, axis=1))
    assert ring.n_cells == around.size
    face_index = np.asarray(ring.cell_data["face_index"])
    assert sorted(face_index) == sorted(around)
    np.testing.assert_array_equal(face_index, mesh.vertex_faces.row(v))
    # consecutive fan faces share an edge v–a_{l+1}: the fan is really in order
    for f, g in zip(face_index, np.roll(face_index, -1), strict=True):
        assert len(set(mesh.faces[f]) & set(mesh.faces[g])) == 2
    # the drawn triangles are those faces (lifted a little along the normals)
    radius = np.linalg.norm(mesh.points[mesh.vertex_vertices.row(v)] - mesh.points[v], axis=1)
    drawn = ring.points[ring.faces.reshape(-1, 4)[:, 1:]]
    np.testing.assert_allclose(drawn, mesh.points[mesh.faces[face_index]], atol=0.02 * radius.max())


def test_labels_number_the_barycenters_in_fan_order_with_signs(panel, window):
    mesh = window.document.mesh
    v = int(_internal_vertices_by_parity(mesh, odd=True)[0])
    panel.select_vertex(v)
    fan = mesh.vertex_faces.row(v)
    k = fan.size
    plus, minus = panel.main.datasets["labels +"], panel.main.datasets["labels -"]
    assert plus.n_points + minus.n_points == k
    radius = np.linalg.norm(mesh.points[mesh.vertex_vertices.row(v)] - mesh.points[v], axis=1)
    seen = {}
    for group, sign in ((plus, "+"), (minus, "-")):
        for point, label in zip(group.points, group.point_data["label"], strict=True):
            number, shown_sign = str(label).split()
            i = int(number)  # paper's 1-based index in the fan
            assert shown_sign == sign == ("+" if i % 2 == 1 else "-")
            b = mesh.points[mesh.faces[fan[i - 1]]].mean(axis=0)
            assert np.linalg.norm(point - b) < 0.05 * radius.max()
            seen[i] = label
    assert sorted(seen) == list(range(1, k + 1))
    assert panel.main.actors["labels +"].GetVisibility()
    panel.show_labels.setChecked(False)
    assert not panel.main.actors["labels +"].GetVisibility()
    assert not panel.main.actors["labels -"].GetVisibility()


def test_primal_and_dual_masks_show_the_rows_of_n_vv_and_n_ff(panel, window):
    mesh = window.document.mesh
    v = int(_internal_vertices_by_parity(mesh, odd=False)[0])
    panel.select_vertex(v)
    faces = mesh.faces
    around = np.flatnonzero(np.any(faces == v, axis=1))
    ring_vertices = set(np.unique(faces[around])) - {v}
    primal = panel.primal_mask.datasets["mask spokes"]
    assert set(primal.point_data["vertex"][1:]) == ring_vertices
    assert primal.n_lines == len(ring_vertices)
    # faces sharing an edge (two vertices) with a face around v: its FF neighbours
    neighbours = set()
    for f in around:
        shares_edge = np.isin(faces, faces[f]).sum(axis=1) == 2
        neighbours |= set(np.flatnonzero(shares_edge))
    dual = panel.dual_mask.datasets["dual mask"]
    face_index = np.asarray(dual.point_data["face_index"])
    role = np.asarray(dual.point_data["role"])
    assert set(face_index[role < 2]) == neighbours | set(around)
    assert set(face_index[role == 1]) == neighbours - set(around)
    assert len(neighbours - set(around)) == around.size  # one across each link edge
    assert dual.n_lines == 2 * around.size  # k edges inside the fan, k across the link
    shown = set(panel.dual_mask.datasets["dual mask points"].point_data["face_index"])
    assert shown == neighbours | set(around)


def test_wrong_start_breaks_eq2_at_an_odd_vertex(panel, window):
    mesh = window.document.mesh
    v = int(_internal_vertices_by_parity(mesh, odd=True)[0])
    panel.select_vertex(v)
    panel.wrong_start.setChecked(True)
    absolute, relative = _readout_residual(panel)
    expected, w = _hand_theorem1(mesh, v, start=1)
    a2 = int(mesh.vertex_vertices.row(v)[1])
    # started at f_2 the odd sum is v + 2 a_2, so the residual is 2 ‖a_2 − w‖
    assert expected == pytest.approx(2 * np.linalg.norm(mesh.points[a2] - mesh.points[w]))
    assert absolute == pytest.approx(expected, rel=1e-3)
    assert relative > 1e-6
    assert "wrong face" in panel.readout.text() and f"a₂ = {a2}" in panel.readout.text()
    assert "v a2" in panel.main.actors
    panel.wrong_start.setChecked(False)
    assert _readout_residual(panel)[1] < 1e-12
    assert "v a2" not in panel.main.actors


def test_boundary_vertex_says_theorem1_does_not_apply(panel, window):
    from mesh_duality.app.assets import asset_path

    assert window.open_mesh(asset_path("mannequin-devil.off"))
    mesh = window.document.mesh
    faces = mesh.faces
    directed = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    undirected, count = np.unique(np.sort(directed, axis=1), axis=0, return_counts=True)
    v = int(undirected[count == 1][0, 0])
    panel.select_vertex(v)
    text = panel.readout.text()
    assert "does not apply" in text and "boundary" in text
    assert "residual =" not in text
    assert panel.main.datasets["ring"].n_cells == int(np.sum(faces == v))


def test_zoom_to_vertex_centres_the_camera_on_it(panel, window):
    mesh = window.document.mesh
    v = int(_internal_vertices_by_parity(mesh, odd=True)[5])
    panel.select_vertex(v)
    panel.zoom_to_vertex()
    camera = panel.main.plotter.camera
    np.testing.assert_allclose(camera.focal_point, mesh.points[v], atol=1e-9)
    radius = np.linalg.norm(mesh.points[mesh.vertex_vertices.row(v)] - mesh.points[v], axis=1)
    assert camera.distance < 20 * radius.max()  # much closer than the whole mesh


def test_typing_an_index_selects_that_vertex(panel, window, qtbot):
    mesh = window.document.mesh
    v = int(_internal_vertices_by_parity(mesh, odd=False)[7])
    panel.vertex_spin.clear()
    qtbot.keyClicks(panel.vertex_spin, str(v))
    qtbot.keyClick(panel.vertex_spin, Qt.Key.Key_Return)
    assert panel.current.vertex == v
    assert f"v = {v}</b>" in panel.readout.text()


def test_a_real_click_on_a_vertex_picks_it(panel, window, qtbot):
    mesh = window.document.mesh
    odd = _internal_vertices_by_parity(mesh, odd=True)
    v, other = int(odd[10]), int(odd[200])
    panel.select_vertex(v)
    panel.zoom_to_vertex()
    panel.select_vertex(other)  # the camera stays on v
    assert panel.current.vertex == other
    plotter = panel.main.plotter
    plotter.render()
    renderer = plotter.renderer
    renderer.SetWorldPoint(*mesh.points[v], 1.0)
    renderer.WorldToDisplay()
    x, y, _ = renderer.GetDisplayPoint()
    ratio = plotter.devicePixelRatioF()
    height = plotter.render_window.GetSize()[1]
    pos = QPoint(round(x / ratio), round((height - 1 - y) / ratio))
    qtbot.mouseClick(plotter, Qt.MouseButton.LeftButton, pos=pos)
    assert panel.current.vertex == v
    assert panel.vertex_spin.value() == v
    assert panel.main.datasets["ring"].n_cells == mesh.vertex_faces.row(v).size


def test_a_drag_rotates_and_does_not_pick(panel, window, qtbot):
    mesh = window.document.mesh
    v = int(_internal_vertices_by_parity(mesh, odd=True)[10])
    panel.select_vertex(v)
    panel.zoom_to_vertex()
    plotter = panel.main.plotter
    centre = QPoint(plotter.width() // 2, plotter.height() // 2)
    before = np.array(plotter.camera.position)
    qtbot.mousePress(plotter, Qt.MouseButton.LeftButton, pos=centre + QPoint(30, 0))
    qtbot.mouseMove(plotter, centre + QPoint(80, 40))
    qtbot.mouseRelease(plotter, Qt.MouseButton.LeftButton, pos=centre + QPoint(80, 40))
    assert not np.allclose(plotter.camera.position, before)  # it was a rotation
    assert panel.current.vertex == v


def test_an_isolated_triangle_shows_its_masks_without_an_error(window, wait_jobs):
    """Issue 32, defect 1: the dual mask of a triangle with no neighbour raised a
    ValueError inside the Inspector's showEvent (its cell data did not fit its cells)."""
    from pathlib import Path

    from mesh_duality.app.gui.panels.inspector_panel import InspectorPanel

    path = Path(__file__).parents[1] / "data" / "bad" / "single_triangle.obj"
    assert window.open_mesh(path, background=False)
    wait_jobs(window)
    assert window.document.mesh.n_faces == 1
    page = window.panel(InspectorPanel)
    window.tabs.setCurrentWidget(page)
    assert window.last_error is None
    page.select_vertex(1)
    assert window.last_error is None
    dual = page.dual_mask.datasets["dual mask points"]
    assert dual.n_points == 1
    assert list(dual.point_data["face_index"]) == [0]
    assert "v = 1</b>, k = 1 faces" in page.readout.text()
