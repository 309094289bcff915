"""The Smoothing tab's Qt-free model: requests, outcomes and the texts of its labels."""

from __future__ import annotations

import numpy as np
import pytest

from mesh_duality.app.scene.smoothing_session import (
    SmoothingRequest,
    SmoothingSession,
    diverged,
    readout_html,
    rules_html,
)
from mesh_duality.core import generators, metrics


def _request(**changes) -> SmoothingRequest:
    values = {
        "noise": "normal",
        "sigma": 0.0,
        "seed": 0,
        "method": "taubin",
        "weights": "uniform",
        "fix_boundary": False,
        "lam": 0.6307,
        "mu": -0.6732,
        "k": 0,
    }
    values.update(changes)  # fmt: skip
    return SmoothingRequest(**values)


def test_k_zero_without_noise_leaves_taubin_at_the_input_and_dual_off_it():
    sphere = generators.icosphere(2)
    session = SmoothingSession(sphere)
    seen: list[float] = []
    outcome = session.compute(_request(), seen.append)
    assert seen[0] == 0.0  # a superseded job stops before any work
    np.testing.assert_array_equal(outcome.primal_points, sphere.points)  # f^0(L) = I
    assert outcome.primal_errors.comparison.rms_vertex_error == 0.0
    # eq. (8) at k = 0 is N_VF N_FV P: the barycenters' averages, off the sphere
    assert outcome.dual_errors.comparison.rms_vertex_error > 0
    assert outcome.dual_errors.comparison.volume_ratio < 1.0
    text, names = readout_html(outcome)
    assert names == [] and "Taubin λ|μ" in text and "dual (eq. 8)" in text


def test_a_k_move_reuses_the_noisy_input_and_the_runs():
    session = SmoothingSession(generators.icosphere(2))
    first = session.compute(_request(sigma=0.3, k=4), lambda f: None)
    again = session.compute(_request(sigma=0.3, k=9), lambda f: None)
    assert again.noisy is first.noisy  # same noise: not drawn again
    assert again.noisy_errors.comparison.rms_vertex_error > 0


def test_the_paper_values_break_both_rules_and_the_taubin_preset_none():
    rules, warning = rules_html(0.6, -0.564, "taubin")
    assert "k<sub>PB</sub>" in rules
    assert warning is not None and "the paper’s values" in warning and "rules" in warning
    assert rules_html(0.6307, -0.6732, "taubin")[1] is None  # k_PB ≈ 0.1, −μ > λ
    assert rules_html(0.6, 0.0, "laplacian")[1] is None  # the rules do not apply


def test_a_mesh_ten_times_larger_than_the_input_has_diverged():
    sphere = generators.icosphere(1)
    grown = sphere.with_points(sphere.points * 11.0)
    assert diverged(metrics.compare(grown, sphere))
    assert not diverged(metrics.compare(sphere.with_points(sphere.points * 9.0), sphere))


def _lambda_moves(session, request, lams):
    """Compute ``request`` at each λ in turn, waiting for the bases a move starts."""
    import dataclasses

    outcomes = []
    for lam in lams:
        outcomes.append(session.compute(dataclasses.replace(request, lam=lam), lambda f: None))
        session.join_bases(30)
    return outcomes


def test_lambda_moves_come_from_the_chebyshev_bases_with_the_iterated_points():
    from mesh_duality.core.smoothing import methods as smoothing
    from mesh_duality.core.smoothing import perturbation

    mesh = generators.grid(12, 9)  # a boundary
    for method, weights in (("taubin", "uniform"), ("laplacian", "inverse-distance")):
        session = SmoothingSession(mesh)
        request = _request(sigma=0.3, k=7, method=method, weights=weights)
        outcomes = _lambda_moves(session, request, (0.6307, 0.55, 0.5, 0.45))
        assert session.basis_outcomes == 2  # the first two by iterating, then the bases
        noisy = perturbation.perturb(mesh, "normal", 0.3, 0)
        for outcome in outcomes:
            r = outcome.request
            dual = smoothing.smooth(noisy, "dual", r.lam, r.dual_mu, r.k, weights=weights)
            primal = smoothing.smooth(noisy, method, r.lam, r.primal_mu, r.k, weights=weights)
            np.testing.assert_allclose(outcome.dual_points, dual.points, atol=1e-12)
            np.testing.assert_allclose(outcome.primal_points, primal.points, atol=1e-12)
            smoothed = mesh.with_points(outcome.primal_points)
            errors = metrics.error_arrays(smoothed, mesh)  # against the clean mesh
            np.testing.assert_allclose(outcome.primal_errors.d_v, errors.d_v, atol=1e-12)


def test_no_bases_with_a_fixed_boundary_a_k_move_or_over_the_budget(monkeypatch):
    import dataclasses

    from mesh_duality.app.scene import smoothing_session

    mesh = generators.grid(12, 9)
    session = SmoothingSession(mesh)
    _lambda_moves(session, _request(sigma=0.3, k=5, fix_boundary=True), (0.6, 0.5, 0.4))
    assert session.basis_outcomes == 0 and session._building is None
    session = SmoothingSession(mesh)
    request = _request(sigma=0.3, k=5)
    for k in (6, 7, 8):  # k moves: iterated from the checkpoints
        session.compute(dataclasses.replace(request, k=k), lambda f: None)
    assert session.basis_outcomes == 0 and session._building is None
    monkeypatch.setattr(smoothing_session, "BASIS_BYTES", 1000)
    session = SmoothingSession(mesh)
    _lambda_moves(session, request, (0.6, 0.5, 0.4))
    assert session.basis_outcomes == 0 and session._building is None


def _comparisons_equal(a: metrics.MeshComparison, b: metrics.MeshComparison) -> None:
    names = ("rms_vertex_error", "max_vertex_error", "mean_normal_angle_deg",
             "max_normal_angle_deg", "volume_ratio", "bounding_box_diagonal_ratio")  # fmt: skip
    for name in names:
        assert getattr(a, name) == pytest.approx(getattr(b, name), rel=1e-9, abs=1e-12), name
    assert a.n_faces_compared == b.n_faces_compared


def test_a_d_v_outcome_comes_before_the_faces_pass_and_its_errors_after(monkeypatch):
    import threading

    from mesh_duality.app.scene import smoothing_session

    clean = generators.icosphere(3)
    session = SmoothingSession(clean)
    release = threading.Event()
    finish = smoothing_session.finish_error_arrays

    def held(first):
        release.wait(10)
        return finish(first)

    monkeypatch.setattr(smoothing_session, "finish_error_arrays", held)
    outcome = session.compute(_request(sigma=0.3, k=6), lambda f: None)
    assert not outcome.errors.done()  # the job is over; the faces' pass is not
    noisy = outcome.noisy
    for first, points in ((outcome.dual_vertex, outcome.dual_points),
                          (outcome.primal_vertex, outcome.primal_points)):  # fmt: skip
        np.testing.assert_allclose(first.d_v, metrics.vertex_errors(points, clean.points),
                                   rtol=0, atol=1e-15)  # fmt: skip
        # the colour range from d_v alone: its 99th percentile, one of its values
        assert first.upper("vertex") == np.percentile(first.d_v, 99, method="inverted_cdf")
    release.set()
    for errors, points in ((outcome.dual_errors, outcome.dual_points),
                           (outcome.primal_errors, outcome.primal_points)):  # fmt: skip
        expected = metrics.error_arrays(noisy.with_points(points), clean)  # the TriMesh route
        _comparisons_equal(errors.comparison, expected.comparison)
        np.testing.assert_allclose(errors.d_n, expected.d_n, rtol=0, atol=1e-12)
    # coloured by d_n, a job gives its outcome once the faces' pass is done
    release.clear()
    threading.Timer(0.2, release.set).start()
    normal = session.compute(_request(sigma=0.3, k=7, colour="normal"), lambda f: None)
    assert normal.errors.done()
