"""The Noise tab (Sec. 4.3, Fig. 6) against independent runs of the core experiment."""

from __future__ import annotations

import math

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt

from mesh_duality.core.reconstruction.methods import reconstruct
from mesh_duality.core.reconstruction.noise import PAPER_EPSILON, noise_propagation


@pytest.fixture
def panel(window):
    from mesh_duality.app.gui.panels.noise_panel import NoisePanel

    panel = window.panel(NoisePanel)
    window.tabs.setCurrentWidget(panel)
    return panel


def _run(window, panel, wait_jobs, target="seeds", epsilon=PAPER_EPSILON):
    panel.target.setCurrentIndex(panel.target.findData(target))
    panel.epsilon.setValue(epsilon)
    panel.run()
    wait_jobs(window)
    assert panel.result is not None, panel.message.text()
    return panel.result


def _plotted(panel, name):
    return np.asarray(panel.chart_lines()[name].get_ydata(), dtype=float)


def _paper_reconstruction(mesh):
    from mesh_duality.core.dual import dual_mesh

    return reconstruct(dual_mesh(mesh), "paper")


def _unused_and_used_faces(mesh):
    """Faces whose eq. (3) determined no vertex and which lie in neither seed fan, and the
    faces that determined one (from the clean reconstruction, not from
    core.noise_propagation)."""
    rec = _paper_reconstruction(mesh)
    v, w = (int(i) for i in rec.seed_edges[0])
    determining = np.zeros(mesh.n_faces, dtype=bool)
    determining[rec.determining_face[rec.determining_face >= 0]] = True
    fans = np.zeros(mesh.n_faces, dtype=bool)
    fans[mesh.vertex_faces.row(v)] = True
    fans[mesh.vertex_faces.row(w)] = True
    return np.flatnonzero(~determining & ~fans), np.flatnonzero(determining & ~fans), rec


def test_seed_run_plots_the_sorted_errors_of_the_core_experiment(window, panel, wait_jobs):
    mesh = window.document.mesh
    _run(window, panel, wait_jobs, "seeds")
    expected = noise_propagation(mesh, "seeds", PAPER_EPSILON)
    d_v = _plotted(panel, "d_v")
    assert d_v.shape == (mesh.n_vertices,)
    assert np.all(np.diff(d_v) >= 0)
    np.testing.assert_array_equal(d_v, np.sort(expected.d_v))
    np.testing.assert_array_equal(_plotted(panel, "d_n"), np.sort(expected.d_n))
    # the 3D view is coloured by the unsorted d_v of every vertex
    surface = panel.view.datasets["surface"]
    shown = np.asarray(surface.point_data["d_v"])
    np.testing.assert_array_equal(shown, expected.d_v)
    # hand values: v, w move by e(1, 1, 1), so ‖δ‖ = √3·e; the third vertex of the first face,
    # u = 3b − v − w (eq. 3), moves by −2e(1, 1, 1): depth 0 peaks at 2√3·e
    rec = _paper_reconstruction(mesh)
    v, w = (int(i) for i in rec.seed_edges[0])
    assert shown[v] == pytest.approx(math.sqrt(3.0) * PAPER_EPSILON, rel=1e-12)
    assert shown[w] == pytest.approx(math.sqrt(3.0) * PAPER_EPSILON, rel=1e-12)
    depth_max = _plotted(panel, "depth_max")
    assert depth_max[0] == pytest.approx(2.0 * math.sqrt(3.0) * PAPER_EPSILON, rel=1e-9)
    assert depth_max.shape == (expected.vertex_depth.max() + 1,)
    text = panel.readout.text()
    assert f"({v}, {w})" in text
    assert f"{expected.c_v:.4e}" in text and f"{expected.c_n:.4e}" in text
    assert f"{expected.growth_per_ring:.4f}" in text
    assert f"{int(expected.vertex_depth.max())} rings" in text
    seed_marker = panel.view.datasets["seed edge"]
    np.testing.assert_array_equal(np.asarray(seed_marker.points), mesh.points[[v, w]])
    data = panel.plot_data()
    assert len(data["d_v_sorted"]) == mesh.n_vertices
    assert len(data["d_n_sorted"]) == mesh.n_faces
    assert data["depth"] == list(range(depth_max.shape[0]))
    np.testing.assert_array_equal(data["d_v_max_at_depth"], depth_max)


def test_doubling_e_doubles_the_plotted_error(window, panel, wait_jobs):
    _run(window, panel, wait_jobs, "seeds", 5e-6)
    once = _plotted(panel, "d_v")
    panel.epsilon.setValue(1e-5)  # the spin box alone re-runs the experiment
    wait_jobs(window)
    assert panel.result.epsilon == 1e-5
    twice = _plotted(panel, "d_v")
    assert once.max() > 0
    # d_v = ‖(P + δ) − P‖ loses ~1e-16 absolute to the subtraction: rtol 1e-9, not 1e-15
    np.testing.assert_allclose(twice, 2.0 * once, rtol=1e-9, atol=0.0)
    assert "= 2.000000" in panel.readout.text()  # the linearity readout


def test_epsilon_spin_box_reads_scientific_notation(panel):
    assert panel.epsilon.value() == PAPER_EPSILON
    assert panel.epsilon.text() == "5.000e-06"
    panel.epsilon.lineEdit().setText("2.5e-7")
    panel.epsilon.interpretText()
    assert panel.epsilon.value() == 2.5e-7
    panel.epsilon.stepBy(1)
    assert panel.epsilon.value() == 5e-7


def test_picking_a_face_perturbs_its_dual_vertex(window, panel, wait_jobs):
    mesh = window.document.mesh
    _, used, _ = _unused_and_used_faces(mesh)
    face = int(used[len(used) // 2])
    panel.pick_face(face)
    wait_jobs(window)
    assert panel.current_target == "dual-vertex"
    assert panel.dual_vertex.value() == face
    assert panel.result.dual_vertex == face and panel.result.used_by_propagation
    expected = noise_propagation(mesh, "dual-vertex", PAPER_EPSILON, dual_vertex=face)
    np.testing.assert_array_equal(_plotted(panel, "d_v"), np.sort(expected.d_v))
    assert f"b<sub>{face}</sub>" in panel.readout.text()
    assert "used" in panel.readout.text() and "not used" not in panel.readout.text()
    marker = np.asarray(panel.view.datasets["picked b_j"].points)[0]
    np.testing.assert_allclose(marker, mesh.points[mesh.faces[face]].mean(axis=0))
    assert panel.view.actors["picked b_j"].GetVisibility()
    assert not panel.message.isVisible()


def test_clicking_on_the_view_picks_the_face_under_the_mouse(window, panel, wait_jobs, qtbot):
    mesh = window.document.mesh
    view = panel.view
    view.render()
    camera = np.array(view.plotter.camera.position)
    barycenters = mesh.face_barycenters
    towards_eye = camera - barycenters
    facing = np.einsum("ij,ij->i", mesh.face_normals, towards_eye) > 0
    distance = np.where(facing, np.linalg.norm(towards_eye, axis=1), np.inf)
    face = int(np.argmin(distance))  # nearest front-facing face: nothing hides its barycenter
    renderer = view.plotter.renderer
    renderer.SetWorldPoint(*barycenters[face], 1.0)
    renderer.WorldToDisplay()
    x, y, _ = renderer.GetDisplayPoint()
    widget = view.plotter
    ratio = widget.devicePixelRatioF()
    height = view.plotter.render_window.GetSize()[1]
    pos = QPoint(round(x / ratio), round((height - 1 - y) / ratio))
    qtbot.mouseClick(widget, Qt.MouseButton.LeftButton, pos=pos)
    wait_jobs(window)
    assert panel.dual_vertex.value() == face
    assert panel.result is not None and panel.result.dual_vertex == face


def test_unused_dual_vertex_gives_zero_error_everywhere(window, panel, wait_jobs):
    mesh = window.document.mesh
    unused, _, _ = _unused_and_used_faces(mesh)
    assert unused.shape[0] > mesh.n_faces // 3  # about half the barycenters are unused
    face = int(unused[0])
    panel.pick_face(face)
    wait_jobs(window)
    assert panel.result.dual_vertex == face and not panel.result.used_by_propagation
    scalars = np.asarray(panel.view.datasets["surface"].point_data["d_v"])
    assert scalars.shape == (mesh.n_vertices,) and np.all(scalars == 0.0)
    assert np.all(_plotted(panel, "d_v") == 0.0)
    assert panel.message.isVisible() and "not used" in panel.message.text()
    assert "zero everywhere" in panel.message.text()
    assert "not used" in panel.readout.text()


def test_target_all_uses_sigma_and_seed(window, panel, wait_jobs):
    mesh = window.document.mesh
    panel.sigma.setValue(1e-6)
    panel.random_seed.setValue(7)
    _run(window, panel, wait_jobs, "all")
    expected = noise_propagation(mesh, "all", 1e-6, sigma=1e-6, seed=7)
    np.testing.assert_array_equal(_plotted(panel, "d_v"), np.sort(expected.d_v))
    assert panel.result.sigma == 1e-6


def test_mesh_without_odd_odd_seed_edge_shows_a_message(window, panel, wait_jobs, tmp_path):
    from mesh_duality.core.generators import icosphere
    from mesh_duality.core.io import write_mesh

    path = tmp_path / "icosphere2.ply"
    write_mesh(path, icosphere(2))
    assert window.open_mesh(path)
    wait_jobs(window)
    assert window.document.mesh.n_vertices == 162
    assert panel.result is None
    assert panel.message.isVisible()
    assert "No noise experiment" in panel.message.text()
    assert "odd valence" in panel.message.text()
    assert window.error_dialog is None  # a message in the panel, not an error dialog
    assert _plotted(panel, "d_v").shape == (0,)
    assert panel.plot_data() == {}
    # the charts' messages: the reason once, in panel (c), each inside its axes
    figure = panel.figure
    figure.canvas.draw()
    renderer = figure.canvas.get_renderer()
    shown = {}
    for ax in figure.axes:
        for text in ax.texts:
            if text.get_gid() == "message" and text.get_visible():
                box, frame = text.get_window_extent(renderer), ax.get_window_extent(renderer)
                assert frame.x0 <= box.x0 and box.x1 <= frame.x1, text.get_text()
                shown[ax.get_title()] = text.get_text()
    assert [t for t in shown.values() if "seed edge" in t] != []
    assert sum("seed edge" in t for t in shown.values()) == 1
    scalars = np.asarray(panel.view.datasets["surface"].point_data["d_v"])
    assert scalars.shape == (162,) and np.all(scalars == 0.0)
    # back to a reconstructible mesh: the message goes and the experiment runs again
    assert window.open_default()
    wait_jobs(window)
    assert panel.result is not None and not panel.message.isVisible()


def test_log_toggles_change_colour_range_and_chart_axes(window, panel, wait_jobs):
    result = _run(window, panel, wait_jobs, "seeds")
    actor = panel.view.actors["surface"]
    lut = actor.mapper.lookup_table
    assert panel.log_colours.isChecked() and lut.log_scale
    positive = result.d_v[result.d_v > 0]
    np.testing.assert_allclose(actor.mapper.scalar_range, (positive.min(), positive.max()))
    panel.log_colours.setChecked(False)
    assert not lut.log_scale
    np.testing.assert_allclose(actor.mapper.scalar_range, (0.0, result.d_v.max()))
    ax_v = panel.figure.axes[0]
    assert ax_v.get_yscale() == "linear"  # Fig. 6 plots d_v on a linear axis
    panel.log_sorted.setChecked(True)
    assert ax_v.get_yscale() == "log"
    np.testing.assert_array_equal(_plotted(panel, "d_v"), np.sort(result.d_v))  # all > 0 here
    assert panel.figure.axes[2].get_yscale() == "log"  # error against depth: always log


def test_ring_growth_fit_recovers_a_geometric_sequence():
    from mesh_duality.app.scene.charts import ring_growth_fit

    depth_max = 3e-6 * 1.25 ** np.arange(12)
    depth_max[4] = 0.0  # a depth without error is left out of the fit, as in core.noise_propagation
    fit = ring_growth_fit(depth_max, 1.25)
    np.testing.assert_allclose(fit, 3e-6 * 1.25 ** np.arange(12), rtol=1e-12)
    assert ring_growth_fit(depth_max, float("nan")) is None


def test_the_amplification_is_given_in_units_of_e_like_the_cli(window, panel, wait_jobs):
    from mesh_duality.core.reconstruction.noise import noise_propagation

    _run(window, panel, wait_jobs)
    expected = noise_propagation(window.document.mesh, "seeds", PAPER_EPSILON)
    assert f"= {expected.c_v / PAPER_EPSILON:.4g} e" in panel.readout.text()


def test_the_overlay_holds_one_curve_per_method_with_the_measured_errors(window, panel, wait_jobs):
    """Every method on the same Gaussian noise: one sorted-d_v curve each, equal to an
    independent core run, per-depth curves for the BFS methods, and a σ sweep per method."""
    from mesh_duality.core.reconstruction.noise import NOISE_METHODS

    mesh = window.document.mesh
    panel.sigma.setValue(1e-6)
    _run(window, panel, wait_jobs, "all")
    panel.show_comparison()  # computed in the background once its chart is shown
    wait_jobs(window)
    lines = panel.comparison_lines()
    assert {k for k in lines if k.startswith("sorted:")} == {f"sorted:{m}" for m in NOISE_METHODS}
    assert {k for k in lines if k.startswith("depth:")} == {"depth:paper", "depth:stable"}
    alpha = panel.comparison["regularized"].alpha
    for method in NOISE_METHODS:
        expected = noise_propagation(
            mesh, "all", sigma=1e-6, method=method, alpha=alpha if method == "regularized" else None
        )
        plotted = np.asarray(lines[f"sorted:{method}"].get_ydata(), dtype=float)
        np.testing.assert_allclose(np.nan_to_num(plotted), np.sort(expected.d_v), rtol=1e-9)
        assert f"×{expected.amplification:.3g}" in lines[f"sorted:{method}"].get_label()
        sweep = np.asarray(lines[f"sweep:{method}"].get_ydata(), dtype=float)
        assert sweep.shape == (8,) and np.all(sweep > 0)
    # least squares amplifies far less than eq. (3) on the cow
    paper, lsq = panel.comparison["paper"], panel.comparison["least-squares"]
    assert paper.amplification > 1e3 * lsq.amplification


def test_the_method_selector_drives_the_main_result(window, panel, wait_jobs):
    panel.method.setCurrentIndex(panel.method.findData("least-squares"))
    result = _run(window, panel, wait_jobs, "dual-vertex")
    assert result.method == "least-squares" and not result.has_depth
    expected = noise_propagation(
        window.document.mesh, "dual-vertex", dual_vertex=result.dual_vertex, method="least-squares"
    )
    np.testing.assert_allclose(result.d_v, expected.d_v, rtol=1e-9)
    assert "Amplification" in panel.readout.text() and "no BFS" in panel.readout.text()


def test_the_method_comparison_waits_until_its_chart_is_shown(window, panel, wait_jobs):
    """The main run computes one method; the other methods and the σ sweep run only once
    their chart tab is shown, and a new run drops a comparison made for the old one."""
    from mesh_duality.core.reconstruction.noise import NOISE_METHODS

    first = _run(window, panel, wait_jobs, "seeds")
    assert panel.comparison == {} and panel.comparison_lines() == {}
    panel.show_comparison()
    wait_jobs(window)
    assert set(panel.comparison) == set(NOISE_METHODS)
    assert panel.comparison["paper"] is first  # the main result, not a second run
    expected = noise_propagation(window.document.mesh, "seeds", PAPER_EPSILON, method="stable")
    np.testing.assert_allclose(panel.comparison["stable"].d_v, expected.d_v, rtol=1e-9)
    # the chart tab stays in front: a new run fills it again, for the new e
    panel.epsilon.setValue(2 * PAPER_EPSILON)
    wait_jobs(window)
    assert panel.result is not first and panel.comparison["paper"] is panel.result
    assert panel.comparison["stable"].epsilon == 2 * PAPER_EPSILON
    # back on Fig. 6, a new run leaves the comparison empty until the tab is shown again
    panel.chart_tabs.setCurrentIndex(0)
    panel.epsilon.setValue(PAPER_EPSILON)
    wait_jobs(window)
    assert panel.result.epsilon == PAPER_EPSILON and panel.comparison == {}


def test_save_result_writes_the_run_on_screen(window, panel, wait_jobs, tmp_path):
    """Issue 32, defect 6: Save result said "This tab has no computed mesh yet." while a
    run was on screen."""
    from mesh_duality.core.io import read_mesh

    assert panel.result_mesh() is None  # nothing run yet: nothing to save
    result = _run(window, panel, wait_jobs, "seeds")
    assert window.current_panel() is panel
    path = tmp_path / "noise.ply"
    assert window.save_result(path), window.last_error
    assert window.last_error is None
    saved = read_mesh(path)
    mesh = window.document.mesh
    assert (saved.n_vertices, saved.n_faces) == (mesh.n_vertices, mesh.n_faces)
    from plyfile import PlyData

    ply = PlyData.read(str(path))
    np.testing.assert_allclose(np.asarray(ply["vertex"]["d_v"]), result.d_v)
    assert float(np.max(ply["vertex"]["d_v"])) > 0
