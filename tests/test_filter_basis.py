"""core.smoothing.filter_basis: Sec. 5's filters for any λ, μ at one k from one Chebyshev basis.

Every expectation is an independent run of core.smoothing.methods (k iterations) on the same mesh,
or the filter polynomial evaluated directly.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.polynomial import chebyshev

from mesh_duality.core import TriMesh, generators, kernels
from mesh_duality.core.errors import ParameterError
from mesh_duality.core.smoothing import methods as smoothing
from mesh_duality.core.smoothing import perturbation
from mesh_duality.core.smoothing.filter_basis import (
    FilterBasis,
    chebyshev_coefficients,
    filter_polynomial_degree,
)

BACKENDS = ["numpy", *(["numba"] if kernels.AVAILABLE else [])]
PAIRS = [(0.6, -0.564), (0.6307, -0.6732), (0.33, -0.34), (1.3, -1.5)]  # the last diverges


def _mesh() -> TriMesh:
    """A noisy grid (a boundary) beside a noisy sphere, with one vertex in no face."""
    grid, sphere = generators.grid(9, 7), generators.icosphere(2)
    points = np.vstack([grid.points, sphere.points + 3.0, [[9.0, 9.0, 9.0]]])
    faces = np.vstack([grid.faces, sphere.faces + grid.n_vertices])
    return perturbation.perturb(TriMesh(points, faces), "iso", 0.2, seed=4)


def test_the_coefficients_give_the_filter_polynomial():
    t = np.random.default_rng(0).uniform(0.0, 2.0, 50)
    for (lam, mu), k in zip(PAIRS, (1, 4, 10, 7), strict=True):
        for m in (mu, None):
            degree = k if m is None else 2 * k
            a = chebyshev_coefficients(lam, m, k, degree)
            expected = (1 - lam * t) ** k * (1 - (m or 0.0) * t) ** k
            np.testing.assert_allclose(chebyshev.chebval(t - 1, a), expected, rtol=1e-12,
                                       atol=1e-12 * np.abs(expected).max())  # fmt: skip
    assert filter_polynomial_degree("taubin", -0.5, 10) == 20
    assert filter_polynomial_degree("dual", 0.0, 10) == 10
    assert filter_polynomial_degree("laplacian", None, 3) == 3


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("weights", ["uniform", "inverse-distance"])
def test_any_lambda_mu_from_the_basis_is_the_iterated_result(backend, weights):
    mesh = _mesh()
    for method, dual in (("dual", True), ("taubin", False), ("laplacian", False)):
        for k in (0, 1, 6):
            mus = [None] if method == "laplacian" else [pair[1] for pair in PAIRS] + [0.0]
            for mu in mus:
                degree = filter_polynomial_degree(method, mu, k)
                basis = FilterBasis(mesh, dual, degree, weights, backend)
                for lam, _ in PAIRS:
                    got = basis.points(method, lam, mu, k)
                    want = smoothing.smooth(mesh, method, lam, mu, k, weights=weights,
                                            backend=backend).points  # fmt: skip
                    scale = max(1.0, float(np.abs(want).max()))
                    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12 * scale)


def test_the_dual_basis_puts_the_boundary_back_as_eq_8_does():
    mesh = _mesh()
    basis = FilterBasis(mesh, True, 20)
    got = basis.points("dual", 0.6, -0.564, 10, fix_boundary=True)
    want = smoothing.smooth(mesh, "dual", 0.6, -0.564, 10, fix_boundary=True).points
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-12)
    boundary = mesh.boundary_vertices
    np.testing.assert_array_equal(got[boundary], mesh.points[boundary])


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_dual_basis_holds_points_and_keeps_the_vertex_in_no_face(backend):
    mesh = _mesh()
    assert mesh.n_faces > mesh.n_vertices
    basis = FilterBasis(mesh, True, 20, backend=backend)
    assert basis.nbytes == 21 * mesh.n_vertices * 3 * 8  # N_VF V_j: vertex rows, not face rows
    got = basis.points("dual", 0.6, -0.564, 10)
    assert np.array_equal(got[-1], mesh.points[-1])  # eq. (8) leaves it where it is


def test_what_a_basis_cannot_give_is_refused():
    mesh = _mesh()
    primal = FilterBasis(mesh, False, 20)
    with pytest.raises(ParameterError, match="boundary"):
        primal.points("taubin", 0.6, -0.564, 10, fix_boundary=True)
    with pytest.raises(ParameterError, match="degree"):
        primal.points("taubin", 0.6, -0.564, 9)
    with pytest.raises(ParameterError, match="dual"):
        primal.points("dual", 0.6, -0.564, 10)
    with pytest.raises(ParameterError, match="degree"):
        FilterBasis(mesh, True, -1)
    with pytest.raises(ParameterError):
        primal.points("taubin", -0.6, -0.564, 10)  # λ > 0
