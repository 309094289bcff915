"""The Reconstruction tab (Sec. 4.2, Fig. 4c) drives real views: errors, replay, kernel family.

Expectations are computed here independently of the panel: errors from the input mesh,
barycenters from the shown points, BFS distances with scipy, parities from valences.
"""

from __future__ import annotations

import dataclasses
import re

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.sparse.csgraph import dijkstra

from mesh_duality.core import generators
from mesh_duality.core.io import write_mesh
from mesh_duality.core.reconstruction.methods import METHODS

pytestmark = pytest.mark.gui


# ---------------------------------------------------------------------- helpers
def _panel(window, wait_jobs):
    from mesh_duality.app.gui.panels.reconstruction_panel import ReconstructionPanel

    panel = window.panel(ReconstructionPanel)
    window.tabs.setCurrentWidget(panel)
    wait_jobs(window)
    assert panel.result is not None
    return panel


def _choose(panel, window, wait_jobs, method: str) -> None:
    panel.method.setCurrentIndex(METHODS.index(method))
    wait_jobs(window)
    assert panel.result is not None


def _open(window, wait_jobs, tmp_path, mesh, name: str) -> None:
    path = tmp_path / f"{name}.off"
    write_mesh(path, mesh)
    assert window.open_mesh(path)
    wait_jobs(window)


def _triangles(poly) -> np.ndarray:
    cells = np.asarray(poly.faces).reshape(-1, 4)
    assert np.all(cells[:, 0] == 3)
    return cells[:, 1:]


def _canonical(triangles: np.ndarray) -> np.ndarray:
    """Rotate each triangle so its smallest index comes first (orientation kept): F is
    recovered from G up to the starting corner of each face."""
    triangles = np.asarray(triangles)
    shift = np.argmin(triangles, axis=1)
    columns = (shift[:, None] + np.arange(3)) % 3
    return np.take_along_axis(triangles, columns, axis=1)


def _shown(panel):
    return panel.result_view.datasets["reconstruction"]


def _number_after(label: str, text: str) -> float:
    match = re.search(re.escape(label) + r"\s*([-+0-9.eEinfa/]+)", text)
    assert match, f"{label!r} not in {text!r}"
    return float(match.group(1))


def _face_distances(mesh, start: int) -> np.ndarray:
    """Unweighted graph distance between faces sharing an edge, from face ``start``."""
    ff = np.asarray(mesh.face_faces)
    rows = np.repeat(np.arange(ff.shape[0]), ff.shape[1])
    cols = ff.ravel()
    keep = cols >= 0
    n = ff.shape[0]
    graph = sp.csr_matrix((np.ones(keep.sum()), (rows[keep], cols[keep])), shape=(n, n))
    return dijkstra(graph, indices=start, unweighted=True)


# ---------------------------------------------------------------------- the cow, auto
def test_auto_reconstructs_the_cow_to_round_off(window, wait_jobs):
    panel = _panel(window, wait_jobs)
    mesh = window.document.mesh
    shown = _shown(panel)
    assert shown.n_points == 2904 and shown.n_cells == 5804
    error = np.linalg.norm(np.asarray(shown.points) - mesh.points, axis=1)
    assert error.max() < 1e-9
    np.testing.assert_allclose(np.asarray(shown.point_data["error"]), error, atol=1e-15)
    assert "Reconstructed" in panel.verdict.text() and "Not" not in panel.verdict.text()
    assert "kernel dimension 0" in panel.verdict.text()
    assert _number_after("max error ‖p − p_input‖:", panel.stats.text()) < 1e-9
    assert panel.result.method == "stable"  # the cow has odd–odd edges


def test_log_toggle_switches_between_log10_and_raw_error(window, wait_jobs):
    panel = _panel(window, wait_jobs)
    shown = _shown(panel)
    error = np.linalg.norm(np.asarray(shown.points) - window.document.mesh.points, axis=1)
    expected_log = np.log10(np.maximum(error, 1e-17))
    np.testing.assert_allclose(np.asarray(shown.point_data["display"]), expected_log, atol=1e-9)
    assert "log10 error" in panel.result_view.plotter.scalar_bars
    panel.log_scale.setChecked(False)
    shown = _shown(panel)
    np.testing.assert_allclose(np.asarray(shown.point_data["display"]), error, atol=1e-18)
    assert "error" in panel.result_view.plotter.scalar_bars
    assert "log10 error" not in panel.result_view.plotter.scalar_bars
    lo, hi = panel.result_view.actors["reconstruction"].mapper.scalar_range
    assert lo == pytest.approx(error.min(), abs=1e-18) and hi == pytest.approx(error.max())


def test_edge_and_seed_toggles_change_the_views(window, wait_jobs):
    panel = _panel(window, wait_jobs)
    assert not panel.result_view.actors["reconstruction"].prop.show_edges
    panel.show_edges.setChecked(True)
    assert panel.result_view.actors["reconstruction"].prop.show_edges
    assert panel.result_view.actors["seed edge"].GetVisibility()
    panel.show_seed.setChecked(False)
    assert not panel.result_view.actors["seed edge"].GetVisibility()
    assert not panel.step_view.actors["seed vertices"].GetVisibility()
    assert not panel.result_view.actors["other seeds"].GetVisibility()
    panel.show_all_seeds.setChecked(True)
    assert panel.result_view.actors["other seeds"].GetVisibility()
    # stable seeds every odd–odd internal edge: count them independently
    mesh = window.document.mesh
    odd = (mesh.vertex_valence % 2 == 1) & ~np.isin(
        np.arange(mesh.n_vertices), mesh.boundary_vertices
    )
    n_odd_odd = int(np.sum(odd[mesh.edges[:, 0]] & odd[mesh.edges[:, 1]]))
    others = panel.result_view.datasets["other seeds"]
    assert others.n_lines + 1 == n_odd_odd


# ---------------------------------------------------------------------- paper: replay
def test_paper_seed_edge_joins_two_odd_internal_vertices(window, wait_jobs):
    panel = _panel(window, wait_jobs)
    _choose(panel, window, wait_jobs, "paper")
    mesh = window.document.mesh
    lines = panel.result_view.datasets["seed edge"]
    assert lines.n_lines == 1
    v, w = np.asarray(lines.lines).reshape(-1, 3)[0, 1:]
    assert mesh.vertex_valence[v] % 2 == 1 and mesh.vertex_valence[w] % 2 == 1
    edge_keys = {tuple(e) for e in np.sort(mesh.edges, axis=1)}
    assert tuple(sorted((int(v), int(w)))) in edge_keys
    ends = panel.result_view.datasets["seed vertices"]
    assert sorted(np.asarray(ends.verts).reshape(-1, 2)[:, 1]) == sorted([v, w])
    np.testing.assert_allclose(np.asarray(ends.points)[[v, w]], mesh.points[[v, w]], atol=1e-12)


def test_step_slider_shows_exactly_s_faces_in_bfs_order(window, wait_jobs):
    panel = _panel(window, wait_jobs)
    _choose(panel, window, wait_jobs, "paper")
    mesh = window.document.mesh
    order = np.asarray(panel.result.visiting_order)
    n_f = mesh.n_faces
    assert panel.step_slider.isEnabled() and panel.step_slider.maximum() == n_f
    actor = panel.step_view.actors["propagation"]
    for s in (0, 1, 2, 137, n_f // 2, n_f - 1, n_f):
        panel.step_slider.setValue(s)
        poly = panel.step_view.datasets["propagation"]
        assert poly.n_cells == s
        assert panel.step_view.actors["propagation"] is actor  # updated in place
        if s:
            np.testing.assert_array_equal(
                _canonical(_triangles(poly)), _canonical(mesh.faces[order[:s]])
            )
            np.testing.assert_array_equal(np.asarray(poly.cell_data["face_index"]), order[:s])
            newest = np.asarray(poly.cell_data["newest"])
            k = min(s, int(np.ceil(0.01 * n_f)))
            assert newest.sum() == k and np.all(newest[s - k :] == 1)
        assert f"step {s} / {n_f}" in panel.step_label.text()
    # at the end every face is shown once, and each one after the first shares an edge
    # with a face visited before it (a BFS of the face graph)
    assert sorted(order.tolist()) == list(range(n_f))
    position = np.empty(n_f, dtype=np.int64)
    position[order] = np.arange(n_f)
    ff = np.asarray(mesh.face_faces)
    earlier = np.where(ff >= 0, position[np.maximum(ff, 0)], n_f).min(axis=1)
    assert np.all(earlier[order[1:]] < position[order[1:]])
    # the first face contains the seed edge
    v, w = panel.result.seed_edges[0]
    assert {int(v), int(w)} <= set(mesh.faces[order[0]].tolist())


def test_depth_colouring_is_the_bfs_distance_from_the_seed_face(window, wait_jobs):
    panel = _panel(window, wait_jobs)
    _choose(panel, window, wait_jobs, "paper")
    mesh = window.document.mesh
    panel.colour_by.setCurrentText("BFS depth")
    assert panel.step_view.actors["propagation"].mapper.array_name == "depth"
    assert "BFS depth" in panel.step_view.plotter.scalar_bars
    panel.step_slider.setValue(mesh.n_faces)
    poly = panel.step_view.datasets["propagation"]
    start = int(panel.result.visiting_order[0])
    distance = _face_distances(mesh, start)
    shown_faces = np.asarray(poly.cell_data["face_index"])
    np.testing.assert_array_equal(np.asarray(poly.cell_data["depth"]), distance[shown_faces])
    assert _number_after("max BFS depth:", panel.stats.text()) == distance.max()
    panel.colour_by.setCurrentText("newest faces")
    assert panel.step_view.actors["propagation"].mapper.array_name == "newest"
    assert panel.step_view.datasets["propagation"].n_cells == mesh.n_faces


def test_least_squares_disables_the_step_slider(window, wait_jobs):
    panel = _panel(window, wait_jobs)
    _choose(panel, window, wait_jobs, "least-squares")
    assert not panel.step_slider.isEnabled()
    assert "disabled" in panel.step_note.text() and "Least squares" in panel.step_note.text()
    assert panel.step_view.datasets["propagation"].n_cells == 0
    assert panel.step_view.actors["input"].GetVisibility()
    error = np.linalg.norm(np.asarray(_shown(panel).points) - window.document.mesh.points, axis=1)
    assert error.max() < 1e-9  # kernel 0: least squares is exact


# ---------------------------------------------------------------------- failures, honestly
def test_paper_on_icosphere_reports_no_seed(window, wait_jobs, tmp_path):
    mesh = generators.icosphere(2)
    # independent: the valence-5 vertices of an icosphere are never adjacent
    odd = mesh.vertex_valence % 2 == 1
    assert not np.any(odd[mesh.edges[:, 0]] & odd[mesh.edges[:, 1]])
    _open(window, wait_jobs, tmp_path, mesh, "icosphere2")
    panel = _panel(window, wait_jobs)
    _choose(panel, window, wait_jobs, "paper")
    text = panel.verdict.text()
    assert "Not reconstructed" in text and "no seed" in text
    assert "Kernel dimension 0" in text
    assert not panel.step_slider.isEnabled()
    assert np.all(np.isnan(np.asarray(_shown(panel).point_data["error"])))
    assert "162 vertices undetermined" in panel.stats.text()
    # auto falls back to least squares and recovers it (kernel 0)
    _choose(panel, window, wait_jobs, "auto")
    assert "Reconstructed" in panel.verdict.text()
    error = np.linalg.norm(np.asarray(_shown(panel).points) - mesh.points, axis=1)
    assert error.max() < 1e-9


def test_paper_on_a_big_mesh_shows_its_instability(window, wait_jobs):
    from mesh_duality.app.assets import asset_path

    assert window.open_mesh(asset_path("armadillo.off"))
    panel = _panel(window, wait_jobs)
    _choose(panel, window, wait_jobs, "paper")
    mesh = window.document.mesh
    error = np.linalg.norm(np.asarray(_shown(panel).points) - mesh.points, axis=1)
    assert error.max() > 1e-6 * mesh.bounding_box_diagonal  # not round-off any more
    assert "Not reconstructed" in panel.verdict.text() and "unstable" in panel.verdict.text()
    assert "unstable on this mesh" in panel.stats.text()
    assert _number_after("max error ‖p − p_input‖:", panel.stats.text()) == pytest.approx(
        error.max(), rel=1e-2
    )
    depth = _number_after("max BFS depth:", panel.stats.text())
    distance = _face_distances(mesh, int(panel.result.visiting_order[0]))
    assert depth == distance.max() > 100


def test_non_finite_and_huge_points_are_shown_not_raised(window, wait_jobs):
    panel = _panel(window, wait_jobs)
    mesh = window.document.mesh
    points = np.array(panel.result.points)
    points[0] = np.inf
    points[1] = np.nan
    points[2] = mesh.points[2] + 1e200
    points[3] = mesh.points[3] + 1e100
    panel.show_result(dataclasses.replace(panel.result, points=points))
    assert panel.last_error is None
    shown = _shown(panel)
    display = np.asarray(shown.point_data["display"])
    hi = panel.result_view.actors["reconstruction"].mapper.scalar_range[1]
    assert np.all(np.isfinite(display))
    assert display[0] > hi and display[1] > hi  # the above-range (magenta) colour
    assert display[2] == pytest.approx(200 + np.log10(3) / 2, abs=1e-6)
    assert hi >= display[2]
    assert np.all(np.isfinite(np.asarray(shown.points)))
    reach = np.linalg.norm(np.asarray(shown.points) - mesh.points, axis=1)
    assert reach.max() <= 5.0 * mesh.bounding_box_diagonal * (1 + 1e-9)
    assert "2 vertices non-finite" in panel.stats.text()
    assert "2 vertices off by more than" in panel.stats.text()


# ---------------------------------------------------------------------- the kernel family
@pytest.mark.parametrize(
    "name, mesh",
    [
        ("grid-8x6", generators.grid(8, 6)),
        ("octahedron-jittered", generators.jitter(generators.octahedron(), 0.1, seed=3)),
    ],
)
def test_kernel_sliders_move_the_mesh_but_not_its_dual(window, wait_jobs, tmp_path, name, mesh):
    _open(window, wait_jobs, tmp_path, mesh, name)
    panel = _panel(window, wait_jobs)
    assert panel.kernel_box.isVisible() and len(panel.kernel_sliders) == 2
    assert "Not reconstructed" in panel.verdict.text() and "dimension 2" in panel.verdict.text()
    shown = _shown(panel)
    actor = panel.result_view.actors["reconstruction"]
    faces = _triangles(shown)
    np.testing.assert_array_equal(_canonical(faces), _canonical(mesh.faces))
    barycenters = np.asarray(window.document.dual.barycenters)
    before = np.array(shown.points)

    panel.axis.setCurrentText("z")
    panel.kernel_sliders[0].setValue(700)
    after_z = np.array(_shown(panel).points)
    assert _shown(panel) is shown and panel.result_view.actors["reconstruction"] is actor
    assert np.abs(after_z[:, 2] - before[:, 2]).max() > 1e-3 * mesh.bounding_box_diagonal
    np.testing.assert_array_equal(after_z[:, :2], before[:, :2])  # only z moved
    panel.axis.setCurrentText("x")
    panel.kernel_sliders[1].setValue(-400)
    after = np.array(_shown(panel).points)
    assert np.abs(after[:, 0] - after_z[:, 0]).max() > 1e-3 * mesh.bounding_box_diagonal
    for points in (after_z, after):
        recomputed = points[faces].mean(axis=1)
        np.testing.assert_allclose(recomputed, barycenters, atol=1e-12, rtol=0)
    residual = _number_after("max‖N_FV P − B‖ =", panel.residual_label.text())
    assert residual < 1e-12 and "same dual" in panel.residual_label.text()
    error = np.linalg.norm(after - mesh.points, axis=1)
    np.testing.assert_allclose(np.asarray(_shown(panel).point_data["error"]), error, atol=1e-12)
    # the input mesh is one member of the family
    panel.snap_kernel.click()
    snapped = np.asarray(_shown(panel).points)
    np.testing.assert_allclose(snapped, mesh.points, atol=1e-9)
    panel.reset_kernel.click()
    np.testing.assert_allclose(np.asarray(_shown(panel).points), before, atol=1e-15)


# ---------------------------------------------------------------------- export
def test_plot_data_has_per_vertex_error_and_bfs_depth(window, wait_jobs):
    panel = _panel(window, wait_jobs)
    _choose(panel, window, wait_jobs, "paper")
    mesh = window.document.mesh
    data = panel.plot_data()
    assert {"vertex", "error", "log10_error", "vertex_bfs_depth"} <= set(data)
    assert all(len(column) == mesh.n_vertices for column in data.values())
    error = np.linalg.norm(panel.result.points - mesh.points, axis=1)
    np.testing.assert_allclose(data["error"], error, atol=1e-15)
    depth = np.array(data["vertex_bfs_depth"])
    v, w = panel.result.seed_edges[0]
    assert depth[v] == 0 and depth[w] == 0
    # a vertex is determined by eq. (3) at the layer of a face that contains it
    vf_min = np.full(mesh.n_vertices, np.iinfo(np.int64).max)
    face_depth = panel.result.face_depth
    for corner in range(3):
        np.minimum.at(vf_min, mesh.faces[:, corner], face_depth)
    others = np.setdiff1d(np.arange(mesh.n_vertices), [v, w])
    assert np.all(depth[others] >= vf_min[others])


def test_a_job_started_while_the_tab_is_hidden_after_a_new_mesh_shows_that_mesh(window, wait_jobs):
    """Issue 32's monkey: a session set the method of the hidden Reconstruction tab just
    after a new mesh opened; the job's result was written into the step view's datasets of
    the old mesh ("could not broadcast input array from shape (12977,3) into (5,3)")."""
    from pathlib import Path

    from mesh_duality.app.gui.panels.mesh_panel import MeshPanel
    from mesh_duality.app.gui.panels.reconstruction_panel import ReconstructionPanel

    panel = window.panel(ReconstructionPanel)
    window.tabs.setCurrentWidget(panel)
    wait_jobs(window)
    assert panel.step_view.datasets["ghost"].n_points == window.document.mesh.n_vertices
    window.tabs.setCurrentWidget(window.panel(MeshPanel))
    pyramid = Path(__file__).parents[1] / "data" / "io" / "pyramid.off"
    assert window.open_mesh(pyramid, background=False)
    wait_jobs(window)
    panel.set_state({"method": "paper" if panel.method_name != "paper" else "stable"})
    wait_jobs(window)
    assert window.last_error is None, window.last_error
    assert panel.result is not None
    assert panel.step_view.datasets["ghost"].n_points == window.document.mesh.n_vertices
    window.tabs.setCurrentWidget(panel)
    wait_jobs(window)
    assert window.last_error is None, window.last_error
    assert panel.step_view.datasets["ghost"].n_points == window.document.mesh.n_vertices == 5
