"""The Sec. 5 parameter claims: the paper's λ, μ break its rules and g ≥ 1 (never < 1)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from mesh_duality.core import generators, operators
from mesh_duality.core.errors import ParameterError
from mesh_duality.core.smoothing.transfer import (
    dual_taubin_gap,
    g,
    g_minus_one,
    parameter_claims,
    passband,
    spectral_norm,
    storage_claim,
    transfer_function,
)

positive = st.floats(min_value=1e-3, max_value=1.0, allow_nan=False)
negative = st.floats(min_value=-1.0, max_value=-1e-3, allow_nan=False)


def test_the_papers_parameters_break_both_of_its_rules():
    report = parameter_claims(0.6, -0.5640)
    assert report.k_pb == pytest.approx(1 / 0.6 - 1 / 0.564)
    assert report.k_pb == pytest.approx(-0.10638, abs=1e-5)
    order = report.claim("taubin_order")
    rule = report.claim("passband_rule")
    assert order.fails and rule.fails
    assert order.value == pytest.approx(0.564 - 0.6)  # −μ − λ < 0
    assert report.claim("g_below_one").fails
    assert report.claim("t_bar_in_0_1").fails  # t̄ = k_PB/2 < 0
    assert report.claim("t_bar_is_minimum").fails and report.t_bar_is_maximum
    assert {c.name for c in report.failing} == {c.name for c in report.claims}


def test_taubins_classic_parameters_keep_both_rules_but_not_g_below_one():
    report = parameter_claims(0.6307, -0.6732)
    assert report.claim("taubin_order").holds
    assert report.claim("passband_rule").holds
    assert report.k_pb == pytest.approx(0.1, abs=1e-3)
    assert report.claim("t_bar_in_0_1").holds
    assert report.claim("g_below_one").fails and report.g > 1
    assert report.max_gain == pytest.approx(report.g)  # t̄ lies in [0, 2]: the peak


@given(positive, negative)
def test_g_is_at_least_one_for_every_lambda_positive_mu_negative(lam, mu):
    value = g(lam, mu)
    assert g_minus_one(lam, mu) >= 0.0  # exact form: (λ+μ)²/(−4λμ)
    assert value >= 1.0
    direct = (lam - mu) ** 2 / (-4 * lam * mu)
    assert direct >= 1.0 - 4 * np.finfo(float).eps  # the paper's form, up to round-off
    assert value - 1.0 == pytest.approx(g_minus_one(lam, mu), rel=1e-9, abs=1e-12)
    assert g_minus_one(lam, mu) == pytest.approx((lam + mu) ** 2 / (-4 * lam * mu))
    assert parameter_claims(lam, mu).claim("g_below_one").fails


@given(positive, negative, st.floats(min_value=-3.0, max_value=3.0))
def test_g_is_the_maximum_of_the_filter_on_the_real_line(lam, mu, t):
    t_bar = 0.5 * passband(lam, mu)

    def f(x):
        return (1 - lam * x) * (1 - mu * x)

    assert f(t_bar) == pytest.approx(g(lam, mu), rel=1e-9)
    assert f(t) <= g(lam, mu) * (1 + 1e-12)


def test_g_equals_one_exactly_when_mu_is_minus_lambda():
    assert g(0.5, -0.5) == pytest.approx(1.0)
    assert g_minus_one(0.5, -0.5) == 0.0


def test_transfer_function_samples_the_filter_on_0_2():
    t, values = transfer_function(0.6, -0.564, 3)
    assert t[0] == 0.0 and t[-1] == 2.0
    np.testing.assert_allclose(values, ((1 - 0.6 * t) * (1 + 0.564 * t)) ** 3)
    assert values[0] == 1.0  # constants pass unchanged: the gain never drops below 1
    _, ones = transfer_function(0.6, -0.564, 0)
    np.testing.assert_array_equal(ones, 1.0)
    with pytest.raises(ParameterError):
        transfer_function(0.6, -0.5, -1)


def test_non_finite_or_zero_parameters_are_refused():
    for lam, mu in ((float("nan"), -0.5), (0.5, 0.0), (0.0, -0.5)):
        with pytest.raises(ParameterError):
            parameter_claims(lam, mu)


def test_spectral_norms_match_dense_svd():
    sphere = generators.random_edge_flips(generators.icosphere(2), 0.1, seed=2)
    for matrix in (operators.average_fv(sphere), operators.average_vf(sphere)):
        assert min(matrix.shape) > 64  # exercises the sparse (svds) path
        dense = np.linalg.norm(matrix.toarray(), 2)
        assert spectral_norm(matrix) == pytest.approx(dense, rel=1e-8)


def test_measured_gap_and_bound_against_dense_matrices():
    mesh = generators.jitter(generators.random_edge_flips(generators.icosphere(1), 0.1, 3), 0.1)
    p, faces = mesh.points, mesh.faces
    n, m = mesh.n_vertices, mesh.n_faces
    incidence = np.zeros((n, m))
    for f, tri in enumerate(faces):
        incidence[tri, f] = 1.0
    n_vf = incidence / incidence.sum(1, keepdims=True)
    n_fv = incidence.T / 3
    adj_v = np.zeros((n, n))
    for a, b, c in faces:
        for i, j in ((a, b), (b, c), (c, a)):
            adj_v[i, j] = adj_v[j, i] = 1
    adj_f = np.zeros((m, m))
    for f, h in itertools.combinations(range(m), 2):
        adj_f[f, h] = adj_f[h, f] = len(set(faces[f]) & set(faces[h])) == 2
    lap_v = np.eye(n) - adj_v / adj_v.sum(1, keepdims=True)
    lap_f = np.eye(m) - adj_f / adj_f.sum(1, keepdims=True)
    lam, mu, lam_bar, mu_bar, big_k = 0.6, -0.564, 0.6307, -0.6732, 6
    report = dual_taubin_gap(mesh, lam, mu, lam_bar, mu_bar, big_k)
    step_f = (np.eye(m) - mu * lap_f) @ (np.eye(m) - lam * lap_f)
    step_v = (np.eye(n) - mu_bar * lap_v) @ (np.eye(n) - lam_bar * lap_v)
    for k in range(1, big_k + 1):
        dual = n_vf @ np.linalg.matrix_power(step_f, k) @ n_fv @ p
        taubin = np.linalg.matrix_power(step_v, k) @ p
        expected = np.linalg.norm(dual - taubin) / np.linalg.norm(p)
        assert report.gap[k - 1] == pytest.approx(expected, rel=1e-10)
    norms = np.linalg.norm(n_fv, 2) * np.linalg.norm(n_vf, 2)
    ks = np.arange(1, big_k + 1)
    np.testing.assert_allclose(report.bound, norms * g(lam, mu) ** ks + g(lam_bar, mu_bar) ** ks)
    assert report.claim("bound_tends_to_zero").fails  # g ≥ 1: the bound grows with k
    assert np.all(np.diff(report.bound) > 0)
    assert report.claim("bound_holds").holds == bool(np.all(report.gap <= report.bound))


def test_n_ff_has_as_many_nonzeros_as_n_vv_on_a_closed_mesh():
    mesh = generators.random_edge_flips(generators.icosphere(2), 0.1, seed=5)
    report = storage_claim(mesh)
    assert report.nnz_ff == report.nnz_vv == 2 * mesh.n_edges == 3 * mesh.n_faces
    assert report.claim.fails


def test_divergence_is_growth_beyond_the_one_threshold_or_a_non_finite_size():
    from mesh_duality.core.smoothing.transfer import DIVERGENCE_RATIO, diverged

    assert DIVERGENCE_RATIO == 10.0
    assert not diverged(None)  # no ratio (an empty mesh): nothing to report
    assert not diverged(0.98) and not diverged(10.0)  # smoothing shrinks; the limit itself
    assert diverged(10.5) and diverged(float("inf")) and diverged(float("nan"))


def test_relative_gap_reports_progress_up_to_one_and_stops_when_progress_raises():
    from mesh_duality.core.generators import icosphere
    from mesh_duality.core.smoothing.transfer import relative_gap

    class Stop(Exception):
        pass

    sphere = icosphere(2)
    seen: list[float] = []
    gap = relative_gap(sphere, 0.6, -0.564, 10, progress=seen.append)
    assert seen == sorted(seen) and seen[-1] == 1.0 and len(seen) == 3  # k = 4, 8, 10
    assert gap.shape == (10,) and np.all(gap > 0)  # eq. (8) and Taubin differ at every k

    def stop(fraction):
        raise Stop

    with pytest.raises(Stop):
        relative_gap(sphere, 0.6, -0.564, 10, progress=stop)
