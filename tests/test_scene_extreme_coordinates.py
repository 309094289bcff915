"""The scene builders behind the Smoothing and Reconstruction tabs and Fig. 2, at 1e-300..1e149.

Every readout these functions produce (volume and diagonal ratios, RMS/max d_v, normal
angles, the gap chart, reconstruction errors relative to the diagonal, the dual residual,
Theorem 1's residual at a vertex) must be finite and scale-free. Expectations come from
geometry, not from the code under test: the icosahedron of radius 1 (``core.generators``)
has its face normals along its barycenters, a bounding-box diagonal of 2φ√3 / √(1 + φ²),
and scaling its points by t about the centre multiplies lengths by t and volumes by t³
while leaving every relative quantity unchanged. Multiplying by a power of two is exact,
so at ``2**e`` scales the numbers must equal those at scale 1, not just be round-off.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from mesh_duality.app.figures.fig2 import measured_residual
from mesh_duality.app.scene import reconstruction as rec
from mesh_duality.app.scene import smoothing as scene
from mesh_duality.app.scene.neighbourhood import ring_radius, vertex_neighbourhood, vertex_normal
from mesh_duality.core import generators, metrics
from mesh_duality.core.dual import dual_mesh
from mesh_duality.core.mesh import TriMesh
from mesh_duality.core.operators import average_fv, average_vf
from mesh_duality.core.reconstruction.methods import reconstruct
from mesh_duality.core.smoothing import perturbation
from mesh_duality.core.smoothing.methods import SmoothingRun
from mesh_duality.core.smoothing.transfer import spectral_norm

SCALES = [1e-300, 1.0, 1e100, 1e149]
POWER_OF_TWO_SCALES = [2.0**-996, 2.0**332, 2.0**495]  # ≈ 1.5e-300, 8.7e99, 1.0e149
"""Exact scalings near SCALES: the results must be those at scale 1 (times the scale)."""
BACKENDS = ["numpy", "auto"]  # "auto" is the numba pass when numba is installed

PHI = (1 + 5**0.5) / 2
UNIT_DIAGONAL = 2 * PHI * 3**0.5 / math.sqrt(1 + PHI**2)
"""Bounding-box diagonal of the radius-1 icosahedron (vertices (0, ±1, ±φ)/√(1 + φ²), ...)."""
UNIT_EDGE = 2 / math.sqrt(1 + PHI**2)
"""Its edge length (the side of the pentagon around a vertex, whose diagonal is φ × it)."""
LAM, MU, K = 0.6307, -0.6732, 6


def ico(scale: float) -> TriMesh:
    unit = generators.icosahedron()
    return unit.with_points(unit.points * scale)


def _finite_comparison(c: metrics.MeshComparison) -> None:
    values = [
        c.rms_vertex_error,
        c.max_vertex_error,
        c.mean_normal_angle_deg,
        c.max_normal_angle_deg,
        c.volume_ratio,
        c.bounding_box_diagonal_ratio,
    ]
    assert all(v is not None and math.isfinite(v) for v in values), values
    assert c.n_faces_skipped == 0 and c.n_faces_compared == 20


def _all_error_arrays(points: np.ndarray, reference: TriMesh) -> list[metrics.ErrorArrays]:
    """What the Smoothing tab computes (the fast path, both back ends) and its slow twin."""
    moved = reference.with_points(points)
    fast = [
        metrics.fast_error_arrays(points, metrics.ErrorReference(reference), b) for b in BACKENDS
    ]
    return [*fast, metrics.error_arrays(moved, reference)]


# ------------------------------------------------------------------ Smoothing tab
@pytest.mark.parametrize("scale", SCALES)
def test_the_volume_ratio_of_the_unchanged_mesh_is_one_and_nothing_is_nan(scale):
    mesh = ico(scale)
    for errors in _all_error_arrays(np.array(mesh.points), mesh):
        c = errors.comparison
        _finite_comparison(c)
        assert c.volume_ratio == pytest.approx(1.0, abs=1e-14)
        assert c.bounding_box_diagonal_ratio == 1.0
        assert c.rms_vertex_error == 0.0 and c.max_vertex_error == 0.0
        assert c.mean_normal_angle_deg == pytest.approx(0.0, abs=1e-6)
        assert np.all(errors.d_v == 0.0)
        assert np.all(np.isfinite(errors.d_n)) and np.all(errors.d_n < 1e-14)
    numpy_path = metrics.fast_error_arrays(mesh.points, metrics.ErrorReference(mesh), "numpy")
    assert numpy_path.comparison.volume_ratio == 1.0  # the same sums on the same points


@pytest.mark.parametrize("scale", SCALES)
def test_halving_the_mesh_gives_an_eighth_of_the_volume_at_every_scale(scale):
    mesh = ico(scale)
    half = mesh.points * 0.5  # exact, about the centre: lengths × 1/2, volume × 1/8
    for errors in _all_error_arrays(half, mesh):
        c = errors.comparison
        _finite_comparison(c)
        assert c.volume_ratio == pytest.approx(0.125, rel=1e-14)
        assert c.bounding_box_diagonal_ratio == pytest.approx(0.5, rel=1e-15)
        # every vertex is at distance 1·scale from the centre, so it moves by scale / 2
        np.testing.assert_allclose(errors.d_v, 0.5 * scale, rtol=1e-14)
        assert c.rms_vertex_error == pytest.approx(0.5 * scale, rel=1e-14)
        assert c.max_vertex_error == pytest.approx(0.5 * scale, rel=1e-14)
        assert c.max_normal_angle_deg == pytest.approx(0.0, abs=1e-6)  # normals unchanged


@pytest.mark.parametrize("scale", SCALES)
def test_normal_errors_of_a_mirrored_mesh_follow_from_the_barycenters(scale):
    """z → −z with the same faces: n_f becomes −M n_f, so d_n = 2 ‖(n_x, n_y)‖ (not NaN)."""
    mesh = ico(scale)
    b = generators.icosahedron().face_barycenters
    n = b / np.linalg.norm(b, axis=1, keepdims=True)  # a regular solid: normal ∥ barycenter
    expected = 2.0 * np.hypot(n[:, 0], n[:, 1])
    mirrored = mesh.points * [1.0, 1.0, -1.0]
    for errors in _all_error_arrays(mirrored, mesh):
        np.testing.assert_allclose(errors.d_n, expected, rtol=1e-13, atol=1e-15)
        assert errors.comparison.n_faces_compared == 20
        assert errors.comparison.volume_ratio == pytest.approx(-1.0, rel=1e-14)  # inside out


NOISY_UNIT = perturbation.normal_noise(generators.icosahedron(), 0.15, seed=2).points
"""The Smoothing tab's noisy input at scale 1; at scale t its points are t × these."""


def _smoothed(mesh: TriMesh, method: str) -> np.ndarray:
    mu = None if method == "laplacian" else MU
    return SmoothingRun(mesh, method, LAM, mu).points(K)  # type: ignore[arg-type]


@pytest.mark.parametrize("method", ["dual", "taubin", "laplacian"])
def test_smoothing_readouts_are_those_of_the_unit_mesh_at_every_scale(method):
    unit = ico(1.0)
    noisy_unit = unit.with_points(NOISY_UNIT)
    expected = metrics.compare(noisy_unit.with_points(_smoothed(noisy_unit, method)), unit)
    assert 0.0 < expected.volume_ratio < 1.0  # the icosahedron shrinks
    assert expected.mean_normal_angle_deg > 1.0  # and its normals moved: a real test
    for scale in SCALES + POWER_OF_TWO_SCALES:
        mesh = ico(scale)
        noisy = mesh.with_points(NOISY_UNIT * scale)
        for points in (noisy.points, _smoothed(noisy, method)):  # the tab's three rows
            for errors in _all_error_arrays(np.array(points), mesh):
                _finite_comparison(errors.comparison)
                assert np.all(np.isfinite(errors.d_v)) and np.all(np.isfinite(errors.d_n))
                assert math.isfinite(errors.upper("vertex"))
                assert math.isfinite(errors.upper("normal"))
        for errors in _all_error_arrays(_smoothed(noisy, method), mesh):
            c = errors.comparison
            assert c.volume_ratio == pytest.approx(expected.volume_ratio, rel=1e-10)
            assert c.bounding_box_diagonal_ratio == pytest.approx(
                expected.bounding_box_diagonal_ratio, rel=1e-10
            )
            assert c.rms_vertex_error / scale == pytest.approx(expected.rms_vertex_error, rel=1e-10)
            assert c.max_vertex_error / scale == pytest.approx(expected.max_vertex_error, rel=1e-10)
            assert c.mean_normal_angle_deg == pytest.approx(
                expected.mean_normal_angle_deg, rel=1e-9
            )
            assert c.max_normal_angle_deg == pytest.approx(expected.max_normal_angle_deg, rel=1e-9)


def test_the_gap_chart_is_scale_free():
    norms_unit = None
    expected = None
    for scale in [1.0, *SCALES, *POWER_OF_TWO_SCALES]:
        mesh = ico(scale)
        norms = (spectral_norm(average_fv(mesh)), spectral_norm(average_vf(mesh)))
        series = scene.gap_series(mesh, LAM, MU, K, norms)
        assert np.all(np.isfinite(series.gap)) and np.all(series.gap > 0)
        assert series.bound is not None and np.all(np.isfinite(series.bound))
        if expected is None:
            norms_unit, expected = norms, series
            continue
        assert norms == pytest.approx(norms_unit, rel=1e-12)  # connectivity only
        np.testing.assert_allclose(series.gap, expected.gap, rtol=1e-9)
        np.testing.assert_allclose(series.bound, expected.bound, rtol=1e-12)


# ------------------------------------------------------------------ Reconstruction tab
@pytest.mark.parametrize("scale", SCALES + POWER_OF_TWO_SCALES)
def test_reconstruction_errors_relative_to_the_diagonal_are_round_off_at_every_scale(scale):
    mesh = ico(scale)
    diagonal = rec.bounding_box_diagonal(mesh.points)
    assert diagonal == pytest.approx(UNIT_DIAGONAL * scale, rel=1e-15)
    assert diagonal == mesh.bounding_box_diagonal
    dual = dual_mesh(mesh)
    for method in ("paper", "stable", "least-squares"):
        result = reconstruct(dual, method)
        errors = rec.vertex_errors(result.points, mesh.points, result.determined)
        assert np.all(np.isfinite(errors)) and np.all(errors >= 0)
        relative = rec.relative_to_diagonal(errors.max(), diagonal)
        assert 0.0 <= relative < 1e-12, (method, relative)
        residual = rec.dual_residual(
            result.points, result.faces, dual.barycenters, result.determined
        )
        assert 0.0 <= rec.relative_to_diagonal(residual, diagonal) < 1e-12
        shown, pulled_in = rec.display_points(
            result.points, mesh.points, result.determined, rec.DISPLAY_CAP * diagonal
        )
        assert pulled_in == 0 and np.array_equal(shown, result.points)
        poly, display = rec.reconstruction_polydata(shown, result.faces, errors)
        assert display.n_undetermined == 0 and display.n_nonfinite == 0
        assert np.all(np.isfinite(display.values)) and all(map(math.isfinite, display.clim))
        assert display.max_error == errors.max()
        assert np.all(np.isfinite(poly.point_data["display"]))


def test_relative_reconstruction_errors_do_not_depend_on_an_exact_scaling():
    def relative(scale: float) -> tuple[float, float]:
        mesh = ico(scale)
        dual = dual_mesh(mesh)
        result = reconstruct(dual, "stable")
        diagonal = rec.bounding_box_diagonal(mesh.points)
        error = rec.vertex_errors(result.points, mesh.points, result.determined).max()
        residual = rec.dual_residual(result.points, result.faces, dual.barycenters)
        return error / diagonal, residual / diagonal

    unit = relative(1.0)
    assert unit[0] > 0 and unit[1] > 0  # round-off, so the comparison below means something
    for scale in POWER_OF_TWO_SCALES:
        # exact for the large scales; at 2**-996 the errors (~1e-316) are subnormal
        np.testing.assert_allclose(relative(scale), unit, rtol=1e-6)


@pytest.mark.parametrize("scale", SCALES)
def test_vertex_errors_keep_tiny_and_huge_errors_exact(scale):
    mesh = ico(scale)
    points = np.array(mesh.points)
    tiny = 2.0**-1050  # subnormal: 3·tiny and 4·tiny are exact, their squares are 0
    points[0] += [3 * tiny, 4 * tiny, 0.0]
    points[1] += [0.0, 3.0 * scale * 1e-16, 4.0 * scale * 1e-16]
    errors = rec.vertex_errors(points, mesh.points)
    exact = np.array(points[:2] - mesh.points[:2])  # the differences actually stored
    assert errors[0] == pytest.approx(math.hypot(*exact[0]), rel=1e-6)  # subnormal digits
    assert errors[1] == pytest.approx(math.hypot(*exact[1]), rel=1e-14)
    assert np.all(errors[2:] == 0.0)
    exploded = np.array(mesh.points)
    exploded[5] = [1e300, -1e300, 1e300]  # eq. (3) exploding beside a round-off error
    exploded[6] += [0.0, 0.0, 1e-16 * scale]
    errors = rec.vertex_errors(exploded, mesh.points)
    assert errors[5] == pytest.approx(math.sqrt(3) * 1e300, rel=1e-14)
    assert errors[6] == pytest.approx(abs(exploded[6, 2] - mesh.points[6, 2]), rel=1e-14)


def test_relative_to_diagonal_never_divides_by_zero():
    assert rec.relative_to_diagonal(0.0, 0.0) == 0.0
    assert math.isfinite(rec.relative_to_diagonal(1e-300, 0.0))
    assert rec.relative_to_diagonal(2.0, 4.0) == 0.5
    assert rec.bounding_box_diagonal(np.zeros((0, 3))) == 0.0


# ------------------------------------------------------------------ Fig. 2 (and the Inspector)
@pytest.mark.parametrize("scale", SCALES + POWER_OF_TWO_SCALES)
def test_theorem1_residual_at_a_vertex_is_relative_round_off_at_every_scale(scale):
    mesh = ico(scale)
    ring = np.asarray(mesh.vertex_vertices.row(0))
    for slot in (0, 1, 2):  # fig2 starts the sum at w, which may be any ring slot
        w = int(ring[slot])
        nb = vertex_neighbourhood(mesh, 0, start=slot)
        residual, relative = measured_residual(mesh, nb, w)
        assert math.isfinite(residual) and 0.0 <= relative < 1e-12, (slot, relative)
        assert relative == pytest.approx(residual / (UNIT_DIAGONAL * scale), rel=1e-6, abs=1e-300)
        assert 0.0 <= nb.relative_residual  # the per-vertex number of the Inspector
        if slot:  # started at a_{1+slot}, measured against v + 2 a_1: off by 2‖a_{1+slot} − a_1‖
            gap = UNIT_EDGE * (PHI if slot == 2 else 1.0)  # a pentagon's side or diagonal
            assert nb.relative_residual == pytest.approx(2 * gap / UNIT_DIAGONAL, rel=1e-12)


@pytest.mark.parametrize("scale", SCALES)
def test_vertex_normal_and_ring_radius_scale_with_the_mesh(scale):
    mesh = ico(scale)
    unit = generators.icosahedron()
    for v in (0, 5, 11):
        np.testing.assert_allclose(vertex_normal(mesh, v), unit.points[v], atol=1e-15)
        assert ring_radius(mesh, v) == pytest.approx(UNIT_EDGE * scale, rel=1e-14)
