"""Extreme coordinates: |x| > 1e150 is refused by name, 1e-300 and 1e100 just work.

Expectations come from the geometry, not from the code under test: the regular icosahedron
centred at the origin has every face normal along its barycenter, edge length 2, a bounding
box of side 2φ and the volume (5/12)(3 + √5)·2³; scaling the points by s multiplies
lengths by s and leaves normals, relative residuals and row-normalised weights unchanged.
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from mesh_duality import core
from mesh_duality.core import TriMesh, metrics, numeric, operators
from mesh_duality.core.dual import dual_mesh
from mesh_duality.core.errors import CoordinateTooLargeError, NonFiniteError
from mesh_duality.core.io import read_mesh, write_mesh
from mesh_duality.core.mesh import MAX_COORDINATE, validate
from mesh_duality.core.mesh_repair import repair
from mesh_duality.core.reconstruction.methods import reconstruct
from mesh_duality.core.smoothing import perturbation
from mesh_duality.core.theorem import theorem1_residuals

BAD = Path(__file__).resolve().parent / "data" / "bad"
_spec = importlib.util.spec_from_file_location("make_corpus", BAD / "make_corpus.py")
make_corpus = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(make_corpus)
ICO_P, ICO_F = make_corpus.ICO_POINTS, make_corpus.ICO_FACES
PHI = (1 + 5**0.5) / 2
ICO_VOLUME = 5 / 12 * (3 + 5**0.5) * 2**3  # edge length 2

SCALES = [1e-300, 1e-200, 1e-155, 1e-30, 1.0, 1e30, 1e100, 1e149]


def ico(scale: float) -> TriMesh:
    return TriMesh(ICO_P * scale, ICO_F)


# ------------------------------------------------------------------------ the bound
def test_the_bound_keeps_squares_and_their_sums_finite():
    big = MAX_COORDINATE
    with np.errstate(over="raise"):
        squared_distance = 3 * (2 * big) ** 2  # two opposite corners of the ±bound box
        assert squared_distance < 1e-7 * np.finfo(float).max  # 10^7 of them still sum
        assert 1.0 / math.sqrt(squared_distance) > 0.0


def test_the_1e200_file_is_refused_naming_the_problem_count_and_first_vertex():
    with pytest.raises(CoordinateTooLargeError) as info:
        read_mesh(BAD / "huge_coordinates.off")
    message = str(info.value)
    assert message.startswith("huge_coordinates.off: 12 vertices have a coordinate too large")
    assert "1e+150" in message and "(vertices 0, 1, 2, 3, 4, …)" in message


def test_one_far_vertex_is_named():
    points = ICO_P.copy()
    points[7, 2] = 2e150
    with pytest.raises(CoordinateTooLargeError, match=r"^1 vertex has .*\(vertex 7\)$"):
        TriMesh(points, ICO_F)
    with pytest.raises(CoordinateTooLargeError, match=r"\(vertex 7\)"):
        ico(1.0).with_points(points)
    with pytest.raises(CoordinateTooLargeError, match=r"\(vertex 7\)"):
        read_mesh(BAD / "huge_coordinate_vertex.ply")


def test_the_bound_itself_is_allowed_and_the_next_float_is_not():
    points = ICO_P / PHI  # largest |coordinate| is 1
    TriMesh(points * MAX_COORDINATE, ICO_F)  # exactly on the bound
    points[3, 1] = -np.nextafter(MAX_COORDINATE, np.inf)
    with pytest.raises(CoordinateTooLargeError, match=r"\(vertex 3\)"):
        TriMesh(points, ICO_F)


def test_inf_stays_a_non_finite_error_and_validate_lists_both_problems():
    points = ICO_P.copy()
    points[2, 0] = np.inf
    points[9, 1] = 1e200
    with pytest.raises(NonFiniteError, match="also: 1 vertex has a coordinate too large"):
        TriMesh(points, ICO_F)
    kinds = {p.kind: p.first for p in validate(points, ICO_F)}
    assert kinds["non_finite"] == (2,) and kinds["coordinate_too_large"] == (9,)


def test_the_error_is_documented_and_exported():
    assert issubclass(CoordinateTooLargeError, core.MeshError)
    assert core.CoordinateTooLargeError is CoordinateTooLargeError
    assert "CoordinateTooLargeError" in core.__all__


def test_repair_refuses_to_rescale():
    with pytest.raises(CoordinateTooLargeError, match="repair does not rescale coordinates"):
        repair(ICO_P * 1e200, ICO_F)


# ------------------------------------------------------------------------ scale invariance
@pytest.mark.parametrize("scale", SCALES)
def test_face_normals_are_the_unit_icosahedron_ones_at_every_scale(scale):
    mesh = ico(scale)
    b = ICO_P[ICO_F].mean(axis=1)  # a regular solid centred at 0: normal ∥ barycenter
    expected = b / np.linalg.norm(b, axis=1, keepdims=True)
    assert mesh.zero_area_faces.shape[0] == 0
    np.testing.assert_allclose(mesh.face_normals, expected, atol=1e-15)
    assert not mesh.warnings()


@pytest.mark.parametrize("scale", SCALES)
def test_lengths_scale_with_the_coordinates(scale):
    mesh = ico(scale)
    assert mesh.bounding_box_diagonal == pytest.approx(2 * PHI * 3**0.5 * scale, rel=1e-15)
    assert mesh.mean_edge_length == pytest.approx(2 * scale, rel=1e-15)
    ratio = mesh.coordinate_scale / scale  # of order 1 even where scale² underflows
    np.testing.assert_allclose(mesh.scaled_face_areas * ratio**2, 3**0.5, rtol=1e-14)


def test_ordinary_meshes_are_not_rescaled():
    """Bit-identical results for everyday coordinates: the scale is exactly 1."""
    for scale in (1e-30, 1.0, 1e29):  # |x| within [2**-100, 2**100] ≈ [8e-31, 1.3e30]
        mesh = ico(scale)
        assert mesh.coordinate_scale == 1.0
        p = mesh.points[mesh.faces]
        cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
        assert np.array_equal(mesh.face_areas, 0.5 * np.linalg.norm(cross, axis=1))


def test_zero_area_faces_are_still_found_at_1e_minus_300():
    points = ICO_P.copy()
    points[5] = points[0]  # faces 0 and 1 collapse (as in zero_area_faces.off)
    for scale in (1.0, 1e-300):
        mesh = TriMesh(points * scale, ICO_F)
        assert mesh.zero_area_faces.tolist() == [0, 1]
        assert np.all(mesh.face_normals[[0, 1]] == 0)
        assert np.allclose(np.linalg.norm(mesh.face_normals[2:], axis=1), 1.0)


@pytest.mark.parametrize("scale", [1e-300, 1e100])
def test_vertex_normals_and_weights_do_not_depend_on_the_scale(scale):
    unit, scaled = ico(1.0), ico(scale)
    np.testing.assert_allclose(
        perturbation.vertex_normals(scaled), perturbation.vertex_normals(unit), atol=1e-15
    )
    np.testing.assert_allclose(perturbation.vertex_normals(unit), ICO_P / np.linalg.norm(ICO_P[0]))
    for average in (operators.average_vv, operators.average_ff):
        a = average(unit, "inverse-distance").toarray()
        b = average(scaled, "inverse-distance").toarray()
        np.testing.assert_allclose(b, a, rtol=1e-14)


@pytest.mark.parametrize("scale", [1e-300, 1e-120, 1e120])
def test_volume_ratio_is_scale_free_where_the_volume_itself_is_not(scale):
    mesh = ico(scale)
    assert metrics.volume_ratio(mesh, mesh) == 1.0
    half = mesh.with_points(mesh.points * 0.5)
    assert metrics.volume_ratio(half, mesh) == pytest.approx(0.125, rel=1e-14)
    # the volume itself, ~17·scale³, is not representable: 0 or inf, never NaN
    assert not math.isnan(metrics.signed_volume(mesh))


def test_signed_volume_is_exact_where_representable():
    for scale in (1.0, 1e-100, 1e100):
        assert metrics.signed_volume(ico(scale)) == pytest.approx(ICO_VOLUME * scale**3, rel=1e-14)


@pytest.mark.parametrize("scale", [1e-300, 1e100, 1e149])
def test_dual_and_reconstruction_have_no_nan_and_round_off_error(scale):
    mesh = ico(scale)
    dual = dual_mesh(mesh)
    assert np.all(np.isfinite(dual.barycenters))
    for method in ("paper", "stable", "least-squares"):
        result = reconstruct(dual, method)
        assert result.reconstructed, (method, result.reason)
        assert np.all(np.isfinite(result.points))
        error = numeric.row_norms(result.points - mesh.points).max()
        assert error / mesh.bounding_box_diagonal < 1e-14
        assert 0.0 <= result.relative_residual < 1e-14


def test_theorem1_residuals_are_relative_to_the_mesh_not_absolute():
    unit, tiny = theorem1_residuals(ico(1.0)), theorem1_residuals(ico(1e-300))
    assert tiny.relative_residual.max() < 1e-14
    late_unit = theorem1_residuals(ico(1.0), start=1).relative_residual
    late_tiny = theorem1_residuals(ico(1e-300), start=1).relative_residual
    assert late_unit.min() > 0.1  # starting one face late breaks eq. (2) ...
    np.testing.assert_allclose(late_tiny, late_unit, rtol=1e-12)  # ... at 1e-300 too
    assert unit.relative_residual.max() < 1e-14


def test_normal_noise_moves_a_tiny_mesh_by_sigma_edge_lengths():
    tiny, unit = ico(1e-300), ico(1.0)
    moved = perturbation.normal_noise(tiny, 0.1, seed=3).points - tiny.points
    expected = perturbation.normal_noise(unit, 0.1, seed=3).points - unit.points
    np.testing.assert_allclose(moved / 1e-300, expected, rtol=1e-12, atol=1e-15)
    assert metrics.compare(tiny.with_points(tiny.points + moved), tiny).rms_vertex_error > 0


def test_an_inside_out_tiny_mesh_is_turned_outward():
    result = repair(ICO_P * 1e-300, ICO_F[:, ::-1])
    assert result.report.flipped_faces == 20


@pytest.mark.parametrize(("scale", "suffix"), [(1e-300, ".stl"), (1e100, ".stl")])
def test_stl_refuses_coordinates_float32_cannot_hold(scale, suffix, tmp_path):
    with pytest.raises(core.MeshFileError, match="float32"):
        write_mesh(tmp_path / f"out{suffix}", ico(scale))
    assert list(tmp_path.iterdir()) == []
    write_mesh(tmp_path / "out.ply", ico(scale))  # float64 formats keep them exactly
    assert np.array_equal(read_mesh(tmp_path / "out.ply").points, ico(scale).points)


# ------------------------------------------------------------------------ the helpers
def test_row_norms_neither_underflow_nor_overflow():
    v = np.array([[3.0, 4.0, 0.0], [0.0, 0.0, 0.0]])
    for scale in (1e-320, 1e-300, 1.0, 1e300):
        np.testing.assert_allclose(numeric.row_norms(v * scale), [5 * scale, 0.0], rtol=1e-15)
        assert numeric.norm(v * scale) == pytest.approx(5 * scale, rel=1e-15)
        assert numeric.rms(v[0] * scale) == pytest.approx(5 * scale / 3**0.5, rel=1e-15)
    x = np.random.default_rng(0).normal(size=(50, 3))
    assert np.array_equal(numeric.row_norms(x), np.linalg.norm(x, axis=1))
    assert numeric.norm(x) == np.linalg.norm(x)
    assert numeric.power_of_two_scale(x) == 1.0
    assert numeric.power_of_two_scale([1e-300]) == 2.0**-996
    assert numeric.row_norms(np.zeros((0, 3))).shape == (0,)


def test_a_dual_file_beyond_the_bound_is_refused_too(tmp_path, capsys):
    from mesh_duality.app.cli import main
    from mesh_duality.core.io.dual import load_dual, save_dual

    path = tmp_path / "dual.npz"
    save_dual(path, dual_mesh(ico(1e100)))
    with np.load(path) as data:
        arrays = {k: data[k] for k in data.files}
    arrays["points"] = arrays["points"] * 1e100  # barycenters near 1e200
    np.savez(path, **arrays)
    with pytest.raises(CoordinateTooLargeError, match=r"20 dual vertices .* too large"):
        load_dual(path)
    out = tmp_path / "rec.npz"
    assert main(["reconstruct", str(path), "--from-dual", "-o", str(out)]) == 3
    err = capsys.readouterr().err.splitlines()
    assert len(err) == 1 and "too large" in err[0] and not out.exists()
