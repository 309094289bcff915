"""The Smoothing tab (Sec. 5, eq. 8; Figs. 7, 9, 10) against independent runs of the core.

Every expectation is computed here from core.smoothing.methods, core.smoothing.perturbation,
core.metrics and core.operators on the same inputs, never read back from the panel.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from mesh_duality.app.assets import asset_path
from mesh_duality.core import metrics, operators
from mesh_duality.core.errors import ParameterError
from mesh_duality.core.smoothing import methods as smoothing
from mesh_duality.core.smoothing import perturbation, transfer

SIGMA = 0.3  # the panel's default normal error, in mean edge lengths
ATOL = 1e-12


@pytest.fixture
def panel(window, qtbot):
    from mesh_duality.app.gui.panels.smoothing_panel import SmoothingPanel

    panel = window.panel(SmoothingPanel)
    window.tabs.setCurrentWidget(panel)
    _settle(panel, qtbot)
    return panel


def _settle(panel, qtbot, timeout=30000):
    """Wait until the views show the controls' current request."""
    qtbot.waitUntil(panel.settled, timeout=timeout)
    return panel.outcome


def _shown(view) -> np.ndarray:
    return np.array(view.datasets["surface"].points, dtype=float)


def _noisy(window, sigma=SIGMA, kind="normal", seed=0):
    return perturbation.perturb(window.document.mesh, kind, sigma, seed)


def _eq8_by_matrices(mesh, lam, mu, k):
    """Eq. (8) written out with the paper's matrices: N_VF [(I − μL')(I − λL')]^k N_FV P."""
    n_f = mesh.n_faces
    identity = sp.identity(n_f, format="csr")
    lap = operators.dual_laplacian(mesh)
    step = (identity - mu * lap) @ (identity - lam * lap)
    b = operators.average_fv(mesh) @ mesh.points
    for _ in range(k):
        b = step @ b
    return operators.average_vf(mesh) @ b


# ---------------------------------------------------------------------- sliders
def test_default_views_are_the_papers_pipeline(window, panel):
    noisy = _noisy(window)
    np.testing.assert_array_equal(_shown(panel.input_view), noisy.points)
    dual = _shown(panel.dual_view)
    np.testing.assert_allclose(
        dual, _eq8_by_matrices(noisy, smoothing.PAPER_LAMBDA, smoothing.PAPER_MU, 10), atol=ATOL
    )
    taubin = smoothing.smooth(noisy, "taubin", 0.6, -0.564, 10).points
    np.testing.assert_allclose(_shown(panel.primal_view), taubin, atol=ATOL)


def test_k_slider_moves_the_dual_points_to_the_core_result(window, panel, qtbot):
    before = _shown(panel.dual_view)
    noisy = _noisy(window)
    session = panel.session
    runs = session.runs(panel.request(), noisy)
    panel.k.slider.setValue(11)
    _settle(panel, qtbot)
    after = _shown(panel.dual_view)
    assert not np.allclose(after, before)
    expected = smoothing.smooth(noisy, "dual", 0.6, -0.564, 11).points
    np.testing.assert_allclose(after, expected, atol=ATOL)
    np.testing.assert_allclose(
        _shown(panel.primal_view), smoothing.smooth(noisy, "taubin", 0.6, -0.564, 11).points,
        atol=ATOL,
    )  # fmt: skip
    # the same checkpointed runs serve the k move: nothing was recomputed from k = 0
    assert session.runs(panel.request(), session.noisy(panel.request())[0]) == runs
    assert 8 in runs[0].checkpoint_iterations
    assert panel.k.spin.value() == 11


def test_fast_k_moves_end_on_the_newest_value(window, panel, qtbot):
    for k in range(12, 41):
        panel.k.slider.setValue(k)
    outcome = _settle(panel, qtbot)
    assert outcome.request.k == 40
    expected = smoothing.smooth(_noisy(window), "dual", 0.6, -0.564, 40).points
    np.testing.assert_allclose(_shown(panel.dual_view), expected, atol=ATOL)


def test_lambda_and_mu_sliders_change_the_points(window, panel, qtbot):
    panel.lam.slider.setValue(5000)
    _settle(panel, qtbot)
    assert panel.request().lam == 0.5
    noisy = _noisy(window)
    np.testing.assert_allclose(
        _shown(panel.dual_view), _eq8_by_matrices(noisy, 0.5, -0.564, 10), atol=ATOL
    )
    panel.mu.spin.setValue(-0.7)
    _settle(panel, qtbot)
    np.testing.assert_allclose(
        _shown(panel.primal_view), smoothing.smooth(noisy, "taubin", 0.5, -0.7, 10).points,
        atol=ATOL,
    )  # fmt: skip
    assert panel.lam.slider.value() == 5000 and panel.mu.slider.value() == -7000


def test_noise_controls_change_the_input(window, panel, qtbot):
    mesh = window.document.mesh
    panel.noise.setCurrentIndex(panel.noise.findData("iso"))
    panel.seed.setValue(3)
    _settle(panel, qtbot)
    noisy = perturbation.isotropic_noise(mesh, SIGMA, 3)
    np.testing.assert_array_equal(_shown(panel.input_view), noisy.points)
    np.testing.assert_allclose(
        _shown(panel.dual_view), smoothing.smooth(noisy, "dual", 0.6, -0.564, 10).points,
        atol=ATOL,
    )  # fmt: skip
    panel.sigma.slider.setValue(0)
    _settle(panel, qtbot)
    np.testing.assert_array_equal(_shown(panel.input_view), mesh.points)  # Fig. 7: no noise
    assert "no noise" in panel.input_view.title.text()


def test_laplacian_method_and_inverse_distance_weights(window, panel, qtbot):
    noisy = _noisy(window)
    panel.method.setCurrentIndex(panel.method.findData("laplacian"))
    _settle(panel, qtbot)
    assert not panel.mu.isEnabled()
    np.testing.assert_allclose(
        _shown(panel.primal_view), smoothing.laplacian_smooth(noisy, 0.6, 10).points, atol=ATOL
    )
    np.testing.assert_allclose(_shown(panel.dual_view), _eq8_by_matrices(noisy, 0.6, 0.0, 10),
                               atol=ATOL)  # fmt: skip
    panel.method.setCurrentIndex(panel.method.findData("taubin"))
    panel.weights.setCurrentIndex(panel.weights.findData("inverse-distance"))
    _settle(panel, qtbot)
    expected = smoothing.smooth(noisy, "dual", 0.6, -0.564, 10, weights="inverse-distance")
    np.testing.assert_allclose(_shown(panel.dual_view), expected.points, atol=ATOL)


# ---------------------------------------------------------------------- colours
def _mappers(panel):
    return [v.actors["surface"].mapper for v in (panel.dual_view, panel.primal_view)]


def _scalar_bars(panel) -> int:
    return sum(len(view.plotter.scalar_bars) for view in panel.views)


def test_error_colours_share_one_range_and_one_scalar_bar(window, panel, qtbot):
    clean = window.document.mesh
    dual_mapper, primal_mapper = _mappers(panel)
    dual, primal = panel.dual_view.datasets["surface"], panel.primal_view.datasets["surface"]
    d_v = [metrics.vertex_errors(np.asarray(d.points), clean.points) for d in (dual, primal)]
    np.testing.assert_allclose(np.asarray(dual.point_data["d_v"]), d_v[0], atol=ATOL)
    np.testing.assert_allclose(np.asarray(primal.point_data["d_v"]), d_v[1], atol=ATOL)
    assert dual_mapper.scalar_range == primal_mapper.scalar_range
    # one range for both: from 0 to a round number just above the larger 99th percentile
    top = max(np.percentile(d, 99, method="inverted_cdf") for d in d_v)
    low, high = dual_mapper.scalar_range
    assert low == 0.0 and top <= high <= 4 / 3 * top
    panel.clip_range.setChecked(False)  # up to the largest error of either view
    low, high = dual_mapper.scalar_range
    assert primal_mapper.scalar_range == (low, high)
    assert max(d.max() for d in d_v) <= high <= 4 / 3 * max(d.max() for d in d_v)
    assert dual_mapper.GetLookupTable() is primal_mapper.GetLookupTable()
    assert dual_mapper.GetArrayName() == primal_mapper.GetArrayName() == "d_v"
    assert _scalar_bars(panel) == 1

    panel.colour.setCurrentIndex(panel.colour.findData("normal"))
    noisy = _noisy(window)
    for dataset in (dual, primal):
        moved = noisy.with_points(np.asarray(dataset.points))
        expected = np.full(clean.n_faces, np.nan)
        expected[metrics.compared_faces(moved, clean)] = metrics.normal_errors(moved, clean)
        np.testing.assert_allclose(np.asarray(dataset.cell_data["d_n"]), expected, atol=ATOL)
    assert dual_mapper.GetArrayName() == primal_mapper.GetArrayName() == "d_n"
    assert dual_mapper.GetScalarModeAsString() == "UseCellFieldData"
    assert dual_mapper.scalar_range == primal_mapper.scalar_range
    top = max(np.nanmax(np.asarray(d.cell_data["d_n"])) for d in (dual, primal))
    assert dual_mapper.scalar_range[1] >= top
    assert _scalar_bars(panel) == 1
    assert "d_n" in next(iter(panel.primal_view.plotter.scalar_bars.keys()))


def test_hold_range_keeps_the_colour_range(window, panel, qtbot):
    panel.hold_range.setChecked(True)
    held = _mappers(panel)[0].scalar_range
    panel.k.slider.setValue(60)
    _settle(panel, qtbot)
    assert _mappers(panel)[0].scalar_range == _mappers(panel)[1].scalar_range == held


# ---------------------------------------------------------------------- readouts
def test_readouts_match_core_metrics_on_the_shown_arrays(window, panel):
    clean = window.document.mesh
    noisy = _noisy(window)
    text = panel.readout.text()
    for view in (panel.input_view, panel.dual_view, panel.primal_view):
        comparison = metrics.compare(noisy.with_points(_shown(view)), clean)
        assert f"{comparison.rms_vertex_error:.4e}" in text
        assert f"{comparison.max_vertex_error:.4e}" in text
        assert f"{comparison.mean_normal_angle_deg:.3f}°" in text
        assert f"{comparison.volume_ratio:.6f}" in text


def test_paper_defaults_warn_and_the_taubin_preset_clears_it(window, panel, qtbot):
    assert (panel.lam.value(), panel.mu.value(), panel.k.value()) == (0.6, -0.564, 10)
    assert panel.warning.isVisible()
    warning = panel.warning.text()
    assert "paper" in warning and "−μ > λ > 0" in warning and "1/λ + 1/μ = 0.1" in warning
    k_pb_paper = 1 / 0.6 + 1 / -0.564  # = −0.1064: both rules broken
    assert f"{k_pb_paper:+.4f}" in panel.rules.text()
    g_paper = (0.6 + 0.564) ** 2 / (4 * 0.6 * 0.564)
    assert f"{g_paper:.6g}" in panel.rules.text()

    panel.taubin_button.click()
    outcome = _settle(panel, qtbot)
    assert not panel.warning.isVisible()
    k_pb = 1 / 0.6307 + 1 / -0.6732
    assert abs(k_pb - 0.1) < 1e-3
    assert f"{k_pb:+.4f}" in panel.rules.text()
    assert (outcome.request.lam, outcome.request.mu) == (0.6307, -0.6732)
    expected = smoothing.smooth(_noisy(window), "dual", 0.6307, -0.6732, 10).points
    np.testing.assert_allclose(_shown(panel.dual_view), expected, atol=ATOL)
    panel.paper_button.click()
    assert panel.warning.isVisible()


def test_transfer_plot_is_the_filter_of_the_parameters(panel, qtbot):
    from mesh_duality.app.scene.smoothing import transfer_lines

    def plotted():
        line = transfer_lines(panel.transfer_canvas.figure)["f_k"]
        return np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)

    t, y = plotted()
    assert t[0] == 0.0 and t[-1] == 2.0
    np.testing.assert_allclose(y, ((1 - 0.6 * t) * (1 + 0.564 * t)) ** 10, rtol=1e-13)
    panel.k.slider.setValue(3)
    panel.lam.slider.setValue(4000)
    _settle(panel, qtbot)  # the chart follows the views (drawn after they render)
    t, y = plotted()
    np.testing.assert_allclose(y, ((1 - 0.4 * t) * (1 + 0.564 * t)) ** 3, rtol=1e-13)
    panel.method.setCurrentIndex(panel.method.findData("laplacian"))
    _settle(panel, qtbot)
    t, y = plotted()
    np.testing.assert_allclose(y, (1 - 0.4 * t) ** 3, rtol=1e-13)
    assert panel.plot_data()["f_k"] == y.tolist()


def test_gap_chart_is_the_measured_gap_beside_the_bound(window, panel, qtbot):
    from mesh_duality.app.gui.panels.smoothing_panel import K_MAX
    from mesh_duality.app.scene.smoothing import gap_lines

    qtbot.waitUntil(lambda: panel.gap is not None, timeout=30000)
    report = transfer.dual_taubin_gap(_noisy(window), 0.6, -0.564, iterations=K_MAX)
    np.testing.assert_allclose(panel.gap.gap, report.gap, rtol=1e-10, atol=1e-15)
    np.testing.assert_allclose(panel.gap.bound, report.bound, rtol=1e-10)
    lines = gap_lines(panel.gap_canvas.figure)
    np.testing.assert_array_equal(lines["gap"].get_xdata(), np.arange(1, K_MAX + 1))
    np.testing.assert_allclose(lines["bound"].get_ydata(), report.bound, rtol=1e-10)
    assert report.claim("bound_tends_to_zero").fails  # g ≥ 1: the bound grows with k
    assert np.all(np.diff(panel.gap.bound) > 0)


def test_sparsity_pictures_count_the_non_zeros(window, panel, qtbot):
    mesh = window.document.mesh
    figure = panel.sparsity_canvas.figure
    qtbot.waitUntil(lambda: len(figure.axes) == 2, timeout=30000)
    # closed triangle mesh: nnz(L) = nV + 2 nE (diagonal + both directions of every edge),
    # nnz(L') = nF + 3 nF (diagonal + three neighbours per face)
    nnz_l = mesh.n_vertices + 2 * mesh.n_edges
    nnz_dual = 4 * mesh.n_faces
    assert f"nnz {nnz_l:,}" in figure.axes[0].get_title()
    assert f"nnz {nnz_dual:,}" in figure.axes[1].get_title()
    for ax in figure.axes:
        image = np.asarray(ax.images[0].get_array(), dtype=bool)
        assert image.shape[0] == image.shape[1] <= 300
        assert np.all(np.diag(image))  # the unit diagonal of L and L'


# ---------------------------------------------------------------------- boundary, errors
def test_fix_boundary_keeps_the_boundary_at_the_input(window, qtbot):
    from mesh_duality.app.gui.panels.smoothing_panel import SmoothingPanel

    panel = window.panel(SmoothingPanel)
    window.tabs.setCurrentWidget(panel)
    assert not panel.fix_boundary.isEnabled()  # the cow is closed
    assert window.open_mesh(asset_path("mannequin-devil.off"))
    _settle(panel, qtbot)
    mesh = window.document.mesh
    boundary = mesh.boundary_vertices
    assert boundary.shape[0] > 0 and panel.fix_boundary.isEnabled()
    noisy = _noisy(window)
    moved = _shown(panel.dual_view)[boundary]
    assert not np.allclose(moved, noisy.points[boundary])
    panel.fix_boundary.setChecked(True)
    _settle(panel, qtbot)
    np.testing.assert_array_equal(_shown(panel.input_view), noisy.points)
    for view in (panel.dual_view, panel.primal_view):
        np.testing.assert_array_equal(_shown(view)[boundary], noisy.points[boundary])
    expected = smoothing.smooth(noisy, "dual", 0.6, -0.564, 10, fix_boundary=True).points
    np.testing.assert_allclose(_shown(panel.dual_view), expected, atol=ATOL)
    assert "open mesh: no volume" in panel.readout.text()  # no volume ratio when open


def test_a_failing_job_shows_a_dialog_and_the_tab_recovers(window, panel, qtbot, monkeypatch):
    from mesh_duality.app.gui.panels import smoothing_panel

    original = smoothing_panel.SmoothingSession.compute

    def broken(self, request, progress):
        raise ParameterError("λ must be > 0 (test)")

    monkeypatch.setattr(smoothing_panel.SmoothingSession, "compute", broken)
    panel.k.slider.setValue(12)
    qtbot.waitUntil(lambda: window.error_dialog is not None, timeout=10000)
    assert "λ must be > 0 (test)" in window.error_dialog.text()
    assert panel.last_error == "λ must be > 0 (test)"
    window.error_dialog.close()
    monkeypatch.setattr(smoothing_panel.SmoothingSession, "compute", original)
    panel.k.slider.setValue(13)
    _settle(panel, qtbot)
    expected = smoothing.smooth(_noisy(window), "dual", 0.6, -0.564, 13).points
    np.testing.assert_allclose(_shown(panel.dual_view), expected, atol=ATOL)


def test_meshes_are_updated_in_place(panel, qtbot):
    actors = [view.actors["surface"] for view in panel.views]
    datasets = [view.datasets["surface"] for view in panel.views]
    panel.k.slider.setValue(5)
    panel.lam.slider.setValue(5500)
    panel.sigma.spin.setValue(0.5)
    _settle(panel, qtbot)
    assert [view.actors["surface"] for view in panel.views] == actors
    assert all(v.datasets["surface"] is d for v, d in zip(panel.views, datasets, strict=True))


# ---------------------------------------------------------------------- state
def test_session_state_and_saved_result(window, panel, qtbot):
    state = panel.get_state()
    assert state["lambda"] == 0.6 and state["mu"] == -0.564 and state["k"] == 10
    panel.set_state({**state, "lambda": 0.6307, "mu": -0.6732, "k": 7, "noise": "iso",
                     "sigma": 0.2, "seed": 4, "colour": "normal"})  # fmt: skip
    outcome = _settle(panel, qtbot)
    request = outcome.request
    assert (request.lam, request.mu, request.k, request.noise, request.sigma, request.seed) == (
        0.6307, -0.6732, 7, "iso", 0.2, 4,
    )  # fmt: skip
    assert panel.error_mode == "normal"
    noisy = perturbation.isotropic_noise(window.document.mesh, 0.2, 4)
    result = panel.result_mesh()
    expected = smoothing.smooth(noisy, "dual", 0.6307, -0.6732, 7).points
    np.testing.assert_allclose(result.points, expected, atol=ATOL)
    np.testing.assert_array_equal(result.faces, window.document.mesh.faces)
    np.testing.assert_allclose(
        result.point_data["d_v"], metrics.vertex_errors(expected, window.document.mesh.points),
        atol=ATOL,
    )  # fmt: skip


def test_a_diverging_iteration_is_said_in_the_readout(window, panel, qtbot):
    """λ = 1, μ = −0.6732, k = 100: |f(2)| = |(1 − 2)(1 + 1.3464)| = 2.35 > 1, so the highest
    frequencies grow ×2.35 per iteration — the mesh blows up, and the tab must say so."""
    panel.set_parameters(1.0, -0.6732, 100)
    _settle(panel, qtbot)
    diagonal = np.linalg.norm(np.ptp(_shown(panel.dual_view), axis=0))
    reference = window.document.mesh.bounding_box_diagonal
    assert not diagonal <= 10 * reference  # it really diverged (or is not even finite)
    assert "dual (eq. 8)" in panel.diverged
    assert "Diverged" in panel.readout.text()
    panel.set_parameters(0.6307, -0.6732, 10)  # the Taubin preset: a smoothing again
    _settle(panel, qtbot)
    assert panel.diverged == [] and "Diverged" not in panel.readout.text()
